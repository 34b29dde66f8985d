;;; (evomotion main): the evomotion executable's modes. scheme/main.cpp boots Guile and calls
;;; (main (command-line)); the exit status is main's result.
;;;
;;;   evomotion                    a REPL with (evomotion) loaded (readline on a terminal)
;;;   evomotion FILE.scm ARGS...   run a script; (command-line) is (FILE ARGS...)
;;;   evomotion -c EXPR            evaluate EXPR and exit
;;;   evomotion --config FILE.xml --out DIR [--resume]   the thesis experiment (4.0.9)
;;;   evomotion --report DIR       write DIR/report.html for the finished run in DIR
;;;   evomotion --help | --version
;;; An uncaught error in a script or -c prints its message on stderr and exits with status 1.
(define-module (evomotion main)
  #:use-module (evomotion config)
  #:use-module (ice-9 eval-string)
  #:export (main))

(define usage
  "Usage: evomotion [OPTION | FILE.scm [ARG...]]
Evolve motion controllers by genetic programming, scripted from Guile.

  (no arguments)       start a Guile REPL with the (evomotion) module loaded
  FILE.scm [ARG...]    run a Scheme script; (command-line) gives (FILE.scm ARG...)
  -c EXPR              evaluate the Scheme expression(s) EXPR and exit
  --config FILE.xml --out DIR [--resume]
                       run the thesis's experiment from an appendix D config into DIR
  --report DIR         write DIR/report.html, the run report, for the finished run
                       whose #:out directory is DIR (stats.tsv, best.gp, run.scm)
  -h, --help           show this help and exit
  -v, --version        show the version and exit

An uncaught error in a script or in -c EXPR is printed on stderr and gives exit status 1.
Documentation: docs/scheme.md.
")

(define (user-module)
  "The (guile-user) module with (evomotion) in scope: where scripts, -c and the REPL run."
  (let ((user (resolve-module '(guile-user))))
    (module-use! user (resolve-interface '(evomotion)))
    user))

(define (quit-status args)
  "The exit status a (quit ARGS...) or (exit ARGS...) asks for."
  (cond ((null? args) 0)
        ((integer? (car args)) (car args))
        ((eq? (car args) #f) 1)
        (else 0)))

(define (run-reporting-errors thunk)
  "Run THUNK; 0 if it returns, the requested status if it exits, and 1 after printing the
message on stderr if it raises."
  (catch #t
    (lambda () (thunk) 0)
    (lambda (key . args)
      (if (eq? key 'quit)
          (quit-status args)
          (let ((port (current-error-port)))
            (force-output (current-output-port))
            (display "evomotion: " port)
            (print-exception port #f key args)
            1)))))

(define (run-repl)
  "Start the REPL in (guile-user), with readline when stdin is a terminal."
  (let ((user (user-module)))
    (when (isatty? (current-input-port))
      (catch #t
        (lambda ()
          ((module-ref (resolve-interface '(ice-9 readline)) 'activate-readline)))
        (lambda (key . args)
          (format (current-error-port) "evomotion: no readline (~a); plain input~%" key))))
    (set-current-module user)
    (let ((status ((module-ref (resolve-interface '(ice-9 top-repl)) 'top-repl))))
      (if (integer? status) status 0))))

(define (run-script file args)
  "Load the script FILE in (guile-user) with (command-line) = (FILE ARGS...)."
  (set-program-arguments (cons file args))
  (run-reporting-errors
   (lambda ()
     (save-module-excursion
      (lambda ()
        (set-current-module (user-module))
        (primitive-load file))))))

(define (run-expression expr)
  "Evaluate the expressions in the string EXPR in (guile-user)."
  (run-reporting-errors (lambda () (eval-string expr #:module (user-module)))))

(define (fail-usage fmt . args)
  "Print a command-line error and the hint to --help; status 2."
  (apply format (current-error-port) (string-append "evomotion: " fmt "~%") args)
  (format (current-error-port) "Try 'evomotion --help'.~%")
  2)

(define (main command-line)
  "Run the mode COMMAND-LINE (the program name, then the arguments) asks for; return the exit
status."
  (let ((args (if (pair? command-line) (cdr command-line) '())))
    (cond
     ((null? args) (run-repl))
     ((member (car args) '("-h" "--help")) (display usage) 0)
     ((member (car args) '("-v" "--version"))
      (format #t "evomotion ~a (Guile ~a)~%" %evomotion-version (version))
      0)
     ((string=? (car args) "-c")
      (if (= (length args) 2)
          (run-expression (cadr args))
          (fail-usage "-c takes exactly one expression argument")))
     ;; The thesis's command-line experiment (4.0.9): (evomotion experiment).
     ((string=? (car args) "--config")
      (let ((resume? (and (member "--resume" args) #t))
            (args (delete "--resume" args)))
        (if (and (= (length args) 4) (string=? (caddr args) "--out"))
            (run-reporting-errors
             (lambda ()
               ((module-ref (resolve-interface '(evomotion experiment)) 'run-config-experiment)
                (cadr args) (cadddr args) #:resume? resume?)))
            (fail-usage "usage: --config FILE.xml --out DIR [--resume]"))))
     ((string=? (car args) "--report")
      (if (= (length args) 2)
          (run-reporting-errors
           (lambda ()
             (format #t "wrote ~a~%"
                     ((module-ref (resolve-interface '(evomotion report)) 'report-run) (cadr args)))))
          (fail-usage "usage: --report DIR")))
     ((and (> (string-length (car args)) 1) (char=? (string-ref (car args) 0) #\-))
      (fail-usage "unknown option ~a" (car args)))
     (else (run-script (car args) (cdr args))))))
