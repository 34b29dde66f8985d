;;; (evomotion checkpoints): the checkpoint files of an evolution run.
;;;
;;; A checkpoint is a versioned S-expression text file, DIR/checkpoint-GGGGGG.scm for the
;;; generation G it was written after. It is a sequence of top-level forms (format in
;;; docs/scheme.md, "Checkpoint format"):
;;;   (evomotion-checkpoint 1)
;;;   (task NAME) (task-settings ALIST) (settings ALIST) (generation G)
;;;   (fitness #(F ...)) (history ENTRY ...)
;;;   (controller ...) ...        ; the population of generation G, as .gp forms, in order
;;;   (end N)                     ; N controllers: a truncated file is detected
;;; Files are written atomically (temporary file, fsync, rename); the newest KEEP are kept, and
;;; temporaries left by a writer killed before its rename are deleted at the next write.
(define-module (evomotion checkpoints)
  #:use-module (evomotion primitives)
  #:use-module (evomotion errors)
  #:use-module (evomotion controllers)
  #:use-module (ice-9 textual-ports)
  #:use-module ((ice-9 ftw) #:select (scandir))
  #:use-module (srfi srfi-1)
  #:export (checkpoint-version
            write-checkpoint
            read-checkpoint
            checkpoint-files
            checkpoint-ref
            ensure-directory))

(define checkpoint-version 1)

(define (ensure-directory dir)
  "Create DIR and its missing parents."
  (unless (or (string-null? dir) (file-exists? dir))
    (ensure-directory (dirname dir))
    (mkdir dir)))

(define (checkpoint-name generation)
  "The file name of the checkpoint of GENERATION."
  (format #f "checkpoint-~6,'0d.scm" generation))

(define (checkpoint-files dir)
  "The checkpoint files in DIR, full paths, newest (highest generation) first."
  (if (not (file-exists? dir))
      '()
      (let ((dirp (opendir dir)))
        (let loop ((acc '()))
          (let ((entry (readdir dirp)))
            (if (eof-object? entry)
                (begin
                  (closedir dirp)
                  (map (lambda (f) (string-append dir "/" f)) (sort acc string>?)))
                (loop (if (and (string-prefix? "checkpoint-" entry) (string-suffix? ".scm" entry))
                          (cons entry acc)
                          acc))))))))

(define (stale-temporaries dir)
  "The temporary files in DIR that checkpoint writes killed before their rename left behind
(CHECKPOINT.tmp.PID.N, see %write-file-atomic), full paths. They are never read as checkpoints
(their names do not end in .scm); write-checkpoint deletes them so that they do not pile up."
  (filter-map (lambda (f)
                (and (string-prefix? "checkpoint-" f) (string-contains f ".scm.tmp.")
                     (string-append dir "/" f)))
              (or (scandir dir) '())))

(define (write-form form port)
  "Write FORM on its own line."
  (write form port)
  (newline port))

(define* (write-checkpoint dir #:key task-name task-settings settings generation fitness history
                           population (keep 3) (lineage #f))
  "Write the checkpoint of GENERATION into DIR atomically and delete all but the newest KEEP
checkpoints. POPULATION is a vector of controllers, FITNESS a vector of reals, LINEAGE the
run's lineage records (evomotion lineage), written as a (lineage (RECORD ...)) form."
  (ensure-directory dir)
  (let ((text (call-with-output-string
                (lambda (port)
                  (display ";;; evomotion checkpoint (docs/scheme.md, \"Checkpoint format\")\n" port)
                  (write-form `(evomotion-checkpoint ,checkpoint-version) port)
                  (write-form `(task ,task-name) port)
                  (write-form `(task-settings ,task-settings) port)
                  (write-form `(settings ,settings) port)
                  (write-form `(generation ,generation) port)
                  (write-form `(fitness ,fitness) port)
                  (display "(history" port)
                  (for-each (lambda (entry) (newline port) (display "  " port) (write entry port)) history)
                  (display ")\n" port)
                  (when lineage (write-form `(lineage ,lineage) port))
                  (for-each (lambda (c) (display (controller->string c) port)) (vector->list population))
                  (write-form `(end ,(vector-length population)) port)))))
    (%write-file-atomic (string-append dir "/" (checkpoint-name generation)) text)
    (for-each delete-file (drop (checkpoint-files dir) (min keep (length (checkpoint-files dir)))))
    (for-each (lambda (f) (false-if-exception (delete-file f))) (stale-temporaries dir))))

(define (skip-whitespace-and-comments port)
  "Advance PORT past whitespace and ; comments."
  (let ((c (peek-char port)))
    (cond ((eof-object? c) #t)
          ((char-whitespace? c) (read-char port) (skip-whitespace-and-comments port))
          ((char=? c #\;) (get-line port) (skip-whitespace-and-comments port))
          (else #t))))

(define (read-checkpoint file controller-reader)
  "Read checkpoint FILE: an alist of its header forms ((task . NAME) (settings . ALIST) ...)
with (population . VECTOR), the controllers read by (CONTROLLER-READER TEXT) from each
controller form's exact text. Raises an evomotion-error naming FILE if it is not a complete
checkpoint of a known version."
  (define (fail fmt . args)
    (throw 'evomotion-error "resume" "~A" (list (apply format #f (string-append file ": " fmt) args)) #f))
  (let* ((text (catch #t
                 (lambda () (call-with-input-file file get-string-all))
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
          (loop header (cons (controller-reader (substring text start (ftell port))) controllers)))
         ((eq? (car form) 'end)
          (let ((population (list->vector (reverse controllers))))
            (unless (equal? (assq-ref header 'evomotion-checkpoint) checkpoint-version)
              (fail "not a version ~a checkpoint" checkpoint-version))
            (unless (equal? (cadr form) (vector-length population))
              (fail "~a controllers but (end ~a)" (vector-length population) (cadr form)))
            (for-each (lambda (key) (unless (assq key header) (fail "no (~a ...) form" key)))
                      '(task task-settings settings generation fitness history))
            (unless (= (vector-length (assq-ref header 'fitness)) (vector-length population))
              (fail "the fitness vector and the population differ in size"))
            (cons (cons 'population population) header)))
         ((eq? (car form) 'history) (loop (cons (cons 'history (cdr form)) header) controllers))
         (else (loop (cons (cons (car form) (if (pair? (cdr form)) (cadr form) #f)) header) controllers)))))))

(define (checkpoint-ref checkpoint key)
  "The value of KEY in a checkpoint read by read-checkpoint."
  (assq-ref checkpoint key))
