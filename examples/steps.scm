;;; examples/steps.scm: a scene made of boxes alone, no C++: the Sims creature starts on a
;;; landing, walks up four 10 cm steps, then along a walkway with a 0.6 m gap whose floor is
;;; the ground plane: falling into the gap (touching the plane) ends the run as
;;; ground-contact, and the root passing the walkway's far end ends it as crossed.
;;;
;;;   build/bin/evomotion examples/steps.scm [--pop N] [--generations N] [--seed N]
;;;                                          [--max-steps N] [--out DIR]
(use-modules (evomotion) (ice-9 getopt-long) (ice-9 format) (srfi srfi-1))

(define options
  (getopt-long (command-line)
               '((pop (value #t)) (generations (value #t)) (seed (value #t))
                 (max-steps (value #t)) (out (value #t)))))
(define (number-option name default)
  (let ((v (option-ref options name #f))) (if v (string->number v) default)))
(define out (option-ref options 'out "out/steps"))

;; A landing 10 cm high that the creature starts on (#:floor: its lowest point on the
;; landing's top), four steps up, each 10 cm higher and 1 m deep, then a walkway at the top
;; step's height with a 0.6 m gap. Every box is a scene-box; the gap's floor is the plane.
(define rise 0.1)
(define (step k) ; step k's top is (k + 1) x rise high; the landing is step 0, from z = -2 to 1
  (let ((h (* (+ k 1) rise)) (from (if (= k 0) -2.0 (+ 1.0 (- k 1)))) (depth (if (= k 0) 3.0 1.0)))
    (scene-box (if (= k 0) 'landing 'step) (vector 6.0 h depth) (vector 0.0 (/ h 2) (+ from (/ depth 2))))))
(define top (* 5 rise))
(define scene
  (make-scene 'steps-and-gap
              #:floor rise
              #:boxes (append (map step (iota 5))
                              (list (scene-box 'walkway (vector 6.0 top 3.0) (vector 0.0 (/ top 2) 6.5))
                                    (scene-box 'walkway (vector 6.0 top 3.0) (vector 0.0 (/ top 2) 10.1))))
              #:endings (list (touch-ending 'ground 'ground-contact)
                              (pass-ending #(0.0 0.0 11.6) #(0.0 0.0 1.0) 'crossed))))

(define task
  (make-task #:name 'steps-task #:scene scene #:max-steps (number-option 'max-steps 2500)))

(define result
  (evolve task #:pop (number-option 'pop 200) #:generations (number-option 'generations 15)
          #:seed (number-option 'seed 1) #:out out))

(when (result-interrupted? result)
  (format #t "interrupted after generation ~a; not reporting a truncated run~%" (result-generation result))
  (exit 130))

(let ((run (result-best-run result)))
  (format #t "best fitness ~,4f: moved ~,3f m along +Z and ~,3f m up in ~a steps (~a)~%"
          (result-best-fitness result)
          (- (vector-ref (run-final-position run) 2) (vector-ref (run-start-position run) 2))
          (- (vector-ref (run-final-position run) 1) (vector-ref (run-start-position run) 1))
          (run-steps run) (run-exit-reason run)))
