;;; (evomotion errors): the conditions raised at the C++/Scheme boundary.
;;;
;;; Every C++ error reaches Scheme as a throw with one of three keys and scm-error style
;;; arguments (SUBR FORMAT FORMAT-ARGS DATA):
;;;   evomotion-parse-error  bad text; DATA is (FILE LINE COLUMN WHAT), FILE #f when none
;;;   evomotion-usage-error  API misuse (bad option, unknown name, inconsistent sizes)
;;;   evomotion-error        any other C++ failure (I/O, ...)
;;; The accessors below take either an exception object (as `guard' or
;;; `with-exception-handler' give it) or the list (KEY . ARGS) a `catch' handler receives
;;; as its rest argument.
(define-module (evomotion errors)
  #:use-module (ice-9 exceptions)
  #:use-module ((ice-9 session) #:select (procedure-arguments))
  #:export (evomotion-error-keys
            evomotion-error?
            evomotion-parse-error?
            evomotion-usage-error?
            evomotion-error-message
            condition-text
            parse-error-file
            parse-error-line
            parse-error-column
            parse-error-what
            raise-usage-error
            check-keywords
            procedure-keywords
            define*/checked
            define*/checked-also
            require-argument
            define-checked-accessors))

(define evomotion-error-keys
  ;; The three condition keys, most specific first.
  '(evomotion-parse-error evomotion-usage-error evomotion-error))

(define (condition-parts obj)
  "Return the key and the throw arguments of OBJ, an exception object or a (KEY . ARGS)
list, as two values; #f and '() for anything else."
  (cond ((and (pair? obj) (symbol? (car obj))) (values (car obj) (cdr obj)))
        ((false-if-exception (exception? obj))   ; never raises, whatever OBJ is
         (values (exception-kind obj) (exception-args obj)))
        (else (values #f '()))))

(define (condition-key obj)
  "The throw key of OBJ, or #f."
  (call-with-values (lambda () (condition-parts obj)) (lambda (key args) key)))

(define (condition-args obj)
  "The throw arguments of OBJ, or '()."
  (call-with-values (lambda () (condition-parts obj)) (lambda (key args) args)))

(define (evomotion-error? obj)
  "True if OBJ (an exception object or a (KEY . ARGS) list) is any evomotion condition."
  (and (memq (condition-key obj) evomotion-error-keys) #t))

(define (evomotion-parse-error? obj)
  "True if OBJ is an evomotion-parse-error condition (bad genome or .gp text)."
  (eq? (condition-key obj) 'evomotion-parse-error))

(define (evomotion-usage-error? obj)
  "True if OBJ is an evomotion-usage-error condition (a misuse of the API)."
  (eq? (condition-key obj) 'evomotion-usage-error))

(define (evomotion-error-message obj)
  "The message of an evomotion condition OBJ, as printed at the REPL after the procedure name,
e.g. \"genome:1:4: unknown operator foo; known operators: ...\"."
  (let ((args (condition-args obj)))
    (unless (and (evomotion-error? obj) (= (length args) 4))
      (error "evomotion-error-message: not an evomotion condition:" obj))
    (apply format #f (cadr args) (or (caddr args) '()))))

(define (condition-text obj)
  "A one-line text for any condition OBJ (an exception object or a (KEY . ARGS) list), as the
REPL prints it after the procedure name; anything else is written."
  (call-with-values (lambda () (condition-parts obj))
    (lambda (key args)
      (string-trim-right
       (call-with-output-string
         (lambda (port)
           (if key (print-exception port #f key args) (write obj port))))))))

(define (parse-data obj)
  "The (FILE LINE COLUMN WHAT) data of a parse error OBJ."
  (unless (evomotion-parse-error? obj)
    (error "not an evomotion-parse-error condition:" obj))
  (list-ref (condition-args obj) 3))

(define (parse-error-file obj)
  "The file name of parse error OBJ (\"genome\" for string->genome), or #f."
  (car (parse-data obj)))

(define (parse-error-line obj)
  "The 1-based line of the offending text of parse error OBJ."
  (cadr (parse-data obj)))

(define (parse-error-column obj)
  "The 1-based column (in characters) of the offending text of parse error OBJ."
  (caddr (parse-data obj)))

(define (parse-error-what obj)
  "The message of parse error OBJ without its FILE:LINE:COLUMN prefix."
  (cadddr (parse-data obj)))

(define (raise-usage-error subr message . args)
  "Raise an evomotion-usage-error from Scheme code, in procedure SUBR (a string or #f), with
MESSAGE formatted by `format' with ARGS."
  (unless (and (or (string? subr) (not subr)) (string? message))
    (throw 'wrong-type-arg "raise-usage-error" "Wrong type argument in position ~A (expecting ~A): ~S"
           (list (if (string? message) 1 2) (if (string? message) "string or #f" "string")
                 (if (string? message) subr message))
           (list subr message)))
  (throw 'evomotion-usage-error subr "~A" (list (apply format #f message args)) #f))

;;; Argument checks for the public procedures: they name the procedure, the bad value and what
;;; is accepted (docs/scheme.md, "Conditions").

(define keyword-cache (make-weak-key-hash-table))

(define (procedure-keywords proc)
  "The keywords of the define* procedure PROC (cached)."
  (unless (procedure? proc)
    (raise-usage-error "procedure-keywords" "the argument must be a procedure, not ~s" proc))
  (or (hashq-ref keyword-cache proc)
      (let ((keys (map car (or (assq-ref (procedure-arguments proc) 'keyword) '()))))
        (hashq-set! keyword-cache proc keys)
        keys)))

(define* (check-keywords subr proc rest #:optional (also '()))
  "Raise a usage error of SUBR unless REST, the #:rest list of the define* procedure PROC
(declared with #:allow-other-keys), is KEYWORD VALUE pairs of PROC's own keywords or of the
keywords ALSO: an unknown keyword is named with the list of valid ones."
  ;; Called on every call of a define*/checked procedure (controller-abs-error once per
  ;; individual): the list of valid keywords is made only for an error message.
  (let* ((own (if (null? rest) '() (procedure-keywords proc)))
         (valid (lambda () (append own (filter (lambda (k) (not (memq k own))) also))))
         (listed (lambda () (string-join (map (lambda (k) (format #f "~s" k)) (valid)) " "))))
    (let loop ((rest rest))
      (cond ((null? rest) #t)
            ((not (keyword? (car rest)))
             (raise-usage-error subr "expected #:KEYWORD VALUE arguments after the required ones, found ~s" (car rest)))
            ((not (or (memq (car rest) own) (memq (car rest) also)))
             (raise-usage-error subr "unknown keyword ~s; the keywords of ~a are ~a" (car rest) subr (listed)))
            ((null? (cdr rest))
             (raise-usage-error subr "keyword ~s has no value; the keywords of ~a are ~a, each followed by its value"
                                (car rest) subr (listed)))
            (else (loop (cddr rest)))))))

(define (form->text x)
  "The text of the expression X as it would be written: (quote X) as 'X."
  (cond ((and (pair? x) (eq? (car x) 'quote) (pair? (cdr x)) (null? (cddr x)))
         (string-append "'" (form->text (cadr x))))
        ((and (pair? x) (list? x)) (format #f "(~a)" (string-join (map form->text x) " ")))
        (else (format #f "~s" x))))

(define (usage-line subr formals)
  "The line (SUBR REQUIRED ... [OPTIONAL] ... #:KEY DEFAULT ...) of the define* FORMALS (a datum:
the formals as written), each keyword with its default expression as written (#f when it has
none), for the docstring."
  (let loop ((fs formals) (section 'required) (parts '()))
    (if (or (not (pair? fs)) (eq? (car fs) #:rest))
        (string-append "(" (string-join (cons subr (reverse parts)) " ") ")")
        (let ((f (car fs)))
          (cond
           ((eq? f #:allow-other-keys) (loop (cdr fs) section parts))
           ((eq? f #:optional) (loop (cdr fs) 'optional parts))
           ((eq? f #:key) (loop (cdr fs) 'key parts))
           (else
            (let ((name (if (pair? f) (car f) f)) (default (and (pair? f) (pair? (cdr f)) (cadr f))))
              (loop (cdr fs) section
                    (cons (case section
                            ((required) (string-upcase (symbol->string name)))
                            ((optional) (format #f "[~a]" (string-upcase (symbol->string name))))
                            (else (format #f "#:~a ~a" name (form->text default))))
                          parts)))))))))

;; The argument lists of the define*/checked procedures come from their formals as written
;; (formals->arguments), not from procedure-arguments: that reads each compiled procedure's
;; debug information, and for the module's 60-odd public procedures it was about a quarter of
;; the instructions of loading (evomotion) (bench/README.md, "The GP loop's Scheme glue").
(define (formals->arguments formals)
  "The alist procedure-arguments gives for a lambda* with the define* FORMALS (a datum):
required, optional, keyword (each keyword with its local slot: after the procedure itself,
the required and optional arguments and the rest argument), allow-other-keys? and rest."
  (let loop ((fs formals) (section 'required) (req '()) (opt '()) (keys '()) (other? #f) (rest #f))
    (cond
     ((or (null? fs) (symbol? fs))     ; a dotted tail is a rest argument
      (let* ((rest (if (symbol? fs) fs rest))
             (first (+ 1 (length req) (length opt) (if rest 1 0))))
        `((required . ,(reverse req)) (optional . ,(reverse opt))
          (keyword . ,(let number ((ks (reverse keys)) (i first))
                        (if (null? ks) '() (cons (cons (car ks) i) (number (cdr ks) (+ i 1))))))
          (allow-other-keys? . ,other?) (rest . ,rest))))
     ((eq? (car fs) #:optional) (loop (cdr fs) 'optional req opt keys other? rest))
     ((eq? (car fs) #:key) (loop (cdr fs) 'key req opt keys other? rest))
     ((eq? (car fs) #:allow-other-keys) (loop (cdr fs) section req opt keys #t rest))
     ((eq? (car fs) #:rest) (loop (cddr fs) section req opt keys other? (cadr fs)))
     (else
      (let ((name (if (pair? (car fs)) (caar fs) (car fs))))
        (case section
          ((required) (loop (cdr fs) section (cons name req) opt keys other? rest))
          ((optional) (loop (cdr fs) section req (cons name opt) keys other? rest))
          (else (loop (cdr fs) section req opt (cons (symbol->keyword name) keys) other? rest))))))))

(define* (checked-procedure subr doc inner #:optional (also (lambda () '())) (formals #f))
  "The public procedure SUBR (a string): INNER, a lambda* with #:key arguments, behind a check of
the keyword part of each call (check-keywords) made before INNER is entered, so that boot-9's
own keyword errors (\"Keyword argument has no value\", \"Unrecognized keyword\", which name no
procedure or only \"eval\") never arise. DOC, SUBR as its name and INNER's argument list are
the procedure's properties (,describe, procedure-arguments); FORMALS, the define* formals as
written, add the usage line with every keyword's default to the docstring and are the
procedure's evomotion-formals property (how (evomotion repl) prints it)."
  (let* ((arguments (if formals (formals->arguments formals) (procedure-arguments inner)))
         (required (length (or (assq-ref arguments 'required) '())))
         (optional (length (or (assq-ref arguments 'optional) '())))
         (own (map car (or (assq-ref arguments 'keyword) '())))
         (own-pairs? (lambda (rest)
                       ;; True when REST is KEYWORD VALUE pairs of INNER's own keywords: what
                       ;; check-keywords accepts without consulting ALSO (one call per call
                       ;; of the procedure, controller-abs-error's once per individual).
                       (let loop ((rest rest))
                         (or (null? rest)
                             (and (memq (car rest) own) (pair? (cdr rest)) (loop (cddr rest)))))))
         (general (lambda (args)
                    ;; The keyword part starts after the required arguments and the optional
                    ;; ones given (those before the first keyword).
                    (let skip ((rest args) (k 0))
                      (cond ((null? rest) #t)
                            ((< k required) (skip (cdr rest) (+ k 1)))
                            ((and (< k (+ required optional)) (not (keyword? (car rest)))) (skip (cdr rest) (+ k 1)))
                            ((own-pairs? rest) #t)
                            (else (check-keywords subr inner rest (also)))))
                    (apply inner args)))
         ;; A call of up to 6 arguments that general would pass to INNER unchanged (no
         ;; optional arguments, the required ones, then KEYWORD VALUE pairs of INNER's own
         ;; keywords) calls INNER directly: no rest list and no apply (controller-abs-error is
         ;; called once per individual). Any other call takes general, as before.
         (fixed? (zero? optional))
         (own? (lambda (k) (memq k own)))
         (proc (case-lambda
                 (() (general '()))
                 ((a) (if (and fixed? (= required 1)) (inner a) (general (list a))))
                 ((a b) (if (and fixed? (or (= required 2) (and (= required 0) (own? a))))
                            (inner a b) (general (list a b))))
                 ((a b c) (if (and fixed? (or (= required 3) (and (= required 1) (own? b))))
                              (inner a b c) (general (list a b c))))
                 ((a b c d) (if (and fixed? (or (= required 4) (and (= required 2) (own? c))
                                                (and (= required 0) (own? a) (own? c))))
                                (inner a b c d) (general (list a b c d))))
                 ((a b c d e) (if (and fixed? (or (= required 5) (and (= required 3) (own? d))
                                                  (and (= required 1) (own? b) (own? d))))
                                  (inner a b c d e) (general (list a b c d e))))
                 ((a b c d e f) (if (and fixed? (or (= required 6) (and (= required 4) (own? e))
                                                    (and (= required 2) (own? c) (own? e))
                                                    (and (= required 0) (own? a) (own? c) (own? e))))
                                    (inner a b c d e f) (general (list a b c d e f))))
                 (args (general args)))))
    (set-procedure-property! inner 'name (string->symbol subr))
    (set-procedure-property! proc 'name (string->symbol subr))
    (set-procedure-property! proc 'documentation
                             (if formals
                                 (string-append doc "\n\nUsage: " (usage-line subr formals))
                                 doc))
    (when formals (set-procedure-property! proc 'evomotion-formals formals))
    (set-procedure-property! proc 'arglist
                             (list (or (assq-ref arguments 'required) '()) (or (assq-ref arguments 'optional) '())
                                   (or (assq-ref arguments 'keyword) '()) #f #f))
    proc))

(define-syntax define*/checked-also
  ;; (define*/checked-also (NAME REQUIRED ... #:key KEY ...) ALSO DOCSTRING BODY ...):
  ;; define*/checked whose keyword check also accepts the keywords the thunk ALSO returns (for
  ;; make-task and task-with, every task setting is a keyword; the body takes them from #:rest).
  (syntax-rules ()
    ((_ (name formal ...) also doc body ...)
     (define name (checked-procedure (symbol->string 'name) doc (lambda* (formal ...) body ...) also
                                     '(formal ...))))))

(define-syntax define*/checked
  ;; (define*/checked (NAME REQUIRED ... #:key KEY ...) DOCSTRING BODY ...): define* whose
  ;; keyword arguments are checked by check-keywords before the body's own binding of them,
  ;; so that an unknown keyword, a keyword without a value or a stray value is an
  ;; evomotion-usage-error of NAME listing the valid keywords, not boot-9's "Unrecognized
  ;; keyword" or "Keyword argument has no value" of no procedure.
  (syntax-rules ()
    ((_ (name formal ...) doc body ...)
     (define name (checked-procedure (symbol->string 'name) doc (lambda* (formal ...) body ...)
                                     (lambda () '()) '(formal ...))))))

(define (reentry-guard subr)
  "A before-thunk for dynamic-wind that lets its extent be entered once: entering it again (a
continuation captured inside, say in a fitness function or an #:on-generation hook, called
after the extent was left) raises an evomotion-usage-error of SUBR there, in the re-entered
context, before anything of the finished run runs again."
  (let ((entered #f))
    (lambda ()
      (when entered
        (raise-usage-error subr "re-entering a continuation captured inside ~a after it returned is not supported (that run has ended and released its checkpoint directory): return a value or raise an exception instead"
                           subr))
      (set! entered #t))))

;; (define-checked-accessors PREDICATE WHAT (NAME INNER DOC) ...): each NAME a documented
;; procedure of one argument that raises a usage error of NAME ("the argument must be WHAT")
;; unless PREDICATE holds, then returns (INNER ARG): a record's public accessors over the
;; define-record-type ones, which are macros without a docstring (,describe gives #f).
(define-syntax-rule (define-checked-accessors pred what (name inner doc) ...)
  (begin
    (define (name obj)
      doc
      (unless (pred obj)
        (raise-usage-error (symbol->string 'name) "the argument must be ~a, not ~s" what obj))
      (inner obj))
    ...))

(define (require-argument subr ok? what value)
  "Raise a usage error of SUBR, \"WHAT, not VALUE\", unless OK? is true; WHAT names the argument
and what it accepts, e.g. \"#:pop must be a positive integer\"."
  (unless ok? (raise-usage-error subr "~a, not ~s" what value)))

(define (print-evomotion-error port key args default-printer)
  "Print an evomotion condition as \"In procedure SUBR: MESSAGE\"."
  (if (and (list? args) (= (length args) 4) (string? (cadr args)))
      (begin
        (when (car args) (format port "In procedure ~a: " (car args)))
        (apply format port (cadr args) (or (caddr args) '())))
      (default-printer)))

(for-each (lambda (key) (set-exception-printer! key print-evomotion-error))
          evomotion-error-keys)
