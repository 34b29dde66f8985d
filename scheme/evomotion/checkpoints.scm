;;; (evomotion checkpoints): the checkpoint files of an evolution run.
;;;
;;; A checkpoint is a versioned S-expression text file, DIR/checkpoint-GGGGGG.scm for the
;;; generation G it was written after (six digits at least; names sort by the number). It is a
;;; sequence of top-level forms (format in docs/scheme.md, "Checkpoint format"):
;;;   (evomotion-checkpoint 1)
;;;   (task NAME) (task-settings ALIST) (settings ALIST) (generation G)
;;;   (fitness #(F ...)) (history ENTRY ...)
;;;   (controller ...) ...        ; the population of generation G, as .gp forms, in order
;;;   (checksum "HEX")            ; FNV-1a 64 of every byte before this form
;;;   (end N)                     ; N controllers: a truncated file is detected
;;; Files are written atomically (temporary file, fsync, rename); the newest KEEP are kept, and
;;; temporaries left by a writer killed before its rename are deleted at the next write, once
;;; the process that wrote them is gone. A run holds DIR/evomotion.lock (an exclusive flock on
;;; it, the file holding its PID and start time) while it runs: a second run on the same
;;; directory is refused (docs/scheme.md, "Checkpoints").
(define-module (evomotion checkpoints)
  #:use-module (evomotion primitives)
  #:use-module (evomotion errors)
  #:use-module (evomotion controllers)
  #:use-module (ice-9 textual-ports)
  #:use-module (ice-9 regex)
  #:use-module ((ice-9 ftw) #:select (scandir))
  #:use-module (ice-9 threads)
  #:use-module (ice-9 exceptions)
  #:use-module (srfi srfi-9)
  #:use-module (srfi srfi-1)
  #:export (checkpoint-version
            write-checkpoint
            write-checkpoint-text
            checkpoint-text-of
            read-checkpoint
            read-checkpoint-forms
            checkpoint-files
            checkpoint-ref
            checkpoint-header
            ensure-directory
            check-checkpoint-directory
            claim-checkpoint-directory
            call-with-checkpoint-lock
            make-checkpoint-writer
            checkpoint-writer-start!
            checkpoint-writer-await!
            checkpoint-writer-close!))

(define checkpoint-version 1)

;;; The background writer: evolve writes each generation's checkpoint in a thread of its own
;;; while the next generation is bred and its episodes run, so that rank 0's serial work per
;;; generation does not include it (docs/cluster.md, "Overlap"). One thread serves a whole run
;;; (rather than starting a Guile thread per checkpoint);
;;; it writes one checkpoint at a time: starting the next waits for the last. A failed write
;;; is kept and raised by the next start or await.

(define-record-type <checkpoint-writer>
  (%make-checkpoint-writer mutex ready thread job busy? failure closed?)
  checkpoint-writer?
  (mutex writer-mutex)
  (ready writer-ready)                      ; signalled when a job is given, ends, or on close
  (thread writer-thread set-writer-thread!) ; started with the first job
  (job writer-job set-writer-job!)          ; the thunk to run next, or #f
  (busy? writer-busy? set-writer-busy!)     ; a job was given and has not ended
  (failure writer-failure set-writer-failure!) ; #f, or the exception of the last job, boxed
  (closed? writer-closed? set-writer-closed!))

