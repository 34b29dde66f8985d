;;; (evomotion task-run): running controllers on a task, whatever its kind, in one place: a
;;; simulation task runs episodes (simulate, or a population on an <evaluator>'s backend), an
;;; expression task calls its evaluate procedure (task-evaluate). Evolution, tuning,
;;; MAP-Elites, evaluate, replay and resume ask these instead of testing the task's kind.
;;; Internal: (evomotion) does not export it.
(define-module (evomotion task-run)
  #:use-module (evomotion primitives)
  #:use-module (evomotion tasks)
  #:export (task-run
            task-evaluator
            task-run-population))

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
