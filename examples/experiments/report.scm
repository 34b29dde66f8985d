;;; examples/experiments/report.scm: the tables and plots of docs/experiments.md, from the
;;; directories examples/experiments/run.scm wrote.
;;;
;;;   build/bin/evomotion examples/experiments/report.scm RUNS-DIR IMG-DIR
;;;
;;; RUNS-DIR holds walk-N, balance-N, koza-N, regenerate-N and dynamic-N (N = 1..5; missing
;;; ones are skipped and reported). Prints the Markdown tables on the standard output and
;;; writes the SVG plots into IMG-DIR.
(use-modules (evomotion) (ice-9 format) (ice-9 rdelim) (srfi srfi-1))

(define runs-dir (cadr (command-line)))
(define img-dir (caddr (command-line)))
(define body-length 2.0)  ; the largest dimension of the Sims creature's body box (1.2 x 2 x 1.2)

(define (dir kind seed) (format #f "~a/~a-~a" runs-dir kind seed))
(define (summary kind seed)
  (let ((f (string-append (dir kind seed) "/summary.scm")))
    (and (file-exists? f) (call-with-input-file f read))))
(define (stats kind seed)
  "The rows of DIR/stats.tsv as alists keyed by the header's symbols."
  (let ((f (string-append (dir kind seed) "/stats.tsv")))
    (and (file-exists? f)
         (call-with-input-file f
           (lambda (port)
             (let ((header (map string->symbol (string-split (read-line port) #\tab))))
               (let loop ((acc '()))
                 (let ((line (read-line port)))
                   (if (eof-object? line)
                       (reverse acc)
                       (loop (cons (map (lambda (k v) (cons k (or (string->number v) v)))
                                        header (string-split line #\tab))
                                   acc)))))))))))
(define seeds '(1 2 3 4 5))
(define (present kind) (filter (lambda (s) (summary kind s)) seeds))
(define (median xs)
  (let* ((s (sort xs <)) (n (length s)))
    (if (odd? n) (list-ref s (quotient n 2)) (/ (+ (list-ref s (- (quotient n 2) 1)) (list-ref s (quotient n 2))) 2))))
(define (mean xs) (/ (apply + xs) (length xs)))
(define (ref a k) (assq-ref a k))
(define (int x) (inexact->exact (round x)))  ; Guile's ~,0f prints "27.", so round to ~d

(define (walk-table kind title)
  (let ((have (present kind)))
    (format #t "~%#### ~a~%~%" title)
    (format #t "| seed | final Z (m) | body lengths | exit | steps | Z gained per quarter of the run (m) | last quarter's share | best fitness | wall (s) |~%")
    (format #t "|---|---|---|---|---|---|---|---|---|~%")
    (for-each
     (lambda (s)
       (let* ((m (summary kind s)) (q (ref m 'quarters)) (z (ref m 'final-z)))
         (format #t "| ~a | ~,2f | ~,2f | ~a | ~a | ~{~,2f~^ / ~} | ~d% | ~,3f | ~d |~%"
                 s z (/ z body-length) (ref m 'exit) (ref m 'steps) q
                 (int (if (> z 0) (* 100 (/ (fourth q) z)) 0)) (ref m 'best-fitness) (int (ref m 'wall-seconds)))))
     have)
    (unless (null? have)
      (let ((zs (map (lambda (s) (ref (summary kind s) 'final-z)) have)))
        (format #t "~%Median final Z over ~a seed~:p: **~,2f m = ~,2f body lengths**; total wall time ~d s.~%"
                (length have) (median zs) (/ (median zs) body-length)
                (int (apply + (map (lambda (s) (ref (summary kind s) 'wall-seconds)) have))))))
    (let ((missing (lset-difference = seeds have)))
      (unless (null? missing) (format #t "~%Not run (or not finished): seeds ~a.~%" missing)))))

(define (balance-table)
  (let ((have (present 'balance)))
    (format #t "~%#### Balance beam (the beam's far end is at z = 10 m)~%~%")
    (format #t "| seed | crossed | max Z on the beam (m) | final Z (m) | exit | steps | best fitness | wall (s) |~%")
    (format #t "|---|---|---|---|---|---|---|---|~%")
    (for-each
     (lambda (s)
       (let ((m (summary 'balance s)))
         (format #t "| ~a | ~a | ~,2f | ~,2f | ~a | ~a | ~,3f | ~d |~%" s
                 (if (eq? (ref m 'exit) 'crossed) "**yes**" "no") (ref m 'max-z) (ref m 'final-z)
                 (ref m 'exit) (ref m 'steps) (ref m 'best-fitness) (int (ref m 'wall-seconds)))))
     have)
    (format #t "~%Crossed in ~a of ~a seeds.~%" (count (lambda (s) (eq? (ref (summary 'balance s) 'exit) 'crossed)) have)
            (length have))))

(define (column kind key)
  "Per generation, the mean over the seeds present of KEY in stats.tsv: a list, or #f."
  (let ((tables (filter-map (lambda (s) (stats kind s)) seeds)))
    (and (pair? tables)
         (let ((n (apply min (map length tables))))
           (map (lambda (g) (mean (map (lambda (t) (exact->inexact (ref (list-ref t g) key))) tables)))
                (iota n))))))

(define (policy-section koza-kind regen-kind pop suffix)
  "Figure 5.1 from the runs KOZA-KIND-N and REGEN-KIND-N (population POP); plots named with SUFFIX."
  (let ((koza (column koza-kind 'mean)) (regen (column regen-kind 'mean))
        (koza-d (column koza-kind 'distinct)) (regen-d (column regen-kind 'distinct))
        (koza-b (column koza-kind 'best)) (regen-b (column regen-kind 'best)))
    (when (and koza regen)
      (let ((n (min (length koza) (length regen))))
        (plot-series (format #f "~a/fig-5-1-mean-fitness~a.svg" img-dir suffix) (iota n)
                     `(("koza: mean fitness" . ,(take koza n)) ("regenerate: mean fitness" . ,(take regen n))
                       ("koza: best" . ,(take koza-b n)) ("regenerate: best" . ,(take regen-b n)))
                     #:title (format #f "Figure 5.1 again, population ~a: fitness per generation, mean of ~a and ~a seeds"
                                     pop (length (present koza-kind)) (length (present regen-kind)))
                     #:y-label "fitness")
        (plot-series (format #f "~a/fig-5-1-diversity~a.svg" img-dir suffix) (iota n)
                     `(("koza" . ,(take koza-d n)) ("regenerate" . ,(take regen-d n)))
                     #:title (format #f "distinct controllers per generation (of ~a), mean over the seeds" pop)
                     #:y-label "distinct controllers")
        (format #t "~%#### Oversize policies (population ~a x 50 generations; seeds ~a koza, ~a regenerate)~%~%"
                pop (present koza-kind) (present regen-kind))
        (format #t "| generation | koza mean fitness | regenerate mean fitness | koza best | regenerate best | koza distinct | regenerate distinct |~%")
        (format #t "|---|---|---|---|---|---|---|~%")
        (for-each (lambda (g)
                    (when (< g n)
                      (format #t "| ~a | ~,3f | ~,3f | ~,3f | ~,3f | ~,1f | ~,1f |~%" g (list-ref koza g) (list-ref regen g)
                              (list-ref koza-b g) (list-ref regen-b g) (list-ref koza-d g) (list-ref regen-d g))))
                  '(0 1 2 3 5 10 15 20 25 30 35 40 45 49))
        (let ((first-diff (find (lambda (g) (not (= (list-ref koza g) (list-ref regen g)))) (iota n))))
          (format #t "~%The two policies' mean fitness is identical up to generation ~a.~%"
                  (if first-diff (- first-diff 1) (- n 1))))
        (walk-table koza-kind (format #f "koza, population ~a: the best of each seed" pop))
        (walk-table regen-kind (format #f "regenerate, population ~a: the best of each seed" pop))))))

(define (dynamic-section)
  (let ((fixed (column 'regenerate 'mean-size)) (dyn (column 'dynamic 'mean-size))
        (dyn-limit (column 'dynamic 'limit)))
    (when (and fixed dyn)
      (let ((n (min (length fixed) (length dyn))))
        (plot-series (string-append img-dir "/dynamic-limit-size.svg") (iota n)
                     `(("fixed limit 200: mean controller size" . ,(take fixed n))
                       ("dynamic: mean controller size" . ,(take dyn n))
                       ("dynamic: the per-genome limit" . ,(take dyn-limit n)))
                     #:title "bloat: mean controller size (6 genomes), fixed against dynamic limit"
                     #:y-label "nodes")
        (format #t "~%#### Fixed limit 200 against #:limit 'dynamic (population 100, oversize 'regenerate, the same seeds)~%~%")
        (format #t "| seeds | limit | mean controller size, gen 49 | best controller size | best's intron share | median final Z (m) | mean best fitness |~%")
        (format #t "|---|---|---|---|---|---|---|~%")
        (for-each (lambda (kind label)
                    (let ((have (present kind)))
                      (format #t "| ~a | ~a | ~,1f | ~,1f | ~d% | ~,2f | ~,3f |~%" have label
                              (mean (map (lambda (s) (ref (summary kind s) 'mean-size)) have))
                              (mean (map (lambda (s) (ref (summary kind s) 'best-size)) have))
                              (int (* 100 (mean (map (lambda (s) (ref (summary kind s) 'best-introns)) have))))
                              (median (map (lambda (s) (ref (summary kind s) 'final-z)) have))
                              (mean (map (lambda (s) (ref (summary kind s) 'best-fitness)) have)))))
                  '(regenerate dynamic) '("size 200" "dynamic"))
        (walk-table 'dynamic "dynamic limit: the best of each seed")))))

(define (intron-section)
  (let ((walk (column 'walk 'best-introns)) (fixed (column 'regenerate 'best-introns))
        (dyn (column 'dynamic 'best-introns)))
    (when walk
      (plot-series (string-append img-dir "/introns.svg") (iota (length walk))
                   `(("walk-task, population 500" . ,walk)
                     ,@(if fixed `(("population 100, fixed limit 200" . ,(take fixed (min (length fixed) (length walk))))) '())
                     ,@(if dyn `(("population 100, dynamic limit" . ,(take dyn (min (length dyn) (length walk))))) '()))
                   #:title "share of the best controller's nodes that simplification removes (introns)"
                   #:y-label "intron share")
      (format #t "~%#### Introns in the best controller (mean over the walk seeds)~%~%| generation | intron share |~%|---|---|~%")
      (for-each (lambda (g) (when (< g (length walk)) (format #t "| ~a | ~d% |~%" g (int (* 100 (list-ref walk g))))))
                '(0 5 10 20 30 40 49)))))

(walk-table 'walk "Walk: (evolve walk-task) at population 500 x 50 generations")
(balance-table)
(policy-section 'koza500 'regenerate500 500 "-500")
(policy-section 'koza 'regenerate 100 "-100")
(dynamic-section)
(intron-section)
