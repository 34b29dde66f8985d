;;; (evomotion tune): constant tuning. CMA-ES (the opt/ layer: Hansen's (mu/mu_w, lambda)-CMA-ES
;;; of arXiv:1604.00772, Table 1's defaults) over the numeric constants of a controller's
;;; genomes, its structure fixed: the search vector is controller-constants, in its order.
;;;
;;; One iteration:
;;;   1. ask: lambda candidate constant vectors, candidate k of iteration t drawing its normals
;;;      from the evo::Rng stream (seed, t, k, Tune), so a search depends on its seed and its
;;;      arguments only, never on the thread count or the evaluation order;
;;;   2. evaluate: the candidates as controllers through the same machinery as evolve
;;;      (evaluate-population of (evomotion scoring): the population evaluator on the thread or
;;;      MPI backend, or an expression task's evaluate), scored on this thread by the task's
;;;      fitness and style points at #:phase (make-scorer);
;;;   3. tell: minus the fitness values (CMA-ES minimises; a fitness that is not a finite real
;;;      counts as -inf.0, the worst, as in evolve).
;;; The result is the best controller evaluated (the starting one if none beat it) and a
;;; <tuning> record of the search. evolve's #:tune-every calls tune-search between
;;; generations. docs/tuning-constants.md.
(define-module (evomotion tune)
  #:use-module (evomotion primitives)
  #:use-module (evomotion errors)
  #:use-module (evomotion operators)
  #:use-module (evomotion controllers)
  #:use-module (evomotion metadata)
  #:use-module (evomotion tasks)
  #:use-module (evomotion task-run)
  #:use-module (evomotion statistics)
  #:use-module (evomotion scoring)
  #:use-module (evomotion provenance)
  #:use-module (srfi srfi-1)
  #:use-module (srfi srfi-9)
  #:use-module ((srfi srfi-9 gnu) #:select (set-record-type-printer!))
  #:use-module (srfi srfi-11)
  #:use-module (ice-9 format)
  #:export (tune
            tuning?
            tuning-start-fitness
            tuning-fitness
            tuning-history
            tuning-evaluations
            tuning-iterations
            tuning-sigma
            tuning-mean
            tuning-stop
            tuning-seed
            tuning-popsize
            tuning-dimension
            tuning-phase
            tuning->alist
            cmaes-parameters))

(define-record-type <tuning>
  ;; The record of one search.
  (make-tuning start-fitness fitness history evaluations iterations sigma mean stop seed popsize
               dimension phase)
  %tuning?
  (start-fitness %tuning-start-fitness)  ; the starting controller's fitness
  (fitness %tuning-fitness)  ; the returned controller's fitness (>= start-fitness)
  (history %tuning-history)  ; the best fitness of each iteration, oldest first
  (evaluations %tuning-evaluations)  ; fitness evaluations made, the starting one included
  (iterations %tuning-iterations)  ; CMA-ES iterations told
  (sigma %tuning-sigma)  ; the final step size sigma
  (mean %tuning-mean)  ; the final mean, a list of constants
  (stop %tuning-stop)  ; why it stopped: a symbol (docs/tuning-constants.md)
  (seed %tuning-seed)  ; the seed of its streams
  (popsize %tuning-popsize)  ; lambda
  (dimension %tuning-dimension)  ; the number of constants tuned
  (phase %tuning-phase))  ; the phase its fitness was scored at

(define (tuning? obj)
  "True if OBJ is a tuning record, what tune returns beside its controller."
  (%tuning? obj))

(define-checked-accessors tuning? "a tuning record (of tune)"
  (tuning-start-fitness %tuning-start-fitness "(tuning-start-fitness TUNING): the starting controller's fitness.")
  (tuning-fitness %tuning-fitness "(tuning-fitness TUNING): the returned controller's fitness (>= start-fitness).")
  (tuning-history %tuning-history "(tuning-history TUNING): the best fitness of each iteration, oldest first.")
  (tuning-evaluations %tuning-evaluations "(tuning-evaluations TUNING): fitness evaluations made, the starting one included.")
  (tuning-iterations %tuning-iterations "(tuning-iterations TUNING): CMA-ES iterations told.")
  (tuning-sigma %tuning-sigma "(tuning-sigma TUNING): the final step size sigma.")
  (tuning-mean %tuning-mean "(tuning-mean TUNING): the final mean, a list of constants.")
  (tuning-stop %tuning-stop "(tuning-stop TUNING): why it stopped: a symbol (docs/tuning-constants.md).")
  (tuning-seed %tuning-seed "(tuning-seed TUNING): the seed of its streams.")
  (tuning-popsize %tuning-popsize "(tuning-popsize TUNING): its population size lambda.")
  (tuning-dimension %tuning-dimension "(tuning-dimension TUNING): the number of constants tuned.")
  (tuning-phase %tuning-phase "(tuning-phase TUNING): the phase its fitness was scored at."))

(define (tuning->alist t)
  "The fields of tuning record T as an alist, in the record's order."
  (require-argument "tuning->alist" (tuning? t) "the argument must be a tuning record (tune's second value)" t)
  `((start-fitness . ,(tuning-start-fitness t)) (fitness . ,(tuning-fitness t)) (history . ,(tuning-history t))
    (evaluations . ,(tuning-evaluations t)) (iterations . ,(tuning-iterations t)) (sigma . ,(tuning-sigma t))
    (mean . ,(tuning-mean t)) (stop . ,(tuning-stop t)) (seed . ,(tuning-seed t)) (popsize . ,(tuning-popsize t))
    (dimension . ,(tuning-dimension t)) (phase . ,(tuning-phase t))))

(set-record-type-printer!
 <tuning>
 (lambda (t port)
  (format port "#<tuning ~a constants: ~a -> ~a in ~a evaluations (~a iterations), stopped: ~a>"
          (tuning-dimension t) (tuning-start-fitness t) (tuning-fitness t) (tuning-evaluations t)
          (tuning-iterations t) (tuning-stop t))))

(define*/checked (cmaes-parameters n #:key (popsize 0))
  "CMA-ES's strategy parameters for N constants and population size #:popsize (0: the default,
4 + floor(3 ln N)), as tune uses them: an alist (lambda mu weights mu-eff c-m c-sigma d-sigma
c-c c-1 c-mu chi-n), Table 1 of Hansen's tutorial (arXiv:1604.00772)."
  (require-argument "cmaes-parameters" (and (exact-integer? n) (>= n 1) (<= n (expt 2 20)))
                    "the dimension must be a positive integer" n)
  (require-argument "cmaes-parameters" (and (exact-integer? popsize) (or (= popsize 0) (<= 2 popsize (expt 2 20))))
                    "#:popsize must be 0 (the default) or an integer >= 2" popsize)
  (%cmaes-parameters n popsize))

;;; Arguments

(define (default-popsize n)
  "Table 1's population size (48) for N constants: 4 + floor(3 ln N)."
  (+ 4 (inexact->exact (floor (* 3 (log n))))))

(define (default-stagnation n popsize)
  "The stagnation window for N constants and population POPSIZE: 10 + ceil(30 N / POPSIZE)
iterations, the window of the tutorial's EqualFunValues criterion (Appendix B.3)."
  (+ 10 (inexact->exact (ceiling (/ (* 30 n) popsize)))))

(define (positive-real? x) (and (real? x) (not (nan? x)) (not (inf? x)) (> x 0)))
(define (finite-real? x) (and (real? x) (not (nan? x)) (not (inf? x))))

(define (bounds-pairs subr bounds n)
  "The N (LO . HI) pairs of #:bounds BOUNDS (one pair for all, or a list of N), or #f."
  (define (pair-ok? b) (and (pair? b) (finite-real? (car b)) (finite-real? (cdr b)) (<= (car b) (cdr b))))
  (cond ((not bounds) #f)
        ((pair-ok? bounds) (make-list n bounds))
        ((and (list? bounds) (= (length bounds) n) (every pair-ok? bounds)) bounds)
        (else (raise-usage-error subr "#:bounds must be #f, a pair (LO . HI) of finite reals with LO <= HI for every constant, or a list of ~a such pairs, one per constant; not ~s"
                                 n bounds))))

(define (check-tune-arguments subr controller task evaluations seed sigma sigma-scale sigma-floor popsize
                              bounds target stagnation phase threads progress)
  "Raise a usage error of SUBR, naming the argument, for the first of tune's arguments out of
range; else return the constants, the bounds pairs (or #f) and the population size."
  (define (need ok? what value) (require-argument subr ok? what value))
  (need (controller? controller) "the first argument must be a controller" controller)
  (need (task? task) "the second argument must be a task" task)
  (need (equal? (controller-dofs controller) (task-dofs task))
        (format #f "the controller's DOFs must be the task's ~s" (task-dofs task)) (controller-dofs controller))
  (need (equal? (operator-set-inputs (controller-operators controller)) (operator-set-inputs (task-operators task)))
        "the controller's input names must be the task's (its creature's)"
        (operator-set-inputs (controller-operators controller)))
  (let* ((constants (controller-constants controller))
         (n (length constants)))
    (when (zero? n)
      (raise-usage-error subr "the controller has no constants to tune: none of its ~a genome~:p holds a numeric constant (tune changes constants only, never the structure)"
                         (length (controller-dofs controller))))
    (need (or (eqv? popsize 0) (and (exact-integer? popsize) (<= 2 popsize (expt 2 20))))
          "#:popsize must be 0 (Table 1's 4 + floor(3 ln n)) or an integer >= 2" popsize)
    (let ((lam (if (eqv? popsize 0) (default-popsize n) popsize)))
      (need (and (exact-integer? evaluations) (>= evaluations (+ 1 lam)))
            (format #f "#:evaluations must be an integer of at least ~a (the starting controller and one iteration of ~a candidates)"
                    (+ 1 lam) lam)
            evaluations)
      (need (and (exact-integer? seed) (<= 0 seed (- (expt 2 64) 1))) "#:seed must be an integer in [0, 2^64)" seed)
      (need (positive-real? sigma) "#:sigma must be a positive finite real" sigma)
      (need (or (memq sigma-scale '(relative absolute))
                (and (list? sigma-scale) (= (length sigma-scale) n) (every positive-real? sigma-scale)))
            (format #f "#:sigma-scale must be 'relative, 'absolute or a list of ~a positive reals, one per constant" n)
            sigma-scale)
      (need (positive-real? sigma-floor) "#:sigma-floor must be a positive finite real" sigma-floor)
      (need (or (not target) (finite-real? target)) "#:target must be #f or a finite real (a fitness)" target)
      (need (or (boolean? stagnation) (and (exact-integer? stagnation) (>= stagnation 1)))
            "#:stagnation must be #t (10 + ceil(30 n / lambda) iterations), #f (none) or a positive integer" stagnation)
      (need (finite-real? phase) "#:phase must be a finite real" phase)
      (need (and (exact-integer? threads) (<= 0 threads 1024)) "#:threads must be an integer in [0, 1024] (0: one per core)" threads)
      (need (boolean? progress) "#:progress must be #t or #f" progress)
      (let ((pairs (bounds-pairs subr bounds n)))
        (when pairs
          (let loop ((i 0) (cs constants) (ps pairs))
            (unless (null? cs)
              (unless (<= (caar ps) (car cs) (cdar ps))
                (raise-usage-error subr "constant ~a (~a) is outside its #:bounds (~a . ~a): the search starts at the controller's constants"
                                   i (car cs) (caar ps) (cdar ps)))
              (loop (+ i 1) (cdr cs) (cdr ps)))))
        (values constants pairs lam)))))

(define (initial-scales constants sigma-scale sigma-floor)
  "The per-constant scales s_i (initial standard deviation sigma * s_i): 'relative: max(|c_i|,
SIGMA-FLOOR); 'absolute: 1; a list: itself."
  (cond ((eq? sigma-scale 'relative) (map (lambda (c) (exact->inexact (max (abs c) sigma-floor))) constants))
        ((eq? sigma-scale 'absolute) (map (const 1.0) constants))
        (else (map exact->inexact sigma-scale))))

;;; The search

(define (score-batch task evaluator population phase iteration progress)
  "The fitness vector of the controllers of POPULATION on TASK at PHASE, or #f if interrupted;
a fitness that raises is an error of tune naming ITERATION (0: the starting controller) and
the candidate; one that is not a finite real is -inf.0, reported."
  (let* ((scorer (make-scorer task iteration iteration (vector-length population) #:phase phase
                              #:fail (lambda (index key args)
                                       (throw 'evomotion-error "tune" "~A"
                                              (list (format #f "the fitness function failed on ~a: ~a"
                                                            (if (zero? iteration) "the starting controller"
                                                                (format #f "candidate ~a of iteration ~a" index iteration))
                                                            (condition-text (cons key args))))
                                              #f))))
         (records (evaluate-population task evaluator population progress scorer)))
    (and records
         (begin
           (let ((done (scorer 'scored)))
             (when (< done (vector-length records)) (scorer 'feed done (vector-length records) records)))
           (let-values (((fitness terms phase invalid) (scorer 'results)))
             (unless (null? invalid)
               (format #t "warning: tune: ~a: ~a candidate~:p with a fitness that is not a finite real, counted as the worst (first: ~s)~%"
                       (if (zero? iteration) "the starting controller" (format #f "iteration ~a" iteration))
                       (length invalid) (cdr (last invalid))))
             fitness)))))

(define (vector-argmax v)
  "The index of the first largest entry of the vector of reals V."
  (let loop ((i 1) (best 0))
    (cond ((= i (vector-length v)) best)
          ((> (vector-ref v i) (vector-ref v best)) (loop (+ i 1) i))
          (else (loop (+ i 1) best)))))

(define* (tune-search controller task #:key evaluations seed sigma sigma-scale sigma-floor popsize bounds
                      target stagnation phase threads progress (evaluator #f))
  "tune's search, its arguments checked: two values, the best controller evaluated (without
metadata) and the <tuning> record. Interrupts are the caller's (%interrupted?): the search
stops at the next evaluation boundary, with stop 'interrupted."
  (let-values (((constants pairs lam)
                (check-tune-arguments "tune" controller task evaluations seed sigma sigma-scale sigma-floor popsize
                                      bounds target stagnation phase threads progress)))
    (let* ((n (length constants))
           (window (cond ((eq? stagnation #t) (default-stagnation n lam)) ((not stagnation) #f) (else stagnation)))
           (max-iterations (quotient (- evaluations 1) lam))
           (ev (or evaluator (task-evaluator task threads)))
           (bare (%controller-with-meta controller '()))
           (es (%make-cmaes (list->vector constants) (exact->inexact sigma)
                            (list->vector (initial-scales constants sigma-scale sigma-floor)) popsize
                            (and pairs (list->vector (map (lambda (p) (exact->inexact (car p))) pairs)))
                            (and pairs (list->vector (map (lambda (p) (exact->inexact (cdr p))) pairs)))))
           (start (score-batch task ev (vector bare) phase 0 #f)))
      (define (finish best best-fitness history used stop)
        (let ((state (%cmaes-state es)))
          (values best
                  (make-tuning (if start (vector-ref start 0) -inf.0) best-fitness (reverse history) used
                               (assq-ref state 'iterations) (assq-ref state 'sigma)
                               (vector->list (assq-ref state 'mean)) stop seed lam n phase))))
      (if (not start)
          (finish bare -inf.0 '() 0 'interrupted)
          (let loop ((t 0) (best bare) (best-fitness (vector-ref start 0)) (improved 0) (history '()) (used 1))
            (let ((cma-stop (assq-ref (%cmaes-state es) 'stop)))
              (cond ((and target (>= best-fitness target)) (finish best best-fitness history used 'target))
                    ((>= t max-iterations) (finish best best-fitness history used 'evaluations))
                    ((and window (>= (- t improved) window)) (finish best best-fitness history used 'stagnation))
                    ((not (eq? cma-stop 'none)) (finish best best-fitness history used cma-stop))
                    (else
                     (let* ((candidates (%cmaes-ask es seed))
                            (population (%controllers-with-constants bare candidates))
                            (fitness (score-batch task ev population phase (+ t 1) #f)))
                       (if (not fitness)
                           (finish best best-fitness history used 'interrupted)
                           (let* ((i (vector-argmax fitness))
                                  (f (vector-ref fitness i))
                                  (better? (> f best-fitness)))
                             (%cmaes-tell es (negated fitness))
                             (when progress
                               (format #t "tune: iteration ~a/~a: best ~a~a, sigma ~a, ~a evaluations~%"
                                       (+ t 1) max-iterations f (if better? " (a new best)" "")
                                       (assq-ref (%cmaes-state es) 'sigma) (+ used lam)))
                             (loop (+ t 1) (if better? (vector-ref population i) best) (if better? f best-fitness)
                                   (if better? (+ t 1) improved) (cons f history) (+ used lam)))))))))))))

(define (negated v)
  "A new vector of minus each entry of the vector of reals V (CMA-ES minimises)."
  (let ((out (make-vector (vector-length v))))
    (do ((i 0 (+ i 1))) ((= i (vector-length v)) out)
      (vector-set! out i (- (vector-ref v i))))))

(define tune-meta-keys
  ;; The metadata tune writes; a tuned controller's other metadata is its starting one's.
  '("fitness" "phase" "task" "task-settings" "tune-seed" "tune-evaluations" "tune-start-fitness"
    "genomes-hash"))

(define*/checked (tune controller task #:key (evaluations 1000) (seed 1) (sigma 0.2) (sigma-scale 'relative)
                 (sigma-floor 0.1) (popsize 0) (bounds #f) (target #f) (stagnation #t) (phase 1.0) (threads 0)
                 (progress #t) #:allow-other-keys #:rest keywords)
  "Tune the numeric constants of CONTROLLER on TASK by CMA-ES, its structure fixed, and return
two values: the best controller evaluated (CONTROLLER itself if no candidate beat it) with its
fitness, phase and task in its metadata (so replay scores it again), and a tuning record
(tuning-history: the best fitness of each iteration; tuning-evaluations, tuning-sigma,
tuning-stop, ...). The constants are controller-constants's, in its order. At most
#:evaluations fitness evaluations (default 1000), the starting controller's included, in
whole iterations of #:popsize candidates (0, the default: 4 + floor(3 ln n) for n constants,
Hansen's tutorial, arXiv:1604.00772, eq. 48); the candidates' draws come from streams named
by #:seed (1), so the result depends on it and the arguments only, never on #:threads (0: one
per core). The initial step size: constant i starts with standard deviation #:sigma (0.2)
times max(|c_i|, #:sigma-floor 0.1) under #:sigma-scale 'relative (the default), #:sigma
itself under 'absolute, or #:sigma times the i-th of a list of scales. #:bounds: #f (none), a
pair (LO . HI) for every constant, or a list of one pair per constant: a candidate outside is
drawn again (at most 100 times, then clipped). Stops early at #:target (a fitness reached),
after #:stagnation iterations without a new best (#t: 10 + ceil(30 n / popsize); #f: never),
or on the tutorial's TolX, ConditionCov, TolXUp and NoEffectCoord criteria. Fitness is the
task's with style points at #:phase (1.0: full style points). #:progress #f silences the line
per iteration. Ctrl-C stops at the next evaluation boundary and returns the best so far
(tuning-stop 'interrupted). docs/tuning-constants.md."
  (check-keywords "tune" tune keywords)
  ;; Every argument is checked before any work; tune-search checks them again (cheaply).
  (check-tune-arguments "tune" controller task evaluations seed sigma sigma-scale sigma-floor popsize
                        bounds target stagnation phase threads progress)
  (let*-values (((signalled) #f)
                ((best record)
                 (dynamic-wind
                   (lambda () (%catch-interrupts #t))
                   (lambda ()
                     (let-values (((best record)
                                   (tune-search controller task #:evaluations evaluations #:seed seed #:sigma sigma
                                                #:sigma-scale sigma-scale #:sigma-floor sigma-floor #:popsize popsize
                                                #:bounds bounds #:target target #:stagnation stagnation #:phase phase
                                                #:threads threads #:progress progress)))
                       (set! signalled (%interrupt-signalled?))
                       (values best record)))
                   (lambda () (%catch-interrupts #f)))))
    (when (eq? (tuning-stop record) 'interrupted)
      (format #t "interrupted: tune stopped after ~a iteration~:p; returning the best so far~%" (tuning-iterations record))
      ;; As evolve: Ctrl-C outside a REPL ends the program, with the shell's status for SIGINT.
      (when (and signalled (batch-mode?))
        (force-output (current-output-port))
        (exit 130)))
    (values (controller-with-meta
             "tune"
             (%controller-with-meta best (remove (lambda (e) (member (car e) tune-meta-keys)) (%controller-meta controller)))
             `(,@(if (valid-fitness? (tuning-fitness record)) `((fitness . ,(tuning-fitness record))) '())
               (phase . ,(exact->inexact phase))
               ,@(task-meta task)
               (tune-seed . ,seed)
               (tune-evaluations . ,(tuning-evaluations record))
               ,@(if (valid-fitness? (tuning-start-fitness record))
                     `((tune-start-fitness . ,(tuning-start-fitness record)))
                     '())
               (genomes-hash . ,(controller-hash best))))   ; the genomes its fitness is of
            record)))
