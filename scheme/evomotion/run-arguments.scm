;;; (evomotion run-arguments): the checks evolve and resume make of their arguments before
;;; any work (docs/scheme.md, "Conditions"), and what they derive from them: generation 0 (the
;;; seeds, then random individuals), the thread count, the checkpoint lock.
(define-module (evomotion run-arguments)
  #:use-module (evomotion primitives)
  #:use-module (evomotion errors)
  #:use-module (evomotion operators)
  #:use-module (evomotion controllers)
  #:use-module (evomotion genomes)
  #:use-module (evomotion tasks)
  #:use-module (evomotion breeding)
  #:use-module (evomotion checkpoints)
  #:use-module (evomotion edits)
  #:use-module (evomotion generations)
  #:use-module (srfi srfi-1)
  #:use-module (ice-9 format)
  #:export (exact-in?
            check-evolve-arguments
            check-option-relations
            check-steady-state
            check-run-arguments
            check-out-directory
            check-seeds
            check-edits
            check-breeding
            check-task-name
            initial-population
            with-checkpoint-directory
            seconds-since
            thread-count))

(define breeding-keys
  ;; The evolve keywords a #:breeding preset may set (thesis-breeding): the breeding options
  ;; and dynamic-min.
  `(,@(breed-option-names) dynamic-min))

(define (exact-in? x lo hi)
  "True for an exact integer in [LO, HI] (HI #f: no upper bound)."
  (and (exact-integer? x) (>= x lo) (or (not hi) (<= x hi))))

(define (check-evolve-arguments pop generations seed dynamic-min)
  "Raise a usage error of evolve, naming the keyword, the value and what is accepted, for the
first of evolve's own settings out of range (the breeding options are the table's:
check-breeding-options)."
  (define (need ok? what value) (require-argument "evolve" ok? what value))
  (need (exact-in? pop 1 #f) "#:pop must be a positive integer" pop)
  (need (exact-in? generations 1 #f) "#:generations must be a positive integer" generations)
  (need (exact-in? seed 0 (- (expt 2 64) 1)) "#:seed must be an integer in [0, 2^64)" seed)
  (need (exact-in? dynamic-min 1 #f) "#:dynamic-min must be a positive integer" dynamic-min))

(define (check-option-relations task pop options)
  "Raise a usage error of evolve for the first breeding option of OPTIONS (already checked by
the table's validation) out of range for the population #:pop POP or TASK: #:elitism at most
#:pop (at most the island population with #:islands > 1), #:islands dividing #:pop, #:migrants
at most the island population, #:crossover-dofs at most the task's DOFs."
  (define (need ok? what value) (require-argument "evolve" ok? what value))
  (let* ((option (lambda (key) (assq-ref options key)))
         (elitism (option 'elitism))
         (islands (option 'islands))
         (dofs (length (task-dofs task)))
         (crossover-dofs (option 'crossover-dofs)))
    (need (<= elitism pop) (format #f "#:elitism must be an integer in [0, #:pop ~a]" pop) elitism)
    (need (zero? (modulo pop islands))
          (format #f "#:islands must divide #:pop ~a (the islands are equal: pop / islands individuals each)" pop)
          islands)
    (let ((size (quotient pop islands)))
      (when (> islands 1)
        (need (<= (option 'migrants) size)
              (format #f "#:migrants must be an integer in [0, ~a] (the island population, #:pop ~a / #:islands ~a)"
                      size pop islands)
              (option 'migrants))
        (need (<= elitism size)
              (format #f "#:elitism must be at most the island population ~a (#:pop ~a / #:islands ~a)" size pop islands)
              elitism)))
    (need (or (eq? crossover-dofs 'all) (<= crossover-dofs dofs))
          (format #f "#:crossover-dofs must be 'all or an integer in [1, ~a] (the task's DOFs)" dofs)
          crossover-dofs)))

(define (check-steady-state options tune-every edits arrivals)
  "Raise a usage error of evolve if the breeding OPTIONS ask for the asynchronous steady state
(#:steady-state #t) together with what it does not combine with (#:islands > 1, #:limit
'dynamic, #:mirror #t, #:tune-every, #:edits), or #:arrivals is given without it."
  (define (need ok? what value) (require-argument "evolve" ok? what value))
  (if (eq? (assq-ref options 'steady-state) #t)
      (begin
        (need (eqv? (assq-ref options 'islands) 1)
              "#:steady-state #t runs one population: #:islands must be 1" (assq-ref options 'islands))
        (need (not (eq? (assq-ref options 'limit) 'dynamic))
              "#:steady-state #t takes a fixed limit: #:limit must be 'size or 'depth" (assq-ref options 'limit))
        (need (not (eq? (assq-ref options 'mirror) #t))
              "#:steady-state #t does not combine with #:mirror #t (its children are not mirrored)" (assq-ref options 'mirror))
        (need (not tune-every) "#:steady-state #t does not combine with #:tune-every" tune-every)
        (need (null? edits) "#:steady-state #t does not combine with #:edits" edits))
      (need (not arrivals) "#:arrivals (an arrival log) needs #:steady-state #t" arrivals)))

(define (check-run-arguments subr threads on-generation out progress keep view)
  "Raise a usage error of SUBR for the first of the run keywords evolve and resume share that
is out of range."
  (define (need ok? what value) (require-argument subr ok? what value))
  (need (exact-in? threads 0 1024) "#:threads must be an integer in [0, 1024] (0: one per core)" threads)
  (need (or (not on-generation) (procedure? on-generation)) "#:on-generation must be #f or a procedure"
        on-generation)
  (need (or (not out) (and (string? out) (not (string-null? out)))) "#:out must be #f or a directory name"
        out)
  (need (boolean? progress) "#:progress must be #t or #f" progress)
  (need (exact-in? keep 1 #f) "#:keep must be an integer >= 1 (the newest checkpoints kept)" keep)
  (need (boolean? view) "#:view must be #t or #f" view))

(define (check-out-directory subr out)
  "Raise a usage error of SUBR unless the #:out directory OUT (when given) can be written: it is
created if missing and a file is written into it (atomically) and deleted, before the run, so
that a run is never lost at its end for want of a place to put its result."
  (when out
    (when (and (file-exists? out) (not (file-is-directory? out)))
      (raise-usage-error subr "#:out ~s exists and is not a directory" out))
    (catch #t
      (lambda ()
        (ensure-directory out)
        (let ((probe (format #f "~a/.evomotion-write-check.~a" out (getpid))))
          (%write-file-atomic probe "")
          (delete-file probe)))
      (lambda (key . args)
        (raise-usage-error subr "#:out ~s cannot be written (~a); checked before the run so that its result is not lost at the end"
                           out (condition-text (cons key args)))))))

(define (check-task-name subr task)
  "Raise a usage error of SUBR unless TASK's name can be written to and read back from a .gp
file and a checkpoint (a plain symbol: no spaces, parentheses, ';' or quotes)."
  (let ((name (task-name task)))
    (when name
      (require-argument subr (and (symbol? name) (plain-symbol? name))
                        "the task's name must be a plain symbol (no spaces, parentheses, ';', quotes or '#')" name))))

(define (plain-symbol? sym)
  "True if SYM is written by `write' as its own name and that name is a .gp symbol."
  (let ((text (symbol->string sym)))
    (and (not (string-null? text))
         (string=? text (call-with-output-string (lambda (port) (write sym port))))
         (not (string-any (lambda (c) (memv c '(#\; #\( #\) #\" #\' #\` #\, #\#))) text)))))

(define (check-breeding subr breeding)
  "Raise a usage error of SUBR unless BREEDING is an alist of (KEY . VALUE) over breeding-keys."
  (require-argument subr (and (list? breeding) (every pair? breeding))
                    "#:breeding must be an alist of evolve keywords and values, such as thesis-breeding" breeding)
  (for-each (lambda (entry)
              (require-argument subr (memq (car entry) breeding-keys)
                                (format #f "#:breeding: ~s is not a breeding keyword (~a)" (car entry)
                                        (string-join (map symbol->string breeding-keys) " "))
                                entry))
            breeding))


(define (check-seeds task seeds)
  "Raise a usage error unless every controller in SEEDS fits TASK."
  (require-argument "evolve" (list? seeds) "#:seeds must be a list of controllers" seeds)
  (for-each (lambda (c)
              (unless (controller? c) (raise-usage-error "evolve" "#:seeds must be controllers, not ~s" c))
              (unless (equal? (controller-dofs c) (task-dofs task))
                (raise-usage-error "evolve" "seed controller DOFs ~s differ from the task's ~s"
                                   (controller-dofs c) (task-dofs task)))
              ;; A seed whose genomes use only the task's primitives is re-read over the task's
              ;; set (initial-population); one using a primitive the task lacks is refused.
              (let ((extra (lset-difference eq? (controller-primitives c)
                                            (operator-set-names (task-operators task)))))
                (unless (null? extra)
                  (raise-usage-error "evolve" "a seed controller uses ~a, which the task's operators do not have: the seed's operators are ~a, the task's ~a"
                                     extra (operator-set-names (controller-operators c))
                                     (operator-set-names (task-operators task))))))
            seeds))

(define (controller-primitives c)
  "The primitive names C's genomes use, in the order of C's operator set."
  (let ((used (make-hash-table)))
    (for-each (lambda (d)
                (let walk ((x (with-input-from-string (genome->string (controller-genome c d)) read)))
                  (when (pair? x)
                    (hashq-set! used (car x) #t)
                    (for-each walk (cdr x)))))
              (controller-dofs c))
    (filter (lambda (name) (hashq-ref used name)) (operator-set-names (controller-operators c)))))

(define (over-task-operators c task)
  "The seed C with its genomes re-read over TASK's operator set (C's primitives being among
the task's, check-seeds): its genomes unchanged, its operator set the task's."
  (if (operator-set=? (controller-operators c) (task-operators task))
      c
      (make-controller (map (lambda (d) (cons d (string->genome (genome->string (controller-genome c d))
                                                                (task-operators task))))
                            (controller-dofs c))
                       #:creature (controller-creature c))))

(define (check-edits subr edits)
  "Raise a usage error in SUBR unless EDITS is a list of run edits (GENERATION KEY VALUE)."
  (unless (list? edits) (raise-usage-error subr "#:edits must be a list of (GENERATION KEY VALUE), not ~s" edits))
  (for-each (lambda (e)
              (unless (and (list? e) (= (length e) 3) (integer? (car e)) (exact? (car e)) (>= (car e) 0))
                (raise-usage-error subr "an edit must be (GENERATION KEY VALUE) with GENERATION >= 0, not ~s" e))
              (check-edit subr (cadr e) (caddr e) (format #f "the edit at generation ~a: " (car e))))
            edits))

(define (initial-population task settings seeds)
  "Generation 0: the SEEDS (re-read over the task's operator set), then random individuals
SEEDS .. POP-1, individual i drawn from the stream (seed, 0, i, Init). Under residual control
(the task setting control residual, track-task #:residual #t) each random genome T is drawn
within the limits less 3 nodes (2 levels) and wrapped as (* 0.1 (sin T)): corrections within
0.1 rad of the clip, near zero."
  (let* ((n (assq-ref settings 'pop))
         (k (min n (length seeds)))
         (draw (if (and (task-def task) (eq? (assq-ref (task-settings task) 'control) 'residual))
                   %random-residual-controllers
                   %random-controllers))
         (random (draw (assq-ref settings 'seed) k (- n k) (task-dofs task)
                       (task-operators task) (task-creature-name task)
                       (breed-options settings))))
    (list->vector
     (append (map (lambda (c) (%controller-with-meta (over-task-operators c task) '()))
                  (take seeds k))
             (vector->list random)))))

(define (with-checkpoint-directory dir subr thunk)
  "Call THUNK holding the lock of checkpoint directory DIR, or plainly when DIR is #f."
  (if dir (call-with-checkpoint-lock dir subr thunk) (thunk)))


(define (seconds-since start)
  "Wall-clock seconds since START (a get-internal-real-time value)."
  (exact->inexact (/ (- (get-internal-real-time) start) internal-time-units-per-second)))

(define (thread-count threads)
  "The simulation threads #:threads THREADS gives (0: one per core)."
  (if (and (integer? threads) (> threads 0)) threads ((@ (ice-9 threads) current-processor-count))))
