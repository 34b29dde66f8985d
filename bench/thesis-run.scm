;;; bench/thesis-run.scm: the thesis's final experiment (5.3.1) through the same evolve users call,
;;; timed. Run by bench/thesis-run (which adds the core calibration) or directly:
;;;
;;;   build/bin/evomotion bench/thesis-run.scm [--pop N] [--generations N] [--threads N] [--seed N]
;;;                                            [--task thesis|walk|stand] [--bvh FILE [--limits FILE]]
;;;
;;; thesis-walk-task, the thesis's own setup (its hard constraints on, at most 2500 steps;
;;; --task walk runs the tuned walk-task instead, whose walkers survive longer and so cost more
;;; steps: docs/tuning.md; --task stand runs stand-task), --bvh FILE puts the BVH figure FILE
;;; (with the limits sidecar --limits) in the task instead of the Sims creature, population 500, 50 generations,
;;; 2 simulation threads; the thesis task breeds with thesis-breeding (tournament 10, crossover
;;; 0.9, mutation 0.1 per crossover child, size limit 200 with the 10% buffer of the current
;;; size, Koza's whole-child oversize policy: docs/evolution.md), the others with evolve's
;;; defaults (the same tournament, crossover, mutation rate and size limit, 'mixed oversize). Prints
;;; `name: value unit` lines. Shares of time are of the run's 2-core capacity (threads x wall):
;;; the workers' time split into dWorldStep, genome evaluation, the rest of the step loop and the
;;; episode set-up; the Guile thread's time into breeding, the cache and glue of %evaluate and
;;; Scheme (fitness, statistics, the loop), during which the workers wait. The counters come
;;; from (%profile) (scheme/profile_glue.cpp); run records are the same with them on.
(use-modules (evomotion) (ice-9 getopt-long) (ice-9 format)
             ((evomotion primitives) #:select (%profile-start! %profile-stop! %profile)))

(define options
  (getopt-long (command-line)
               '((pop (value #t)) (generations (value #t)) (threads (value #t)) (seed (value #t))
                 (task (value #t)) (floor-sample (value #t)) (floor-reps (value #t))
                 (bvh (value #t)) (limits (value #t)))))
(define (number-option name default)
  "The numeric command-line option NAME, or DEFAULT."
  (let ((v (option-ref options name #f))) (if v (string->number v) default)))

(define pop (number-option 'pop 500))
(define generations (number-option 'generations 50))
(define threads (number-option 'threads 2))
(define seed (number-option 'seed 1))
(define floor-sample (number-option 'floor-sample 20))  ; controllers replayed for the floor
(define floor-reps (number-option 'floor-reps 5))       ; repetitions of that replay
(for-each (lambda (name value)
            (unless (and (exact-integer? value) (if (eq? name 'seed) (>= value 0) (positive? value)))
              (format (current-error-port) "thesis-run: --~a expects a ~a integer, got ~s~%" name
                      (if (eq? name 'seed) "non-negative" "positive")
                      (option-ref options name #f))
              (exit 2)))
          '(pop generations threads seed floor-sample floor-reps)
          (list pop generations threads seed floor-sample floor-reps))
(define base-task
  (let ((name (option-ref options 'task "thesis")))
    (cond ((equal? name "thesis") thesis-walk-task)
          ((equal? name "walk") walk-task)
          ((equal? name "stand") stand-task)
          (else (format (current-error-port) "thesis-run: --task expects thesis, walk or stand, got ~s~%" name)
                (exit 2)))))
(define task
  (let ((bvh (option-ref options 'bvh #f)))
    (if bvh
        (task-with base-task #:creature (bvh->creature bvh #:limits (option-ref options 'limits #f)))
        base-task)))

(define (now)
  "Wall-clock seconds."
  (/ (get-internal-real-time) 1.0 internal-time-units-per-second))

(define (figure name value unit)
  "Print one `name: value unit` line."
  (format #t "~a: ~a ~a~%" name value unit))

(define bug-reported #f)  ; set when a share lies outside 0-100%: the exit status becomes 1

(define (share name part whole)
  "Print the share PART of WHOLE as NAME in %, unless it lies outside 0-100%: a part measured
larger than its whole (or negative) is a bug in the measurement, reported on stderr instead."
  (let ((s (if (zero? whole) 0.0 (* 100.0 (/ part whole)))))
    (if (and (>= s 0.0) (<= s 100.0))
        (figure name (format #f "~,2f" s) "%")
        (begin
          (format (current-error-port)
                  "thesis-run: bug: share ~a is ~,2f%, outside 0-100% (part ~a of whole ~a); not printed~%"
                  name s part whole)
          (set! bug-reported #t)))))

(define (median xs)
  "The median of the list of reals XS (the mean of the middle two for an even count)."
  (let* ((v (list->vector (sort xs <))) (n (vector-length v)))
    (if (odd? n)
        (vector-ref v (quotient n 2))
        (/ (+ (vector-ref v (- (quotient n 2) 1)) (vector-ref v (quotient n 2))) 2))))

(define (spread name xs unit decimals)
  "Print NAME_median, NAME_min, NAME_max and NAME_reps of the list of reals XS."
  (let ((fmt (lambda (x) (format #f "~,vf" decimals x))))
    (figure (string-append name "_median") (fmt (median xs)) unit)
    (figure (string-append name "_min") (fmt (apply min xs)) unit)
    (figure (string-append name "_max") (fmt (apply max xs)) unit)
    (figure (string-append name "_reps") (length xs) "reps")))

(define generation-seconds '())  ; wall time of each generation, newest first
(define last-mark #f)

(format #t "task: ~a name~%" (task-name task))
(format #t "creature: ~a name~%" (task-creature-name task))
(%profile-start!)
(define start (now))
(set! last-mark start)
(define result
  (evolve task #:pop pop #:generations generations #:seed seed #:threads threads
          #:breeding (if (eq? base-task thesis-walk-task) thesis-breeding '())
          #:progress #f
          #:on-generation (lambda (entry)
                            (let ((t (now)))
                              (set! generation-seconds (cons (- t last-mark) generation-seconds))
                              (set! last-mark t)
                              (format (current-error-port) "gen ~a best ~,4f mean size ~,1f distinct ~a ~,2fs~%"
                                      (assq-ref entry 'generation) (assq-ref entry 'best)
                                      (assq-ref entry 'mean-size) (assq-ref entry 'distinct)
                                      (car generation-seconds))
                              ;; stderr to a file is block-buffered: show each line as it comes
                              (force-output (current-error-port)))
                            #f)))
(define wall (- (now) start))
(%profile-stop!)

(define p (%profile))
(define (p-ref key) (assq-ref p key))
(define capacity (* (p-ref 'threads) wall))          ; thread-seconds the run had
(define episode (p-ref 'worker-episode-seconds))
(define loop-seconds (p-ref 'worker-step-loop-seconds))
(define world-step (p-ref 'worker-world-step-seconds))
(define genome (p-ref 'worker-genome-seconds))
(define simulating (p-ref 'simulate-seconds))
(define evaluate (p-ref 'evaluate-seconds))
(define breed (p-ref 'breed-seconds))
(define guile-rest (- wall evaluate breed))           ; fitness, statistics, the loop itself
(define glue (- evaluate simulating))                    ; cache lookups, wrapping the records
(define steps (p-ref 'steps))

(figure "pop" pop "individuals")
(figure "generations" (+ 1 (result-generation result)) "generations")
(figure "threads" (p-ref 'threads) "threads")
(figure "wall_time" (format #f "~,1f" wall) "s")
(figure "wall_time_minutes" (format #f "~,2f" (/ wall 60)) "min")
(figure "evaluations" (p-ref 'evaluated) "evals")
(figure "evaluations_per_second" (format #f "~,1f" (/ (p-ref 'evaluated) wall)) "evals/s")
(figure "simulated_episodes" (p-ref 'simulated) "episodes")
(figure "simulated_episodes_per_second" (format #f "~,1f" (/ (p-ref 'simulated) wall)) "episodes/s")
(figure "steps_simulated" steps "steps")
(figure "mean_steps_per_episode" (format #f "~,1f" (if (zero? (p-ref 'simulated)) 0 (/ steps (p-ref 'simulated)))) "steps")
(figure "fitness_cache_hits" (p-ref 'cache-hits) "evals")
(figure "duplicate_hits" (p-ref 'duplicate-hits) "evals")
(share "cache_hit_share" (+ (p-ref 'cache-hits) (p-ref 'duplicate-hits)) (p-ref 'evaluated))
(figure "us_per_step_in_loop" (format #f "~,2f" (if (zero? steps) 0 (/ (* 1e6 loop-seconds) steps))) "us")
(share "outside_worldstep_share_of_step_loop" (- loop-seconds world-step) loop-seconds)
;; Shares of the 2-core capacity.
(share "share_physics_worldstep" world-step capacity)
(share "share_genome_evaluation" genome capacity)
(share "share_step_loop_other" (- loop-seconds world-step genome) capacity)
(share "share_episode_setup" (- episode loop-seconds) capacity)
(share "share_workers_idle_while_simulating" (- (* (p-ref 'threads) simulating) episode) capacity)
(share "share_breeding" (* (p-ref 'threads) breed) capacity)
(share "share_scheme" (* (p-ref 'threads) guile-rest) capacity)
(share "share_evaluate_glue" (* (p-ref 'threads) glue) capacity)
(share "breeding_and_scheme_share_of_wall" (+ breed guile-rest glue) wall)
(share "worker_utilisation" episode capacity)
(figure "mean_generation_seconds" (format #f "~,2f" (/ wall (length generation-seconds))) "s")
(spread "generation_seconds" (reverse generation-seconds) "s" 2)
(figure "best_fitness" (format #f "~,4f" (result-best-fitness result)) "fitness")

;;; The physics floor: the least time the run's steps could take on THREADS cores if nothing
;;; but the simulation ran and the threads scaled perfectly, at the per-step cost measured in
;;; this process right after the run: FLOOR-SAMPLE controllers of the final population (evenly
;;; spaced through it) replayed with `simulate` on this thread, FLOOR-REPS times, timing off.
;;; The cost is whole episodes (world build, step loop, teardown) over their steps. The ratio
;;; wall / floor is what the run paid on top of its simulation: breeding, Scheme, the glue,
;;; idle workers, and the load of the machine (the calibration before and after shows it).
(define floor-controllers
  (let* ((population (result-population result))
         (n (vector-length population))
         (k (min floor-sample n)))
    (map (lambda (i) (vector-ref population (quotient (* i n) k))) (iota k))))
(define floor-passes                      ; (seconds . steps), one per repetition
  (map (lambda (rep)
         (let loop ((cs floor-controllers) (seconds 0.0) (replayed 0))
           (if (null? cs)
               (cons seconds replayed)
               (let* ((t0 (now)) (run (simulate (car cs) task)) (t (- (now) t0)))
                 (loop (cdr cs) (+ seconds t) (+ replayed (run-steps run)))))))
       (iota floor-reps)))
(define floor-costs (map (lambda (p) (/ (car p) (max 1 (cdr p)))) floor-passes))  ; s per step
(define floor-steps (cdar floor-passes))
(figure "floor_sample_controllers" (length floor-controllers) "controllers")
(figure "floor_sample_mean_steps_per_episode"
        (format #f "~,1f" (/ floor-steps (max 1 (length floor-controllers)))) "steps")
(spread "floor_us_per_step" (map (lambda (c) (* 1e6 c)) floor-costs) "us" 2)
(define (floor-of cost) (/ (* steps cost) (p-ref 'threads)))
(spread "physics_floor_seconds" (map floor-of floor-costs) "s" 1)
(spread "wall_over_physics_floor" (map (lambda (c) (/ wall (floor-of c))) floor-costs) "x" 2)
(when bug-reported (exit 1))
