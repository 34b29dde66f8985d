;;; bench/thesis-run.scm: the thesis's final experiment (5.3.1) through the same evolve users call,
;;; timed. Run by bench/thesis-run (which adds the core calibration) or directly:
;;;
;;;   build/bin/evomotion bench/thesis-run.scm [--pop N] [--generations N] [--threads N] [--seed N]
;;;                                            [--task thesis|walk]
;;;
;;; thesis-walk-task, the thesis's own setup (its hard constraints on, at most 2500 steps;
;;; --task walk runs the tuned walk-task instead, whose walkers survive longer and so cost more
;;; steps: docs/tuning.md), population 500, 50 generations,
;;; tournament 10, crossover 0.9, mutation 0.1, size limit 200, 2 simulation threads. Prints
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
                 (task (value #t)))))
(define (number-option name default)
  "The numeric command-line option NAME, or DEFAULT."
  (let ((v (option-ref options name #f))) (if v (string->number v) default)))

(define pop (number-option 'pop 500))
(define generations (number-option 'generations 50))
(define threads (number-option 'threads 2))
(define seed (number-option 'seed 1))

(define (now)
  "Wall-clock seconds."
  (/ (get-internal-real-time) 1.0 internal-time-units-per-second))

(define (figure name value unit)
  "Print one `name: value unit` line."
  (format #t "~a: ~a ~a~%" name value unit))

(define (percent part whole)
  "PART as a percentage of WHOLE, two decimals."
  (format #f "~,2f" (if (zero? whole) 0.0 (* 100.0 (/ part whole)))))

(define generation-seconds '())  ; wall time of each generation, newest first
(define last-mark #f)

(format #t "task: ~a name~%" (if (equal? (option-ref options 'task "thesis") "walk") 'walk-task 'thesis-walk-task))
(%profile-start!)
(define start (now))
(set! last-mark start)
(define result
  (evolve (if (equal? (option-ref options 'task "thesis") "walk") walk-task thesis-walk-task) #:pop pop #:generations generations #:seed seed #:threads threads
          #:tournament 10 #:crossover 0.9 #:mutation 0.1 #:limit 'size #:max-size 200
          #:progress #f
          #:on-generation (lambda (entry)
                            (let ((t (now)))
                              (set! generation-seconds (cons (- t last-mark) generation-seconds))
                              (set! last-mark t)
                              (format (current-error-port) "gen ~a best ~,4f mean size ~,1f distinct ~a ~,2fs~%"
                                      (assq-ref entry 'generation) (assq-ref entry 'best)
                                      (assq-ref entry 'mean-size) (assq-ref entry 'distinct)
                                      (car generation-seconds)))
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
(define simulate (p-ref 'simulate-seconds))
(define evaluate (p-ref 'evaluate-seconds))
(define breed (p-ref 'breed-seconds))
(define guile-rest (- wall evaluate breed))           ; fitness, statistics, the loop itself
(define glue (- evaluate simulate))                    ; cache lookups, wrapping the records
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
(figure "cache_hit_share" (percent (+ (p-ref 'cache-hits) (p-ref 'duplicate-hits)) (p-ref 'evaluated)) "%")
(figure "us_per_step_in_loop" (format #f "~,2f" (if (zero? steps) 0 (/ (* 1e6 loop-seconds) steps))) "us")
(figure "outside_worldstep_share_of_step_loop" (percent (- loop-seconds world-step) loop-seconds) "%")
;; Shares of the 2-core capacity.
(figure "share_physics_worldstep" (percent world-step capacity) "%")
(figure "share_genome_evaluation" (percent genome capacity) "%")
(figure "share_step_loop_other" (percent (- loop-seconds world-step genome) capacity) "%")
(figure "share_episode_setup" (percent (- episode loop-seconds) capacity) "%")
(figure "share_workers_idle_while_simulating" (percent (- (* (p-ref 'threads) simulate) episode) capacity) "%")
(figure "share_breeding" (percent (* (p-ref 'threads) breed) capacity) "%")
(figure "share_scheme" (percent (* (p-ref 'threads) guile-rest) capacity) "%")
(figure "share_evaluate_glue" (percent (* (p-ref 'threads) glue) capacity) "%")
(figure "breeding_and_scheme_share_of_wall" (percent (+ breed guile-rest glue) wall) "%")
(figure "worker_utilisation" (percent episode capacity) "%")
(figure "mean_generation_seconds" (format #f "~,2f" (/ wall (length generation-seconds))) "s")
(figure "best_fitness" (format #f "~,4f" (result-best-fitness result)) "")
