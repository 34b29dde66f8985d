;;; examples/experiments/thesis.scm: the thesis's chapter 5 and 6 experiments with its own
;;; setup (thesis-walk-task, thesis-balance-task, thesis-breeding), and the tables of
;;; docs/experiments.md, "The thesis's own setup", made from the committed run data.
;;;
;;;   build/bin/evomotion examples/experiments/thesis.scm --runs DIR --data DATA
;;;       [--seeds 1,2,3,4,5] [--only koza,regenerate,...] [--threads N]
;;;   build/bin/evomotion examples/experiments/thesis.scm --data DATA --timing [--threads N]
;;;   build/bin/evomotion examples/experiments/thesis.scm --data DATA --report
;;;       [--doc docs/experiments.md [--check]] [--plots DIR]
;;;
;;; Running: every experiment below for each seed (population 500 x 50 generations unless the
;;; experiment says otherwise), each into DIR/NAME-SEED with its checkpoints, so the script can
;;; be killed and started again (a finished run, one with DATA/NAME-SEED/summary.scm, is
;;; skipped; an unfinished one resumes from its checkpoints). A finished run's stats.tsv and
;;; best.gp are copied to DATA/NAME-SEED with summary.scm: the wall and CPU seconds, the
;;; machine's load while it ran, and what only the last population shows (its exits, replayed).
;;;
;;; Timing (--timing): Table 5.1's run sizes as the thesis estimated them, every member run for
;;; the whole 40 s (4445 steps of 0.009 s, no constraint ending a run early), thesis-walk-task
;;; and thesis-breeding otherwise: 500 x 50 to the end, the larger runs for their first
;;; generations (500 x 100 would repeat 500 x 50's generations and then as many more), each
;;; into DATA/table-5-1/POPxGENERATIONS.scm with its wall and CPU seconds per generation, the
;;; steps simulated and the load.
;;;
;;; Reporting (--report): the tables, made from DATA alone: stats.tsv gives every per-generation
;;; figure, best.gp (replayed, and checked against its recorded fitness) every figure of the
;;; best, summary.scm the rest. --doc FILE replaces each block of FILE between
;;; <!-- thesis.scm: NAME --> and <!-- /thesis.scm --> by the table NAME; --check instead exits
;;; with status 1 naming the blocks that differ. --plots DIR writes the SVG plots there.
(use-modules (evomotion) (ice-9 getopt-long) (ice-9 format) (ice-9 rdelim) (ice-9 textual-ports)
             (srfi srfi-1) (srfi srfi-11))

(define options
  (getopt-long (command-line)
               '((runs (value #t)) (data (value #t) (required? #t)) (seeds (value #t)) (only (value #t))
                 (pop (value #t)) (generations (value #t))
                 (threads (value #t)) (report) (doc (value #t)) (check) (plots (value #t)) (timing))))
(define (list-option name default)
  (let ((v (option-ref options name #f)))
    (if v (map (lambda (s) (or (string->number s) (string->symbol s))) (string-split v #\,)) default)))
(define runs-dir (option-ref options 'runs #f))
(define data-dir (option-ref options 'data #f))
(define seeds (list-option 'seeds '(1 2 3 4 5)))
(define threads (let ((v (option-ref options 'threads #f))) (if v (string->number v) 0)))
;; --pop and --generations shrink every run (the gens-N runs keep their N) for a quick look;
;; the committed data is of the thesis's size, 500 x 50.
(define pop (let ((v (option-ref options 'pop #f))) (if v (string->number v) 500)))
(define default-generations (let ((v (option-ref options 'generations #f))) (if v (string->number v) 50)))

;;; Numbers

(define (median xs)
  (let* ((s (sort xs <)) (n (length s)))
    (cond ((zero? n) #f)
          ((odd? n) (list-ref s (quotient n 2)))
          (else (/ (+ (list-ref s (- (quotient n 2) 1)) (list-ref s (quotient n 2))) 2)))))
(define (mean xs) (if (null? xs) #f (/ (apply + xs) (length xs))))
(define (count-text x)
  "A count, or the median of counts (a half when the seeds are even), as text."
  (cond ((not x) "-") ((integer? x) (number->string (inexact->exact x))) (else (format #f "~,1f" x))))
(define (int x) (inexact->exact (round x)))  ; Guile's ~,0f prints "27.", so round to ~d

;;; The tasks of the experiments, registered so that their checkpoints resume and their
;;; best.gp files replay.

(define (style-points-named names)
  "thesis-style-points restricted to NAMES."
  (filter (lambda (sp) (memq (car sp) names)) thesis-style-points))

(define fail-task           ; 5.2's first variant: a constraint exit fails the member
  (register-task! (task-with thesis-walk-task #:name 'thesis-fail-task #:constraints-fail #t)))
(define fewer-checks-task   ; 5.4: no forward, horizontal or height checks, hard or soft
  (register-task! (task-with thesis-walk-task #:name 'thesis-fewer-checks-task #:constraints '(inactivity)
                             #:style-points (style-points-named '(failed axis early-exit)))))
(define loose-beam-task     ; 6.2's variation: reduced constraints (the plane still ends the run)
  (register-task! (task-with thesis-balance-task #:name 'thesis-loose-beam-task #:constraints '(ground-contact))))
;; The rest of appendix C's frame 0 (0 2 1 90 0 90): the root at Z = 1, turned Yrotation 90,
;; Zrotation 0, Xrotation 90; on 6.1's task and 5.4's.
(define appendix-c-start '(#:start-z 1 #:start-rotation (yzx 90 0 90)))
(define start-c-task
  (register-task! (apply task-with thesis-walk-task #:name 'thesis-start-c-task appendix-c-start)))
(define fewer-checks-start-c-task
  (register-task! (apply task-with fewer-checks-task #:name 'thesis-fewer-checks-start-c-task appendix-c-start)))
;; 5.4's "distance between the character and the target position", the target 20 m ahead at
;; the root's resting height (appendix A maps Z over [0, 20] m; the thesis gives no point).
(define target-score '(#:target #(0 1 20) #:score-by target))
(define target-task
  (register-task! (apply task-with thesis-walk-task #:name 'thesis-target-task target-score)))
(define fewer-checks-target-task
  (register-task! (apply task-with fewer-checks-task #:name 'thesis-fewer-checks-target-task target-score)))

;;; The experiments: (NAME SECTION TASK EVOLVE-KEYWORDS...), in the order they run. Every one
;;; evolves with #:breeding thesis-breeding; the keywords given here win over it.

(define experiments
  `((koza "5.5, 6.1" ,thesis-walk-task)
    (regenerate "5.5" ,thesis-walk-task #:oversize regenerate)
    (beam "6.2" ,thesis-balance-task)
    (beam-loose "6.2 reduced constraints" ,loose-beam-task)
    (fail "5.2 failing members" ,fail-task)
    (fewer-checks "5.4" ,fewer-checks-task)
    (gens-20 "5.3.1" ,thesis-walk-task #:generations 20)
    (gens-30 "5.3.1" ,thesis-walk-task #:generations 30)
    (gens-40 "5.3.1" ,thesis-walk-task #:generations 40)
    (gens-60 "5.3.1" ,thesis-walk-task #:generations 60)
    ;; 5.5 under evomotion's own reading of 3.0.3.2's crossover: all six genomes, Koza's 90/10
    (koza-all "5.5, evomotion's crossover" ,thesis-walk-task #:crossover-dofs all #:crossover-point koza)
    ;; appendix C's whole start, and scoring by a target, on the 6.1 and 5.4 rows
    (koza-start-c "6.1, appendix C's start" ,start-c-task)
    (fewer-checks-start-c "5.4, appendix C's start" ,fewer-checks-start-c-task)
    (koza-target "6.1, scored by a target" ,target-task)
    (fewer-checks-target "5.4, scored by a target" ,fewer-checks-target-task)))

(define only (list-option 'only (map car experiments)))

(define (experiment-named name) (assq name experiments))
(define (keyword-ref keywords key default)
  (let ((m (memq key keywords))) (if m (cadr m) default)))

;;; The machine

(define (load-average)
  "The 1-minute load average (/proc/loadavg), or #f."
  (false-if-exception (call-with-input-file "/proc/loadavg" read)))

(define (cpu-seconds)
  "User plus system CPU seconds of this process, every thread."
  (let ((t (times))) (exact->inexact (/ (+ (tms:utime t) (tms:stime t)) internal-time-units-per-second))))

(define (cpu-model)
  (or (false-if-exception
       (call-with-input-file "/proc/cpuinfo"
         (lambda (port)
           (let loop ()
             (let ((line (read-line port)))
               (cond ((eof-object? line) #f)
                     ((string-prefix? "model name" line) (string-trim-both (cadr (string-split line #\:))))
                     (else (loop))))))))
      "unknown"))

;;; 5.5's copy rate under each reading of 3.0.3.2's crossover, on the same parents

(define crossover-readings
  ;; (LABEL . KEYWORDS): thesis-breeding's (k = 1, uniform), and evomotion's (all six, 90/10)
  '(("1 genome, uniform" (crossover-dofs . 1) (crossover-point . uniform))
    ("1 genome, 90/10" (crossover-dofs . 1) (crossover-point . koza))
    ("all genomes, uniform" (crossover-dofs . all) (crossover-point . uniform))
    ("all genomes, 90/10" (crossover-dofs . all) (crossover-point . koza))))

(define static-experiments '(koza koza-all))   ; every checkpoint kept, then bred again

(define (oversized-children origins)
  "The children of a %breed ORIGINS vector whose oversized genomes the policy repaired."
  (count (lambda (o) (or (> (vector-ref o 5) 0) (> (vector-ref o 6) 0))) (vector->list origins)))

(define (static-oversized task checkpoints seed settings)
  "For every checkpoint of the run in CHECKPOINTS (every generation but the last), the
children that break the limit when its population is bred again with the run's own options
under each of crossover-readings: ((GENERATION (LABEL . COUNT) ...) ...), oldest first."
  (let ((base (filter (lambda (e) (memq (car e) (breed-option-names))) settings)))
    (sort
     (filter-map
      (lambda (file)
        (let* ((cp (read-checkpoint file (lambda (text) ((@ (evomotion primitives) %string->controller)
                                                         text (task-operators task) file))))
               (g (checkpoint-ref cp 'generation)))
          (and (< (+ g 1) (assq-ref settings 'generations))
               (cons g (map (lambda (reading)
                              (let ((options (append (cdr reading)
                                                     (remove (lambda (e) (assq (car e) (cdr reading))) base))))
                                (call-with-values
                                    (lambda () ((@ (evomotion primitives) %breed) seed g (checkpoint-ref cp 'population)
                                                (checkpoint-ref cp 'fitness) options))
                                  (lambda (next counts origins) (cons (car reading) (oversized-children origins))))))
                            crossover-readings)))))
      (checkpoint-files checkpoints))
     (lambda (a b) (< (car a) (car b))))))

;;; One run

(define (run-dir name seed) (format #f "~a/~a-~a" runs-dir name seed))
(define (data-run-dir name seed) (format #f "~a/~a-~a" data-dir name seed))
(define (summary-file dir) (string-append dir "/summary.scm"))
(define (read-summary dir)
  (and (file-exists? (summary-file dir)) (call-with-input-file (summary-file dir) read)))

(define (z-of run) (- (vector-ref (run-final-position run) 2) (vector-ref (run-scene-offset run) 2)))

(define (population-figures task population)
  "What only the last population shows, from its replayed runs on TASK: the exit reasons with
their counts; how many moved forward a little (0.2 m < final Z <= 2 m: more than a tenth of
the body's height, at most one height) and then stopped (exit inactive), 6.1.1's loophole;
how many moved forward more than 2 m."
  (let* ((runs (map (lambda (c) (simulate c task)) (vector->list population)))
         (reasons (delete-duplicates (map run-exit-reason runs))))
    `((exits . ,(map (lambda (r) (cons r (count (lambda (run) (eq? (run-exit-reason run) r)) runs))) reasons))
      (stopped-early . ,(count (lambda (run)
                                 (and (eq? (run-exit-reason run) 'inactive) (> (z-of run) 0.2) (<= (z-of run) 2.0)))
                               runs))
      (beyond-2m . ,(count (lambda (run) (> (z-of run) 2.0)) runs)))))

(define (write-datum-atomically datum file)
  "Write DATUM to FILE through a temporary name, so that a killed run leaves no partial file."
  (let ((tmp (string-append file ".tmp")))
    (call-with-output-file tmp (lambda (port) (write datum port) (newline port)))
    (rename-file tmp file)))

(define (copy-file* from to)
  (call-with-output-file to (lambda (out) (display (call-with-input-file from get-string-all) out))))

(define (run-one name section task seed keywords)
  (let* ((dir (run-dir name seed))
         (checkpoints (string-append dir "/checkpoints"))
         (generations (keyword-ref keywords #:generations default-generations))
         (loads '())
         (sample-load (lambda (entry) (let ((l (load-average))) (when l (set! loads (cons l loads)))) #f))
         (start (get-internal-real-time))
         (cpu-start (cpu-seconds))
         (resumed? (and (file-exists? checkpoints) (pair? (checkpoint-files checkpoints))))
         (result (if resumed?
                     (resume checkpoints #:task task #:threads threads #:out dir #:on-generation sample-load
                             #:keep (if (memq name static-experiments) 1000 3)
                             #:progress #f)
                     (apply evolve task #:breeding thesis-breeding #:pop pop #:generations generations
                            #:seed seed #:threads threads #:checkpoint checkpoints #:out dir
                            #:keep (if (memq name static-experiments) 1000 3)
                            #:progress #f #:on-generation sample-load
                            (let loop ((k keywords))  ; the experiment's own keywords, minus #:generations
                              (cond ((null? k) '())
                                    ((eq? (car k) #:generations) (loop (cddr k)))
                                    (else (cons* (car k) (cadr k) (loop (cddr k)))))))))
         (seconds (/ (- (get-internal-real-time) start) 1.0 internal-time-units-per-second))
         (cpu (- (cpu-seconds) cpu-start))
         (summary
          `((name . ,name) (section . ,section) (seed . ,seed) (pop . ,pop) (generations . ,generations)
            (settings . ,(result-settings result))
            (best-fitness . ,(result-best-fitness result))
            (wall-seconds . ,seconds) (cpu-seconds . ,cpu) (threads . ,(if (zero? threads) 'all threads))
            (resumed . ,resumed?)
            (load-mean . ,(if (null? loads) #f (/ (apply + loads) (length loads))))
            (load-max . ,(if (null? loads) #f (apply max loads)))
            (cpu-model . ,(cpu-model))
            ,@(population-figures task (result-population result))
            ,@(if (memq name static-experiments)
                  `((static-oversized . ,(static-oversized task checkpoints seed (result-settings result))))
                  '())))
         (out (data-run-dir name seed)))
    (unless (file-exists? data-dir) (mkdir data-dir))
    (unless (file-exists? out) (mkdir out))
    (copy-file* (string-append dir "/stats.tsv") (string-append out "/stats.tsv"))
    (copy-file* (string-append dir "/best.gp") (string-append out "/best.gp"))
    (write-datum-atomically summary (summary-file out))
    (format #t "~a seed ~a: best ~,3f, ~,0f s wall, ~,0f s CPU, load ~,1f~%" name seed
            (result-best-fitness result) seconds cpu (or (assq-ref summary 'load-mean) 0))
    (force-output)))

;;; Table 5.1: timing runs

(define table-5-1
  ;; (POP GENERATIONS DAYS GENERATIONS-MEASURED): the thesis's rows and how much of each runs
  '((10000 100 462 1) (1000 100 46 2) (500 100 23 #f) (500 50 11 50)))
(define timing-steps 4445)  ; 40 s of 0.009 s steps (4444.4)

(define (timing-file pop generations) (format #f "~a/table-5-1/~ax~a.scm" data-dir pop generations))

(define (timing-run pop generations measured)
  (let* ((task (task-with thesis-walk-task #:max-steps timing-steps #:constraints 'none))
         (start (get-internal-real-time)) (cpu0 (cpu-seconds))
         (marks '()) (loads '()))
    ((@ (evomotion primitives) %profile-start!))
    (evolve task #:breeding thesis-breeding #:pop pop #:generations generations #:seed 1 #:threads threads
            #:progress #f
            #:on-generation (lambda (entry)
                              (set! marks (cons (list (assq-ref entry 'generation)
                                                      (/ (- (get-internal-real-time) start) 1.0 internal-time-units-per-second)
                                                      (- (cpu-seconds) cpu0))
                                                marks))
                              (let ((l (load-average))) (when l (set! loads (cons l loads))))
                              (and (>= (+ (assq-ref entry 'generation) 1) measured) 'stop)))
    ((@ (evomotion primitives) %profile-stop!))
    (let* ((batches ((@ (evomotion primitives) %profile-batches)))
           (episodes (apply + (map vector-length batches)))
           (steps (apply + (map (lambda (b) (apply + (vector->list b))) batches)))
           (full (apply + (map (lambda (b) (count (lambda (n) (= n timing-steps)) (vector->list b))) batches)))
           (out (timing-file pop generations)))
      (unless (file-exists? (string-append data-dir "/table-5-1")) (mkdir (string-append data-dir "/table-5-1")))
      (write-datum-atomically
                 `((pop . ,pop) (generations . ,generations) (measured . ,measured) (max-steps . ,timing-steps)
                   (marks . ,(reverse marks)) (episodes-simulated . ,episodes) (steps . ,steps)
                   (full-length . ,full) (threads . ,(if (zero? threads) 'all threads))
                   (load-mean . ,(and (pair? loads) (mean loads))) (load-max . ,(and (pair? loads) (apply max loads)))
                   (cpu-model . ,(cpu-model)))
                 out)
      (format #t "table 5.1 ~a x ~a: ~a generation~:p in ~,0f s wall, ~,0f s CPU~%" pop generations measured
              (cadr (car marks)) (caddr (car marks))))))

(when (option-ref options 'timing #f)
  (for-each (lambda (row)
              (let ((pop (car row)) (generations (cadr row)) (measured (cadddr row)))
                (when (and measured (not (file-exists? (timing-file pop generations))))
                  (timing-run pop generations measured))))
            table-5-1))

(unless (or (option-ref options 'report #f) (option-ref options 'timing #f))
  (unless runs-dir (error "--runs DIR is needed to run the experiments"))
  (unless (file-exists? runs-dir) (mkdir runs-dir))
  (for-each (lambda (seed)
              (for-each (lambda (e)
                          (when (and (memq (car e) only) (not (read-summary (data-run-dir (car e) seed))))
                            (run-one (car e) (cadr e) (caddr e) seed (cdddr e))))
                        experiments))
            seeds))

;;; The report: every table from DATA alone

(define (summary-of name seed) (read-summary (data-run-dir name seed)))
(define (seeds-of name) (filter (lambda (s) (summary-of name s)) seeds))

(define stats-cache (make-hash-table))
(define (stats-of name seed)
  "The rows of DATA/NAME-SEED/stats.tsv (read-stats), oldest first."
  (let ((key (format #f "~a-~a" name seed)))
    (or (hash-ref stats-cache key)
        (let ((rows (read-stats (string-append (data-run-dir name seed) "/stats.tsv"))))
          (hash-set! stats-cache key rows)
          rows))))
(define (stat name seed g key)
  "KEY of generation G (by its generation column) in NAME-SEED's stats.tsv."
  (let ((row (find (lambda (r) (= (assq-ref r 'generation) g)) (stats-of name seed))))
    (and row (assq-ref row key))))
(define (last-generation name seed) (assq-ref (last (stats-of name seed)) 'generation))
(define (column name seed key) (map (lambda (r) (assq-ref r key)) (stats-of name seed)))

(define best-cache (make-hash-table))
(define (best-of name seed)
  "The best of NAME-SEED, replayed from its best.gp: its fitness (which must be the one the file
records), and from a traced run its final Z, lowest forward component, exit, steps, Z gained
per quarter of the run, highest point and highest point after its landing (relative to the
floor the figure starts over)."
  (let ((key (format #f "~a-~a" name seed)))
    (or (hash-ref best-cache key)
        (let* ((file (string-append (data-run-dir name seed) "/best.gp"))
               (c (read-controller file))
               (recorded (assq-ref (controller-meta c) 'fitness)))
          (let-values (((fitness run0) (replay file)))
            (unless (equal? fitness recorded)
              (error "best.gp does not replay to its recorded fitness:" file recorded fitness))
            (let* ((t (controller-task c))
                   (run (simulate c (task-with t #:trace '((pos z root)))))
                   (z (run-trace run '(pos z root)))
                   (offset (run-scene-offset run))
                   (max-steps (task-max-steps t))
                   (z-at (lambda (step) (vector-ref z (min step (- (vector-length z) 1)))))
                   (rel-y (lambda (y) (- y (vector-ref offset 1))))
                   (landed (run-max-y-after-landing run))
                   (figures
                    `((fitness . ,fitness) (final-z . ,(z-of run)) (min-forward . ,(run-min-forward run))
                      (exit . ,(run-exit-reason run)) (steps . ,(run-steps run))
                      (quarters . ,(map (lambda (q) (- (z-at (quotient (* (+ q 1) max-steps) 4))
                                                       (z-at (quotient (* q max-steps) 4))))
                                        '(0 1 2 3)))
                      (max-y . ,(rel-y (vector-ref (run-max-position run) 1)))
                      (landing-step . ,(run-landing-step run))
                      (after-landing . ,(and landed (rel-y landed)))
                      (hash . ,(run-trajectory-hash run)))))
              (unless (run=? run0 (simulate c t)) (error "replay is not deterministic:" file))
              (hash-set! best-cache key figures)
              figures))))))
(define (best name seed key) (assq-ref (best-of name seed) key))

(define (exits-text s)
  (string-join (map (lambda (e) (format #f "~a ~a" (car e) (cdr e)))
                    (sort (assq-ref s 'exits) (lambda (a b) (> (cdr a) (cdr b)))))
               ", "))
(define (copies name seed) (apply + (filter integer? (column name seed 'oversized))))
(define (middle-generation name seed) (quotient (+ (last-generation name seed) 1) 2))

(define (rows-table names)
  (with-output-to-string
    (lambda ()
      (format #t "| experiment | seed | best fitness | best's final Z (m) | min forward | best's exit @ steps | best's Z per quarter (m) | distinct at gen 10 / middle / last, of 500 | mean fitness, gens 0-9 / last | oversized children, all generations | last generation's exits | moved 0.2-2 m and stopped / moved > 2 m | wall (s) | CPU (s) | load |~%")
      (format #t "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|~%")
      (for-each
       (lambda (name)
         (for-each
          (lambda (seed)
            (let ((s (summary-of name seed)) (g (last-generation name seed)))
              (format #t "| ~a | ~a | ~,3f | ~,2f | ~,2f | ~a @ ~a | ~{~,2f~^ / ~} | ~a / ~a / ~a | ~,3f / ~,3f | ~a | ~a | ~a / ~a | ~d | ~d | ~,1f |~%"
                      name seed (best name seed 'fitness) (best name seed 'final-z) (best name seed 'min-forward)
                      (best name seed 'exit) (best name seed 'steps) (best name seed 'quarters)
                      (stat name seed 10 'distinct) (stat name seed (middle-generation name seed) 'distinct)
                      (stat name seed g 'distinct)
                      (mean (filter number? (map (lambda (k) (stat name seed k 'mean)) (iota 10)))) (stat name seed g 'mean)
                      (copies name seed) (exits-text s) (assq-ref s 'stopped-early) (assq-ref s 'beyond-2m)
                      (int (assq-ref s 'wall-seconds)) (int (assq-ref s 'cpu-seconds)) (or (assq-ref s 'load-mean) 0))))
          (seeds-of name)))
       names))))

(define (medians-table names)
  (with-output-to-string
    (lambda ()
      (format #t "| experiment | seeds | best fitness | best's final Z (m) | distinct in the last generation | mean fitness, last generation | moved > 2 m | oversized children | best fitness by seed |~%")
      (format #t "|---|---|---|---|---|---|---|---|---|~%")
      (for-each
       (lambda (name)
         (let ((have (seeds-of name)))
           (unless (null? have)
             (let ((each (lambda (f) (map f have))))
               (format #t "| ~a | ~a | ~,3f | ~,2f | ~a | ~,3f | ~a | ~a | ~{~,3f~^, ~} |~%" name
                       (string-join (map number->string have) ", ")
                       (median (each (lambda (s) (best name s 'fitness))))
                       (median (each (lambda (s) (best name s 'final-z))))
                       (count-text (median (each (lambda (s) (stat name s (last-generation name s) 'distinct)))))
                       (median (each (lambda (s) (stat name s (last-generation name s) 'mean))))
                       (count-text (median (each (lambda (s) (assq-ref (summary-of name s) 'beyond-2m)))))
                       (count-text (median (each (lambda (s) (copies name s)))))
                       (each (lambda (s) (best name s 'fitness))))))))
       names))))

(define (series name key have)
  "KEY per generation, the mean over NAME's seeds HAVE (as far as every one goes)."
  (let* ((cols (map (lambda (s) (column name s key)) have)))
    (if (null? cols) '()
        (let ((n (apply min (map length cols))))
          (map (lambda (g) (exact->inexact (mean (map (lambda (c) (list-ref c g)) cols)))) (iota n))))))

(define (figure-5-1-seeds)
  "The seeds both koza and regenerate have run: Figure 5.1 compares the two on the same seeds."
  (lset-intersection = (seeds-of 'koza) (seeds-of 'regenerate)))

(define (figure-5-1-table)
  (let* ((both (figure-5-1-seeds))
         (km (series 'koza 'mean both)) (rm (series 'regenerate 'mean both))
         (kd (series 'koza 'distinct both)) (rd (series 'regenerate 'distinct both))
         (ko (series 'koza 'oversized both)) (ro (series 'regenerate 'oversized both))
         (n (min (length km) (length rm))))
    (with-output-to-string
      (lambda ()
        (format #t "| generation | koza mean fitness | regenerate mean fitness | koza distinct | regenerate distinct | koza copies | regenerate regenerated |~%")
        (format #t "|---|---|---|---|---|---|---|~%")
        (for-each (lambda (g)
                    (when (< g n)
                      (format #t "| ~a | ~,3f | ~,3f | ~,1f | ~,1f | ~,1f | ~,1f |~%" g (list-ref km g) (list-ref rm g)
                              (list-ref kd g) (list-ref rd g) (list-ref ko g) (list-ref ro g))))
                  '(0 1 2 3 5 10 15 20 25 30 35 40 45 49))
        (format #t "~%(means over seeds ~{~a~^, ~}; \"copies\" and \"regenerated\" are the oversized children of each generation)~%"
                both)
        (for-each (lambda (seed)
                    (let* ((a (column 'koza seed 'mean)) (b (column 'regenerate seed 'mean))
                           (differ (filter (lambda (g) (not (= (list-ref a g) (list-ref b g))))
                                           (iota (min (length a) (length b))))))
                      (format #t "~%Seed ~a: the two runs' mean fitness ~a." seed
                              (if (null? differ) "is the same in every generation (no child was ever oversized)"
                                  (format #f "first differs at generation ~a" (car differ))))))
                  both)
        (newline)))))

(define (sweep-table)
  (with-output-to-string
    (lambda ()
      (format #t "| N | seeds | best fitness | best's final Z (m) | distinct in the last generation, of 500 | mean fitness, last generation | moved > 2 m | best fitness by seed |~%")
      (format #t "|---|---|---|---|---|---|---|---|~%")
      (for-each
       (lambda (name n)
         (let ((have (seeds-of name)))
           (unless (null? have)
             (format #t "| ~a | ~a | ~,3f | ~,2f | ~a | ~,3f | ~a | ~{~,3f~^, ~} |~%" n
                     (string-join (map number->string have) ", ")
                     (median (map (lambda (s) (best name s 'fitness)) have))
                     (median (map (lambda (s) (best name s 'final-z)) have))
                     (count-text (median (map (lambda (s) (stat name s (last-generation name s) 'distinct)) have)))
                     (median (map (lambda (s) (stat name s (last-generation name s) 'mean)) have))
                     (count-text (median (map (lambda (s) (assq-ref (summary-of name s) 'beyond-2m)) have)))
                     (map (lambda (s) (best name s 'fitness)) have)))))
       '(gens-20 gens-30 gens-40 koza gens-60) '("20" "30" "40" "50 (`koza`)" "60")))))

(define (copies-table)
  (with-output-to-string
    (lambda ()
      (format #t "| seed | reading | oversized children (copies), gens 1-49 | share of the bred children (499 a generation) | distinct at gen 25 / 49 | mean fitness, gen 49 | best fitness | best's final Z (m) |~%")
      (format #t "|---|---|---|---|---|---|---|---|~%")
      (for-each
       (lambda (seed)
         (for-each
          (lambda (name label)
            (when (summary-of name seed)
              (let ((c (copies name seed)) (g (last-generation name seed)))
                (format #t "| ~a | ~a | ~a | ~,1f% | ~a / ~a | ~,3f | ~,3f | ~,2f |~%" seed label c
                        (* 100.0 (/ c (* 499 g))) (stat name seed 25 'distinct) (stat name seed g 'distinct)
                        (stat name seed g 'mean) (best name seed 'fitness) (best name seed 'final-z)))))
          '(koza koza-all) '("thesis-breeding's: 1 genome, uniform" "evomotion's: all 6, 90/10")))
       seeds))))

(define (static-table)
  (with-output-to-string
    (lambda ()
      (format #t "| the parents of | generations | ~{~a~^ | ~} |~%" (map car crossover-readings))
      (format #t "|---|---|~{~a~}~%" (map (lambda (r) "---|") crossover-readings))
      (for-each
       (lambda (name label)
         (let ((rows (append-map (lambda (s) (or (assq-ref (summary-of name s) 'static-oversized) '()))
                                 (seeds-of name))))
           (unless (null? rows)
             (format #t "| ~a (~a seed~:p) | 0-48 | ~{~,1f~^ | ~} |~%" label (length (seeds-of name))
                     (map (lambda (r) (exact->inexact (mean (map (lambda (row) (assoc-ref (cdr row) (car r))) rows))))
                          crossover-readings)))))
       '(koza koza-all) '("`koza` runs" "`koza-all` runs")))))

(define (static-check)
  "The re-bred counts under each run's own reading against its stats.tsv: how many agree."
  (let ((checks
         (append-map
          (lambda (name label)
            (append-map (lambda (seed)
                          (map (lambda (row)
                                 (equal? (assoc-ref (cdr row) label) (stat name seed (+ (car row) 1) 'oversized)))
                               (or (assq-ref (summary-of name seed) 'static-oversized) '())))
                        (seeds-of name)))
          '(koza koza-all) '("1 genome, uniform" "all genomes, 90/10"))))
    (format #f "Re-bred under its own reading, each generation's parents give the oversized children its stats.tsv records in ~a of ~a generations.~%"
            (count identity checks) (length checks))))

(define (beam-table)
  (with-output-to-string
    (lambda ()
      (format #t "| experiment | seed | best's exit @ steps | best's final Z (m) | best's highest point (m; the start is 2) | best's landing step | best's highest point after landing (m) | last generation's exits |~%")
      (format #t "|---|---|---|---|---|---|---|---|~%")
      (for-each
       (lambda (name)
         (for-each
          (lambda (seed)
            (format #t "| ~a | ~a | ~a @ ~a | ~,2f | ~,2f | ~a | ~a | ~a |~%" name seed (best name seed 'exit)
                    (best name seed 'steps) (best name seed 'final-z) (best name seed 'max-y)
                    (or (best name seed 'landing-step) "none")
                    (let ((h (best name seed 'after-landing))) (if h (format #f "~,2f" h) "-"))
                    (exits-text (summary-of name seed))))
          (seeds-of name)))
       '(beam beam-loose)))))

(define (coverage-table)
  "Which seeds of each experiment have run data: the rows that ran on the preset as it is now."
  (with-output-to-string
    (lambda ()
      (format #t "| experiment | thesis | seeds run | not yet run, of seeds ~a |~%"
              (string-join (map number->string seeds) ", "))
      (format #t "|---|---|---|---|~%")
      (for-each (lambda (e)
                  (let* ((have (seeds-of (car e))) (missing (lset-difference = seeds have))
                         (text (lambda (l) (if (null? l) "none" (string-join (map number->string l) ", ")))))
                    (format #t "| `~a` | ~a | ~a | ~a |~%" (car e) (cadr e) (text have) (text missing))))
                experiments))))

(define tables
  ;; (NAME . THUNK): the blocks docs/experiments.md takes from this script.
  `((coverage . ,coverage-table)
    (rows . ,(lambda () (rows-table '(koza regenerate fail fewer-checks beam beam-loose))))
    (medians . ,(lambda () (medians-table '(koza regenerate fail fewer-checks beam beam-loose koza-all))))
    (figure-5-1 . ,figure-5-1-table)
    (sweep-rows . ,(lambda () (rows-table '(gens-20 gens-30 gens-40 koza gens-60))))
    (sweep . ,sweep-table)
    (copies . ,copies-table)
    (copies-rebred . ,(lambda () (string-append (static-table) "\n" (static-check))))
    (beam . ,beam-table)
    (start-target-rows . ,(lambda () (rows-table '(koza koza-start-c koza-target fewer-checks fewer-checks-start-c
                                                   fewer-checks-target))))
    (start-target . ,(lambda () (medians-table '(koza koza-start-c koza-target fewer-checks fewer-checks-start-c
                                                 fewer-checks-target))))
    (table-5-1 . ,(lambda () (table-5-1-table)))))

(define (table-5-1-table)
  (let* ((read-timing (lambda (pop generations)
                        (let ((f (timing-file pop generations))) (and (file-exists? f) (call-with-input-file f read)))))
         (base (read-timing 500 50))
         (per-generation
          ;; (WALL CPU) seconds per generation of a run of POP: measured where that size ran
          (lambda (pop)
            (let ((t (if (= pop 500) base (read-timing pop 100))))
              (and t (let* ((m (assq-ref t 'marks)) (last-mark (last m)) (n (+ (car last-mark) 1)))
                       (list (/ (cadr last-mark) n) (/ (caddr last-mark) n) t)))))))
    (with-output-to-string
      (lambda ()
        (format #t "| population | generations | the thesis's estimate (days, 40 s per member) | evomotion, measured | wall time | CPU time | thesis / evomotion (wall) | load while measured |~%")
        (format #t "|---|---|---|---|---|---|---|---|~%")
        (for-each
         (lambda (row)
           (let* ((pop (car row)) (generations (cadr row)) (days (caddr row)) (pg (per-generation pop)))
             (when pg
               (let* ((t (caddr pg)) (wall (* (car pg) generations)) (cpu (* (cadr pg) generations))
                      (measured (+ (car (last (assq-ref t 'marks))) 1)))
                 (format #t "| ~a | ~a | ~a | ~a | ~a | ~a | ~d | ~,1f |~%" pop generations days
                         (cond ((= measured generations) "the whole run")
                               ((not (cadddr row)) (format #f "the ~a x ~a run's generations, times ~a" (assq-ref t 'pop)
                                                           (assq-ref t 'generations) (/ generations measured)))
                               (else (format #f "the first ~a generation~:p, times ~a" measured (/ generations measured))))
                         (duration wall) (duration cpu) (int (/ (* days 86400) wall)) (or (assq-ref t 'load-mean) 0))))))
         table-5-1)))))

(define (duration seconds)
  (cond ((< seconds 120) (format #f "~a s" (int seconds)))
        ((< seconds 7200) (format #f "~,1f min" (/ seconds 60)))
        ((< seconds (* 2 86400)) (format #f "~,1f h" (/ seconds 3600)))
        (else (format #f "~,1f days" (/ seconds 86400)))))

(define (plots dir)
  (let* ((both (figure-5-1-seeds))
         (km (series 'koza 'mean both)) (rm (series 'regenerate 'mean both))
         (kd (series 'koza 'distinct both)) (rd (series 'regenerate 'distinct both))
         (n (min (length km) (length rm))))
    (when (> n 0)
      (plot-series (string-append dir "/fig-5-1-thesis-preset.svg") (iota n)
                   `(("koza: mean fitness" . ,(take km n)) ("regenerate: mean fitness" . ,(take rm n)))
                   #:title (format #f "Figure 5.1 on the thesis preset: average fitness per generation, mean of seeds ~{~a~^, ~}"
                                   both)
                   #:y-label "average fitness")
      (plot-series (string-append dir "/fig-5-1-thesis-preset-distinct.svg") (iota n)
                   `(("koza" . ,(take kd n)) ("regenerate" . ,(take rd n)))
                   #:title "distinct controllers per generation (of 500), mean over the same seeds"
                   #:y-label "distinct controllers"))))

(define (replace-blocks text)
  "TEXT with every <!-- thesis.scm: NAME --> ... <!-- /thesis.scm --> block made again; and
the names of the blocks that changed."
  (let loop ((rest text) (out '()) (changed '()))
    (let ((start (string-contains rest "<!-- thesis.scm: ")))
      (if (not start)
          (values (apply string-append (reverse (cons rest out))) (reverse changed))
          (let* ((name-end (string-contains rest " -->" start))
                 (name (string->symbol (substring rest (+ start 17) name-end)))
                 (body-start (+ name-end 4))
                 (end (or (string-contains rest "<!-- /thesis.scm -->" body-start)
                          (error "an unclosed block:" name)))
                 (make (or (assq-ref tables name) (error "no table named" name)))
                 (body (string-append "\n" ((lambda (t) t) (make)) "\n")))
            (loop (substring rest end)
                  (cons* body (substring rest 0 body-start) out)
                  (if (string=? body (substring rest body-start end)) changed (cons name changed))))))))

(when (option-ref options 'report #f)
  (let ((doc (option-ref options 'doc #f)) (plot-dir (option-ref options 'plots #f)))
    (when plot-dir (plots plot-dir))
    (if doc
        (let ((text (call-with-input-file doc get-string-all)))
          (let-values (((new changed) (replace-blocks text)))
            (cond ((option-ref options 'check #f)
                   (if (null? changed)
                       (format #t "~a: every block matches the data in ~a~%" doc data-dir)
                       (begin (format #t "~a: these blocks differ from the data in ~a: ~a~%" doc data-dir changed)
                              (exit 1))))
                  (else
                   (call-with-output-file (string-append doc ".tmp") (lambda (p) (display new p)))
                   (rename-file (string-append doc ".tmp") doc)
                   (format #t "~a: ~a block~:p made again (~a changed)~%" doc (length changed) changed)))))
        (for-each (lambda (t) (format #t "~%#### ~a~%~%~a" (car t) ((cdr t)))) tables))))
