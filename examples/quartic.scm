;;; examples/quartic.scm: Koza's symbolic regression of x^4 + x^3 + x^2 + x (Koza 1992, 7.3),
;;; through the same GP engine as the motion controllers: the same breeding, limits and
;;; evolve loop, with an expression task instead of physics.
;;;
;;; 20 points in [-1, 1]; fitness is minus the sum of absolute errors (0 is perfect); Koza's
;;; function set + - * / (protected) with x as the only terminal. Runs several seeds and
;;; reports how many found the exact solution (every error below 1e-9).
;;;
;;;   build/bin/evomotion examples/quartic.scm [--runs N] [--pop N] [--generations N]
;;;                       [--out DIR] [--overwrite | --resume] [--help]
;;; Run K writes its files and checkpoints into DIR/seed-K/ (default out/quartic); --resume and
;;; --overwrite as in walk.scm.
(use-modules (evomotion) (ice-9 format))

(define options
  (script-options "quartic.scm" "Koza's symbolic regression of x^4 + x^3 + x^2 + x, over several seeds."
                  '((runs "N" count 5 "runs (seeds 1 .. N)")
                    (pop "N" count 500 "population size")
                    (generations "N" count 30 "generations at most (a run stops once exact)"))
                  #:out "out/quartic"))

(define points (map (lambda (i) (- (* 2.0 (/ i 19)) 1)) (iota 20)))
(define (target x) (+ (* x x x x) (* x x x) (* x x) x))

(define (total-error controller)
  (let ((g (controller-genome controller 'f)))
    (apply + (map (lambda (x) (abs (- (genome-eval g (list x)) (target x)))) points))))

(define quartic
  (make-expression-task #:name 'quartic #:inputs '(x) #:dofs '(f) #:operators '(+ - * /)
                        #:constant-share 0
                        #:fitness (lambda (controller phase) (- (total-error controller)))))

(define (solved? result) (< (- (result-best-fitness result)) 1e-9))

(define runs (script-option options 'runs))
(define solved
  (let loop ((seed 1) (count 0))
    (if (> seed runs)
        count
        (let ((r (script-evolve options quartic #:name (format #f "seed-~a" seed)
                                #:pop (script-option options 'pop) #:generations (script-option options 'generations)
                                #:seed seed #:max-size 60 #:init-max 5 #:progress #f
                         #:on-generation (lambda (entry) (and (> (assq-ref entry 'best) -1e-9) 'stop)))))
          (format #t "seed ~a: error ~,6f after ~a generations: ~a~%" seed (- (result-best-fitness r))
                  (+ 1 (result-generation r))
                  (genome->string (genome-simplify (controller-genome (result-best r) 'f))))
          (loop (+ seed 1) (if (solved? r) (+ count 1) count))))))
(format #t "exact solution found in ~a of ~a runs~%" solved runs)
