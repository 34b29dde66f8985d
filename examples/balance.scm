;;; examples/balance.scm: the balance test (thesis 6.2). The creature starts on a 2 m wide
;;; beam 1 m above the plane and must move along it; touching the plane ends the run.
;;;
;;;   build/bin/evomotion examples/balance.scm [--pop N] [--generations N] [--seed N]
;;;                                            [--max-steps N] [--loose]
;;;                                            [--out DIR] [--overwrite | --resume] [--help]
;;; Add --loose for the thesis's "reduced constraints" variation (only ground contact).
;;; --out, --overwrite and --resume as in walk.scm (docs/scheme.md, "Example scripts").
(use-modules (evomotion) (ice-9 format))

(define options
  (script-options "balance.scm" "The balance test (thesis 6.2): move along a beam 1 m above the plane."
                  '((pop "N" count 200 "population size")
                    (generations "N" count 15 "generations")
                    (seed "N" natural 1 "the run's seed")
                    (max-steps "N" count 2500 "simulation steps per episode")
                    (loose #f flag #f "the thesis's reduced constraints: only ground contact ends a run"))
                  #:out "out/balance"))
(define out (script-out options))

(define task
  (task-with balance-task
             #:max-steps (script-option options 'max-steps)
             #:constraints (if (script-option options 'loose) '(ground-contact) 'all)))

(define result
  (script-evolve options task #:pop (script-option options 'pop) #:generations (script-option options 'generations)
                 #:seed (script-option options 'seed)))

(let ((run (result-best-run result)))
  (format #t "best fitness ~,4f: moved ~,3f m along the beam in ~a steps (~a)~%"
          (result-best-fitness result)
          (- (vector-ref (run-final-position run) 2) (vector-ref (run-start-position run) 2))
          (run-steps run) (run-exit-reason run)))
