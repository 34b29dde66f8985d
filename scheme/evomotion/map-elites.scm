;;; (evomotion map-elites): evolve-archive, MAP-Elites over evomotion's controllers (Mouret and
;;; Clune 2015; CVT-MAP-Elites, Vassiliades et al. 2018), and resume-archive.
;;;
;;;   (define a (evolve-archive walk-task #:descriptors (list (duty-factor 'left-forearm)
;;;                                                           (duty-factor 'right-forearm))
;;;                             #:cells 10 #:evaluations 25000 #:seed 1 #:checkpoint "cp" #:out "out"))
;;;   (archive-best a) (archive-coverage a) (archive-qd-score a) (archive-cell a '(3 7))
;;;
;;; The run is a sequence of batches of #:batch evaluations. Evaluation i < #:init is one of
;;; the #:seeds or, after them, individual i of evolve's generation 0 for the same seed (stream
;;; (seed, 0, i, Init)); every later one is a child bred from the elites of the archive as the
;;; batch began: parents drawn uniformly (tournaments of one; #:tournament K > 1 takes the
;;; fittest of K elites drawn uniformly, a score-biased selector), then evolve's crossover,
;;; mutation and size limits, each pair of children from stream (seed, KEY, slot, Breed) with
;;; KEY = batch x 65536 + the round of breeding. Runs are evaluated by the same backends as
;;; evolve's (threads, or the MPI ranks of a cluster job) and scored on the Guile thread with
;;; the task's fitness and style points at the fixed #:phase (default 1: an elite's fitness
;;; must not depend on when it was found); each run's descriptor values place it in a cell
;;; (evomotion archive). A checkpoint per batch (#:checkpoint DIR, the newest #:keep kept, the
;;; directory locked while the run goes on) lets resume-archive end exactly where the
;;; uninterrupted run would have, at any thread count.
(define-module (evomotion map-elites)
  #:use-module (evomotion primitives)
  #:use-module (evomotion errors)
  #:use-module (evomotion operators)
  #:use-module (evomotion controllers)
  #:use-module (evomotion runs)
  #:use-module (evomotion tasks)
  #:use-module (evomotion task-run)
  #:use-module (evomotion breeding)
  #:use-module (evomotion checkpoints)
  #:use-module (evomotion scoring)
  #:use-module (evomotion statistics)
  #:use-module (evomotion provenance)
  #:use-module (evomotion result)
  #:use-module (evomotion descriptors)
  #:use-module (evomotion archive)
  #:use-module (evomotion archive-files)
  #:use-module (srfi srfi-1)
  #:use-module (srfi srfi-11)
  #:use-module (ice-9 format)
  #:export (evolve-archive
            resume-archive))

;;; Settings

(define archive-breeding-keys
  ;; The breeding options evolve-archive takes (#:breeding): evolve's, but selection, the
  ;; tournament size and elitism, which MAP-Elites fixes (uniform parents, no elites: the
  ;; archive keeps them), and the island model's options (one archive, no islands).
  (remove (lambda (k) (memq k '(selection tournament elitism islands migrants migration-every topology)))
          (breed-option-names)))

(define (breeding-options settings)
  "The breeding options alist %breed takes for the run SETTINGS: parents by tournaments of
the settings' size among the elites (1, uniform, unless recorded), no elitism."
  `((selection . tournament) (tournament . ,(or (assq-ref settings 'tournament) 1)) (elitism . 0)
    ,@(filter (lambda (e) (memq (car e) archive-breeding-keys)) settings)))

(define (scoring-task task phase)
  "TASK scored at the constant PHASE."
  (task-with task #:phase (lambda (g n) phase)))

;;; One batch

(define batch-key-stride 65536)

(define (bred-children seed batch archive n options)
  "N children bred from ARCHIVE's elites for BATCH: rounds of %breed over the elites (each
round gives one child per elite), the round's generation key BATCH x 65536 + ROUND."
  (let* ((elites (archive-elites archive))
         (parents (list->vector (map elite-controller elites)))
         (fitness (list->vector (map elite-fitness elites))))
    (let loop ((round 0) (out '()) (have 0))
      (if (>= have n)
          (list->vector (take (concatenate (reverse out)) n))
          (call-with-values
              (lambda () (%breed seed (+ (* batch batch-key-stride) round) parents fitness options))
            (lambda (children counts origins)
              (loop (+ round 1) (cons (vector->list children) out) (+ have (vector-length children)))))))))

(define (batch-candidates task settings seeds archive batch first n)
  "The N candidates of BATCH, global evaluations FIRST .. FIRST+N-1 (see the module comment)."
  (let* ((seed (assq-ref settings 'seed))
         (init (assq-ref settings 'init))
         (options (breeding-options settings))
         (k (length seeds))
         (initial (lambda (i)
                    (if (< i k)
                        (%controller-with-meta (list-ref seeds i) '())
                        (vector-ref (%random-controllers seed i 1 (task-dofs task) (task-operators task)
                                                         (task-creature-name task) options)
                                    0))))
         (bred-count (count (lambda (j) (>= (+ first j) init)) (iota n)))
         (bred (if (and (> bred-count 0) (> (archive-filled archive) 0))
                   (bred-children seed batch archive bred-count options)
                   #f)))
    (list->vector
     (let loop ((j 0) (b 0) (out '()))
       (if (= j n)
           (reverse out)
           (let ((i (+ first j)))
             (cond ((< i init) (loop (+ j 1) b (cons (initial i) out)))
                   (bred (loop (+ j 1) (+ b 1) (cons (vector-ref bred b) out)))
                   ;; nothing to breed from yet (every run so far invalid): a fresh individual
                   (else (loop (+ j 1) b (cons (initial (max i k)) out))))))))))

(define (run-stats task run)
  "The summary of RUN kept with an elite (a simulation task's), or '()."
  (if (task-def task)
      (let ((a (run-start-position run)) (b (run-final-position run)))
        `((distance . ,(- (vector-ref b 2) (vector-ref a 2))) (final-position . ,b) (steps . ,(run-steps run))
          (exit . ,(run-exit-reason run)) (hash . ,(run-trajectory-hash run))))
      '()))

(define (evaluate task evaluator pop scorer)
  "The run records of POP (#f if interrupted), scored by SCORER as they arrive."
  (task-run-population task evaluator pop #f (lambda (start end records) (scorer 'feed start end records))))

(define (run-batch st task evaluator batch)
  "Evaluate BATCH of run state ST and offer its candidates to the archive: #f if interrupted,
else the batch's history entry."
  (let* ((settings (state-settings st))
         (archive (state-archive st))
         (first (state-evaluations st))
         (n (min (assq-ref settings 'batch) (- (assq-ref settings 'evaluations) first)))
         (pop (batch-candidates task settings (state-seeds st) archive batch first n))
         (scorer (make-scorer task batch 1 n))
         (records (evaluate task evaluator pop scorer)))
    (and records
         (let-values (((fitness terms phase invalid) (scorer-results scorer records batch)))
           (let ((inserted
                  (let loop ((j 0) (inserted 0))
                    (if (= j n)
                        inserted
                        (let ((f (vector-ref fitness j)))
                          (if (not (valid-fitness? f))
                              (loop (+ j 1) inserted)
                              (let* ((run (vector-ref records j))
                                     (features (descriptor-values (archive-descriptors archive) run
                                                                  (format #f "individual ~a of batch ~a (evaluation ~a)"
                                                                          j batch (+ first j)))))
                                (loop (+ j 1)
                                      (if (archive-offer! archive (vector-ref pop j) f features (+ first j)
                                                          (run-stats task run))
                                          (+ inserted 1)
                                          inserted)))))))))
             (batch-entry archive batch (+ first n) inserted invalid))))))

(define (batch-entry archive batch evaluations inserted invalid)
  "The history entry of BATCH."
  (let ((best (archive-best archive)))
    `((batch . ,batch) (evaluations . ,evaluations) (filled . ,(archive-filled archive))
      (coverage . ,(archive-coverage archive)) (qd-score . ,(archive-qd-score archive))
      (best . ,(if best (elite-fitness best) -inf.0)) (best-cell . ,(if best (elite-cell best) -1))
      (best-distance . ,(or (and best (elite-distance best)) 0.0))
      (inserted . ,inserted) (invalid . ,invalid))))

;;; The run's state: the archive itself, whose run record (archive-run-ref) says where it is

(define (make-state archive settings seeds)
  (set-archive-run! archive 'settings settings)
  (set-archive-run! archive 'seeds seeds)
  (set-archive-run! archive 'history '())
  (set-archive-run! archive 'evaluations 0)
  archive)
(define (state-settings st) (archive-settings st))
(define (set-state-settings! st s) (set-archive-run! st 'settings s))
(define (state-archive st) st)
(define (state-evaluations st) (archive-evaluations st))
(define (state-batch st) (length (archive-history st)))   ; the next batch's number
(define (state-seeds st) (or (archive-run-ref st 'seeds) '()))
(define (state-advance! st entry)
  (set-archive-run! st 'history (append (archive-history st) (list entry)))
  (set-archive-run! st 'evaluations (assq-ref entry 'evaluations)))
(define (set-state-status! st status) (set-archive-run! st 'status status))
(define (state->archive st task seconds)
  (set-archive-run! st 'task task)
  (set-archive-run! st 'seconds seconds)
  st)

;;; The loop

(define (progress-line entry total port)
  (format port "batch ~4d  evaluations ~6d/~a  cells ~5d (~5,1f%)  QD ~10,3f  best ~9,4f~a  new ~3d~%"
          (assq-ref entry 'batch) (assq-ref entry 'evaluations) total (assq-ref entry 'filled)
          (* 100 (assq-ref entry 'coverage)) (assq-ref entry 'qd-score) (assq-ref entry 'best)
          (let ((d (assq-ref entry 'best-distance))) (if d (format #f " (~,2f m)" d) ""))
          (assq-ref entry 'inserted))
  (force-output port))

(define (show? entry total settings)
  "True for the batches that print a progress line: about 50 in a run, and the last."
  (let* ((b (assq-ref entry 'batch))
         (batches (ceiling-quotient total (assq-ref settings 'batch)))
         (every (max 1 (quotient batches 50))))
    (or (zero? (remainder (+ b 1) every)) (>= (assq-ref entry 'evaluations) total))))

(define (ceiling-quotient a b) (quotient (+ a b -1) b))

(define (run-loop st base-task threads checkpoint keep progress? on-batch)
  "Run the batches of run state ST from where it is to the end (or an interrupt): returns ST
with its status set. BASE-TASK is the task as the user gave it (checkpoints name it)."
  (let* ((settings (state-settings st))
         (task (scoring-task base-task (assq-ref settings 'phase)))
         (total (assq-ref settings 'evaluations))
         (evaluator (task-evaluator task threads))
         (writer (make-checkpoint-writer)))
    (dynamic-wind
      (lambda () #t)
      (lambda ()
        (let loop ()
          (cond
           ((>= (state-evaluations st) total) (state-finish! st writer 'complete))
           (else
            (let* ((batch (state-batch st))
                   (entry (run-batch st task evaluator batch)))
              (if (not entry)
                  (state-finish! st writer 'interrupted)
                  (begin
                    (state-advance! st entry)
                    (when progress? (when (show? entry total settings) (progress-line entry total (current-output-port))))
                    (when checkpoint
                      (let ((text (archive-text base-task st)))
                        (checkpoint-writer-start! writer (lambda () (write-checkpoint-text checkpoint batch text #:keep keep)))))
                    (let ((hook (and on-batch (on-batch entry))))
                      (cond ((>= (state-evaluations st) total) (state-finish! st writer 'complete))
                            ((%interrupted?) (state-finish! st writer 'interrupted))
                            ((eq? hook 'stop) (state-finish! st writer 'stopped))
                            (else (loop)))))))))))
      (lambda () (checkpoint-writer-close! writer)))))

(define (state-finish! st writer status)
  "Wait for the last checkpoint, set ST's status, report an interrupt; ST."
  (checkpoint-writer-await! writer)
  (set-state-status! st status)
  (when (eq? status 'interrupted)
    (format #t "interrupted: stopped after ~a evaluations~%" (state-evaluations st))
    (when (and (%interrupt-signalled?) (batch-mode?))
      (force-output (current-output-port))
      (exit 130)))
  st)

(define (with-interrupts subr thunk)
  "Call THUNK with SIGINT caught as a flag (restored afterwards), entered once."
  (let ((once ((@@ (evomotion errors) reentry-guard) subr)))
    (dynamic-wind (lambda () (once) (%catch-interrupts #t)) thunk (lambda () (%catch-interrupts #f)))))

(define (with-lock dir subr thunk)
  (if dir (call-with-checkpoint-lock dir subr thunk) (thunk)))

;;; evolve-archive

(define (seeds-of subr seeds task)
  "The seed controllers SEEDS stands for: a list of controllers, an archive (its elites,
fittest first) or an evolve result (its last population); each must fit TASK."
  (let ((cs (cond ((archive? seeds) (archive-seeds seeds))
                  ((result? seeds) (vector->list (result-population seeds)))
                  ((and (list? seeds) (every controller? seeds)) seeds)
                  (else (raise-usage-error subr "#:seeds must be a list of controllers, an archive or a result of evolve, not ~s" seeds)))))
    (for-each (lambda (c)
                (unless (equal? (controller-dofs c) (task-dofs task))
                  (raise-usage-error subr "a seed controller's DOFs ~s differ from the task's ~s" (controller-dofs c) (task-dofs task))))
              cs)
    ;; re-read over the task's operator set, as evolve does with its seeds
    (map (lambda (c)
           (if (operator-set=? (controller-operators c) (task-operators task))
               c
               (%string->controller (controller->string (%controller-with-meta c '())) (task-operators task) "#:seeds")))
         cs)))

(define (exact-in? x lo hi) (and (exact-integer? x) (>= x lo) (or (not hi) (<= x hi))))

(define*/checked (evolve-archive task #:key (descriptors #f) (kind 'grid) (cells 10) (evaluations 25000)
                                 (batch 100) (init #f) (seed 1) (threads 0) (phase 1.0) (qd-offset 0.0) (tournament 1)
                                 (breeding '()) (seeds '()) (checkpoint #f) (keep 3) (overwrite #f)
                                 (out #f) (progress #t) (on-batch #f) (cvt-samples #f))
  "MAP-Elites: fill an archive of TASK's controllers over #:descriptors (a list of descriptors,
evomotion descriptors: e.g. (list (duty-factor 'left-forearm) mean-height)) and return it
(evomotion archive: archive-best, archive-cell, archive-coverage, archive-qd-score, ...).
#:kind 'grid divides each descriptor's range into #:cells bins (an integer, or a list of one
per descriptor); 'cvt places #:cells centroids by k-means from #:seed (#:cvt-samples points,
default 50 per centroid). #:evaluations runs in all (default 25000, evolve's 500 x 50), in
batches of #:batch (100); the first #:init (default: the batch size or 10% of the runs, the
larger) are the #:seeds (a list of controllers, an archive, or a result of evolve: its
population) and random individuals, the rest children of the archive's elites (uniform
parents, or the fittest of #:tournament elites drawn uniformly; evolve's crossover, mutation
and limits, #:breeding an alist of those options, such as '((crossover . 0.5) (mutation . 0.3))). Fitness is the task's with its style points at
#:phase (default 1.0, the whole of them); #:qd-offset the fitness that counts 0 in the
QD-score. #:threads, #:checkpoint DIR, #:keep, #:overwrite, #:out DIR and #:progress as in
evolve; #:on-batch is called with each batch's history entry, 'stop ends the run. Ctrl-C stops
it after the batch, keeping the checkpoint; (resume-archive DIR) continues it."
  (require-argument "evolve-archive" (task? task) "the first argument must be a task" task)
  (require-argument "evolve-archive" (and (list? descriptors) (pair? descriptors) (every descriptor? descriptors))
                    "#:descriptors must be a non-empty list of descriptors (mean-height, (duty-factor BODY), speed, turning-rate, make-descriptor)"
                    descriptors)
  (let ((names (map descriptor-spec descriptors)))
    (require-argument "evolve-archive" (= (length names) (length (delete-duplicates names)))
                      "#:descriptors must not name one descriptor twice" names))
  (require-argument "evolve-archive" (exact-in? evaluations 1 #f) "#:evaluations must be a positive integer" evaluations)
  (require-argument "evolve-archive" (exact-in? batch 1 1000000) "#:batch must be an integer in [1, 10^6]" batch)
  (require-argument "evolve-archive" (or (not init) (exact-in? init 1 #f)) "#:init must be #f or a positive integer" init)
  (require-argument "evolve-archive" (exact-in? seed 0 (- (expt 2 64) 1)) "#:seed must be an integer in [0, 2^64)" seed)
  (require-argument "evolve-archive" (exact-in? threads 0 1024) "#:threads must be an integer in [0, 1024] (0: one per core)" threads)
  (require-argument "evolve-archive" (and (real? phase) (<= 0 phase 1)) "#:phase must be a real in [0, 1]" phase)
  (require-argument "evolve-archive" (exact-in? tournament 1 1000000) "#:tournament must be a positive integer (1: uniform parents)" tournament)
  (require-argument "evolve-archive" (and (list? breeding) (every pair? breeding)
                                          (every (lambda (e) (memq (car e) archive-breeding-keys)) breeding))
                    (format #f "#:breeding must be an alist over ~a" archive-breeding-keys) breeding)
  (require-argument "evolve-archive" (exact-in? keep 1 #f) "#:keep must be an integer >= 1" keep)
  (require-argument "evolve-archive" (boolean? overwrite) "#:overwrite must be #t or #f" overwrite)
  (require-argument "evolve-archive" (or (not out) (and (string? out) (not (string-null? out)))) "#:out must be #f or a directory name" out)
  (require-argument "evolve-archive" (boolean? progress) "#:progress must be #t or #f" progress)
  (require-argument "evolve-archive" (or (not on-batch) (procedure? on-batch)) "#:on-batch must be #f or a procedure" on-batch)
  (require-argument "evolve-archive" (or (not cvt-samples) (exact-in? cvt-samples 1 #f)) "#:cvt-samples must be #f or a positive integer" cvt-samples)
  (when checkpoint (check-checkpoint-directory checkpoint "evolve-archive" "#:checkpoint"))
  (let* ((seeds (seeds-of "evolve-archive" seeds task))
         (init (or init (max batch (quotient evaluations 10))))
         (options (let ((given (evolution-options)))   ; evolve's defaults, the given ones over them
                    (map (lambda (e) (or (assq (car e) breeding) e))
                         (filter (lambda (e) (memq (car e) archive-breeding-keys)) given))))
         (archive (make-archive descriptors #:kind kind #:cells cells #:qd-offset qd-offset #:seed seed
                                #:centroids (and (eq? kind 'cvt) cvt-samples
                                                 (cvt-centroids cells (length descriptors) seed #:samples cvt-samples))))
         (settings `((seed . ,seed) (evaluations . ,evaluations) (batch . ,batch) (init . ,(max init (length seeds)))
                     (phase . ,(exact->inexact phase))
                     ,@(if (= tournament 1) '() `((tournament . ,tournament)))   ; recorded when not uniform
                     ,@options))
         (st (make-state archive settings seeds)))
    ;; the table's one validation (interp's validate(BreedOptions)), as evolve's; MAP-Elites has
    ;; no generations for a #:limit 'dynamic to follow
    (require-argument "evolve-archive" (not (eq? (assq-ref settings 'limit) 'dynamic))
                      "#:breeding's limit must be 'size or 'depth (a 'dynamic limit follows generations, which MAP-Elites has not)"
                      (assq-ref settings 'limit))
    (check-breeding-options "evolve-archive" (breeding-options settings) "#:breeding: ")
    ((@ (evomotion run-arguments) check-out-directory) "evolve-archive" out) ; last: it creates the directory
    (timed-run "evolve-archive" st task checkpoint overwrite keep threads progress on-batch out)))

(define (timed-run subr st task checkpoint overwrite keep threads progress on-batch out)
  (let* ((start (get-internal-real-time))
         (st (with-lock checkpoint subr
               (lambda ()
                 (when (and checkpoint (string=? subr "evolve-archive"))
                   (claim-checkpoint-directory checkpoint subr overwrite))
                 (with-interrupts subr
                   (lambda () (run-loop st task (if (zero? threads) 0 threads) checkpoint keep progress on-batch))))))
         (seconds (/ (- (get-internal-real-time) start) 1.0 internal-time-units-per-second))
         (a (state->archive st task seconds)))
    (when out (write-archive a out #:threads threads))
    a))

;;; resume-archive

(define*/checked (resume-archive dir #:key (task #f) (descriptors #f) (threads 0) (out #f) (progress #t) (keep 3)
                                 (evaluations #f) (on-batch #f))
  "Continue the evolve-archive run checkpointed in DIR and return its archive, exactly as the
uninterrupted run would have ended. The task is the one registered under the checkpoint's task
name with its recorded settings (or #:task); the descriptors are found from the specs the
checkpoint records (find-descriptor; #:descriptors gives them, in the same order). If the
newest checkpoint cannot be read, the previous one is used. #:evaluations extends (or
shortens) the run."
  (check-checkpoint-directory dir "resume-archive" "the checkpoint directory")
  (require-argument "resume-archive" (or (not task) (task? task)) "#:task must be #f or a task" task)
  (require-argument "resume-archive" (or (not descriptors) (and (list? descriptors) (every descriptor? descriptors)))
                    "#:descriptors must be #f or a list of descriptors" descriptors)
  (require-argument "resume-archive" (exact-in? threads 0 1024) "#:threads must be an integer in [0, 1024]" threads)
  (require-argument "resume-archive" (or (not evaluations) (exact-in? evaluations 1 #f)) "#:evaluations must be #f or a positive integer" evaluations)
  (require-argument "resume-archive" (or (not out) (string? out)) "#:out must be #f or a directory name" out)
  (require-argument "resume-archive" (exact-in? keep 1 #f) "#:keep must be an integer >= 1" keep)
  (require-argument "resume-archive" (or (not on-batch) (procedure? on-batch)) "#:on-batch must be #f or a procedure" on-batch)
  (unless (and (file-exists? dir) (pair? (checkpoint-files dir)))
    (raise-usage-error "resume-archive" "~s holds no checkpoint files (checkpoint-NNNNNN.scm): nothing to resume" dir))
  ((@ (evomotion run-arguments) check-out-directory) "resume-archive" out)  ; before any work
  (call-with-checkpoint-lock dir "resume-archive"
    (lambda ()
      (let loop ((files (checkpoint-files dir)) (reasons '()))
        (when (null? files)
          (throw 'evomotion-error "resume-archive" "~A"
                 (list (format #f "no readable archive checkpoint in ~a:~{~%  ~a~}" dir (reverse reasons))) #f))
        (let ((got (catch #t
                     (lambda () (read-archive-file (car files) #:task task #:descriptors descriptors #:who "resume-archive"))
                     (lambda (key . args)
                       (when (memq key '(evomotion-usage-error quit)) (apply throw key args))
                       (let ((why (condition-text (cons key args))))
                         (format #t "resume-archive: cannot use ~a: ~a~%" (car files) why)
                         (cons 'failed why))))))
          (if (and (pair? got) (eq? (car got) 'failed))
              (loop (cdr files) (cons (cdr got) reasons))
              (let* ((t (car got)) (st (cdr got)))
                (when evaluations (set-state-settings! st (cons (cons 'evaluations evaluations)
                                                                 (alist-delete 'evaluations (state-settings st)))))
                (let* ((start (get-internal-real-time))
                       (st (with-interrupts "resume-archive"
                             (lambda () (run-loop st t threads dir keep progress on-batch))))
                       (seconds (/ (- (get-internal-real-time) start) 1.0 internal-time-units-per-second))
                       (a (state->archive st t seconds)))
                  (when out (write-archive a out #:threads threads))
                  a))))))))
