;;; (evomotion genomes): genomes, one S-expression program over an operator set.
;;;
;;; A genome keeps the operator set it was read or made with, so printing and evaluation
;;; know its input names. Genomes are immutable: every operation returns a new genome.
;;; Randomness comes only from #:seed (a non-negative integer): the same seed gives the same
;;; result on every run and machine.
(define-module (evomotion genomes)
  #:use-module (evomotion primitives)
  #:use-module (evomotion errors)
  #:use-module (evomotion operators)
  #:use-module ((srfi srfi-1) #:select (every list-index))
  #:use-module ((oop goops) #:select (define-method))
  #:export (string->genome
            genome->string
            genome?
            genome-size
            genome-depth
            genome-operators
            genome-eval
            genome-eval-rows
            make-fitness-cases
            fitness-cases?
            fitness-cases-count
            genome-simplify
            genome-intron-share
            genome-hash
            genome=?
            random-genome
            genome-crossover
            genome-mutate)
  #:re-export (<genome> <fitness-cases>))

(define* (string->genome text #:optional (ops default-operators))
  "Read the genome in TEXT (one S-expression, e.g. \"(* (abs (pos y root)) 2)\") over the
operator set OPS (default default-operators, walk-task's). Bad text raises an evomotion-parse-error
whose line and column (see parse-error-line, parse-error-column) point into TEXT."
  (%string->genome text ops))

(define (genome->string genome)
  "The canonical S-expression text of GENOME."
  (%genome->string genome))

(define (genome? obj)
  "True if OBJ is a genome."
  (%genome? obj))

(define (genome-size genome)
  "The number of nodes of GENOME."
  (%genome-size genome))

(define (genome-depth genome)
  "The depth of GENOME; a single terminal has depth 1."
  (%genome-depth genome))

(define (genome-operators genome)
  "The operator set GENOME was read or made with."
  (%genome-operators genome))

(define (input-alist? inputs)
  "True if INPUTS is a non-empty list of (NAME . VALUE) pairs."
  (and (pair? inputs) (list? inputs) (every pair? inputs)))

(define (inputs-by-name genome alist)
  "The input vector for GENOME from ALIST ((NAME . VALUE) ...): each named slot gets its
VALUE, every other slot 0."
  (let* ((names (%operator-set-inputs (%genome-operators genome)))
         (values (make-vector (length names) 0)))
    (let loop ((entries alist) (seen '()))
      (unless (null? entries)
        (let* ((entry (car entries))
               (name (false-if-exception (input->string (car entry))))
               (slot (and name (list-index (lambda (n) (string=? n name)) names))))
          (unless slot
            (raise-usage-error "genome-eval" "~s is not an input of the genome's operator set; its inputs: ~a"
                               (car entry) (if (null? names) "none" (string-join names " "))))
          (when (member name seen) (raise-usage-error "genome-eval" "input ~a is given twice" name))
          (unless (real? (cdr entry))
            (raise-usage-error "genome-eval" "the value of input ~a must be a real number, not ~s" name (cdr entry)))
          (vector-set! values slot (cdr entry))
          (loop (cdr entries) (cons name seen)))))
    values))

(define* (genome-eval genome #:optional (inputs '()))
  "The value of GENOME on INPUTS: a list or vector with one number per input slot of the
genome's operator set (in the order of operator-set-inputs), or an alist of input names and
values such as '((time . 0.5) ((pos y root) . 1)), the inputs it does not name 0. Without
INPUTS (or with '()) every input is 0. The result is always finite: division is protected and
every value is clamped."
  (%genome-eval genome
                (cond ((not (genome? genome)) inputs)  ; the primitive names the wrong argument
                      ((and (null? inputs) (pair? (%operator-set-inputs (%genome-operators genome))))
                       (make-vector (length (%operator-set-inputs (%genome-operators genome))) 0))
                      ((input-alist? inputs) (inputs-by-name genome inputs))
                      (else inputs))))

(define (genome-eval-rows genome rows)
  "An f64vector (SRFI 4) of GENOME's values on each row of ROWS, a list or vector of input
lists or vectors (each as for genome-eval), or fitness cases (make-fitness-cases):
(genome-eval-rows g '((1) (2))) holds
(genome-eval g '(1)) and (genome-eval g '(2)), computed in one call, for fitness cases
(bench/quartic.scm)."
  (%genome-eval-rows genome rows))

(define*/checked (make-fitness-cases rows #:key (targets #f))
  "Fitness cases: ROWS (a non-empty list or vector of input lists or vectors, all of one
length, each as for genome-eval) checked and converted once, with #:targets (a list or vector
of reals, one per row) if given. Pass the result as ROWS to genome-eval-rows and
controller-eval-rows (the same values as for the Scheme rows, without converting them per
call), and to controller-abs-error, which needs the targets. Create it once, outside the
fitness function (bench/quartic.scm)."
  (%make-fitness-cases rows targets))

(define (fitness-cases? obj)
  "True if OBJ is a fitness-cases object (make-fitness-cases)."
  (%fitness-cases? obj))

(define (fitness-cases-count cases)
  "The number of rows of the fitness cases CASES."
  (%fitness-cases-count cases))

(define (genome-simplify genome)
  "A simplified copy of GENOME: constant subtrees folded and identities removed. It evaluates
to exactly the same value as GENOME on every input. See also genome-intron-share."
  (%genome-simplify genome))

(define (genome-intron-share genome)
  "The share of GENOME's nodes that simplification removes (0 to 1): its introns."
  (%genome-intron-share genome))

(define (genome-hash genome)
  "A structural hash of GENOME: an exact integer, stable across runs and machines."
  (%genome-hash genome))

(define (genome=? a b)
  "True if genomes A and B have the same structure over the same input names."
  (%genome=? a b))

(define*/checked (random-genome ops #:key (seed 0) (method 'ramped) (limit-type 'depth) (limit 6) (index #f))
  "A random genome over operator set OPS, drawn from the stream of #:seed.
#:method is 'grow (any node until the limit), 'full (functions until the limit) or 'ramped
(ramped half-and-half over limits 2..#:limit; #:index picks the ramp step and grow or full,
drawn from the seed when #f). #:limit-type 'size limits nodes, 'depth limits depth; the
genome never exceeds #:limit."
  (%random-genome ops seed method limit-type limit index))

(define*/checked (genome-crossover a b #:key (seed 0) (internal-bias 0.9))
  "Subtree crossover of genomes A and B: returns two values, A with a subtree of B swapped in
and B with the subtree of A. #:internal-bias is the chance of picking a function node where
there is one (Koza's 90%). A and B must have the same input names."
  (%genome-crossover a b seed internal-bias))

(define*/checked (genome-mutate genome #:key (seed 0) (kind 'point) (max-subtree 15))
  "A mutated copy of GENOME. #:kind 'point changes one node (a function to another of the same
arity, a constant perturbed or redrawn, an input to another input); 'subtree replaces a random
subtree by a grown one of at most #:max-subtree nodes."
  (%genome-mutate genome seed kind max-subtree))

(define-method (write (genome <genome>) port)
  "Write GENOME as #<genome TEXT>, TEXT cut after 60 characters."
  (let ((text (%genome->string genome)))
    (format port "#<genome ~a>"
            (if (> (string-length text) 60) (string-append (substring text 0 57) "...") text))))
