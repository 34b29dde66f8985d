;;; (evomotion live): runs you can steer from the REPL.
;;;
;;;   (define r (start-evolve walk-task #:pop 200 #:checkpoint "runs/w"))  ; returns at once
;;;   (run-status r)                   ; generation, best, seconds left, ...
;;;   (run-pause! r)                   ; waits for the next generation boundary
;;;   (run-edit! r #:mutation 0.2 #:tournament 5)
;;;   (run-inject! r (read-controller "hand.gp"))
;;;   (run-continue! r)
;;;   (run-wait r)                     ; the result, as evolve returns it
;;;
;;; The evolution runs evolve (or resume) on a Guile thread of its own; its simulations run
;;; in C++ worker threads with Guile released, so the REPL and the viewer stay usable. The run
;;; thread takes the edits queued since its last boundary after each generation is scored
;;; and before its checkpoint is written; they take effect at the next generation and are
;;; recorded with it (evomotion edits) in every later checkpoint, in the history and in
;;; stats.tsv, so resume, replay-run and evolve #:edits repeat the run bit for bit.
;;; docs/laboratory.md, "Live runs".
(define-module (evomotion live)
  #:use-module (evomotion primitives)
  #:use-module (evomotion errors)
  #:use-module (evomotion operators)
  #:use-module (evomotion controllers)
  #:use-module (evomotion metadata)
  #:use-module (evomotion tasks)
  #:use-module (evomotion checkpoints)
  #:use-module (evomotion evolve)
  #:use-module (evomotion edits)
  #:use-module (srfi srfi-1)
  #:use-module (srfi srfi-9)
  #:use-module (srfi srfi-9 gnu)
  #:use-module (ice-9 threads)
  #:use-module (ice-9 format)
  #:use-module (ice-9 textual-ports)
  #:re-export (register-fitness!)
  #:export (start-evolve
            start-resume
            live-run?
            run-status
            run-state
            run-generation
            run-pause!
            run-continue!
            run-stop!
            run-wait
            run-edit!
            run-inject!
            run-edits
            run-population
            run-fitness
            run-individual
            run-best
            run-history
            checkpoint-edits
            replay-run
            replay-individual))

(define-record-type <live-run>
  (make-live-run mutex condition subr)
  %live-run?
  (mutex live-mutex)
  (condition live-condition)
  (subr live-subr)
  (thread live-thread set-live-thread!)
  (runner live-runner set-live-runner!)       ; the thread running it (set by that thread)
  (settings live-settings set-live-settings!) ; the run's settings, once begun (for run-edit!)
  (state run-state* set-state!)               ; starting running paused finished failed
  (task live-task set-live-task!)
  (generations live-generations set-live-generations!)
  (edits live-edits set-live-edits!)          ; recorded edits, oldest first
  (pending live-pending set-live-pending!)    ; queued edits (KEY VALUE), newest first
  (pause? live-pause? set-live-pause!)
  (stop? live-stop? set-live-stop!)
  (generation live-generation set-live-generation!)
  (entry live-entry set-live-entry!)
  (population live-population set-live-population!)
  (fitness live-fitness set-live-fitness!)
  (history live-history set-live-history!)    ; entries, newest first
  (times live-times set-live-times!)          ; internal real time of each boundary, newest first
  (result live-result set-live-result!)
  (error live-error set-live-error!))

(define (live-run? obj)
  "True if OBJ is a live run (of run-start)."
  (%live-run? obj))

(set-record-type-printer! <live-run>
  (lambda (r port)
    (format port "#<live-run ~a ~a generation ~a/~a~a>"
            (let ((t (live-task r))) (or (and t (task-name t)) "(unnamed)"))
            (run-state* r) (or (live-generation r) "-") (or (live-generations r) "?")
            (let ((e (live-entry r))) (if e (format #f " best ~,4f" (assq-ref e 'best)) "")))))

(define-syntax-rule (locked r body ...)
  (with-mutex (live-mutex r) body ...))

(define (notify! r) (broadcast-condition-variable (live-condition r)))

(define (wait! r) (wait-condition-variable (live-condition r) (live-mutex r)))

(define (check-run subr r)
  (unless (live-run? r)
    (throw 'wrong-type-arg subr "Wrong type argument in position ~A (expecting ~A): ~S"
           (list 1 "live run" r) (list r))))

(define (hook r)
  "The live hook (current-live-hook) of run R, called on the run thread."
  (lambda (event . args)
    (case event
      ((start)
       (let ((task (car args)) (settings (cadr args)))
         (locked r
           (set-live-task! r task)
           (set-live-generations! r (assq-ref settings 'generations))
           (set-live-edits! r (settings-edits settings))
           (set-live-settings! r settings)
           (set-state! r 'running)
           (notify! r))))
      ((generation)
       (let ((g (list-ref args 0)) (pop (list-ref args 1)) (fitness (list-ref args 2)) (entry (list-ref args 3)))
         (locked r
           (set-live-generation! r g)
           (set-live-population! r pop)
           (set-live-fitness! r fitness)
           (set-live-entry! r entry)
           (set-live-history! r (cons entry (live-history r)))
           (set-live-times! r (cons (get-internal-real-time) (live-times r)))
           (when (and (live-pause? r) (not (live-stop? r)))
             (set-state! r 'paused)
             (notify! r)
             (let loop () (when (and (live-pause? r) (not (live-stop? r))) (wait! r) (loop)))
             (set-state! r 'running)
             (notify! r))
           (if (live-stop? r)
               'stop
               (let ((edits (reverse (live-pending r))))
                 (set-live-pending! r '())
                 (set-live-edits! r (append (live-edits r) (map (lambda (e) (cons (+ g 1) e)) edits)))
                 edits)))))
      (else #f))))

(define (rename-subr args from to)
  "The throw arguments ARGS of an error with its procedure name FROM replaced by TO."
  (if (and (pair? args) (equal? (car args) from)) (cons to (cdr args)) args))

(define (launch subr thunk)
  "Run THUNK (an evolve or resume call) on a new thread under a live hook; return the run once
it has begun, or raise the error that stopped it before (with SUBR as its procedure)."
  (let ((r (make-live-run (make-mutex) (make-condition-variable) subr)))
    (set-state! r 'starting)
    (set-live-pending! r '())
    (set-live-edits! r '())
    (set-live-history! r '())
    (set-live-times! r (list (get-internal-real-time)))
    (set-live-pause! r #f)
    (set-live-stop! r #f)
    (set-live-generation! r #f)
    (set-live-entry! r #f)
    (set-live-population! r #f)
    (set-live-fitness! r #f)
    (set-live-generations! r #f)
    (set-live-task! r #f)
    (set-live-result! r #f)
    (set-live-error! r #f)
    (set-live-runner! r #f)
    (set-live-settings! r #f)
    (set-live-thread! r
      (call-with-new-thread
       (lambda ()
         (locked r (set-live-runner! r (current-thread)))
         (catch #t
           (lambda ()
             (let ((result (parameterize ((current-live-hook (hook r))) (thunk))))
               (locked r
                 (set-live-result! r result)
                 (unless (live-task r) (set-live-task! r (result-task result)))
                 (set-live-edits! r (settings-edits (result-settings result)))
                 (set-state! r 'finished)
                 (notify! r))))
           (lambda (key . args)
             (locked r
               (set-live-error! r (cons key args))
               (set-state! r 'failed)
               (notify! r)))))))
    (locked r (let loop () (when (eq? (run-state* r) 'starting) (wait! r) (loop))))
    (when (and (eq? (run-state* r) 'failed) (not (live-generations r)))  ; failed before it began
      (join-thread (live-thread r))
      (let ((e (live-error r)))
        (apply throw (car e) (rename-subr (cdr e) (if (eq? subr 'start-resume) "resume" "evolve")
                                          (symbol->string subr)))))
    r))

(define (keyword-present? key args)
  (let loop ((args args))
    (and (pair? args) (pair? (cdr args))
         (or (eq? (car args) key) (loop (cddr args))))))

(define (start-evolve task . args)
  "Start (evolve TASK ARGS ...) on a thread of its own and return its live run at once (once
the arguments are checked and generation 0 is made): the REPL stays usable. Same keywords
as evolve; #:progress defaults to #f here (run-status tells the progress). Steer it with
run-pause!, run-edit!, run-inject!, run-continue!, run-stop!; (run-wait R) gives evolve's
result. SIGINT is left to the REPL: use run-stop!."
  (launch 'start-evolve
          (lambda () (apply evolve task (if (or (keyword-present? #:progress args) (odd? (length args))) ; odd: a keyword without its value, for evolve to name
                                args
                                (append args '(#:progress #f)))))))

(define (start-resume dir . args)
  "Start (resume DIR ARGS ...) on a thread of its own, as start-evolve does for evolve."
  (launch 'start-resume
          (lambda () (apply resume dir (if (or (keyword-present? #:progress args) (odd? (length args))) ; odd: a keyword without its value, for resume to name
                                args
                                (append args '(#:progress #f)))))))

(define (run-state r)
  "The state of live run R: running, paused, finished or failed."
  (check-run "run-state" r)
  (locked r (run-state* r)))

(define (run-generation r)
  "The last generation live run R has scored, or #f."
  (check-run "run-generation" r)
  (locked r (live-generation r)))

(define (run-status r)
  "An alist describing live run R: state, generation (the last scored), generations,
best and mean (its fitness), seconds-per-generation (the mean of the last 5), seconds-left
(for the generations still to run), edits (recorded, (GENERATION KEY VALUE) ...) and
pending (edits queued for the next boundary)."
  (check-run "run-status" r)
  (locked r
    (let* ((e (live-entry r)) (times (live-times r)) (k (min 5 (- (length times) 1)))
           (per (and (> k 0) (/ (- (car times) (list-ref times k)) 1.0 k internal-time-units-per-second)))
           (g (live-generation r)) (n (live-generations r)))
      `((state . ,(run-state* r))
        (generation . ,g)
        (generations . ,n)
        (best . ,(and e (assq-ref e 'best)))
        (mean . ,(and e (assq-ref e 'mean)))
        (seconds-per-generation . ,per)
        (seconds-left . ,(and per n (memq (run-state* r) '(running paused)) (* per (- n (+ (or g -1) 1)))))
        (edits . ,(live-edits r))
        (pending . ,(reverse (live-pending r)))))))

(define (active? r) (memq (run-state* r) '(starting running paused)))

(define (own-thread? r)
  "True when called on the thread running live run R (in its #:on-generation hook, say), which
cannot wait for its own run."
  (eq? (current-thread) (locked r (live-runner r))))

(define (run-pause! r)
  "Ask live run R to pause at its next generation boundary (after a generation is scored,
before its checkpoint) and wait until it has: returns the generation it paused after, or #f
if the run ended first. Edits made while paused take effect at the next generation. Called on
the run's own thread (from its #:on-generation hook) it cannot wait: it asks, returns #t at
once, and the run pauses at the boundary of the generation the hook was called for."
  (check-run "run-pause!" r)
  (locked r
    (cond
     ((not (active? r)) #f)
     ((eq? (current-thread) (live-runner r)) (set-live-pause! r #t) #t)
     (else
        (begin
          (set-live-pause! r #t)
          (let loop () (when (memq (run-state* r) '(starting running)) (wait! r) (loop)))
          (and (eq? (run-state* r) 'paused) (live-generation r)))))))

(define (run-continue! r)
  "Let the paused live run R go on (the edits queued while it was paused are taken now).
Returns R."
  (check-run "run-continue!" r)
  (locked r
    (set-live-pause! r #f)
    (notify! r)
    (let loop () (when (eq? (run-state* r) 'paused) (wait! r) (loop))))
  r)

(define*/checked (run-stop! r #:key (wait #t))
  "Stop live run R at its next generation boundary (its checkpoint of that generation is
written) and, with #:wait #t (the default), wait for it and return its result (see run-wait).
Called on the run's own thread (from its #:on-generation hook) it cannot wait: it asks and
returns R at once, whatever #:wait says; the run stops at the boundary of the generation the
hook was called for."
  (check-run "run-stop!" r)
  (locked r
    (set-live-stop! r #t)
    (notify! r))
  (if (and wait (not (own-thread? r))) (run-wait r) r))

(define (run-wait r)
  "Wait for live run R to end and return its result: the value evolve (or resume) returns. If
the run ended with an error, raise that error here. Refused on the run's own thread (its
#:on-generation hook), which would wait for itself."
  (check-run "run-wait" r)
  (when (own-thread? r)
    (raise-usage-error "run-wait" "called on the run's own thread (its #:on-generation hook), which would wait for itself forever; use run-stop! or run-pause! there (they take effect at this generation's boundary)"))
  (join-thread (live-thread r))
  (let ((e (locked r (live-error r))))
    (if e (apply throw e) (locked r (live-result r)))))

(define (queue! subr r edits)
  "Queue EDITS ((KEY VALUE) ...) on R, or raise a usage error when R has ended."
  (locked r
    (unless (active? r)
      (raise-usage-error subr "the run has ended (~a); nothing can be changed" (run-state* r)))
    (set-live-pending! r (append (reverse edits) (live-pending r)))
    (notify! r)))

(define*/checked (run-edit! r #:key (mutation #f) (crossover #f) (tournament #f) (fitness #f) (style-points #f)
                    (phase #f))
  "Change live run R from its next generation on: #:mutation and #:crossover rates,
#:tournament size (the breeding of that generation and later), #:fitness or #:style-points
(names given to register-fitness!, or 'task for the task's own) and #:phase (a constant in
[0, 1], or 'task for the task's phase procedure). Each change is recorded with the generation
it takes effect at (run-edits). Returns the queued edits."
  (check-run "run-edit!" r)
  (let ((edits (filter-map (lambda (key value) (and value (list key value)))
                           '(mutation crossover tournament fitness style-points phase)
                           (list mutation crossover tournament fitness style-points phase))))
    (when (null? edits) (raise-usage-error "run-edit!" "nothing to change: give at least one of #:mutation #:crossover #:tournament #:fitness #:style-points #:phase"))
    (for-each (lambda (e) (check-edit "run-edit!" (car e) (cadr e))) edits)
    (check-live-edits r edits)
    (queue! "run-edit!" r edits)
    edits))

(define* (check-live-edits r edits #:optional (subr "run-edit!"))
  "Raise a usage error of SUBR unless the breeding options live run R would breed with,
its settings with the edits recorded and queued and then EDITS ((KEY VALUE) ...), pass the
check evolve makes of its own options (check-edited-settings): a bad edit is refused here,
before it is queued or recorded; nor more controllers injected than the population holds."
  (let* ((now (locked r (list (live-settings r) (live-edits r) (reverse (live-pending r)))))
         (settings (car now)) (recorded (cadr now)) (pending (caddr now)))
    (when settings
      (let* ((later (+ 1 (fold (lambda (e m) (max m (car e))) (or (live-generations r) 0) recorded)))
             (all (settings-with-edits (alist-delete 'edits settings)
                                       (append recorded (map (lambda (e) (cons later e)) (append pending edits))))))
        (check-edited-settings subr all)))))

(define (run-inject! r . controllers)
  "Put CONTROLLERS into live run R's next generation, in its last slots (the first controller
in the last slot), before that generation is evaluated. They must fit the run's task (its
DOFs and operator set). Returns the number queued."
  (check-run "run-inject!" r)
  (let ((task (locked r (live-task r))))
    (for-each (lambda (c)
                (unless (controller? c) (raise-usage-error "run-inject!" "not a controller: ~s" c))
                (unless (equal? (controller-dofs c) (task-dofs task))
                  (raise-usage-error "run-inject!" "the controller's DOFs ~s differ from the task's ~s"
                                     (controller-dofs c) (task-dofs task)))
                (unless (operator-set=? (controller-operators c) (task-operators task))
                  (raise-usage-error "run-inject!" "the controller's operator set differs from the task's")))
              controllers)
    (let ((edits (map (lambda (c) (list 'inject (controller->string c #:meta '()))) controllers)))
      (check-live-edits r edits "run-inject!")
      (queue! "run-inject!" r edits))
    (length controllers)))

(define (run-edits r)
  "The edits recorded on live run R, ((GENERATION KEY VALUE) ...), oldest first: what
evolve #:edits and resume #:edits take."
  (check-run "run-edits" r)
  (locked r (live-edits r)))

(define (run-population r)
  "The population of the last generation live run R scored, a vector of controllers (#f before
the first)."
  (check-run "run-population" r)
  (locked r (live-population r)))

(define (run-fitness r)
  "The fitness vector of that generation."
  (check-run "run-fitness" r)
  (locked r (live-fitness r)))

(define (run-individual r i)
  "Individual I of the last generation live run R scored, with (fitness F) (generation G)
(index I) metadata."
  (check-run "run-individual" r)
  (locked r
    (let ((pop (live-population r)))
      (unless pop (raise-usage-error "run-individual" "no generation has been scored yet"))
      (unless (and (integer? i) (exact? i) (<= 0 i) (< i (vector-length pop)))
        (raise-usage-error "run-individual" "the index must be an exact integer in [0, ~a), not ~s" (vector-length pop) i))
      (let ((f (vector-ref (live-fitness r) i)))
        (controller-with-meta "run-individual" (vector-ref pop i)
                              `(,@(if (inf? f) '() `((fitness . ,f)))
                                (generation . ,(live-generation r)) (index . ,i)))))))

(define (run-best r)
  "The best individual of the last generation live run R scored (see run-individual)."
  (check-run "run-best" r)
  (let ((i (locked r (and (live-entry r) (assq-ref (live-entry r) 'best-index)))))
    (unless i (raise-usage-error "run-best" "no generation has been scored yet"))
    (run-individual r i)))

(define (run-history r)
  "The history entries of the generations live run R has scored so far, oldest first."
  (check-run "run-history" r)
  (locked r (reverse (live-history r))))

(define (checkpoint-edits dir)
  "The run edits recorded in the newest checkpoint of DIR."
  (check-checkpoint-directory dir "checkpoint-edits" "the run directory")
  (let ((files (checkpoint-files dir)))
    (when (null? files) (raise-usage-error "checkpoint-edits" "no checkpoint in ~a" dir))
    (settings-edits (checkpoint-ref (checkpoint-header (car files)) 'settings))))

(define (same-directory? a b)
  "True if the paths A and B name one directory (the same device and inode), however spelled."
  (let ((sa (false-if-exception (stat a))) (sb (false-if-exception (stat b))))
    (and sa sb (= (stat:dev sa) (stat:dev sb)) (= (stat:ino sa) (stat:ino sb)))))

(define (scratch-directory)
  "A new, empty directory of this process under $TMPDIR (or /tmp), created here."
  (let loop ((tries 0))
    (let ((dir (string-append (or (getenv "TMPDIR") "/tmp") "/evomotion-replay-" (number->string (getpid)) "-"
                              (number->string (random 1000000000 (random-state-from-platform))))))
      (if (catch 'system-error (lambda () (mkdir dir #o700) #t)
            (lambda args (if (and (= (system-error-errno args) EEXIST) (< tries 100)) #f (apply throw args))))
          dir
          (loop (+ tries 1))))))

(define (remove-scratch dir)
  "Delete the scratch directory DIR of scratch-directory and the checkpoints in it."
  (for-each (lambda (f) (false-if-exception (delete-file f))) (checkpoint-files dir))
  (false-if-exception (rmdir dir)))

(define*/checked (replay-run dir #:key (task #f) (threads 0) (checkpoint #f) (out #f) (progress #f) (keep 3))
  "Replay the run checkpointed in DIR from its oldest checkpoint, applying the edits its newest
checkpoint records: for a run steered live, the same end as the live run, bit for bit. Keep
every checkpoint (evolve #:keep) to replay from generation 0 (or call evolve with the run's
settings, #:seeds and #:edits). The replay's own checkpoints go to #:checkpoint or nowhere:
a directory other than DIR (compared by device and inode, however spelled) that holds no
checkpoints, locked as evolve locks its own; a replay that fails before writing a checkpoint
of its own leaves it empty again. #:out is checked before anything is copied. Returns the
result."
  (check-checkpoint-directory dir "replay-run" "the run directory")
  (when checkpoint (check-checkpoint-directory checkpoint "replay-run" "#:checkpoint"))
  (let ((files (checkpoint-files dir)))
    (when (null? files) (raise-usage-error "replay-run" "no checkpoint in ~a" dir))
    (when (and checkpoint (same-directory? checkpoint dir))
      (raise-usage-error "replay-run" "#:checkpoint ~s is the replayed directory ~s itself; give a directory of its own for the replay's checkpoints"
                         checkpoint dir))
    ;; resume checks its arguments too, but only after the copy below: a bad #:out would
    ;; leave #:checkpoint holding a checkpoint, and a second try refused
    ((@ (evomotion run-arguments) check-out-directory) "replay-run" out)
    (let* ((edits (checkpoint-edits dir))
           (oldest (last files))
           (scratch (or checkpoint (scratch-directory))))
      (when checkpoint
        ;; The rule and the lock of evolve: never into a directory holding a run's checkpoints.
        (call-with-checkpoint-lock checkpoint "replay-run"
          (lambda ()
            (let ((existing (checkpoint-files checkpoint)))
              (unless (null? existing)
                (raise-usage-error "replay-run" "#:checkpoint ~s already holds the checkpoints of a run (~a file~:p, newest ~a); choose another directory"
                                   checkpoint (length existing) (basename (car existing)))))
            (copy-checkpoint oldest checkpoint))))
      (unless checkpoint (copy-checkpoint oldest scratch))
      (let* ((copy (string-append scratch "/" (basename oldest)))
             (done #f)
             (result (dynamic-wind
                       (lambda () #t)
                       (lambda ()
                         (let ((r (resume scratch #:task task #:threads threads #:out out #:progress progress
                                          #:keep keep #:edits edits)))
                           (set! done #t)
                           r))
                       (lambda ()
                         (cond ((not checkpoint) (remove-scratch scratch))
                               ;; a replay that failed before its first checkpoint of its own
                               ;; leaves #:checkpoint as it found it (empty), for another try
                               ((and (not done) (equal? (checkpoint-files checkpoint) (list copy)))
                                (false-if-exception (delete-file copy))))))))
        result))))

(define (copy-checkpoint file dir)
  "Copy checkpoint FILE into DIR under its own name, atomically (a temporary, then a rename)."
  (%write-file-atomic (string-append dir "/" (basename file))
                      (call-with-input-file file (lambda (port) (get-string-all port)) #:encoding "UTF-8")))

(define (checkpoint-generation file)
  "The generation of checkpoint FILE, from its name, as the checkpoint sorter parses it (any
number of digits: generation 1,000,000 is checkpoint-1000000.scm)."
  ((@@ (evomotion checkpoints) checkpoint-generation) (basename file)))

(define*/checked (replay-individual dir generation index #:key (task #f) (threads 0))
  "Individual INDEX of GENERATION of the run checkpointed in DIR, bit for bit: taken from that
generation's checkpoint if DIR still holds it, else recomputed by resuming the newest older
checkpoint (in a scratch directory) with the edits of DIR's newest checkpoint and stopping
after GENERATION. Carries (generation G) (index I) metadata: an ancestor named by its lineage
record, to simulate, view or record."
  (check-checkpoint-directory dir "replay-individual" "the run directory")
  (unless (and (integer? generation) (exact? generation) (>= generation 0)
               (integer? index) (exact? index) (>= index 0))
    (raise-usage-error "replay-individual" "the generation and index must be exact non-negative integers, not ~s ~s"
                       generation index))
  (let* ((files (checkpoint-files dir))
         (older (filter (lambda (f) (<= (checkpoint-generation f) generation)) files)))
    (when (null? older)
      (raise-usage-error "replay-individual" "~a holds no checkpoint of generation ~a or before" dir generation))
    (let* ((file (car older))
           (population
            (if (= (checkpoint-generation file) generation)
                (let* ((header (checkpoint-header file))
                       (t (or task (find-task (assq-ref header 'task))
                              (raise-usage-error "replay-individual" "the task ~a is not registered; pass #:task"
                                                 (assq-ref header 'task)))))
                  (checkpoint-ref (read-checkpoint file (lambda (text) (%string->controller text (task-operators t) file)))
                                  'population))
                (let ((scratch (scratch-directory)))
                  (copy-checkpoint file scratch)
                  (let ((r (dynamic-wind
                             (lambda () #t)
                             (lambda ()
                               (resume scratch #:task task #:threads threads #:progress #f #:keep 1 #:out #f
                                       #:edits (checkpoint-edits dir)
                                       #:on-generation (lambda (e) (and (= (assq-ref e 'generation) generation) 'stop))))
                             (lambda () (remove-scratch scratch)))))
                    (unless (eqv? (result-generation r) generation)
                      (raise-usage-error "replay-individual" "the run ended at generation ~a, before ~a"
                                         (result-generation r) generation))
                    (result-population r))))))
      (unless (< index (vector-length population))
        (raise-usage-error "replay-individual" "index ~a is outside the population of ~a" index (vector-length population)))
      (let ((c (vector-ref population index)))
        (controller-with-meta "replay-individual" c `((generation . ,generation) (index . ,index)))))))
