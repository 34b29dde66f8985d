;;; (evomotion fitness): fitness functions and style points.
;;;
;;; A fitness function is a procedure (lambda (run phase) ...) returning a real number, higher
;;; is better. Style points (Gritz's name for soft penalties) are a list of named procedures
;;; ((NAME . (lambda (run) PENALTY)) ...); evolve adds PHASE times their sum to the fitness, so
;;; they are phased in over the run, and records each term per generation. The phase comes
;;; from the task's phase procedure (lambda (generation generations) ...), by default
;;; gritz-phase, equation 4.2.
;;;
;;; Appendix A's function is split the same way: thesis-base-fitness (the distance) plus
;;; thesis-style-points (failure, height, axis, direction, early exit), and equals
;;; thesis-fitness for every run and phase. default-style-points, which walk-task and
;;; balance-task use, are the same terms with one fix (docs/tuning.md): the height term is a
;;; penalty only, never a bonus.
(define-module (evomotion fitness)
  #:use-module ((evomotion errors) #:select (condition-text raise-usage-error))
  #:use-module (evomotion primitives)
  #:use-module (evomotion runs)
  #:use-module ((srfi srfi-1) #:select (find))
  #:use-module ((srfi srfi-11) #:select (let-values))
  #:export (map-range
            gritz-phase
            constant-phase
            thesis-fitness
            thesis-base-fitness
            thesis-style-points
            thesis-terms
            default-terms
            default-style-points
            default-fitness
            score
            score-named
            sort-fitness))

(define (map-range value in-high in-low out-high out-low)
  "The thesis's UTIL::mapValues: the linear map taking IN-LOW to OUT-LOW and IN-HIGH to
OUT-HIGH, applied to VALUE (not clamped: values outside the input range map outside the
output range). E.g. (map-range 10 20 0 4 0) is 2."
  (+ out-low (* (- value in-low) (/ (- out-high out-low) (- in-high in-low)))))

(define (gritz-phase generation generations)
  "Gritz's phase factor (equation 4.2): (sqrt (/ GENERATION GENERATIONS)), GENERATION
counting from 0 and GENERATIONS the run's total, so style points weigh 0 in generation 0 and
almost 1 in the last. 1 when GENERATIONS is 0."
  (unless (and (real? generation) (real? generations))
    (throw 'wrong-type-arg "gritz-phase" "Wrong type argument in position ~A (expecting ~A): ~S"
           (list (if (real? generation) 2 1) "real" (if (real? generation) generations generation))
           (list generation generations)))
  (unless (and (not (nan? generation)) (not (inf? generation)) (>= generation 0))
    (raise-usage-error "gritz-phase" "the generation must be a finite real >= 0 (counting from 0), not ~s" generation))
  (when (or (nan? generations) (inf? generations))
    (raise-usage-error "gritz-phase" "the generations must be a finite real, not ~s" generations))
  (if (<= generations 0)
      1.0
      (sqrt (exact->inexact (/ generation generations)))))

(define (constant-phase value)
  "A phase procedure that always gives VALUE (e.g. (constant-phase 1) for full style points
from the first generation)."
  (lambda (generation generations) value))

