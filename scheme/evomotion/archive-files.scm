;;; (evomotion archive-files): an archive's text (the checkpoints of evolve-archive and the
;;; archive.scm of its #:out directory, one format) and the files #:out writes:
;;;
;;;   archive.scm       the archive, read back by (read-archive "DIR/archive.scm")
;;;   best.gp           the fittest elite;  cells/cell-NNNNN.gp  every elite, with its cell,
;;;                     descriptor values and fitness in its metadata (replay gives the fitness)
;;;   stats.tsv         one row per batch: evaluations, filled, coverage, qd-score, best, ...
;;;   heatmap.svg       the cells coloured by fitness (evomotion archive-report)
;;;   run.scm           wall time, threads, status, task and settings
;;;   report.html       the archive report: the heat map, each cell's controller playable
;;;
;;; The text (docs/archive.md, "Files"):
;;;   (evomotion-archive-checkpoint 1)
;;;   (task NAME) (task-settings ALIST) (settings ALIST) (evaluations N)
;;;   (archive ((kind . grid|cvt) (shape N ...) (descriptors (SPEC LO HI) ...) (qd-offset . O)))
;;;   (centroids #(#(X ...) ...))                    ; a CVT archive's
;;;   (history ENTRY ...)
;;;   (elites (CELL FITNESS #(VALUE ...) EVALUATION STATS) ...)
;;;   (seeds K)                                      ; seeds not yet evaluated, after the elites
;;;   (controller ...) ...                           ; each elite's, in order, then the seeds
;;;   (checksum "HEX") (end N)
(define-module (evomotion archive-files)
  #:use-module (evomotion primitives)
  #:use-module (evomotion errors)
  #:use-module (evomotion controllers)
  #:use-module (evomotion metadata)
  #:use-module (evomotion tasks)
  #:use-module (evomotion checkpoints)
  #:use-module (evomotion provenance)
  #:use-module (evomotion report)
  #:use-module (evomotion descriptors)
  #:use-module (evomotion archive)
  #:use-module (evomotion archive-report)
  #:use-module (srfi srfi-1)
  #:use-module (ice-9 format)
  #:export (archive-text
            read-archive-file
            read-archive
            write-archive
            elite-with-meta
            archive-stats-tsv))

(define archive-version 1)

;;; Writing

(define (archive-spec a)
  `((kind . ,(archive-kind a)) (shape ,@(archive-shape a))
    (descriptors ,@(map (lambda (d) (list (descriptor-spec d) (car (descriptor-range d)) (cdr (descriptor-range d))))
                        (archive-descriptors a)))
    (qd-offset . ,(archive-qd-offset a))))

(define (archive-text task a)
  "The text of archive A of TASK's run: a checkpoint of evolve-archive, and #:out's archive.scm."
  (let* ((elites (archive-elites a))
         (seeds (let ((s (or (archive-run-ref a 'seeds) '())))
                  ;; only the seeds still to be evaluated matter to a resumed run
                  (if (< (archive-evaluations a) (length s)) s '()))))
    (checkpoint-text-of
     ";;; evomotion archive checkpoint (docs/archive.md, \"Files\")"
     `((evomotion-archive-checkpoint ,archive-version)
       (task ,(task-name task))
       (task-settings ,(task-settings task))
       (settings ,(archive-settings a))
       (evaluations ,(archive-evaluations a))
       (archive ,(archive-spec a))
       ,@(if (archive-centroids a) `((centroids ,(archive-centroids a))) '())
       (history ,@(archive-history a))
       (elites ,(map (lambda (e) (list (elite-cell e) (elite-fitness e) (elite-features e) (elite-evaluation e) (elite-stats e)))
                     elites))
       (seeds ,(length seeds)))
     (list->vector (append (map elite-controller elites) seeds)))))

;;; Reading

(define (resolve-task who file given name settings)
  "The task of an archive text: GIVEN, or the one registered under NAME, with SETTINGS applied
(stored-task-settings)."
  (let ((base (or given (and (symbol? name) (find-task name))
                  (raise-usage-error who "~a: the archive's task ~s is not registered; (register-task! TASK '~a) with the task the run used, or pass #:task"
                                     file name name))))
    (if (and (task-def base) (list? settings))
        (task-with base #:settings (stored-task-settings settings))
        base)))

(define (resolve-descriptors who file specs given task)
  "The descriptors of the recorded SPECS ((SPEC LO HI) ...): GIVEN (the same specs, in order)
or find-descriptor's, each with the recorded range."
  (let ((ds (if given
                (begin
                  (unless (equal? (map descriptor-spec given) (map car specs))
                    (raise-usage-error who "~a: #:descriptors ~s differ from the archive's ~s" file
                                       (map descriptor-spec given) (map car specs)))
                  given)
                (map (lambda (s)
                       (or (find-descriptor (car s) #:creature (and (task-def task) (task-creature task)))
                           (raise-usage-error who "~a: the archive's descriptor ~s is not known; register-descriptor! it or pass #:descriptors"
                                              file (car s))))
                     specs))))
    (map (lambda (d s) (descriptor-with-range d (cons (cadr s) (caddr s)))) ds specs)))

(define* (read-archive-file file #:key (task #f) (descriptors #f) (who "read-archive"))
  "(read-archive-file FILE #:task #:descriptors #:who): Read the archive text FILE: a pair (TASK . ARCHIVE). The task is #:task or the registered one
the file names, with its recorded settings; the descriptors #:descriptors or those its specs
name (find-descriptor). A file that is not a complete, consistent archive text is an
evomotion-error of WHO naming it; an unknown task or descriptor a usage error."
  (define (fail fmt . args)
    (throw 'evomotion-error who "~A" (list (apply format #f (string-append file ": " fmt) args)) #f))
  (let* ((peek (catch #t (lambda () (checkpoint-header file)) (lambda args (fail "its header is unreadable"))))
         (_ (unless (equal? (assq-ref peek 'evomotion-archive-checkpoint) archive-version)
              (if (assq 'evomotion-checkpoint peek)
                  (fail "a checkpoint of evolve, not of evolve-archive: continue it with (resume DIR)")
                  (fail "not a version ~a archive" archive-version))))
         (t (resolve-task who file task (assq-ref peek 'task) (assq-ref peek 'task-settings)))
         (forms (read-checkpoint-forms file (lambda (text) (%string->controller text (task-operators t) file)) who))
         (h (car forms))
         (controllers (cdr forms))
         (need (lambda (key ok? what)
                 (unless (assq key h) (fail "no (~a ...) form" key))
                 (let ((v (assq-ref h key)))
                   (unless (ok? v) (fail "(~a ...) is not ~a" key what))
                   v)))
         (settings (need 'settings (lambda (s) (and (list? s) (every pair? s)
                                                   (every (lambda (k) (exact-integer? (assq-ref s k))) '(seed evaluations batch init))
                                                   (real? (assq-ref s 'phase))))
                         "an alist with seed, evaluations, batch, init and phase"))
         (spec (need 'archive (lambda (s) (and (list? s) (memq (assq-ref s 'kind) '(grid cvt)) (list? (assq-ref s 'shape))
                                               (list? (assq-ref s 'descriptors)) (real? (assq-ref s 'qd-offset))
                                               (every (lambda (d) (and (list? d) (= (length d) 3) (real? (cadr d)) (real? (caddr d))))
                                                      (assq-ref s 'descriptors))))
                     "an archive description"))
         (ds (resolve-descriptors who file (assq-ref spec 'descriptors) descriptors t))
         (kind (assq-ref spec 'kind))
         (a (catch 'evomotion-usage-error
              (lambda ()
                (make-archive ds #:kind kind
                              #:cells (if (eq? kind 'grid) (assq-ref spec 'shape) (car (assq-ref spec 'shape)))
                              #:centroids (and (eq? kind 'cvt) (assq-ref h 'centroids))
                              #:qd-offset (assq-ref spec 'qd-offset)))
              (lambda args (fail "its archive description is inconsistent: ~a" (condition-text args)))))
         (evaluations (need 'evaluations (lambda (n) (and (exact-integer? n) (>= n 0))) "a count"))
         (history (need 'history (lambda (hs) (and (list? hs) (every (lambda (e) (and (list? e) (every pair? e))) hs)))
                        "a list of batch entries"))
         (elites (need 'elites list? "a list"))
         (seeds (need 'seeds (lambda (n) (and (exact-integer? n) (>= n 0))) "a count"))
         (d (length ds)))
    (unless (= (vector-length controllers) (+ (length elites) seeds))
      (fail "~a controllers for ~a elites and ~a seeds" (vector-length controllers) (length elites) seeds))
    (let loop ((i 0) (hs history))
      (unless (null? hs)
        (unless (eqv? (assq-ref (car hs) 'batch) i) (fail "history entry ~a is not batch ~a's" i i))
        (loop (+ i 1) (cdr hs))))
    (unless (or (null? history) (eqv? (assq-ref (last history) 'evaluations) evaluations))
      (fail "the last batch's evaluations differ from (evaluations ~a)" evaluations))
    (for-each
     (lambda (e i)
       (unless (and (list? e) (= (length e) 5)
                    (exact-integer? (car e)) (<= 0 (car e)) (< (car e) (archive-size a))
                    (real? (cadr e)) (finite? (cadr e))
                    (vector? (caddr e)) (= (vector-length (caddr e)) d) (every real? (vector->list (caddr e)))
                    (exact-integer? (cadddr e)) (list? (list-ref e 4)))
         (fail "elite ~a is not (CELL FITNESS #(VALUE ...) EVALUATION STATS) of this archive" i))
       (when (vector-ref (archive-cells a) (car e)) (fail "two elites of cell ~a" (car e)))
       (unless (= (archive-cell-of a (caddr e)) (car e))
         (fail "elite ~a's descriptor values fall in cell ~a, not ~a" i (archive-cell-of a (caddr e)) (car e)))
       (unless (equal? (controller-dofs (vector-ref controllers i)) (task-dofs t))
         (fail "controller ~a has the DOFs ~s, not the task's ~s" i (controller-dofs (vector-ref controllers i)) (task-dofs t)))
       (vector-set! (archive-cells a) (car e)
                    (make-elite (car e) (vector-ref controllers i) (exact->inexact (cadr e)) (caddr e) (cadddr e) (list-ref e 4))))
     elites (iota (length elites)))
    (set-archive-run! a 'settings settings)
    (set-archive-run! a 'history history)
    (set-archive-run! a 'evaluations evaluations)
    (set-archive-run! a 'seeds (map (lambda (i) (vector-ref controllers (+ (length elites) i))) (iota seeds)))
    (set-archive-run! a 'task t)
    (cons t a)))

(define*/checked (read-archive file #:key (task #f) (descriptors #f))
  "The archive in FILE (an #:out directory's archive.scm, or a checkpoint of evolve-archive),
with its run's task, settings and history. The task is the registered one the file names
(or #:task), the descriptors those its specs name (or #:descriptors)."
  (require-argument "read-archive" (string? file) "the first argument must be a file name" file)
  (require-argument "read-archive" (or (not task) (task? task)) "#:task must be #f or a task" task)
  (unless (file-exists? file) (raise-usage-error "read-archive" "~s does not exist" file))
  (cdr (read-archive-file file #:task task #:descriptors descriptors #:who "read-archive")))

;;; The #:out files

(define (elite-with-meta e a)
  "Elite E's controller with its provenance: fitness, phase, seed, task and task settings (as
evolve's best.gp records them, so that replay scores it to its fitness), cell, descriptor
values and the evaluation that found it."
  (let* ((task (archive-task a))
         (settings (archive-settings a)))
    (controller-with-meta
     "write-archive" (elite-controller e)
     `((fitness . ,(elite-fitness e))
       (phase . ,(assq-ref settings 'phase))
       (seed . ,(assq-ref settings 'seed))
       ,@(if (and task (task-name task)) `((task . ,(task-name task))) '())
       ,@(if (and task (task-def task)) (settings-meta task) '())
       (cell . ,(elite-cell e))
       (descriptors ,@(map (lambda (d v) (list (descriptor-name d) v)) (archive-descriptors a) (vector->list (elite-features e))))
       (evaluation . ,(elite-evaluation e))))))

(define history-columns '(batch evaluations filled coverage qd-score best best-cell best-distance inserted invalid))

(define (archive-stats-tsv a)
  "Archive A's history as TSV text, one row per batch."
  (string-append
   (string-join (map symbol->string history-columns) "\t") "\n"
   (string-concatenate
    (map (lambda (e) (string-append (string-join (map (lambda (k) (format #f "~a" (assq-ref e k))) history-columns) "\t") "\n"))
         (archive-history a)))))

(define* (write-archive a dir #:key (threads #f))
  "(write-archive A DIR #:threads): Write archive A's #:out files into DIR (see the module comment)."
  (require-argument "write-archive" (archive? a) "the first argument must be an archive" a)
  (require-argument "write-archive" (and (string? dir) (not (string-null? dir))) "the second argument must be a directory name" dir)
  (let ((task (archive-task a)))
    (require-argument "write-archive" task "the archive records no task (an archive of evolve-archive or read-archive)" a)
    (ensure-directory (string-append dir "/cells"))
    (%write-file-atomic (string-append dir "/archive.scm") (archive-text task a))
    (%write-file-atomic (string-append dir "/stats.tsv") (archive-stats-tsv a))
    (for-each (lambda (e)
                (write-controller (elite-with-meta e a) (format #f "~a/cells/cell-~5,'0d.gp" dir (elite-cell e))))
              (archive-elites a))
    (let ((best (archive-best a)))
      (when best (write-controller (elite-with-meta best a) (string-append dir "/best.gp"))))
    (%write-file-atomic (string-append dir "/heatmap.svg") (archive-heatmap-svg a))
    (write-run-info (string-append dir "/run.scm")
                    `((seconds . ,(archive-run-ref a 'seconds)) (threads . ,threads)
                      (status . ,(symbol->string (or (archive-status a) 'complete)))
                      (task . ,(task-name task)) (task-settings . ,(task-settings task))
                      (settings . ,(archive-settings a)) (kind . archive)))
    (write-archive-report a (string-append dir "/report.html") #:threads threads)
    dir))
