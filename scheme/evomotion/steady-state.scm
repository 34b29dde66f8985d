;;; (evomotion steady-state): evolve's asynchronous steady state (#:steady-state #t;
;;; docs/evolution.md, "Asynchronous steady state"), ECJ's asynchronous steady-state evolution.
;;; Generation 0 is evaluated and scored as one batch, as in a generational run; then
;;; #:in-flight K children are bred from it and sent, and each time an evaluation returns, the
;;; child scored at the current generation's phase replaces the population's worst (ties: the
;;; higher slot) unless it is worse than that, and one more child is bred from the population as
;;; it then stands and sent. Every #:pop arrivals make a generation: its history entry,
;;; stats.tsv row, observers and checkpoint, after which the population is scored again at the
;;; next generation's phase. The run breeds #:pop x (#:generations - 1) children, the budget of
;;; a generational run.
;;;
;;; The order children arrive in decides the result. It is recorded: each checkpoint holds the
;;; arrivals so far, the children in flight and the count bred, and #:out's arrivals.scm the
;;; whole run's; evolve #:arrivals replays a log (the run is then a pure function of its
;;; settings and the log), and #:arrival 'in-order takes the children in the order they were
;;; bred (the same on any machine). Internal: (evomotion generations) calls it.
(define-module (evomotion steady-state)
  #:use-module (evomotion primitives)
  #:use-module (evomotion errors)
  #:use-module (evomotion controllers)
  #:use-module (evomotion tasks)
  #:use-module (evomotion task-run)
  #:use-module (evomotion breeding)
  #:use-module (evomotion statistics)
  #:use-module (evomotion scoring)
  #:use-module (evomotion run-state)
  #:use-module (srfi srfi-1)
  #:use-module (srfi srfi-11)
  #:use-module (ice-9 format)
  #:export (steady-state-settings?
            current-arrival-log
            read-arrival-log
            resolve-in-flight
            steady-checkpoint-state
            run-steady))

