;;; examples/hand-seed.scm: read an evolved controller, edit one genome by hand, save it, and
;;; seed a new run with the edited controller.
;;;
;;;   build/bin/evomotion examples/hand-seed.scm [--pop N] [--generations N]
;;;                       [--out DIR] [--overwrite | --resume] [--help]
;;; --resume continues the seeded run (the short first run is repeated: it is not checkpointed).
(use-modules (evomotion) (ice-9 format))

(define options
  (script-options "hand-seed.scm" "Edit an evolved controller by hand and seed a new run with it."
                  '((pop "N" count 100 "population size")
                    (generations "N" count 8 "generations of the seeded run"))
                  #:out "out/hand-seed"))
(define out (script-out options))
(define task (task-with walk-task #:max-steps 1500))

;; A short run gives a controller to start from (or read one: (read-controller "best.gp")).
(define first-run (evolve task #:pop (script-option options 'pop) #:generations 3 #:seed 7 #:progress #f))
(unless (result-best first-run)   ; interrupted (in the REPL) before generation 0 finished
  (format #t "interrupted before the first run had a best; stopping~%")
  (exit 130))
(define evolved (result-best first-run))

;; Swing both shoulders with a hand-written oscillator on the time input (seconds): a square
;; wave between -0.8 and 0.8 rad, switching every 1.05 s (the sign of sin(3 time)).
(define swing (string->genome "(iflz (sin (* 3 time)) -0.8 0.8)"))
(define edited (controller-set-genome (controller-set-genome evolved 'left-shoulder-y swing)
                                      'right-shoulder-y swing))
(ensure-directory out)
(write-controller edited (string-append out "/seed.gp") #:meta '((note . hand-edited)))
(format #t "edited seed: ~a~%" (genome->string (controller-genome edited 'left-shoulder-y)))
(format #t "seed fitness: ~,4f~%" (default-fitness (simulate edited task) 1.0))

;; Seed a new run: the read-back file enters generation 0 next to random individuals.
(define result
  (script-evolve options task #:pop (script-option options 'pop) #:generations (script-option options 'generations)
                 #:seeds (list (read-controller (string-append out "/seed.gp")))))
(format #t "seeded run's best: ~,4f~%" (result-best-fitness result))
