;;; (evomotion script): the command line every example script shares (docs/scheme.md,
;;; "Example scripts"). A script declares its own options; the parser adds the run options
;;; every evolving script takes the same way, prints --help from the declarations, and stops
;;; the script (status 2, "NAME: what was wrong") on an unknown option, a missing or malformed
;;; value, or an option given twice.
;;;
;;;   (define opts (script-options "walk.scm" "The default run (thesis 6.1)."
;;;                                '((pop "N" count 200 "population size")
;;;                                  (bvh "FILE" string #f "a BVH figure instead of the Sims creature"))
;;;                                #:out "out/walk"))
;;;   (script-option opts 'pop)                    ; 200, or the number given
;;;   (define result (script-evolve opts task #:pop (script-option opts 'pop)))
;;;
;;; The run options: --out DIR (the run's files; its checkpoints in DIR/checkpoints), --overwrite
;;; (replace the run checkpointed there), --resume (continue it), --help.
(define-module (evomotion script)
  #:use-module (ice-9 format)
  #:use-module (srfi srfi-1)
  #:use-module (srfi srfi-9)
  #:use-module (evomotion errors)
  #:use-module ((evomotion checkpoints) #:select (checkpoint-files))
  #:use-module ((evomotion evolve) #:select (evolve resume))
  #:use-module ((evomotion result) #:select (result-interrupted? result-generation))
  #:export (script-options
            script-option
            script-option-given?
            script-out
            script-fail
            script-evolve))

;; A parsed command line: the script's name, its declarations (the run options included) and
;; the values given, an alist from option name to its converted value.
(define-record-type <script-options>
  (make-script-options name specs given run-options?)
  script-options?
  (name script-options-name)
  (specs script-options-specs)
  (given script-options-given)
  (run-options? script-options-run-options?))

(define kind-expects
  ;; KIND -> (WHAT IT EXPECTS . STRING -> VALUE OR #f)
  `((string "a value" . ,(lambda (s) s))
    (count "a positive integer" . ,(lambda (s) (let ((n (string->number s))) (and (exact-integer? n) (> n 0) n))))
    (natural "an integer >= 0" . ,(lambda (s) (let ((n (string->number s))) (and (exact-integer? n) (>= n 0) n))))
    (integer "an integer" . ,(lambda (s) (let ((n (string->number s))) (and (exact-integer? n) n))))
    (real "a number" . ,(lambda (s) (let ((n (string->number s))) (and (real? n) n))))
    (positive "a positive number" . ,(lambda (s) (let ((n (string->number s))) (and (real? n) (> n 0) n))))))

(define (kind-parser kind)
  "The (EXPECTS . CONVERT) of KIND: one of kind-expects' names, a list of symbols (the value
one of them, as a symbol), or a pair (EXPECTS . CONVERT) of the script's own."
  (cond ((assq kind kind-expects) => cdr)
        ((and (pair? kind) (every symbol? kind))
         (cons (if (= (length kind) 1)
                   (symbol->string (car kind))
                   (format #f "~{~a~^, ~} or ~a" (drop-right kind 1) (last kind)))
               (lambda (s) (let ((v (string->symbol s))) (and (memq v kind) v)))))
        ((and (pair? kind) (string? (car kind)) (procedure? (cdr kind))) kind)
        (else #f)))

(define (run-option-specs out)
  `((out "DIR" string ,out "where the run writes its files (best.gp, report.html, ...) and DIR/checkpoints")
    (overwrite #f flag #f "replace the run already checkpointed in DIR/checkpoints")
    (resume #f flag #f "continue the run checkpointed in DIR/checkpoints (with --generations N: up to N)")))

(define help-spec '(help #f flag #f "print this text and exit"))

(define (check-spec spec)
  (unless (and (list? spec) (= (length spec) 5) (symbol? (car spec))
               (or (not (cadr spec)) (string? (cadr spec)))
               (or (eq? (caddr spec) 'flag) (kind-parser (caddr spec)))
               (string? (list-ref spec 4)))
    (raise-usage-error "script-options"
                       "each option must be (NAME METAVAR KIND DEFAULT DOC): NAME a symbol, METAVAR a string (#f for a flag), KIND flag, string, count, natural, integer, real, positive, a list of symbols or (EXPECTS . CONVERT), DOC a string; not ~s"
                       spec)))

(define* (script-options name summary specs #:key (out #f) (args #f))
  "(script-options NAME SUMMARY SPECS #:out #:args): Parse the script NAME's command line (ARGS, default (cdr (command-line))) against SPECS, a list
of (OPTION METAVAR KIND DEFAULT DOC): OPTION a symbol (--OPTION on the command line, also
--OPTION=VALUE), METAVAR the value's name in --help (#f for a flag), KIND flag, string, count
(a positive integer), natural (an integer >= 0), integer, real, positive (a positive number), a
list of symbols (one of them) or (EXPECTS . CONVERT) (CONVERT: string -> value or #f), DEFAULT
the value when the option is absent (shown by --help unless #f). With #:out DIR (default #f:
none) the run options are added: --out DIR (default DIR), --overwrite, --resume. --help
prints SUMMARY and the options with their defaults and exits 0; an unknown option, a bad or
missing value, an option given twice or a stray argument prints NAME: WHAT and exits 2.
Returns the parsed options, for script-option, script-option-given?, script-out and
script-evolve."
  (require-argument "script-options" (string? name) "NAME must be a string" name)
  (require-argument "script-options" (string? summary) "SUMMARY must be a string" summary)
  (require-argument "script-options" (list? specs) "SPECS must be a list of option declarations" specs)
  (for-each check-spec specs)
  (require-argument "script-options" (or (not out) (string? out)) "#:out must be #f or a directory name" out)
  (require-argument "script-options" (or (not args) (and (list? args) (every string? args)))
                    "#:args must be #f or a list of strings" args)
  (let* ((all (append specs (if out (run-option-specs out) '()) (list help-spec)))
         (args (or args (let ((cl (command-line))) (if (pair? cl) (cdr cl) '()))))
         (dup (find (lambda (s) (< 1 (count (lambda (t) (eq? (car s) (car t))) all))) all))
         (fail (lambda (fmt . rest)
                 (apply format (current-error-port) (string-append "~a: " fmt "~%") name rest)
                 (format (current-error-port) "~a --help lists the options.~%" name)
                 (exit 2))))
    (when dup (raise-usage-error "script-options" "the option --~a is declared twice (or is a run option)" (car dup)))
    (let loop ((args args) (given '()))
      (cond
       ((null? args)
        (let ((opts (make-script-options name all (reverse given) (and out #t))))
          (when (assq 'help given) (print-help opts summary) (exit 0))
          (when (and (assq 'resume given) (assq 'overwrite given))
            (fail "--resume continues the run in ~a and --overwrite replaces it: give one" (script-out opts)))
          opts))
       (else
        (let* ((arg (car args))
               (eq (string-index arg #\=))
               (key (and (string-prefix? "--" arg) (substring arg 2 (or eq (string-length arg)))))
               (spec (and key (assq (string->symbol key) all))))
          (cond
           ((not (string-prefix? "--" arg)) (fail "unexpected argument ~s (options start with --)" arg))
           ((not spec) (fail "no option --~a" key))
           ((assq (car spec) given) (fail "--~a is given twice" key))
           ((eq? (caddr spec) 'flag)
            (when eq (fail "--~a takes no value" key))
            (loop (cdr args) (acons (car spec) #t given)))
           (else
            (let ((text (cond (eq (substring arg (+ eq 1)))
                              ((and (pair? (cdr args)) (not (string-prefix? "--" (cadr args)))) (cadr args))
                              (else (fail "--~a needs a value (~a)" key (cadr spec)))))
                  (parser (kind-parser (caddr spec))))
              (let ((value ((cdr parser) text)))
                (unless value (fail "--~a expects ~a, not ~s" key (car parser) text))
                (loop (if eq (cdr args) (cddr args)) (acons (car spec) value given))))))))))))

(define (print-help opts summary)
  (let* ((specs (script-options-specs opts))
         (heads (map (lambda (s) (if (cadr s) (format #f "--~a ~a" (car s) (cadr s)) (format #f "--~a" (car s)))) specs))
         (width (+ 2 (apply max (map string-length heads)))))
    (format #t "usage: evomotion ~a [OPTION]...~%~a~%~%Options:~%" (script-options-name opts) summary)
    (for-each (lambda (s head)
                (format #t "  ~va~a~a~%" width head (list-ref s 4)
                        (if (and (cadddr s) (not (eq? (caddr s) 'flag))) (format #f " (default ~a)" (cadddr s)) "")))
              specs heads)
    (when (script-options-run-options? opts)
      (format #t "~%A second run with the same --out stops at once, naming the run already in DIR/checkpoints:~%--resume continues it, --overwrite starts again, or give another --out.~%"))))

(define (spec-of opts option subr)
  (or (assq option (script-options-specs opts))
      (raise-usage-error subr "~a declares no option ~s (its options: ~{~a~^ ~})"
                         (script-options-name opts) option (map car (script-options-specs opts)))))

(define (script-option opts option)
  "The value of OPTION (a symbol) on the command line OPTS parsed: the converted value given, else
the declared default (#f for an absent flag)."
  (require-argument "script-option" (script-options? opts) "the first argument must be the value of script-options" opts)
  (let ((spec (spec-of opts option "script-option")))
    (cond ((assq option (script-options-given opts)) => cdr)
          ((eq? (caddr spec) 'flag) #f)
          (else (cadddr spec)))))

(define (script-option-given? opts option)
  "True if OPTION (a symbol) was given on the command line OPTS parsed."
  (require-argument "script-option-given?" (script-options? opts) "the first argument must be the value of script-options" opts)
  (spec-of opts option "script-option-given?")
  (and (assq option (script-options-given opts)) #t))

(define (script-out opts)
  "The --out directory of OPTS (the default script-options' #:out gave, when not given)."
  (script-option opts 'out))

(define (script-fail opts fmt . args)
  "Print NAME: (format FMT ARGS) on the error port and exit with status 2, the script's command
line error."
  (require-argument "script-fail" (script-options? opts) "the first argument must be the value of script-options" opts)
  (apply format (current-error-port) (string-append "~a: " fmt "~%") (script-options-name opts) args)
  (exit 2))

(define* (script-evolve opts task #:key (name #f) #:allow-other-keys #:rest keywords)
  "Run the script's evolution the way the run options say: OUT is --out (OUT/NAME with
#:name NAME, a string, for one of several runs), its checkpoints in OUT/checkpoints. Without
--resume, (evolve TASK KEYWORD ... #:checkpoint OUT/checkpoints #:overwrite --overwrite #:out OUT)
with the other keywords given; if OUT/checkpoints already holds a run and neither --resume nor
--overwrite is given, the script stops (status 2) saying so. With --resume, (resume
OUT/checkpoints #:task TASK #:out OUT), passing on #:threads, #:progress and #:view, and
#:generations when --generations was given (the run continues to that many). Returns the
result; a run stopped by Ctrl-C exits with status 130 after its checkpoint (as evolve does in
a script)."
  (require-argument "script-evolve" (script-options? opts) "the first argument must be the value of script-options" opts)
  (unless (script-options-run-options? opts)
    (raise-usage-error "script-evolve" "~a was parsed without #:out: it has no run options" (script-options-name opts)))
  (require-argument "script-evolve" (or (not name) (string? name)) "#:name must be #f or a string" name)
  (let* ((keywords (let strip ((k keywords))
                     (cond ((null? k) '())
                           ((eq? (car k) #:name) (strip (cddr k)))
                           (else (cons* (car k) (cadr k) (strip (cddr k)))))))
         (out (if name (string-append (script-out opts) "/" name) (script-out opts)))
         (checkpoints (string-append out "/checkpoints"))
         (held (if (file-exists? checkpoints) (checkpoint-files checkpoints) '()))
         (result
          (cond
           ((script-option opts 'resume)
            (when (null? held)
              (script-fail opts "--resume: ~a holds no checkpoints to continue (run without --resume to start one)" checkpoints))
            (apply resume checkpoints #:task task #:out out
                   (append (if (and (assq 'generations (script-options-specs opts))
                                    (script-option-given? opts 'generations))
                               (list #:generations (script-option opts 'generations))
                               '())
                           (let pass ((k keywords))
                             (cond ((null? k) '())
                                   ((memq (car k) '(#:threads #:progress #:view #:on-generation #:keep)) (cons* (car k) (cadr k) (pass (cddr k))))
                                   (else (pass (cddr k))))))))
           (else
            (when (and (pair? held) (not (script-option opts 'overwrite)))
              (script-fail opts "~a already holds a run (~a checkpoint file~:p, newest ~a): --resume continues it, --overwrite replaces it, or give another --out DIR"
                           checkpoints (length held) (basename (car held))))
            (apply evolve task (append keywords (list #:checkpoint checkpoints
                                                      #:overwrite (script-option opts 'overwrite)
                                                      #:out out)))))))
    (when (result-interrupted? result)
      (format #t "interrupted after generation ~a; continue with --resume~%" (result-generation result))
      (exit 130))
    result))

