;;; examples/experiments/deepmimic-open-loop.scm: how long DeepMimic's humanoid follows its walk
;;; and run clips open loop (docs/deepmimic.md, "Open loop"): residual control with every
;;; correction 0 (the clip's angles as PD targets), started at four points of the clip, at rest
;;; or with the clip's velocities (task settings clip-start and clip-velocities). Coulomb
;;; friction 1, track-task's constraints (off-clip at 0.15 of the standing height).
;;;
;;;   build/bin/evomotion examples/experiments/deepmimic-open-loop.scm
;;;
;;; Prints one Markdown row per clip, start and velocity setting. Deterministic: no seed.
(use-modules (evomotion) (ice-9 format))

(define (zero task)
  "The all-zero correction: under residual control, the clip itself."
  (make-controller (map (lambda (d) (cons d (string->genome "0" (task-operators task)))) (task-dofs task))
                   #:creature (task-creature-name task)))

(format #t "| clip | start (s) | velocities | lasted (s) | exit | pose error (rad) | root error (m) | track-fitness |~%")
(format #t "|---|---|---|---|---|---|---|---|~%")
(for-each
 (lambda (clip)
   (let ((base (track-task (evomotion-data-file (string-append "deepmimic/" clip ".txt")) #:seconds 20 #:residual #t)))
     (for-each
      (lambda (start)
        (for-each
         (lambda (velocities)
           (let* ((task (task-with base #:clip-start start #:clip-velocities velocities))
                  (run (simulate (zero task) task)))
             (format #t "| ~a | ~,1f | ~a | ~,2f | ~a | ~,3f | ~,3f | ~,3f |~%"
                     clip start (if velocities "clip's" "rest") (* 0.009 (run-steps run)) (run-exit-reason run)
                     (run-pose-error run) (run-root-error run) (track-fitness run 1))))
         '(#f #t)))
      '(0.0 0.3 0.6 0.9))))
 '("humanoid3d_walk" "humanoid3d_run"))
