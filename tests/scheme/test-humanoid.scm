;;; The walking humanoid (docs/humanoid.md): DeepMimic's figure as (deepmimic-humanoid) builds
;;; it, humanoid-walk-task's settings, the reader's errors through deepmimic->creature, and
;;; SIMBICON written in the genome language (examples/gallery/simbicon.gp) walking on it: 20 s
;;; without a fall, at least 10 m forward, at least 30 touchdowns, at most 1 m of drift and 15
;;; degrees of heading, and surviving 100 N pushes for 0.2 s every 2 s.
(use-modules (srfi srfi-64) (srfi srfi-1) (evomotion) (harness))

(test-begin "humanoid")

(define gallery
  ;; tests/data -> the source tree's examples/gallery
  (string-append (dirname (dirname (or (getenv "EVO_TEST_DATA") "tests/data"))) "/examples/gallery"))

(test-group "DeepMimic's humanoid"
  (let ((h (deepmimic-humanoid)))
    (test-eq 'humanoid3d (creature-name h))
    (test-equal 15 (length (creature-bodies h)))
    (test-equal "28 DOFs: 8 ball joints of 3, 4 hinges" 28 (length (creature-dofs h)))
    (test-assert "45 kg" (< (abs (- (creature-mass h) 45.0)) 1e-9))
    (test-assert "1.62 m tall" (< 1.6 (creature-height h) 1.64))
    (test-equal '(right_ankle left_ankle) (creature-feet h))
    (test-assert "the hips are ball joints: yaw, pitch and roll"
      (every (lambda (d) (member d (creature-dofs h))) '(right_hip-x right_hip-y right_hip-z left_hip-x left_hip-y left_hip-z)))
    (test-assert "the gait sensors are inputs"
      (every (lambda (in) (member in (creature-inputs h)))
             '((stance) (state-time) (com-stance x) (com-stance z) (com-stance-vel x) (com-stance-vel z)
               (pitch root) (roll root) (yaw root) (pitch right_hip) (roll left_hip))))))

(test-group "humanoid-walk-task"
  (let ((s (task-settings humanoid-walk-task)))
    (test-equal 10000 (assq-ref s 'max-steps))
    (test-equal 0.002 (assq-ref s 'step))
    (test-eq 'coulomb (assq-ref s 'friction-model))
    (test-equal 1.0 (assq-ref s 'friction))
    (test-eq 'simbicon (assq-ref s 'control))
    (test-eq 'humanoid3d (task-creature-name humanoid-walk-task))))

(test-group "humanoid-track-walk-task and humanoid-track-pushed-task"
  (let ((s (task-settings humanoid-track-walk-task))
        (p (task-settings humanoid-track-pushed-task)))
    (test-equal 4000 (assq-ref s 'max-steps))
    (test-equal 0.005 (assq-ref s 'step))
    (test-eq 'step (assq-ref s 'solver))
    (test-eq 'simbicon (assq-ref s 'control))
    (test-eq #t (assq-ref s 'clip-velocities))
    (test-eq 'coulomb (assq-ref s 'friction-model))
    (test-assert "the reference is DeepMimic's walk: its first frame's right knee, -0.249116 rad"
      (let ((trace (run-trace (simulate (read-controller (string-append gallery "/track-walk.gp"))
                                        (task-with humanoid-track-walk-task #:max-steps 2 #:trace '("(ref x right_knee)")))
                              "(ref x right_knee)")))
        (< (abs (- (vector-ref trace 0) -0.249116)) 1e-9)))
    (test-equal "the pushed task: the first 10 s" 2000 (assq-ref p 'max-steps))
    (test-equal "under 100 N for 0.2 s every 2 s" '(100.0 2.0 0.2) (assq-ref p 'pushes))
    (test-assert "both registered under their names"
      (and (eq? (find-task 'humanoid-track-walk-task) humanoid-track-walk-task)
           (eq? (find-task 'humanoid-track-pushed-task) humanoid-track-pushed-task))))
  (let ((r (task-settings humanoid-track-run-task)))
    (test-equal "the run task: 10 s of 5 ms exact steps" '(2000 0.005 step)
      (list (assq-ref r 'max-steps) (assq-ref r 'step) (assq-ref r 'solver)))
    (test-equal "the run task: SIMBICON's control, the clip's velocities, a 0.1 s dwell" '(simbicon #t (0.1 1.0 right))
      (list (assq-ref r 'control) (assq-ref r 'clip-velocities) (assq-ref r 'gait)))
    (test-assert "the run task's reference is DeepMimic's run: its first frame's right knee, -0.8142740 rad"
      (let ((trace (run-trace (simulate (read-controller (string-append gallery "/track-walk.gp"))
                                        (task-with humanoid-track-run-task #:max-steps 2 #:trace '("(ref x right_knee)")))
                              "(ref x right_knee)")))
        (< (abs (- (vector-ref trace 0) -0.814274)) 1e-9)))
    (test-eq "registered under its name" humanoid-track-run-task (find-task 'humanoid-track-run-task)))
  ;; humanoid-track-fitness is S (3 + exp(-E/0.15) + exp(-D/0.25)), on a run that falls early:
  ;; the all-zero controller (every target 0) on the tracking task.
  (let* ((task humanoid-track-walk-task)
         (zero (make-controller (map (lambda (d) (cons d (string->genome "0" (task-operators task)))) (task-dofs task))
                                #:creature (task-creature-name task)))
         (run (simulate zero task))
         (s (/ (exact->inexact (run-steps run)) (run-max-steps run)))
         (summary (humanoid-track-summary run)))
    (test-assert "the all-zero controller falls before the 20 s" (assq-ref summary 'fell))
    (test-assert "humanoid-track-fitness: the formula on the run's own figures"
      (< (abs (- (humanoid-track-fitness run 1.0)
                 (* s (+ 3 (exp (- (/ (run-pose-error run) 0.15))) (exp (- (/ (run-root-error run) 0.25)))))))
         1e-12))
    (test-equal "humanoid-track-summary: seconds simulated" (* (run-steps run) (run-step run)) (assq-ref summary 'seconds))
    (test-equal "humanoid-track-summary: pose-error" (run-pose-error run) (assq-ref summary 'pose-error))))

(test-group "deepmimic->creature's errors"
  (let ((c (condition-of (lambda () (deepmimic->creature "/nonexistent/humanoid.txt")))))
    (test-eq 'evomotion-error (car c))
    (test-equal "deepmimic->creature" (cadr c)))
  (let ((file (temp-file "bad-character.txt")))
    (call-with-output-file file
      (lambda (p) (display "{\"Skeleton\": {\"Joints\": [\n  {\"ID\": 0, \"Name\": \"root\", }\n]}}\n" p)))
    (let ((c (condition-of (lambda () (deepmimic->creature file)))))
      (test-eq 'evomotion-parse-error (car c))
      (test-equal "deepmimic->creature" (cadr c))
      (test-equal "the file, line and column of the brace after the stray comma" (list file 2 29)
        (list-head (list-ref c 4) 3)))))

(define simbicon (read-controller (string-append gallery "/simbicon.gp")))
(define pushed (task-with humanoid-walk-task #:pushes '(100.0 2.0 0.2)))

(define (check-walk label run)
  (let ((s (humanoid-walk-summary run)))
    (test-eq (string-append label ": 20 s without a fall") 'completed (run-exit-reason run))
    (test-assert (string-append label ": at least 10 m forward") (>= (assq-ref s 'forward) 10.0))
    (test-assert (string-append label ": at least 30 touchdowns") (>= (assq-ref s 'touchdowns) 30))
    (test-assert (string-append label ": at most 1 m of sideways drift") (<= (assq-ref s 'drift) 1.0))
    (test-assert (string-append label ": heading within 15 degrees") (<= (assq-ref s 'max-heading) 15.0))))

(test-group "SIMBICON walks (examples/gallery/simbicon.gp)"
  (let ((run (simulate simbicon humanoid-walk-task)))
    (check-walk "unpushed" run)
    (test-equal "its fitness metadata is the replay's" (assq-ref (controller-meta simbicon) 'fitness)
      (humanoid-walk-fitness run 1.0))))

(test-group "SIMBICON walks under 100 N pushes every 2 s"
  (check-walk "pushed" (simulate simbicon pushed)))

(test-group "humanoid-steady-walk-task and its fitness"
  (let ((s (task-settings humanoid-steady-walk-task)))
    (test-equal "5 ms steps" 0.005 (assq-ref s 'step))
    (test-equal "20 s" 4000 (assq-ref s 'max-steps))
    (test-eq 'simbicon (assq-ref s 'control))
    (test-eq "registered for replay" humanoid-steady-walk-task (find-task 'humanoid-steady-walk-task)))
  (let* ((walk (simulate simbicon humanoid-steady-walk-task))
         (w (humanoid-walk-summary walk))
         (zero (simulate (controller-with-constants simbicon (map (lambda (c) 0.0) (controller-constants simbicon)))
                         (task-with humanoid-steady-walk-task #:max-steps 400)))
         (f (lambda (run) (humanoid-steady-walk-fitness run 1.0))))
    (test-assert "SIMBICON walks the 20 s at 5 ms" (and (eq? (run-exit-reason walk) 'completed) (>= (assq-ref w 'forward) 10.0)))
    (test-assert "a walk of F m up the whole run scores 5 (1 + F - drift)"
      (< (abs (- (f walk) (* 5 (+ 1 (assq-ref w 'forward) (- (assq-ref w 'drift)))))) 1e-9))
    (test-assert "standing still (the SIMBICON structure with zero constants) scores about 5"
      (let ((v (f zero))) (and (> v 4.5) (< v 5.5))))
    (test-assert "a walk scores far more than standing" (> (f walk) (* 10 (f zero))))))

(test-exit "humanoid")
