;;; bench/quartic.scm: Koza's quartic symbolic regression with evomotion, for bench/vs-deap.
;;;
;;; examples/quartic.scm with exactly the settings bench/quartic_deap.py gives DEAP (see
;;; bench/README.md, "vs-deap: how the comparison is made fair"):
;;;   target x^4 + x^3 + x^2 + x on 20 points evenly spaced in [-1, 1]
;;;   function set + - * / (protected), terminal x (no constants)
;;;   population 500, 50 generations (generation 0 and 49 bred ones), tournament 7,
;;;   crossover 0.9, mutation 0.1 (evomotion's: half subtree, half point), no elitism
;;;   ramped half-and-half over depths 3..7 (heights 2..6: a terminal has depth 1 here, height
;;;   0 in DEAP), depth limit 17 with the 10% buffer, i.e. at most depth 18 = height 17 (DEAP's
;;;   default), Koza's oversize policy (the parent is kept)
;;;   fitness: minus the sum of absolute errors; success: some individual evaluated in the run
;;;   hits all 20 points within 0.01
;;; Every run goes the full 50 generations (no early stop), as DEAP's eaSimple does.
;;;
;;;   build/bin/evomotion bench/quartic.scm [--runs N] [--first N] [--pop N] [--generations N]
(use-modules (evomotion) (srfi srfi-1) (ice-9 getopt-long) (ice-9 format) (system base compile))

(define options
  (getopt-long (command-line)
               '((runs (value #t)) (first (value #t)) (pop (value #t)) (generations (value #t)))))
(define (number-option name default)
  "The numeric command-line option NAME, or DEFAULT."
  (let ((v (option-ref options name #f))) (if v (string->number v) default)))

(define points (map (lambda (i) (- (* 2.0 (/ i 19)) 1)) (iota 20)))
(define (target x)
  "The quartic x^4 + x^3 + x^2 + x."
  (+ (* x x x x) (* x x x) (* x x) x))
;; The 20 cases, checked and converted once (not once per evaluation).
(define cases (make-fitness-cases (map list points) #:targets (map target points)))

;; Set when some individual of the current run hits all 20 points.
(define solved-this-run #f)

(define fitness
  ;; Compiled here (scripts are interpreted; evomotion's modules are compiled with
  ;; GUILE_AUTO_COMPILE=1, which bench/vs-deap sets): DEAP's fitness is Python bytecode too.
  ;; At optimization level 1 Guile's baseline compiler turns it straight into bytecode
  ;; without loading the optimizing (CPS) compiler, which at the default level cost each
  ;; process about 165 M instructions (0.04 s of CPU) for this one lambda; the bytecode's
  ;; arithmetic is the same (the same results; bench/README.md, "vs-deap").
  ;; controller-abs-error sums |value - target| over the cases in order, bit for bit the
  ;; Scheme loop (+ sum (abs (- v t))) from 0.0, and counts the hits (error <= 0.01).
  (compile
   '(lambda (controller phase)
      "Minus the sum of absolute errors of CONTROLLER's genome; notes a success (20 hits)."
      (call-with-values (lambda () (controller-abs-error controller 'f cases #:hit 0.01))
        (lambda (error hits)
          (when (= hits 20) (set! solved-this-run #t))
          ;; (- 0.0 error), not (- error): generic negation makes -0.0 of a perfect 0.0,
          ;; where the former Scheme loop's unboxed negation gave 0.0 - sum = 0.0.
          (- 0.0 error))))
   #:env (current-module) #:optimization-level 1))

(define quartic
  (make-expression-task #:inputs '(x) #:dofs '(f) #:operators '(+ - * /) #:constant-share 0
                        #:fitness fitness))

(define runs (number-option 'runs 20))
(define first-seed (number-option 'first 1))
(define start (get-internal-real-time))
(define solved
  (let loop ((seed first-seed) (count 0))
    (if (>= seed (+ first-seed runs))
        count
        (begin
          (set! solved-this-run #f)
          (let ((r (evolve quartic #:pop (number-option 'pop 500) #:generations (number-option 'generations 50)
                           #:seed seed #:tournament 7 #:crossover 0.9 #:mutation 0.1
                           #:limit 'depth #:max-size 17 #:oversize 'koza #:elitism 0
                           #:init-min 3 #:init-max 7 #:threads 1 #:progress #f)))
            (format (current-error-port) "evomotion seed ~a: best error ~,6f solved ~a mean size ~,1f~%"
                    seed (- (result-best-fitness r)) (if solved-this-run "yes" "no")
                    (assq-ref (last (result-history r)) 'mean-size))
            (force-output (current-error-port))  ; block-buffered when stderr is a file
            (loop (+ seed 1) (if solved-this-run (+ count 1) count)))))))
(define seconds (/ (- (get-internal-real-time) start) 1.0 internal-time-units-per-second))
(format #t "evomotion_runs: ~a runs~%" runs)
(format #t "evomotion_solved: ~a runs~%" solved)
(format #t "evomotion_success_rate: ~,1f %~%" (if (zero? runs) 0.0 (* 100.0 (/ solved runs))))
(format #t "evomotion_in_process_seconds: ~,2f s~%" seconds)
