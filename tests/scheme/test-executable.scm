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

(define (evomotion-without-display . args)
  "Run evomotion with ARGS and no X display; (STATUS . STDOUT and STDERR)."
  (run-command (string-append "env -u DISPLAY -u WAYLAND_DISPLAY "
                              (string-join (cons (quote-arg (evomotion-binary)) (map quote-arg args)) " ") " 2>&1")))

(define (script text)
  "A temporary script file holding TEXT."
  (let ((file (temp-file "script.scm")))
    (call-with-output-file file (lambda (port) (display text port)))
    file))

(test-group "the modules run compiled where the build compiled them (EVO_COMPILE_SCHEME)"
  ;; A compiled procedure's code carries its own name in the .go's debug info; an interpreted
  ;; one's code is the evaluator's (no name). EVO_COMPILED_MODULES says which the build made.
  (let ((r (evomotion "-c" (string-append
                            "(use-modules (system vm program) (system vm debug))"
                            "(let ((info (find-program-debug-info (program-code (@@ (evomotion statistics) generation-entry)))))"
                            "  (write (and info (program-debug-info-name info))))"))))
    (test-equal (if (equal? (getenv "EVO_COMPILED_MODULES") "1") '(0 . "generation-entry") '(0 . "#f")) r))
  (test-assert "and with nothing on stderr"
    (string-null? (cdr (evomotion-stderr "-c" "(display 1)")))))

(test-group "-c"
  (test-equal '(0 . "(+ 1 2)")
    (evomotion "-c" "(display (genome->string (string->genome \"(+ 1 2)\")))"))
  (let ((r (evomotion-stderr "-c" "(string->genome \"(+ 1 (foo 2))\")")))
    (test-equal "an error exits 1" 1 (car r))
    (test-assert "with the message on stderr"
      (string-contains (cdr r) "In procedure string->genome: genome:1:7: unknown operator foo")))
  (test-equal "-c without its argument" 2 (car (evomotion "-c"))))

(test-group "a script missing a \")\" is pointed at the likely place"
  ;; Guile says only where the input ended; the hint names the form whose ")" is missing.
  (let* ((file (script (string-append "(define (f x)\n  (let ((y \"(\") (z #\\())\n    (+ x 1)\n"
                                      "#| (a block comment ( |#\n(display (f 2))\n(newline)\n")))
         (r (evomotion-stderr file)))
    (test-equal "an error exits 1" 1 (car r))
    (test-assert "Guile's own message" (string-contains (cdr r) "unexpected end of input"))
    (test-assert "the let on line 2, column 3, still open where line 5 starts at column 1"
      (string-contains (cdr r) (string-append file ":2:3: likely unclosed \"(\": the form opened here is still open at line 5, column 1"))))
  (let* ((file (script "(display 1)\n(define (g)\n  (+ 1 2)"))
         (r (evomotion-stderr file)))
    (test-assert "without such a line: the form open at the end"
      (string-contains (cdr r) (string-append file ":2:1: the \"(\" opened here is still open at the end of the file"))))
  (let ((r (evomotion-stderr "-c" "(define (f x)\n  (+ x 1)\n(display (f 1))")))
    (test-assert "and in -c's expression"
      (string-contains (cdr r) "-c:1:1: likely unclosed \"(\": the form opened here is still open at line 3, column 1"))))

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