(define (steady-state-settings? settings)
  "True if SETTINGS run the asynchronous steady state (#:steady-state #t)."
  (eq? (assq-ref settings 'steady-state) #t))

(define current-arrival-log
  ;; #f, or the list of child ids a replayed run takes its arrivals from (evolve #:arrivals).
  (make-parameter #f))

(define (read-arrival-log subr log)
  "The list of child ids of LOG, evolve's #:arrivals: a list of non-negative integers, or the
name of a file holding one (arrivals ID ...) form (#:out's arrivals.scm). A usage error of
SUBR otherwise."
  (let ((ids (cond ((string? log)
                    (let ((form (catch #t (lambda () (call-with-input-file log read))
                                  (lambda (key . args)
                                    (require-argument subr #f "#:arrivals must name a readable arrivals.scm file" log)))))
                      (and (pair? form) (eq? (car form) 'arrivals) (cdr form))))
                   (else log))))
    (require-argument subr (and (list? ids) (every (lambda (i) (and (exact-integer? i) (>= i 0))) ids))
                      "#:arrivals must be a list of child ids (non-negative integers) or an arrivals.scm file" log)
    ids))

(define (resolve-in-flight settings evaluator)
  "SETTINGS with a steady-state run's #:in-flight 0 replaced by the evaluator's slots (1 for an
expression task), so that checkpoints and the result record the number the run used."
  (if (and (steady-state-settings? settings) (eqv? (or (assq-ref settings 'in-flight) 0) 0))
      (let ((k (if evaluator (max 1 (assq-ref (%evaluator-stats evaluator) 'threads)) 1)))
        (append (alist-delete 'in-flight settings) `((in-flight . ,k))))
      settings))

(define (steady-checkpoint-state bred arrivals in-flight)
  "The (steady ...) form's datum of a checkpoint: BRED children bred, the ARRIVALS so far
(oldest first) and the IN-FLIGHT children ((ID . CONTROLLER) ...) as (ID TEXT), by id."
  `((bred . ,bred)
    (in-flight ,@(map (lambda (e) (list (car e) (controller->string (cdr e))))
                      (sort in-flight (lambda (a b) (< (car a) (car b))))))
    (arrivals ,@arrivals)))

(define (raise-child-error generation id key args)
  "Raise the fitness error of child ID, scored in GENERATION."
  (throw 'evomotion-error "evolve" "~A"
         (list (format #f "the fitness function failed on child ~a (steady state, generation ~a): ~a"
                       id generation (condition-text (cons key args))))
         (list 'fitness-error generation id key args)))

(define (run-steady run g0 pop0 records0 history0 settings saved finish)
  "Continue RUN, whose generation G0 (POP0 with its RECORDS0, HISTORY0 up to it) is scored and
checkpointed, in the asynchronous steady state of SETTINGS, from SAVED (the checkpoint's
(steady ...) datum, or #f: nothing bred yet). FINISH is finish-run. Returns the result."
  (let* ((task (run-state-task run))
         (n (vector-length pop0))
         (generations (assq-ref settings 'generations))
         (seed (assq-ref settings 'seed))
         (k (assq-ref settings 'in-flight))
         (in-order? (eq? (assq-ref settings 'arrival) 'in-order))
         (options (filter (lambda (e) (memq (car e) (breed-option-names))) settings))
         (limit (assq-ref settings 'max-size))
         (budget (* n (- generations 1)))
         (pop (vector-copy pop0))
         (records (vector-copy records0))
         (fitness #f) (terms #f) (phase #f)
         (in-flight (make-hash-table))
         (bred (if saved (assq-ref saved 'bred) 0))
         (arrivals (if saved (reverse (assq-ref saved 'arrivals)) '())) ; newest first
         (j (length arrivals))
         ;; every child still to arrive goes through it: those in flight at the checkpoint, the rest
         (stream (task-stream task (run-state-evaluator run) (max 1 (- budget j))))
         (ready '())
         (log (let ((l (current-arrival-log))) (and l (if (> j (length l)) '() (drop l j)))))
         (bar (run-state-bar run)))
    (define (rescore! g)
      (let ((scorer (make-scorer task g generations n)))
        (let-values (((f t p inv) (scorer-results scorer records g)))
          (set! fitness f) (set! terms t) (set! phase p)
          inv)))
    (define (submit! id c)
      (hashv-set! in-flight id c)
      (task-stream-submit! stream id c))
    (define (fill!)
      ;; bred = min(budget, K + arrivals): one child per arrival, K in flight
      (let loop ()
        (when (< bred (min budget (+ k j)))
          (submit! bred (%breed-child seed bred pop fitness options))
          (set! bred (+ bred 1))
          (loop))))
    (define (oldest)
      (hash-fold (lambda (id c m) (if (or (not m) (< id m)) id m)) #f in-flight))
    (define (next-arrival)
      ;; the id of the next child to enter, or #f if interrupted
      (let loop ()
        (let ((want (cond (log (when (null? log)
                                 (throw 'evomotion-error "evolve" "~A"
                                        (list (format #f "the arrival log (#:arrivals) ends at arrival ~a of ~a" j budget)) #f))
                               (unless (hashv-ref in-flight (car log))
                                 (throw 'evomotion-error "evolve" "~A"
                                        (list (format #f "the arrival log (#:arrivals) names child ~a at arrival ~a, which is not in flight (a log of another run?)"
                                                      (car log) j)) #f))
                               (car log))
                          (in-order? (oldest))
                          (else (and (pair? ready) (car ready))))))
          (if (and want (memv want ready))
              (begin (set! ready (delete want ready))
                     (when log (set! log (cdr log)))
                     want)
              (begin
                (when (zero? (hash-count (const #t) in-flight))
                  ;; nothing can arrive: a budget and an arrival count that disagree
                  (throw 'evomotion-error "evolve" "~A"
                         (list (format #f "no child in flight at arrival ~a of ~a" j budget)) #f))
                (let ((got (task-stream-wait stream)))
                  (and got (begin (set! ready (append ready got)) (loop)))))))))
    (define (score-child id record g)
      (let ((scorer (make-scorer task g generations 1 #:phase phase
                                 #:fail (lambda (i key args) (raise-child-error g id key args)))))
        (scorer 'feed 0 1 (vector record))
        (let-values (((f t p inv) (scorer 'results)))
          (values (vector-ref f 0) (vector-ref t 0)))))
    (define (state)
      (steady-checkpoint-state bred (reverse arrivals) (hash-map->list cons in-flight)))
    (define (write-log!)
      (let ((out (run-state-out run)))
        (when out
          (%write-file-atomic (string-append out "/arrivals.scm")
                              (call-with-output-string
                                (lambda (port)
                                  (display ";;; evomotion arrival order: replay with evolve #:arrivals (docs/evolution.md)\n" port)
                                  (write (cons 'arrivals (reverse arrivals)) port)
                                  (newline port)))))))
    (define (end history complete? interrupted? scored?)
      (write-log!)
      (finish run (run-state-settings run) history scored? complete? interrupted?))
    (unless (= j (* n g0))
      (throw 'evomotion-error "resume" "~A"
             (list (format #f "the checkpoint of generation ~a records ~a arrivals, not ~a" g0 j (* n g0))) #f))
    (dynamic-wind
      (lambda () #t)
      (lambda ()
        (rescore! (+ g0 1))
        (when saved
          (for-each (lambda (e)
                      (submit! (car e) (%string->controller (cadr e) (task-operators task) "checkpoint")))
                    (or (assq-ref saved 'in-flight) '())))
        (fill!)
        (let generation ((g (+ g0 1)) (history history0))
          (let arrive ((m 0) (clock (get-internal-real-time)))
            (if (< m n)
                (let ((id (next-arrival)))
                  (if (not id)
                      (end history #f #t #t)
                      (let ((c (hashv-ref in-flight id))
                            (record (task-stream-take! stream id)))
                        (hashv-remove! in-flight id)
                        (let-values (((f t) (score-child id record g)))
                          (let ((slot (%steady-replacement fitness f)))
                            (when slot
                              (vector-set! pop slot c)
                              (vector-set! records slot record)
                              (vector-set! fitness slot f)
                              (vector-set! terms slot t))))
                        (set! arrivals (cons id arrivals))
                        (set! j (+ j 1))
                        (when bar (bar (+ m 1) n))
                        (when (< (+ m 1) n) (fill!))
                        (arrive (+ m 1) clock))))
                ;; generation g: its pop arrivals are in
                (let* ((snapshot (vector-copy pop)) (recs (vector-copy records)))
                  (let-values (((fit ts p invalid) (scorer-results (make-scorer task g generations n) recs g)))
                    (let* ((entry (generation-entry g snapshot fit ts p invalid limit recs #f))
                           (history (append history (list entry))))
                      (update-champion! run g entry snapshot fit task settings (run-state-lineage run))
                      (run-state-scored! run g snapshot fit recs entry history (run-state-settings run) clock)
                      (set-run-state-steady! run (state))
                      (observe! run 'after-evaluation)
                      (observe! run 'before-checkpoint)
                      (observe! run 'checkpoint)
                      (cond ((>= (+ g 1) generations) (end history #t #f #t))
                            ((%interrupted?) (end history #f #t #t))
                            ((run-state-stop? run) (end history #f #f #t))
                            (else
                             (rescore! (+ g 1))
                             (fill!)
                             (generation (+ g 1) history))))))))))
      (lambda () (task-stream-cancel! stream)))))
