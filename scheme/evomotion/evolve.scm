;;; (evomotion evolve): the evolution loop, its results, resume and output files.
;;;
;;; One generation (docs/scheme.md, "Evolve"):
;;;   1. evaluate: simulation tasks run the population in C++ worker threads with Guile mode
;;;      released; identical controllers (by hash, verified) are simulated once, and records of
;;;      the previous generation are reused (elites, clones). Expression tasks evaluate here.
;;;   2. fitness: the task's fitness and style points on this thread, with the phase of this
;;;      generation. An error in them stops the run with an evomotion-error naming the
;;;      generation and individual (the previous checkpoint stays intact); a value that is not
;;;      a finite real counts as the worst (-inf.0), is reported, and is never the best.
;;;   3. statistics, a progress line on (current-output-port), the #:on-generation hook;
;;;   4. the checkpoint, if #:checkpoint DIR;
;;;   5. breeding into the next generation (streams named by seed, generation and index).
;;; Ctrl-C (SIGINT) during evolve sets a flag, checked between chunks of evaluations and
;;; between generations: the run stops cleanly at that boundary, keeping the last checkpoint.
;;; In the REPL evolve then returns the result so far (result-interrupted? is #t); outside it
;;; (a script, -c, piped input) the program exits with status 130. A second Ctrl-C restores the
;;; previous SIGINT behaviour. interrupt-evolution stops a run the same way but always returns.
(define-module (evomotion evolve)
  #:use-module (evomotion primitives)
  #:use-module (evomotion errors)
  #:use-module (evomotion operators)
  #:use-module (evomotion controllers)
  #:use-module (evomotion genomes)
  #:use-module (evomotion runs)
  #:use-module (evomotion fitness)
  #:use-module (evomotion tasks)
  #:use-module (evomotion checkpoints)
  #:use-module (evomotion viewer)
  #:use-module (evomotion report)
  #:use-module (evomotion edits)
  #:use-module (evomotion lineage)
  #:use-module (srfi srfi-1)
  #:use-module (srfi srfi-9)
  #:use-module (srfi srfi-9 gnu)
  #:use-module (srfi srfi-11)
  #:use-module (ice-9 format)
  #:export (evolve
            resume
            controller-intron-share
            result?
            result-best
            result-best-fitness
            result-best-run
            result-best-terms
            result-history
            result-population
            result-fitness
            result-generation
            result-complete?
            result-interrupted?
            result-task
            result-settings
            history->tsv
            write-stats
            write-result
            replay
            controller-task
            fitness-error?
            fitness-error-generation
            fitness-error-index
            interrupt-evolution))

(define-record-type <result>
  (make-result task settings generation population fitness history best best-fitness best-run
               best-terms complete? interrupted?)
  result?
  (task result-task)                ; the task evolved
  (settings result-settings)        ; the evolve settings alist
  (generation result-generation)    ; the last generation evaluated
  (population result-population)    ; its population, a vector of controllers
  (fitness result-fitness)          ; its fitness values, a vector (-inf.0 for invalid ones)
  (history result-history)          ; one alist per generation, oldest first
  (best result-best)                ; the best controller of the last generation evaluated
  (best-fitness result-best-fitness); its fitness
  (best-run result-best-run)        ; its run record (expression tasks: the controller)
  (best-terms result-best-terms)    ; its style-point terms ((NAME . PENALTY) ...)
  (complete? result-complete?)      ; #t if every generation ran
  (interrupted? result-interrupted?)); #t if Ctrl-C stopped the run

(set-record-type-printer! <result>
  (lambda (r port)
    (format port "#<result ~a generation ~a best ~a~a>" (or (task-name (result-task r)) "(unnamed)")
            (result-generation r) (result-best-fitness r)
            (cond ((result-interrupted? r) " interrupted") ((result-complete? r) "") (else " stopped")))))

