;;; examples/balance.scm: the balance test (thesis 6.2). The creature starts on a 2 m wide
;;; beam 1 m above the plane and must move along it; touching the plane ends the run.
;;;
;;;   build/bin/evomotion examples/balance.scm [--pop N] [--generations N] [--seed N]
;;;                                            [--max-steps N] [--out DIR]
;;; Add --loose for the thesis's "reduced constraints" variation (only ground contact).
(use-modules (evomotion) (ice-9 getopt-long) (ice-9 format))

(define options
  (getopt-long (command-line)
               '((pop (value #t)) (generations (value #t)) (seed (value #t))
                 (max-steps (value #t)) (out (value #t)) (loose))))
(define (number-option name default)
  (let ((v (option-ref options name #f))) (if v (string->number v) default)))
(define out (option-ref options 'out "out/balance"))

(define task
  (task-with balance-task
             #:max-steps (number-option 'max-steps 2500)
             #:constraints (if (option-ref options 'loose #f) '(ground-contact) 'all)))

(define result
  (evolve task #:pop (number-option 'pop 200) #:generations (number-option 'generations 15)
          #:seed (number-option 'seed 1) #:out out))

;; Ctrl-C: outside the REPL the program has already exited (status 130) after the checkpoint;
;; loaded from the REPL, evolve returns the run so far, which is not a result to report.
(when (result-interrupted? result)
  (format #t "interrupted after generation ~a; not reporting a truncated run~%" (result-generation result))
  (exit 130))

(let ((run (result-best-run result)))
  (format #t "best fitness ~,4f: moved ~,3f m along the beam in ~a steps (~a)~%"
          (result-best-fitness result)
          (- (vector-ref (run-final-position run) 2) (vector-ref (run-start-position run) 2))
          (run-steps run) (run-exit-reason run)))
