;;; examples/experiments/track-run.scm: a tracker of DeepMimic's run clip, built from the walk
;;; tracker (examples/gallery/track-walk.gp) and tuned by CMA-ES (docs/humanoid.md, "Tracking
;;; the run").
;;;
;;;   build/bin/evomotion examples/experiments/track-run.scm --seed S --out DIR
;;;       [--from FILE] [--threads N]
;;;
;;; The run clip is 3.6 times as fast as the walk (3.56 m/s against 0.98) and has a flight
;;; phase; the walk tracker falls after 0.53 s of it. A fitness that scores the root's distance
;;; from the clip's (humanoid-track-fitness) gives CMA-ES nothing to climb once the figure lags
;;; metres behind, so after the first stage the stages score speed. Each stage tunes the
;;; constants of the one before (tune: CMA-ES, structure fixed) on humanoid-track-run-task
;;; (10 s), under the fitness named:
;;;   1. 'up: humanoid-track-fitness, 400 evaluations, step size 0.2 (relative), seed S;
;;;   2-9. 'speed-K: S (3 + exp(-E / 0.15) + 2 min(1, travel)), for S the share of the 10 s
;;;      stayed up, E the mean joint error and travel the root's over the clip's: 600
;;;      evaluations each, 0.15, seeds S + 1 ... S + 8.
;;; (Found by probes on 2026-12-25, docs/humanoid.md "Tracking the run": three more speed
;;; stages, and stages adding 2 exp(-D / 0.5) for the root's mean distance D from the clip's,
;;; found nothing better than stage 9 for seed 1.)
;;; Writes DIR/run.gp (the last stage's best, with the clip in its metadata) and
;;; DIR/summary.scm: each stage's evaluations, fitness, wall and CPU seconds and load, and
;;; humanoid-track-summary of run.gp with its fitness and trajectory hash. Deterministic: the
;;; files depend on S and --from only, never on --threads.
(use-modules (evomotion) (ice-9 getopt-long) (ice-9 format) (srfi srfi-1) (srfi srfi-11))

(define options
  (getopt-long (command-line)
               '((seed (value #t)) (out (value #t) (required? #t)) (from (value #t)) (threads (value #t)))))
(define (number-option name default)
  (let ((v (option-ref options name #f)))
    (if v
        (or (string->number v) (error (format #f "track-run.scm: --~a: not a number: ~a" name v)))
        default)))
(define seed (number-option 'seed 1))
(define threads (number-option 'threads 0))
(define out (option-ref options 'out #f))
(define from (option-ref options 'from
                         (string-append (dirname (dirname (current-filename))) "/gallery/track-walk.gp")))
(unless (file-exists? out) (mkdir out))

(define run-task humanoid-track-run-task)
(define ops (task-operators run-task))

(define (survived run) (/ (exact->inexact (run-steps run)) (run-max-steps run)))
(define (speed-fitness run phase)
  (if (run-failed? run)
      0
      (* (survived run) (+ 3 (exp (- (/ (run-pose-error run) 0.15)))
                           (* 2.0 (min 1.0 (assq-ref (humanoid-track-summary run) 'travel)))))))
(define (over-task c)
  "C's genomes over the run task's creature and operators."
  (make-controller
   (map (lambda (dof) (cons dof (string->genome (genome->string (controller-genome c dof)) ops)))
        (task-dofs run-task))
   #:creature (task-creature-name run-task)))

(define (load-average) (call-with-input-file "/proc/loadavg" read))
(define (cpu-seconds)
  (let ((t (times))) (exact->inexact (/ (+ (tms:utime t) (tms:stime t)) internal-time-units-per-second))))

(define (stage name c task evaluations sigma stage-seed)
  "Tune C on TASK; print and return the best controller with the stage's record."
  (let* ((wall0 (get-internal-real-time)) (cpu0 (cpu-seconds)) (load0 (load-average)))
    (let-values (((best record) (tune c task #:evaluations evaluations #:sigma sigma #:seed stage-seed
                                      #:threads threads #:progress #f)))
      (let* ((run (simulate best run-task))
             (entry `(,name (evaluations . ,(tuning-evaluations record)) (stop . ,(tuning-stop record))
                            (seed . ,stage-seed) (sigma . ,sigma)
                            (stage-fitness . ,((task-fitness task) run 1.0))
                            (fitness . ,(humanoid-track-fitness run 1.0))
                            (summary . ,(humanoid-track-summary run))
                            (wall-seconds . ,(/ (- (get-internal-real-time) wall0) 1.0 internal-time-units-per-second))
                            (cpu-seconds . ,(- (cpu-seconds) cpu0))
                            (load . (,load0 ,(load-average))))))
        (format #t "stage ~a: ~,2f s, travel ~,1f%, root error ~,3f m, joint error ~,3f rad, after ~a evaluations, ~,0f s~%"
                name (assq-ref (humanoid-track-summary run) 'seconds) (* 100 (assq-ref (humanoid-track-summary run) 'travel))
                (run-root-error run) (run-pose-error run) (tuning-evaluations record)
                (assq-ref (cdr entry) 'wall-seconds))
        (force-output)
        (values best entry)))))

(define stages
  ;; (name fitness evaluations sigma seed-offset): see the header
  `((up ,run-task 400 0.2 0)
    ,@(map (lambda (k) `(,(symbol-append 'speed- (string->symbol (number->string k)))
                          ,(task-with run-task #:fitness speed-fitness) 600 0.15 ,k))
           (iota 8 1))))

(define-values (final entries)
  (let loop ((c (over-task (read-controller from))) (left stages) (entries '()))
    (if (null? left)
        (values c (reverse entries))
        (let ((s (car left)))
          (let-values (((best entry) (apply (lambda (name task evaluations sigma offset)
                                              (stage name c task evaluations sigma (+ seed offset)))
                                            s)))
            (loop best (cdr left) (cons entry entries)))))))

(define final-run (simulate final run-task))
;; The last stage scored speed; the file records humanoid-track-run-task's own fitness, so
;; that replay, which scores it on that task, gives the same number.
(write-controller final (string-append out "/run.gp")
                  #:meta `((clip . "deepmimic/humanoid3d_run.txt") (task . humanoid-track-run-task)
                           (fitness . ,(humanoid-track-fitness final-run 1.0)) (phase . 1)))
(define summary
  `((seed . ,seed) (from . ,from) (stages ,@entries)
    (run.gp ,@(humanoid-track-summary final-run)
            (fitness . ,(humanoid-track-fitness final-run 1.0))
            (trajectory-hash . ,(run-trajectory-hash final-run)))))
(call-with-output-file (string-append out "/summary.scm.tmp")
  (lambda (port) (write summary port) (newline port)))
(rename-file (string-append out "/summary.scm.tmp") (string-append out "/summary.scm"))
(let ((s (humanoid-track-summary final-run)))
  (format #t "run.gp: ~,2f s~a, joint error ~,3f rad, root error ~,3f m, travel ~,1f%, hash ~a~%"
          (assq-ref s 'seconds) (if (assq-ref s 'fell) " (fell)" "") (assq-ref s 'pose-error)
          (assq-ref s 'root-error) (* 100 (assq-ref s 'travel)) (run-trajectory-hash final-run)))
