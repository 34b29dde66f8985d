;;; examples/custom-fitness.scm: a fitness written in Scheme, with its own style points.
;;;
;;; The base fitness rewards distance along +Z; three style points, each a named penalty
;;; (lambda (run) ...), are phased in by Gritz's factor: staying upright, not wasting motor
;;; energy, and keeping the arms off the ground. Each term of the best individual is logged
;;; per generation (result-history, stats.tsv).
;;;
;;;   build/bin/evomotion examples/custom-fitness.scm [--pop N] [--generations N]
;;;                       [--out DIR] [--overwrite | --resume] [--help]
(use-modules (evomotion) (ice-9 format))

(define options
  (script-options "custom-fitness.scm" "A fitness written in Scheme, with its own style points."
                  '((pop "N" count 150 "population size")
                    (generations "N" count 10 "generations"))
                  #:out "out/custom-fitness"))
(define out (script-out options))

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
  (script-evolve options task #:pop (script-option options 'pop) #:generations (script-option options 'generations)))

(format #t "best: ~,4f; its style points in the last generation: ~a~%"
        (result-best-fitness result) (result-best-terms result))
