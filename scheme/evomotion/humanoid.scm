;;; (evomotion humanoid): walking tasks for DeepMimic's humanoid (docs/humanoid.md).
;;;
;;; humanoid-walk-task walks the humanoid (deepmimic-humanoid: 15 bodies, 28 DOFs, 45 kg) on
;;; the ground plane under Coulomb friction 1 for 20 s, with the gait sensors and SIMBICON's
;;; control mode (docs/sim.md, "Gait sensors" and "Control modes"). Its fitness rewards
;;; travel along +Z, and penalises sideways drift and falls.
;;;
;;; humanoid-track-walk-task follows DeepMimic's walk clip with the same figure for 20 s, the
;;; clip looped, under SIMBICON's control mode (docs/humanoid.md, "Tracking the walk");
;;; humanoid-track-pushed-task is its first 10 s under 100 N pushes; humanoid-track-run-task
;;; follows the run clip for 10 s (docs/humanoid.md, "Tracking the run").
(define-module (evomotion humanoid)
  #:use-module (evomotion creatures)
  #:use-module (evomotion errors)
  #:use-module ((evomotion operators) #:select (creature-inputs))
  #:use-module (evomotion runs)
  #:use-module (evomotion tasks)
  #:export (humanoid-walk-fitness
            humanoid-steady-walk-fitness
            humanoid-steady-walk-task
            humanoid-walk-task
            humanoid-gait-inputs
            humanoid-walk-summary
            humanoid-track-fitness
            humanoid-track-walk-task
            humanoid-track-pushed-task
            humanoid-track-run-task
            humanoid-track-summary))

(define (humanoid-walk-fitness run phase)
  "humanoid-walk-task's fitness: the root's travel along +Z in metres, less its sideways
drift (the absolute change of X), plus 5 times the fraction of the episode it stayed up; 0
for a failed run. PHASE is not used."
  (if (run-failed? run)
      0
      (let ((start (run-start-position run))
            (final (run-final-position run)))
        (+ (- (vector-ref final 2) (vector-ref start 2))
           (- (abs (- (vector-ref final 0) (vector-ref start 0))))
           (* 5.0 (/ (exact->inexact (run-steps run)) (run-max-steps run)))))))

(define (humanoid-steady-walk-fitness run phase)
  "A walking fitness without a reward for standing still: 5 S (1 + max(0, F) - D), at least 0,
with S the fraction of the episode the figure stayed up, F its travel along +Z and D its
sideways drift (metres); 0 for a failed run. Standing the whole episode scores 5, as under
humanoid-walk-fitness, but each metre forward is worth 5 S: travel pays only while the figure
stays up, and a lunge that falls early pays little. PHASE is not used (docs/humanoid.md,
\"From scratch\")."
  (if (run-failed? run)
      0
      (let* ((start (run-start-position run))
             (final (run-final-position run))
             (forward (- (vector-ref final 2) (vector-ref start 2)))
             (drift (abs (- (vector-ref final 0) (vector-ref start 0))))
             (up (/ (exact->inexact (run-steps run)) (run-max-steps run))))
        (* 5.0 up (max 0.0 (- (+ 1.0 (max 0.0 forward)) drift))))))

(define humanoid-gait-inputs
  ;; The inputs of the gait sensors a walking controller needs (docs/sim.md, "Gait sensors"):
  ;; the stance, the time in it, the centre of mass against the stance ankle and its
  ;; velocity, the root's lean and heading, and the thighs' leans. humanoid-walk-task draws
  ;; only these as terminals (with the time); every input stays readable.
  '(time (stance) (state-time) (com-stance x) (com-stance z) (com-stance-vel x) (com-stance-vel z)
    (pitch root) (roll root) (yaw root) (pitch right_hip) (roll right_hip) (pitch left_hip) (roll left_hip)
    (pos x root)))

