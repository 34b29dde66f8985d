;;; (evomotion codegen): champions as code. A controller becomes a standalone C function
;;; (controller->c) or a Scheme procedure (controller->procedure) of its inputs, each giving
;;; bit for bit the values genome-eval gives for every DOF genome (docs/laboratory.md,
;;; "Champions as code").
;;;
;;; Both are made from the genome's nodes (%genome-nodes: constants as flonums, so no value
;;; passes through text). Each primitive's arity, C form and Scheme form come from its row of
;;; interp/primitive_table.hpp (%primitive-forms), the one place a primitive is defined; this
;;; module only supplies the helpers those forms call (the value clamp, the protected
;;; quotient, min and max) and the input rule: inputs that are not finite count as 0, inputs
;;; and constants are clamped to [-1e12, 1e12].
(define-module (evomotion codegen)
  #:use-module (evomotion primitives)
  #:use-module (evomotion errors)
  #:use-module (evomotion operators)
  #:use-module (evomotion genomes)
  #:use-module (evomotion controllers)
  #:use-module (srfi srfi-1)
  #:use-module (ice-9 format)
  #:use-module (rnrs bytevectors)
  #:export (controller->c
            controller->c-string
            controller->procedure
            genome-nodes))

(define value-limit 1e12)               ; interp.hpp's kValueLimit
(define div-epsilon 1e-9)               ; interp.hpp's kDivEpsilon

(define (genome-nodes genome)
  "GENOME's nodes in postfix order, the root last: a constant as its value (a flonum), an input
as (input . SLOT), an application as its primitive's name (a symbol), applied to the values
of the nodes' subtrees before it."
  (unless (genome? genome)
    (throw 'wrong-type-arg "genome-nodes" "Wrong type argument in position ~A (expecting ~A): ~S"
           (list 1 "genome" genome) (list genome)))
  (%genome-nodes genome))

(define forms
  ;; Per primitive, from the primitive table: (NAME ARITY C-FORM SCHEME-FORM).
  (%primitive-forms))

(define (form-of subr op)
  (or (assq op forms) (raise-usage-error subr "unknown primitive ~s" op)))

(define (arity-of subr op) (cadr (form-of subr op)))

(define (check-controller subr controller)
  (unless (controller? controller)
    (throw 'wrong-type-arg subr "Wrong type argument in position ~A (expecting ~A): ~S"
           (list 1 "controller" controller) (list controller))))

;;; C

