;;; (evomotion archive): the MAP-Elites archive as a Scheme value (Mouret and Clune 2015): one
;;; elite, the fittest controller found so far, per cell of a grid over behaviour descriptors
;;; (evomotion descriptors), or per cell of a centroidal Voronoi tessellation of that space
;;; (CVT-MAP-Elites, Vassiliades et al. 2018). evolve-archive (evomotion map-elites) fills one.
;;;
;;;   (archive-best A)            the fittest elite, or #f
;;;   (archive-cell A KEY)        the elite of a cell: by index, by grid coordinates '(I J), or
;;;                               by descriptor values #(X Y); #f for an empty cell
;;;   (archive-coverage A)        the share of cells filled
;;;   (archive-qd-score A)        the sum over elites of fitness - offset (at least 0 each)
;;;   (archive-elites A)          every elite, in cell order
;;;   (archive-seeds A #:count N) the N fittest elites' controllers, for evolve's #:seeds
;;;
;;; The insertion rule (archive-offer!): a candidate with a finite fitness enters its cell if
;;; the cell is empty or its fitness is strictly greater than the elite's (a tie keeps the
;;; elite); candidates of a batch are offered in index order, so the archive is a function of
;;; the seed whatever the thread count.
(define-module (evomotion archive)
  #:use-module (evomotion errors)
  #:use-module (evomotion controllers)
  #:use-module (evomotion descriptors)
  #:use-module (srfi srfi-1)
  #:use-module (srfi srfi-9)
  #:use-module (srfi srfi-9 gnu)
  #:use-module (srfi srfi-43)
  #:use-module (ice-9 format)
  #:export (make-archive
            copy-archive
            archive?
            archive-kind
            archive-descriptors
            archive-shape
            archive-centroids
            archive-size
            archive-qd-offset
            archive-cells
            archive-task
            archive-settings
            archive-history
            archive-evaluations
            archive-status
            archive-run-ref
            set-archive-run!
            archive-elites
            archive-filled
            archive-cell
            archive-cell-of
            archive-cell-coordinates
            archive-best
            archive-coverage
            archive-qd-score
            archive-seeds
            archive-offer!
            make-elite
            elite?
            elite-cell
            elite-controller
            elite-fitness
            elite-features
            elite-evaluation
            elite-stats
            elite-distance
            cvt-centroids
            random-stream
            random-uniform))

;;; Elites

(define-record-type <elite>
  (%make-elite cell controller fitness features evaluation stats)
  %elite?
  (cell %elite-cell)  ; the cell's index
  (controller %elite-controller)  ; the controller (no metadata)
  (fitness %elite-fitness)  ; its fitness, a finite real
  (features %elite-features)  ; its descriptor values, a vector of reals
  (evaluation %elite-evaluation)  ; the evaluation (0, 1, ...) of the run that found it
  (stats %elite-stats))  ; its run: ((distance . Z) (final-position . #(X Y Z)) (steps . N) (exit . E) (hash . H)), '() without a simulation

(define (make-elite cell controller fitness features evaluation stats)
  "An elite: the controller CONTROLLER (no metadata) holding cell CELL (its index) of an archive
with FITNESS (a finite real), its descriptor values FEATURES (a vector of reals), found by
evaluation EVALUATION (0, 1, ...), and STATS, its run's ((distance . Z) (final-position . #(X Y
Z)) (steps . N) (exit . E) (hash . H)), '() without a simulation."
  (%make-elite cell controller fitness features evaluation stats))

(define (elite? obj)
  "True if OBJ is an elite, a cell's best of an archive."
  (%elite? obj))

(define-checked-accessors elite? "an elite (of an archive)"
  (elite-cell %elite-cell "(elite-cell ELITE): the cell's index.")
  (elite-controller %elite-controller "(elite-controller ELITE): the controller (no metadata).")
  (elite-fitness %elite-fitness "(elite-fitness ELITE): its fitness, a finite real.")
  (elite-features %elite-features "(elite-features ELITE): its descriptor values, a vector of reals.")
  (elite-evaluation %elite-evaluation "(elite-evaluation ELITE): the evaluation (0, 1, ...) of the run that found it.")
  (elite-stats %elite-stats "(elite-stats ELITE): its run: ((distance . Z) (final-position . #(X Y Z)) (steps . N) (exit . E) (hash . H)), '() without a simulation."))

