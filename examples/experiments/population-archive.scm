;;; examples/experiments/population-archive.scm: the archive an evolve run's last population
;;; fills (docs/experiments.md, "MAP-Elites"): the population of the newest checkpoint in
;;; DIR/checkpoints evaluated once and offered to an empty archive over the same descriptors
;;; and cells as examples/experiments/archive.scm's (--descriptors feet|feet-height|height-turn,
;;; --cells 10): its coverage and QD-score, set beside MAP-Elites'. Writes OUT/summary.scm and
;;; OUT's archive files.
;;;
;;;   build/bin/evomotion examples/experiments/population-archive.scm --run DIR --out OUT
;;;       [--descriptors feet] [--cells 10] [--threads N]
(use-modules (evomotion) (evomotion primitives) (ice-9 getopt-long) (ice-9 format) (srfi srfi-1))

(define options
  (getopt-long (command-line)
               '((run (value #t) (required? #t)) (out (value #t) (required? #t)) (descriptors (value #t))
                 (cells (value #t)) (threads (value #t)))))
(define run-dir (option-ref options 'run #f))
(define out (option-ref options 'out #f))
(define preset (string->symbol (option-ref options 'descriptors "feet")))
(define descriptors
  (case preset
    ((feet) (list (duty-factor 'left-forearm) (duty-factor 'right-forearm)))
    ((feet-height) (list (duty-factor 'left-forearm) (duty-factor 'right-forearm) mean-height))
    ((height-turn) (list mean-height turning-rate))
    (else (error "unknown --descriptors (feet, feet-height or height-turn):" preset))))
(define checkpoint (car (checkpoint-files (string-append run-dir "/checkpoints"))))
(define header (checkpoint-header checkpoint))
(define task (let ((base (find-task (assq-ref header 'task))))
               (task-with base #:settings (stored-task-settings (assq-ref header 'task-settings)))))
(define population
  (vector->list (assq-ref (read-checkpoint checkpoint (lambda (text) (%string->controller text (task-operators task) checkpoint))
                                           #:dofs (task-dofs task))
                          'population)))
(define n (length population))
(define a (evolve-archive task #:descriptors descriptors #:cells (string->number (option-ref options 'cells "10"))
                          #:evaluations n #:init n #:batch n #:seeds population
                          #:threads (string->number (option-ref options 'threads "0")) #:progress #f #:out out))
(define far (filter (lambda (e) (> (or (elite-distance e) 0) 10)) (archive-elites a)))
(define best (archive-best a))
(call-with-output-file (string-append out "/summary.scm")
  (lambda (port)
    (write `((run . ,run-dir) (checkpoint . ,(basename checkpoint)) (population . ,n)
             (descriptors . ,(map descriptor-spec descriptors)) (filled . ,(archive-filled a)) (cells . ,(archive-size a))
             (coverage . ,(archive-coverage a)) (qd-score . ,(archive-qd-score a))
             (best-fitness . ,(and best (elite-fitness best))) (best-distance . ,(and best (elite-distance best)))
             (cells-over-10-m . ,(length far)))
           port)
    (newline port)))
(format #t "~a: its last population of ~a fills ~a of ~a cells (~,1f%), QD-score ~,2f, ~a cells over 10 m~%"
        run-dir n (archive-filled a) (archive-size a) (* 100 (archive-coverage a)) (archive-qd-score a) (length far))
