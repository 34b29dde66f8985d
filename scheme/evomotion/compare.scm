;;; (evomotion compare): finished runs side by side, summarised over seeds.
;;;
;;;   (compare-runs '("out/walk-1" "out/walk-2" "out/walk-3"))   ; prints the table, returns it
;;;   evomotion --compare out/walk-1 out/walk-2 out/walk-3        ; the same from the shell
;;;
;;; Each run is an #:out directory (its stats.tsv, and run.scm when present). The table gives
;;; each run's seed, generations, last-generation best fitness (what best.gp holds) and that
;;; individual's distance, then their median, quartiles, minimum, maximum, mean and standard
;;; deviation over the runs, and the median and quartiles of the generation's best fitness
;;; every few generations, as DEAP's logbooks are summarised. docs/scheme.md, "Comparing runs".
(define-module (evomotion compare)
  #:use-module (evomotion errors)
  #:use-module (evomotion report)
  #:use-module (srfi srfi-1)
  #:use-module (ice-9 format)
  #:export (compare-runs
            quantile))

(define (quantile values q)
  "The Q-quantile (Q in [0, 1]) of the non-empty list of reals VALUES: linear interpolation
between the order statistics at (n - 1) Q (Hyndman and Fan's type 7; R's and numpy's default)."
  (require-argument "quantile" (and (list? values) (pair? values) (every real? values))
                    "the values must be a non-empty list of reals" values)
  (require-argument "quantile" (and (real? q) (<= 0 q 1)) "the quantile must be a real in [0, 1]" q)
  (let* ((v (list->vector (sort (map exact->inexact values) <)))
         (h (* (- (vector-length v) 1) q))
         (lo (inexact->exact (floor h)))
         (hi (min (+ lo 1) (- (vector-length v) 1))))
    (+ (vector-ref v lo) (* (- h lo) (- (vector-ref v hi) (vector-ref v lo))))))

(define (summary values)
  "The spread of the reals VALUES (an alist: n median q1 q3 min max mean sd, sd the sample
standard deviation, 0 for one value); #f for none."
  (and (pair? values)
       (let* ((n (length values)) (mean (/ (apply + values) n))
              (sd (if (= n 1) 0.0
                      (sqrt (/ (apply + (map (lambda (x) (let ((d (- x mean))) (* d d))) values)) (- n 1))))))
         `((n . ,n) (median . ,(quantile values 0.5)) (q1 . ,(quantile values 0.25))
           (q3 . ,(quantile values 0.75)) (min . ,(exact->inexact (apply min values)))
           (max . ,(exact->inexact (apply max values))) (mean . ,(exact->inexact mean))
           (sd . ,(exact->inexact sd))))))

(define (finite-real? x) (and (real? x) (not (nan? x)) (not (inf? x))))

(define (read-run dir)
  "One run's row: dir seed generations best distance, and its settings and task (from run.scm,
'() and #f without it) and its history."
  (let* ((stats (string-append dir "/stats.tsv"))
         (info-file (string-append dir "/run.scm")))
    (unless (file-exists? stats)
      (raise-usage-error "compare-runs" "~a has no stats.tsv (is it a finished run's #:out directory?)" dir))
    (let* ((history (read-stats stats))
           (info (if (file-exists? info-file) (read-run-info info-file) '()))
           (settings (let ((s (assq-ref info 'settings))) (if (list? s) s '())))
           (last-entry (and (pair? history) (last history))))
      (unless last-entry
        (raise-usage-error "compare-runs" "~a records no generation" stats))
      `((dir . ,dir) (seed . ,(assq-ref settings 'seed)) (task . ,(assq-ref info 'task))
        (settings . ,settings) (generations . ,(length history))
        (best . ,(assq-ref last-entry 'best)) (distance . ,(assq-ref last-entry 'distance))
        (history . ,history)))))

