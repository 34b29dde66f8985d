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

(define (comment-text s)
  "S safe inside a C block comment."
  (let loop ((s s))
    (let ((i (string-contains s "*/")))
      (if i (loop (string-append (substring s 0 (+ i 1)) " " (substring s (+ i 1)))) s))))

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
  "The static helper functions of a generated file, named PREFIX_*."
  (format #f "static inline double ~a_clamp(double v) { return v < -1e12 ? -1e12 : (v > 1e12 ? 1e12 : v); }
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
          (cond ((real? n) (loop (cdr nodes) (cons (c-double (sanitized n)) stack) k))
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
 * inputs:~%" (comment-text name) (comment-text (symbol->string (controller-creature controller)))
                  name (length inputs) (length dofs))
          (for-each (lambda (i in) (format port " *   [~a] ~a~%" i (comment-text in))) (iota (length inputs)) inputs)
          (format port " * outputs:~%")
          (for-each (lambda (i d) (format port " *   [~a] ~a~%" i (comment-text (symbol->string d)))) (iota (length dofs)) dofs)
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
                        (format port "  { /* ~a: ~a nodes */~%" (comment-text (symbol->string dof)) (length nodes))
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
