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
;;; between generations: the run stops cleanly at that boundary, keeping the last checkpoint,
;;; and evolve returns the result so far (result-interrupted? is #t). A second Ctrl-C restores
;;; the previous SIGINT behaviour.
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
                    ((exception? obj) (exception-args obj))
                    (else '()))))
    (and (evomotion-error? obj) (= (length args) 4) (pair? (list-ref args 3))
         (eq? (car (list-ref args 3)) 'fitness-error))))

(define (fitness-error-data obj)
  "The (fitness-error GENERATION INDEX KEY ARGS) data of fitness error OBJ."
  (list-ref (if (pair? obj) (cdr obj) (exception-args obj)) 3))

(define (fitness-error-generation obj)
  "The generation in which fitness error OBJ happened."
  (list-ref (fitness-error-data obj) 1))

(define (fitness-error-index obj)
  "The index of the individual whose fitness raised error OBJ."
  (list-ref (fitness-error-data obj) 2))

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
  "Ask the running evolve (or resume) to stop at its next evaluation boundary, exactly as
Ctrl-C does: it returns its result so far, with result-interrupted? true, and keeps its last
checkpoint. Callable from an #:on-generation hook or another thread."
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

(define (generation-entry generation population fitness terms phase invalid limit)
  "The history entry of one generation, bred under the size or depth LIMIT."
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
      (terms . ,(vector-ref terms best)))))

(define (history->tsv history)
  "The history as TSV text: a header line, then one row per generation: generation, best,
mean, median, mean-size, distinct, invalid, phase, best-size, best-introns (the share of the
best controller's nodes that genome-simplify removes), limit (the size or depth limit the
generation was bred under), then one column per style-point term of the
best individual (its raw penalty)."
  (let* ((term-names (if (null? history) '() (map car (assq-ref (car history) 'terms))))
         (columns '(generation best mean median mean-size distinct invalid phase best-size best-introns limit)))
    (call-with-output-string
      (lambda (port)
        (display (string-join (map symbol->string (append columns term-names)) "\t") port)
        (newline port)
        (for-each
         (lambda (entry)
           (display (string-join
                     (map (lambda (v) (call-with-output-string (lambda (p) (write v p))))
                          (append (map (lambda (c) (assq-ref entry c)) columns)
                                  (map (lambda (t) (or (assq-ref (assq-ref entry 'terms) t) 0)) term-names)))
                     "\t")
                    port)
           (newline port))
         history)))))

(define (write-stats history file)
  "Write HISTORY as TSV (see history->tsv) to FILE, atomically."
  (%write-file-atomic file (history->tsv history)))

;;; Progress

(define (progress-bar port)
  "A progress procedure (DONE TOTAL) drawing a bar on PORT, or #f when PORT is not a terminal."
  (and (false-if-exception (isatty? port))
       (lambda (done total)
         (let* ((width 30) (filled (if (zero? total) width (quotient (* width done) total))))
           (format port "\r  [~a~a] ~a/~a" (make-string filled #\#) (make-string (- width filled) #\space)
                   done total)
           (when (= done total) (format port "\r~a\r" (make-string (+ width 20) #\space)))
           (force-output port)))))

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

(define (progress-line entry history seconds port)
  "Print the progress line of one generation, ending with a sparkline of the best fitness."
  (format port "gen ~3d  best ~9,4f  mean ~9,4f  size ~6,1f  distinct ~4d~a  ~,2fs  ~a~%"
          (assq-ref entry 'generation) (assq-ref entry 'best) (assq-ref entry 'mean)
          (assq-ref entry 'mean-size) (assq-ref entry 'distinct)
          (if (zero? (assq-ref entry 'invalid)) "" (format #f "  invalid ~a" (assq-ref entry 'invalid)))
          seconds (best-sparkline history port))
  (force-output port))

;;; The loop

(define (evaluate-population task evaluator population progress)
  "The records of POPULATION (a vector), or #f if interrupted."
  (if (task-def task)
      (%evaluate evaluator population progress)
      (list->vector (map (task-evaluate task) (vector->list population)))))

(define (score-population task records generation generations)
  "Three values: the fitness vector, the terms vector and the phase of GENERATION. Invalid
fitness values become -inf.0 and are reported on the current output port."
  (let* ((n (vector-length records))
         (phase ((task-phase task) generation generations))
         (fitness (make-vector n -inf.0))
         (terms (make-vector n '()))
         (invalid '())
         (current 0))                   ; the individual being scored, for the error message
    ;; One catch around the loop rather than one per individual (a catch allocates a prompt
    ;; and two closures): an error still names the individual whose fitness raised it.
    (catch #t
      (lambda ()
        (let ((fit (task-fitness task)) (style (task-style-points task)))
          (do ((i 0 (+ i 1))) ((= i n))
            (set! current i)
            (let-values (((f t) (score fit style (vector-ref records i) phase)))
              (vector-set! terms i t)
              (if (valid-fitness? f)
                  (vector-set! fitness i (exact->inexact f))
                  (set! invalid (cons (cons i f) invalid)))))))
      (lambda (key . args) (raise-fitness-error generation current key args)))
    (unless (null? invalid)
      (let ((first (last invalid)))
        (format #t "warning: generation ~a: ~a individual~:p with a fitness that is not a finite real, counted as the worst (first: individual ~a: ~s)~%"
                generation (length invalid) (car first) (cdr first))))
    (values fitness terms phase (length invalid))))

(define (best-controller population fitness entry task settings)
  "The best controller of a generation, with its metadata."
  (let ((c (vector-ref population (assq-ref entry 'best-index))))
    (%make-controller-with-meta c entry task settings)))

(define (%make-controller-with-meta c entry task settings)
  "C with (fitness F) (generation G) (seed S) (task NAME) metadata."
  (let ((f (assq-ref entry 'best)))
    (%string->controller
     (controller->string c #:meta `(,@(if (valid-fitness? f) `((fitness . ,f)) '())
                                    (generation . ,(assq-ref entry 'generation))
                                    (seed . ,(assq-ref settings 'seed))
                                    ,@(if (task-name task) `((task . ,(task-name task))) '())))
     (task-operators task) "best")))

(define (run-loop task settings generation population limit history checkpoint-dir on-generation
                  threads progress? keep view?)
  "Evolve from GENERATION (whose POPULATION, bred under the size or depth LIMIT, is not
evaluated yet) to the last generation."
  (let* ((generations (assq-ref settings 'generations))
         (seed (assq-ref settings 'seed))
         (evaluator (and (task-def task) (%make-evaluator (task-def task) threads)))
         (out (current-output-port))
         (bar (and progress? (progress-bar out))))
    (let loop ((g generation) (pop population) (limit limit) (history history) (last #f))
      (let* ((start (get-internal-real-time))
             (records (evaluate-population task evaluator pop bar)))
        (if (not records)
            (finish task settings last history #f #t checkpoint-dir)
            (let-values (((fitness terms phase invalid) (score-population task records g generations)))
              (let* ((entry (generation-entry g pop fitness terms phase invalid limit))
                     (history (append history (list entry)))
                     (best (assq-ref entry 'best-index))
                     (state (list g pop fitness (vector-ref records best) entry)))
                (when progress?
                  (progress-line entry history
                                 (/ (- (get-internal-real-time) start) 1.0 internal-time-units-per-second) out))
                (when (and view? (task-def task))
                  (show-now (best-controller pop fitness entry task settings) task
                            #:generation g #:fitness (assq-ref entry 'best) #:terms (assq-ref entry 'terms)))
                (let ((hook (and on-generation (on-generation entry))))
                  (when checkpoint-dir
                    (write-checkpoint checkpoint-dir #:task-name (task-name task)
                                      #:task-settings (task-settings task) #:settings settings
                                      #:generation g #:fitness fitness #:history history
                                      #:population pop #:keep keep))
                  (cond ((>= (+ g 1) generations) (finish task settings state history #t #f checkpoint-dir))
                        ((%interrupted?) (finish task settings state history #f #t checkpoint-dir))
                        ((eq? hook 'stop) (finish task settings state history #f #f checkpoint-dir))
                        (else
                         (let ((options (generation-breed-options settings pop entry)))
                           (loop (+ g 1) (%breed seed g pop fitness options) (assq-ref options 'max-size)
                                 history state))))))))))))

(define (finish task settings state history complete? interrupted? checkpoint-dir)
  "The result of a run whose last evaluated generation is STATE (G POP FITNESS BEST-RUN ENTRY),
or #f when nothing was evaluated."
  (when interrupted?
    (format #t "interrupted: stopped~a~a~%"
            (if state (format #f " after generation ~a" (car state)) " before the first generation finished")
            (if checkpoint-dir (format #f "; checkpoints kept in ~a" checkpoint-dir) "")))
  (if (not state)
      (make-result task settings #f #f #f history #f #f #f '() #f interrupted?)
      (let* ((g (list-ref state 0)) (pop (list-ref state 1)) (fitness (list-ref state 2))
             (entry (list-ref state 4)))
        (make-result task settings g pop fitness history
                     (best-controller pop fitness entry task settings)
                     (assq-ref entry 'best) (list-ref state 3) (assq-ref entry 'terms)
                     complete? interrupted?))))

(define (with-interrupts thunk)
  "Call THUNK with SIGINT caught as a flag (restored afterwards)."
  (dynamic-wind (lambda () (%catch-interrupts #t)) thunk (lambda () (%catch-interrupts #f))))

(define (check-seeds task seeds)
  "Raise a usage error unless every controller in SEEDS fits TASK."
  (for-each (lambda (c)
              (unless (controller? c) (raise-usage-error "evolve" "#:seeds must be controllers, not ~s" c))
              (unless (equal? (controller-dofs c) (task-dofs task))
                (raise-usage-error "evolve" "seed controller DOFs ~s differ from the task's ~s"
                                   (controller-dofs c) (task-dofs task)))
              (unless (operator-set=? (controller-operators c) (task-operators task))
                (raise-usage-error "evolve" "a seed controller's operator set differs from the task's: ~s"
                                   (controller-operators c))))
            seeds))

(define (initial-population task settings seeds)
  "Generation 0: the SEEDS (re-read over the task's operator set), then random individuals
SEEDS .. POP-1, individual i drawn from the stream (seed, 0, i, Init)."
  (let* ((n (assq-ref settings 'pop))
         (k (min n (length seeds)))
         (random (%random-controllers (assq-ref settings 'seed) k (- n k) (task-dofs task)
                                      (task-operators task) (task-creature-name task)
                                      (breed-options settings))))
    (list->vector
     (append (map (lambda (c) (%string->controller (controller->string c #:meta '()) (task-operators task) "seed"))
                  (take seeds k))
             (vector->list random)))))

(define* (evolve task #:key (pop 500) (generations 50) (seed 1) (threads 0) (tournament 10)
                 (crossover 0.9) (mutation 0.1) (limit 'size) (max-size 200) (oversize 'mixed)
                 (elitism 1) (selection 'tournament) (init-min 2) (init-max 6) (dynamic-min 20)
                 (seeds '()) (checkpoint #f) (keep 3) (on-generation #f) (out #f) (progress #t)
                 (view #f))
  "Evolve controllers for TASK and return a result (result-best, result-best-fitness,
result-history, ...). #:pop individuals for #:generations generations from #:seed; #:threads
simulation workers (0: one per core; results do not depend on it); breeding by #:selection
('tournament of #:tournament, or 'roulette), #:crossover and #:mutation rates, #:elitism best
copied, size (#:limit 'size) or depth ('depth) limit #:max-size, or 'dynamic: a size limit
that follows the size of each generation's best (its largest genome, at least #:dynamic-min,
at most #:max-size; Silva & Costa 2005, docs/evolution.md), oversized children handled by
#:oversize ('koza, 'regenerate or 'mixed, thesis 5.5); generation 0 by ramped half-and-half
over depths #:init-min..#:init-max, after the controllers in #:seeds. #:checkpoint DIR writes
a checkpoint per generation (the newest #:keep kept; see resume). #:on-generation is called
with each generation's history entry; returning 'stop ends the run. #:out DIR writes best.gp,
best.bvh and best.glb (simulation tasks), stats.tsv, run.scm and the run report report.html
at the end. #:progress #f silences the progress
lines. #:view #t shows each generation's best in the live viewer window (show-now) while the
run goes on; closing the window does not stop the run."
  (unless (task? task) (raise-usage-error "evolve" "not a task: ~s" task))
  (unless (and (integer? pop) (> pop 0)) (raise-usage-error "evolve" "#:pop must be a positive integer"))
  (unless (and (integer? generations) (> generations 0))
    (raise-usage-error "evolve" "#:generations must be a positive integer"))
  (unless (memq limit '(size depth dynamic))
    (raise-usage-error "evolve" "#:limit must be 'size, 'depth or 'dynamic, not ~s" limit))
  (unless (and (integer? dynamic-min) (exact? dynamic-min) (>= dynamic-min 1))
    (raise-usage-error "evolve" "#:dynamic-min must be a positive integer, not ~s" dynamic-min))
  (check-seeds task seeds)
  (let ((settings `((pop . ,pop) (generations . ,generations) (seed . ,seed)
                    ,@(evolution-options #:tournament tournament #:crossover crossover #:mutation mutation
                                         #:limit limit #:max-size max-size #:oversize oversize
                                         #:elitism elitism #:selection selection
                                         #:init-min init-min #:init-max init-max)
                    ,@(if (eq? limit 'dynamic) `((dynamic-min . ,dynamic-min)) '()))))
    (when checkpoint
      (ensure-directory checkpoint)
      (for-each delete-file (checkpoint-files checkpoint)))
    (let* ((start (get-internal-real-time))
           (result (with-interrupts
                    (lambda ()
                      (run-loop task settings 0 (initial-population task settings seeds) max-size '()
                                checkpoint on-generation threads progress keep view)))))
      (when out (write-result result out #:seconds (seconds-since start) #:threads (thread-count threads)))
      result)))

(define* (resume dir #:key (task #f) (threads 0) (on-generation #f) (out #f) (progress #t) (keep 3)
                 (generations #f) (view #f))
  "Continue the run checkpointed in DIR and return its result, exactly as the uninterrupted run
would have ended. The task is the one registered under the name the checkpoint records
(walk-task, balance-task, or any registered with register-task!), with the checkpoint's task
settings applied; #:task gives it explicitly instead. If the newest checkpoint cannot be read,
resume says so and uses the previous one. #:generations extends (or shortens) the run.
#:view #t as in evolve."
  (let loop ((files (checkpoint-files dir)))
    (when (null? files)
      (throw 'evomotion-error "resume" "~A" (list (format #f "no readable checkpoint in ~a" dir)) #f))
    (let* ((file (car files))
           (header (catch #t
                     (lambda ()
                       (let* ((peek (read-checkpoint-header file))
                              (t (resolve-task task peek)))
                         (cons t (read-checkpoint file
                                                  (lambda (text) (%string->controller text (task-operators t) file))))))
                     (lambda (key . args)
                       (format #t "resume: cannot use ~a: ~a~%" file
                               (string-trim-right (call-with-output-string
                                                    (lambda (port) (print-exception port #f key args)))))
                       #f))))
      (if (not header)
          (begin
            (unless (null? (cdr files)) (format #t "resume: using the previous checkpoint ~a~%" (cadr files)))
            (loop (cdr files)))
          (let* ((t (car header))
                 (cp (cdr header))
                 (settings (let ((s (checkpoint-ref cp 'settings)))
                             (if generations
                                 (cons (cons 'generations generations) (alist-delete 'generations s))
                                 s)))
                 (g (checkpoint-ref cp 'generation))
                 (pop (checkpoint-ref cp 'population))
                 (fitness (checkpoint-ref cp 'fitness))
                 (history (checkpoint-ref cp 'history))
                 (start (get-internal-real-time))
                 (result
                  (with-interrupts
                   (lambda ()
                     (if (>= (+ g 1) (assq-ref settings 'generations))
                         (rescore-final t settings g pop fitness history)
                         (let ((options (generation-breed-options settings pop (last history))))
                           (run-loop t settings (+ g 1)
                                     (%breed (assq-ref settings 'seed) g pop fitness options)
                                     (assq-ref options 'max-size)
                                     history dir on-generation threads progress keep view)))))))
            (when out (write-result result out #:seconds (seconds-since start) #:threads (thread-count threads)))
            result)))))

(define (read-checkpoint-header file)
  "The task name and task settings of checkpoint FILE (read from its first forms)."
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
         (base (or given (and name (find-task name))
                   (throw 'evomotion-error "resume" "~A"
                          (list (format #f "the checkpoint's task ~a is not registered; register-task! it or pass #:task"
                                        name))
                          #f))))
    (if (task-def base)
        (task-with base #:settings (or (assq-ref header 'task-settings) '()))
        base)))

(define (rescore-final task settings g pop fitness history)
  "The result of a run that had already finished at checkpoint generation G."
  (let* ((entry (last history))
         (best (vector-ref pop (assq-ref entry 'best-index)))
         (run (if (task-def task) (simulate best task) ((task-evaluate task) best))))
    (finish task settings (list g pop fitness run entry) history #t #f #f)))

;;; Output files

(define (seconds-since start)
  "Wall-clock seconds since START (a get-internal-real-time value)."
  (exact->inexact (/ (- (get-internal-real-time) start) internal-time-units-per-second)))

(define (thread-count threads)
  "The simulation threads #:threads THREADS gives (0: one per core)."
  (if (and (integer? threads) (> threads 0)) threads ((@ (ice-9 threads) current-processor-count))))

(define* (write-result result dir #:key (seconds #f) (threads #f))
  "Write RESULT's best.gp, best.bvh and best.glb (simulation tasks) and stats.tsv into DIR,
then run.scm (SECONDS of wall time, THREADS, task and settings) and report.html (the run
report, docs/scheme.md)."
  (ensure-directory dir)
  (write-stats (result-history result) (string-append dir "/stats.tsv"))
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
