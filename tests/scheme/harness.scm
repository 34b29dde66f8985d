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
