;;; examples/gallery/friction.scm: replays the gallery's walker, standing humanoid and tracking
;;; humanoid on their tasks under each friction model (docs/sim.md, "Friction"): ODE's force
;;; limit (friction 1: at most 1 N per contact and friction direction), which the walker was
;;; evolved under (walk-task's), and Coulomb friction 1 (task setting friction-model), which the
;;; humanoids were evolved under (stand-task's and track-task's). For each: the steps it lasts,
;;; how it ends, how far its root travels over the ground, and the replay hash.
;;;
;;;   build/bin/evomotion examples/gallery/friction.scm
(use-modules (evomotion) (ice-9 format))

(define here (dirname (canonicalize-path (car (command-line)))))
(load (string-append here "/track-task.scm"))
(load (string-append here "/stand-task.scm"))

(define (travel run)
  (let ((a (run-start-position run)) (b (run-final-position run)))
    (sqrt (+ (expt (- (vector-ref b 0) (vector-ref a 0)) 2) (expt (- (vector-ref b 2) (vector-ref a 2)) 2)))))

(define (show name file task)
  (let ((controller (read-controller (string-append here "/" file))))
    (for-each (lambda (model)
                (let ((r (simulate controller (task-with task #:friction-model model))))
                  (format #t "~a, ~a: ~a of ~a steps, ~a, root travel ~,3f m, replay hash ~a~%"
                          name model (run-steps r) (run-max-steps r) (run-exit-reason r) (travel r)
                          (run-trajectory-hash r))))
              '(force-limit coulomb))))

(show "walker" "walker.gp" walk-task)
(show "stand" "stand.gp" humanoid-stand-task)
(show "track" "track.gp" humanoid-track-task)
