;;; (evomotion evaluation): scoring one controller in one call, as evolve scores it
;;; (docs/scheme.md, "Scoring one controller"), and whether a file's recorded fitness is still
;;; its genomes'.
(define-module (evomotion evaluation)
  #:use-module (evomotion errors)
  #:use-module (evomotion controllers)
  #:use-module (evomotion fitness)
  #:use-module (evomotion tasks)
  #:use-module (evomotion task-run)
  #:use-module (evomotion runs)
  #:use-module ((evomotion provenance) #:select (controller-task))
  #:use-module (srfi srfi-1)
  #:use-module (srfi srfi-11)
  #:export (evaluate))

(define best-run-columns (@@ (evomotion statistics) best-run-columns))  ; the history's distance, body-lengths, steps

(define*/checked (evaluate controller #:optional (task #f) #:key (phase #f))
  "Score CONTROLLER (a controller, or the name of a .gp file to read) on TASK as evolve scores
an individual, in one call, and return an alist: (fitness . F) the task's fitness plus PHASE
times its style points, (phase . P), (terms (NAME . PENALTY) ...) the raw style points, and for
a simulation task (distance . METRES) along +Z, (body-lengths . B) that over the root body's
height, (steps . N), (max-steps . N), (exit . REASON) and (run . RUN-RECORD); then
(recorded-fitness . F) when the controller carries the fitness evolve recorded for it
(best.gp's (fitness F)), and, when #:phase is not given, (recorded-matches . #t or #f):
whether this score equals it (#f: the genomes or the task changed since it was scored).
TASK (default #f) is the controller's own (controller-task: the task its metadata names, with
its recorded settings); #:phase (default #f: the controller's recorded (phase P), else 1.0,
every style point at full weight) the style points' weight, 0 to 1. E.g.
(assq-ref (evaluate \"out/walk/best.gp\") 'fitness)."
  (let* ((c (cond ((controller? controller) controller)
                  ((and (string? controller) (not (string-null? controller))) (read-controller controller))
                  (else (raise-usage-error "evaluate" "the first argument must be a controller or a .gp file name, not ~s"
                                           controller))))
         (_ (require-argument "evaluate" (or (not task) (task? task)) "TASK must be #f (the controller's own) or a task" task))
         (_ (require-argument "evaluate" (or (not phase) (and (real? phase) (<= 0 phase 1)))
                              "#:phase must be #f (the recorded phase, else 1.0) or a number in [0, 1]" phase))
         (meta (controller-meta c))
         (t (or task (controller-task c #:who "evaluate")))
         (p (exact->inexact (or phase (let ((r (assq-ref meta 'phase))) (and (real? r) r)) 1.0)))
         (run (task-run t c))
         (what (if (string? controller) (format #f "the controller of ~a" controller) "the controller")))
    (let-values (((f terms) (score-named "evaluate" what (task-fitness t) (task-style-points t) run p)))
      (let ((f (if (real? f) (exact->inexact f) f))
            (recorded (assq-ref meta 'fitness)))
        `((fitness . ,f)
          (phase . ,p)
          (terms . ,terms)
          ,@(if (run-record? run)
                `(,@(best-run-columns run)
                  (max-steps . ,(run-max-steps run))
                  (exit . ,(run-exit-reason run))
                  (run . ,run))
                '())
          ,@(if (real? recorded)
                `((recorded-fitness . ,recorded)
                  ,@(if phase '() `((recorded-matches . ,(and (real? f) (= f recorded))))))
                '()))))))
