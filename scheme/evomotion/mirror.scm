;;; (evomotion mirror): left-right mirror symmetry of controllers (docs/evolution.md,
;;; "Mirror symmetry").
;;;
;;; A figure whose left and right sides are mirror images across the plane x = 0 (the
;;; sideways axis) walks symmetrically when each left DOF does what its right twin does in the
;;; mirrored world. mirror-controller makes that so by rewriting: every left DOF's genome
;;; becomes its right twin's genome with each input replaced by what that input reads in the
;;; mirrored world, and the output negated where the DOF's angle flips. The result is an
;;; ordinary controller (every genome written out): it replays, simplifies, compiles
;;; (controller->c) and crosses like any other.
;;;
;;; Under the reflection x -> -x a world-frame angle about X (a pitch) keeps its sign and one
;;; about Y or Z (a yaw or a roll) flips; a joint's X, Y and Z Euler angles do the same. So:
;;;   - a DOF NAME-x keeps its sign, NAME-y and NAME-z flip (the output is negated);
;;;   - (pos x B), (com-stance x), (com-stance-vel x), (vel x), (com-offset x), (com-vel x),
;;;     (roll B), (yaw B), (angle y B), (angle z B) and (stance) flip, read on the mirror body;
;;;   - (pos y|z B), (pitch B), (angle x B), (contact B), the z and y readings above, time and
;;;     (state-time) keep their sign, read on the mirror body;
;;; where the mirror body or DOF of a name is the name with "left" and "right" exchanged.
;;; An input of any other kind cannot be mirrored: an error names it.
(define-module (evomotion mirror)
  #:use-module (evomotion primitives)
  #:use-module (evomotion errors)
  #:use-module (evomotion controllers)
  #:use-module (evomotion genomes)
  #:use-module (evomotion operators)
  #:use-module (srfi srfi-1)
  #:use-module (ice-9 format)
  #:export (mirror-controller
            mirror-pairs
            mirror-name))

(define (swap-side text)
  "TEXT with every \"left\" and \"right\" exchanged."
  (let loop ((i 0) (acc '()))
    (cond ((>= i (string-length text)) (string-concatenate-reverse acc))
          ((string-prefix? "left" (substring text i)) (loop (+ i 4) (cons "right" acc)))
          ((string-prefix? "right" (substring text i)) (loop (+ i 5) (cons "left" acc)))
          (else (loop (+ i 1) (cons (string (string-ref text i)) acc))))))

(define (mirror-name sym)
  "The symbol SYM with \"left\" and \"right\" exchanged: the mirror twin of a body or DOF name."
  (string->symbol (swap-side (symbol->string sym))))

(define (has-side? sym)
  (let ((s (symbol->string sym))) (or (string-contains s "left") (string-contains s "right"))))

(define (dof-flips? subr dof)
  "True if DOF's angle changes sign under the mirror: a name ending in -y or -z; #f for -x."
  (let ((s (symbol->string dof)))
    (cond ((string-suffix? "-x" s) #f)
          ((or (string-suffix? "-y" s) (string-suffix? "-z" s)) #t)
          (else (raise-usage-error subr "cannot mirror DOF ~a: its name does not end in -x, -y or -z (the axis)" dof)))))

(define (mirror-pairs subr dofs)
  "The (LEFT . RIGHT) DOF pairs among DOFS (symbols): each DOF whose name holds \"left\", with
its twin, which must be among DOFS. An error of SUBR when a twin is missing or no pair exists."
  (let ((pairs (filter-map (lambda (d)
                             (and (string-contains (symbol->string d) "left")
                                  (let ((twin (mirror-name d)))
                                    (unless (memq twin dofs)
                                      (raise-usage-error subr "cannot mirror DOF ~a: its twin ~a is not a DOF of the controller" d twin))
                                    (dof-flips? subr d)
                                    (cons d twin))))
                           dofs)))
    (when (null? pairs)
      (raise-usage-error subr "no DOF name holds \"left\" with a \"right\" twin: nothing to mirror in ~s" dofs))
    pairs))

(define (negate x)
  "-X for a constant X (0 stays 0), Y when X is (- 0 Y), else (- 0 X)."
  (cond ((number? x) (if (zero? x) x (- x)))
        ((and (pair? x) (eq? (car x) '-) (= (length x) 3) (eqv? (cadr x) 0)) (caddr x))
        (else (list '- 0 x))))

(define flipping-x-kinds '(pos vel com-offset com-vel com-stance com-stance-vel))

(define (mirror-input subr in)
  "What input IN (a list such as (pos x left_hip)) reads in the mirrored world, as an expression."
  (define (body-of form) (map (lambda (e) (if (symbol? e) (mirror-name e) e)) form))
  (let ((kind (car in)))
    (cond ((eq? kind 'stance) (negate in))
          ((eq? kind 'state-time) in)
          ((memq kind '(pitch contact)) (body-of in))
          ((memq kind '(roll yaw)) (negate (body-of in)))
          ((and (memq kind (cons 'angle flipping-x-kinds)) (pair? (cdr in)) (memq (cadr in) '(x y z)))
           (let ((m (body-of in)))
             (if (if (eq? kind 'angle) (memq (cadr in) '(y z)) (eq? (cadr in) 'x)) (negate m) m)))
          (else (raise-usage-error subr "cannot mirror the input ~s: mirror-controller knows (pos A B), (angle A B), (pitch B), (roll B), (yaw B), (contact B), (stance), (state-time), (com-stance A), (com-stance-vel A), (vel A), (com-offset A) and (com-vel A)" in)))))

(define (mirror-tree subr tree operators)
  "The expression TREE (over the operator names OPERATORS) read in the mirrored world."
  (cond ((eq? tree 'time) tree)
        ((symbol? tree) (raise-usage-error subr "cannot mirror the input ~a" tree))
        ((not (pair? tree)) tree)                           ; a constant
        ((memq (car tree) operators)
         (cons (car tree) (map (lambda (t) (mirror-tree subr t operators)) (cdr tree))))
        (else (mirror-input subr tree))))                   ; an input such as (pos x root)

(define (mirror-genome subr genome flips? ops)
  (let* ((tree (call-with-input-string (genome->string genome) read))
         (m (mirror-tree subr tree (operator-set-names ops))))
    (string->genome (with-output-to-string (lambda () (write (if flips? (negate m) m)))) ops)))

(define (mirror-controller controller)
  "CONTROLLER with each left DOF's genome replaced by its right twin's, mirrored across x = 0
(the module's commentary says how): a controller whose left side does in the mirrored world
what its right side does. The right DOFs and the DOFs of neither side are kept. Applying it
twice gives the same controller. An error names a DOF without a twin, a DOF without an axis
suffix, or an input that cannot be mirrored; the operator set must hold - (the negation is
(- 0 X))."
  (define subr "mirror-controller")
  (require-argument subr (controller? controller) "the argument must be a controller" controller)
  (let* ((dofs (controller-dofs controller))
         (pairs (mirror-pairs subr dofs))
         (ops (controller-operators controller)))
    (fold (lambda (pair c)
            (let ((flips? (dof-flips? subr (car pair))))
              (controller-set-genome c (car pair)
                                     (mirror-genome subr (controller-genome controller (cdr pair)) flips? ops))))
          controller pairs)))