;;; Fitness errors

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
  (let ((what (call-with-output-string
                (lambda (port) (print-exception port #f key args)))))
    (throw 'evomotion-error "evolve" "~A"
           (list (format #f "the fitness function failed on individual ~a of generation ~a: ~a"
                         index generation (string-trim-right what)))
           (list 'fitness-error generation index key args))))

;;; Interrupts

(define (interrupt-evolution)
  "Ask the running evolve (or resume) to stop at its next evaluation boundary, as Ctrl-C does:
it returns its result so far, with result-interrupted? true, and keeps its last checkpoint
(unlike Ctrl-C in a script, it never exits the program). Callable from an #:on-generation
hook or another thread."
  (%raise-interrupt))

;;; Settings

(define setting-keys
  '(pop generations seed tournament crossover mutation limit max-size oversize elitism
        selection init-min init-max dynamic-min))

(define (breed-options settings)
  "The breeding options alist of SETTINGS, as the primitives take them: #:limit 'dynamic is
a size limit at #:max-size (generation 0; see generation-breed-options for the others)."
  (map (lambda (entry) (if (equal? entry '(limit . dynamic)) '(limit . size) entry))
       (filter (lambda (entry) (memq (car entry) '(tournament crossover mutation limit max-size oversize
                                                     elitism selection init-min init-max)))
               settings)))

(define (largest-genome-size controller)
  "The node count of CONTROLLER's largest genome."
  (apply max (map (lambda (dof) (genome-size (controller-genome controller dof)))
                  (controller-dofs controller))))

(define (dynamic-limit settings best)
  "The size limit #:limit 'dynamic breeds the next generation under, given the current
generation's BEST controller: the size of its largest genome, at least #:dynamic-min and at
most #:max-size (Silva & Costa's heavy dynamic limit, adapted: docs/evolution.md)."
  (min (assq-ref settings 'max-size)
       (max (or (assq-ref settings 'dynamic-min) 1) (largest-genome-size best))))

(define (generation-breed-options settings population entry)
  "The breeding options for the generation after the one of POPULATION, whose history ENTRY
names its best: breed-options, with #:limit 'dynamic's size limit set from that best."
  (let ((options (breed-options settings)))
    (if (eq? (assq-ref settings 'limit) 'dynamic)
        (cons (cons 'max-size (dynamic-limit settings (vector-ref population (assq-ref entry 'best-index))))
              (alist-delete 'max-size options))
        options)))

(define (controller-intron-share controller)
  "The share of CONTROLLER's nodes, over all its genomes, that genome-simplify removes (0 to 1)."
  (let* ((genomes (map (lambda (dof) (controller-genome controller dof)) (controller-dofs controller)))
         (size (apply + (map genome-size genomes)))
         (kept (apply + (map (lambda (g) (genome-size (genome-simplify g))) genomes))))
    (if (zero? size) 0.0 (exact->inexact (/ (- size kept) size)))))

;;; Statistics

(define (valid-fitness? f)
  "True for a finite real."
  (and (real? f) (not (nan? f)) (not (inf? f))))

(define (median sorted)
  "The median of the sorted list SORTED (0 when empty)."
  (let ((n (length sorted)))
    (cond ((zero? n) 0.0)
          ((odd? n) (list-ref sorted (quotient n 2)))
          (else (/ (+ (list-ref sorted (- (quotient n 2) 1)) (list-ref sorted (quotient n 2))) 2)))))

(define (best-index fitness)
  "The index of the highest valid fitness in the vector FITNESS (the first on ties); 0 if none
is valid."
  (let loop ((i 0) (best #f))
    (if (= i (vector-length fitness))
        (or best 0)
        (let ((f (vector-ref fitness i)))
          (loop (+ i 1)
                (if (and (valid-fitness? f) (or (not best) (> f (vector-ref fitness best)))) i best))))))

(define (distinct-count population)
  "The number of structurally distinct controllers in POPULATION (by controller-hash)."
  (controllers-distinct-count population))

(define (best-run-columns run)
  "The history columns about the best's run RUN: distance (the root's displacement along +Z
in metres, relative to the scene), body-lengths (that distance over the root body's height,
appendix A's characterHeight) and steps; none for an expression task (RUN is not a run
record)."
  (if (not (run-record? run))
      '()
      (let ((d (- (vector-ref (run-final-position run) 2) (vector-ref (run-start-position run) 2))))
        `((distance . ,d)
          (body-lengths . ,(if (zero? (run-body-height run)) 0.0 (/ d (run-body-height run))))
          (steps . ,(run-steps run))))))

(define (generation-entry generation population fitness terms phase invalid limit records)
  "The history entry of one generation, bred under the size or depth LIMIT; RECORDS are the
generation's run records (the best's distance and steps are kept)."
  (let* ((valid (sort-fitness (filter valid-fitness? (vector->list fitness))))
         (n (length valid))
         (best (best-index fitness))
         (sizes (map %controller-size (vector->list population))))
    `((generation . ,generation)
      (best . ,(if (zero? n) -inf.0 (vector-ref fitness best)))
      (mean . ,(if (zero? n) 0.0 (/ (apply + valid) n)))
      (median . ,(exact->inexact (median valid)))
      (mean-size . ,(exact->inexact (/ (apply + sizes) (length sizes))))
      (distinct . ,(distinct-count population))
      (invalid . ,invalid)
      (phase . ,(exact->inexact phase))
      (best-index . ,best)
      (best-size . ,(%controller-size (vector-ref population best)))
      (best-introns . ,(controller-intron-share (vector-ref population best)))
      (limit . ,limit)
      ,@(best-run-columns (vector-ref records best))
      (terms . ,(vector-ref terms best)))))

(define base-columns
  ;; The stats.tsv columns every history has, in order.
  '(generation best mean median mean-size distinct invalid phase best-size best-introns limit))

(define run-columns
  ;; The columns about the best's run, after base-columns (simulation tasks only).
  '(distance body-lengths steps))

(define (history->tsv history)
  "The history as TSV text: a header line, then one row per generation: generation, best,
mean, median, mean-size, distinct, invalid, phase, best-size, best-introns (the share of the
best controller's nodes that genome-simplify removes), limit (the size or depth limit the
generation was bred under); for simulation tasks distance (the best's displacement along +Z
in metres), body-lengths (that over the root body's height) and steps (the best's run
length); then one column per style-point term of the best individual (its raw penalty).
read-stats (evomotion report) reads it back."
  (require-argument "history->tsv" (and (list? history) (every history-entry? history))
                    "the history must be a list of history entries (result-history)" history)
  (let* ((term-names (if (null? history) '() (map car (assq-ref (car history) 'terms))))
         (edits? (any (lambda (entry) (assq 'edits entry)) history)) ; runs edited live (evomotion edits)
         (columns (append base-columns
                          (filter (lambda (c) (and (pair? history) (assq c (car history)))) run-columns))))
    (call-with-output-string
      (lambda (port)
        (display (string-join (map symbol->string (append columns term-names (if edits? '(edits) '()))) "\t") port)
        (newline port)
        (for-each
         (lambda (entry)
           (display (string-join
                     (map (lambda (v) (call-with-output-string (lambda (p) (write v p))))
                          (append (map (lambda (c) (assq-ref entry c)) columns)
                                  (map (lambda (t) (or (assq-ref (assq-ref entry 'terms) t) 0)) term-names)
                                  (if edits? (list (or (assq-ref entry 'edits) '())) '())))
                     "\t")
                    port)
           (newline port))
         history)))))

(define (history-entry? e)
  "True for a history entry: an alist with a generation, a best and its terms."
  (and (list? e) (every pair? e) (assq 'generation e) (assq 'best e) (list? (assq-ref e 'terms))))

(define (write-stats history file)
  "Write HISTORY as TSV (see history->tsv) to FILE, atomically."
  (require-argument "write-stats" (and (list? history) (every history-entry? history))
                    "the history must be a list of history entries (result-history)" history)
  (require-argument "write-stats" (and (string? file) (not (string-null? file))) "the file must be a file name" file)
  (%write-file-atomic file (history->tsv history)))

;;; Progress

(define (progress-bar port)
  "A progress procedure (DONE TOTAL) drawing a bar of the generation's simulations on PORT, or
#f when PORT is not a terminal."
  (and (false-if-exception (isatty? port))
       (lambda (done total)
         (let* ((width 30) (filled (if (zero? total) width (quotient (* width done) total))))
           (format port "\r  simulating [~a~a] ~a/~a runs" (make-string filled #\#)
                   (make-string (- width filled) #\space) done total)
           (when (= done total) (format port "\r~a\r" (make-string (+ width 40) #\space)))
           (force-output port)))))

(define (eta g first generations begun)
  "Seconds left, estimated from the time since BEGUN (when generation FIRST started) over the
generations FIRST..G done in this call; #f after the last generation."
  (let ((done (+ 1 (- g first))) (left (- generations g 1)))
    (and (> left 0)
         (* left (/ (- (get-internal-real-time) begun) 1.0 internal-time-units-per-second done)))))

(define (duration seconds)
  "SECONDS as 42s, 3m05s or 1h02m."
  (let ((s (inexact->exact (round seconds))))
    (cond ((< s 60) (format #f "~as" s))
          ((< s 3600) (format #f "~am~2,'0ds" (quotient s 60) (remainder s 60)))
          (else (format #f "~ah~2,'0dm" (quotient s 3600) (quotient (remainder s 3600) 60))))))

(define (best-sparkline history port)
  "A sparkline of the best fitness over the last 20 generations of HISTORY: block characters
on a UTF-8 PORT, their ASCII look-alikes otherwise."
  (let ((s (sparkline (map (lambda (e) (assq-ref e 'best)) history) #:width 20)))
    (if (string-ci=? (or (port-encoding port) "") "UTF-8")
        s
        (string-map (lambda (c)
                      (let ((i (string-index "\u2581\u2582\u2583\u2584\u2585\u2586\u2587\u2588" c)))
                        (if i (string-ref "_.,-=+*#" i) c)))
                    s))))

(define (style-points-note entry history)
  "A note when the best fitness fell from the previous generation while the best's distance
did not (so the style points' phase, which grew, lowered it), else \"\"."
  (let ((previous (and (> (length history) 1) (list-ref history (- (length history) 2)))))
    (if (and previous
             (< (assq-ref entry 'best) (assq-ref previous 'best))
             (> (assq-ref entry 'phase) (assq-ref previous 'phase))
             (or (not (assq-ref entry 'distance)) (not (assq-ref previous 'distance))
                 (>= (assq-ref entry 'distance) (assq-ref previous 'distance))))
        (format #f "  (fell: style points phase in, phase ~,2f)" (assq-ref entry 'phase))
        "")))

(define (progress-line entry history seconds port generations eta)
  "Print the progress line of one generation of GENERATIONS: the best's phased fitness, its
distance (m and body lengths) and steps, the mean, size and distinct count, the time and the
estimated time left (ETA seconds, or #f), a note when the style points lowered the best, and
a sparkline of the best fitness."
  (format port "gen ~3d/~a  best ~9,4f~a  mean ~9,4f  size ~6,1f  distinct ~4d~a  ~,2fs~a~a  ~a~%"
          (assq-ref entry 'generation) generations (assq-ref entry 'best)
          (if (assq-ref entry 'distance)
              (format #f "  ~,2f m (~,1f body lengths) ~a steps" (assq-ref entry 'distance)
                      (assq-ref entry 'body-lengths) (assq-ref entry 'steps))
              "")
          (assq-ref entry 'mean)
          (assq-ref entry 'mean-size) (assq-ref entry 'distinct)
          (if (zero? (assq-ref entry 'invalid)) "" (format #f "  invalid ~a" (assq-ref entry 'invalid)))
          seconds (if eta (format #f "  ~a left" (duration eta)) "")
          (style-points-note entry history) (best-sparkline history port))
  (force-output port))

;;; The loop

;;; A generation's records are scored as they arrive (%evaluate's READY procedure), in index
;;; order, while the later episodes still run: on a cluster rank 0 would otherwise sit idle
;;; and then score the whole population after the last record (docs/cluster.md, "Overlap").
;;; The scores are the same either way; only the moment they are computed moves.

(define (make-scorer task generation generations n)
  "A scorer of the N records of GENERATION on TASK: a procedure (START END RECORDS) that scores
entries START..END-1 of the vector RECORDS, in order. A fitness that raises is a fitness
error naming the individual; one that is not a finite real is kept for scorer-results."
  (let* ((phase ((task-phase task) generation generations))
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
          (lambda (key . args) (raise-fitness-error generation current key args)))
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

(define (evaluate-population task evaluator population progress scorer)
  "The records of POPULATION (a vector), or #f if interrupted; SCORER scores them as they arrive."
  (if (task-def task)
      (%evaluate evaluator population progress (lambda (start end records) (scorer 'feed start end records)))
      (list->vector (map (task-evaluate task) (vector->list population)))))

(define* (best-controller population fitness entry task settings #:optional (lineage #f))
  "The best controller of a generation, with its metadata (and its index and main line when
LINEAGE, the run's lineage table, is given)."
  (let ((c (vector-ref population (assq-ref entry 'best-index))))
    (%make-controller-with-meta c entry task settings
                                (if lineage
                                    (lineage-meta lineage (assq-ref entry 'generation) (assq-ref entry 'best-index))
                                    '()))))

(define (encode-setting value)
  "A task setting VALUE as .gp metadata data (numbers, symbols, lists): #t and #f as true
and false, a vector as (vector X ...), a list of trace channel strings as (trace DATUM ...)."
  (cond ((eq? value #t) 'true)
        ((eq? value #f) 'false)
        ((vector? value) (cons 'vector (vector->list value)))
        ((and (pair? value) (every string? value))
         (cons 'trace (map (lambda (s) (with-input-from-string s read)) value)))
        ((list? value) (cons 'list value))
        (else value)))

(define (decode-setting datum)
  "The task setting encode-setting wrote as DATUM."
  (cond ((eq? datum 'true) #t)
        ((eq? datum 'false) #f)
        ((and (pair? datum) (eq? (car datum) 'vector)) (list->vector (cdr datum)))
        ((and (pair? datum) (eq? (car datum) 'trace)) (map input->string (cdr datum)))
        ((and (pair? datum) (eq? (car datum) 'list)) (cdr datum))
        (else datum)))

(define (settings-meta task)
  "TASK's simulator settings that differ from those of the task registered under its name (all
of them if none is), as (task-settings (KEY ENCODED) ...) metadata, or '()."
  (let* ((base (and (task-name task) (find-task (task-name task))))
         (base-settings (if (and base (task-def base)) (task-settings base) '()))
         (changed (filter (lambda (e) (not (equal? (assq (car e) base-settings) e))) (task-settings task))))
    (if (null? changed)
        '()
        `((task-settings . ,(map (lambda (e) (list (car e) (encode-setting (cdr e)))) changed))))))

(define* (%make-controller-with-meta c entry task settings #:optional (more '()))
  "C with (fitness F) (generation G) (phase P) (seed S) (task NAME) (task-settings ...)
metadata, enough for replay to rebuild the task and score the run as evolve did, then MORE."
  (let ((f (assq-ref entry 'best)))
    (%string->controller
     (controller->string c #:meta `(,@(if (valid-fitness? f) `((fitness . ,f)) '())
                                    (generation . ,(assq-ref entry 'generation))
                                    (phase . ,(assq-ref entry 'phase))
                                    (seed . ,(assq-ref settings 'seed))
                                    ,@(if (task-name task) `((task . ,(task-name task))) '())
                                    ,@(if (task-def task) (settings-meta task) '())
                                    ,@more))
     (task-operators task) "best")))

(define*/checked (controller-task controller #:key (task #f) (who "controller-task"))
  "The task CONTROLLER (e.g. read from a best.gp) was evolved on: #:task, else the task
registered under its (task NAME) metadata, with its (task-settings ...) applied. A name that
is not registered is a usage error (WHO names the procedure)."
  (require-argument who (controller? controller) "the first argument must be a controller" controller)
  (require-argument who (or (not task) (task? task)) "#:task must be #f or a task" task)
  (let* ((meta (controller-meta controller))
         (name (assq-ref meta 'task))
         (base (or task (and name (find-task name))
                   (raise-usage-error who "the controller names the task ~a, which is not registered; register-task! it or pass #:task"
                                      name)))
         (changes (map (lambda (item) (cons (car item) (decode-setting (cadr item))))
                       (or (assq-ref meta 'task-settings) '()))))
    (if (and (pair? changes) (task-def base)) (task-with base #:settings changes) base)))

(define*/checked (replay file #:key (task #f))
  "Rebuild the task a best.gp FILE (written by evolve's #:out or write-result) was evolved on
(controller-task) and score the controller as evolve did; returns two values: the fitness and
the run record. The fitness is scored at the file's (phase P) (1.0 if absent); for a file
evolve wrote it equals the file's (fitness F) exactly."
  (require-argument "replay" (and (string? file) (not (string-null? file))) "the first argument must be a file name" file)
  (require-argument "replay" (or (not task) (task? task)) "#:task must be #f or a task" task)
  (let* ((c (read-controller file))
         (t (controller-task c #:task task #:who "replay"))
         (run (if (task-def t) (simulate c t) ((task-evaluate t) c)))
         (phase (or (assq-ref (controller-meta c) 'phase) 1.0)))
    (let-values (((f terms) (score (task-fitness t) (task-style-points t) run phase)))
      (values (if (real? f) (exact->inexact f) f) run))))

(define* (run-loop task settings generation population limit history checkpoint-dir on-generation
                  threads progress? keep view? #:optional (lineage (make-lineage-table)) (origins #f) (initial 0))
  "Evolve from GENERATION (whose POPULATION, bred under the size or depth LIMIT, is not
evaluated yet) to the last generation. LINEAGE is the run's lineage table, ORIGINS what %breed
said of POPULATION (#f for generation 0, whose first INITIAL individuals are seeds)."
  (let* ((generations (assq-ref settings 'generations))
         (seed (assq-ref settings 'seed))
         (evaluator (and (task-def task) (%make-evaluator (task-def task) threads)))
         (out (current-output-port))
         (bar (and progress? (progress-bar out)))
         (begun (get-internal-real-time)))
    (let ((live (current-live-hook))) (when live (live 'start task settings generation)))
    (let loop ((g generation) (pop population) (limit limit) (history history) (last #f) (settings settings)
               (origins origins))
      (let* ((start (get-internal-real-time))
             (pop (inject-at task settings g pop))             ; edits: controllers injected at g
             (scorer (make-scorer (task-at task settings g) g generations (vector-length pop)))
             (records (evaluate-population task evaluator pop bar scorer)))
        (if (not records)
            (finish task settings last history #f #t checkpoint-dir)
            (let-values (((fitness terms phase invalid) (scorer-results scorer records g)))
              (let* ((entry (with-edits (generation-entry g pop fitness terms phase invalid limit records) settings g pop))
                     (history (append history (list entry)))
                     (best (assq-ref entry 'best-index))
                     (_ (lineage-add! lineage g origins fitness initial (injected-slots settings g (vector-length pop))))
                     (state (list g pop fitness (vector-ref records best) entry lineage)))
                (when progress?
                  (progress-line entry history
                                 (/ (- (get-internal-real-time) start) 1.0 internal-time-units-per-second) out
                                 generations
                                 (eta g generation generations begun)))
                (when (and view? (task-def task))
                  (show-now (best-controller pop fitness entry task settings lineage) task
                            #:generation g #:fitness (assq-ref entry 'best) #:terms (assq-ref entry 'terms)))
                (let* ((hook (and on-generation (on-generation entry)))
                       (live ((or (current-live-hook) (lambda args '())) 'generation g pop fitness entry))
                       (settings (if (pair? live) (settings-with-edits settings (map (lambda (e) (cons (+ g 1) e)) live))
                                     settings)))
                  (when checkpoint-dir
                    (write-checkpoint checkpoint-dir #:task-name (task-name task)
                                      #:task-settings (task-settings task) #:settings settings
                                      #:generation g #:fitness fitness #:history history
                                      #:population pop #:keep keep #:lineage (lineage-records lineage)))
                  (cond ((>= (+ g 1) generations) (finish task settings state history #t #f checkpoint-dir))
                        ((%interrupted?) (finish task settings state history #f #t checkpoint-dir))
                        ((or (eq? hook 'stop) (eq? live 'stop)) (finish task settings state history #f #f checkpoint-dir))
                        (else
                         (let ((options (generation-breed-options (settings-at settings (+ g 1)) pop entry)))
                           (call-with-values (lambda () (%breed seed g pop fitness options))
                             (lambda (next counts origins)
                               (loop (+ g 1) next (assq-ref options 'max-size) history state settings
                                     origins))))))))))))))

(define (injected-slots settings g n)
  "The slots of a population of N that edits of SETTINGS inject into at generation G."
  (let ((k (count (lambda (e) (eq? (car e) 'inject)) (edits-at settings g))))
    (map (lambda (j) (- n 1 j)) (iota (min k n)))))

(define (with-edits entry settings g pop)
  "The history ENTRY of generation G (population POP) with (edits (KEY VALUE) ...) added when
edits of SETTINGS take effect at G, an injected controller as (inject SLOT HASH); ENTRY itself
otherwise."
  (let ((edits (edits-at settings g)) (n (vector-length pop)))
    (if (null? edits)
        entry
        (append entry
                `((edits . ,(let loop ((edits edits) (k 0))
                              (cond ((null? edits) '())
                                    ((eq? (caar edits) 'inject)
                                     (cons (if (< k n) (list 'inject (- n 1 k) (controller-hash (vector-ref pop (- n 1 k))))
                                               '(inject dropped))
                                           (loop (cdr edits) (+ k 1))))
                                    (else (cons (car edits) (loop (cdr edits) k)))))))))))

(define (finish task settings state history complete? interrupted? checkpoint-dir)
  "The result of a run whose last evaluated generation is STATE (G POP FITNESS BEST-RUN ENTRY),
or #f when nothing was evaluated."
  (when interrupted?
    ;; On its own line: the in-generation bar (or the terminal's ^C) may be on this one.
    (when (false-if-exception (isatty? (current-output-port))) (newline))
    (format #t "interrupted: stopped~a~a~%"
            (if state (format #f " after generation ~a" (car state)) " before the first generation finished")
            (if checkpoint-dir
                (format #f "; checkpoints kept in ~a (continue with (resume ~s))" checkpoint-dir checkpoint-dir)
                ""))
    ;; Ctrl-C outside a REPL (a script, -c, piped input, --config) ends the program here, after
    ;; the checkpoint, with the shell's status for SIGINT; in the REPL (and for
    ;; interrupt-evolution) evolve returns the interrupted result.
    (when (and (%interrupt-signalled?) (batch-mode?))
      (force-output (current-output-port))
      (exit 130)))
  (if (not state)
      (make-result task settings #f #f #f history #f #f #f '() #f interrupted?)
      (let* ((g (list-ref state 0)) (pop (list-ref state 1)) (fitness (list-ref state 2))
             (entry (list-ref state 4)))
        (make-result task settings g pop fitness history
                     (best-controller pop fitness entry task settings (and (> (length state) 5) (list-ref state 5)))
                     (assq-ref entry 'best) (list-ref state 3) (assq-ref entry 'terms)
                     complete? interrupted?))))

(define (with-interrupts thunk)
  "Call THUNK with SIGINT caught as a flag (restored afterwards). A live run (start-evolve)
leaves SIGINT to the REPL: run-stop! stops it."
  (if (current-live-hook)
      (thunk)
      (dynamic-wind (lambda () (%catch-interrupts #t)) thunk (lambda () (%catch-interrupts #f)))))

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
              (check-edit subr (cadr e) (caddr e)))
            edits))

(define (initial-population task settings seeds)
  "Generation 0: the SEEDS (re-read over the task's operator set), then random individuals
SEEDS .. POP-1, individual i drawn from the stream (seed, 0, i, Init)."
  (let* ((n (assq-ref settings 'pop))
         (k (min n (length seeds)))
         (random (%random-controllers (assq-ref settings 'seed) k (- n k) (task-dofs task)
                                      (task-operators task) (task-creature-name task)
                                      (breed-options settings))))
    (list->vector
     (append (map (lambda (c) (%string->controller (controller->string (over-task-operators c task) #:meta '())
                                                   (task-operators task) "seed"))
                  (take seeds k))
             (vector->list random)))))

(define* (evolve task #:key (pop 500) (generations 50) (seed 1) (threads 0) (tournament 10)
                 (crossover 0.9) (mutation 0.1) (limit 'size) (max-size 200) (oversize 'mixed)
                 (elitism 1) (selection 'tournament) (init-min 2) (init-max 6) (dynamic-min 20)
                 (seeds '()) (checkpoint #f) (keep 3) (on-generation #f) (out #f) (progress #t)
                 (view #f) (overwrite #f) (edits '()) #:allow-other-keys #:rest keywords)
  "Evolve controllers for TASK and return a result (result-best, result-best-fitness,
result-history, ...). #:pop individuals (default 500) for #:generations generations
(default 50) from #:seed (1); #:threads simulation workers (0, the default: one per core;
results do not depend on it); breeding by #:selection ('tournament of #:tournament 10, or
'roulette), #:crossover 0.9 and #:mutation 0.1 rates, #:elitism 1 best copied, size
(#:limit 'size) or depth ('depth) limit #:max-size 200, or 'dynamic: a size limit
that follows the size of each generation's best (its largest genome, at least #:dynamic-min,
at most #:max-size; Silva & Costa 2005, docs/evolution.md), oversized children handled by
#:oversize ('koza, 'regenerate or 'mixed, the default; thesis 5.5); generation 0 by ramped
half-and-half over depths #:init-min 2 .. #:init-max 6, after the controllers in #:seeds.
#:checkpoint DIR writes a checkpoint per generation (the newest #:keep 3 kept; see resume) into
a directory that holds no checkpoints yet, which the run locks while it runs; #:overwrite #t
replaces the checkpoints already there (deleted once the new run has written its first).
#:on-generation is called with each generation's history entry; returning 'stop ends the
run. #:out DIR writes best.gp, best.bvh and best.glb (simulation tasks), stats.tsv,
fitness.svg, run.scm and the run report report.html at the end. #:progress #f silences the
progress lines. Ctrl-C stops the run after the current evaluations, keeping the checkpoint: in
the REPL evolve returns the result so far (result-interrupted?), in a script the program exits
with status 130. #:view #t shows each generation's best in the live viewer window (show-now) while the
run goes on; closing the window does not stop the run. #:edits is a list of run edits
((GENERATION KEY VALUE) ...), as a live run records them (run-edits; docs/laboratory.md, \"Live
runs\"), applied at their generations: the replay of a run steered live."
  ;; Every argument is checked before any work (docs/scheme.md, "Errors").
  (check-keywords "evolve" evolve keywords)
  (require-argument "evolve" (task? task) "the first argument must be a task" task)
  (check-evolve-arguments pop generations seed tournament crossover mutation limit max-size oversize
                          elitism selection init-min init-max dynamic-min)
  (check-run-arguments "evolve" threads on-generation out progress keep view)
  (require-argument "evolve" (boolean? overwrite) "#:overwrite must be #t or #f" overwrite)
  (when checkpoint (check-checkpoint-directory checkpoint "evolve" "#:checkpoint"))
  (check-task-name "evolve" task)
  (check-seeds task seeds)
  (check-edits "evolve" edits)
  (let ((settings (settings-with-edits `((pop . ,pop) (generations . ,generations) (seed . ,seed)
                    ,@(evolution-options #:tournament tournament #:crossover crossover #:mutation mutation
                                         #:limit limit #:max-size max-size #:oversize oversize
                                         #:elitism elitism #:selection selection
                                         #:init-min init-min #:init-max init-max)
                    ,@(if (eq? limit 'dynamic) `((dynamic-min . ,dynamic-min)) '()))
                                       edits)))
    (let* ((start (get-internal-real-time))
           (result (with-checkpoint-directory checkpoint "evolve"
                     (lambda ()
                       (when checkpoint (claim-checkpoint-directory checkpoint "evolve" overwrite))
                       (with-interrupts
                        (lambda ()
                          (run-loop task settings 0 (initial-population task settings seeds) max-size '()
                                    checkpoint on-generation threads progress keep view
                                    (make-lineage-table) #f (min pop (length seeds)))))))))
      (when out (write-result result out #:seconds (seconds-since start) #:threads (thread-count threads)))
      result)))

(define (with-checkpoint-directory dir subr thunk)
  "Call THUNK holding the lock of checkpoint directory DIR, or plainly when DIR is #f."
  (if dir (call-with-checkpoint-lock dir subr thunk) (thunk)))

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

(define (exact-in? x lo hi)
  "True for an exact integer in [LO, HI] (HI #f: no upper bound)."
  (and (exact-integer? x) (>= x lo) (or (not hi) (<= x hi))))

(define (check-evolve-arguments pop generations seed tournament crossover mutation limit max-size
                                oversize elitism selection init-min init-max dynamic-min)
  "Raise a usage error of evolve, naming the keyword, the value and what is accepted, for the
first breeding setting out of range."
  (define (need ok? what value) (require-argument "evolve" ok? what value))
  (need (exact-in? pop 1 #f) "#:pop must be a positive integer" pop)
  (need (exact-in? generations 1 #f) "#:generations must be a positive integer" generations)
  (need (exact-in? seed 0 (- (expt 2 64) 1)) "#:seed must be an integer in [0, 2^64)" seed)
  (need (exact-in? tournament 1 #f) "#:tournament must be a positive integer" tournament)
  (need (and (real? crossover) (<= 0 crossover 1)) "#:crossover must be a rate in [0, 1]" crossover)
  (need (and (real? mutation) (<= 0 mutation 1)) "#:mutation must be a rate in [0, 1]" mutation)
  (need (memq limit '(size depth dynamic)) "#:limit must be 'size, 'depth or 'dynamic" limit)
  (need (exact-in? max-size 1 #f) "#:max-size must be a positive integer" max-size)
  (need (or (not (eq? limit 'depth)) (<= max-size %max-genome-depth))
        (format #f "#:max-size of a depth limit must be at most ~a (the deepest genome a .gp file holds)"
                %max-genome-depth)
        max-size)
  (need (memq oversize '(koza regenerate mixed)) "#:oversize must be 'koza, 'regenerate or 'mixed" oversize)
  (need (exact-in? elitism 0 pop) (format #f "#:elitism must be an integer in [0, #:pop ~a]" pop) elitism)
  (need (memq selection '(tournament roulette)) "#:selection must be 'tournament or 'roulette" selection)
  (need (exact-in? init-min 1 %max-genome-depth)
        (format #f "#:init-min must be an integer in [1, ~a]" %max-genome-depth) init-min)
  (need (exact-in? init-max init-min %max-genome-depth)
        (format #f "#:init-max must be an integer in [#:init-min ~a, ~a]" init-min %max-genome-depth) init-max)
  (need (exact-in? dynamic-min 1 #f) "#:dynamic-min must be a positive integer" dynamic-min))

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

;; The deepest genome a .gp file holds (interp's kMaxGenomeDepth).
(define %max-genome-depth 998)

(define* (resume dir #:key (task #f) (threads 0) (on-generation #f) (out #f) (progress #t) (keep 3)
                 (generations #f) (view #f) (edits #f) #:allow-other-keys #:rest keywords)
  "Continue the run checkpointed in DIR and return its result, exactly as the uninterrupted run
would have ended. The task is the one registered under the name the checkpoint records
(walk-task, balance-task, or any registered with register-task!), with the checkpoint's task
settings applied; #:task gives it explicitly instead. If the newest checkpoint cannot be read
or is inconsistent, resume says why and uses the previous one. #:generations (a positive
integer) extends (or shortens) the run. #:view #t as in evolve. The run locks DIR while it
runs. #:edits, a list of run edits whose start is the checkpoint's own (the edits of a later
checkpoint of the same run, say), replaces them: replay-run resumes the oldest checkpoint with
the newest one's edits."
  (check-keywords "resume" resume keywords)
  (when edits (check-edits "resume" edits))
  (check-checkpoint-directory dir "resume" "the checkpoint directory")
  (require-argument "resume" (or (not task) (task? task)) "#:task must be #f or a task" task)
  (check-run-arguments "resume" threads on-generation out progress keep view)
  (require-argument "resume" (or (not generations) (exact-in? generations 1 #f))
                    "#:generations must be #f (the checkpoint's) or a positive integer" generations)
  (unless (file-exists? dir)
    (raise-usage-error "resume" "the checkpoint directory ~s does not exist" dir))
  (when (null? (checkpoint-files dir))
    (raise-usage-error "resume" "~s holds no checkpoint files (checkpoint-NNNNNN.scm): nothing to resume" dir))
  (call-with-checkpoint-lock dir "resume"
    (lambda () (resume-locked dir task threads on-generation out progress keep generations view edits))))

(define (resume-locked dir task threads on-generation out progress keep generations view edits)
  "resume, once its arguments are checked and DIR is locked."
  (let loop ((files (checkpoint-files dir)) (reasons '()))
    (when (null? files)
      (throw 'evomotion-error "resume" "~A"
             (list (format #f "no readable checkpoint in ~a:~{~%  ~a~}" dir (reverse reasons))) #f))
    (let* ((file (car files))
           (peek (catch #t (lambda () (read-checkpoint-header file)) (lambda args #f)))
           ;; A task that is not registered is not a fault of the file: say so, at once.
           (t (and peek (resolve-task task peek)))
           (header (and t
                        (catch #t
                          (lambda ()
                            (cons t (read-checkpoint file
                                                     (lambda (text) (%string->controller text (task-operators t) file))
                                                     #:dofs (task-dofs t))))
                          (lambda (key . args)
                            (let ((why (string-trim-right (call-with-output-string
                                                            (lambda (port) (print-exception port #f key args))))))
                              (format #t "resume: cannot use ~a: ~a~%" file why)
                              (set! reasons (cons why reasons)))
                            #f)))))
      (when (not peek)
        (format #t "resume: cannot use ~a: its header is unreadable~%" file)
        (set! reasons (cons (format #f "~a: its header is unreadable" file) reasons)))
      (if (not header)
          (begin
            (unless (null? (cdr files)) (format #t "resume: using the previous checkpoint ~a~%" (cadr files)))
            (loop (cdr files) reasons))
          (let* ((t (car header))
                 (cp (cdr header))
                 (settings (let ((s (checkpoint-ref cp 'settings)))
                             (if generations
                                 (cons (cons 'generations generations) (alist-delete 'generations s))
                                 s)))
                 (settings (if edits (resume-edits file settings edits) settings))
                 (g (checkpoint-ref cp 'generation))
                 (pop (checkpoint-ref cp 'population))
                 (fitness (checkpoint-ref cp 'fitness))
                 (history (checkpoint-ref cp 'history))
                 (start (get-internal-real-time))
                 (lineage (data->lineage-table (or (checkpoint-ref cp 'lineage) '())))
                 (result
                  (with-interrupts
                   (lambda ()
                     (if (>= (+ g 1) (assq-ref settings 'generations))
                         (rescore-final t settings g pop fitness history lineage)
                         (let ((options (generation-breed-options (settings-at settings (+ g 1)) pop (last history))))
                           (call-with-values (lambda () (%breed (assq-ref settings 'seed) g pop fitness options))
                             (lambda (next counts origins)
                               (run-loop t settings (+ g 1) next (assq-ref options 'max-size)
                                         history dir on-generation threads progress keep view
                                         lineage origins 0)))))))))
            (when out (write-result result out #:seconds (seconds-since start) #:threads (thread-count threads)))
            result)))))

(define (resume-edits file settings edits)
  "SETTINGS with EDITS for its recorded edits, which must begin with those SETTINGS (read from
checkpoint FILE) records."
  (check-edits "resume" edits)
  (let ((own (settings-edits settings)))
    (unless (and (<= (length own) (length edits)) (equal? own (list-head edits (length own))))
      (raise-usage-error "resume" "#:edits must begin with the edits checkpoint ~a records: ~s" file own))
    (settings-with-edits (alist-delete 'edits settings) edits)))

(define (read-checkpoint-header file)
  "The task name and task settings of checkpoint FILE (read from its first forms)."
  (unless (eq? (stat:type (stat file)) 'regular) (error "not a regular file:" file))
  (call-with-input-file file
    (lambda (port)
      (let loop ((acc '()))
        (let ((form (read port)))
          (if (or (eof-object? form) (and (pair? form) (eq? (car form) 'controller)))
              acc
              (loop (if (pair? form) (cons (cons (car form) (and (pair? (cdr form)) (cadr form))) acc) acc))))))))

(define (resolve-task given header)
  "The task to resume with: GIVEN, or the one registered under the checkpoint's task name, with
the checkpoint's task settings applied."
  (let* ((name (assq-ref header 'task))
         (base (or given (and (symbol? name) (find-task name))
                   (raise-usage-error "resume"
                                      "the checkpoint's task ~s is not registered (registered: ~a); (register-task! TASK '~a) with the task the run used, or pass #:task"
                                      name (string-join (map symbol->string (sort (registered-tasks) (lambda (a b) (string<? (symbol->string a) (symbol->string b))))) " ")
                                      name))))
    (if (task-def base)
        (task-with base #:settings (or (assq-ref header 'task-settings) '()))
        base)))

(define* (rescore-final task settings g pop fitness history #:optional (lineage #f))
  "The result of a run that had already finished at checkpoint generation G."
  (let* ((entry (last history))
         (best (vector-ref pop (assq-ref entry 'best-index)))
         (run (if (task-def task) (simulate best task) ((task-evaluate task) best))))
    (finish task settings (list g pop fitness run entry lineage) history #t #f #f)))

;;; Output files

(define (seconds-since start)
  "Wall-clock seconds since START (a get-internal-real-time value)."
  (exact->inexact (/ (- (get-internal-real-time) start) internal-time-units-per-second)))

(define (thread-count threads)
  "The simulation threads #:threads THREADS gives (0: one per core)."
  (if (and (integer? threads) (> threads 0)) threads ((@ (ice-9 threads) current-processor-count))))

(define* (write-result result dir #:key (seconds #f) (threads #f))
  "Write RESULT's best.gp, best.bvh (30 fps) and best.glb (simulation tasks), stats.tsv,
fitness.svg and fitness.png (plot-run, from the stats.tsv read back) into DIR, then run.scm (SECONDS of wall
time, THREADS, task and settings) and report.html (the run report, docs/scheme.md)."
  (require-argument "write-result" (result? result) "the first argument must be a result (of evolve or resume)"
                    result)
  (require-argument "write-result" (and (string? dir) (not (string-null? dir)))
                    "the second argument must be a directory name" dir)
  (when (and (file-exists? dir) (not (eq? (stat:type (stat dir)) 'directory)))
    (raise-usage-error "write-result" "~s exists and is not a directory" dir))
  (ensure-directory dir)
  (write-stats (result-history result) (string-append dir "/stats.tsv"))
  (unless (null? (result-history result))
    (plot-run dir))
  (when (result-best result)
    (write-controller (result-best result) (string-append dir "/best.gp"))
    (when (task-def (result-task result))
      (export-bvh (result-best result) (result-task result) (string-append dir "/best.bvh"))
      (export-gltf (result-best result) (result-task result) (string-append dir "/best.glb")))
    (let ((status (cond ((result-interrupted? result) "interrupted") ((result-complete? result) "complete")
                        (else "stopped early"))))
      (write-run-info (string-append dir "/run.scm")
                      `((seconds . ,seconds) (threads . ,threads) (status . ,status)
                        (task . ,(task-name (result-task result))) (task-settings . ,(task-settings (result-task result)))
                        (settings . ,(result-settings result))))
      (write-run-report (string-append dir "/report.html") #:task (result-task result)
                        #:settings (result-settings result) #:history (result-history result)
                        #:best (result-best result) #:seconds seconds #:threads threads #:status status))))
