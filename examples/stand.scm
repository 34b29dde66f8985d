;;; examples/stand.scm: a BVH figure learns to stay upright for 22.5 s while seeded random
;;; pushes hit its root (stand-task, docs/scheme.md "Tasks").
;;;
;;;   build/bin/evomotion examples/stand.scm --bvh FILE [--limits FILE] [--push N] [--interval S]
;;;                       [--push-seed N] [--pop N] [--generations N] [--seed N] [--max-steps N]
;;;                       [--threads N] [--out DIR] [--friction-model force-limit|coulomb]
;;;
;;; --friction-model: how the task's friction 1 bounds each contact (docs/sim.md, "Friction"):
;;; coulomb (the default, stand-task's: 1 times the contact's load, on which its feet hold) or
;;; force-limit (ODE's own, walk-task's: 1 N per contact and direction, on which a pushed
;;; figure slides; the gallery's first standing humanoid was evolved on it).
;;; E.g. --bvh ../shared/data/mocapbank-walk.bvh --limits tests/data/mocapbank-walk.limits.
;;; Generation 0 is seeded with the controller that holds the rest pose. Writes DIR/best.gp, best.bvh, stats.tsv and DIR/checkpoints/.
(use-modules (evomotion) (ice-9 getopt-long) (ice-9 format))

(define options
  (getopt-long (command-line)
               '((bvh (value #t)) (limits (value #t)) (push (value #t)) (interval (value #t))
                 (push-seed (value #t)) (pop (value #t)) (generations (value #t)) (seed (value #t))
                 (max-steps (value #t)) (threads (value #t)) (out (value #t)) (friction-model (value #t)))))

(define (number-option name default)
  (let ((v (option-ref options name #f)))
    (if v (string->number v) default)))

(define bvh (option-ref options 'bvh #f))
(unless bvh
  (format (current-error-port) "stand.scm: --bvh FILE is required~%")
  (exit 2))
(define out (option-ref options 'out "out/stand"))
(define friction-model (string->symbol (option-ref options 'friction-model "coulomb")))
(unless (memq friction-model '(force-limit coulomb))
  (format (current-error-port) "stand.scm: --friction-model expects force-limit or coulomb, not ~a~%" friction-model)
  (exit 2))
(define figure (bvh->creature bvh #:limits (option-ref options 'limits #f)))

(define task
  (task-with stand-task #:creature figure #:max-steps (number-option 'max-steps 2500) #:friction-model friction-model
             #:settings `((pushes ,(number-option 'push 40.0) ,(number-option 'interval 2.0))
                          (push-seed . ,(number-option 'push-seed 1)))))

(define (constant-controller value)
  (make-controller (map (lambda (dof) (cons dof (string->genome (number->string value) (task-operators task))))
                        (task-dofs task))
                   #:creature (task-creature-name task)))

;; Generation 0 starts from the controller that holds the rest pose (every genome 0, which
;; stands unpushed: docs/bvh.md); evolution adds the recovery from pushes.
(define hold (constant-controller 0))
(let ((run (simulate hold task)))
  (format #t "hold the rest pose: stood ~,2f s of ~,2f, ended ~a, replay hash ~a~%"
          (* 0.009 (run-steps run)) (* 0.009 (run-max-steps run)) (run-exit-reason run) (run-trajectory-hash run)))

(define result
  (evolve task
          #:seeds (list hold)
          #:pop (number-option 'pop 100)
          #:generations (number-option 'generations 10)
          #:seed (number-option 'seed 1)
          #:threads (number-option 'threads 0)
          #:checkpoint (string-append out "/checkpoints")
          #:out out))

(when (result-interrupted? result)
  (format #t "interrupted after generation ~a; not reporting a truncated run~%" (result-generation result))
  (exit 130))

(let ((run (result-best-run result)))
  (format #t "best fitness ~,4f: stood ~,2f s of ~,2f, ended ~a, replay hash ~a~%"
          (result-best-fitness result) (* 0.009 (run-steps run)) (* 0.009 (run-max-steps run))
          (run-exit-reason run) (run-trajectory-hash run)))
