;;; (evomotion operators): operator sets (primitives, input names, constant range) and the
;;; creatures' input names.
;;;
;;; An input name is a symbol such as `time' or a list such as `(pos y root)'; the C++ side
;;; keeps its canonical text, "(pos y root)".
(define-module (evomotion operators)
  #:use-module (evomotion primitives)
  #:use-module (evomotion errors)
  #:use-module (srfi srfi-1)
  #:use-module ((oop goops) #:select (define-method))
  #:export (operator-set
            operator-set?
            operator-set-names
            operator-set-inputs
            operator-set-constants
            operator-set=?
            thesis-operators
            default-operators
            known-operators
            creature-inputs
            known-creatures
            input->string
            string->input)
  #:re-export (<operator-set>))

(define (input->string input)
  "The canonical text of INPUT, an input name: a symbol (time), a list ((pos y root)) or
a string already in canonical form."
  (cond ((string? input) input)
        ((symbol? input) (symbol->string input))
        ((pair? input) (call-with-output-string (lambda (port) (display input port))))
        (else (throw 'wrong-type-arg "input->string"
                     "Wrong type argument in position ~A (expecting ~A): ~S"
                     (list 1 "input name (symbol, list or string)" input) (list input)))))

(define (string->input text)
  "The input name (a symbol or a list) whose canonical text is TEXT."
  (require-argument "string->input" (string? text) "the argument must be a string" text)
  (let* ((port (open-input-string text))
         (datum (catch #t (lambda () (read port)) (lambda args #f)))
         (rest (and datum (catch #t (lambda () (read port)) (lambda args #f)))))
    (unless (and (or (symbol? datum) (and (pair? datum) (list? datum))) (eof-object? rest))
      (raise-usage-error "string->input" "~s is not the text of one input name (a symbol such as time, or a list such as (pos y root))"
                         text))
    datum))

(define*/checked (operator-set names #:key (constants '(-5 5)) (inputs '()))
  "An operator set of the primitives NAMES (symbols, e.g. '(+ - * / abs iflz > <)), with
ephemeral constants drawn from #:constants (LOW HIGH) and the input slots #:inputs, a list
of input names such as '(time (pos x root)). An unknown primitive name raises an
evomotion-usage-error listing the known ones."
  (unless (and (list? constants) (= (length constants) 2))
    (throw 'wrong-type-arg "operator-set" "Wrong type argument in position ~A (expecting ~A): ~S"
           (list "#:constants" "(LOW HIGH)" constants) (list constants)))
  (%operator-set names (map input->string inputs) (first constants) (second constants)))

(define (operator-set? obj)
  "True if OBJ is an operator set."
  (%operator-set? obj))

(define (operator-set-names ops)
  "The primitive names of operator set OPS, as symbols, in order."
  (%operator-set-names ops))

(define (operator-set-inputs ops)
  "The input names of operator set OPS (symbols and lists), in slot order."
  (map string->input (%operator-set-inputs ops)))

(define (operator-set-constants ops)
  "The constant range (LOW HIGH) of operator set OPS."
  (%operator-set-constants ops))

(define (operator-set=? a b)
  "True if operator sets A and B have the same primitives, inputs and constant range (which
inputs generation draws, a task's #:withheld, is not compared)."
  (%operator-set=? a b))

(define (known-operators)
  "Every primitive name the interpreter knows, as symbols."
  (%known-operators))

(define (creature-inputs creature)
  "The input names (symbols and lists) a creature offers its controllers, by creature name,
e.g. (creature-inputs 'sims). An unknown name raises an evomotion-usage-error."
  (map string->input (%creature-inputs creature)))

(define (known-creatures)
  "The creature names creature-inputs knows, as symbols."
  (%known-creatures))

;; The thesis's operator set, the six nodes it ran (4.0.4.1, appendix D): + - * / abs iflz,
;; constants in [-5, 5] (4.0.4.1), over the Sims creature's inputs. (interp's
;; thesis_operators() is appendix E's complete coded set, with > and <.)
(define thesis-operators (operator-set '(+ - * / abs iflz) #:inputs (%creature-inputs "sims")))

;; evomotion's default operator set, walk-task's and balance-task's: the thesis's plus sin and
;; cos (docs/tuning.md, its first table), constants in [-5, 5], over the Sims creature's inputs.
(define default-operators
  (operator-set '(+ - * / abs iflz > < sin cos) #:inputs (%creature-inputs "sims")))

(define-method (write (ops <operator-set>) port)
  "Write OPS as #<operator-set + - ..., N inputs>."
  (format port "#<operator-set ~a>" (%operator-set-summary ops)))
