;;; Lineage: every individual's operator, parents and generation, from interp/breed.cpp's
;;; origins; kept (pruned to the ancestors of the current population) in checkpoints and as
;;; the champion's main line in its .gp metadata; lineage and plot-lineage.
(use-modules (srfi srfi-64) (srfi srfi-1) (ice-9 textual-ports) (evomotion) (evomotion primitives) (harness))

(test-begin "lineage")

(define points '(-1.0 -0.5 0.0 0.5 1.0))
(define task
  (make-expression-task #:name 'lineage-quartic #:inputs '(x) #:dofs '(f g) #:operators '(+ - * /)
                        #:fitness (lambda (c phase)
                                    (- (apply + (map (lambda (x) (abs (- (genome-eval (controller-genome c 'f) (list x))
                                                                          (* x x x x))))
                                                     points))))))

(define dir (temp-file "lineage-checkpoints"))
(define seed-controller
  (make-controller `((f . ,(string->genome "(* x x)" (task-operators task)))
                     (g . ,(string->genome "x" (task-operators task))))
                   #:creature 'expression))
(define injected (make-controller `((f . ,(string->genome "(* (* x x) (* x x))" (task-operators task)))
                                    (g . ,(string->genome "1" (task-operators task))))
                                  #:creature 'expression))
(define settings `(#:pop 20 #:generations 6 #:seed 3 #:max-size 30 #:init-max 4 #:progress #f
                   #:seeds (,seed-controller) #:edits ((2 inject ,(controller->string injected)))))
(define result (apply evolve task #:checkpoint dir #:keep 10 settings))

(define (checkpoint g) (format #f "~a/checkpoint-~6,'0d.scm" dir g))
(define (read-cp g) (read-checkpoint (checkpoint g) (lambda (text) (%string->controller text (task-operators task) "cp"))))
(define (records-of g) (map (lambda (r) (if (vector? r) r (list->vector r))) (checkpoint-ref (read-cp g) 'lineage)))
(define (gen-records records g) (filter (lambda (r) (= (record-generation r) g)) records))
(define (key* r) (append (list-head (vector->list r) 9) (list (exact->inexact (abs (record-fitness r))))))
(define (population g) (checkpoint-ref (read-cp g) 'population))

(test-group "generation 0: seeds and random individuals"
  (let ((r0 (gen-records (records-of 0) 0)))
    (test-equal 20 (length r0))
    (test-equal 'seed (record-operator (car r0)))
    (test-assert (every (lambda (r) (eq? 'random (record-operator r))) (cdr r0)))))

(test-group "every child's record agrees with its parents"
  (for-each
   (lambda (g)
     (let ((records (gen-records (records-of g) g)) (now (population g)) (before (population (- g 1))))
       (test-equal (format #f "generation ~a: one record per individual" g) 20 (length records))
       (for-each
        (lambda (r)
          (let ((i (record-index r)) (op (record-operator r)) (v (lambda (k) (vector-ref r k))))
            (case op
              ((elite)
               (test-assert (format #f "~a/~a: an elite is its parent" g i)
                 (controller=? (vector-ref now i) (vector-ref before (v 3)))))
              ((reproduction)
               (when (= 0 (v 5) (v 6) (v 7) (v 8))
                 (test-assert (format #f "~a/~a: an unchanged reproduction is its parent" g i)
                   (controller=? (vector-ref now i) (vector-ref before (v 3))))))
              ((crossover)
               (test-assert (format #f "~a/~a: a crossover has two parents" g i) (and (>= (v 3) 0) (>= (v 4) 0))))
              ((injected)
               (test-equal "the injected slot" (list 2 19) (list g i))
               (test-assert (controller=? injected (vector-ref now i))))
              (else (test-assert (format #f "~a/~a: unexpected operator ~a" g i op) #f)))
            (test-equal (format #f "~a/~a: its fitness" g i) (vector-ref (checkpoint-ref (read-cp g) 'fitness) i) (record-fitness r))))
        records)))
   '(1 2 3 4 5))
  (test-assert "the elite comes from the best of the previous generation"
    (let ((r (find (lambda (r) (eq? (record-operator r) 'elite)) (gen-records (records-of 3) 3))))
      (= (vector-ref r 3) (assq-ref (list-ref (result-history result) 2) 'best-index)))))

(test-group "a checkpoint keeps only ancestors of its population"
  (let ((records (records-of 5)))
    (for-each (lambda (g)
                (let ((parents (append-map record-parents (gen-records records (+ g 1)))))
                  (test-assert (format #f "every record of generation ~a is a parent of one of ~a" g (+ g 1))
                    (every (lambda (r) (memv (record-index r) parents)) (gen-records records g)))))
              '(0 1 2 3 4))
    (test-assert "fewer than all 120" (< (length records) 120))))

(test-group "the champion's main line"
  (let* ((best (result-best result))
         (main (lineage best)))
    (test-equal "it starts with the champion" (list 5 (assq-ref (last (result-history result)) 'best-index))
      (list (record-generation (car main)) (record-index (car main))))
    (test-equal "one record per generation back to where it began" (iota (length main) 5 -1) (map record-generation main))
    (test-equal "which is the injected controller, a perfect solution" '(2 19 injected ())
      (let ((r (last main))) (list (record-generation r) (record-index r) (record-operator r) (record-parents r))))
    (test-assert "each is the first parent of the one before"
      (every (lambda (child parent) (= (vector-ref child 3) (record-index parent))) main (cdr main)))
    (test-equal "the .gp file carries it" (map key* main)
      (let ((file (temp-file "best.gp"))) (write-controller best file) (map key* (lineage (read-controller file #:inputs '(x))))))
    (test-equal "and its index" (record-index (car main)) (assq-ref (controller-meta best) 'index))
    (let ((full (lineage best #:checkpoint dir)))
      (define (key r) (list-head (vector->list r) 9))
      (test-assert "the checkpoint gives the whole ancestry, a superset"
        (every (lambda (r) (find (lambda (q) (and (equal? (key q) (key r)) (= (record-fitness q) (record-fitness r)))) full))
               main))
      (test-assert "in which every parent is present"
        (every (lambda (r) (or (= 0 (record-generation r))
                               (every (lambda (p) (find (lambda (q) (and (= (record-generation q) (- (record-generation r) 1))
                                                                         (= (record-index q) p)))
                                                        full))
                                      (record-parents r))))
               full))
      (let ((file (temp-file "lineage.svg")))
        (test-equal file (plot-lineage best file #:checkpoint dir))
        (let ((svg (call-with-input-file file get-string-all)))
          (test-equal "one dot per ancestor, and the legend's seven"
            (+ (length full) 7) (length (filter (lambda (l) (string-prefix? "<circle" l)) (string-split svg #\newline))))))
      (test-assert (string-prefix? "<svg" (call-with-input-file (plot-lineage best (temp-file "main.svg")) get-string-all))))))

(test-group "resume keeps the lineage"
  (let ((middle (temp-file "lineage-middle")))
    (mkdir middle)
    (copy-file (checkpoint 2) (string-append middle "/checkpoint-000002.scm"))
    (let ((resumed (resume middle #:progress #f)))
      (test-equal (lineage (result-best result)) (lineage (result-best resumed)))
      (test-equal "the final checkpoints are byte-identical"
        (call-with-input-file (checkpoint 5) get-string-all)
        (call-with-input-file (string-append middle "/checkpoint-000005.scm") get-string-all)))))

(test-group "an ancestor is replayed bit for bit"
  (let ((sparse (temp-file "lineage-sparse")))
    (mkdir sparse)
    (for-each (lambda (g) (copy-file (checkpoint g) (format #f "~a/checkpoint-~6,'0d.scm" sparse g))) '(1 5))
    (let ((c (replay-individual sparse 3 7 #:task task)))
      (test-assert "recomputed from generation 1" (controller=? c (vector-ref (population 3) 7)))
      (test-equal '(3 7) (map (lambda (k) (assq-ref (controller-meta c) k)) '(generation index))))
    (test-assert "read from its own checkpoint" (controller=? (replay-individual sparse 5 2 #:task task) (vector-ref (population 5) 2)))
    (test-equal 'evomotion-usage-error (car (condition-of (lambda () (replay-individual sparse 0 1 #:task task)))))
    (test-equal 'evomotion-usage-error (car (condition-of (lambda () (replay-individual sparse 3 20 #:task task)))))))

(test-group "errors"
  (test-equal 'wrong-type-arg (car (condition-of (lambda () (lineage 'best)))))
  (test-equal 'evomotion-usage-error (car (condition-of (lambda () (lineage seed-controller)))))
  (test-equal 'evomotion-usage-error
    (car (condition-of (lambda () (lineage seed-controller #:checkpoint dir)))))
  (test-equal 'evomotion-usage-error
    (car (condition-of (lambda () (plot-lineage (result-best result) (temp-file "x.svg") #:width 10))))))

;; lineage-add! prunes incrementally (it walks back only until a generation keeps all its
;; records); it must keep exactly what the full walk over every generation keeps, also after a
;; table read back from records (data->lineage-table), whose next add walks all the way.
(test-group "incremental pruning keeps what the full walk keeps"
  (let* ((prune (@@ (evomotion lineage) prune))
         (state (seed->random-state 7))
         (n 30)
         (table (make-lineage-table))
         (all '()))                     ; every generation's records, newest first, unpruned
    (define (origins g)
      ;; parents from a pool that narrows and widens, so ancestries coalesce at varying depths
      (let ((pool (+ 1 (random (if (even? (quotient g 7)) 4 n) state))))
        (list->vector
         (map (lambda (i)
                (let ((a (random pool state)))
                  (if (zero? (random 3 state))
                      (vector 'reproduction a -1 0 0 0 0)
                      (vector 'crossover a (random n state) 1 0 0 0))))
              (iota n)))))
    (define (add! t g o)
      (lineage-add! t g o (make-vector n (exact->inexact g)) 0 '()))
    (define (full-walk)
      (append-map (lambda (gen)
                    (sort (hash-map->list (lambda (i r) r) (cdr gen))
                          (lambda (a b) (< (record-index a) (record-index b)))))
                  (reverse (prune all))))
    (define (remember! g o)
      (let ((h (make-hash-table)))
        (for-each (lambda (r) (when (= (record-generation r) g) (hashv-set! h (record-index r) r)))
                  (lineage-records table))
        (set! all (cons (cons g h) all))))
    (add! table 0 #f)
    (remember! 0 #f)
    (do ((g 1 (+ g 1))) ((> g 40))
      (let ((o (origins g)))
        (when (= g 20) (set! table (data->lineage-table (lineage-records table))))
        (add! table g o)
        (remember! g o)
        (test-equal (format #f "generation ~a" g) (full-walk) (lineage-records table))))
    (test-assert "the ancestry was pruned at some depth"
      (< (lineage-record-count table) (* 41 n)))))

(test-exit "lineage")
