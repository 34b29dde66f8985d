;;; examples/stand.scm: a BVH figure learns to stay upright for 22.5 s while seeded random
;;; pushes hit its root (stand-task, docs/scheme.md "Tasks").
;;;
;;;   build/bin/evomotion examples/stand.scm [--bvh FILE [--limits FILE]] [--push N] [--interval S]
;;;                       [--push-seed N] [--pop N] [--generations N] [--seed N] [--max-steps N]
;;;                       [--threads N] [--friction-model force-limit|coulomb]
;;;                       [--out DIR] [--overwrite | --resume] [--help]
;;;
;;; --friction-model: how the task's friction 1 bounds each contact (docs/sim.md, "Friction"):
;;; coulomb (the default, stand-task's: 1 times the contact's load, on which its feet hold) or
;;; force-limit (ODE's own, walk-task's: 1 N per contact and direction, on which a pushed
;;; figure slides; the gallery's first standing humanoid was evolved on it).
;;; Without --bvh the figure is that of the mocap walk evomotion ships, with its walking limits
;;; unless --limits names others (data/mocap/mocapbank-walk.bvh and mocapbank-walk.limits;
;;; share/evomotion/mocap once installed).
;;; Generation 0 is seeded with the controller that holds the rest pose. Writes DIR (default
;;; out/stand): best.gp, best.bvh, report.html, stats.tsv, ... and DIR/checkpoints/; --resume
;;; and --overwrite as in walk.scm.
(use-modules (evomotion) (ice-9 format))

(define options
  (script-options "stand.scm" "A BVH figure learns to stay upright under seeded pushes (stand-task)."
                  '((bvh "FILE" string #f "the figure's BVH file (default: the mocap walk evomotion ships)")
                    (limits "FILE" string #f "its limits sidecar (default with the shipped clip: mocapbank-walk.limits)")
                    (push "N" real 40.0 "push force, newtons")
                    (interval "S" positive 2.0 "seconds between pushes")
                    (push-seed "N" natural 1 "the pushes' seed")
                    (pop "N" count 100 "population size")
                    (generations "N" count 10 "generations")
                    (seed "N" natural 1 "the run's seed")
                    (max-steps "N" count 2500 "simulation steps per episode")
                    (threads "N" natural 0 "simulation threads (0: one per core)")
                    (friction-model "MODEL" (force-limit coulomb) coulomb "how friction 1 bounds each contact"))
                  #:out "out/stand"))

(define bvh (script-option options 'bvh))
(define out (script-out options))
(define friction-model (script-option options 'friction-model))
(define figure
  (if bvh
      (bvh->creature bvh #:limits (script-option options 'limits))
      (bvh->creature (evomotion-data-file "mocap/mocapbank-walk.bvh")
                     #:limits (or (script-option options 'limits) (evomotion-data-file "mocap/mocapbank-walk.limits")))))

(define task
  (task-with stand-task #:creature figure #:max-steps (script-option options 'max-steps) #:friction-model friction-model
             #:settings `((pushes ,(script-option options 'push) ,(script-option options 'interval))
                          (push-seed . ,(script-option options 'push-seed)))))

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
  (script-evolve options task
                 #:seeds (list hold)
                 #:pop (script-option options 'pop)
                 #:generations (script-option options 'generations)
                 #:seed (script-option options 'seed)
                 #:threads (script-option options 'threads)))

(let ((run (result-best-run result)))
  (format #t "best fitness ~,4f: stood ~,2f s of ~,2f, ended ~a, replay hash ~a~%"
          (result-best-fitness result) (* 0.009 (run-steps run)) (* 0.009 (run-max-steps run))
          (run-exit-reason run) (run-trajectory-hash run)))
