;;; examples/experiments/thesis.scm: the thesis's chapter 5 and 6 experiments with its own
;;; setup (thesis-walk-task, thesis-balance-task, thesis-breeding), docs/experiments.md.
;;;
;;;   build/bin/evomotion examples/experiments/thesis.scm --runs DIR [--seeds 1,2,3]
;;;       [--only koza,regenerate,...] [--pop N] [--generations N] [--threads N] [--report-only]
;;;
;;; Runs every experiment below for each seed (population 500 x 50 generations unless the
;;; experiment says otherwise; --pop and --generations change the size of all but the gens-N
;;; runs, for a quick look: then say so wherever the figures are quoted), each
;;; into DIR/NAME-SEED with checkpoints, so the script can be killed and started again: a
;;; finished run (DIR/NAME-SEED/summary.scm) is skipped, an unfinished one resumed from its
;;; checkpoints. Then it prints one Markdown row per experiment and seed from every summary
;;; in DIR. --report-only only prints. Each summary records the wall time, the best's
;;; replayed run, the mean fitness and the distinct controllers of every generation, and the
;;; exits of the last generation (replayed: how many stopped, failed or ended early).
(use-modules (evomotion) (ice-9 getopt-long) (ice-9 format) (srfi srfi-1))

(define options
  (getopt-long (command-line)
               '((runs (value #t) (required? #t)) (seeds (value #t)) (only (value #t)) (pop (value #t))
                 (generations (value #t))
                 (threads (value #t)) (report-only))))
(define (list-option name default)
  (let ((v (option-ref options name #f)))
    (if v (map (lambda (s) (or (string->number s) (string->symbol s))) (string-split v #\,)) default)))
(define runs-dir (option-ref options 'runs #f))
(define seeds (list-option 'seeds '(1)))
(define pop (let ((v (option-ref options 'pop #f))) (if v (string->number v) 500)))
(define default-generations (let ((v (option-ref options 'generations #f))) (if v (string->number v) 50)))
(define threads (let ((v (option-ref options 'threads #f))) (if v (string->number v) 0)))

;;; The tasks of the experiments, registered so that their checkpoints resume.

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

;;; The experiments: (NAME SECTION TASK EVOLVE-KEYWORDS...), in the order they run.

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
    (gens-60 "5.3.1" ,thesis-walk-task #:generations 60)))

(define only (list-option 'only (map car experiments)))

;;; One run

(define (summary-file dir) (string-append dir "/summary.scm"))

(define (read-summary dir)
  (and (file-exists? (summary-file dir)) (call-with-input-file (summary-file dir) read)))

(define (exits-of task population)
  "The exit reasons of POPULATION's replayed runs on TASK, with how many moved forward a
little (0.2 m < final Z <= 2 m: more than a tenth of a body height, at most one body height)
and then stopped (exit inactive): 6.1.1's loophole; and how many moved forward more than 2 m."
  (let* ((runs (map (lambda (c) (simulate c task)) (vector->list population)))
         (reasons (delete-duplicates (map run-exit-reason runs)))
         (z-of (lambda (run) (- (vector-ref (run-final-position run) 2) (vector-ref (run-scene-offset run) 2)))))
    `((exits . ,(map (lambda (r) (cons r (count (lambda (run) (eq? (run-exit-reason run) r)) runs))) reasons))
      (stopped-early . ,(count (lambda (run)
                                 (and (eq? (run-exit-reason run) 'inactive) (> (z-of run) 0.2) (<= (z-of run) 2.0)))
                               runs))
      (beyond-2m . ,(count (lambda (run) (> (z-of run) 2.0)) runs)))))

(define (run-one name section task seed keywords)
  (let* ((dir (string-append runs-dir "/" (symbol->string name) "-" (number->string seed)))
         (checkpoints (string-append dir "/checkpoints"))
         (generations (or (and (memq #:generations keywords) (cadr (memq #:generations keywords))) default-generations))
         (start (get-internal-real-time))
         (result (if (and (file-exists? checkpoints) (pair? (checkpoint-files checkpoints)))
                     (resume checkpoints #:task task #:threads threads #:out dir)
                     (apply evolve task #:breeding thesis-breeding #:pop pop #:generations generations
                            #:seed seed #:threads threads #:checkpoint checkpoints #:out dir
                            #:progress #f
                            (let loop ((k keywords))  ; the experiment's own keywords, minus #:generations
                              (cond ((null? k) '())
                                    ((eq? (car k) #:generations) (loop (cddr k)))
                                    (else (cons* (car k) (cadr k) (loop (cddr k)))))))))
         (seconds (/ (- (get-internal-real-time) start) 1.0 internal-time-units-per-second))
         (traced (task-with task #:trace '((pos z root))))
         (run (simulate (result-best result) traced))
         (z (run-trace run '(pos z root)))
         (offset (run-scene-offset run))
         (max-steps (task-max-steps task))
         (z-at (lambda (step) (vector-ref z (min step (- (vector-length z) 1)))))
         (rel (lambda (v i) (- (vector-ref v i) (vector-ref offset i))))
         (history (result-history result))
         (summary
          `((name . ,name) (section . ,section) (seed . ,seed) (pop . ,pop) (generations . ,generations)
            (oversize . ,(assq-ref (result-settings result) 'oversize))
            (wall-seconds . ,seconds) (threads . ,threads)
            (best-fitness . ,(result-best-fitness result))
            (final-z . ,(rel (run-final-position run) 2))
            (max-y . ,(rel (run-max-position run) 1))
            (min-forward . ,(run-min-forward run))
            (exit . ,(run-exit-reason run)) (steps . ,(run-steps run))
            (quarters . ,(map (lambda (q) (- (z-at (quotient (* (+ q 1) max-steps) 4))
                                             (z-at (quotient (* q max-steps) 4))))
                              '(0 1 2 3)))
            (mean . ,(map (lambda (e) (assq-ref e 'mean)) history))
            (best . ,(map (lambda (e) (assq-ref e 'best)) history))
            (distinct . ,(map (lambda (e) (assq-ref e 'distinct)) history))
            (mean-size . ,(assq-ref (last history) 'mean-size))
            ,@(exits-of task (result-population result)))))
    (call-with-output-file (summary-file dir) (lambda (port) (write summary port) (newline port)))
    (format #t "~a seed ~a: best ~,3f, final z ~,2f m, ~a, ~,0f s~%" name seed (result-best-fitness result)
            (assq-ref summary 'final-z) (run-exit-reason run) seconds)
    (force-output)))

(unless (option-ref options 'report-only #f)
  (for-each (lambda (seed)
              (for-each (lambda (e)
                          (let ((dir (string-append runs-dir "/" (symbol->string (car e)) "-" (number->string seed))))
                            (when (and (memq (car e) only) (not (read-summary dir)))
                              (run-one (car e) (cadr e) (caddr e) seed (cdddr e)))))
                        experiments))
            seeds))

;;; The table rows

(define (mean-of xs) (if (null? xs) 0.0 (/ (apply + xs) (length xs))))

(define (row s)
  (let ((distinct (assq-ref s 'distinct)) (mean (assq-ref s 'mean)))
    (format #t "| ~a | ~a | ~a | ~a x ~a | ~,3f | ~,2f | ~,2f | ~,2f | ~a @ ~a | ~{~,2f~^ / ~} | ~a / ~a / ~a | ~,3f / ~,3f | ~{~a ~a~^, ~} | ~a | ~a | ~,1f |~%"
            (assq-ref s 'name) (assq-ref s 'section) (assq-ref s 'seed) (assq-ref s 'pop) (assq-ref s 'generations)
            (assq-ref s 'best-fitness) (assq-ref s 'final-z) (assq-ref s 'max-y) (assq-ref s 'min-forward)
            (assq-ref s 'exit) (assq-ref s 'steps) (assq-ref s 'quarters)
            (list-ref distinct (min 10 (- (length distinct) 1))) (list-ref distinct (quotient (length distinct) 2))
            (last distinct)
            (mean-of (take mean (min 10 (length mean)))) (last mean)
            (append-map (lambda (e) (list (car e) (cdr e))) (assq-ref s 'exits))
            (assq-ref s 'stopped-early) (or (assq-ref s 'beyond-2m) "-") (assq-ref s 'wall-seconds))))

(format #t "~%| experiment | thesis | seed | size | best fitness | best's final Z (m) | best's max height (m) | best's min forward | best's exit @ steps | best's Z per quarter (m) | distinct at gen 10 / middle / last | mean fitness, gens 0-9 / last | last generation's exits | moved 0.2-2 m and stopped | moved > 2 m | wall (s) |~%")
(format #t "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|~%")
(for-each (lambda (e)
            (for-each (lambda (seed)
                        (let ((s (read-summary (string-append runs-dir "/" (symbol->string (car e)) "-" (number->string seed)))))
                          (when s (row s))))
                      seeds))
          experiments)
