;;; tests/scheme/steady-any-run.scm: a small steady-state run in the machine's arrival order
;;; (evolve #:steady-state #t #:arrival 'any, 8 in flight), for tools/mpi-test:
;;;
;;;   evomotion tests/scheme/steady-any-run.scm DIR [ARRIVALS]
;;;
;;; writes DIR/out (best.gp, stats.tsv, arrivals.scm, ...) and DIR/checkpoints; with ARRIVALS
;;; (an arrivals.scm) it replays that order (#:arrivals). Not named test-*.scm: a helper.
(use-modules (evomotion))
(define args (cdr (command-line)))
(define dir (car args))
(apply evolve (task-with walk-task #:max-steps 400) #:pop 40 #:generations 5 #:seed 3 #:tournament 3
       #:steady-state #t #:in-flight 8 #:out (string-append dir "/out") #:checkpoint (string-append dir "/checkpoints")
       #:progress #f #:threads 1 (if (pair? (cdr args)) (list #:arrivals (cadr args)) '()))
