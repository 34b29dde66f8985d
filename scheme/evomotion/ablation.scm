;;; (evomotion ablation): which joints does a gait use? Per-DOF ablation of a controller.
;;;
;;;   (define a (ablate walker walk-task))
;;;   (display (ablation->table a))          ; a Markdown table
;;;   (plot-ablation a "ablation.svg")       ; a grouped bar chart of the distances
;;;
;;; For each DOF, the controller is run with that DOF's genome replaced by a constant genome
;;; three ways: its rest angle (the joint's angle at step 0 of the original run), the mean of
;;; the genome's values over the original run, and the genome's first value (frozen); every
;;; other DOF keeps its genome. Each variant is simulated on the task (deterministic, like
;;; every run) and scored with the task's fitness and style points at #:phase; its distance
;;; is the root's displacement along +Z. See docs/laboratory.md, "Per-DOF ablation".
(define-module (evomotion ablation)
  #:use-module (evomotion primitives)
  #:use-module (evomotion errors)
  #:use-module (evomotion operators)
  #:use-module (evomotion genomes)
  #:use-module (evomotion controllers)
  #:use-module (evomotion runs)
  #:use-module (evomotion fitness)
  #:use-module (evomotion tasks)
  #:use-module (evomotion creatures)
  #:use-module (evomotion markup)
  #:use-module (srfi srfi-1)
  #:use-module (srfi srfi-11)
  #:use-module (ice-9 format)
  #:export (ablate
            ablation?
            ablation-baseline
            ablation-dofs
            ablation-modes
            ablation->table
            plot-ablation))

(define ablation-modes
  ;; The replacements, in table order.
  '(rest mean first))

(define (distance run)
  "The root's displacement along +Z over RUN."
  (- (vector-ref (run-final-position run) 2) (vector-ref (run-start-position run) 2)))

(define (run-score task run phase)
  "RUN's fitness on TASK at PHASE (the task's fitness plus its phased style points)."
  (let-values (((f terms) (score-named "ablate" "a controller (whole or ablated)"
                                       (task-fitness task) (task-style-points task) run phase)))
    (exact->inexact f)))

(define (outcome task run phase)
  `((fitness . ,(run-score task run phase)) (distance . ,(distance run))
    (exit . ,(run-exit-reason run)) (steps . ,(run-steps run))))

(define (angle-input task d)
  "The input name of DOF number D's joint angle (interp's slot 1 + 3 * bodies + D)."
  (let* ((inputs (operator-set-inputs (task-operators task)))
         (slot (+ 1 (* 3 (length (creature-bodies (task-creature task)))) d)))
    (unless (and (< slot (length inputs)) (pair? (list-ref inputs slot)) (eq? (car (list-ref inputs slot)) 'angle))
      (raise-usage-error "ablate" "the task's creature has no joint-angle input for DOF ~a" d))
    (list-ref inputs slot)))

(define (mean v)
  "The mean of the vector V of flonums, summed in order from 0.0."
  (let loop ((i 0) (s 0.0))
    (if (= i (vector-length v)) (/ s (vector-length v)) (loop (+ i 1) (+ s (vector-ref v i))))))

(define (constant-genome value ops)
  "The genome of the single constant VALUE (a flonum) over OPS. Guile prints the shortest text
that reads back to VALUE, so the constant is VALUE bit for bit."
  (string->genome (number->string value) ops))

(define (ablation? obj)
  "True if OBJ is what ablate returns."
  (and (pair? obj) (eq? (car obj) 'ablation)))

(define (ablation-baseline a)
  "The original controller's outcome: ((fitness . F) (distance . D) (exit . REASON) (steps . N))."
  (require-argument "ablation-baseline" (ablation? a) "the argument must be an ablation (of ablate)" a)
  (assq-ref (cdr a) 'baseline))

(define (ablation-dofs a)
  "One alist per DOF: (dof . NAME), (intron-share . S) (the share of its genome's nodes
genome-simplify removes), (size . NODES), (rest-angle . A), (mean-output . M),
(first-output . F), and (rest . OUTCOME), (mean . OUTCOME), (first . OUTCOME), each OUTCOME
as ablation-baseline's."
  (require-argument "ablation-dofs" (ablation? a) "the argument must be an ablation (of ablate)" a)
  (assq-ref (cdr a) 'dofs))

(define*/checked (ablate controller task #:key (phase 1.0))
  "Per-DOF ablation of CONTROLLER on the simulation TASK: for each DOF, the fitness (the task's
fitness and style points at #:phase, 1.0 by default: style points in full) and the distance
(the root's displacement along +Z) when that DOF's genome is replaced by a constant: its rest
angle (the joint angle at step 0), the mean of its values over the original run, or its first
value (frozen). Returns an ablation (see ablation-baseline, ablation-dofs, ablation->table,
plot-ablation), with the intron share of each DOF's genome. Costs 1 + 3 * DOFs simulations."
  (unless (controller? controller)
    (throw 'wrong-type-arg "ablate" "Wrong type argument in position ~A (expecting ~A): ~S"
           (list 1 "controller" controller) (list controller)))
  (unless (and (task? task) (task-def task))
    (raise-usage-error "ablate" "needs a simulation task, not ~s" task))
  (unless (equal? (controller-dofs controller) (task-dofs task))
    (raise-usage-error "ablate" "the controller's DOFs ~s differ from the task's ~s"
                       (controller-dofs controller) (task-dofs task)))
  (unless (operator-set=? (controller-operators controller) (task-operators task))
    (raise-usage-error "ablate" "the controller's operator set differs from the task's"))
  (unless (and (real? phase) (not (nan? phase)) (not (inf? phase)))
    (raise-usage-error "ablate" "#:phase must be a finite real, not ~s" phase))
  (let* ((dofs (controller-dofs controller))
         (ops (task-operators task))
         (channels (append-map (lambda (d i) (list (format #f "(output ~a)" d) (angle-input task i)))
                               dofs (iota (length dofs))))
         (traced (task-with task #:trace channels))
         (base-run (simulate controller traced))
         (base (outcome task base-run phase))
         (variant (lambda (dof value)
                    (outcome task (simulate (controller-set-genome controller dof (constant-genome value ops)) task)
                             phase))))
    (list 'ablation
          (cons 'baseline base)
          (cons 'dofs
                (map (lambda (dof i)
                       (let* ((outputs (run-trace base-run (format #f "(output ~a)" dof)))
                              (angles (run-trace base-run (angle-input task i)))
                              (rest (vector-ref angles 0))
                              (m (mean outputs))
                              (first (vector-ref outputs 0))
                              (genome (controller-genome controller dof)))
                         `((dof . ,dof)
                           (intron-share . ,(genome-intron-share genome))
                           (size . ,(genome-size genome))
                           (rest-angle . ,rest) (mean-output . ,m) (first-output . ,first)
                           (rest . ,(variant dof rest))
                           (mean . ,(variant dof m))
                           (first . ,(variant dof first)))))
                     dofs (iota (length dofs)))))))

