;;; (evomotion main): the evomotion executable's modes. scheme/main.cpp boots Guile and calls
;;; (main (command-line)); the exit status is main's result.
;;;
;;;   evomotion                    a REPL with (evomotion) loaded (readline on a terminal);
;;;                                fed by a pipe, it evaluates the input like a script
;;;   evomotion FILE.scm ARGS...   run a script; (command-line) is (FILE ARGS...)
;;;   evomotion -c EXPR            evaluate EXPR and exit
;;;   evomotion --view FILE.gp [--task NAME]   watch a saved controller until the window closes
;;;   evomotion --plot DIR... [--out FILE.svg]  plot finished runs from their stats.tsv
;;;   evomotion --config FILE.xml --out DIR [--resume | --overwrite] [--pop N] [--generations N]
;;;             [--threads N] [--seed N] [--view] [--xml-backups]     the thesis experiment (4.0.9)
;;;   evomotion --report DIR       write DIR/report.html for the finished run in DIR
;;;   evomotion --resume DIR [--out OUT] [--generations N] [--threads N] [--load FILE.scm]...
;;;                                continue the run checkpointed in DIR (or DIR/checkpoints)
;;;   evomotion --compare DIR... [--every N]   a table of finished runs over seeds
;;;   evomotion --help | --version
;;; An uncaught error in a script, -c or piped input prints its message on stderr and exits
;;; with status 1; Ctrl-C during evolve ends the program after the checkpoint with status 130.
(define-module (evomotion main)
  #:use-module (evomotion config)
  #:use-module (ice-9 eval-string)
  #:use-module (srfi srfi-1)
  #:export (main))

(define (doc-path file)
  "FILE (e.g. \"tutorial.md\") in the documentation directory of this evomotion."
  (string-append %evomotion-doc-dir "/" file))

(define (usage)
  "The --help text."
  (string-append "Usage: evomotion [OPTION | FILE.scm [ARG...]]
Evolve motion controllers by genetic programming, scripted from Guile.

  (no arguments)       start a Guile REPL with the (evomotion) module loaded;
                       with input from a pipe, evaluate it like a script
  FILE.scm [ARG...]    run a Scheme script; (command-line) gives (FILE.scm ARG...)
  -c EXPR              evaluate the Scheme expression(s) EXPR and exit
  --view FILE.gp [--task NAME]
                       replay a saved controller in a window until it is closed; the
                       task is NAME, else the file's (task NAME), else walk-task
  --plot DIR... [--out FILE.svg]
                       plot the best fitness of finished runs (their DIR/stats.tsv)
                       into FILE.svg (default: DIR/fitness.svg for one run, runs.svg)
  --config FILE.xml --out DIR [--resume | --overwrite] [--pop N] [--generations N]
                       [--threads N] [--seed N] [--view] [--xml-backups]
                       run the thesis's experiment from an appendix D config into DIR;
                       --resume continues the run checkpointed there (same config),
                       --overwrite replaces it; the options override the config's
                       population and generations, the simulation threads (0: one per
                       core) and the seed (1); --view shows each generation's best in
                       the live window; --xml-backups writes each generation's
                       population as appendix B XML beside its checkpoint
  --report DIR         write DIR/report.html, the run report, for the finished run
                       whose #:out directory is DIR (stats.tsv, best.gp, run.scm)
  --resume DIR [--out OUT] [--generations N] [--threads N] [--load FILE.scm]...
                       continue any run from its newest usable checkpoint, exactly as
                       if it had not stopped: DIR is the checkpoint directory or a run
                       directory holding checkpoints/ (the examples' layout, whose
                       results are then written to DIR unless --out says where);
                       --generations extends the run to N generations, --threads sets
                       the simulation threads (0: one per core); --load loads a script
                       first that registers the run's task (register-task!) when it is
                       not a built-in one
  --compare DIR... [--every N]
                       print a table of finished runs (their #:out directories): each
                       run's seed and best, then median, quartiles, min, max, mean and
                       sd over the runs, and the best's median every N generations
  -h, --help           show this help and exit
  -v, --version        show the version and exit

An uncaught error in a script, -c EXPR or piped input is printed on stderr and gives exit
status 1; Ctrl-C during an evolve ends the program after its checkpoint with status 130.

Examples:
  evomotion -c '(display (run-steps (simulate (random-controller walk-task) walk-task)))'
  evomotion " %evomotion-examples-dir "/walk.scm
  evomotion --view run/best.gp
  evomotion --plot run-a run-b --out runs.svg
  evomotion --resume out/walk --generations 30
  evomotion --compare out/seed-1 out/seed-2 out/seed-3
  evomotion --config " %evomotion-examples-dir "/thesis-config.xml --out run --pop 60 --generations 10

Tutorial: " (doc-path "tutorial.md") "
Reference: " (doc-path "scheme.md") " (also: man evomotion; in the REPL ,describe PROC)
"))

(define (user-module)
  "The (guile-user) module with (evomotion) in scope: where scripts, -c and the REPL run."
  (let ((user (resolve-module '(guile-user))))
    (module-use! user (resolve-interface '(evomotion)))
    user))

(define (quit-status args)
  "The exit status a (quit ARGS...) or (exit ARGS...) asks for: #t or nothing 0, #f 1, an
integer N the status the shell sees for exit(N), N modulo 256 (so (exit -1) is 255)."
  (cond ((null? args) 0)
        ((exact-integer? (car args)) (modulo (car args) 256))
        ((eq? (car args) #f) 1)
        (else 0)))

(define* (run-reporting-errors thunk #:optional (text #f))
  "Run THUNK; 0 if it returns, the requested status if it exits, and 1 after printing the
message on stderr if it raises. TEXT, if given, is the source THUNK reads (-c's expression):
an unclosed \"(\" in it is then pointed at as in a script file."
  (catch #t
    (lambda () (thunk) 0)
    (lambda (key . args)
      (if (eq? key 'quit)
          (quit-status args)
          (let ((port (current-error-port)))
            (force-output (current-output-port))
            (display "evomotion: " port)
            (print-exception port #f key args)
            (let ((hint (and (eq? key 'read-error) (unclosed-hint args text))))
              (when hint (format port "evomotion: ~a~%" hint)))
            (force-output port)
            1)))))

(define* (unclosed-hint args #:optional (text #f))
  "For the arguments of Guile's read-error \"FILE:L:C: unexpected end of input while searching
for: )\", a line pointing at the likely unclosed \"(\" of the Scheme file FILE (or, given
TEXT, of TEXT, named -c), else #f."
  (let* ((message (and (pair? args) (pair? (cdr args)) (string? (cadr args)) (cadr args)))
         (at (and message (string-contains message ": unexpected end of input")))
         (where (and at (substring message 0 at)))
         ;; FILE:LINE:COLUMN: the file is everything before the last two colons.
         (colon (and where (string-rindex where #\:)))
         (colon2 (and colon (string-rindex where #\: 0 colon)))
         (file (if text "-c" (and colon2 (substring where 0 colon2)))))
    (and where file (or text (false-if-exception (eq? 'regular (stat:type (stat file)))))
         (let ((found (false-if-exception
                       (if text (call-with-input-string text unclosed-paren) (call-with-input-file file unclosed-paren)))))
           (and found
                (let ((open (car found)) (line (cdr found)))
                  (if line
                      (format #f "~a:~a:~a: likely unclosed \"(\": the form opened here is still open at line ~a, column ~a, where a form starts indented no further than this one; expected \")\" before it"
                              file (car open) (cdr open) (car line) (cdr line))
                      (format #f "~a:~a:~a: the \"(\" opened here is still open at the end of the ~a"
                              file (car open) (cdr open) (if text "expression" "file")))))))))

(define (unclosed-paren port)
  "Scan the Scheme text on PORT (strings, characters and comments skipped) for the likely
place of a missing \")\": (OPEN . LINE), OPEN the (LINE . COLUMN) of the innermost list still
open where a line first begins with \"(\" at a column no further right than that list's own
\"(\" (LINE that place), or of the innermost list open at the end (LINE #f); #f when every
list is closed. Lines and columns count from 1, as Guile's messages do."
  (let loop ((line 1) (column 1) (open '()) (token-line 0) (suspect #f))
    (let ((c (read-char port)))
      (define (next) (if (eqv? c #\newline) (loop (+ line 1) 1 open token-line suspect)
                         (loop line (+ column 1) open token-line suspect)))
      (define (skip-until-newline)
        (let ((d (read-char port)))
          (if (or (eof-object? d) (eqv? d #\newline)) (loop (+ line 1) 1 open token-line suspect) (skip-until-newline))))
      (define (skip-string l col)       ; after the opening quote
        (let ((d (read-char port)))
          (cond ((eof-object? d) (and (pair? open) (cons (car open) #f)))
                ((eqv? d #\\) (read-char port) (skip-string l (+ col 2)))
                ((eqv? d #\") (loop l (+ col 1) open l suspect))
                ((eqv? d #\newline) (skip-string (+ l 1) 1))
                (else (skip-string l (+ col 1))))))
      (define (skip-block l col depth)  ; inside #| ... |#, which nest
        (let ((d (read-char port)))
          (cond ((eof-object? d) (and (pair? open) (cons (car open) #f)))
                ((and (eqv? d #\|) (eqv? (peek-char port) #\#))
                 (read-char port)
                 (if (= depth 1) (loop l (+ col 2) open token-line suspect) (skip-block l (+ col 2) (- depth 1))))
                ((and (eqv? d #\#) (eqv? (peek-char port) #\|)) (read-char port) (skip-block l (+ col 2) (+ depth 1)))
                ((eqv? d #\newline) (skip-block (+ l 1) 1 depth))
                (else (skip-block l (+ col 1) depth)))))
      (cond ((eof-object? c)
             (cond ((null? open) #f)
                   (suspect suspect)
                   (else (cons (car open) #f))))
            ((memv c '(#\( #\[))
             (let ((suspect (or suspect
                                (and (not (= line token-line))
                                     (let ((l (find (lambda (o) (>= (cdr o) column)) open)))
                                       (and l (cons l (cons line column))))))))
               (loop line (+ column 1) (cons (cons line column) open) line suspect)))
            ((memv c '(#\) #\]))
             (loop line (+ column 1) (if (pair? open) (cdr open) open) line suspect))
            ((eqv? c #\;) (skip-until-newline))
            ((eqv? c #\") (skip-string line (+ column 1)))
            ((and (eqv? c #\#) (eqv? (peek-char port) #\|)) (read-char port) (skip-block line (+ column 2) 1))
            ((and (eqv? c #\#) (eqv? (peek-char port) #\\))
             ;; A character: #\ and the next character, then the letters of a name (#\space).
             (read-char port)
             (read-char port)
             (let name ((col (+ column 3)))
               (let ((d (peek-char port)))
                 (if (and (char? d) (or (char-alphabetic? d) (char-numeric? d)))
                     (begin (read-char port) (name (+ col 1)))
                     (loop line col open line suspect)))))
            ((char-whitespace? c) (next))
            (else (loop line (+ column 1) open line suspect))))))

(define (greeting)
  "The REPL's one-line greeting."
  (format #f "evomotion ~a: (evomotion) is loaded. Tutorial: ~a; ,evomotion lists the entry points, ,describe PROC shows one; ,q to quit."
          %evomotion-version (doc-path "tutorial.md")))

(define (keyword-completions)
  "The keywords a user types at the REPL, as strings \"#:NAME\", sorted: those of every
procedure (evomotion) exports, the task settings (every one a keyword of make-task and
task-with) and the breeding options (every one a keyword of evolve)."
  (let* ((interface (resolve-interface '(evomotion)))
         (procs (filter procedure?
                        (module-map (lambda (name variable)
                                      (and (variable-bound? variable) (variable-ref variable)))
                                    interface)))
         (keys (append (append-map (lambda (p) (or (false-if-exception (procedure-keywords* p)) '())) procs)
                       (map symbol->keyword ((evomotion-ref '(evomotion) 'task-setting-names)))
                       (map symbol->keyword ((evomotion-ref '(evomotion) 'breed-option-names))))))
    (sort (delete-duplicates (map (lambda (k) (string-append "#:" (symbol->string (keyword->symbol k)))) keys))
          string<?)))

(define (procedure-keywords* p)
  "The keywords of procedure P (evomotion's procedure-keywords)."
  ((evomotion-ref '(evomotion) 'procedure-keywords) p))

(define (completion-function fallback)
  "A readline completion function (TEXT CONTINUE?): a TEXT starting with #: completes from
keyword-completions (computed at the first such completion), anything else as FALLBACK
(Guile's apropos completion of bound names) does."
  (let ((keywords #f) (pending '()) (ours? #f))
    (lambda (text continue?)
      (unless continue?
        (set! ours? (string-prefix? "#:" text))
        (when ours?
          (unless keywords (set! keywords (keyword-completions)))
          (set! pending (filter (lambda (k) (string-prefix? text k)) keywords))))
      (if ours?
          (and (pair? pending) (let ((k (car pending))) (set! pending (cdr pending)) k))
          (fallback text continue?)))))

(define (run-repl)
  "Start the REPL in (guile-user), with readline, when stdin is a terminal; otherwise evaluate
the input like a script (no banner, no prompts; an error stops it with status 1)."
  (if (not (isatty? (current-input-port)))
      (run-piped-input)
      (let ((user (user-module)))
        (catch #t
          (lambda ()
            ((module-ref (resolve-interface '(ice-9 readline)) 'activate-readline)))
          (lambda (key . args)
            (format (current-error-port) "evomotion: no readline (~a); plain input~%" key)))
        (set-current-module user)
        ;; evomotion errors printed without an error level, ,q asking, ,evomotion, procedures
        ;; printed with their arguments (docs/scheme.md, "The REPL").
        ((module-ref (resolve-interface '(evomotion repl)) 'install-evomotion-repl!))
        ;; One line saying what is loaded and where the tutorial is, in place of Guile's
        ;; banner: (system repl repl) has repl-welcome inlined, but the banner text it shows
        ;; is the variable *version* of (system repl common), read when the REPL starts
        ;; (Guile's own "Enter `,help' for help." follows it). Ctrl-C interrupts the expression
        ;; being evaluated; ,q or Ctrl-D quits.
        (module-set! (resolve-module '(system repl common)) '*version* (greeting))
        ;; Tab completes keywords too (#:ge -> #:generations), names as Guile does.
        (let* ((readline (false-if-exception (resolve-interface '(ice-9 readline))))
               (top-repl (module-ref (resolve-interface '(ice-9 top-repl)) 'top-repl))
               (status (if readline
                           ((module-ref readline 'with-readline-completion-function)
                            (completion-function (module-ref readline 'apropos-completion-function))
                            top-repl)
                           (top-repl))))
          (if (integer? status) status 0)))))

(define (run-piped-input)
  "Read and evaluate the forms on the current input port in (guile-user), in order, as a
script would: the first error is printed on stderr and gives status 1."
  (run-reporting-errors
   (lambda ()
     (save-module-excursion
      (lambda ()
        (set-current-module (user-module))
        (let loop ()
          (let ((form (read (current-input-port))))
            (unless (eof-object? form)
              (primitive-eval form)
              (loop)))))))))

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
  (run-reporting-errors (lambda () (eval-string expr #:module (user-module))) expr))

(define (fail-usage fmt . args)
  "Print a command-line error and the hint to --help; status 2."
  (apply format (current-error-port) (string-append "evomotion: " fmt "~%") args)
  (format (current-error-port) "Try 'evomotion --help'.~%")
  2)

(define (parse-options args flags valued)
  "Split the command-line ARGS into (POSITIONAL . OPTIONS): OPTIONS an alist from each option
given (a string) to #t for FLAGS or to its value for VALUED (both lists of option strings).
Returns a string, the error message, for an unknown option, a repeated one or a missing value."
  (let loop ((args args) (positional '()) (options '()))
    (cond ((null? args) (cons (reverse positional) (reverse options)))
          ((assoc (car args) options) (format #f "~a is given twice" (car args)))
          ((member (car args) flags) (loop (cdr args) positional (acons (car args) #t options)))
          ((member (car args) valued)
           (if (or (null? (cdr args)) (string-prefix? "--" (cadr args)))
               (format #f "~a needs a value" (car args))
               (loop (cddr args) positional (acons (car args) (cadr args) options))))
          ((and (string-prefix? "-" (car args)) (> (string-length (car args)) 1))
           (format #f "unknown option ~a" (car args)))
          (else (loop (cdr args) (cons (car args) positional) options)))))

(define (count-option options name minimum)
  "The value of option NAME in OPTIONS as an integer of at least MINIMUM, #f when absent, or a
string (the error message) when it is not such an integer."
  (let ((text (assoc-ref options name)))
    (and text
         (let ((n (string->number text)))
           (if (and n (exact-integer? n) (>= n minimum))
               n
               (format #f "~a must be an integer of at least ~a, not ~s" name minimum text))))))

(define (evomotion-ref module name)
  "The value of NAME in the public interface of MODULE (looked up when a mode needs it)."
  (module-ref (resolve-interface module) name))

(define (run-config args)
  "--config FILE.xml --out DIR [--resume | --overwrite] [--pop N] [--generations N] [--threads N] [--seed N]
[--view] [--xml-backups]."
  (let* ((parsed (parse-options args '("--resume" "--overwrite" "--view" "--xml-backups")
                                '("--config" "--out" "--pop" "--generations" "--threads" "--seed")))
         (usage-line "usage: --config FILE.xml --out DIR [--resume | --overwrite] [--pop N] [--generations N] [--threads N] [--seed N] [--view] [--xml-backups]"))
    (if (string? parsed)
        (fail-usage "~a; ~a" parsed usage-line)
        (let* ((options (cdr parsed))
               (counts (map (lambda (spec) (cons (car spec) (count-option options (car spec) (cdr spec))))
                            '(("--pop" . 1) ("--generations" . 1) ("--threads" . 0) ("--seed" . 0))))
               (bad (find (lambda (c) (string? (cdr c))) counts)))
          (cond ((pair? (car parsed)) (fail-usage "unexpected argument ~a; ~a" (caar parsed) usage-line))
                ((not (and (assoc "--config" options) (assoc "--out" options))) (fail-usage usage-line))
                (bad (fail-usage "~a" (cdr bad)))
                ((and (assoc "--resume" options)
                      (any (lambda (o) (assoc o options)) '("--pop" "--seed")))
                 (fail-usage "--resume continues the checkpointed run: --pop and --seed cannot change it"))
                ((and (assoc "--resume" options) (assoc "--overwrite" options))
                 (fail-usage "--resume continues the run in DIR and --overwrite replaces it: give one"))
                (else
                 (run-reporting-errors
                  (lambda ()
                    ((evomotion-ref '(evomotion experiment) 'run-config-experiment)
                     (assoc-ref options "--config") (assoc-ref options "--out")
                     #:resume? (and (assoc "--resume" options) #t)
                     #:overwrite? (and (assoc "--overwrite" options) #t)
                     #:threads (or (assoc-ref counts "--threads") 0)
                     #:pop (assoc-ref counts "--pop") #:generations (assoc-ref counts "--generations")
                     #:seed (assoc-ref counts "--seed")
                     #:view (and (assoc "--view" options) #t)
                     #:xml-backups (and (assoc "--xml-backups" options) #t))))))))))

(define (run-view args)
  "--view FILE.gp [--task NAME]: replay the controller in the live window until it is closed."
  (let ((parsed (parse-options args '() '("--task"))))
    (cond ((string? parsed) (fail-usage "~a; usage: --view FILE.gp [--task NAME]" parsed))
          ((not (= (length (car parsed)) 1)) (fail-usage "usage: --view FILE.gp [--task NAME]"))
          (else
           (run-reporting-errors
            (lambda ()
              (let* ((file (caar parsed))
                     (controller ((evomotion-ref '(evomotion) 'read-controller) file))
                     (meta ((evomotion-ref '(evomotion) 'controller-meta) controller))
                     (name (cond ((assoc-ref (cdr parsed) "--task") => string->symbol)
                                 ((assq-ref meta 'task) => (lambda (t) (if (string? t) (string->symbol t) t)))
                                 (else 'walk-task)))
                     (registered (or ((evomotion-ref '(evomotion) 'find-task) name)
                                     ((evomotion-ref '(evomotion) 'raise-usage-error) "evomotion --view"
                                      "no task named ~a; known: ~a (a script can register-task! others)"
                                      name (sort ((evomotion-ref '(evomotion) 'registered-tasks))
                                                 (lambda (a b) (string<? (symbol->string a) (symbol->string b)))))))
                     ;; The file's own task settings (a task-with variant's max-steps, ...) apply
                     ;; to the task it names; --task NAME is taken as it is.
                     (task (if (assoc-ref (cdr parsed) "--task")
                               registered
                               ((evomotion-ref '(evomotion) 'controller-task) controller #:task registered))))
                ;; Ctrl-C in the shell closes the window and ends with the status for SIGINT.
                (sigaction SIGINT
                  (lambda (signal)
                    (format #t "~%interrupted: closing the window~%")
                    ((evomotion-ref '(evomotion) 'view-close))
                    (throw 'quit 130)))
                (format #t "viewing ~a on ~a; close the window (q or Esc) or press Ctrl-C to quit~%" file name)
                (force-output)
                ((evomotion-ref '(evomotion) 'view) controller task #:label (basename file) #:wait #t))))))))

(define (run-plot args)
  "--plot DIR... [--out FILE.svg]: plot finished runs from their stats.tsv."
  (let ((parsed (parse-options args '() '("--out"))))
    (cond ((string? parsed) (fail-usage "~a; usage: --plot DIR... [--out FILE.svg]" parsed))
          ((null? (car parsed)) (fail-usage "usage: --plot DIR... [--out FILE.svg]"))
          (else
           (run-reporting-errors
            (lambda ()
              (let ((file ((evomotion-ref '(evomotion) 'plot-runs) (car parsed)
                           #:file (assoc-ref (cdr parsed) "--out"))))
                (format #t "wrote ~a~%" file))))))))

(define (run-compare args)
  "--compare DIR... [--every N]: print the table of compare-runs."
  (let ((parsed (parse-options args '() '("--every")))
        (usage-line "usage: --compare DIR... [--every N]"))
    (cond ((string? parsed) (fail-usage "~a; ~a" parsed usage-line))
          ((null? (car parsed)) (fail-usage usage-line))
          ((string? (count-option (cdr parsed) "--every" 1)) (fail-usage "~a" (count-option (cdr parsed) "--every" 1)))
          (else
           (run-reporting-errors
            (lambda ()
              ((evomotion-ref '(evomotion) 'compare-runs) (car parsed)
               #:every (count-option (cdr parsed) "--every" 1))))))))

(define (checkpoint-directory? dir)
  "Whether DIR holds checkpoint files (checkpoint-NNNNNN.scm)."
  (and (file-exists? dir) (eq? 'directory (stat:type (stat dir)))
       (let ((d (opendir dir)))
         (let loop ()
           (let ((e (readdir d)))
             (cond ((eof-object? e) (closedir d) #f)
                   ((and (string-prefix? "checkpoint-" e) (string-suffix? ".scm" e)) (closedir d) #t)
                   (else (loop))))))))

(define (run-resume args)
  "--resume DIR [--out OUT] [--generations N] [--threads N] [--load FILE.scm]...: resume the run
checkpointed in DIR or DIR/checkpoints."
  (let* ((usage-line "usage: --resume DIR [--out OUT] [--generations N] [--threads N] [--load FILE.scm]...")
         ;; --load may repeat: take its values out before the other options are parsed.
         (loads (let loop ((a args) (acc '()))
                  (cond ((null? a) (reverse acc))
                        ((string=? (car a) "--load")
                         (if (null? (cdr a)) 'missing (loop (cddr a) (cons (cadr a) acc))))
                        (else (loop (cdr a) acc)))))
         (rest (let loop ((a args) (acc '()))
                 (cond ((null? a) (reverse acc))
                       ((and (string=? (car a) "--load") (pair? (cdr a))) (loop (cddr a) acc))
                       (else (loop (cdr a) (cons (car a) acc))))))
         (parsed (parse-options rest '() '("--out" "--generations" "--threads"))))
    (cond ((eq? loads 'missing) (fail-usage "--load needs a file; ~a" usage-line))
          ((string? parsed) (fail-usage "~a; ~a" parsed usage-line))
          ((not (= (length (car parsed)) 1)) (fail-usage usage-line))
          ((string? (count-option (cdr parsed) "--generations" 1))
           (fail-usage "~a" (count-option (cdr parsed) "--generations" 1)))
          ((string? (count-option (cdr parsed) "--threads" 0))
           (fail-usage "~a" (count-option (cdr parsed) "--threads" 0)))
          ((find (lambda (f) (not (and (file-exists? f) (eq? 'regular (stat:type (stat f)))))) loads)
           => (lambda (f) (fail-usage "--load ~a: no such file" f)))
          (else
           (let* ((given (caar parsed))
                  (nested (string-append given "/checkpoints"))
                  (dir (cond ((checkpoint-directory? given) given)
                             ((checkpoint-directory? nested) nested)
                             (else #f)))
                  (out (or (assoc-ref (cdr parsed) "--out") (and dir (string=? dir nested) given))))
             (if (not dir)
                 (fail-usage "~a holds no checkpoint files (checkpoint-NNNNNN.scm), nor does ~a: nothing to resume"
                             given nested)
                 (run-reporting-errors
                  (lambda ()
                    (save-module-excursion
                     (lambda ()
                       (set-current-module (user-module))
                       (for-each primitive-load loads)))
                    (format #t "resuming the run checkpointed in ~a~a~%" dir
                            (if out (format #f "; its results go to ~a" out)
                                " (no --out: results go to the run's own #:out, if its checkpoint records one)"))
                    (force-output)
                    (let* ((result (apply (evomotion-ref '(evomotion) 'resume) dir
                                    (append (if out (list #:out out) '())
                                     (list
                                    #:generations (count-option (cdr parsed) "--generations" 1)
                                    #:threads (or (count-option (cdr parsed) "--threads" 0) 0)))))
                           ;; The result's fields (its accessors are macros: evaluated in (evomotion)).
                           (fields ((eval '(lambda (r) (list (result-interrupted? r) (result-generation r)
                                                             (result-best-fitness r)))
                                          (user-module))
                                    result)))
                      (format #t "~a at generation ~a, best fitness ~a~a~%"
                              (if (car fields) "interrupted" "resumed") (cadr fields) (caddr fields)
                              (if out (format #f "; wrote ~a/best.gp and ~a/report.html" out out) "")))))))))))

(define (main command-line)
  "Run the mode COMMAND-LINE (the program name, then the arguments) asks for; return the exit
status."
  (let ((args (if (pair? command-line) (cdr command-line) '())))
    (cond
     ((null? args) (run-repl))
     ((member (car args) '("-h" "--help")) (display (usage)) 0)
     ((member (car args) '("-v" "--version"))
      (format #t "evomotion ~a (Guile ~a)~%" %evomotion-version (version))
      0)
     ((string=? (car args) "-c")
      (if (= (length args) 2)
          (run-expression (cadr args))
          (fail-usage "-c takes exactly one expression argument")))
     ;; The thesis's command-line experiment (4.0.9): (evomotion experiment).
     ((string=? (car args) "--config") (run-config args))
     ((string=? (car args) "--view") (run-view (cdr args)))
     ((string=? (car args) "--plot") (run-plot (cdr args)))
     ((string=? (car args) "--resume") (run-resume (cdr args)))
     ((string=? (car args) "--compare") (run-compare (cdr args)))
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
