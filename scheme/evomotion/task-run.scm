;;; (evomotion task-run): running controllers on a task, whatever its kind, in one place: a
;;; simulation task runs episodes (simulate, or a population on an <evaluator>'s backend), an
;;; expression task calls its evaluate procedure (task-evaluate). Evolution, tuning,
;;; MAP-Elites, evaluate, replay and resume ask these instead of testing the task's kind.
;;; Internal: (evomotion) does not export it.
(define-module (evomotion task-run)
  #:use-module (evomotion primitives)
  #:use-module (evomotion tasks)
  #:use-module (srfi srfi-1)
  #:export (task-run
            task-evaluator
            task-run-population
            task-stream
            task-stream-submit!
            task-stream-wait
            task-stream-take!
            task-stream-cancel!))

(define (task-run task controller)
  "CONTROLLER's run on TASK: a simulation task's run record (simulate), an expression task's
value (its evaluate procedure)."
  (if (task-def task) (simulate controller task) ((task-evaluate task) controller)))

(define (task-evaluator task threads)
  "What task-run-population runs TASK's populations on: a simulation task's <evaluator> over
THREADS worker threads (0: one per core; the previous call's records reused); #f for an
expression task, which needs none."
  (and (task-def task) (%make-evaluator (task-def task) threads)))

(define (task-run-population task evaluator population progress feed)
  "The runs of POPULATION (a vector) on TASK, in order, or #f if interrupted. A simulation task
runs them on EVALUATOR (task-evaluator) with PROGRESS (#f or a procedure (DONE TOTAL)) and hands
each index range on to FEED, (FEED START END RECORDS), as it arrives; an expression task
evaluates them here (task-evaluate), and FEED is not called."
  (if (task-def task)
      (%evaluate evaluator population progress feed)
      (let* ((evaluate (task-evaluate task)) (n (vector-length population)) (runs (make-vector n #f)))
        ;; in index order, as (map evaluate (vector->list population)) called it, without the lists
        (do ((i 0 (+ i 1))) ((= i n) runs)
          (vector-set! runs i (evaluate (vector-ref population i)))))))

;;; Streams: evaluations one by one, for the asynchronous steady state (evomotion
;;; steady-state). A simulation task's stream is a <stream> over the evaluator's backend
;;; (%make-stream); an expression task's evaluates each controller when it is submitted, so its
;;; children arrive in the order they were submitted.

(define (task-stream task evaluator capacity)
  "A stream of at most CAPACITY of TASK's evaluations on EVALUATOR (task-evaluator)."
  (if (task-def task) (%make-stream evaluator capacity) (vector 'expression task '() '())))

(define (task-stream-submit! stream id controller)
  "Send CONTROLLER as job ID."
  (if (vector? stream)
      (begin
        (vector-set! stream 2 (cons (cons id ((task-evaluate (vector-ref stream 1)) controller)) (vector-ref stream 2)))
        (vector-set! stream 3 (cons id (vector-ref stream 3))))
      (%stream-submit! stream id controller)))

(define (task-stream-wait stream)
  "The ids finished since the last call, in the order seen (waiting at most 100 ms), or #f if
interrupted."
  (if (vector? stream)
      (and (not (%interrupted?))
           (let ((ids (reverse (vector-ref stream 3))))
             (vector-set! stream 3 '())
             ids))
      (%stream-wait stream)))

(define (task-stream-take! stream id)
  "The run (or value) of finished job ID."
  (if (vector? stream)
      (let ((e (assv id (vector-ref stream 2))))
        (vector-set! stream 2 (alist-delete id (vector-ref stream 2) eqv?))
        (cdr e))
      (%stream-take! stream id)))

(define (task-stream-cancel! stream)
  "Abandon every job in flight."
  (if (vector? stream)
      (begin (vector-set! stream 2 '()) (vector-set! stream 3 '()))
      (%stream-cancel! stream)))