(test-group "--help: examples, the tutorial and the reference"
  (let ((help (cdr (evomotion "--help"))))
    (test-assert "examples" (string-contains help "Examples:"))
    (test-assert "the tutorial, a file that exists"
      (let* ((at (string-contains help "Tutorial: "))
             (file (substring help (+ at 10) (string-index help #\newline at))))
        (file-exists? file)))
    (for-each (lambda (option) (test-assert option (string-contains help option)))
              '("--view FILE.gp" "--plot DIR" "--pop N" "--generations N" "--threads N" "--seed N"))))

(test-group "the REPL on a terminal greets with one line naming the tutorial"
  ;; script(1) gives evomotion a pseudo-terminal; ,q and y (the REPL asks first) end it.
  (when (zero? (system "command -v script > /dev/null"))
    (let ((r (run-command (string-append "printf ',q\\ny\\n' | script -qec " (quote-arg (quote-arg (evomotion-binary)))
                                         " /dev/null"))))
      (test-equal "exits 0" 0 (car r))
      (test-assert "(evomotion) is loaded" (string-contains (cdr r) "(evomotion) is loaded"))
      (test-assert "and where the tutorial is" (string-contains (cdr r) "tutorial.md"))
      (test-assert "in place of Guile's banner" (not (string-contains (cdr r) "GNU Guile")))
      (test-assert "then Guile's help line"
        (let ((greeting (string-contains (cdr r) "(evomotion) is loaded")) (help (string-contains (cdr r) ",help")))
          (and greeting help (< greeting help)))))))

(test-group "piped input runs like a script"
  (let ((r (run-command (string-append "echo '(display 1) (car 1) (display 2)' | " (quote-arg (evomotion-binary))
                                       " 2>/dev/null"))))
    (test-equal "an error exits 1 and stops the input" '(1 . "1") r))
  (let ((r (run-command (string-append "echo '(display 42)' | " (quote-arg (evomotion-binary)) " 2>&1"))))
    (test-equal "no banner and no prompt" '(0 . "42") r)))

(test-group "Ctrl-C in a script ends the program after the checkpoint, status 130"
  (let* ((dir (temp-file "interrupted"))
         (file (script (string-append "
(define r (evolve (task-with walk-task #:max-steps 100) #:pop 8 #:generations 5 #:seed 2 #:threads 1
                  #:checkpoint " (object->string dir) "
                  #:on-generation (lambda (entry)
                                    (when (= (assq-ref entry 'generation) 1) (kill (getpid) SIGINT)))))
(display \"after evolve\")")))
         (r (evomotion file)))
    (test-equal "status 130" 130 (car r))
    (test-assert "the script does not go on" (not (string-contains (cdr r) "after evolve")))
    (test-assert "it says where the checkpoints are and how to resume"
      (and (string-contains (cdr r) "interrupted: stopped after generation 1")
           (string-contains (cdr r) "(resume ")))
    (test-equal "the checkpoint of generation 1 is kept" "checkpoint-000001.scm"
      (basename (car (checkpoint-files dir))))))

(test-group "--config options"
  (let ((config (string-append (or (getenv "EVO_TEST_DATA") "tests/data") "/../../examples/thesis-config.xml")))
    (test-equal "a bad --pop" 2 (car (evomotion "--config" config "--out" "d" "--pop" "zero")))
    (test-equal "an unknown option" 2 (car (evomotion "--config" config "--out" "d" "--popsize" "3")))
    (test-equal "--resume with --seed" 2 (car (evomotion "--config" config "--out" "d" "--resume" "--seed" "3")))
    (let* ((out (temp-file "config-run"))
           (r (evomotion "--config" config "--out" out "--pop" "6" "--generations" "2" "--threads" "1" "--seed" "5")))
      (test-equal "a small run" 0 (car r))
      (test-assert "with the population and generations given" (string-contains (cdr r) "population 6, 2 generations"))
      (test-assert "the seed given" (string-contains (call-with-input-file (string-append out "/best.gp") get-string-all)
                                                     "(seed 5)"))
      (test-equal "two generations in stats.tsv" 3
        (length (string-split (string-trim-right (call-with-input-file (string-append out "/stats.tsv") get-string-all))
                              #\newline)))
      (test-assert "and the fitness plot" (file-exists? (string-append out "/fitness.svg")))
      (let* ((svg (temp-file "both.svg"))
             (p (evomotion "--plot" out out "--out" svg)))
        (test-equal "--plot of two runs" 0 (car p))
        (test-assert "writes the SVG" (string-prefix? "<?xml" (call-with-input-file svg get-string-all))))
      (test-equal "--plot of a directory without stats.tsv" 1 (car (evomotion "--plot" (temp-file "empty")))))
    (let* ((out (temp-file "config-xml-backups"))
           (r (evomotion "--config" config "--out" out "--pop" "6" "--generations" "5" "--threads" "1" "--xml-backups"))
           (backup (lambda (g) (format #f "~a/checkpoints/population-~6,'0d.xml" out g))))
      (test-equal "--xml-backups: a run" 0 (car r))
      (test-equal "the newest 3 generations' backups are kept beside the checkpoints" '(#f #f #t #t #t)
        (map (lambda (g) (file-exists? (backup g))) '(0 1 2 3 4)))
      (let ((text (call-with-input-file (backup 4) get-string-all)))
        (test-equal "each holds the whole generation, one CONTROLLER per individual" 6
          (length (filter (lambda (line) (string-contains line "<CONTROLLER>")) (string-split text #\newline))))
        (test-assert "in appendix B's form" (string-contains text "<CONTROLLER-FILE>"))))
    (let* ((out (temp-file "config-view-no-display"))
           (r (evomotion-without-display "--config" config "--out" out "--pop" "4" "--generations" "1" "--threads" "1"
                                         "--view")))
      (test-equal "--view without a display: the run completes" 0 (car r))
      (test-assert "and says it has no viewer" (string-contains (cdr r) "no viewer")))))

(test-exit "executable")
