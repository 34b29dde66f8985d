;;; Per-DOF ablation (ablate): each DOF's genome replaced by a constant (rest angle, mean
;;; value, first value), the variants simulated and scored; table and SVG bar chart.
(use-modules (srfi srfi-64) (srfi srfi-1) (srfi srfi-11) (ice-9 textual-ports) (evomotion) (harness))

(test-begin "ablation")

(define walker (read-controller (string-append (dirname (dirname (or (getenv "EVO_TEST_DATA") "tests/data")))
                                               "/examples/gallery/walker.gp")))
;; A short episode keeps the test fast (19 simulations); the gallery's table uses the full task.
(define task (task-with walk-task #:max-steps 600))

(define a (ablate walker task))

(define (score-of run)
  (let-values (((f terms) (score (task-fitness task) (task-style-points task) run 1.0))) f))

(define (z run) (- (vector-ref (run-final-position run) 2) (vector-ref (run-start-position run) 2)))

(test-group "the baseline is the controller's own run"
  (let ((run (simulate walker task)))
    (test-equal (score-of run) (assq-ref (ablation-baseline a) 'fitness))
    (test-equal (z run) (assq-ref (ablation-baseline a) 'distance))
    (test-equal (run-exit-reason run) (assq-ref (ablation-baseline a) 'exit))))

(test-group "one entry per DOF, in order"
  (test-equal (controller-dofs walker) (map (lambda (d) (assq-ref d 'dof)) (ablation-dofs a)))
  (test-equal (map (lambda (dof) (genome-intron-share (controller-genome walker dof))) (controller-dofs walker))
    (map (lambda (d) (assq-ref d 'intron-share)) (ablation-dofs a))))

(test-group "each variant is the run with that genome replaced by the constant"
  (let* ((traced (task-with task #:trace '("(output right-elbow)" (angle y right-elbow))))
         (run (simulate walker traced))
         (outputs (run-trace run "(output right-elbow)"))
         (d (find (lambda (d) (eq? (assq-ref d 'dof) 'right-elbow)) (ablation-dofs a))))
    (test-equal "the first value is the genome's value at step 0" (vector-ref outputs 0) (assq-ref d 'first-output))
    (test-equal "the mean is the mean over the run's steps"
      (/ (fold + 0.0 (vector->list outputs)) (vector-length outputs)) (assq-ref d 'mean-output))
    (test-equal "the rest angle is the joint's angle at step 0"
      (vector-ref (run-trace run '(angle y right-elbow)) 0) (assq-ref d 'rest-angle))
    (for-each
     (lambda (mode value)
       (let ((variant (simulate (controller-set-genome walker 'right-elbow
                                                       (string->genome (number->string value) (task-operators task)))
                                task)))
         (test-equal (format #f "~a: fitness" mode) (score-of variant) (assq-ref (assq-ref d mode) 'fitness))
         (test-equal (format #f "~a: distance" mode) (z variant) (assq-ref (assq-ref d mode) 'distance))))
     '(rest mean first)
     (list (assq-ref d 'rest-angle) (assq-ref d 'mean-output) (assq-ref d 'first-output)))))

(test-group "a genome whose value never changes ablates to itself"
  ;; left-shoulder-z of the walker simplifies to a constant: holding it at its first or
  ;; mean value changes nothing, while the rest angle does.
  (let ((d (find (lambda (d) (eq? (assq-ref d 'dof) 'left-shoulder-z)) (ablation-dofs a)))
        (b (ablation-baseline a)))
    (test-equal 1 (genome-size (genome-simplify (controller-genome walker 'left-shoulder-z))))
    (test-equal (assq-ref b 'distance) (assq-ref (assq-ref d 'first) 'distance))
    (test-equal (assq-ref b 'distance) (assq-ref (assq-ref d 'mean) 'distance))
    (test-assert (not (= (assq-ref b 'distance) (assq-ref (assq-ref d 'rest) 'distance))))))

(test-group "table and chart"
  (let ((table (ablation->table a)))
    (test-equal "a header, a rule, the controller and one row per DOF" 9
      (length (filter (lambda (l) (string-prefix? "|" l)) (string-split table #\newline))))
    (test-assert (string-contains table "| right-shoulder-y | 108 | 46% |")))
  (let ((file (temp-file "ablation.svg")))
    (test-equal file (plot-ablation a file))
    (let ((svg (call-with-input-file file get-string-all)))
      (test-assert (string-prefix? "<svg" svg))
      (test-equal "18 bars, 3 legend boxes and the background" 22
        (length (filter (lambda (l) (string-prefix? "<rect" l)) (string-split svg #\newline))))
      (test-assert (string-contains svg "introns 92%")))))

(test-group "errors"
  (test-equal 'wrong-type-arg (car (condition-of (lambda () (ablate 'walker task)))))
  (test-equal 'evomotion-usage-error
    (car (condition-of (lambda () (ablate walker (make-expression-task #:fitness (lambda (c p) 0)))))))
  (test-equal 'evomotion-usage-error (car (condition-of (lambda () (ablate walker task #:phase +nan.0)))))
  (test-equal 'evomotion-usage-error (car (condition-of (lambda () (plot-ablation a (temp-file "x.svg") #:measure 'speed)))))
  (test-equal 'wrong-type-arg (car (condition-of (lambda () (ablation->table '(1 2)))))))

(test-exit "ablation")
