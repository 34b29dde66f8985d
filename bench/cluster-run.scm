;;; bench/cluster-run.scm: one timed evolution (the thesis's run by default: thesis-walk-task
;;; with thesis-breeding, population 500, 50 generations, a checkpoint every generation when
;;; --checkpoint DIR is given, as the thesis kept a backup of every generation) through evolve, on whatever backend the executable has:
;;; the thread backend, or the MPI backend under mpirun (docs/cluster.md). Run by
;;; bench/cluster-run, which runs it both ways, interleaved, and models larger clusters:
;;;
;;;   build/bin/evomotion bench/cluster-run.scm [--pop N] [--generations N] [--threads N] [--seed N]
;;;       [--checkpoint DIR] [--islands N] [--steady-state K]
;;;
;;; --steady-state K runs the asynchronous steady state (evolve #:steady-state #t #:in-flight K,
;;; 0: the evaluator's slots; docs/evolution.md) and adds its model (steady_state below).
;;; --islands N runs the island model (evolve #:islands N, docs/evolution.md) and adds the
;;; model of its asynchronous variant (islands_async below).
;;;
;;; Prints `name: value unit` lines. rank0_serial_seconds is the wall time during which no
;;; episode can run: breeding, statistics, checkpoints, the glue of %evaluate before a
;;; generation's jobs start and after its last one ends, and the fitness lambdas of the records
;;; that came in with the last episodes (wall minus running-seconds: from each generation's
;;; jobs starting to the last one seen finished; the records already in are scored meanwhile,
;;; scoring_overlapped). rank0_outside_wait_seconds is the older, larger figure (wall minus the
;;; time %evaluate waits): on a machine whose cores all run episodes it also counts the time
;;; rank 0's thread waits for a core while the episodes it started run.
(use-modules (evomotion) (ice-9 getopt-long) (ice-9 format) (srfi srfi-1)
             ((evomotion primitives) #:select (%profile-start! %profile-stop! %profile %profile-batches)))

(define options
  (getopt-long (command-line)
               '((pop (value #t)) (generations (value #t)) (threads (value #t)) (seed (value #t))
                 (checkpoint (value #t)) (islands (value #t)) (steady-state (value #t)))))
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
          #:checkpoint (option-ref options 'checkpoint #f) #:overwrite #t
          #:islands (number-option 'islands 1)
          #:steady-state (and (number-option 'steady-state #f) #t) #:in-flight (number-option 'steady-state 0)))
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

;;; The schedule of the run's own episodes on P evaluating slots, for the model of larger
;;; clusters (bench/cluster-run). Each generation's episodes, in the order they were handed
;;; out (%profile-batches), cost A + B x steps seconds (A: an episode's set-up and teardown, B:
;;; a step, both as measured here), and are handed out as the MPI backend does: a free slot
;;; takes the next chunk of clamp(remaining / (4 P), 1, 16) episodes (cluster/mpi_backend.cpp;
;;; the backend's two chunks in flight per worker are taken to hide the exchange's latency).
;;; A generation ends when its last episode does: the schedule is the sum of those ends.
;;; REPEAT > 1 models a population REPEAT times as large, each generation's episodes handed out
;;; REPEAT times over. LONGEST-FIRST? hands each generation's episodes out longest first: the
;;; bound for any ordering by predicted length, since it knows the lengths before they run.
(define batches (%profile-batches))
(define steps-total (p-ref 'steps))
(define episodes-total (p-ref 'episodes))
(define step-seconds (if (zero? steps-total) 0 (/ (p-ref 'worker-step-loop-seconds) steps-total)))
(define episode-overhead
  (if (zero? episodes-total) 0 (/ (- (p-ref 'worker-episode-seconds) (p-ref 'worker-step-loop-seconds)) episodes-total)))

(define (makespan costs slots)
  "When the last of COSTS (a vector of seconds, in hand-out order) ends on SLOTS slots."
  (let ((free (make-vector slots 0.0)) (n (vector-length costs)))
    (let loop ((next 0))
      (if (>= next n)
          (apply max (vector->list free))
          (let* ((slot (let pick ((k 1) (best 0))
                         (cond ((= k slots) best)
                               ((< (vector-ref free k) (vector-ref free best)) (pick (+ k 1) k))
                               (else (pick (+ k 1) best)))))
                 (chunk (max 1 (min 16 (quotient (- n next) (* 4 slots)))))
                 (end (min n (+ next chunk))))
            (let add ((j next) (t (vector-ref free slot)))
              (if (< j end)
                  (add (+ j 1) (+ t (vector-ref costs j)))
                  (vector-set! free slot t)))
            (loop end))))))

(define* (schedule slots repeat #:optional longest-first?)
  "The summed generation ends of the run's episodes on SLOTS slots, each generation REPEAT times
over (longest first if LONGEST-FIRST?)."
  (apply + (map (lambda (batch)
                  (let* ((n (vector-length batch))
                         (costs (make-vector (* n repeat) 0.0)))
                    (do ((k 0 (+ k 1))) ((= k (* n repeat)))
                      (vector-set! costs k (+ episode-overhead (* step-seconds (vector-ref batch (remainder k n))))))
                    (when longest-first? (sort! costs >))
                    (if (zero? n) 0 (makespan costs slots))))
                batches)))

(figure "episode_overhead_ms" (format #f "~,4f" (* 1000 episode-overhead)) "ms")
(figure "step_us" (format #f "~,3f" (* 1e6 step-seconds)) "us")
(figure "schedule_batches" (length batches) "generations")
(for-each (lambda (slots)
            (figure (format #f "schedule_seconds_~a_slots" slots) (format #f "~,4f" (schedule slots 1)) "s")
            (figure (format #f "schedule_seconds_~a_slots_pop_x10" slots) (format #f "~,4f" (schedule slots 10)) "s")
            (figure (format #f "schedule_seconds_~a_slots_longest_first" slots) (format #f "~,4f" (schedule slots 1 #t)) "s"))
          '(1 16 64 256))

;;; The island model (--islands N > 1). As built, every island's episodes of a generation go out
;;; as one batch, so its schedule is the one above (schedule_seconds_P_slots). The figures
;;; below model the variant not built: island j breeds its next generation as soon as its own
;;; episodes are in (its share of rank 0's serial work, S / (generations x N), after its last
;;; episode), while the other islands' episodes keep the slots busy. Each generation's batch is
;;; cut into N equal consecutive parts, island j's the j-th (the misses are handed out in
;;; individual order and island j holds consecutive individuals; the cached few make the cut
;;; approximate). A free slot takes a chunk, clamp(remaining / (4 P), 1, 16), of the ready
;;; island furthest behind (lowest generation, then lowest index); with none ready it waits for
;;; the next island to become ready. The result is the time the last island ends.
(define islands (number-option 'islands 1))
(define serial-seconds (- wall (p-ref 'running-seconds)))

(define (island-parts batch n)
  "BATCH's costs cut into N consecutive parts (vectors of seconds)."
  (let ((len (vector-length batch)))
    (map (lambda (j)
           (let* ((from (quotient (* j len) n)) (to (quotient (* (+ j 1) len) n)) (v (make-vector (- to from) 0.0)))
             (do ((k from (+ k 1))) ((= k to) v)
               (vector-set! v (- k from) (+ episode-overhead (* step-seconds (vector-ref batch k)))))))
         (iota n))))

(define (schedule-islands-async slots n delay)
  "The makespan of the asynchronous island model on SLOTS slots (N islands, DELAY seconds of
serial work between an island's generations)."
  (let* ((gens (list->vector (map (lambda (b) (list->vector (island-parts b n))) batches)))
         (g-count (vector-length gens))
         (free (make-vector slots 0.0))
         (gen (make-vector n 0))          ; island j's current generation
         (next (make-vector n 0))         ; its next episode to hand out
         (ready (make-vector n 0.0))      ; when its current generation's episodes can start
         (last-end (make-vector n 0.0)))  ; the latest end of its current generation's episodes
    (define (part j) (vector-ref (vector-ref gens (vector-ref gen j)) j))
    (define (active? j) (< (vector-ref gen j) g-count))
    (define (advance! j)
      ;; island j's generation is all handed out: its next is ready DELAY after its last episode
      (let loop ()
        (when (and (active? j) (>= (vector-ref next j) (vector-length (part j))))
          (vector-set! ready j (+ (max (vector-ref ready j) (vector-ref last-end j)) delay))
          (vector-set! gen j (+ (vector-ref gen j) 1))
          (vector-set! next j 0)
          (loop))))
    (do ((j 0 (+ j 1))) ((= j n)) (advance! j))
    (let loop ()
      (let* ((slot (let pick ((k 1) (best 0))
                     (cond ((= k slots) best)
                           ((< (vector-ref free k) (vector-ref free best)) (pick (+ k 1) k))
                           (else (pick (+ k 1) best)))))
             (t (vector-ref free slot))
             (actives (filter active? (iota n))))
        (if (null? actives)
            (apply max (vector->list ready))
            (let* ((ready-now (filter (lambda (j) (<= (vector-ref ready j) t)) actives))
                   (behind (lambda (js) (fold (lambda (j best) (if (or (not best) (< (vector-ref gen j) (vector-ref gen best))) j best))
                                              #f js))))
              (if (null? ready-now)
                  (begin (vector-set! free slot (apply min (map (lambda (j) (vector-ref ready j)) actives))) (loop))
                  (let* ((j (behind ready-now))
                         (costs (part j))
                         (remaining (- (vector-length costs) (vector-ref next j)))
                         (chunk (max 1 (min 16 (quotient remaining (* 4 slots)))))
                         (end-index (+ (vector-ref next j) chunk)))
                    (let add ((k (vector-ref next j)) (time t))
                      (if (< k end-index)
                          (add (+ k 1) (+ time (vector-ref costs k)))
                          (begin (vector-set! free slot time)
                                 (vector-set! last-end j (max (vector-ref last-end j) time)))))
                    (vector-set! next j end-index)
                    (advance! j)
                    (loop)))))))))

(when (> islands 1)
  (let* ((t1 (+ serial-seconds (schedule 1 1))))
    (figure "islands" islands "islands")
    (for-each (lambda (slots)
                (let ((sync (+ serial-seconds (schedule slots 1)))
                      (async (schedule-islands-async slots islands
                                                     (/ serial-seconds (max 1 (length batches)) islands))))
                  (figure (format #f "model_efficiency_~a_slots" slots) (format #f "~,1f" (/ (* 100 t1) (* slots sync))) "%")
                  (figure (format #f "schedule_seconds_~a_slots_islands_async" slots) (format #f "~,4f" async) "s")
                  (figure (format #f "model_efficiency_~a_slots_islands_async" slots)
                          (format #f "~,1f" (/ (* 100 t1) (* slots async))) "%")))
              '(16 64 256 1024))))

;;; The asynchronous steady state (--steady-state K). %profile-batches then holds generation 0's
;;; batch and the stream's episodes in the order they were taken. On P slots with K in flight:
;;; generation 0 is one batch (its makespan, as above); then child i is ready when rank 0 has
;;; handled the arrival that bred it (the first K at once), rank 0 handling arrivals one at a
;;; time, in the order they end, S seconds each (its serial work per individual, measured here:
;;; wall time outside every wait for episodes, over the evaluations); a ready child starts on
;;; the first free slot. The run's own episodes, costed as above, in the order they were taken.
(define steady-k (number-option 'steady-state #f))

(define (heap-push! h x)
  "Push X into the min-heap H, a pair (COUNT . VECTOR)."
  (let* ((n (car h)) (v (cdr h)))
    (when (= n (vector-length v))
      (let ((w (make-vector (* 2 (max 1 n)) 0.0)))
        (vector-move-left! v 0 n w 0)
        (set-cdr! h w)))
    (let ((v (cdr h)))
      (let up ((i n))
        (let ((parent (quotient (- i 1) 2)))
          (if (and (> i 0) (< x (vector-ref v parent)))
              (begin (vector-set! v i (vector-ref v parent)) (up parent))
              (vector-set! v i x))))
      (set-car! h (+ n 1)))))

(define (heap-pop! h)
  "Remove and return the least element of the min-heap H."
  (let* ((v (cdr h)) (n (- (car h) 1)) (top (vector-ref v 0)) (x (vector-ref v n)))
    (set-car! h n)
    (let down ((i 0))
      (let* ((l (+ (* 2 i) 1)) (r (+ l 1))
             (c (cond ((>= l n) #f) ((and (< r n) (< (vector-ref v r) (vector-ref v l))) r) (else l))))
        (if (and c (< (vector-ref v c) x))
            (begin (vector-set! v i (vector-ref v c)) (down c))
            (when (< i (max n 1)) (vector-set! v i x)))))
    top))

(define (schedule-steady slots k serial)
  "The modelled wall time of the steady-state run on SLOTS slots with K in flight."
  (let* ((gen0 (car batches))
         (costs (list->vector (map (lambda (steps) (+ episode-overhead (* step-seconds steps)))
                                   (vector->list (cadr batches)))))
         (n (vector-length gen0))
         (m-total (vector-length costs))
         (t0 (+ (makespan (list->vector (map (lambda (steps) (+ episode-overhead (* step-seconds steps)))
                                             (vector->list gen0)))
                          slots)
                (* n serial)))
         (free (cons 0 (make-vector 16 0.0)))
         (ends (cons 0 (make-vector 16 0.0)))
         (ready (make-vector m-total t0))
         (rank0 t0))
    (do ((i 0 (+ i 1))) ((= i slots)) (heap-push! free t0))
    (let loop ((i 0) (m 0))
      (cond
       ((< i m-total)
        (if (or (< i k) (> m (- i k)))
            ;; child i is ready: it starts on the first free slot
            (let* ((start (max (vector-ref ready i) (heap-pop! free))) (end (+ start (vector-ref costs i))))
              (heap-push! free end)
              (heap-push! ends end)
              (loop (+ i 1) m))
            ;; rank 0 handles the next arrival, which breeds child m + k
            (let ((e (heap-pop! ends)))
              (set! rank0 (+ (max rank0 e) serial))
              (when (< (+ m k) m-total) (vector-set! ready (+ m k) rank0))
              (loop i (+ m 1)))))
       ((> (car ends) 0)
        (set! rank0 (+ (max rank0 (heap-pop! ends)) serial))
        (loop i (+ m 1)))
       (else rank0)))))

(when steady-k
  (let* ((k-run (assq-ref (result-settings result) 'in-flight))
         (evaluations (max 1 (p-ref 'evaluated)))
         (serial (/ (- wall (p-ref 'simulate-seconds)) evaluations))
         (episodes (apply + (map (lambda (b) (apply + (map (lambda (steps) (+ episode-overhead (* step-seconds steps)))
                                                            (vector->list b))))
                                 batches)))
         (t1 (+ (* serial evaluations) episodes)))
    (figure "steady_state_in_flight" k-run "children")
    (figure "steady_state_episodes_taken" (vector-length (cadr batches)) "episodes")
    (figure "rank0_serial_us_per_individual" (format #f "~,1f" (* 1e6 serial)) "us")
    (for-each (lambda (slots)
                (for-each (lambda (factor)
                            (let ((t (schedule-steady slots (* factor slots) serial)))
                              (figure (format #f "model_efficiency_~a_slots_steady_state_in_flight_~ax" slots factor)
                                      (format #f "~,1f" (/ (* 100 t1) (* slots t))) "%")))
                          '(1 2))
                (let ((t (schedule-steady slots (* 2 slots) 0.0)))
                  (figure (format #f "model_efficiency_~a_slots_steady_state_no_serial" slots)
                          (format #f "~,1f" (/ (* 100 episodes) (* slots t))) "%")))
              '(16 64 256 1024))))
