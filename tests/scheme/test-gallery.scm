;;; The gallery (docs/gallery.md) replays bit for bit from its files: each examples/gallery/*.gp
;;; controller, simulated on its task with the settings the file records (controller-task: a
;;; file that records no friction model ran on the force limit), gives the trajectory hash and
;;; final position recorded when it was evolved, and its fitness metadata is the score of that
;;; replay.
(use-modules (srfi srfi-64) (srfi srfi-1) (srfi srfi-11) (evomotion) (harness))

(test-begin "gallery")

(define gallery
  ;; tests/data -> the source tree's examples/gallery
  (string-append (dirname (dirname (or (getenv "EVO_TEST_DATA") "tests/data"))) "/examples/gallery"))
(define (gallery-file name) (string-append gallery "/" name))

(define (meta-of c key) (assq-ref (controller-meta c) key))

(define (check-replay name task expected-hash expected-z)
  "Replay gallery file NAME on TASK; return its run."
  (let* ((c (read-controller (gallery-file name)))
         (task (controller-task c #:task task))
         (run (simulate c task)))
    (test-equal (string-append name ": trajectory hash") expected-hash (run-trajectory-hash run))
    (test-equal (string-append name ": final Z") expected-z (vector-ref (run-final-position run) 2))
    (test-assert (string-append name ": a second replay is identical") (run=? run (simulate c task)))
    run))

(define (fitness-at task run generation generations)
  "RUN's score on TASK at GENERATION of GENERATIONS."
  (let-values (((f terms) (score (task-fitness task) (task-style-points task) run
                                 ((task-phase task) generation generations))))
    f))

(test-group "the walker (walk-task, seed 1, 500 x 50)"
  (let* ((c (read-controller (gallery-file "walker.gp")))
         (run (check-replay "walker.gp" walk-task 9595815544363212968 20.889070791204027)))
    (test-eq 'completed (run-exit-reason run))
    (test-assert "it walks more than 5 body lengths (10 m) along +Z" (> (vector-ref (run-final-position run) 2) 10))
    (test-equal "its fitness metadata is the replay's score at generation 49 of 50"
      (meta-of c 'fitness) (fitness-at walk-task run 49 50))))

(test-group "the walker under Coulomb friction (walk-task, seed 5, 500 x 50)"
  (let* ((c (read-controller (gallery-file "walker-coulomb.gp")))
         (run (check-replay "walker-coulomb.gp" walk-task 12464277792148566127 21.49921671667868)))
    (test-equal "its file records Coulomb friction" 'coulomb
      (assq-ref (task-settings (controller-task c #:task walk-task)) 'friction-model))
    (test-eq 'completed (run-exit-reason run))
    (test-assert "it walks more than 10 body lengths (20 m) along +Z" (> (vector-ref (run-final-position run) 2) 20))
    (test-equal "its fitness metadata is the replay's score at generation 49 of 50"
      (meta-of c 'fitness) (fitness-at walk-task run 49 50))))

(test-group "the beam crossing (balance-task, seed 1, 500 x 50)"
  (let* ((c (read-controller (gallery-file "beam.gp")))
         (run (check-replay "beam.gp" balance-task 735396530371389211 10.001972988097833)))
    (test-eq "it crosses the whole beam" 'crossed (run-exit-reason run))
    (test-assert "without touching the ground" (every zero? (run-ground-contacts run)))
    (test-equal "its fitness metadata is the replay's score at generation 49 of 50"
      (meta-of c 'fitness) (fitness-at balance-task run 49 50))))

(load (gallery-file "wave-task.scm"))

(test-group "the wave (wave-task, seed 1, 200 x 15, Coulomb friction)"
  (let* ((c (read-controller (gallery-file "wave.gp")))
         (run (check-replay "wave.gp" wave-task 14499118473736371406 -0.24452324062055752)))
    (test-equal "its file records Coulomb friction" 'coulomb
      (assq-ref (task-settings (controller-task c #:task wave-task)) 'friction-model))
    (test-eq 'completed (run-exit-reason run))
    (test-assert "the hand travels more than 40 m up and down" (> (hand-travel run) 40))
    (test-assert "the body stays within half a metre" (< (drift run) 0.5))
    (test-equal "its fitness metadata is the replay's score at generation 14 of 15"
      (meta-of c 'fitness) (fitness-at wave-task run 14 15))))

(load (gallery-file "stand-task.scm"))

(test-group "the standing humanoid (humanoid-stand-task, seed 1, 40 x 8)"
  (let* ((c (read-controller (gallery-file "stand.gp")))
         (run (check-replay "stand.gp" humanoid-stand-task 11208614369226663795 -0.019083121954565817))
         (hold (make-controller (map (lambda (dof) (cons dof (string->genome "0" (task-operators humanoid-stand-task))))
                                     (task-dofs humanoid-stand-task))
                                #:creature (task-creature-name humanoid-stand-task)))
         (held (simulate hold humanoid-stand-task)))
    (test-eq "it stands the whole 22.5 s under the pushes" 'completed (run-exit-reason run))
    (test-equal 2500 (run-steps run))
    (test-eq "holding the rest pose instead, the figure falls under the same pushes" 'fallen (run-exit-reason held))
    (test-assert "within 3.5 s" (< (run-steps held) 389))
    (test-eq "on Coulomb friction, stand-task's" 'coulomb (assq-ref (task-settings humanoid-stand-task) 'friction-model))
    (test-assert "its feet hold: the root ends within 0.1 m of its start, horizontally"
      (let ((a (run-start-position run)) (b (run-final-position run)))
        (< (sqrt (+ (expt (- (vector-ref b 0) (vector-ref a 0)) 2) (expt (- (vector-ref b 2) (vector-ref a 2)) 2))) 0.1)))
    (test-equal "its fitness metadata is the replay's score at generation 7 of 8"
      (meta-of c 'fitness) (fitness-at humanoid-stand-task run 7 8))))

(load (gallery-file "track-task.scm"))

(test-group "the tracking humanoid (humanoid-track-task, seed 1, 500 x 60)"
  (let* ((c (read-controller (gallery-file "track.gp")))
         (run (check-replay "track.gp" humanoid-track-task 16566213676410321765 -0.1940399671797408)))
    ;; The off-clip exit would end the run once the root strayed 0.25 m from the clip's root:
    ;; completing the 10 s means it followed the clip's root, the kneel's drop included.
    (test-eq "it follows the clip the whole 10 s" 'completed (run-exit-reason run))
    (test-equal 1111 (run-steps run))
    (test-eq "on Coulomb friction, track-task's" 'coulomb (assq-ref (task-settings humanoid-track-task) 'friction-model))
    (test-assert "its root travels at least 80% of the clip's" (>= (track-progress run) 0.8))
    (test-assert "its root is within 0.16 m of the clip's on average" (< (run-root-error run) 0.16))
    (test-assert "its mean joint error is below 0.25 rad" (< (run-pose-error run) 0.25))
    (test-assert "its hips go down with the clip's (below 0.65 m at the end, from 0.97)"
      (< (vector-ref (run-final-position run) 1) 0.65))
    (test-equal "its fitness metadata is the replay's score at generation 59 of 60"
      (meta-of c 'fitness) (fitness-at humanoid-track-task run 59 60))))

(test-group "SIMBICON on DeepMimic's humanoid (humanoid-walk-task, written by hand, gains searched)"
  ;; test-humanoid.scm checks the walking targets, unpushed and pushed; here the replay.
  (let* ((c (read-controller (gallery-file "simbicon.gp")))
         (run (check-replay "simbicon.gp" humanoid-walk-task 654475917618672259 18.915717129725454)))
    (test-eq 'completed (run-exit-reason run))
    (test-equal "its fitness metadata is the replay's score" (meta-of c 'fitness)
      (humanoid-walk-fitness run 1.0))
    (test-equal "replay gives the same fitness" (meta-of c 'fitness)
      (call-with-values (lambda () (replay (gallery-file "simbicon.gp"))) (lambda (f r) f)))))

(test-group "Tracking DeepMimic's walk (humanoid-track-walk-task, from SIMBICON, tuned by CMA-ES, seed 1)"
  ;; docs/humanoid.md, "Tracking the walk": the targets of issue 32 on the replay itself.
  (let* ((c (read-controller (gallery-file "track-walk.gp")))
         (run (check-replay "track-walk.gp" humanoid-track-walk-task 18064257741462827207 19.46899255647708))
         (summary (humanoid-track-summary run)))
    (test-equal "the file names the clip it tracks" "deepmimic/humanoid3d_walk.txt" (meta-of c 'clip))
    (test-eq "it follows the looped clip the whole 20 s" #f (assq-ref summary 'fell))
    (test-assert "20 s simulated" (>= (assq-ref summary 'seconds) 19.999))
    (test-assert "mean joint error at most 0.15 rad" (<= (assq-ref summary 'pose-error) 0.15))
    (test-assert "the root within 0.25 m of the clip's on average" (<= (assq-ref summary 'root-error) 0.25))
    (test-assert "80-120% of the clip's travel" (<= 0.8 (assq-ref summary 'travel) 1.2))
    (test-equal "its fitness metadata is the replay's score" (meta-of c 'fitness) (humanoid-track-fitness run 1.0))
    (test-equal "replay gives the same fitness" (meta-of c 'fitness)
      (call-with-values (lambda () (replay (gallery-file "track-walk.gp"))) (lambda (f r) f)))))

(test-group "Tracking the walk under 100 N pushes (humanoid-track-pushed-task, seed 1)"
  (let* ((c (read-controller (gallery-file "track-walk-pushed.gp")))
         (run (simulate c (controller-task c #:task humanoid-track-pushed-task)))
         (summary (humanoid-track-summary run)))
    (test-equal "track-walk-pushed.gp: trajectory hash" 16957425458446731353 (run-trajectory-hash run))
    (test-eq "it follows the clip the whole 10 s under the pushes" #f (assq-ref summary 'fell))
    (test-assert "mean joint error at most 0.15 rad" (<= (assq-ref summary 'pose-error) 0.15))
    (test-assert "the root within 0.25 m of the clip's on average" (<= (assq-ref summary 'root-error) 0.25))
    (test-assert "80-120% of the clip's travel" (<= 0.8 (assq-ref summary 'travel) 1.2))
    (test-equal "its fitness metadata is the replay's score" (meta-of c 'fitness) (humanoid-track-fitness run 1.0))))

(test-group "Tracking DeepMimic's run (humanoid-track-run-task, from the walk tracker, tuned by CMA-ES, seed 1)"
  ;; docs/humanoid.md, "Tracking the run": 10 s of the run clip, 80-120% of its travel.
  (let* ((c (read-controller (gallery-file "track-run.gp")))
         (run (check-replay "track-run.gp" humanoid-track-run-task 2570669881184648096 32.13684660149569))
         (summary (humanoid-track-summary run)))
    (test-equal "the file names the clip it tracks" "deepmimic/humanoid3d_run.txt" (meta-of c 'clip))
    (test-eq "it follows the looped run clip the whole 10 s" #f (assq-ref summary 'fell))
    (test-assert "10 s simulated" (>= (assq-ref summary 'seconds) 9.999))
    (test-assert "80-120% of the clip's travel" (<= 0.8 (assq-ref summary 'travel) 1.2))
    (test-equal "its fitness metadata is the replay's score" (meta-of c 'fitness) (humanoid-track-fitness run 1.0))
    (test-equal "replay gives the same fitness" (meta-of c 'fitness)
      (call-with-values (lambda () (replay (gallery-file "track-run.gp"))) (lambda (f r) f)))))

(test-group "The humanoid walk evolved from scratch (humanoid-steady-walk-task, #:mirror, seed 1, 500 x 50)"
  ;; docs/humanoid.md, "From scratch": issue 31's target, 10 m in 20 s without a fall.
  (let* ((c (read-controller (gallery-file "scratch-walk.gp")))
         (run (check-replay "scratch-walk.gp" humanoid-steady-walk-task 3928172404849833450 15.861051130548532))
         (summary (humanoid-walk-summary run)))
    (test-eq "it walks the 20 s without a fall" 'completed (run-exit-reason run))
    (test-assert "at least 10 m forward" (>= (assq-ref summary 'forward) 10.0))
    (test-assert "at least 30 touchdowns" (>= (assq-ref summary 'touchdowns) 30))
    (test-assert "at most 1 m of drift, heading within 15 degrees"
      (and (<= (assq-ref summary 'drift) 1.0) (<= (assq-ref summary 'max-heading) 15.0)))
    (test-assert "it is mirror-symmetric" (controller=? c (mirror-controller c)))
    (test-equal "replay gives its recorded fitness" (meta-of c 'fitness)
      (call-with-values (lambda () (replay (gallery-file "scratch-walk.gp"))) (lambda (f r) f)))))

(test-group "SIMBICON evolved under pushes (humanoid-walk-task with pushes, seed 1, 50 x 10)"
  (let* ((c (read-controller (gallery-file "simbicon-evolved.gp")))
         (task (controller-task c))
         (run (simulate c task)))
    (test-equal "simbicon-evolved.gp: trajectory hash" 14036113312411927478 (run-trajectory-hash run))
    (test-eq "it walks the 20 s under the pushes" 'completed (run-exit-reason run))
    (test-assert "further than the SIMBICON it was seeded with (19.19 m)"
      (> (vector-ref (run-final-position run) 2) 24.0))
    (test-equal "its fitness metadata is the replay's score" (meta-of c 'fitness) (humanoid-walk-fitness run 1.0))))

(test-exit "gallery")
