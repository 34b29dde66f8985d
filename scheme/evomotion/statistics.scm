;;; (evomotion statistics): the statistics of a scored generation (its history entry) and the
;;; history as stats.tsv. (evomotion evolve) re-exports the public names.
(define-module (evomotion statistics)
  #:use-module (evomotion primitives)
  #:use-module (evomotion errors)
  #:use-module (evomotion genomes)
  #:use-module (evomotion controllers)
  #:use-module (evomotion runs)
  #:use-module (evomotion fitness)
  #:use-module (srfi srfi-1)
  #:use-module (srfi srfi-11)
  #:export (valid-fitness?
            best-index
            generation-entry
            controller-intron-share
            history->tsv
            history-entry?
            write-stats))

(define (valid-fitness? f)
  "True for a finite real."
  (and (real? f) (not (nan? f)) (not (inf? f))))

(define (median sorted)
  "The median of the sorted list SORTED (0 when empty)."
  (let ((n (length sorted)))
    (cond ((zero? n) 0.0)
          ((odd? n) (list-ref sorted (quotient n 2)))
          (else (/ (+ (list-ref sorted (- (quotient n 2) 1)) (list-ref sorted (quotient n 2))) 2)))))

(define (best-index fitness)
  "The index of the highest valid fitness in the vector FITNESS (the first on ties); 0 if none
is valid."
  (let loop ((i 0) (best #f))
    (if (= i (vector-length fitness))
        (or best 0)
        (let ((f (vector-ref fitness i)))
          (loop (+ i 1)
                (if (and (valid-fitness? f) (or (not best) (> f (vector-ref fitness best)))) i best))))))

(define (distinct-count population)
  "The number of structurally distinct controllers in POPULATION (by controller-hash)."
  (controllers-distinct-count population))

(define (controller-intron-share controller)
  "The share of CONTROLLER's nodes, over all its genomes, that genome-simplify removes (0 to 1)."
  (let* ((genomes (map (lambda (dof) (controller-genome controller dof)) (controller-dofs controller)))
         (size (apply + (map genome-size genomes)))
         (kept (apply + (map (lambda (g) (genome-size (genome-simplify g))) genomes))))
    (if (zero? size) 0.0 (exact->inexact (/ (- size kept) size)))))

(define (best-run-columns run)
  "The history columns about the best's run RUN: distance (the root's displacement along +Z
in metres, relative to the scene), body-lengths (that distance over the root body's height,
appendix A's characterHeight) and steps; none for an expression task (RUN is not a run
record)."
  (if (not (run-record? run))
      '()
      (let ((d (- (vector-ref (run-final-position run) 2) (vector-ref (run-start-position run) 2))))
        `((distance . ,d)
          (body-lengths . ,(if (zero? (run-body-height run)) 0.0 (/ d (run-body-height run))))
          (steps . ,(run-steps run))))))

(define (oversized-count origins)
  "The children in ORIGINS (the vector %breed returned, or #f for a first generation) whose
oversized genomes the oversize policy repaired: under 'koza-child, the copies of a parent."
  (if origins
      (let loop ((i 0) (k 0))
        (if (= i (vector-length origins))
            k
            (let ((o (vector-ref origins i)))
              (loop (+ i 1) (if (or (> (vector-ref o 5) 0) (> (vector-ref o 6) 0)) (+ k 1) k)))))
      0))

(define (total-size population)
  "The node count of the controllers of the vector POPULATION, summed."
  (let loop ((i 0) (total 0))
    (if (= i (vector-length population))
        total
        (loop (+ i 1) (+ total (%controller-size (vector-ref population i)))))))

(define (mean-median fitness)
  "Three values: the number of valid entries of the vector FITNESS, their mean and their
median (0.0 and 0.0 when none is valid): in C++ (%fitness-mean-median) when the valid entries
are flonums, the same values as the sorted list's sum, quotient and middle in Scheme."
  (call-with-values (lambda () (%fitness-mean-median fitness))
    (case-lambda
      ((n mean median) (values n mean median))
      ((none)
       (let* ((valid (sort-fitness (valid-values fitness))) (n (length valid)))
         (values n (if (zero? n) 0.0 (/ (apply + valid) n)) (exact->inexact (median valid))))))))

(define (valid-values fitness)
  "The valid entries of the vector FITNESS, in order: (filter valid-fitness? (vector->list
FITNESS)) without core filter's call from C into Scheme per entry."
  (let loop ((i (- (vector-length fitness) 1)) (acc '()))
    (if (< i 0)
        acc
        (let ((f (vector-ref fitness i)))
          (loop (- i 1) (if (valid-fitness? f) (cons f acc) acc))))))

(define* (generation-entry generation population fitness terms phase invalid limit records #:optional origins)
  "The history entry of one generation, bred under the size or depth LIMIT; RECORDS are the
generation's run records (the best's distance and steps are kept); ORIGINS what %breed said of
its children (#f: none were bred), of which the entry counts the oversized."
  (let*-values (((n mean median) (mean-median fitness))
                ((best) (best-index fitness)))
    `((generation . ,generation)
      (best . ,(if (zero? n) -inf.0 (vector-ref fitness best)))
      (mean . ,mean)
      (median . ,median)
      (mean-size . ,(exact->inexact (/ (total-size population) (vector-length population))))
      (distinct . ,(distinct-count population))
      (invalid . ,invalid)
      (phase . ,(exact->inexact phase))
      (best-index . ,best)
      (best-size . ,(%controller-size (vector-ref population best)))
      (best-introns . ,(controller-intron-share (vector-ref population best)))
      (limit . ,limit)
      (oversized . ,(oversized-count origins))
      ,@(best-run-columns (vector-ref records best))
      (terms . ,(vector-ref terms best)))))

(define base-columns
  ;; The stats.tsv columns every history has, in order.
  '(generation best mean median mean-size distinct invalid phase best-size best-introns limit oversized))

(define run-columns
  ;; The columns about the best's run, after base-columns (simulation tasks only).
  '(distance body-lengths steps))

(define (history->tsv history)
  "The history as TSV text: a header line, then one row per generation: generation, best,
mean, median, mean-size, distinct, invalid, phase, best-size, best-introns (the share of the
best controller's nodes that genome-simplify removes), limit (the size or depth limit the
generation was bred under), oversized (its children whose oversized genomes the oversize
policy repaired: under 'koza-child each is a copy of a parent; 0 for generation 0); for simulation tasks distance (the best's displacement along +Z
in metres), body-lengths (that over the root body's height) and steps (the best's run
length); then one column per style-point term of the best individual (its raw penalty); then,
for an island run (evolve #:islands > 1), island-best and island-mean (each island's best and
mean valid fitness, a list in island order); then, when any generation has them, edits (a live run's) and tune (the constant tuning of evolve
#:tune-every whose controller joined that generation: ((from . F) (to . F) ...), or ()).
read-stats (evomotion report) reads it back."
  (require-argument "history->tsv" (and (list? history) (every history-entry? history))
                    "the history must be a list of history entries (result-history)" history)
  (let* ((term-names (if (null? history) '() (map car (assq-ref (car history) 'terms))))
         (edits? (any (lambda (entry) (assq 'edits entry)) history)) ; runs edited live (evomotion edits)
         (tune? (any (lambda (entry) (assq 'tune entry)) history))   ; evolve #:tune-every
         (islands? (any (lambda (entry) (assq 'island-best entry)) history)) ; evolve #:islands > 1
         (columns (append base-columns
                          (filter (lambda (c) (and (pair? history) (assq c (car history)))) run-columns))))
    (call-with-output-string
      (lambda (port)
        (display (string-join (map symbol->string (append columns term-names (if islands? '(island-best island-mean) '())
                                                          (if edits? '(edits) '()) (if tune? '(tune) '())))
                              "\t")
                 port)
        (newline port)
        (for-each
         (lambda (entry)
           (display (string-join
                     (map (lambda (v) (call-with-output-string (lambda (p) (write v p))))
                          (append (map (lambda (c) (assq-ref entry c)) columns)
                                  (map (lambda (t) (or (assq-ref (assq-ref entry 'terms) t) 0)) term-names)
                                  (if islands? (list (or (assq-ref entry 'island-best) '())
                                                     (or (assq-ref entry 'island-mean) '()))
                                      '())
                                  (if edits? (list (or (assq-ref entry 'edits) '())) '())
                                  (if tune? (list (or (assq-ref entry 'tune) '())) '())))
                     "\t")
                    port)
           (newline port))
         history)))))

(define (history-entry? e)
  "True for a history entry: an alist with a generation, a best and its terms."
  (and (list? e) (every pair? e) (assq 'generation e) (assq 'best e) (list? (assq-ref e 'terms))))

(define (write-stats history file)
  "Write HISTORY as TSV (see history->tsv) to FILE, atomically."
  (require-argument "write-stats" (and (list? history) (every history-entry? history))
                    "the history must be a list of history entries (result-history)" history)
  (require-argument "write-stats" (and (string? file) (not (string-null? file))) "the file must be a file name" file)
  (%write-file-atomic file (history->tsv history)))