(define (check-ablation subr a)
  (unless (ablation? a)
    (throw 'wrong-type-arg subr "Wrong type argument in position ~A (expecting ~A): ~S"
           (list 1 "ablation" a) (list a))))

(define (ablation->table a)
  "A Markdown table of ablation A: one row per DOF with its size and intron share, and the
fitness and distance with the DOF held at its rest angle, at its mean value and frozen at its
first value; a first row for the original controller."
  (check-ablation "ablation->table" a)
  (let ((b (ablation-baseline a)))
    (call-with-output-string
      (lambda (port)
        (format port "| DOF | nodes | introns | rest angle: fitness, distance | mean value: fitness, distance | first value: fitness, distance |~%")
        (format port "|---|---:|---:|---:|---:|---:|~%")
        (format port "| (none: the controller) | | | ~,3f, ~,2f m | | |~%" (assq-ref b 'fitness) (assq-ref b 'distance))
        (for-each
         (lambda (d)
           (define (cell mode value)
             (let ((o (assq-ref d mode)))
               (format #f "~,3f, ~,2f m~a (at ~,3f)" (assq-ref o 'fitness) (assq-ref o 'distance)
                       (if (eq? (assq-ref o 'exit) 'completed) "" (format #f " [~a]" (assq-ref o 'exit)))
                       value)))
           (format port "| ~a | ~a | ~a% | ~a | ~a | ~a |~%" (assq-ref d 'dof) (assq-ref d 'size)
                   (percent (assq-ref d 'intron-share))
                   (cell 'rest (assq-ref d 'rest-angle)) (cell 'mean (assq-ref d 'mean-output))
                   (cell 'first (assq-ref d 'first-output))))
         (ablation-dofs a))))))

(define (percent share)
  "SHARE (0 to 1) as a whole-number percentage."
  (inexact->exact (round (* 100 share))))

(define*/checked (plot-ablation a file #:key (measure 'distance) (width 800) (height 420) (title #f))
  "Write a grouped bar chart of ablation A to FILE as SVG (atomically): per DOF, three bars
(rest angle, mean value, first value) of #:measure ('distance or 'fitness), with the original
controller's value as a dashed line, and each DOF's intron share under its name. Returns FILE."
  (check-ablation "plot-ablation" a)
  (unless (memq measure '(distance fitness))
    (raise-usage-error "plot-ablation" "#:measure must be 'distance or 'fitness, not ~s" measure))
  (unless (string? file)
    (throw 'wrong-type-arg "plot-ablation" "Wrong type argument in position ~A (expecting ~A): ~S"
           (list 2 "file name" file) (list file)))
  (unless (and (integer? width) (integer? height) (>= width 200) (>= height 150))
    (raise-usage-error "plot-ablation" "#:width and #:height must be integers of at least 200 and 150"))
  (let* ((dofs (ablation-dofs a))
         (base (assq-ref (ablation-baseline a) measure))
         (values (append-map (lambda (d) (map (lambda (m) (assq-ref (assq-ref d m) measure)) ablation-modes)) dofs))
         (lo (min 0.0 base (apply min values)))
         (hi (max 0.0 base (apply max values)))
         (hi (if (= hi lo) (+ lo 1.0) hi))
         (left 60) (right 20) (top 40) (bottom 70)
         (plot-w (- width left right)) (plot-h (- height top bottom))
         (y (lambda (v) (+ top (* plot-h (/ (- hi v) (- hi lo))))))
         (group-w (/ plot-w (length dofs)))
         (bar-w (/ group-w 4))
         (colours '("#4e79a7" "#f28e2b" "#59a14f"))
         (labels '("rest angle" "mean value" "first value"))
         (svg
          (call-with-output-string
            (lambda (port)
              (format port "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"~a\" height=\"~a\" viewBox=\"0 0 ~a ~a\" font-family=\"sans-serif\" font-size=\"12\">~%"
                      width height width height)
              (format port "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>~%")
              (format port "<text x=\"~a\" y=\"20\" font-size=\"14\">~a</text>~%" left
                      (markup (or title (format #f "per-DOF ablation: ~a (dashed: the controller, ~,2f)" measure base))))
              ;; axis and ticks
              (format port "<line x1=\"~a\" y1=\"~a\" x2=\"~a\" y2=\"~a\" stroke=\"black\"/>~%" left top left (+ top plot-h))
              (for-each (lambda (k)
                          (let* ((v (+ lo (* k (/ (- hi lo) 4)))) (yy (y v)))
                            (format port "<line x1=\"~a\" y1=\"~,1f\" x2=\"~a\" y2=\"~,1f\" stroke=\"#ddd\"/>~%" left yy (+ left plot-w) yy)
                            (format port "<text x=\"~a\" y=\"~,1f\" text-anchor=\"end\">~,2f</text>~%" (- left 4) (+ yy 4) v)))
                        (iota 5))
              (format port "<line x1=\"~a\" y1=\"~,1f\" x2=\"~a\" y2=\"~,1f\" stroke=\"black\"/>~%" left (y 0.0) (+ left plot-w) (y 0.0))
              (for-each
               (lambda (d i)
                 (let ((x0 (+ left (* i group-w) (/ bar-w 2))))
                   (for-each
                    (lambda (m j colour)
                      (let* ((v (assq-ref (assq-ref d m) measure))
                             (y1 (min (y v) (y 0.0))) (h (abs (- (y v) (y 0.0)))))
                        (format port "<rect x=\"~,1f\" y=\"~,1f\" width=\"~,1f\" height=\"~,1f\" fill=\"~a\"><title>~a ~a: ~,3f</title></rect>~%"
                                (+ x0 (* j bar-w)) y1 (* 0.9 bar-w) h colour (markup (assq-ref d 'dof)) (markup m) v)))
                    ablation-modes (iota 3) colours)
                   (format port "<text x=\"~,1f\" y=\"~a\" text-anchor=\"middle\">~a</text>~%"
                           (+ x0 (* 1.5 bar-w)) (+ top plot-h 16) (markup (symbol->string (assq-ref d 'dof))))
                   (format port "<text x=\"~,1f\" y=\"~a\" text-anchor=\"middle\" fill=\"#555\">introns ~a%</text>~%"
                           (+ x0 (* 1.5 bar-w)) (+ top plot-h 32) (percent (assq-ref d 'intron-share)))))
               dofs (iota (length dofs)))
              (format port "<line x1=\"~a\" y1=\"~,1f\" x2=\"~a\" y2=\"~,1f\" stroke=\"black\" stroke-dasharray=\"6 4\"/>~%"
                      left (y base) (+ left plot-w) (y base))
              (for-each (lambda (label colour k)
                          (let ((x (+ left (* k 130))))
                            (format port "<rect x=\"~a\" y=\"~a\" width=\"12\" height=\"12\" fill=\"~a\"/>~%" x (- height 20) colour)
                            (format port "<text x=\"~a\" y=\"~a\">~a</text>~%" (+ x 16) (- height 10) (markup label))))
                        labels colours (iota 3))
              (format port "</svg>~%")))))
    (%write-file-atomic file svg)
    file))