(define humanoid-walk-task
  ;; DeepMimic's humanoid for 20 s (10,000 steps of 2 ms) on the ground plane, Coulomb friction
  ;; 1, exact steps (dWorldStep), the gait latch (dwell 0.2 s, timeout 1 s) and the SIMBICON
  ;; control mode; constraints horizontal and fallen (the root below 0.4 of the standing height,
  ;; or a body other than a foot on the ground); fitness humanoid-walk-fitness.
  (let* ((figure (deepmimic-humanoid))
         (withheld (filter (lambda (in) (not (member in humanoid-gait-inputs))) (creature-inputs figure))))
    (make-task #:name 'humanoid-walk-task #:creature figure #:max-steps 10000 #:step 0.002 #:solver 'step
               #:constraints '(horizontal (fallen 0.4 contact)) #:fitness humanoid-walk-fitness
               #:style-points '() #:withheld withheld
               #:settings '((gait 0.2 1.0 right) (control . simbicon)))))

(define humanoid-steady-walk-task
  ;; humanoid-walk-task at a 5 ms step (20 s: 4000 exact steps; SIMBICON walks the same at 5 ms,
  ;; docs/humanoid.md) scored by humanoid-steady-walk-fitness: the task of the from-scratch
  ;; runs with #:mirror (docs/humanoid.md, "From scratch").
  (register-task! (task-with humanoid-walk-task #:name 'humanoid-steady-walk-task #:step 0.005 #:max-steps 4000
                             #:fitness humanoid-steady-walk-fitness)))

(define (humanoid-walk-summary run)
  "What the walking targets of docs/humanoid.md read from RUN, as an alist: seconds (simulated),
fell (#t if the run ended early on a constraint), forward and drift (metres along +Z and
sideways), touchdowns, and max-heading (degrees)."
  (let* ((start (run-start-position run))
         (final (run-final-position run)))
    `((seconds . ,(* (run-steps run) (run-step run)))
      (fell . ,(not (eq? (run-exit-reason run) 'completed)))
      (forward . ,(- (vector-ref final 2) (vector-ref start 2)))
      (drift . ,(abs (- (vector-ref final 0) (vector-ref start 0))))
      (touchdowns . ,(run-touchdowns run))
      (max-heading . ,(* 180 (/ (run-max-heading run) 3.141592653589793))))))

(define (humanoid-track-fitness run phase)
  "The tracking tasks' fitness (humanoid-track-walk-task, humanoid-track-pushed-task): S (3 +
exp(-E / 0.15) + exp(-D / 0.25)) for S the fraction of the episode the figure stayed up, E
its mean joint error against the clip (run-pose-error, radians) and D its root's mean
distance from the clip's root (run-root-error, metres); 0 for a failed run. Staying up
counts most; 0.15 rad and 0.25 m, the scales of the two exponentials, are the tracking
targets of docs/humanoid.md. PHASE is not used."
  (if (run-failed? run)
      0
      (let ((s (/ (exact->inexact (run-steps run)) (run-max-steps run))))
        (* s (+ 3 (exp (- (/ (run-pose-error run) 0.15))) (exp (- (/ (run-root-error run) 0.25))))))))

(define (clip-tracking-task clip seconds dwell name)
  ;; track-task of DeepMimic's CLIP (a file under data/deepmimic) for SECONDS: exact steps
  ;; (dWorldStep) of 5 ms, from the clip's first frame with its velocities, the gait latch (its
  ;; dwell DWELL seconds, timeout 1 s) and the SIMBICON control mode of humanoid-walk-task; no
  ;; off-clip ending (track-task's max-height, horizontal and fallen remain); fitness
  ;; humanoid-track-fitness; registered as NAME.
  (register-task!
   (task-with (track-task (evomotion-data-file clip) #:seconds seconds #:off-clip #f
                          #:fitness humanoid-track-fitness #:style-points '()
                          #:settings `((gait ,dwell 1.0 right) (control . simbicon) (step . 0.005)
                                       (max-steps . ,(inexact->exact (round (/ seconds 0.005))))
                                       (solver . step) (clip-velocities . #t)))
              #:name name)))

(define humanoid-track-walk-task
  ;; DeepMimic's walk clip (humanoid3d_walk, looped) for 20 s (4000 steps), dwell 0.2 s as
  ;; humanoid-walk-task's.
  (clip-tracking-task "deepmimic/humanoid3d_walk.txt" 20 0.2 'humanoid-track-walk-task))

(define humanoid-track-pushed-task
  ;; humanoid-track-walk-task's first 10 s (2000 steps) under pushes of 100 N for 0.2 s every
  ;; 2 s (stand-task's pushes, push seed 1).
  (register-task! (task-with humanoid-track-walk-task #:name 'humanoid-track-pushed-task
                             #:pushes '(100.0 2.0 0.2) #:max-steps 2000)))

(define humanoid-track-run-task
  ;; DeepMimic's run clip (humanoid3d_run, looped: 0.8 s cycles, 3.56 m/s) for 10 s (2000
  ;; steps), dwell 0.1 s (a running stance is shorter than the walking latch's 0.2 s).
  (clip-tracking-task "deepmimic/humanoid3d_run.txt" 10 0.1 'humanoid-track-run-task))

(define (humanoid-track-summary run)
  "What the tracking targets of docs/humanoid.md read from RUN, as an alist: seconds
(simulated), fell (#t if the run ended early on a constraint), pose-error (run-pose-error,
radians), root-error (run-root-error, metres) and travel (the root's travel along +Z over the
clip's root's in the same time, both from the root's start)."
  (let ((start (run-start-position run)) (final (run-final-position run))
        (ref (run-reference-final-position run)))
    `((seconds . ,(* (run-steps run) (run-step run)))
      (fell . ,(not (eq? (run-exit-reason run) 'completed)))
      (pose-error . ,(run-pose-error run))
      (root-error . ,(run-root-error run))
      (travel . ,(/ (- (vector-ref final 2) (vector-ref start 2)) (- (vector-ref ref 2) (vector-ref start 2)))))))
