;;; examples/custom-fitness.scm: a fitness written in Scheme, with its own style points.
;;;
;;; The base fitness rewards distance along +Z; three style points, each a named penalty
;;; (lambda (run) ...), are phased in by Gritz's factor: staying upright, not wasting motor
;;; energy, and keeping the arms off the ground. Each term of the best individual is logged
;;; per generation (result-history, stats.tsv).
;;;
;;;   build/bin/evomotion examples/custom-fitness.scm [--pop N] [--generations N] [--out DIR]
(use-modules (evomotion) (ice-9 getopt-long) (ice-9 format))

(define options
  (getopt-long (command-line) '((pop (value #t)) (generations (value #t)) (out (value #t)))))
(define (number-option name default)
  (let ((v (option-ref options name #f))) (if v (string->number v) default)))
(define out (option-ref options 'out "out/custom-fitness"))

(define (distance run phase)
  "Metres moved along +Z; a failed run scores 0."
  (if (run-failed? run)
      0
      (- (vector-ref (run-final-position run) 2) (vector-ref (run-start-position run) 2))))

(define style-points
  `((upright . ,(lambda (run) (- (run-min-up run) 1)))            ; 0 when always upright
    (energy . ,(lambda (run) (- (min 1 (/ (run-energy run) 500))))) ; up to -1 for 500 J
    (arms-down . ,(lambda (run)                                     ; steps with arm contact
                    (- (/ (apply + (cdr (run-ground-contacts run)))
                          (* 4.0 (max 1 (run-steps run)))))))))

(define task
  (make-task #:name 'custom-walk #:max-steps 1500 #:fitness distance #:style-points style-points))

(define result
  (evolve task #:pop (number-option 'pop 150) #:generations (number-option 'generations 10)
          #:out out))

;; Ctrl-C: outside the REPL the program has already exited (status 130) after the checkpoint;
;; loaded from the REPL, evolve returns the run so far, which is not a result to report.
(when (result-interrupted? result)
  (format #t "interrupted after generation ~a; not reporting a truncated run~%" (result-generation result))
  (exit 130))

(format #t "best: ~,4f; its style points in the last generation: ~a~%"
        (result-best-fitness result) (result-best-terms result))
