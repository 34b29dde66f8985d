;;; The evomotion executable's modes: -c, scripts with arguments, --help, --version, exit
;;; statuses, and the REPL fed by a pipe.
(use-modules (srfi srfi-64) (ice-9 textual-ports) (evomotion) (harness))

(test-begin "executable")

(define (quote-arg s)
  "S quoted for the shell."
  (string-append "'" (string-join (string-split s #\') "'\\''") "'"))

(define (evomotion . args)
  "Run evomotion with ARGS; (STATUS . STDOUT)."
  (run-command (string-join (cons (quote-arg (evomotion-binary)) (map quote-arg args)) " ")))

(define (evomotion-stderr . args)
  "Run evomotion with ARGS; (STATUS . STDERR)."
  (run-command (string-append (string-join (cons (quote-arg (evomotion-binary)) (map quote-arg args)) " ")
                              " 2>&1 >/dev/null")))

(define (script text)
  "A temporary script file holding TEXT."
  (let ((file (temp-file "script.scm")))
    (call-with-output-file file (lambda (port) (display text port)))
    file))

(test-group "-c"
  (test-equal '(0 . "(+ 1 2)")
    (evomotion "-c" "(display (genome->string (string->genome \"(+ 1 2)\")))"))
  (let ((r (evomotion-stderr "-c" "(string->genome \"(+ 1 (foo 2))\")")))
    (test-equal "an error exits 1" 1 (car r))
    (test-assert "with the message on stderr"
      (string-contains (cdr r) "In procedure string->genome: genome:1:7: unknown operator foo")))
  (test-equal "-c without its argument" 2 (car (evomotion "-c"))))

(test-group "scripts"
  (let ((file (script "(write (command-line)) (display (genome-size (string->genome \"(abs 1)\")))")))
    (test-equal "(command-line) is the script and its arguments"
      (cons 0 (string-append (call-with-output-string (lambda (p) (write (list file "a" "b c") p))) "2"))
      (evomotion file "a" "b c")))
  (let ((r (evomotion-stderr (script "(display \"before\")\n(genome-size 'oops)\n(display \"after\")"))))
    (test-equal "a failing script exits 1" 1 (car r))
    (test-assert (string-contains (cdr r) "Wrong type argument in position 1 (expecting genome): oops")))
  (let ((r (evomotion (script "(display \"before\")\n(car '())\n(display \"after\")"))))
    (test-equal "stops at the error" '(1 . "before") r))
  (test-equal "(exit 3) gives status 3" 3 (car (evomotion (script "(exit 3)"))))
  (test-equal "a missing script fails" 1 (car (evomotion "/nonexistent/script.scm"))))

(test-group "--help and --version"
  (let ((r (evomotion "--help")))
    (test-equal 0 (car r))
    (test-assert (string-prefix? "Usage: evomotion" (cdr r)))
    (test-assert (string-contains (cdr r) "-c EXPR")))
  (let ((r (evomotion "--version")))
    (test-equal 0 (car r))
    (test-assert (string-prefix? "evomotion 0." (cdr r))))
  (test-equal "unknown option" 2 (car (evomotion "--frobnicate")))
  (test-equal "--config with a missing file is an error" 1 (car (evomotion "--config" "x.xml" "--out" "d")))
  (test-equal "--config without --out is a usage error" 2 (car (evomotion "--config" "x.xml"))))

(test-group "REPL on a pipe"
  (let ((r (run-command (string-append "echo '(display 42)' | " (quote-arg (evomotion-binary))))))
    (test-equal 0 (car r))
    (test-assert (string-contains (cdr r) "42")))
  (let ((r (run-command (string-append "echo '(display (genome->string (genome-simplify (string->genome \"(+ 2 3)\"))))' | "
                                       (quote-arg (evomotion-binary))))))
    (test-assert "(evomotion) is loaded" (string-contains (cdr r) "5"))))

(test-exit "executable")