(set-record-type-printer! <elite>
  (lambda (e port)
    (format port "#<elite cell ~a fitness ~,4f ~a>" (elite-cell e) (elite-fitness e) (elite-features e))))

(define (elite-distance e)
  "The elite's run's travel along +Z in metres, or #f without a simulation."
  (assq-ref (elite-stats e) 'distance))

;;; The archive

(define-record-type <archive>
  (%make-archive kind descriptors shape centroids cells qd-offset info)
  %archive?
  (kind %archive-kind)  ; grid or cvt
  (descriptors %archive-descriptors)  ; a list of descriptors
  (shape %archive-shape)  ; grid: the bins per descriptor, a list; cvt: (K)
  (centroids %archive-centroids)  ; cvt: a vector of K vectors in the unit cube; grid: #f
  (cells %archive-cells)  ; a vector of elites and #f, one per cell
  (qd-offset %archive-qd-offset)  ; the fitness that counts 0 in the QD-score
  (info archive-info set-archive-info!)) ; the run that fills it: an alist (archive-run-ref)

(define (archive? obj)
  "True if OBJ is a MAP-Elites archive."
  (%archive? obj))

(define-checked-accessors archive? "an archive"
  (archive-kind %archive-kind "(archive-kind ARCHIVE): grid or cvt.")
  (archive-descriptors %archive-descriptors "(archive-descriptors ARCHIVE): a list of descriptors.")
  (archive-shape %archive-shape "(archive-shape ARCHIVE): grid: the bins per descriptor, a list; cvt: (K).")
  (archive-centroids %archive-centroids "(archive-centroids ARCHIVE): cvt: a vector of K vectors in the unit cube; grid: #f.")
  (archive-cells %archive-cells "(archive-cells ARCHIVE): a vector of elites and #f, one per cell.")
  (archive-qd-offset %archive-qd-offset "(archive-qd-offset ARCHIVE): the fitness that counts 0 in the QD-score."))

(define (archive-run-ref a key)
  "What archive A's run recorded under KEY (task settings history evaluations status seconds
seeds threads), or #f."
  (assq-ref (archive-info a) key))

(define (set-archive-run! a key value)
  "Record VALUE under KEY for archive A's run."
  (set-archive-info! a (cons (cons key value) (alist-delete key (archive-info a)))))

(define (archive-task a)
  "The task archive A's run evolved (#f for an archive made by make-archive)."
  (check-archive "archive-task" a)
  (archive-run-ref a 'task))

(define (archive-settings a)
  "The evolve-archive settings of archive A's run (seed, evaluations, batch, init, phase and the
breeding options), an alist; '() for an archive made by make-archive."
  (check-archive "archive-settings" a)
  (or (archive-run-ref a 'settings) '()))

(define (archive-history a)
  "One alist per batch of archive A's run, oldest first: batch, evaluations, filled, coverage,
qd-score, best, best-cell, best-distance, inserted, invalid."
  (check-archive "archive-history" a)
  (or (archive-run-ref a 'history) '()))

(define (archive-evaluations a)
  "The number of runs archive A's run has evaluated."
  (check-archive "archive-evaluations" a)
  (or (archive-run-ref a 'evaluations) 0))

(define (archive-status a)
  "How archive A's run ended: complete, interrupted or stopped (#:on-batch), or #f while it runs."
  (check-archive "archive-status" a)
  (archive-run-ref a 'status))

(set-record-type-printer! <archive>
  (lambda (a port)
    (format port "#<archive ~a ~a over ~a: ~a of ~a cells, best ~a>" (archive-kind a)
            (if (eq? (archive-kind a) 'grid) (string-join (map number->string (archive-shape a)) "x") (archive-size a))
            (map descriptor-spec (archive-descriptors a)) (archive-filled a) (archive-size a)
            (let ((b (archive-best a))) (if b (format #f "~,4f" (elite-fitness b)) "none")))))

(define* (make-archive descriptors #:key (kind 'grid) (cells 10) (centroids #f) (qd-offset 0.0) (seed 1))
  "An empty archive over DESCRIPTORS (a non-empty list of descriptors). #:kind 'grid divides
each descriptor's range into #:cells bins (an integer for every descriptor alike, or a list of
one per descriptor); 'cvt has #:cells centroids (an integer), those given by #:centroids (a
vector of vectors in the unit cube, descriptor ranges scaled to [0, 1]) or else drawn from
#:seed by cvt-centroids. #:qd-offset is the fitness that counts 0 in archive-qd-score."
  (require-argument "make-archive" (and (list? descriptors) (pair? descriptors) (every descriptor? descriptors))
                    "the descriptors must be a non-empty list of descriptors" descriptors)
  (require-argument "make-archive" (memq kind '(grid cvt)) "#:kind must be 'grid or 'cvt" kind)
  (require-argument "make-archive" (and (real? qd-offset) (finite? qd-offset)) "#:qd-offset must be a finite real" qd-offset)
  (let ((d (length descriptors)))
    (case kind
      ((grid)
       (let ((shape (if (list? cells) cells (make-list d cells))))
         (require-argument "make-archive"
                           (and (= (length shape) d) (every (lambda (n) (and (exact-integer? n) (<= 1 n 100000))) shape)
                                (<= (apply * shape) 1000000))
                           (format #f "#:cells must be a bin count in [1, 100000] or a list of ~a of them, at most 10^6 cells in all" d)
                           cells)
         (%make-archive 'grid descriptors shape #f (make-vector (apply * shape) #f) (exact->inexact qd-offset) '())))
      ((cvt)
       (require-argument "make-archive" (and (exact-integer? cells) (<= 1 cells 100000))
                         "#:cells of a CVT archive must be its centroid count, an integer in [1, 100000]" cells)
       (let ((cs (or centroids (cvt-centroids cells d seed))))
         (require-argument "make-archive"
                           (and (vector? cs) (= (vector-length cs) cells)
                                (every (lambda (c) (and (vector? c) (= (vector-length c) d)
                                                        (every (lambda (x) (and (real? x) (<= 0 x 1))) (vector->list c))))
                                       (vector->list cs)))
                           (format #f "#:centroids must be a vector of ~a vectors of ~a reals in [0, 1]" cells d) centroids)
         (%make-archive 'cvt descriptors (list cells) cs (make-vector cells #f) (exact->inexact qd-offset) '()))))))

(define (copy-archive a)
  "A copy of archive A with cells of its own (the elites are shared: they are values)."
  (%make-archive (archive-kind a) (archive-descriptors a) (archive-shape a) (archive-centroids a)
                 (vector-copy (archive-cells a)) (archive-qd-offset a) (archive-info a)))

(define (check-archive subr a)
  (require-argument subr (archive? a) "the first argument must be an archive" a))

(define (archive-size a)
  "The number of cells of archive A."
  (check-archive "archive-size" a)
  (vector-length (archive-cells a)))

(define (archive-elites a)
  "The elites of archive A, in cell order."
  (check-archive "archive-elites" a)
  (filter identity (vector->list (archive-cells a))))

(define (archive-filled a)
  "The number of filled cells of archive A."
  (check-archive "archive-filled" a)
  (vector-count (lambda (i e) e) (archive-cells a)))

(define (archive-coverage a)
  "The share of archive A's cells that hold an elite, in [0, 1]."
  (check-archive "archive-coverage" a)
  (/ (archive-filled a) (exact->inexact (archive-size a))))

(define* (archive-qd-score a #:key (offset #f))
  "The QD-score of archive A (Pugh et al. 2016): the sum over its elites of their fitness minus
#:offset (default the archive's #:qd-offset), each at least 0, as QDax counts it."
  (check-archive "archive-qd-score" a)
  (let ((o (or offset (archive-qd-offset a))))
    (require-argument "archive-qd-score" (and (real? o) (finite? o)) "#:offset must be a finite real" o)
    (fold (lambda (e sum) (+ sum (max 0.0 (- (elite-fitness e) o)))) 0.0 (archive-elites a))))

(define (fitter? x y)
  "True if elite X ranks before elite Y: higher fitness, ties by lower cell."
  (or (> (elite-fitness x) (elite-fitness y))
      (and (= (elite-fitness x) (elite-fitness y)) (< (elite-cell x) (elite-cell y)))))

(define (archive-best a)
  "The fittest elite of archive A (ties: the lowest cell), or #f if A is empty."
  (check-archive "archive-best" a)
  (fold (lambda (e best) (if (or (not best) (fitter? e best)) e best)) #f (archive-elites a)))

(define* (archive-seeds a #:key (count #f))
  "The controllers of archive A's #:count fittest elites (all by default), fittest first: seeds
for (evolve TASK #:seeds (archive-seeds A #:count 50))."
  (check-archive "archive-seeds" a)
  (require-argument "archive-seeds" (or (not count) (and (exact-integer? count) (>= count 0)))
                    "#:count must be #f or a non-negative integer" count)
  (let ((sorted (sort (archive-elites a) fitter?)))
    (map elite-controller (if count (take sorted (min count (length sorted))) sorted))))

;;; Cells

(define (normalised a features)
  "FEATURES (a vector of descriptor values) scaled to [0, 1] by the descriptors' ranges, clamped."
  (list->vector
   (map (lambda (d x)
          (let ((r (descriptor-range d)))
            (min 1.0 (max 0.0 (/ (- x (car r)) (- (cdr r) (car r)))))))
        (archive-descriptors a) (vector->list features))))

(define (bin x n)
  "The bin of X (in [0, 1]) among N equal bins."
  (min (- n 1) (inexact->exact (floor (* x n)))))

(define (archive-cell-of a features)
  "The index of archive A's cell for the descriptor values FEATURES (a vector of reals; out of
range values fall into the edge cells; for a CVT, the nearest centroid, ties to the lower index)."
  (check-archive "archive-cell-of" a)
  (require-argument "archive-cell-of" (and (vector? features) (= (vector-length features) (length (archive-descriptors a)))
                                           (every real? (vector->list features)))
                    (format #f "the descriptor values must be a vector of ~a reals" (length (archive-descriptors a))) features)
  (let ((x (normalised a features)))
    (if (eq? (archive-kind a) 'grid)
        (fold (lambda (xi n index) (+ (* index n) (bin xi n))) 0 (vector->list x) (archive-shape a))
        (nearest (archive-centroids a) x))))

(define (nearest centroids x)
  "The index of the centroid nearest X (squared Euclidean distance; ties to the lower index)."
  (let ((n (vector-length centroids)) (d (vector-length x)))
    (let loop ((i 0) (best 0) (best-d +inf.0))
      (if (= i n)
          best
          (let ((c (vector-ref centroids i)))
            (let sum ((k 0) (acc 0.0))
              (if (< k d)
                  (let ((e (- (vector-ref x k) (vector-ref c k)))) (sum (+ k 1) (+ acc (* e e))))
                  (if (< acc best-d) (loop (+ i 1) i acc) (loop (+ i 1) best best-d)))))))))

(define (archive-cell-coordinates a index)
  "The grid coordinates (I J ...) of cell INDEX of grid archive A (the first descriptor's bin
first); for a CVT archive, (INDEX)."
  (check-archive "archive-cell-coordinates" a)
  (if (eq? (archive-kind a) 'cvt)
      (list index)
      (let loop ((shape (reverse (archive-shape a))) (rest index) (out '()))
        (if (null? shape) out (loop (cdr shape) (quotient rest (car shape)) (cons (remainder rest (car shape)) out))))))

(define (archive-cell a key)
  "The elite of archive A's cell KEY, or #f if the cell is empty: KEY is a cell index, grid
coordinates (a list of bin indices, the first descriptor's first), or descriptor values (a
vector: the cell they fall in)."
  (check-archive "archive-cell" a)
  (let ((n (archive-size a)))
    (cond ((exact-integer? key)
           (require-argument "archive-cell" (and (<= 0 key) (< key n)) (format #f "a cell index must be in [0, ~a)" n) key)
           (vector-ref (archive-cells a) key))
          ((list? key)
           (require-argument "archive-cell"
                             (and (eq? (archive-kind a) 'grid) (= (length key) (length (archive-shape a)))
                                  (every (lambda (i m) (and (exact-integer? i) (<= 0 i) (< i m))) key (archive-shape a)))
                             (format #f "grid coordinates must be a list of bin indices below ~a" (archive-shape a)) key)
           (vector-ref (archive-cells a) (fold (lambda (i m index) (+ (* index m) i)) 0 key (archive-shape a))))
          ((vector? key) (vector-ref (archive-cells a) (archive-cell-of a key)))
          (else (raise-usage-error "archive-cell" "the cell must be an index, grid coordinates or a vector of descriptor values, not ~s" key)))))

(define (archive-offer! a controller fitness features evaluation stats)
  "Offer a candidate to archive A: CONTROLLER with FITNESS (a finite real) and descriptor values
FEATURES found by EVALUATION (an index), its run summarised by STATS. It becomes the elite of
its cell if the cell is empty or FITNESS is strictly greater than the elite's. Returns the
cell's index if it entered, else #f."
  (let* ((cell (archive-cell-of a features))
         (old (vector-ref (archive-cells a) cell)))
    (and (or (not old) (> fitness (elite-fitness old)))
         (begin
           (vector-set! (archive-cells a) cell (make-elite cell controller fitness features evaluation stats))
           cell))))

;;; Deterministic random numbers (splitmix64) for the CVT's samples

(define mask64 #xFFFFFFFFFFFFFFFF)

(define (random-stream seed)
  "A splitmix64 state for SEED (an integer), for random-uniform."
  (logand (* (+ seed 1) #x9E3779B97F4A7C15) mask64))

(define (random-uniform state)
  "Two values: a uniform real in [0, 1) and the next state (splitmix64, Steele et al. 2014)."
  (let* ((s (logand (+ state #x9E3779B97F4A7C15) mask64))
         (z (logand (* (logxor s (ash s -30)) #xBF58476D1CE4E5B9) mask64))
         (z (logand (* (logxor z (ash z -27)) #x94D049BB133111EB) mask64))
         (z (logxor z (ash z -31))))
    (values (* (ash z -11) (expt 2.0 -53)) s)))

(define* (cvt-centroids k d seed #:key (samples (* 50 k)) (iterations 20))
  "K centroids of a centroidal Voronoi tessellation of the unit cube of D dimensions
(Vassiliades et al. 2018): Lloyd's k-means over #:samples uniform points drawn from SEED,
#:iterations times, starting from the first K points. A vector of K vectors; the same for the
same arguments on any machine."
  (require-argument "cvt-centroids" (and (exact-integer? k) (>= k 1)) "K must be a positive integer" k)
  (require-argument "cvt-centroids" (and (exact-integer? d) (>= d 1)) "D must be a positive integer" d)
  (require-argument "cvt-centroids" (and (exact-integer? samples) (>= samples k)) "#:samples must be an integer >= K" samples)
  (let* ((points (let loop ((i 0) (state (random-stream seed)) (out '()))
                   (if (= i samples)
                       (list->vector (reverse out))
                       (let fill ((j 0) (state state) (p '()))
                         (if (= j d)
                             (loop (+ i 1) state (cons (list->vector (reverse p)) out))
                             (call-with-values (lambda () (random-uniform state))
                               (lambda (u next) (fill (+ j 1) next (cons u p)))))))))
         (centroids (vector-map (lambda (i p) (vector-copy p)) (vector-copy points 0 k))))
    (do ((it 0 (+ it 1))) ((= it iterations) centroids)
      (let ((sums (list->vector (map (lambda (i) (make-vector d 0.0)) (iota k))))
            (counts (make-vector k 0)))
        (vector-for-each (lambda (i p)
                           (let ((c (nearest centroids p)))
                             (vector-set! counts c (+ 1 (vector-ref counts c)))
                             (let ((s (vector-ref sums c)))
                               (do ((j 0 (+ j 1))) ((= j d))
                                 (vector-set! s j (+ (vector-ref s j) (vector-ref p j)))))))
                         points)
        (do ((c 0 (+ c 1))) ((= c k))
          (let ((n (vector-ref counts c)))
            (when (> n 0)
              (vector-set! centroids c (vector-map (lambda (j x) (/ x n)) (vector-ref sums c))))))))))
