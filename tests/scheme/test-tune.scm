;;; Constant tuning: controller-constants and controller-with-constants (order, round trips,
;;; errors), tune (determinism from its seed at any thread count, the record of the search,
;;; stops, bounds, argument errors before any work, replay of a tuned file, an expression task,
;;; a humanoid of many DOFs and constants), and evolve #:tune-every (the tuned elite, its
;;; history entry and lineage, resume and interrupts ending exactly as the uninterrupted run).
;;; docs/tuning-constants.md.
(use-modules (srfi srfi-64) (srfi srfi-1) (srfi srfi-11) (ice-9 textual-ports) (evomotion) (harness))

(test-begin "tune")

(define (quiet thunk)
  "THUNK's value, with its output captured; returns (VALUE . OUTPUT)."
  (let* ((value #f)
         (output (with-output-to-string (lambda () (set! value (call-with-values thunk list))))))
    (cons value output)))

(define walker
  ;; tests/data -> the source tree's examples/gallery
  (read-controller (string-append (dirname (dirname (or (getenv "EVO_TEST_DATA") "tests/data")))
                                  "/examples/gallery/walker.gp")))
(define task (task-with walk-task #:max-steps 150))

(define (numbers-in-text c)
  "The numbers of C's (dof NAME GENOME) forms, read from its .gp text left to right."
  (let ((form (with-input-from-string (controller->string c) read)))
    (append-map (lambda (f)
                  (if (and (pair? f) (eq? (car f) 'dof))
                      (let walk ((x (caddr f)))
                        (cond ((number? x) (list x)) ((pair? x) (append-map walk (cdr x))) (else '())))
                      '()))
                (cdr form))))

(define (shape c)
  "C's genomes as S-expressions with every number replaced by the symbol N."
  (map (lambda (d)
         (let walk ((x (with-input-from-string (genome->string (controller-genome c d)) read)))
           (cond ((number? x) 'N) ((pair? x) (map walk x)) (else x))))
       (controller-dofs c)))

(define (usage-message thunk)
  "The message of the evomotion-usage-error THUNK raises, or #f."
  (let ((c (condition-of thunk)))
    (and c (eq? (car c) 'evomotion-usage-error) (apply format #f (caddr c) (cadddr c)))))

(test-group "constants: order, round trips, errors"
  (let ((cs (controller-constants walker)))
    (test-equal "the walker has 33 constants" 33 (length cs))
    (test-equal "in the order of the .gp text, DOF by DOF, left to right" (numbers-in-text walker) cs)
    (test-assert "the same values give the same controller"
      (controller=? walker (controller-with-constants walker cs)))
    (let* ((new (map (lambda (i) (+ 0.5 (* 0.01 i))) (iota 33)))
           (c (controller-with-constants walker new))
           (file (temp-file "constants.gp")))
      (test-equal "replaced constants read back" new (controller-constants c))
      (test-equal "the structure is unchanged: only the numbers of the text differ"
        (shape walker) (shape c))
      (test-equal "the sizes are unchanged"
        (map (lambda (d) (genome-size (controller-genome walker d))) (controller-dofs walker))
        (map (lambda (d) (genome-size (controller-genome c d))) (controller-dofs c)))
      (write-controller c file)
      (test-equal "a .gp file round trip keeps every constant bit for bit" new (controller-constants (read-controller file)))
      (test-assert "the fitness metadata is dropped, the rest kept"
        (and (not (assq 'fitness (controller-meta c))) (eqv? 49 (assq-ref (controller-meta c) 'generation))))
      (test-equal "a vector is accepted too" new (controller-constants (controller-with-constants walker (list->vector new))))))
  (test-assert "too few values"
    (string-contains (or (usage-message (lambda () (controller-with-constants walker '(1 2)))) "")
                     "2 values for a controller of 33 constants"))
  (test-raises "a NaN" 'evomotion-usage-error (controller-with-constants walker (make-list 33 +nan.0)))
  (test-raises "beyond a .gp file's 1e12" 'evomotion-usage-error (controller-with-constants walker (make-list 33 1e13)))
  (test-raises "not numbers" 'wrong-type-arg (controller-with-constants walker (make-list 33 'x)))
  (test-raises "not a controller" 'evomotion-usage-error (controller-constants 12)))

(define (run-tune . args)
  "tune's two values as a list, its output captured."
  (car (quiet (lambda () (apply tune walker task args)))))

(define one (run-tune #:evaluations 60 #:seed 5 #:threads 1))

(test-group "tune: determinism, the record"
  (let ((best (car one)) (record (cadr one)))
    (test-assert (tuning? record))
    (test-equal "lambda is 4 + floor(3 ln 33)" 14 (tuning-popsize record))
    (test-equal 33 (tuning-dimension record))
    (test-equal "whole iterations within the budget: (60 - 1) / 14" 4 (tuning-iterations record))
    (test-equal "evaluations: the start and 4 x 14" 57 (tuning-evaluations record))
    (test-equal "one best per iteration" 4 (length (tuning-history record)))
    (test-eq 'evaluations (tuning-stop record))
    (test-assert "never worse than the start" (>= (tuning-fitness record) (tuning-start-fitness record)))
    (test-equal "the best is the best of the history or the start"
      (tuning-fitness record) (apply max (tuning-start-fitness record) (tuning-history record)))
    (test-equal "the start is the walker's fitness at phase 1"
      (tuning-start-fitness record) (default-fitness (simulate walker task) 1.0))
    (test-equal "the tuned controller scores its fitness"
      (tuning-fitness record) (default-fitness (simulate best task) 1.0))
    (test-equal "and carries it" (tuning-fitness record) (assq-ref (controller-meta best) 'fitness))
    (test-assert "the final sigma is positive" (> (tuning-sigma record) 0))
    (test-equal "the final mean has one value per constant" 33 (length (tuning-mean record)))
    (test-equal "the structure is the walker's" (map (lambda (d) (genome-size (controller-genome walker d))) (controller-dofs walker))
      (map (lambda (d) (genome-size (controller-genome best d))) (controller-dofs best)))
    (let ((again (run-tune #:evaluations 60 #:seed 5 #:threads 2)))
      (test-equal "the same seed at 2 threads: the same tuned controller"
        (controller->string best) (controller->string (car again)))
      (test-equal "and the same record" (tuning->alist record) (tuning->alist (cadr again))))
    (let ((other (run-tune #:evaluations 60 #:seed 6 #:threads 1)))
      (test-assert "another seed searches elsewhere"
        (not (equal? (tuning-mean record) (tuning-mean (cadr other))))))
    ;; A tuned best.gp replays by itself to its fitness.
    (let ((file (temp-file "tuned.gp")))
      (write-controller best file)
      (test-equal "replay scores the written tuned controller to its fitness"
        (tuning-fitness record) (call-with-values (lambda () (replay file)) (lambda (f run) f))))))

(test-group "tune: stops, bounds, scales"
  (let ((r (cadr (run-tune #:evaluations 1000 #:seed 1 #:target -1e9))))
    (test-eq "a target the start reaches: no iteration" 'target (tuning-stop r))
    (test-equal 1 (tuning-evaluations r)))
  (let ((r (cadr (run-tune #:evaluations 1000 #:seed 1 #:stagnation 1))))
    (test-assert "stagnation 1: stops at the first iteration without a new best"
      (and (eq? 'stagnation (tuning-stop r))
           (let ((h (tuning-history r)))
             (<= (last h) (apply max (tuning-start-fitness r) (drop-right h 1)))))))
  (let* ((lo -0.5) (hi 0.5)
         (cs (controller-constants walker))
         (bounds (map (lambda (c) (cons (- c 0.05) (+ c 0.05))) cs))
         (out (run-tune #:evaluations 60 #:seed 2 #:bounds bounds #:sigma 1.0 #:sigma-scale 'absolute)))
    (test-assert "every tuned constant lies within its bounds"
      (every (lambda (c b) (<= (car b) c (cdr b))) (controller-constants (car out)) bounds)))
  (let ((a (cadr (run-tune #:evaluations 30 #:seed 2 #:sigma-scale 'absolute #:sigma 0.3)))
        (b (cadr (run-tune #:evaluations 30 #:seed 2 #:sigma-scale (make-list 33 1.0) #:sigma 0.3))))
    (test-equal "'absolute is a list of ones" (tuning->alist a) (tuning->alist b))))

(test-group "tune: argument errors, before any work"
  (let* ((calls 0)
         (counting (task-with task #:fitness (lambda (run phase) (set! calls (+ calls 1)) 0.0)))
         (inputs-only (make-controller (map (lambda (d) (cons d (string->genome "(pos y root)" (task-operators task))))
                                            (task-dofs task))))
         (error-of (lambda args (usage-message (lambda () (apply tune args))))))
    (for-each
     (lambda (case)
       (let ((c (condition-of (lambda () (apply tune (cdr case))))))
         (test-equal (car case) '(evomotion-usage-error "tune") (and c (list (car c) (cadr c))))))
     `(("not a controller" 12 ,counting)
       ("not a task" ,walker 12)
       ("the DOFs differ" ,walker ,(make-expression-task #:fitness (lambda (c p) 0)))
       ("#:evaluations below one iteration" ,walker ,counting #:evaluations 14)
       ("#:evaluations not an integer" ,walker ,counting #:evaluations 100.5)
       ("#:seed negative" ,walker ,counting #:seed -1)
       ("#:sigma zero" ,walker ,counting #:sigma 0)
       ("#:sigma infinite" ,walker ,counting #:sigma +inf.0)
       ("#:sigma-scale unknown" ,walker ,counting #:sigma-scale 'magnitude)
       ("#:sigma-scale of the wrong length" ,walker ,counting #:sigma-scale (1 2 3))
       ("#:sigma-floor negative" ,walker ,counting #:sigma-floor -1)
       ("#:popsize 1" ,walker ,counting #:popsize 1)
       ("#:bounds malformed" ,walker ,counting #:bounds (1 2))
       ("#:bounds reversed" ,walker ,counting #:bounds (5 . -5))
       ("a constant outside #:bounds" ,walker ,counting #:bounds (0 . 1))
       ("#:target a symbol" ,walker ,counting #:target best)
       ("#:stagnation 0" ,walker ,counting #:stagnation 0)
       ("#:phase NaN" ,walker ,counting #:phase +nan.0)
       ("#:threads -1" ,walker ,counting #:threads -1)
       ("#:progress 1" ,walker ,counting #:progress 1)
       ("an unknown keyword" ,walker ,counting #:lambda 10)))
    (test-equal "none of them evaluated anything" 0 calls)
    (let ((msg (error-of inputs-only counting)))
      (test-assert "a controller with no constants: a clear error" (and msg (string-contains msg "no constants to tune"))))
    (test-equal "it is raised by tune" "tune" (cadr (condition-of (lambda () (tune inputs-only counting)))))
    (test-assert "the budget error names the least budget"
      (string-contains (error-of walker counting #:evaluations 14) "at least 15"))
    (test-assert "the bounds error names the constant"
      (string-contains (error-of walker counting #:bounds '(0 . 1)) "constant 0"))
    (test-equal "still nothing evaluated" 0 calls)))

(test-group "tune: a fitness that raises or is not a number"
  (let ((c (condition-of (lambda () (quiet (lambda () (tune walker (task-with task #:fitness (lambda (run phase) (error "boom"))))))))))
    (test-eq 'evomotion-error (car c))
    (test-assert "names the starting controller" (string-contains (apply format #f (caddr c) (cadddr c)) "starting controller")))
  (let* ((n 0)
         (nan-task (task-with task #:fitness (lambda (run phase) (set! n (+ n 1)) (if (= n 3) +nan.0 (- n)))))
         (out (quiet (lambda () (tune walker nan-task #:evaluations 30 #:progress #f)))))
    (test-assert "a NaN is reported" (string-contains (cdr out) "not a finite real"))
    (test-assert "and counted as the worst" (> (tuning-fitness (cadar out)) -inf.0))))

(test-group "tune: an expression task"
  ;; f(x) = a x + b, from a = 1, b = 0 towards 2.5 x + 1.25 on 5 points.
  (let* ((points '(-2 -1 0 1 2))
         (line (make-expression-task #:inputs '(x) #:operators '(+ *)
                                     #:fitness (lambda (c phase)
                                                 (- (apply + (map (lambda (x) (let ((e (- (genome-eval (controller-genome c 'f) (list x))
                                                                                          (+ (* 2.5 x) 1.25))))
                                                                                (* e e)))
                                                                  points))))))
         (c (make-controller `((f . ,(string->genome "(+ (* 1 x) 0)" (task-operators line)))) #:creature 'expression))
         (out (car (quiet (lambda () (tune c line #:evaluations 1500 #:seed 1 #:sigma-scale 'absolute #:sigma 1.0
                                           #:target -1e-12))))))
    (test-eq "reaches the target" 'target (tuning-stop (cadr out)))
    (test-assert "a = 2.5, b = 1.25"
      (every (lambda (v w) (< (abs (- v w)) 1e-5)) (controller-constants (car out)) '(2.5 1.25)))))

(test-group "tune: a humanoid of many DOFs and constants"
  (let* ((t (track-task (evomotion-data-file "mocap/mocapbank-walk.bvh") #:seconds 0.25))
         (c (random-controller t #:seed 2 #:init-min 3 #:init-max 3))
         (n (length (controller-constants c)))
         (out (car (quiet (lambda () (tune c t #:evaluations 60 #:seed 1 #:threads 2))))))
    (test-assert "20 or more DOFs" (>= (length (task-dofs t)) 20))
    (test-assert "50 or more constants" (>= n 50))
    (test-equal "lambda for them" (+ 4 (inexact->exact (floor (* 3 (log n))))) (tuning-popsize (cadr out)))
    (test-assert "tuned, never worse" (>= (tuning-fitness (cadr out)) (tuning-start-fitness (cadr out))))
    (test-equal "at 1 thread the same" (controller->string (car out))
      (controller->string (car (car (quiet (lambda () (tune c t #:evaluations 60 #:seed 1 #:threads 1)))))))))

;;; evolve #:tune-every

(define* (evolve-tuned #:key (threads 1) (generations 6) (checkpoint #f) (on-generation #f) (task task))
  (car (car (quiet (lambda () (evolve task #:pop 20 #:generations generations #:seed 4 #:threads threads
                                      #:checkpoint checkpoint #:on-generation on-generation
                                      #:tune-every 2 #:tune-evaluations 40))))))

(define (same-result? a b)
  (and (equal? (result-history a) (result-history b))
       (string=? (controller->string (result-best a)) (controller->string (result-best b)))
       (equal? (result-fitness a) (result-fitness b))
       (equal? (map controller->string (vector->list (result-population a)))
               (map controller->string (vector->list (result-population b))))))

(define straight (evolve-tuned #:threads 1))

(test-group "evolve #:tune-every"
  (let ((history (result-history straight)))
    (test-equal "generations 2 and 4 hold a tune, the others none" '(#f #f #t #f #t #f)
      (map (lambda (e) (and (assq 'tune e) #t)) history))
    (let ((t (assq-ref (list-ref history 2) 'tune)))
      (test-assert "its report" (and (assq 'from t) (assq 'to t) (assq 'evaluations t) (assq 'stop t)))
      (test-assert "at most the budget" (<= (assq-ref t 'evaluations) 40))
      (test-assert "never worse than the best it tuned" (>= (assq-ref t 'to) (assq-ref t 'from)))
      (test-assert "the generation's best is at least the tuned one (slot 0)" (>= (assq-ref (list-ref history 2) 'best) (assq-ref t 'to))))
    (test-assert "the settings record it" (equal? '(2 40) (list (assq-ref (result-settings straight) 'tune-every)
                                                                  (assq-ref (result-settings straight) 'tune-evaluations))))
    (test-assert "threads 1 and 2 give the same run" (same-result? straight (evolve-tuned #:threads 2)))
    (let ((file (temp-file "stats.tsv")))
      (write-stats history file)
      (test-equal "stats.tsv has a tune column, which read-stats reads back"
        (map (lambda (e) (or (assq-ref e 'tune) '())) history)
        (map (lambda (row) (assq-ref row 'tune)) (read-stats file)))))
  (let ((plain (car (car (quiet (lambda () (evolve task #:pop 20 #:generations 6 #:seed 4 #:threads 1)))))))
    (test-assert "without #:tune-every the run has no tune and other settings"
      (and (not (any (lambda (e) (assq 'tune e)) (result-history plain)))
           (not (assq 'tune-every (result-settings plain)))))
    (test-equal "the generations before the first tune are the plain run's"
      (list-head (result-history plain) 2) (list-head (result-history straight) 2)))
  (test-raises "#:tune-every 0" 'evomotion-usage-error (evolve task #:tune-every 0))
  (test-raises "#:tune-evaluations 2" 'evomotion-usage-error (evolve task #:tune-every 1 #:tune-evaluations 2)))

(test-group "evolve #:tune-every: resume and interrupts end as the uninterrupted run"
  ;; Stopped after generation 1 (the tune after it is then resume's) and after generation 2
  ;; (the tuned generation is in the checkpoint).
  (for-each
   (lambda (stop)
     (let* ((dir (temp-file (format #f "tune-stop-~a" stop)))
            (stopped (evolve-tuned #:checkpoint dir #:on-generation (lambda (e) (and (= (assq-ref e 'generation) stop) 'stop))))
            (resumed (car (car (quiet (lambda () (resume dir #:threads 2)))))))
       (test-equal (format #f "stopped after generation ~a" stop) stop (result-generation stopped))
       (test-assert (format #f "stopped after generation ~a and resumed: the straight run" stop)
         (same-result? straight resumed))))
   '(1 2))
  ;; interrupt-evolution from the fitness function, inside the tune after generation 3: the run
  ;; ends after generation 3, keeping its checkpoint; resume repeats the tune.
  (let* ((dir (temp-file "tune-interrupted"))
         (calls 0)
         (generation-3-done #f)
         (fitness (task-fitness task))
         (t (task-with task #:fitness (lambda (run phase)
                                        (set! calls (+ calls 1))
                                        (when (and generation-3-done (= calls 5)) (interrupt-evolution))
                                        (fitness run phase))))
         (r (evolve-tuned #:task t #:checkpoint dir
                          #:on-generation (lambda (e) (when (= (assq-ref e 'generation) 3) (set! generation-3-done #t) (set! calls 0)) #f))))
    (test-assert "interrupted in the tune after generation 3"
      (and (result-interrupted? r) (= 3 (result-generation r))))
    (test-assert "resumed: the straight run"
      (same-result? straight (car (car (quiet (lambda () (resume dir #:task task)))))))))

(test-exit "tune")
