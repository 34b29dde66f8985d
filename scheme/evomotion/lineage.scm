;;; (evomotion lineage): where every individual came from.
;;;
;;; A lineage record is a vector #(GENERATION INDEX OPERATOR PARENT-A PARENT-B POINT SUBTREE
;;; KOZA REGENERATED FITNESS): individual INDEX of GENERATION was made by OPERATOR (elite,
;;; reproduction, crossover from breeding; random, seed or injected in generation 0 or by an
;;; edit; tuned by evolve #:tune-every, from the best) from individuals PARENT-A and PARENT-B of GENERATION - 1 (-1: none; a crossover
;;; child carries PARENT-A's genomes with material from PARENT-B), then had POINT and SUBTREE
;;; of its DOF genomes mutated and KOZA and REGENERATED oversized ones replaced (thesis 5.5),
;;; and scored FITNESS. interp/breed.cpp reports the origins without drawing anything, so
;;; recording them changes no run.
;;;
;;; The evolve loop keeps a lineage table of the records that are ancestors of the current
;;; population (every other record is dropped each generation, so memory is bounded by the
;;; ancestry, never by the run's length times its size), writes it into each checkpoint as a
;;; (lineage (RECORD ...)) form and gives written champions their main line: the chain of
;;; first parents back to generation 0, with each member's record (metadata key lineage).
;;; docs/laboratory.md, "Lineage".
(define-module (evomotion lineage)
  #:use-module (evomotion primitives)
  #:use-module (evomotion errors)
  #:use-module (evomotion controllers)
  #:use-module (evomotion checkpoints)
  #:use-module (evomotion markup)
  #:use-module (srfi srfi-1)
  #:use-module (srfi srfi-9)
  #:use-module (srfi srfi-11)
  #:use-module (ice-9 format)
  #:export (make-lineage-table
            lineage-table?
            lineage-add!
            lineage-records
            lineage-record-count
            data->lineage-table
            lineage-main-line
            lineage-meta
            lineage-ancestry
            lineage
            plot-lineage
            record-generation record-index record-operator record-parents record-fitness))

(define (lineage-record? r)
  "True for a lineage record: a vector of its 10 fields."
  (and (vector? r) (= (vector-length r) 10)))
(define (check-record subr r)
  (require-argument subr (lineage-record? r) "the argument must be a lineage record (a vector of 10 fields, as lineage gives them)" r))
(define (record-generation r)
  "The generation of lineage record R."
  (check-record "record-generation" r) (vector-ref r 0))
(define (record-index r)
  "The index in its generation of the individual of lineage record R."
  (check-record "record-index" r) (vector-ref r 1))
(define (record-operator r)
  "How the individual of lineage record R was made, a symbol: random, seed, injected, elite, reproduction, crossover or tuned."
  (check-record "record-operator" r) (vector-ref r 2))
(define (record-parents r)
  "The indices, in the generation before, of the parents of lineage record R's individual ('() for none)."
  (check-record "record-parents" r)
  (filter (lambda (p) (>= p 0)) (list (vector-ref r 3) (vector-ref r 4))))
(define (record-fitness r)
  "The fitness of lineage record R's individual, as its generation scored it."
  (check-record "record-fitness" r) (vector-ref r 9))

(define-record-type <lineage-table>
  (%make-lineage-table generations pruned?)
  %lineage-table?
  ;; ((G . RECORDS) ...), newest first; RECORDS a vector whose slot I holds the record of
  ;; individual I or #f (the generations lineage-add! makes), or a hash table INDEX -> RECORD
  ;; (those data->lineage-table reads, whose indices may be anything)
  (generations table-generations set-table-generations!)
  ;; #t when GENERATIONS is known to be what prune makes of it (every record older than the
  ;; newest generation an ancestor of it, no gap): lineage-add! then prunes incrementally.
  (pruned? table-pruned? set-table-pruned!))

(define (lineage-table? obj)
  "True if OBJ is a lineage table (of a run)."
  (%lineage-table? obj))

