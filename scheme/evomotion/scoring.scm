;;; (evomotion scoring): a generation's evaluation and fitness, scored on the Guile thread from
;;; its run records as they arrive, and the fitness error that names the generation and
;;; individual whose fitness failed. (evomotion evolve) re-exports the public names; evolve
;;; and tune (evomotion tune) both evaluate and score through here.
(define-module (evomotion scoring)
  #:use-module (evomotion primitives)
  #:use-module (evomotion errors)
  #:use-module (evomotion fitness)
  #:use-module (evomotion tasks)
  #:use-module (evomotion task-run)
  #:use-module (evomotion statistics)
  #:use-module (srfi srfi-1)
  #:use-module (srfi srfi-11)
  #:use-module (ice-9 format)
  #:export (evaluate-population
            make-scorer
            scorer-results
            fitness-error?
            fitness-error-generation
            fitness-error-index))

(define (fitness-error? obj)
  "True if OBJ (an exception object or a (KEY . ARGS) list) is the evomotion-error a failing
fitness function or style point raises during evolve."
  (let ((args (cond ((and (pair? obj) (symbol? (car obj))) (cdr obj))
                    ((false-if-exception (exception? obj)) (exception-args obj))
                    (else '()))))
    (and (evomotion-error? obj) (= (length args) 4) (pair? (list-ref args 3))
         (eq? (car (list-ref args 3)) 'fitness-error))))

(define (fitness-error-data subr obj)
  "The (fitness-error GENERATION INDEX KEY ARGS) data of fitness error OBJ."
  (require-argument subr (fitness-error? obj) "the argument must be a fitness error (fitness-error?)" obj)
  (list-ref (if (pair? obj) (cdr obj) (exception-args obj)) 3))

(define (fitness-error-generation obj)
  "The generation in which fitness error OBJ happened."
  (list-ref (fitness-error-data "fitness-error-generation" obj) 1))

(define (fitness-error-index obj)
  "The index of the individual whose fitness raised error OBJ."
  (list-ref (fitness-error-data "fitness-error-index" obj) 2))

(define (raise-fitness-error generation index key args)
  "Raise the evomotion-error for an error (KEY . ARGS) in the fitness of INDEX."
  (let ((what (condition-text (cons key args))))
    (throw 'evomotion-error "evolve" "~A"
           (list (format #f "the fitness function failed on individual ~a of generation ~a: ~a"
                         index generation what))
           (list 'fitness-error generation index key args))))

;;; A generation's records are scored as they arrive (%evaluate's READY procedure), in index
;;; order, while the later episodes still run: on a cluster rank 0 would otherwise sit idle
;;; and then score the whole population after the last record (docs/cluster.md, "Overlap").
;;; The scores are the same either way; only the moment they are computed moves.

(define (evaluate-population task evaluator population progress scorer)
  "The records of POPULATION (a vector), or #f if interrupted; SCORER scores them as they
arrive. A simulation task runs them on EVALUATOR (%make-evaluator) with PROGRESS (#f or a
procedure (DONE TOTAL)); an expression task evaluates them here (task-run-population)."
  (task-run-population task evaluator population progress
                       (lambda (start end records) (scorer 'feed start end records))))

(define (task-phase-at task generation generations)
  "The phase TASK's phase procedure gives GENERATION of GENERATIONS, refused when it is produced
unless a finite real (an evomotion-error of evolve naming the procedure, the value and the
generation): it is recorded in the history, stats.tsv and the best's metadata, which must
read back."
  (let* ((proc (task-phase task)) (p (proc generation generations)))
    (unless (and (real? p) (not (nan? p)) (not (inf? p)))
      (throw 'evomotion-error "evolve" "~A"
             (list (format #f "the task's phase procedure ~a gave ~s for generation ~a of ~a; a phase must be a finite real"
                           (or (procedure-name proc) "(anonymous)") p generation generations))
             (list 'phase-error generation p)))
    p))

(define* (make-scorer task generation generations n #:key (phase #f) (fail #f))
  "A scorer of the N records of GENERATION on TASK: a procedure (START END RECORDS) that scores
entries START..END-1 of the vector RECORDS, in order, at the task's phase for GENERATION of
GENERATIONS, or at #:phase when given. A fitness that raises is a fitness error naming the
individual (or, with #:fail, a procedure (INDEX KEY ARGS), whatever it raises); one that is
not a finite real is kept for scorer-results."
  (let* ((phase (or phase (task-phase-at task generation generations)))
         (fitness (make-vector n -inf.0))
         (terms (make-vector n '()))
         (invalid '())
         (scored 0)
         (fit (task-fitness task))
         (style (task-style-points task)))
    (define (feed start end records)
      (let ((current start))          ; the individual being scored, for the error message
        ;; One catch per batch of records rather than one per individual (a catch allocates a
        ;; prompt and two closures): an error still names the individual whose fitness raised it.
        (catch #t
          (lambda ()
            (do ((i start (+ i 1))) ((= i end))
              (set! current i)
              (let-values (((f t) (score fit style (vector-ref records i) phase)))
                (vector-set! terms i t)
                (if (valid-fitness? f)
                    (vector-set! fitness i (exact->inexact f))
                    (set! invalid (cons (cons i f) invalid))))))
          (lambda (key . args)
            (if fail (fail current key args) (raise-fitness-error generation current key args))))
        (set! scored end)))
    (lambda (what . args)
      (case what
        ((feed) (apply feed args))
        ((scored) scored)
        ((results) (values fitness terms phase invalid))))))

(define (scorer-results scorer records generation)
  "Four values: the fitness vector, the terms vector, the phase and the number of invalid
fitness values of the generation SCORER scored (the records of RECORDS it has not seen yet
are scored first). Invalid values become -inf.0 and are reported on the current output port."
  (let ((done (scorer 'scored)))
    (when (< done (vector-length records)) (scorer 'feed done (vector-length records) records)))
  (let-values (((fitness terms phase invalid) (scorer 'results)))
    (unless (null? invalid)
      (let ((first (last invalid)))
        (format #t "warning: generation ~a: ~a individual~:p with a fitness that is not a finite real, counted as the worst (first: individual ~a: ~s)~%"
                generation (length invalid) (car first) (cdr first))))
    (values fitness terms phase (length invalid))))