(define (relative run position)
  "POSITION (a vector) minus the run's scene offset, as a list (X Y Z): positions as if the
figure had started on the plane y = 0 (the beam task lifts it)."
  (let ((offset (run-scene-offset run)))
    (map (lambda (i) (- (vector-ref position i) (vector-ref offset i))) '(0 1 2))))

(define (thesis-terms run)
  "Appendix A's penalties for RUN as an alist of negative numbers (or 0):
  failed      -5 for a failed run, else 0
  height      -(map-range maxY characterHeight+1 characterHeight 1 0)
  axis        -|(map-range maxX 20 -20 1 -1)|
  direction   -(map-range fdir 1 -1 0 1), fdir the run's min-forward
  early-exit  -(1 - steps/maxSteps)
For a failed run only `failed' counts (the others are 0), as in appendix A. Positions are
relative to the scene offset."
  (if (run-failed? run)
      '((failed . -5) (height . 0) (axis . 0) (direction . 0) (early-exit . 0))
      (let* ((max (relative run (run-max-position run)))
             (max-x (car max))
             (max-y (cadr max))
             (h (run-body-height run))
             (height (map-range max-y (+ h 1) h 1 0))
             (axis (abs (map-range max-x 20 -20 1 -1)))
             (direction (map-range (run-min-forward run) 1 -1 0 1))
             (early-exit (- 1 (/ (exact->inexact (run-steps run)) (run-max-steps run)))))
        `((failed . 0) (height . ,(- height)) (axis . ,(- axis))
          (direction . ,(- direction)) (early-exit . ,(- early-exit))))))

(define (thesis-base-fitness run phase)
  "Appendix A's base fitness: the root's final Z (relative to the scene offset) mapped from
[0, 20] to [0, 4]; with the task setting score-by 'target, 5.4's distance to the target
instead: the root's final distance to the task's target mapped from [20, 0] to [0, 4] (4 at
the target, 0 at 20 m from it). 0 for a failed run. PHASE is not used."
  (cond ((run-failed? run) 0)
        ((eq? (run-score-by run) 'target) (map-range (run-final-target-distance run) 0 20 4 0))
        (else (map-range (list-ref (relative run (run-final-position run)) 2) 20 0 4 0))))

(define thesis-style-points
  ;; Appendix A's penalties as style points: ((NAME . (lambda (run) PENALTY)) ...).
  (map (lambda (name) (cons name (lambda (run) (assq-ref (thesis-terms run) name))))
       '(failed height axis direction early-exit)))

(define (thesis-fitness run phase)
  "Appendix A's fitness function in one: (thesis-base-fitness RUN PHASE) plus PHASE times the
sum of the thesis-terms of RUN. A failed run scores -5 * PHASE."
  (+ (thesis-base-fitness run phase)
     (* phase (apply + (map cdr (thesis-terms run))))))

(define (score fitness style-points run phase)
  "Scores RUN: returns two values, (FITNESS RUN PHASE) plus PHASE times the sum of the style
points' penalties, and the alist ((NAME . PENALTY) ...) of the raw (unphased) penalties.
A fitness or penalty that is not a real number is returned as it is (evolve counts it as
the worst), never added to: whatever the style points, a non-number stays a non-number.
A run of several starts (the task setting starts, run-starts) scores the mean over its starts
of each start's score, and each penalty is the mean of the starts' (the first start's
non-number, if some start has one)."
  (let ((starts (if (%run? run) (%run-starts run) '())))  ; an expression task's RUN is no run record
    (if (null? starts)
        (score-start fitness style-points run phase)
        (let loop ((rest starts) (sum 0) (sums #f))
          (if (null? rest)
              (let ((k (length starts)))
                (values (/ sum k) (map (lambda (term) (cons (car term) (/ (cdr term) k))) (or sums '()))))
              (let-values (((f terms) (score-start fitness style-points (car rest) phase)))
                (if (real? f)
                    (loop (cdr rest) (+ sum f)
                          (if sums (map (lambda (a b) (cons (car a) (+ (cdr a) (cdr b)))) sums terms) terms))
                    (values f terms))))))))

(define (score-start fitness style-points run phase)
  "score of one start's RUN."
  (let ((base (fitness run phase)))
    (if (or (null? style-points) (not (real? base)))
        (values base '())
        (let* ((terms (map (lambda (sp) (cons (car sp) ((cdr sp) run))) style-points))
               (bad (find (lambda (term) (not (real? (cdr term)))) terms)))
          (if bad
              (values (cdr bad) terms)
              (values (+ base (* phase (apply + (map cdr terms)))) terms))))))

(define (score-named subr what fitness style-points run phase)
  "score, for the public procedure SUBR (a string) scoring WHAT (e.g. \"the controller of
run/best.gp\"): an error that FITNESS or a style point raises becomes an evomotion-error of
SUBR saying so, \"the fitness function failed on WHAT: MESSAGE\" (exit stays exit)."
  (catch #t
    (lambda () (score fitness style-points run phase))
    (lambda (key . args)
      (when (eq? key 'quit) (apply throw key args))
      (throw 'evomotion-error subr "~A"
             (list (format #f "the fitness function failed on ~a: ~a" what
                           (condition-text (cons key args))))
             #f))))

(define (sort-fitness values)
  "The list VALUES of finite inexact reals (fitness values) sorted ascending: exactly
(sort VALUES <), equal values in their original order, but in C++ rather than with one Scheme
call of < per comparison (evolve's median)."
  (%sort-fitness values))

(define (default-terms run)
  "thesis-terms of RUN with two changes (docs/tuning.md, \"Fitness\"). A run that crossed
the beam (exit reason crossed) finished its task, so its early exit costs nothing. The height
term is at most 0. Appendix A maps the root's maximum height from [characterHeight, characterHeight + 1]
to a penalty in [0, 1]; the thesis dropped its creature from characterHeight, but ours starts
resting on the plane (root centre at half the body height), so taken literally the term turns
into a bonus of up to 1 for staying low. Here it only penalises rising above characterHeight."
  (let ((crossed (eq? (run-exit-reason run) 'crossed)))
    (map (lambda (term)
           (case (car term)
             ((height) (cons 'height (min 0 (cdr term))))
             ((early-exit) (if crossed '(early-exit . 0) term))
             (else term)))
         (thesis-terms run))))

(define default-style-points
  ;; The style points of walk-task and balance-task: default-terms as
  ;; ((NAME . (lambda (run) PENALTY)) ...), named as in thesis-style-points.
  (map (lambda (name) (cons name (lambda (run) (assq-ref (default-terms run) name))))
       '(failed height axis direction early-exit)))

(define (default-fitness run phase)
  "thesis-base-fitness plus PHASE times the sum of the default-terms of RUN: what evolve
scores for walk-task and balance-task, in one procedure."
  (+ (thesis-base-fitness run phase)
     (* phase (apply + (map cdr (default-terms run))))))