(define (make-checkpoint-writer)
  "A background writer with no thread yet (checkpoint-writer-start! starts it)."
  (%make-checkpoint-writer (make-mutex) (make-condition-variable) #f #f #f #f #f))

(define (writer-loop w)
  "The writer thread of W: run each job given, until W is closed."
  (let next ()
    (let ((job (with-mutex (writer-mutex w)
                 (let wait ()
                   (cond ((writer-job w) => (lambda (job) (set-writer-job! w #f) job))
                         ((writer-closed? w) #f)
                         (else (wait-condition-variable (writer-ready w) (writer-mutex w)) (wait)))))))
      (when job
        (let ((failure (with-exception-handler (lambda (e) (vector e)) (lambda () (job) #f) #:unwind? #t)))
          (with-mutex (writer-mutex w)
            (set-writer-failure! w failure)
            (set-writer-busy! w #f)
            (broadcast-condition-variable (writer-ready w))))
        (next)))))

(define* (checkpoint-writer-await! w #:optional (raise? #t))
  "Wait until W's job, if any, has ended. If it failed, raise its error (RAISE? true) or report
it on the error port (the caller is being left by another error)."
  (require-argument "checkpoint-writer-await!" (checkpoint-writer? w) "the first argument must be a checkpoint writer" w)
  (let ((failure (with-mutex (writer-mutex w)
                   (let wait ()
                     (when (writer-busy? w)
                       (wait-condition-variable (writer-ready w) (writer-mutex w))
                       (wait)))
                   (let ((f (writer-failure w))) (set-writer-failure! w #f) f))))
    (when failure
      (if raise?
          (raise-exception (vector-ref failure 0))
          (format (current-error-port) "evomotion: writing the last checkpoint failed too: ~a~%"
                  (condition-text (vector-ref failure 0)))))))

(define (checkpoint-writer-start! w thunk)
  "Wait for W's last job (raising its error, if it failed), then have W's thread call THUNK."
  (require-argument "checkpoint-writer-start!" (checkpoint-writer? w) "the first argument must be a checkpoint writer" w)
  (require-argument "checkpoint-writer-start!" (procedure? thunk) "the second argument must be a procedure" thunk)
  (checkpoint-writer-await! w)
  (with-mutex (writer-mutex w)
    (when (writer-closed? w) (raise-usage-error "checkpoint-writer-start!" "the writer is closed"))
    (set-writer-job! w thunk)
    (set-writer-busy! w #t)
    (unless (writer-thread w)
      (set-writer-thread! w (call-with-new-thread (lambda () (writer-loop w)))))
    (broadcast-condition-variable (writer-ready w))))

(define (checkpoint-writer-close! w)
  "Wait for W's last job without raising (see checkpoint-writer-await!), then end W's thread."
  (require-argument "checkpoint-writer-close!" (checkpoint-writer? w) "the first argument must be a checkpoint writer" w)
  (checkpoint-writer-await! w #f)
  (let ((t (with-mutex (writer-mutex w)
             (set-writer-closed! w #t)
             (broadcast-condition-variable (writer-ready w))
             (writer-thread w))))
    (when t (join-thread t))))

(define (ensure-directory dir)
  "Create DIR and its missing parents."
  (unless (or (string-null? dir) (file-exists? dir))
    (ensure-directory (dirname dir))
    (mkdir dir)))

(define (checkpoint-name generation)
  "The file name of the checkpoint of GENERATION."
  (format #f "checkpoint-~6,'0d.scm" generation))

(define checkpoint-name-rx (make-regexp "^checkpoint-([0-9]+)\\.scm$"))

(define (checkpoint-generation name)
  "The generation in the checkpoint file NAME (a base name), or #f if NAME is not one."
  (let ((m (regexp-exec checkpoint-name-rx name)))
    (and m (string->number (match:substring m 1)))))

(define (directory-entries dir)
  "The entries of DIR, or '() if it cannot be listed."
  (or (false-if-exception (scandir dir)) '()))

(define (checkpoint-files dir)
  "The checkpoint files in DIR, full paths, newest (highest generation, by number: generation
1,000,000 sorts after 999,999) first."
  (require-argument "checkpoint-files" (string? dir) "the argument must be a directory name" dir)
  (if (not (file-exists? dir))
      '()
      (map (lambda (entry) (string-append dir "/" (cdr entry)))
           (sort (filter-map (lambda (f) (let ((g (checkpoint-generation f))) (and g (cons g f))))
                             (directory-entries dir))
                 (lambda (a b) (> (car a) (car b)))))))

(define (process-state pid)
  "The state letter of process PID (field 3 of /proc/PID/stat: R, S, Z, ...), or #f."
  (false-if-exception
   (let ((text (call-with-input-file (format #f "/proc/~a/stat" pid) get-string-all)))
     (string-ref (string-trim (substring text (+ 1 (string-rindex text #\))))) 0))))

(define (process-alive? pid)
  "True if a process PID exists (signal 0 reaches it, or it exists but is not ours) and is not
a zombie (a process that has exited and not been reaped holds nothing: its files and locks are
closed)."
  (and (catch 'system-error
         (lambda () (kill pid 0) #t)
         (lambda args (= (system-error-errno args) EPERM)))
       (not (memv (process-state pid) '(#\Z #\X)))))

(define stale-temporary-rx (make-regexp "^checkpoint-[0-9]+\\.scm\\.tmp\\.([0-9]+)\\.[0-9]+$"))

(define (stale-temporaries dir)
  "The temporary files in DIR that checkpoint writes killed before their rename left behind
(CHECKPOINT.tmp.PID.N, see %write-file-atomic) whose process PID is gone, full paths. They are
never read as checkpoints; write-checkpoint deletes them so that they do not pile up. A
temporary of a live process (another run's write in flight) is never touched."
  (filter-map (lambda (f)
                (let ((m (regexp-exec stale-temporary-rx f)))
                  (and m
                       (let ((pid (string->number (match:substring m 1))))
                         (and (not (= pid (getpid))) (not (process-alive? pid))))
                       (string-append dir "/" f))))
              (directory-entries dir)))

;;; The directory: validation, the lock, refusing to reuse it

(define (check-checkpoint-directory dir subr what)
  "Raise a usage error of SUBR unless DIR (the value of WHAT, e.g. \"#:checkpoint\") is a
non-empty path that is a directory or does not exist yet."
  (require-argument subr (string? dir) (string-append what " must be a directory name (a string)") dir)
  (require-argument subr (not (string-null? dir)) (string-append what " must not be empty") dir)
  (when (and (file-exists? dir) (not (eq? (stat:type (stat dir)) 'directory)))
    (raise-usage-error subr "~a ~s exists and is not a directory" what dir)))

(define lock-name "evomotion.lock")

(define (process-start-time pid)
  "The start time of process PID (field 22 of /proc/PID/stat), a string, or #f."
  (false-if-exception
   (let* ((text (call-with-input-file (format #f "/proc/~a/stat" pid) get-string-all))
          (fields (string-tokenize (substring text (+ 1 (string-rindex text #\)))))))
     (list-ref fields 19))))

(define (lock-owner text)
  "The (PID START) of a lock file's TEXT, or #f if it is not a lock's text."
  (let ((words (string-tokenize text)))
    (and (pair? words) (string->number (car words))
         (list (string->number (car words)) (and (pair? (cdr words)) (cadr words))))))

(define (lock-held? owner)
  "True if the process named by OWNER (PID START) is alive and is the process that took it."
  (and owner (process-alive? (car owner))
       (let ((now (process-start-time (car owner))))
         (or (not now) (not (cadr owner)) (string=? now (cadr owner))))))

(define (lock-text-of port)
  "The text of the lock file open on PORT, from its start."
  (seek port 0 SEEK_SET)
  (get-string-all port))

(define (same-file? port path)
  "True if PATH names the file open on PORT (the same device and inode)."
  (let ((a (stat port)) (b (false-if-exception (stat path))))
    (and b (= (stat:dev a) (stat:dev b)) (= (stat:ino a) (stat:ino b)))))

(define (acquire-lock dir subr)
  "Take DIR's lock for this process and return it (for release-lock); raise a usage error of
SUBR naming the holder if another live process holds it. Atomic: the lock is an exclusive
flock on DIR/evomotion.lock, held while the port stays open (the kernel drops it when the
process ends, however), so of two runs started together exactly one has it. Under it the
file's text (PID and start time) is checked too: a live process named there other than this
one (a run of an evomotion without flock) holds it; a dead or zombie one's lock is taken over.
The holder writes its own PID and start time."
  (let ((path (string-append dir "/" lock-name))
        (text (format #f "~a ~a~%" (getpid) (or (process-start-time (getpid)) ""))))
    (define (in-use owner)
      (raise-usage-error subr "~a is in use: the run of process ~a holds its lock ~a; wait for it to end, or choose another directory"
                         dir (if owner (car owner) "(unknown)") path))
    (let loop ((attempt 0))
      (let ((port (catch 'system-error
                    (lambda () (open path (logior O_RDWR O_CREAT O_CLOEXEC) #o644))
                    (lambda args
                      (raise-usage-error subr "cannot take the lock ~a: ~a" path
                                         (strerror (system-error-errno args)))))))
        (if (not (catch 'system-error
                   (lambda () (flock port (logior LOCK_EX LOCK_NB)) #t)
                   (lambda args
                     (unless (memv (system-error-errno args) (list EWOULDBLOCK EAGAIN))
                       (close-port port)
                       (raise-usage-error subr "cannot take the lock ~a: ~a" path (strerror (system-error-errno args))))
                     #f)))
            (let ((owner (lock-owner (or (false-if-exception (lock-text-of port)) ""))))
              (close-port port)
              (in-use owner))
            (cond
             ((not (same-file? port path))
              ;; the holder before us deleted (released) the file between our open and flock
              (close-port port)
              (if (>= attempt 20) (raise-usage-error subr "cannot take the lock ~a" path) (loop (+ attempt 1))))
             (else
              (let ((owner (lock-owner (or (false-if-exception (lock-text-of port)) ""))))
                (when (and (lock-held? owner) (not (= (car owner) (getpid))))
                  (close-port port)
                  (in-use owner))
                (truncate-file port 0)
                (seek port 0 SEEK_SET)
                (display text port)
                (force-output port)
                (cons path port)))))))))

(define (release-lock lock)
  "Release LOCK (acquire-lock's): delete its file while still holding the flock (so that a
process waiting on the old file sees it gone and opens a new one), then close it."
  (let ((path (car lock)) (port (cdr lock)))
    (unless (port-closed? port)
      (when (same-file? port path) (false-if-exception (delete-file path)))
      (close-port port))))

(define (call-with-checkpoint-lock dir subr thunk)
  "Call THUNK holding the lock of the checkpoint directory DIR (created if missing); SUBR names
the public procedure in the error when another live run holds it. The lock is released
however THUNK exits; re-entering THUNK's extent afterwards (a continuation captured inside)
is a usage error, as the run would write unlocked and release a lock no longer its own."
  (ensure-directory dir)
  (let ((lock (acquire-lock dir subr)))
    (dynamic-wind ((@@ (evomotion errors) reentry-guard) subr) thunk
                  (lambda ()
                    (hash-remove! superseded dir)   ; a claim lasts for one run only
                    (release-lock lock)))))

;; Directories whose checkpoints the user asked to replace (#:overwrite #t): DIR -> the files,
;; deleted by the first write-checkpoint of the new run, so that until the new run has a
;; checkpoint of its own the old run can still be resumed.
(define superseded (make-hash-table))

(define (claim-checkpoint-directory dir subr overwrite?)
  "Check that a new run may write its checkpoints into DIR: raise a usage error of SUBR if DIR
holds checkpoints already, saying how to resume them or choose another directory, unless
OVERWRITE? (then they are deleted once the new run has written its first checkpoint)."
  (let ((existing (checkpoint-files dir)))
    (cond ((null? existing) (hash-remove! superseded dir))
          (overwrite? (hash-set! superseded dir existing))
          (else
           (raise-usage-error subr "~a already holds the checkpoints of a run (~a file~:p, newest ~a); continue it with (resume ~s), choose another directory, or pass #:overwrite #t to replace them"
                              dir (length existing) (basename (car existing)) dir)))))

;;; Writing

(define (write-form form port)
  "Write FORM on its own line."
  (write form port)
  (newline port))

(define (checkpoint-text-of comment header controllers)
  "The complete text of a checkpoint file: the COMMENT line, the forms HEADER (a list of
data, each written on its own line but a (history ENTRY ...) form, one entry a line), the
CONTROLLERS (a vector) as .gp forms, then the (checksum \"HEX\") of every byte before it and
(end N). evolve's checkpoints and evolve-archive's are made by it (read-checkpoint-forms
reads them)."
  (let ((body (call-with-output-string
                (lambda (port)
                  (display comment port)
                  (newline port)
                  (for-each (lambda (form)
                              (if (and (pair? form) (eq? (car form) 'history))
                                  (begin
                                    (display "(history" port)
                                    (for-each (lambda (entry) (newline port) (display "  " port) (write entry port))
                                              (cdr form))
                                    (display ")\n" port))
                                  (write-form form port)))
                            header)
                  (for-each (lambda (c) (display (controller->string c) port)) (vector->list controllers))))))
    (string-append body
                   (call-with-output-string
                     (lambda (port)
                       (write-form `(checksum ,(%text-checksum body)) port)
                       (write-form `(end ,(vector-length controllers)) port))))))

(define* (checkpoint-text task-name task-settings settings generation fitness history population
                          #:optional (lineage #f) (champion #f) (creature-form #f) (operators #f) (out #f)
                          (steady #f))
  "The complete text of a checkpoint, with its checksum and (end N) forms; LINEAGE, the run's
lineage records (evomotion lineage), if any, as a (lineage (RECORD ...)) form; CHAMPION, the
run's hall of fame (KEY GENERATION CONTROLLER-TEXT), if any, as a (champion ...) form;
CREATURE-FORM, the task's figure as creature form text, if any, as a (creature-form \"TEXT\")
form (a string: Guile's reader would read its -0 as exact 0); OPERATORS, the task's operator
names, if any, as an (operators (NAME ...)) form; OUT, the run's #:out directory as the run
records it, if any, as an (out \"DIR\") form; STEADY, a steady-state run's bred count, children in
flight and arrivals (evomotion steady-state), if any, as a (steady ...) form."
  (checkpoint-text-of ";;; evomotion checkpoint (docs/scheme.md, \"Checkpoint format\")"
                      `((evomotion-checkpoint ,checkpoint-version) (task ,task-name)
                        (task-settings ,task-settings)
                        ,@(if creature-form `((creature-form ,creature-form)) '())
                        ,@(if operators `((operators ,operators)) '())
                        ,@(if out `((out ,out)) '())
                        (settings ,settings) (generation ,generation)
                        (fitness ,fitness)
                        ;; before the history: its controller text is a string, which must not
                        ;; come between the history and the first controller form
                        ,@(if champion `((champion ,champion)) '())
                        ,@(if steady `((steady ,steady)) '())
                        (history ,@history)
                        ,@(if lineage `((lineage ,lineage)) '()))
                      population))

(define* (write-checkpoint dir #:key task-name task-settings settings generation fitness history
                           population (keep 3) (lineage #f) (champion #f) (creature-form #f) (operators #f) (out #f)
                           (steady #f))
  "(write-checkpoint DIR #:task-name #:task-settings #:settings #:generation #:fitness #:history #:population #:keep #:lineage #:champion #:creature-form #:operators #:out #:steady): Write the checkpoint of GENERATION into DIR atomically, then delete the checkpoints the user
asked to replace (claim-checkpoint-directory), all but the newest KEEP (an integer >= 1), and
temporaries of writers that are gone. POPULATION is a vector of controllers, FITNESS a vector
of reals, LINEAGE the run's lineage records (evomotion lineage), written as a
(lineage (RECORD ...)) form, CHAMPION the hall of fame's (KEY GENERATION CONTROLLER-TEXT),
CREATURE-FORM the task's figure (creature form text, figure-text), or #f for none, OPERATORS
the task's operator names (or #f), OUT the run's #:out as resume finds it (\"..\": the parent of
DIR; or #f), STEADY the asynchronous steady state's (steady ...) form (evomotion steady-state),
or #f for a generational run."
  (write-checkpoint-text dir generation
                         (checkpoint-text task-name task-settings settings generation fitness history
                                          population lineage champion creature-form operators out steady)
                         #:keep keep))

(define* (write-checkpoint-text dir number text #:key (keep 3))
  "(write-checkpoint-text DIR NUMBER TEXT #:keep): Write TEXT (a checkpoint's, checkpoint-text-of) atomically as DIR/checkpoint-NUMBER.scm, then
delete the checkpoints the user asked to replace (claim-checkpoint-directory), all but the
newest KEEP (an integer >= 1), and temporaries of writers that are gone. NUMBER is evolve's
generation or evolve-archive's batch."
  (require-argument "write-checkpoint" (and (exact-integer? keep) (>= keep 1))
                    "#:keep must be an integer >= 1 (the newest checkpoints kept)" keep)
  (ensure-directory dir)
  (let ((path (string-append dir "/" (checkpoint-name number))))
    (%write-file-atomic path text)
    (%checkpoint-written path)
    (let ((old (hash-ref superseded dir)))
      (when old
        (for-each (lambda (f) (unless (string=? f path) (false-if-exception (delete-file f)))) old)
        (hash-remove! superseded dir)))
    (let ((files (checkpoint-files dir)))
      (for-each delete-file (drop files (min keep (length files)))))
    (for-each (lambda (f) (false-if-exception (delete-file f))) (stale-temporaries dir))))

;;; Reading

(define (skip-whitespace-and-comments port)
  "Advance PORT past whitespace and ; comments."
  (let ((c (peek-char port)))
    (cond ((eof-object? c) #t)
          ((char-whitespace? c) (read-char port) (skip-whitespace-and-comments port))
          ((char=? c #\;) (get-line port) (skip-whitespace-and-comments port))
          (else #t))))

(define (alist? x)
  "True for a list of pairs with symbol keys."
  (and (list? x) (every (lambda (e) (and (pair? e) (symbol? (car e)))) x)))

(define (count? x lo)
  "True for an exact integer >= LO."
  (and (exact-integer? x) (>= x lo)))

(define (check-contents cp fail dofs)
  "Call FAIL with a reason unless the checkpoint alist CP is consistent: types and ranges of
its settings, generation, fitness and history, and every controller's DOFs equal to DOFS
(when given)."
  (let* ((settings (assq-ref cp 'settings))
         (pop (and (alist? settings) (assq-ref settings 'pop)))
         (g (assq-ref cp 'generation))
         (fitness (assq-ref cp 'fitness))
         (history (assq-ref cp 'history))
         (population (assq-ref cp 'population)))
    (unless (or (symbol? (assq-ref cp 'task)) (not (assq-ref cp 'task)))
      (fail "the task name ~s is not a symbol" (assq-ref cp 'task)))
    (unless (alist? (assq-ref cp 'task-settings)) (fail "the task settings are not an alist"))
    (unless (alist? settings) (fail "the settings are not an alist"))
    (for-each (lambda (key lo)
                (unless (count? (assq-ref settings key) lo)
                  (fail "setting ~a is ~s, not an integer >= ~a" key (assq-ref settings key) lo)))
              '(pop generations seed max-size tournament) '(1 1 0 1 1))
    (let ((elitism (assq-ref settings 'elitism)))
      (unless (and (count? elitism 0) (<= elitism pop))
        (fail "setting elitism is ~s, not an integer in [0, pop ~a]" elitism pop)))
    (for-each (lambda (key)
                (let ((v (assq-ref settings key)))
                  (unless (and (real? v) (<= 0 v 1)) (fail "setting ~a is ~s, not a rate in [0, 1]" key v))))
              '(crossover mutation))
    (unless (memq (assq-ref settings 'limit) '(size depth dynamic))
      (fail "setting limit is ~s, not size, depth or dynamic" (assq-ref settings 'limit)))
    (unless (count? g 0) (fail "the generation is ~s, not an integer >= 0" g))
    (unless (= (vector-length population) pop)
      (fail "~a controllers but a population of ~a" (vector-length population) pop))
    (unless (and (vector? fitness) (= (vector-length fitness) pop)
                 (every (lambda (f) (and (real? f) (not (nan? f)))) (vector->list fitness)))
      (fail "the fitness is not a vector of ~a numbers" pop))
    (unless (and (list? history) (= (length history) (+ g 1)))
      (fail "the history has ~a entries, not one per generation 0..~a"
            (if (list? history) (length history) "no") g))
    (let loop ((i 0) (entries history))
      (unless (null? entries)
        (let ((e (car entries)))
          (unless (and (alist? e) (eqv? (assq-ref e 'generation) i)
                       (count? (assq-ref e 'best-index) 0) (< (assq-ref e 'best-index) pop)
                       (real? (assq-ref e 'best)))
            (fail "history entry ~a is not an entry of generation ~a with a best-index below ~a" i i pop))
          (loop (+ i 1) (cdr entries)))))
    (when dofs
      (do ((i 0 (+ i 1))) ((= i (vector-length population)))
        (let ((c (vector-ref population i)))
          (unless (equal? (controller-dofs c) dofs)
            (fail "controller ~a has the DOFs ~s, not the task's ~s" i (controller-dofs c) dofs)))))))

(define max-checkpoint-bytes
  ;; The largest checkpoint read, as for every other file evomotion reads (evo::read_file).
  (* 256 1024 1024))

(define* (read-checkpoint file controller-reader #:key (dofs #f))
  "(read-checkpoint FILE CONTROLLER-READER #:dofs): Read checkpoint FILE: an alist of its header forms ((task . NAME) (settings . ALIST) ...)
with (population . VECTOR), the controllers read by (CONTROLLER-READER TEXT) from each
controller form's exact text. Raises an evomotion-error naming FILE if it is not a complete,
consistent checkpoint of a known version: a regular file whose checksum (when it has one)
matches, with settings, generation, fitness and history of the right types and sizes, and
every controller's DOFs equal to DOFS when given."
  (define (fail fmt . args)
    (throw 'evomotion-error "resume" "~A" (list (apply format #f (string-append file ": " fmt) args)) #f))
  (require-argument "read-checkpoint" (string? file) "the first argument must be a file name" file)
  (require-argument "read-checkpoint" (procedure? controller-reader) "the second argument must be a procedure" controller-reader)
  (let* ((forms (read-checkpoint-forms file controller-reader "resume"))
         (header (car forms))
         (population (cdr forms)))
    (when (assq 'evomotion-archive-checkpoint header)
      (fail "an archive checkpoint of evolve-archive, not of evolve: continue it with (resume-archive DIR)"))
    (unless (equal? (assq-ref header 'evomotion-checkpoint) checkpoint-version)
      (fail "not a version ~a checkpoint" checkpoint-version))
    (for-each (lambda (key) (unless (assq key header) (fail "no (~a ...) form" key)))
              '(task task-settings settings generation fitness history))
    (let ((cp (cons (cons 'population population) header)))
      (check-contents cp fail dofs)
      cp)))

(define (read-checkpoint-forms file controller-reader subr)
  "The forms of the checkpoint text FILE (checkpoint-text-of): a pair of the alist of its
header forms ((KEY . VALUE) ...; a (history E ...) form as (history E ...)) and the vector of
its controllers, each read by (CONTROLLER-READER TEXT) from its form's exact text. Raises an
evomotion-error of SUBR naming FILE unless it is a regular file within the size limit whose
checksum (when it has one) matches its text and whose (end N) counts its controllers."
  (define (fail fmt . args)
    (throw 'evomotion-error subr "~A" (list (apply format #f (string-append file ": " fmt) args)) #f))
  (unless (false-if-exception (eq? (stat:type (stat file)) 'regular))
    (fail "not a regular file"))
  (when (> (stat:size (stat file)) max-checkpoint-bytes)
    (fail "larger than the limit of ~a MiB" (quotient max-checkpoint-bytes (* 1024 1024))))
  (let* ((text (catch #t
                 (lambda () (call-with-input-file file get-string-all #:encoding "UTF-8"))
                 (lambda (key . args) (fail "cannot read the file (~a)" key))))
         (port (open-input-string text)))
    (let loop ((header '()) (controllers '()))
      (skip-whitespace-and-comments port)
      (let* ((start (ftell port))
             (form (catch #t (lambda () (read port))
                     (lambda (key . args) (fail "unreadable text (~a)" key)))))
        (cond
         ((eof-object? form) (fail "truncated: no (end N) form"))
         ((not (pair? form)) (fail "unexpected datum ~s" form))
         ((eq? (car form) 'controller)
          (loop header (cons (catch #t
                               (lambda () (controller-reader (substring text start (ftell port))))
                               (lambda (key . args)
                                 (fail "controller ~a: ~a" (length controllers) (condition-text (cons key args)))))
                             controllers)))
         ((eq? (car form) 'checksum)
          (let ((sum (%text-checksum (substring text 0 start))))
            (unless (equal? (and (pair? (cdr form)) (cadr form)) sum)
              (fail "checksum mismatch (the file says ~s, its text gives ~s): the file was changed or damaged"
                    (and (pair? (cdr form)) (cadr form)) sum))
            (loop header controllers)))
         ((eq? (car form) 'end)
          (let ((population (list->vector (reverse controllers))))
            (unless (and (pair? (cdr form)) (equal? (cadr form) (vector-length population)))
              (fail "~a controllers but ~s" (vector-length population) form))
            (cons header population)))
         ((eq? (car form) 'history) (loop (cons (cons 'history (cdr form)) header) controllers))
         (else (loop (cons (cons (car form) (if (pair? (cdr form)) (cadr form) #f)) header) controllers)))))))

(define (checkpoint-header file)
  "The header forms of checkpoint FILE, ((KEY . VALUE) ...) up to its first controller, read
without the population and unchecked (its checksum is read-checkpoint's): what resume peeks at
(the task and its settings) before reading a checkpoint whole, and what a config run compares."
  (unless (false-if-exception (eq? (stat:type (stat file)) 'regular))
    (throw 'evomotion-error "resume" "~A" (list (format #f "~a: not a regular file" file)) #f))
  (call-with-input-file file
    (lambda (port)
      (let loop ((acc '()))
        (let ((form (read port)))
          (if (or (eof-object? form) (and (pair? form) (eq? (car form) 'controller)))
              (reverse acc)
              (loop (if (pair? form) (cons (cons (car form) (and (pair? (cdr form)) (cadr form))) acc) acc))))))
    #:encoding "UTF-8"))

(define (checkpoint-ref checkpoint key)
  "The value of KEY in a checkpoint read by read-checkpoint."
  (assq-ref checkpoint key))