(define (differing-settings runs)
  "The settings (other than seed) whose values differ between RUNS: ((KEY VALUE...) ...)."
  (let* ((keys (delete-duplicates (append-map (lambda (r) (map car (assq-ref r 'settings))) runs)))
         (keys (filter (lambda (k) (not (eq? k 'seed))) keys)))
    (filter-map (lambda (k)
                  (let ((vals (map (lambda (r) (assq-ref (assq-ref r 'settings) k)) runs)))
                    (and (not (every (lambda (v) (equal? v (car vals))) vals))
                         (cons k (delete-duplicates vals)))))
                keys)))

(define (by-generation runs every)
  "Every EVERY generations (and the last): (GENERATION . SUMMARY) of the runs' best fitness at
that generation, over the runs that reached it."
  (let* ((longest (apply max (map (lambda (r) (assq-ref r 'generations)) runs)))
         (gens (delete-duplicates (append (iota (quotient (+ longest every -1) every) 0 every)
                                          (list (- longest 1))))))
    (filter-map (lambda (g)
                  (let ((values (filter-map (lambda (r)
                                              (let ((h (assq-ref r 'history)))
                                                (and (< g (length h))
                                                     (let ((b (assq-ref (list-ref h g) 'best)))
                                                       (and (finite-real? b) b)))))
                                            runs)))
                    (and (pair? values) (cons g (summary values)))))
                gens)))

(define (print-table port runs best distance generations differing)
  (define (num x) (if (finite-real? x) (format #f "~,4f" x) "-"))
  (format port "~a~30t ~6@a ~6@a ~12@a ~10@a~%" "run" "seed" "gens" "best" "distance")
  (for-each (lambda (r)
              (format port "~a~30t ~6@a ~6@a ~12@a ~10@a~%" (assq-ref r 'dir)
                      (or (assq-ref r 'seed) "-") (assq-ref r 'generations)
                      (num (assq-ref r 'best)) (num (assq-ref r 'distance))))
            runs)
  (format port "~%over ~a runs~16t ~12@a ~12@a ~12@a ~12@a ~12@a ~12@a ~12@a~%"
          (length runs) "median" "q1" "q3" "min" "max" "mean" "sd")
  (for-each (lambda (row)
              (let ((s (cdr row)))
                (if s
                    (format port "~a~16t ~{~12@a~^ ~}~%" (car row)
                            (map (lambda (k) (num (assq-ref s k))) '(median q1 q3 min max mean sd)))
                    (format port "~a~16t (no finite values)~%" (car row)))))
            `(("best fitness" . ,best) ("distance (m)" . ,distance)))
  (format port "~%the generation's best fitness over the runs~%~a~12t ~4@a ~12@a ~12@a ~12@a~%"
          "generation" "runs" "median" "q1" "q3")
  (for-each (lambda (row)
              (let ((s (cdr row)))
                (format port "~a~12t ~4@a ~12@a ~12@a ~12@a~%" (car row) (assq-ref s 'n)
                        (num (assq-ref s 'median)) (num (assq-ref s 'q1)) (num (assq-ref s 'q3)))))
            generations)
  (unless (null? differing)
    (format port "~%settings that differ between the runs (not only the seed):~%")
    (for-each (lambda (d) (format port "  ~a: ~{~s~^, ~}~%" (car d) (cdr d))) differing)))

(define* (compare-runs dirs #:key (port (current-output-port)) (every #f))
  "(compare-runs DIRS #:port #:every): Compare the finished runs whose #:out directories are the list DIRS (each with stats.tsv;
run.scm, when present, gives the seed and settings): print the table on PORT (#f: print
nothing) and return it as an alist: runs (each run's dir seed task settings generations best
distance), best and distance (their spread over the runs: n median q1 q3 min max mean sd;
quantiles by linear interpolation, sd the sample standard deviation; #f when no run has a
finite value), generations ((GENERATION . SPREAD) of the generation's best fitness every
EVERY generations and at the last, over the runs that reached it; EVERY defaults to about ten
rows) and differing (the settings other than the seed whose values differ, with their values).
best is each run's last-generation best, the fitness best.gp records."
  (require-argument "compare-runs" (and (list? dirs) (pair? dirs) (and-map string? dirs))
                    "the runs must be a non-empty list of directory names" dirs)
  (require-argument "compare-runs" (or (not port) (output-port? port)) "#:port must be #f or an output port" port)
  (require-argument "compare-runs" (or (not every) (and (exact-integer? every) (>= every 1)))
                    "#:every must be #f or a positive integer" every)
  (let* ((runs (map read-run dirs))
         (longest (apply max (map (lambda (r) (assq-ref r 'generations)) runs)))
         (step (or every (max 1 (quotient (+ longest 9) 10))))
         (best (summary (filter finite-real? (map (lambda (r) (assq-ref r 'best)) runs))))
         (distance (summary (filter finite-real? (filter-map (lambda (r) (assq-ref r 'distance)) runs))))
         (generations (by-generation runs step))
         (differing (differing-settings runs)))
    (when port (print-table port runs best distance generations differing))
    `((runs . ,(map (lambda (r) (alist-delete 'history r)) runs))
      (best . ,best) (distance . ,distance) (generations . ,generations) (differing . ,differing))))
