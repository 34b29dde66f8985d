;;; tests/scheme/archive-run.scm: the MAP-Elites run of the cluster test (tools/mpi-test) and
;;; of the archive kill test (tools/archive-kill-test):
;;;
;;;   evomotion tests/scheme/archive-run.scm --dir DIR [--threads N] [--pace MS]
;;;
;;; evolve-archive on walk-task (400 steps), 160 evaluations in batches of 40 over the two
;;; forearms' duty factors, checkpointing in DIR/checkpoints and writing DIR/out (archive.scm
;;; among its files); when DIR/checkpoints holds checkpoints it resumes them (resume-archive)
;;; instead. --pace MS sleeps MS after each batch (the #:on-batch hook; no result changes), so
;;; that a kill can land mid-run. Under mpirun the worker ranks evaluate, and archive.scm must
;;; equal the thread backend's byte for byte.
(use-modules (evomotion) (ice-9 getopt-long))
(define options (getopt-long (command-line) '((dir (value #t) (required? #t)) (threads (value #t)) (pace (value #t)))))
(define dir (option-ref options 'dir #f))
(define threads (string->number (option-ref options (quote threads) "1")))
(define pace (string->number (option-ref options 'pace "0")))
(define (on-batch entry) (when (> pace 0) (usleep (* 1000 pace))) #f)
(define checkpoints (string-append dir "/checkpoints"))
(if (and (file-exists? checkpoints) (pair? (checkpoint-files checkpoints)))
    (begin
      (display "archive-run: resume\n") (force-output)
      (resume-archive checkpoints #:threads threads #:out (string-append dir "/out") #:progress #f #:on-batch on-batch))
    (evolve-archive (task-with walk-task #:max-steps 400)
                    #:descriptors (list (duty-factor 'left-forearm) (duty-factor 'right-forearm))
                    #:cells 5 #:evaluations 160 #:batch 40 #:init 40 #:seed 5 #:threads threads
                    #:checkpoint checkpoints #:out (string-append dir "/out") #:progress #f #:on-batch on-batch))
(display "archive-run: done\n")
