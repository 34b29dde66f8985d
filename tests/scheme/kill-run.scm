;;; tests/scheme/kill-run.scm: one segment of the kill test (tools/kill-test), run by the real
;;; executable:
;;;
;;;   evomotion tests/scheme/kill-run.scm --dir DIR [--pop N] [--generations N]
;;;                                       [--max-steps N] [--seed N] [--threads N] [--pace MS]
;;;                                       [--tune-every K] [--islands N] [--steady K]
;;;
;;; --tune-every K runs evolve #:tune-every K #:tune-evaluations 60 (docs/tuning-constants.md),
;;; so that kills land in the tunes between generations too.
;;; --islands N runs the island model (evolve #:islands N #:migrants 2 #:migration-every 2
;;; #:topology 'random; docs/evolution.md, "Islands"), so that kills land around migrations.
;;; --steady K runs the asynchronous steady state in its fixed order (evolve #:steady-state #t
;;; #:in-flight K #:arrival 'in-order; docs/evolution.md, "Asynchronous steady state"), so that
;;; kills land with children in flight and resume must send them again.
;;; --pace MS sleeps MS milliseconds in each generation's #:on-generation hook, so that a kill
;;; timed from a checkpoint's appearance lands while the run goes on, however fast the machine
;;; (tools/mpi-test); it changes nothing in the results.
;;; A small walk-task evolution with checkpoints in DIR/checkpoints and its best.gp, best.bvh
;;; and stats.tsv in DIR/out. If DIR/checkpoints holds a checkpoint it resumes from it (as a
;;; user would after a crash); otherwise (a first start, or a kill before the first checkpoint
;;; was renamed into place) it starts the run from scratch. The first line printed says which.
;;; Not named test-*.scm: it is a helper, not a test file of its own.
(use-modules (evomotion) (ice-9 getopt-long) (ice-9 format))

(define options
  (getopt-long (command-line)
               '((dir (value #t) (required? #t)) (pop (value #t)) (generations (value #t))
                 (max-steps (value #t)) (seed (value #t)) (threads (value #t)) (pace (value #t))
                 (tune-every (value #t)) (islands (value #t)) (steady (value #t)))))

(define (number-option name default)
  "The numeric command-line option NAME, or DEFAULT when it is absent."
  (let ((v (option-ref options name #f)))
    (if v (string->number v) default)))

(define pace-ms (number-option 'pace 0))
(unless (and (integer? pace-ms) (exact? pace-ms) (<= 0 pace-ms 10000))
  (format (current-error-port) "kill-run: --pace expects milliseconds in 0..10000, not ~a~%" (option-ref options 'pace #f))
  (exit 2))
(define (pace entry)
  "The #:on-generation hook: sleep PACE-MS milliseconds; never stops the run."
  (usleep (* 1000 pace-ms))
  #f)

(define dir (option-ref options 'dir #f))
(define checkpoints (string-append dir "/checkpoints"))
(define out (string-append dir "/out"))

(define result
  (let ((existing (checkpoint-files checkpoints)))
    (if (null? existing)
        (begin
          (format #t "kill-run: start~%")
          (force-output)
          (evolve (task-with walk-task #:max-steps (number-option 'max-steps 1000))
                  #:pop (number-option 'pop 100)
                  #:generations (number-option 'generations 10)
                  #:seed (number-option 'seed 1)
                  #:threads (number-option 'threads 0)
                  #:checkpoint checkpoints
                  #:on-generation (and (> pace-ms 0) pace)
                  #:tune-every (number-option 'tune-every #f) #:tune-evaluations 60
                  #:islands (number-option 'islands 1) #:migrants 2 #:migration-every 2 #:topology 'random
                  #:steady-state (and (number-option 'steady #f) #t) #:in-flight (number-option 'steady 0)
                  #:arrival (if (number-option 'steady #f) 'in-order 'any)
                  #:out out))
        (begin
          (format #t "kill-run: resume from ~a~%" (basename (car existing)))
          (force-output)
          (resume checkpoints #:threads (number-option 'threads 0) #:out out
                  #:on-generation (and (> pace-ms 0) pace))))))

(format #t "kill-run: done, best fitness ~,6f~%" (result-best-fitness result))
