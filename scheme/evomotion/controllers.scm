;;; (evomotion controllers): controllers (one genome per named DOF, one operator set, a
;;; creature name and metadata) and their .gp files (docs/gp-format.md).
;;;
;;; Controllers are immutable values: controller-set-genome returns a new controller.
;;; Metadata is an alist ((KEY . VALUE) ...) with symbol keys; VALUE is a number, a symbol,
;;; or a list of them for several values: (fitness . 3.21), (parents 12 40).
(define-module (evomotion controllers)
  #:use-module (evomotion primitives)
  #:use-module (evomotion errors)
  #:use-module (evomotion operators)
  #:use-module (evomotion metadata)
  #:use-module ((oop goops) #:select (define-method))
  #:export (make-controller
            controller?
            read-controller
            write-controller
            controller->string
            controller-genome
            controller-eval-rows
            controller-abs-error
            controller-set-genome
            controller-constants
            controller-with-constants
            controller-dofs
            controller-meta
            controller-hash
            controllers-distinct-count
            controller-creature
            controller-operators
            controller=?)
  #:re-export (<controller>))

(define*/checked (make-controller dofs+genomes #:key (creature #f) (meta '()))
  "A controller from an alist ((DOF-NAME . GENOME) ...), DOF names being symbols, for the
creature named #:creature, with metadata #:meta. All genomes must share one operator set.
Each DOF name must be one a .gp file can hold (docs/gp-format.md, \"The name rule\"); for a
registered creature the DOFs must be exactly its DOFs, in its order ('expression takes any).
Without #:creature it is the registered creature with these DOFs ('sims first), and an error
when none has them."
  (unless (and (list? dofs+genomes) (and-map pair? dofs+genomes))
    (throw 'wrong-type-arg "make-controller" "Wrong type argument in position ~A (expecting ~A): ~S"
           (list 1 "alist ((DOF . GENOME) ...)" dofs+genomes) (list dofs+genomes)))
  (%make-controller (map car dofs+genomes) (map cdr dofs+genomes) creature
                    (meta->texts "make-controller" meta)))

(define (controller? obj)
  "True if OBJ is a controller."
  (%controller? obj))

(define*/checked (read-controller file #:key (inputs #f) (creature #f))
  "Read the .gp controller FILE. Its (creature NAME) form names the input slots: by default
they come from creature-inputs; #:inputs may instead be a list of input names, or a procedure
from the creature name (a symbol) to such a list. #:creature, a creature (sims-creature,
bvh->creature; registered or not), gives the inputs instead, and the file's DOFs are checked
against that creature's. The DOFs are checked, too, when the file names a registered creature:
an unknown, missing or out-of-order DOF is an evomotion-parse-error at its place in the file.
Bad text raises an evomotion-parse-error with the file, line and column. A file evolve wrote
records its fitness with a hash of the genomes it scored, (genomes-hash H): if the genomes no
longer match it (edited by hand), read-controller warns and drops the stale fitness."
  (require-argument "read-controller" (or (not creature) (%creature? creature))
                    "#:creature must be #f or a creature (sims-creature, bvh->creature)" creature)
  (when (and creature inputs)
    (raise-usage-error "read-controller" "give #:inputs or #:creature, not both (#:creature gives the inputs)"))
  (check-recorded-fitness
   file
   (%read-controller file
                    (cond (creature (map input->string (%creature-inputs creature)))
                          ((not inputs) #f)
                          ((procedure? inputs)
                           (lambda (creature)
                             (let ((names (inputs creature)))
                               (unless (list? names)
                                 (raise-usage-error "read-controller"
                                                    "the #:inputs procedure must return a list of input names, not ~s"
                                                    names))
                               (map input->string names))))
                          ((list? inputs) (map input->string inputs))
                          (else (throw 'wrong-type-arg "read-controller"
                                       "Wrong type argument in position ~A (expecting ~A): ~S"
                                       (list "#:inputs" "list or procedure" inputs) (list inputs))))
                    (and creature (%creature-dofs creature)))))

(define (check-recorded-fitness file controller)
  "CONTROLLER, read from FILE; if its metadata records the (fitness F) evolve scored for it
with the (genomes-hash H) of the genomes it scored, and its genomes now hash otherwise (the
file was edited), a warning saying so on the warning port and the controller without the
stale fitness (as controller-set-genome drops it)."
  (let* ((meta (%controller-meta controller))
         (hash (assoc "genomes-hash" meta))
         (fitness (assoc "fitness" meta)))
    (if (and hash fitness (not (equal? (cdr hash) (number->string (%controller-hash controller)))))
        (begin
          (format (current-warning-port)
                  "read-controller: ~a: its genomes are not those its recorded fitness ~a was scored for (edited since evolve wrote it?); that fitness is dropped: (evaluate C) scores them~%"
                  file (cdr fitness))
          (%controller-with-meta controller
                                 (filter (lambda (e) (not (member (car e) '("fitness" "genomes-hash")))) meta)))
        controller)))

(define*/checked (write-controller controller file #:key (meta '()))
  "Write CONTROLLER to FILE as canonical .gp text, atomically (a temporary file, fsync'd and
renamed: FILE is never left half written). #:meta entries are added to the controller's own
metadata, replacing entries with the same key."
  (%write-controller controller file
                     (merge-meta (%controller-meta controller) (meta->texts "write-controller" meta))))

(define*/checked (controller->string controller #:key (meta '()))
  "The canonical .gp text of CONTROLLER, with #:meta merged as for write-controller."
  (%controller->string controller
                       (merge-meta (%controller-meta controller) (meta->texts "controller->string" meta))))

(define (controller-genome controller dof)
  "The genome of DOF (a symbol) in CONTROLLER."
  (%controller-genome controller dof))

(define (controller-eval-rows controller dof rows)
  "An f64vector (SRFI 4) of the values of CONTROLLER's genome for DOF (a symbol) on each row of
ROWS, a list or vector of input lists or vectors or fitness cases (make-fitness-cases): bit
for bit what
(genome-eval-rows (controller-genome CONTROLLER DOF) ROWS) returns, without making a genome
object per call. For the fitness functions of expression tasks (bench/quartic.scm)."
  (%controller-eval-rows controller dof rows))

(define*/checked (controller-abs-error controller dof cases #:key (hit 0))
  "Two values for the genome of DOF (a symbol) in CONTROLLER on the fitness CASES, which must
have targets (make-fitness-cases #:targets): the sum of the absolute errors |value - target|
over the rows, added in row order from 0.0, and the number of rows whose absolute error is
at most #:hit (Koza's hits). The values are those controller-eval-rows gives, and the sum is
bit for bit the one a Scheme loop adding (abs (- value target)) row by row computes, so
minus it is Koza's standardised fitness:
  (call-with-values (lambda () (controller-abs-error c 'f cases #:hit 0.01))
    (lambda (error hits) (- error)))"
  (%controller-abs-error controller dof cases hit))

(define (controller-set-genome controller dof genome)
  "A new controller: CONTROLLER with GENOME for DOF. GENOME must use the controller's input
names and only its primitives. The metadata is kept except the fitness, which was scored for
the old genome."
  (%controller-set-genome controller dof genome))

;;; The constant order: DOF by DOF (controller-dofs's order) and, within a genome, in postfix
;;; order, which is the order the constants appear in the genome's text, left to right
;;; (docs/tuning-constants.md). Constant tuning (tune) reads and writes them in this order.

(define (controller-constants controller)
  "The numeric constants of CONTROLLER's genomes, a list of reals in the constant order: DOF by
DOF, in controller-dofs's order, and within a genome as they appear in its text, left to
right. A constant that occurs twice in the text is two entries."
  (require-argument "controller-constants" (controller? controller) "the argument must be a controller" controller)
  (vector->list (%controller-constants controller)))

(define (controller-with-constants controller values)
  "A new controller: CONTROLLER with its constants replaced by VALUES (a list or vector of
reals, one per constant, in controller-constants's order), its structure unchanged. Each value
must be finite and at most 1e12 in magnitude (what a .gp file holds). The metadata is kept
except the fitness, which was scored for the old constants."
  (require-argument "controller-with-constants" (controller? controller) "the first argument must be a controller" controller)
  (%controller-with-constants controller values))

(define (controller-dofs controller)
  "The DOF names of CONTROLLER, as symbols, in order."
  (%controller-dofs controller))

(define (controller-meta controller)
  "The metadata of CONTROLLER: ((KEY . VALUE) ...), in file order. A value whose text Scheme
cannot read (a hand-written .gp file) is returned as its text, a string."
  (require-argument "controller-meta" (controller? controller) "the argument must be a controller" controller)
  (map (lambda (entry)
         (cons (string->symbol (car entry))
               (catch #t (lambda () (text->meta-value (cdr entry))) (lambda args (cdr entry)))))
       (%controller-meta controller)))

(define (controller-hash controller)
  "A structural hash of CONTROLLER's DOF names and genomes: an exact integer."
  (%controller-hash controller))

(define (controllers-distinct-count controllers)
  "The number of distinct controller-hash values among the vector CONTROLLERS (a population):
what counting them in a hash table gives, in one call (evolve's distinct statistic)."
  (%controllers-distinct-count controllers))

(define (controller-creature controller)
  "The creature name of CONTROLLER, a symbol."
  (%controller-creature controller))

(define (controller-operators controller)
  "The operator set of CONTROLLER's genomes."
  (%controller-operators controller))

(define (controller=? a b)
  "True if controllers A and B have the same creature, operator set, DOFs and genomes
(metadata aside)."
  (%controller=? a b))

(define-method (write (controller <controller>) port)
  "Write CONTROLLER as #<controller CREATURE DOF...>."
  (format port "#<controller ~a ~a>" (%controller-creature controller) (%controller-dofs controller)))
