;;; bench/cluster-run.scm: one timed evolution (the thesis's run by default: thesis-walk-task
;;; with thesis-breeding, population 500, 50 generations, a checkpoint every generation when
;;; --checkpoint DIR is given, as the thesis kept a backup of every generation) through evolve, on whatever backend the executable has:
;;; the thread backend, or the MPI backend under mpirun (docs/cluster.md). Run by
;;; bench/cluster-run, which runs it both ways, interleaved, and models larger clusters:
;;;
;;;   build/bin/evomotion bench/cluster-run.scm [--pop N] [--generations N] [--threads N] [--seed N]
;;;       [--checkpoint DIR]
;;;
;;; Prints `name: value unit` lines. rank0_serial_seconds is the wall time during which no
;;; episode can run: breeding, statistics, checkpoints, the glue of %evaluate before a
;;; generation's jobs start and after its last one ends, and the fitness lambdas of the records
;;; that came in with the last episodes (wall minus running-seconds: from each generation's
;;; jobs starting to the last one seen finished; the records already in are scored meanwhile,
;;; scoring_overlapped). rank0_outside_wait_seconds is the older, larger figure (wall minus the
;;; time %evaluate waits): on a machine whose cores all run episodes it also counts the time
;;; rank 0's thread waits for a core while the episodes it started run.
(use-modules (evomotion) (ice-9 getopt-long) (ice-9 format)
             ((evomotion primitives) #:select (%profile-start! %profile-stop! %profile)))

(define options
  (getopt-long (command-line)
               '((pop (value #t)) (generations (value #t)) (threads (value #t)) (seed (value #t))
                 (checkpoint (value #t)))))
(define (number-option name default)
  "The numeric command-line option NAME, or DEFAULT."
  (let ((v (option-ref options name #f))) (if v (string->number v) default)))

(define (now) (/ (get-internal-real-time) 1.0 internal-time-units-per-second))
(define (figure name value unit) (format #t "~a: ~a ~a~%" name value unit))

(%profile-start!)
(define start (now))
(define result
  (evolve thesis-walk-task #:breeding thesis-breeding
          #:pop (number-option 'pop 500) #:generations (number-option 'generations 50)
          #:seed (number-option 'seed 1) #:threads (number-option 'threads 2) #:progress #f
          #:checkpoint (option-ref options 'checkpoint #f) #:overwrite #t))
(define wall (- (now) start))
(%profile-stop!)
(define p (%profile))
(define (p-ref key) (or (assq-ref p key) 0))
(define simulated (p-ref 'simulated))
(define remote (p-ref 'backend-jobs-remote))
(define (per-remote x) (if (zero? remote) 0 (/ x remote)))

(figure "wall_time" (format #f "~,2f" wall) "s")
(figure "generations" (+ 1 (result-generation result)) "generations")
(figure "checkpoints" (if (option-ref options 'checkpoint #f) "every-generation" "none") "")
(figure "evaluations" (p-ref 'evaluated) "evals")
(figure "simulated_episodes" simulated "episodes")
(figure "episodes_per_second" (format #f "~,2f" (/ simulated wall)) "episodes/s")
(figure "rank0_serial_seconds" (format #f "~,3f" (- wall (p-ref 'running-seconds))) "s")
(figure "rank0_outside_wait_seconds" (format #f "~,3f" (- wall (p-ref 'simulate-seconds))) "s")
(figure "breed_seconds" (format #f "~,3f" (p-ref 'breed-seconds)) "s")
(figure "scored_while_running" (p-ref 'scored-early) "records")
(figure "scored_after_last_episode" (p-ref 'scored-late) "records")
(figure "scoring_overlapped_seconds" (format #f "~,3f" (p-ref 'ready-early-seconds)) "s")
(figure "scoring_serial_seconds" (format #f "~,3f" (p-ref 'ready-late-seconds)) "s")
(figure "local_episode_seconds" (format #f "~,3f" (p-ref 'worker-episode-seconds)) "s")
(figure "local_episodes" (p-ref 'episodes) "episodes")
(figure "bytes_sent_per_remote_episode" (format #f "~,1f" (per-remote (p-ref 'backend-bytes-sent))) "B")
(figure "bytes_received_per_remote_episode" (format #f "~,1f" (per-remote (p-ref 'backend-bytes-received))) "B")
(figure "rank0_exchange_us_per_remote_episode" (format #f "~,2f" (* 1e6 (per-remote (p-ref 'backend-root-seconds)))) "us")
(figure "rank0_exchange_seconds" (format #f "~,3f" (p-ref 'backend-root-seconds)) "s")
(figure "episodes_on_workers" (inexact->exact (round (p-ref 'backend-jobs-remote))) "episodes")
(figure "episodes_on_rank0" (inexact->exact (round (p-ref 'backend-jobs-local))) "episodes")
(figure "best_fitness" (format #f "~,6f" (result-best-fitness result)) "")
