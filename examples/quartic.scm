;;; examples/quartic.scm: Koza's symbolic regression of x^4 + x^3 + x^2 + x (Koza 1992, 7.3),
;;; through the same GP engine as the motion controllers: the same breeding, limits and
;;; evolve loop, with an expression task instead of physics.
;;;
;;; 20 points in [-1, 1]; fitness is minus the sum of absolute errors (0 is perfect); Koza's
;;; function set + - * / (protected) with x as the only terminal. Runs several seeds and
;;; reports how many found the exact solution (every error below 1e-9).
;;;
;;;   build/bin/evomotion examples/quartic.scm [--runs N] [--pop N] [--generations N]
(use-modules (evomotion) (ice-9 getopt-long) (ice-9 format))

(define options
  (getopt-long (command-line) '((runs (value #t)) (pop (value #t)) (generations (value #t)))))
(define (number-option name default)
  (let ((v (option-ref options name #f))) (if v (string->number v) default)))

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

(define runs (number-option 'runs 5))
(define solved
  (let loop ((seed 1) (count 0))
    (if (> seed runs)
        count
        (let ((r (evolve quartic #:pop (number-option 'pop 500) #:generations (number-option 'generations 30)
                         #:seed seed #:max-size 60 #:init-max 5 #:progress #f
                         #:on-generation (lambda (entry) (and (> (assq-ref entry 'best) -1e-9) 'stop)))))
          (format #t "seed ~a: error ~,6f after ~a generations: ~a~%" seed (- (result-best-fitness r))
                  (+ 1 (result-generation r))
                  (genome->string (genome-simplify (controller-genome (result-best r) 'f))))
          (loop (+ seed 1) (if (solved? r) (+ count 1) count))))))
(format #t "exact solution found in ~a of ~a runs~%" solved runs)