(define (make-lineage-table)
  "An empty lineage table."
  (%make-lineage-table '() #t))

(define (lineage-add! table generation origins fitness initial injected)
  "Add GENERATION's records to TABLE and drop every record that is no ancestor of it. ORIGINS
is the vector %breed returned for this generation (#f for a first generation, whose first
INITIAL individuals are seeds and the rest random), FITNESS its fitness vector, INJECTED the
slots an edit filled."
  (let* ((n (vector-length fitness))
         (h (make-vector n #f)))
    (do ((i 0 (+ i 1))) ((= i n))
      (let* ((o (and origins (vector-ref origins i)))
             (r (cond ((memv i injected) (vector generation i 'injected -1 -1 0 0 0 0 (vector-ref fitness i)))
                      (o (vector generation i (vector-ref o 0) (vector-ref o 1) (vector-ref o 2) (vector-ref o 3)
                                 (vector-ref o 4) (vector-ref o 5) (vector-ref o 6) (vector-ref fitness i)))
                      (else (vector generation i (if (< i initial) 'seed 'random) -1 -1 0 0 0 0 (vector-ref fitness i))))))
        (vector-set! h i r)))
    (set-table-generations! table ((if (table-pruned? table) prune-onto prune)
                                   (cons (cons generation h) (table-generations table))))
    (set-table-pruned! table #t)))

(define (gen-ref records i)
  "The record of individual I in a generation's RECORDS (a vector or a hash table), or #f."
  (if (vector? records)
      (and (exact-integer? i) (>= i 0) (< i (vector-length records)) (vector-ref records i))
      (hashv-ref records i #f)))

(define (gen-for-each proc records)
  "Call PROC on each record of a generation's RECORDS."
  (if (vector? records)
      (let ((n (vector-length records)))
        (do ((i 0 (+ i 1))) ((= i n)) (let ((r (vector-ref records i))) (when r (proc r)))))
      (hash-for-each (lambda (i r) (proc r)) records)))

(define (gen-records records)
  "The records of a generation's RECORDS by index."
  (if (vector? records)
      (filter identity (vector->list records))
      (sort (hash-map->list (lambda (i r) r) records) (lambda (a b) (< (record-index a) (record-index b))))))

(define (table-size records)
  "The number of records in a generation's RECORDS."
  (if (vector? records)
      (let ((n (vector-length records)))
        (let loop ((i 0) (k 0)) (if (= i n) k (loop (+ i 1) (if (vector-ref records i) (+ k 1) k)))))
      (hash-count (const #t) records)))

(define (parents-in older live)
  "Two values: the records of generation OLDER (its RECORDS) that are parents of a record of
LIVE, as OLDER is kept (a vector or a hash table), and their number. A parent of -1 (none) is
in no generation."
  (let ((n 0))
    (if (vector? older)
        (let* ((len (vector-length older))
               (kept (make-vector len #f)))
          ;; gen-ref and gen-for-each inlined for vectors (lineage-add! walks about 10
          ;; generations back after every generation): a parent is an exact integer >= -1.
          (define (keep! p)
            (when (and (>= p 0) (< p len))
              (let ((pr (vector-ref older p)))
                (when (and pr (not (vector-ref kept p))) (vector-set! kept p pr) (set! n (+ n 1))))))
          (if (vector? live)
              (let ((m (vector-length live)))
                (do ((i 0 (+ i 1))) ((= i m))
                  (let ((r (vector-ref live i)))
                    (when r (keep! (vector-ref r 3)) (keep! (vector-ref r 4))))))
              (gen-for-each (lambda (r) (keep! (vector-ref r 3)) (keep! (vector-ref r 4))) live))
          (values kept n))
        (let ((kept (make-hash-table)))
          (define (keep! p)
            (let ((pr (hashv-ref older p #f)))
              (when (and pr (not (hashv-ref kept p #f))) (hashv-set! kept p pr) (set! n (+ n 1)))))
          (gen-for-each (lambda (r) (keep! (vector-ref r 3)) (keep! (vector-ref r 4))) live)
          (values kept n)))))

(define* (prune generations #:optional (tail-pruned? #f))
  "GENERATIONS (newest first) with only the records reachable from the newest one's. When
TAIL-PRUNED?, (cdr GENERATIONS) is itself what prune makes of it (prune-onto)."
  (if (null? generations)
      '()
      (let loop ((rest (cdr generations)) (live (cdar generations)) (acc (list (car generations))))
        (if (or (null? rest) (not (= (caar rest) (- (car (car acc)) 1))))
            (reverse acc)
            (let*-values (((older) (cdar rest))
                          ((kept n) (parents-in older live)))
              (cond ((zero? n) (reverse acc))
                    ;; KEPT is a subset of OLDER; all of it, and the rest already pruned: every
                    ;; older generation keeps what it has (the same records the walk would keep).
                    ((and tail-pruned? (= n (table-size older))) (append (reverse acc) rest))
                    (else (loop (cdr rest) kept (cons (cons (caar rest) kept) acc)))))))))

(define (prune-onto generations)
  "prune of GENERATIONS whose (cdr GENERATIONS) a prune made: the same records, found by
walking back only until a generation keeps all of its records (the ancestors of a generation
are a subset of those of the one before it, so older generations are unchanged from there)."
  (prune generations #t))

(define (lineage-records table)
  "Every record TABLE keeps, oldest generation first, by index within a generation."
  (require-argument "lineage-records" (lineage-table? table) "the argument must be a lineage table" table)
  (append-map (lambda (g) (gen-records (cdr g))) (reverse (table-generations table))))

(define (lineage-record-count table)
  "The number of records TABLE keeps."
  (require-argument "lineage-record-count" (lineage-table? table) "the argument must be a lineage table" table)
  (apply + (map (lambda (g) (table-size (cdr g))) (table-generations table))))

(define (record-problem r)
  "#f if R (a vector or list of 10 fields) has the types of a lineage record, else what is wrong."
  (let ((v (if (vector? r) r (list->vector r))))
    (define (count? x lo) (and (exact-integer? x) (>= x lo)))
    (cond ((not (count? (vector-ref v 0) 0)) "its generation is not an integer >= 0")
          ((not (count? (vector-ref v 1) 0)) "its index is not an integer >= 0")
          ((not (symbol? (vector-ref v 2))) "its operator is not a symbol")
          ((not (and (count? (vector-ref v 3) -1) (count? (vector-ref v 4) -1))) "its parents are not integers >= -1")
          ((not (every (lambda (k) (count? (vector-ref v k) 0)) '(5 6 7 8)))
           "its mutation and replacement counts are not integers >= 0")
          ((not (or (real? (vector-ref v 9)) (eq? (vector-ref v 9) 'none))) "its fitness is not a real (or none)")
          (else #f))))

(define (check-records subr records)
  "Raise a usage error of SUBR unless RECORDS is a list of lineage records (vectors or lists of
10 fields of the right types), naming the first bad one and what is wrong with it."
  (require-argument subr
                    (and (list? records)
                         (every (lambda (r) (or (lineage-record? r) (and (list? r) (= (length r) 10)))) records))
                    "the argument must be a list of lineage records (vectors or lists of 10 fields)" records)
  (for-each (lambda (r)
              (let ((why (record-problem r)))
                (when why (raise-usage-error subr "bad lineage record ~s: ~a" r why))))
            records))

(define (data->lineage-table records)
  "A lineage table of RECORDS (as lineage-records gives them, or a checkpoint's lineage form)."
  (records->table "data->lineage-table" records))

(define (records->table subr records)
  "data->lineage-table, its errors naming SUBR (the public procedure given the records)."
  (check-records subr records)
  (let ((table (make-lineage-table)) (by-gen (make-hash-table)))
    (for-each (lambda (r)
                (let ((r (if (vector? r) r (list->vector r))))
                  (unless (hashv-ref by-gen (record-generation r)) (hashv-set! by-gen (record-generation r) (make-hash-table)))
                  (hashv-set! (hashv-ref by-gen (record-generation r)) (record-index r) r)))
              records)
    (set-table-generations! table (sort (hash-map->list cons by-gen) (lambda (a b) (> (car a) (car b)))))
    (set-table-pruned! table #f)  ; records from elsewhere: the next lineage-add! prunes them all
    table))

(define (table-ref table g i)
  (let ((entry (assv g (table-generations table))))
    (and entry (gen-ref (cdr entry) i))))

(define (lineage-main-line table g i)
  "The records of individual I of generation G and its first parents back as far as TABLE
goes, newest first."
  (let loop ((g g) (i i) (acc '()))
    (let ((r (table-ref table g i)))
      (if (not r)
          (reverse acc)
          (let ((ps (record-parents r)))
            (if (null? ps) (reverse (cons r acc)) (loop (- g 1) (car ps) (cons r acc))))))))

(define (lineage-ancestry table g i)
  "Every record of TABLE that is individual I of generation G or one of its ancestors, newest
generation first."
  (let loop ((g g) (wanted (list i)) (acc '()))
    (let ((rs (filter-map (lambda (k) (table-ref table g k)) (delete-duplicates wanted))))
      (if (null? rs)
          acc
          (loop (- g 1) (append-map record-parents rs)
                (append acc (sort rs (lambda (a b) (< (record-index a) (record-index b))))))))))

(define (meta-ref c key) (assq-ref (controller-meta c) key))

(define (lineage-meta table g i)
  "The metadata a champion, individual I of generation G, carries: ((index . I) (lineage
RECORD ...)) with its main line, each record as a list (a fitness that is not finite as the
symbol none)."
  (let ((main (lineage-main-line table g i)))
    `((index . ,i)
      ,@(if (null? main)
            '()
            `((lineage . ,(map (lambda (r)
                                 (let ((l (vector->list r)) (f (record-fitness r)))
                                   (append (list-head l 9)
                                           (list (if (and (real? f) (not (inf? f)) (not (nan? f))) f 'none)))))
                               main)))))))

(define*/checked (lineage c #:key (checkpoint #f))
  "The ancestry of controller C as data: a list of lineage records (vectors #(GENERATION INDEX
OPERATOR PARENT-A PARENT-B POINT SUBTREE KOZA REGENERATED FITNESS)), C's own first. Without
#:checkpoint, the main line C's metadata carries (a champion evolve wrote: C and its first
parents back to generation 0). With #:checkpoint DIR (the run's checkpoint directory), every
ancestor the newest checkpoint's lineage table keeps (C must be of that checkpoint's
generation, identified by its generation and index metadata)."
  (unless (controller? c)
    (throw 'wrong-type-arg "lineage" "Wrong type argument in position ~A (expecting ~A): ~S"
           (list 1 "controller" c) (list c)))
  (if checkpoint
      (let ((g (meta-ref c 'generation)) (i (meta-ref c 'index)))
        (unless (and (integer? g) (integer? i))
          (raise-usage-error "lineage" "the controller has no generation and index metadata"))
        (let* ((files (checkpoint-files checkpoint))
               (_ (when (null? files) (raise-usage-error "lineage" "no checkpoint in ~a" checkpoint)))
               (records (checkpoint-lineage (car files))))
          (unless records (raise-usage-error "lineage" "~a holds no lineage" (car files)))
          (let ((ancestry (lineage-ancestry (records->table "lineage" records) g i)))
            (when (null? ancestry)
              (raise-usage-error "lineage" "individual ~a of generation ~a is not in the lineage of ~a" i g (car files)))
            ancestry)))
      (let ((data (meta-ref c 'lineage)))
        (unless (and (list? data) (every list? data))
          (raise-usage-error "lineage" "the controller carries no lineage metadata (only champions evolve writes do)"))
        (check-records "lineage" (filter (lambda (l) (= (length l) 10)) data))
        (unless (every (lambda (l) (= (length l) 10)) data)
          (raise-usage-error "lineage" "the controller's lineage metadata holds a record that has not 10 fields: ~s"
                             (find (lambda (l) (not (= (length l) 10))) data)))
        ;; .gp text prints a whole-number double as an integer: the fitness comes back inexact
        (map (lambda (l) (let ((v (list->vector l)))
                           (when (and (real? (record-fitness v)) (exact? (record-fitness v)))
                             (vector-set! v 9 (exact->inexact (record-fitness v))))
                           v))
             data))))

(define (checkpoint-lineage file)
  "The lineage records of checkpoint FILE, or #f."
  (call-with-input-file file
    (lambda (port)
      (let loop ()
        (let ((form (read port)))
          (cond ((eof-object? form) #f)
                ((and (pair? form) (eq? (car form) 'lineage)) (cadr form))
                ((and (pair? form) (eq? (car form) 'controller)) #f)
                (else (loop))))))))

(define plot-limit
  ;; The largest fitness magnitude plot-lineage draws to scale, as the C++ plots
  ;; (viewer/plot.hpp, kPlotLimit): the span of +-1e308 overflows and every coordinate is nan.
  1e100)

(define (plottable? f)
  "True for a fitness plot-lineage draws to scale: a real, finite, within +-plot-limit."
  (and (real? f) (not (nan? f)) (<= (abs f) plot-limit)))

(define operator-colours
  '((elite . "#000000") (reproduction . "#59a14f") (crossover . "#4e79a7") (random . "#bab0ac")
    (seed . "#e15759") (injected . "#f28e2b") (tuned . "#b07aa1")))

(define*/checked (plot-lineage c file #:key (checkpoint #f) (width 800) (height 500) (title #f))
  "Draw the ancestry of controller C (as lineage gives it, with the same #:checkpoint) to FILE
as SVG (atomically): generation across, fitness up, one dot per ancestor coloured by operator,
a line to each parent (dashed to a crossover's donor), C's main line in bold. Returns FILE."
  (unless (string? file)
    (throw 'wrong-type-arg "plot-lineage" "Wrong type argument in position ~A (expecting ~A): ~S"
           (list 2 "file name" file) (list file)))
  (unless (and (integer? width) (integer? height) (>= width 200) (>= height 150))
    (raise-usage-error "plot-lineage" "#:width and #:height must be integers of at least 200 and 150"))
  (let* ((records (lineage c #:checkpoint checkpoint))
         (table (records->table "plot-lineage" records))
         (me (car records))
         (main (lineage-main-line table (record-generation me) (record-index me)))
         (finite (filter plottable? (map record-fitness records)))
         (off-scale (- (length records) (length finite)))
         (flo (if (null? finite) 0.0 (apply min finite)))
         (fhi (if (null? finite) 1.0 (apply max finite)))
         (fhi (if (= fhi flo) (+ flo 1.0) fhi))
         (glo (apply min (map record-generation records)))
         (ghi (max (+ glo 1) (apply max (map record-generation records))))
         (left 60) (right 20) (top 40) (bottom 50)
         (pw (- width left right)) (ph (- height top bottom))
         (x (lambda (g) (+ left (* pw (/ (- g glo) (- ghi glo))))))
         ;; A fitness not plottable is drawn on an edge (above the limit: the top; below it, NaN
         ;; or not a number: the bottom), and counted in the note.
         (y (lambda (f) (cond ((plottable? f) (+ top (* ph (/ (- fhi f) (- fhi flo)))))
                              ((and (real? f) (> f 0)) top)
                              (else (+ top ph)))))
         (pos (lambda (r) (cons (x (record-generation r)) (y (record-fitness r)))))
         (svg
          (call-with-output-string
            (lambda (port)
              (format port "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"~a\" height=\"~a\" viewBox=\"0 0 ~a ~a\" font-family=\"sans-serif\" font-size=\"12\">~%" width height width height)
              (format port "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>~%")
              (format port "<text x=\"~a\" y=\"20\" font-size=\"14\">~a</text>~%" left
                      (markup (or title (format #f "lineage of individual ~a of generation ~a (~a ancestors)"
                                                    (record-index me) (record-generation me) (- (length records) 1)))))
              (format port "<line x1=\"~a\" y1=\"~a\" x2=\"~a\" y2=\"~a\" stroke=\"black\"/>~%" left (+ top ph) (+ left pw) (+ top ph))
              (format port "<line x1=\"~a\" y1=\"~a\" x2=\"~a\" y2=\"~a\" stroke=\"black\"/>~%" left top left (+ top ph))
              (for-each (lambda (k)
                          (let ((f (+ flo (* k (/ (- fhi flo) 4)))))
                            (format port "<text x=\"~a\" y=\"~,1f\" text-anchor=\"end\">~,2f</text>~%" (- left 4) (+ (y f) 4) f)))
                        (iota 5))
              (for-each (lambda (k)
                          (let ((g (+ glo (round (* k (/ (- ghi glo) 5))))))
                            (format port "<text x=\"~,1f\" y=\"~a\" text-anchor=\"middle\">~a</text>~%" (x g) (+ top ph 16) g)))
                        (iota 6))
              (format port "<text x=\"~a\" y=\"~a\" text-anchor=\"middle\">generation</text>~%" (+ left (/ pw 2)) (- height 12))
              ;; edges
              (for-each
               (lambda (r)
                 (let ((p (pos r)))
                   (for-each (lambda (parent k)
                               (let ((pr (table-ref table (- (record-generation r) 1) parent)))
                                 (when pr
                                   (let ((q (pos pr)))
                                     (format port "<line x1=\"~,1f\" y1=\"~,1f\" x2=\"~,1f\" y2=\"~,1f\" stroke=\"#999\" stroke-width=\"0.6\"~a/>~%"
                                             (car q) (cdr q) (car p) (cdr p) (if (= k 1) " stroke-dasharray=\"3 3\"" ""))))))
                             (record-parents r) (iota (length (record-parents r))))))
               records)
              ;; the main line
              (format port "<polyline fill=\"none\" stroke=\"#d62728\" stroke-width=\"2\" points=\"~a\"/>~%"
                      (string-join (map (lambda (r) (let ((p (pos r))) (format #f "~,1f,~,1f" (car p) (cdr p)))) main) " "))
              (for-each
               (lambda (r)
                 (let ((p (pos r)))
                   (format port "<circle cx=\"~,1f\" cy=\"~,1f\" r=\"2.5\" fill=\"~a\"><title>generation ~a individual ~a: ~a, fitness ~a</title></circle>~%"
                           (car p) (cdr p) (or (assq-ref operator-colours (record-operator r)) "#888")
                           (markup (record-generation r)) (markup (record-index r)) (markup (record-operator r))
                           (markup (record-fitness r)))))
               records)
              (for-each (lambda (entry k)
                          (let ((lx (+ left 10 (* k 110))))
                            (format port "<circle cx=\"~a\" cy=\"~a\" r=\"4\" fill=\"~a\"/><text x=\"~a\" y=\"~a\">~a</text>~%"
                                    lx (+ top 8) (cdr entry) (+ lx 8) (+ top 12) (markup (car entry)))))
                        operator-colours (iota (length operator-colours)))
              (when (> off-scale 0)
                (format port "<text class=\"beyond-limit\" x=\"~a\" y=\"~a\" text-anchor=\"end\" fill=\"#d62728\">~a ~a with a fitness beyond \u00b11e+100 or not finite, drawn on the top or bottom edge</text>~%"
                        (+ left pw) (- height 28) off-scale (if (= off-scale 1) "ancestor" "ancestors")))
              (format port "</svg>~%")))))
    (%write-file-atomic file svg)
    file))