(define (c-identifier? s)
  "True if S is a C identifier (letters, digits and _, not starting with a digit)."
  (and (string? s) (positive? (string-length s))
       (not (char-numeric? (string-ref s 0)))
       (string-every (lambda (c) (or (char=? c #\_) (and (char<? c #\x80) (or (char-alphabetic? c) (char-numeric? c))))) s)))

(define (c-name-literal s)
  "S as an escaped C string literal, for the generated file's comments: a name is never written
raw there. Printable ASCII stays, except \\, \", *, / and ?, which are escaped as \\ and \"
or in octal like every other byte (non-ASCII names as their UTF-8 bytes). So the literal holds
no */ or /* (the comment cannot be closed or nested), no trigraph, no raw newline, and no
backslash before a line end (no line splice: a \\ is always followed by the rest of its escape)."
  (call-with-output-string
    (lambda (port)
      (write-char #\" port)
      (for-each (lambda (b)
                  (cond ((= b 92) (display "\\\\" port))
                        ((= b 34) (display "\\\"" port))
                        ((and (>= b 32) (< b 127) (not (memv b '(42 47 63)))) (write-char (integer->char b) port))
                        (else (format port "\\~3,'0o" b))))
                (bytevector->u8-list (string->utf8 s)))
      (write-char #\" port))))

;; The names #:name may not take: C's keywords (C89 to C23), the identifiers of the C
;; library headers a program calling the function is likely to include (<math.h>, all of whose
;; functions are reserved with external linkage, with their f and l variants; <stdlib.h>,
;; <stdio.h>, <string.h>, <stdint.h>, <ctype.h>, <errno.h>, <assert.h>, <stddef.h>) and main.
(define c-keywords
  '("auto" "break" "case" "char" "const" "continue" "default" "do" "double" "else" "enum" "extern"
    "float" "for" "goto" "if" "inline" "int" "long" "register" "restrict" "return" "short" "signed"
    "sizeof" "static" "struct" "switch" "typedef" "union" "unsigned" "void" "volatile" "while"
    "alignas" "alignof" "bool" "constexpr" "false" "nullptr" "static_assert" "thread_local" "true"
    "typeof" "typeof_unqual" "asm" "fortran"))

(define c-math-functions
  ;; each also with an f and an l suffix
  '("acos" "asin" "atan" "atan2" "cos" "sin" "tan" "acosh" "asinh" "atanh" "cosh" "sinh" "tanh"
    "exp" "exp2" "expm1" "frexp" "ilogb" "ldexp" "log" "log10" "log1p" "log2" "logb" "modf"
    "scalbn" "scalbln" "cbrt" "fabs" "hypot" "pow" "sqrt" "erf" "erfc" "lgamma" "tgamma" "ceil"
    "floor" "nearbyint" "rint" "lrint" "llrint" "round" "lround" "llround" "trunc" "fmod"
    "remainder" "remquo" "copysign" "nan" "nextafter" "nexttoward" "fdim" "fmax" "fmin" "fma"
    "gamma" "j0" "j1" "jn" "y0" "y1" "yn" "exp10" "pow10" "sincos" "significand" "drem" "finite"
    "isinf" "isnan" "scalb"))

(define c-library-names
  (append
   '("main"
     ;; <math.h> macros and types
     "isfinite" "isnormal" "fpclassify" "signbit" "isgreater" "isgreaterequal" "isless"
     "islessequal" "islessgreater" "isunordered" "math_errhandling" "float_t" "double_t"
     "HUGE_VAL" "HUGE_VALF" "HUGE_VALL" "INFINITY" "NAN"
     ;; <stdlib.h>
     "abs" "labs" "llabs" "div" "ldiv" "lldiv" "atof" "atoi" "atol" "atoll" "strtod" "strtof"
     "strtold" "strtol" "strtoll" "strtoul" "strtoull" "rand" "srand" "calloc" "free" "malloc"
     "realloc" "aligned_alloc" "abort" "atexit" "at_quick_exit" "exit" "_Exit" "quick_exit"
     "getenv" "system" "bsearch" "qsort" "mblen" "mbtowc" "wctomb" "mbstowcs" "wcstombs"
     "div_t" "ldiv_t" "lldiv_t" "size_t" "wchar_t" "NULL" "EXIT_FAILURE" "EXIT_SUCCESS"
     "RAND_MAX" "MB_CUR_MAX"
     ;; <stdio.h>
     "printf" "fprintf" "sprintf" "snprintf" "scanf" "fscanf" "sscanf" "vprintf" "vfprintf"
     "vsprintf" "vsnprintf" "vscanf" "vfscanf" "vsscanf" "fopen" "freopen" "fclose" "fflush"
     "fread" "fwrite" "fgetc" "fgets" "fputc" "fputs" "getc" "getchar" "gets" "putc" "putchar"
     "puts" "ungetc" "fseek" "ftell" "rewind" "fgetpos" "fsetpos" "clearerr" "feof" "ferror"
     "perror" "remove" "rename" "tmpfile" "tmpnam" "setbuf" "setvbuf" "stdin" "stdout" "stderr"
     "FILE" "EOF" "fpos_t" "BUFSIZ"
     ;; <string.h>
     "memcpy" "memmove" "memset" "memcmp" "memchr" "strcpy" "strncpy" "strcat" "strncat"
     "strcmp" "strncmp" "strcoll" "strxfrm" "strchr" "strrchr" "strspn" "strcspn" "strpbrk"
     "strstr" "strtok" "strlen" "strerror"
     ;; <stdint.h>, <stddef.h>, <errno.h>, <assert.h>, <ctype.h>
     "int8_t" "int16_t" "int32_t" "int64_t" "uint8_t" "uint16_t" "uint32_t" "uint64_t"
     "intptr_t" "uintptr_t" "intmax_t" "uintmax_t" "ptrdiff_t" "offsetof" "max_align_t"
     "errno" "assert" "isalnum" "isalpha" "isblank" "iscntrl" "isdigit" "isgraph" "islower"
     "isprint" "ispunct" "isspace" "isupper" "isxdigit" "tolower" "toupper")
   (append-map (lambda (f) (list f (string-append f "f") (string-append f "l"))) c-math-functions)))

(define (c-name-clash name)
  "Why NAME cannot name a generated function (a string), or #f: a C keyword, an identifier
reserved to the implementation (a leading _), or a C library name."
  (cond ((member name c-keywords) "it is a C keyword")
        ((string-prefix? "_" name) "identifiers beginning with _ are reserved to the C implementation")
        ((member name c-library-names) "it is a name of the C library (<math.h>, <stdlib.h>, <stdio.h>, ...) or main")
        (else #f)))

(define (c-double x)
  "The C literal of the flonum X: Guile prints the shortest text that reads back to X, which
is also a valid C double literal; negative values in parentheses."
  (let ((text (number->string x)))
    (if (char=? (string-ref text 0) #\-) (string-append "(" text ")") text)))

(define (sanitized x)
  "X as the evaluators see a constant or an input: 0 unless finite, then clamped."
  (cond ((or (nan? x) (inf? x)) 0.0)
        ((< x (- value-limit)) (- value-limit))
        ((> x value-limit) value-limit)
        (else x)))

(define (c-helpers prefix)
  "The static helper functions of a generated file, named PREFIX_*. PREFIX_k passes a constant
through a volatile, so the compiler cannot fold an operator over constants: gcc evaluates
tanh (sin, cos) of a constant at compile time correctly rounded, where glibc's tanh, which
genome-eval calls, may be 1 ulp off (issue 35)."
  (format #f "static inline double ~a_k(double x) { volatile double v = x; return v; }
static inline double ~:*~a_clamp(double v) { return v < -1e12 ? -1e12 : (v > 1e12 ? 1e12 : v); }
static inline double ~:*~a_in(double x) { return isfinite(x) ? ~:*~a_clamp(x) : 0.0; }
static inline double ~:*~a_div(double a, double b) { return fabs(b) < 1e-9 ? 1.0 : ~:*~a_clamp(a / b); }
static inline double ~:*~a_min(double a, double b) { return b < a ? b : a; }
static inline double ~:*~a_max(double a, double b) { return a < b ? b : a; }
" prefix))

(define (c-expression prefix op args)
  "The C expression of primitive OP applied to the C expressions ARGS: its table form with P
replaced by PREFIX and A, B, C by the arguments."
  (let ((form (caddr (form-of "controller->c" op))))
    (string-concatenate
     (map (lambda (ch)
            (case ch
              ((#\P) prefix)
              ((#\A) (list-ref args 0))
              ((#\B) (list-ref args 1))
              ((#\C) (list-ref args 2))
              (else (string ch))))
          (string->list form)))))

(define (c-genome-body port prefix nodes out-index)
  "Write the statements computing NODES (postfix) into outputs[OUT-INDEX]: one local per
operation, operands being locals, input reads or constants."
  (let loop ((nodes nodes) (stack '()) (k 0))
    (if (null? nodes)
        (format port "    outputs[~a] = ~a;~%" out-index (car stack))
        (let ((n (car nodes)))
          (cond ((real? n) (loop (cdr nodes) (cons (format #f "~a_k(~a)" prefix (c-double (sanitized n))) stack) k))
                ((pair? n) (loop (cdr nodes) (cons (format #f "~a_in(inputs[~a])" prefix (cdr n)) stack) k))
                (else
                 (let* ((arity (arity-of "controller->c" n))
                        (args (reverse (take stack arity)))
                        (name (format #f "v~a" k)))
                   (format port "    const double ~a = ~a;~%" name (c-expression prefix n args))
                   (loop (cdr nodes) (cons name (drop stack arity)) (+ k 1)))))))))

(define*/checked (controller->c-string controller #:key (name "evomotion_controller"))
  "The C source controller->c writes for CONTROLLER, as a string."
  (check-controller "controller->c" controller)
  (let ((name (if (symbol? name) (symbol->string name) name)))
    (unless (c-identifier? name)
      (raise-usage-error "controller->c" "#:name must be a C identifier (letters, digits and _, not starting with a digit), not ~s" name))
    (let ((why (c-name-clash name)))
      (when why
        (raise-usage-error "controller->c" "#:name ~s cannot name the generated function: ~a" name why)))
    (let* ((dofs (controller-dofs controller))
           (ops (controller-operators controller))
           (inputs (map input->string (operator-set-inputs ops)))
           (upper (string-upcase name)))
      (call-with-output-string
        (lambda (port)
          (format port "/* ~a: a controller evolved by evomotion (creature ~a), as C.
 *
 * Generated by (controller->c ...). Standalone C99: it needs only <math.h> (link with -lm
 * for sin, cos and tanh). ~a(inputs, outputs) reads ~a input values and writes ~a DOF values,
 * the values genome-eval gives for each DOF genome (radians; the simulator then clamps each
 * to its joint's range, inside the stops). Bit for bit only when compiled as evomotion is:
 * without -ffast-math, with -ffp-contract=off and SSE2 doubles (no x87 excess precision),
 * and with the same libm for sin, cos and tanh.
 *
 * inputs:~%" name (c-name-literal (symbol->string (controller-creature controller)))
                  name (length inputs) (length dofs))
          (for-each (lambda (i in) (format port " *   [~a] ~a~%" i (c-name-literal in))) (iota (length inputs)) inputs)
          (format port " * outputs:~%")
          (for-each (lambda (i d) (format port " *   [~a] ~a~%" i (c-name-literal (symbol->string d)))) (iota (length dofs)) dofs)
          (format port " */
#include <math.h>

#if defined(__FAST_MATH__)
#error \"~a: compile without -ffast-math: the protected operators need IEEE arithmetic\"
#endif
#if defined(__FLT_EVAL_METHOD__) && __FLT_EVAL_METHOD__ != 0
#error \"~a: doubles must be evaluated in double precision (SSE2), not with excess precision\"
#endif

#define ~a_INPUT_COUNT ~a
#define ~a_OUTPUT_COUNT ~a

" name name upper (length inputs) upper (length dofs))
          (display (c-helpers name) port)
          (format port "~%void ~a(const double *inputs, double *outputs) {~%  (void)inputs; /* genomes that read no input */~%" name)
          (for-each (lambda (i dof)
                      (let ((nodes (genome-nodes (controller-genome controller dof))))
                        (format port "  { /* ~a: ~a nodes */~%" (c-name-literal (symbol->string dof)) (length nodes))
                        (c-genome-body port name nodes i)
                        (format port "  }~%")))
                    (iota (length dofs)) dofs)
          (format port "}~%"))))))

(define*/checked (controller->c controller file #:key (name "evomotion_controller"))
  "Write CONTROLLER as a standalone C function to FILE (atomically): void NAME(const double
*inputs, double *outputs), reading one value per input of the controller's operator set (in
the order of operator-set-inputs) and writing one value per DOF (in controller-dofs order),
bit for bit the values genome-eval gives, when compiled with -ffp-contract=off and without
-ffast-math. The file needs only <math.h>; NAME_INPUT_COUNT and NAME_OUTPUT_COUNT are
defined. Returns FILE."
  (check-controller "controller->c" controller)
  (unless (string? file)
    (throw 'wrong-type-arg "controller->c" "Wrong type argument in position ~A (expecting ~A): ~S"
           (list 2 "file name" file) (list file)))
  (%write-file-atomic file (controller->c-string controller #:name name))
  file)

;;; Scheme procedures

(define (clamp v)
  "V clamped to [-1e12, 1e12] (the table's Scheme forms call it)."
  (cond ((< v (- value-limit)) (- value-limit)) ((> v value-limit) value-limit) (else v)))

(define here (resolve-module '(evomotion codegen)))

(define scheme-forms
  ;; Per primitive, its Scheme form read once: (NAME . FORM).
  (map (lambda (row) (cons (car row) (call-with-input-string (cadddr row) read))) forms))

(define (form->closure form args)
  "The closure of the input vector computing the table's Scheme FORM, whose a, b and c are
the closures ARGS: (if T X Y) evaluates one branch, (F E ...) applies the procedure F of this
module's scope (clamp, +, sin, ...), any other symbol is that variable's value (div-epsilon)."
  (cond ((number? form) (lambda (in) form))
        ((memq form '(a b c)) (list-ref args (- 3 (length (memq form '(a b c))))))
        ((symbol? form) (let ((v (module-ref here form))) (lambda (in) v)))
        ((eq? (car form) 'if)
         (let ((t (form->closure (cadr form) args))
               (x (form->closure (caddr form) args))
               (y (form->closure (cadddr form) args)))
           (lambda (in) (if (t in) (x in) (y in)))))
        (else
         (let ((f (module-ref here (car form)))
               (xs (map (lambda (e) (form->closure e args)) (cdr form))))
           (case (length xs)
             ((1) (let ((x (car xs))) (lambda (in) (f (x in)))))
             ((2) (let ((x (car xs)) (y (cadr xs))) (lambda (in) (f (x in) (y in)))))
             (else (lambda (in) (apply f (map (lambda (x) (x in)) xs)))))))))

;; Every form's names are bound here, or the module does not load.
(for-each (lambda (row)
            (let check ((form (cdr row)))
              (cond ((pair? form)
                     (unless (eq? (car form) 'if) (module-ref here (car form)))
                     (for-each check (cdr form)))
                    ((and (symbol? form) (not (memq form '(a b c)))) (module-ref here form)))))
          scheme-forms)

(define (scheme-op op args)
  "The closure computing primitive OP over the closures ARGS (each of the input vector)."
  (form->closure (cdr (or (assq op scheme-forms)
                          (raise-usage-error "controller->procedure" "unknown primitive ~s" op)))
                 args))

(define (genome-closure nodes)
  "The closure of the input vector computing the genome whose postfix nodes are NODES."
  (let loop ((nodes nodes) (stack '()))
    (if (null? nodes)
        (car stack)
        (let ((n (car nodes)))
          (cond ((real? n) (let ((v (sanitized n))) (loop (cdr nodes) (cons (lambda (in) v) stack))))
                ((pair? n) (let ((slot (cdr n))) (loop (cdr nodes) (cons (lambda (in) (vector-ref in slot)) stack))))
                (else
                 (let ((arity (arity-of "controller->procedure" n)))
                   (loop (cdr nodes) (cons (scheme-op n (reverse (take stack arity))) (drop stack arity))))))))))

(define (controller->procedure controller)
  "A Scheme procedure of the inputs (a list or vector with one real per input of CONTROLLER's
operator set, as for genome-eval) returning the list of its DOF values, in controller-dofs
order: bit for bit the values genome-eval gives for each DOF genome. Made once; each call
costs no C++ call."
  (check-controller "controller->procedure" controller)
  (let* ((n (length (operator-set-inputs (controller-operators controller))))
         (closures (map (lambda (dof) (genome-closure (genome-nodes (controller-genome controller dof))))
                        (controller-dofs controller))))
    (lambda (inputs)
      (let ((values (cond ((vector? inputs) inputs)
                          ((list? inputs) (list->vector inputs))
                          (else (raise-usage-error "controller->procedure"
                                                   "the inputs must be a list or vector of reals, not ~s" inputs)))))
        (unless (= (vector-length values) n)
          (raise-usage-error "controller->procedure" "expected ~a input values (one per input of the controller's operator set), got ~a"
                             n (vector-length values)))
        (let ((in (make-vector n 0.0)))
          (do ((i 0 (+ i 1))) ((= i n))
            (let ((x (vector-ref values i)))
              (unless (real? x)
                (raise-usage-error "controller->procedure" "input ~a is not a real: ~s" i x))
              (vector-set! in i (sanitized (exact->inexact x)))))
          (map (lambda (f) (f in)) closures))))))
