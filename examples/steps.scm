;;; examples/steps.scm: a scene made of boxes alone, no C++: the Sims creature starts on a
;;; landing, walks up four 10 cm steps, then along a walkway with a 0.6 m gap whose floor is
;;; the ground plane: falling into the gap (touching the plane) ends the run as
;;; ground-contact, and the root passing the walkway's far end ends it as crossed.
;;;
;;;   build/bin/evomotion examples/steps.scm [--pop N] [--generations N] [--seed N]
;;;                                          [--max-steps N]
;;;                                          [--out DIR] [--overwrite | --resume] [--help]
(use-modules (evomotion) (ice-9 format) (srfi srfi-1))

(define options
  (script-options "steps.scm" "A scene of boxes: up four steps and over a gap."
                  '((pop "N" count 200 "population size")
                    (generations "N" count 15 "generations")
                    (seed "N" natural 1 "the run's seed")
                    (max-steps "N" count 2500 "simulation steps per episode"))
                  #:out "out/steps"))
(define out (script-out options))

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
  (make-task #:name 'steps-task #:scene scene #:max-steps (script-option options 'max-steps)))

(define result
  (script-evolve options task #:pop (script-option options 'pop) #:generations (script-option options 'generations)
                 #:seed (script-option options 'seed)))

(let ((run (result-best-run result)))
  (format #t "best fitness ~,4f: moved ~,3f m along +Z and ~,3f m up in ~a steps (~a)~%"
          (result-best-fitness result)
          (- (vector-ref (run-final-position run) 2) (vector-ref (run-start-position run) 2))
          (- (vector-ref (run-final-position run) 1) (vector-ref (run-start-position run) 1))
          (run-steps run) (run-exit-reason run)))
