;;; (harness): what the SRFI-64 tests in tests/scheme share.
;;;
;;; Each test file ends with (test-exit "NAME"), which closes the group and exits with status 1
;;; when any test failed (or passed unexpectedly), so ctest sees real failures.
(define-module (harness)
  #:use-module (srfi srfi-64)
  #:use-module (ice-9 popen)
  #:use-module (ice-9 textual-ports)
  #:export (test-exit
            condition-of
            condition-key
            test-raises
            data-file
            temp-file
            evomotion-binary
            run-command))

(define (test-exit name)
  "End test group NAME and exit: 0 if every test passed, 1 otherwise."
  (let* ((runner (test-runner-current))
         (bad (+ (test-runner-fail-count runner) (test-runner-xpass-count runner))))
    (test-end name)
    (format #t "~a: ~a passed, ~a failed~%" name (test-runner-pass-count runner) bad)
    (exit (if (zero? bad) 0 1))))

(define (condition-of thunk)
  "Call THUNK; return (KEY . ARGS) of what it throws, or #f if it returns normally."
  (catch #t (lambda () (thunk) #f) (lambda args args)))

(define (condition-key thunk)
  "Call THUNK; return the key of what it throws (a symbol such as evomotion-usage-error), or
'no-error if it returns normally. A non-throw exception (raise-exception of a record) is
reported under the key Guile's catch gives it (%exception)."
  (let ((c (condition-of thunk)))
    (if c (car c) 'no-error)))

;; (test-raises NAME KEY EXPR): a test that passes only if EXPR throws with the condition key
;; KEY. Guile 3.0.8's SRFI-64 test-error ignores its expected type (any exception passes), so
;; the suites check the key with this instead; a failure shows the key actually thrown (or
;; no-error) as the actual value.
(define-syntax-rule (test-raises name key expr)
  (test-equal name key (condition-key (lambda () expr))))

(define (data-file name)
  "The path of NAME in tests/data ($EVO_TEST_DATA)."
  (string-append (or (getenv "EVO_TEST_DATA") "tests/data") "/" name))

(define temp-counter 0)
(define (temp-file name)
  "A fresh path for NAME in a per-process temporary directory."
  (let ((dir (string-append (or (getenv "TMPDIR") "/tmp") "/evomotion-scheme-test-"
                            (number->string (getpid)))))
    (unless (file-exists? dir) (mkdir dir))
    (set! temp-counter (+ temp-counter 1))
    (string-append dir "/" (number->string temp-counter) "-" name)))

(define (evomotion-binary)
  "The evomotion executable under test ($EVOMOTION_BIN)."
  (or (getenv "EVOMOTION_BIN") "build/bin/evomotion"))

(define (run-command command)
  "Run the shell COMMAND; return (EXIT-STATUS . OUTPUT) with OUTPUT its stdout."
  (let* ((port (open-input-pipe command))
         (output (get-string-all port))
         (status (close-pipe port)))
    (cons (status:exit-val status) output)))
