;;; bench/solvers.scm: the five-box creature's step under dWorldStep and under QuickStep at
;;; several iteration counts (issue 39 part 2; docs/sim.md, "QuickStep for the five-box
;;; creature"): the cost of a step and whether evolved controllers still do what they did.
;;;
;;;   build/bin/evomotion bench/solvers.scm [--reps N] [--iterations "10 20 40"]
;;;
;;; The controllers are the bests of the committed 500 x 50 runs, each replayed on the task its
;;; file records: docs/data/thesis/koza-1..5 (thesis-walk-task, infinite friction) and
;;; docs/data/issue-33/walk-1..5 (walk-task, Coulomb friction 1). Each repetition runs every
;;; controller once under each solver, the solvers in an order that alternates between
;;; repetitions; the cost is the process's CPU time over the steps run, so a controller whose
;;; run ends early under a solver costs it fewer steps, not less per step. Prints `name: value
;;; unit` lines: per solver the CPU us a step (median, min, max over the repetitions), the
;;; within-repetition ratio to dWorldStep's, and against dWorldStep's runs how many
;;; controllers end the same way (the same exit reason and final Z within 0.1 m) and the mean
;;; absolute change of final Z.
(use-modules (evomotion) (ice-9 getopt-long) (ice-9 format) (srfi srfi-1))

(define options (getopt-long (command-line) '((reps (value #t)) (iterations (value #t)))))
(define reps (let ((v (option-ref options 'reps "3"))) (string->number v)))
(define iterations
  (map string->number (string-split (option-ref options 'iterations "10 20 40") #\space)))
(unless (and (exact-integer? reps) (positive? reps))
  (format (current-error-port) "bench/solvers.scm: --reps expects a positive integer~%") (exit 2))
(unless (every (lambda (n) (and (exact-integer? n) (<= 1 n 1000))) iterations)
  (format (current-error-port) "bench/solvers.scm: --iterations expects integers in 1..1000~%") (exit 2))

(define root (dirname (dirname (current-filename))))
(define files
  (append (map (lambda (s) (format #f "~a/docs/data/thesis/koza-~a/best.gp" root s)) (iota 5 1))
          (map (lambda (s) (format #f "~a/docs/data/issue-33/walk-~a/best.gp" root s)) (iota 5 1))))
(define controllers (map read-controller files))
(define base-tasks (map controller-task controllers))
(define solvers (cons 'step (map (lambda (n) `(quickstep ,n)) iterations)))
(define (solver-name s) (if (eq? s 'step) "step" (format #f "quickstep_~a" (cadr s))))

(define (run-all solver)
  "Every controller once under SOLVER: (cpu-seconds steps runs)."
  (let* ((t0 (get-internal-run-time))
         (runs (map (lambda (c task) (simulate c (task-with task #:solver solver))) controllers base-tasks))
         (cpu (/ (- (get-internal-run-time) t0) 1.0 internal-time-units-per-second)))
    (list cpu (apply + (map run-steps runs)) runs)))

(define (median xs) (let ((v (list->vector (sort xs <))) (n (length xs)))
                      (if (odd? n) (vector-ref v (quotient n 2))
                          (/ (+ (vector-ref v (- (quotient n 2) 1)) (vector-ref v (quotient n 2))) 2.0))))

;; results: solver -> list of (us-per-step . runs), one per repetition
(define results (map (lambda (s) (cons s '())) solvers))
(do ((rep 0 (+ rep 1))) ((= rep reps))
  (for-each (lambda (s)
              (let* ((r (run-all s)) (us (/ (* 1e6 (car r)) (cadr r))))
                (set-cdr! (assoc s results) (cons (cons us (caddr r)) (cdr (assoc s results))))))
            (if (even? rep) solvers (reverse solvers))))

(define step-reps (reverse (cdr (assoc 'step results))))
(define step-runs (cdar step-reps))
(format #t "controllers: ~a controllers~%" (length controllers))
(format #t "reps: ~a reps~%" reps)
(for-each
 (lambda (s)
   (let* ((rs (reverse (cdr (assoc s results)))) (us (map car rs)) (name (solver-name s)))
     (format #t "~a_us_per_step_median: ~,2f us~%~a_us_per_step_min: ~,2f us~%~a_us_per_step_max: ~,2f us~%~a_us_per_step_reps: ~a reps~%"
             name (median us) name (apply min us) name (apply max us) name reps)
     (unless (eq? s 'step)
       (let* ((ratios (map (lambda (r b) (/ (car r) (car b))) rs step-reps))
              (runs (cdar rs))
              (same (count (lambda (a b) (and (eq? (run-exit-reason a) (run-exit-reason b))
                                              (< (abs (- (vector-ref (run-final-position a) 2)
                                                         (vector-ref (run-final-position b) 2))) 0.1)))
                           runs step-runs))
              (dz (/ (apply + (map (lambda (a b) (abs (- (vector-ref (run-final-position a) 2)
                                                         (vector-ref (run-final-position b) 2))))
                                   runs step-runs))
                     (length runs))))
         (format #t "~a_cost_over_step_median: ~,3f x~%~a_cost_over_step_min: ~,3f x~%~a_cost_over_step_max: ~,3f x~%~a_cost_over_step_reps: ~a reps~%"
                 name (median ratios) name (apply min ratios) name (apply max ratios) name reps)
         (format #t "~a_same_outcome_as_step: ~a controllers~%~a_mean_abs_final_z_change: ~,3f m~%"
                 name same name dz)))))
 solvers)
(format #t "step_mean_final_z: ~,3f m~%"
        (/ (apply + (map (lambda (r) (vector-ref (run-final-position r) 2)) step-runs)) (length step-runs)))
