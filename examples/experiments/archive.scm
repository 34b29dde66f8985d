;;; examples/experiments/archive.scm: one measured MAP-Elites run of docs/experiments.md
;;; (evolve-archive, docs/archive.md).
;;;
;;;   build/bin/evomotion examples/experiments/archive.scm --task walk|balance [--seed N]
;;;       [--evaluations N] [--batch N] [--cells N] [--kind grid|cvt]
;;;       [--descriptors feet|feet-height|height-turn] [--beam-width W]
;;;       [--friction-model coulomb|force-limit] [--tournament K] [--threads N] --out DIR
;;;   build/bin/evomotion examples/experiments/archive.scm --resume [--threads N] --out DIR
;;;
;;; --descriptors: feet, the duty factors of the two forearms (the share of the run each touched
;;; the ground: which arm the creature walks on, and how much); feet-height, those and the
;;; root's mean height; height-turn, the mean height and the turning rate. --tournament K: parents
;;; are the fittest of K elites drawn uniformly (default 1: uniform, MAP-Elites' own). Checkpoints in
;;; DIR/checkpoints: --resume continues a killed run from them (resume-archive, with the task,
;;; descriptors and settings its checkpoint records; the other options are then ignored but
;;; --threads) and writes the same files; its wall-seconds are the resumed part's. Writes the
;;; archive's files into DIR (archive.scm, best.gp, cells/, stats.tsv, heatmap.svg, report.html)
;;; and DIR/summary.scm: the wall time with the load average before and after, coverage,
;;; QD-score, the best elite (fitness, distance, replay hash) and the cells whose controller
;;; travels more than 5 body lengths (10 m) along +Z, or crosses the beam.
(use-modules (evomotion) (ice-9 getopt-long) (ice-9 format) (srfi srfi-1))

(define options
  (getopt-long (command-line)
               '((task (value #t)) (seed (value #t)) (evaluations (value #t)) (batch (value #t))
                 (cells (value #t)) (kind (value #t)) (descriptors (value #t)) (beam-width (value #t))
                 (friction-model (value #t)) (tournament (value #t)) (threads (value #t)) (resume)
                 (out (value #t) (required? #t)))))
(define (number-option name default)
  (let ((v (option-ref options name #f))) (if v (string->number v) default)))
(define (symbol-option name default)
  (string->symbol (option-ref options name (symbol->string default))))

(define task-name (symbol-option 'task 'walk))
(define base
  (case task-name
    ((walk) walk-task)
    ((balance) balance-task)
    (else (error "unknown --task (walk or balance):" task-name))))
(define task
  (let ((changes (append (if (option-ref options 'friction-model #f)
                             `((friction-model . ,(symbol-option 'friction-model 'coulomb))) '())
                         (if (option-ref options 'beam-width #f)
                             `((beam-width . ,(number-option 'beam-width 2.0))) '()))))
    (if (null? changes) base (task-with base #:settings changes))))
(define preset (symbol-option 'descriptors 'feet))
(define descriptors
  (case preset
    ((feet) (list (duty-factor 'left-forearm) (duty-factor 'right-forearm)))
    ((feet-height) (list (duty-factor 'left-forearm) (duty-factor 'right-forearm) mean-height))
    ((height-turn) (list mean-height turning-rate))
    (else (error "unknown --descriptors (feet, feet-height or height-turn):" preset))))
(define out (option-ref options 'out #f))
(define seed (number-option 'seed 1))
(define tournament (number-option 'tournament 1))
(define (load-average)
  (call-with-input-file "/proc/loadavg" (lambda (port) (list (read port) (read port) (read port)))))
(define load-before (load-average))

(define start (get-internal-real-time))
(define resumed? (option-ref options 'resume #f))
(define a
  (if resumed?
      (resume-archive (string-append out "/checkpoints") #:threads (number-option 'threads 0) #:out out)
      (evolve-archive task #:descriptors descriptors #:kind (symbol-option 'kind 'grid) #:cells (number-option 'cells 10)
                  #:evaluations (number-option 'evaluations 25000) #:batch (number-option 'batch 100)
                  #:seed seed #:threads (number-option 'threads 0) #:tournament tournament
                  #:checkpoint (string-append out "/checkpoints") #:out out)))
(define seconds (/ (- (get-internal-real-time) start) 1.0 internal-time-units-per-second))

(when resumed?                          ; the run's own task, seed and tournament, not the options'
  (let ((t (archive-task a)) (settings (archive-settings a)))
    (set! task t)
    (set! task-name (let ((name ((@ (evomotion) task-name) t)))
                      (case name ((walk-task) 'walk) ((balance-task) 'balance) (else name))))
    (set! seed (assq-ref settings 'seed))
    (set! tournament (or (assq-ref settings 'tournament) 1))))
(define best (archive-best a))
(define far (filter (lambda (e) (> (or (elite-distance e) 0) 10)) (archive-elites a)))
(define crossed (filter (lambda (e) (eq? (assq-ref (elite-stats e) 'exit) 'crossed)) (archive-elites a)))
(define summary
  `((task . ,task-name) (seed . ,seed) (evaluations . ,(archive-evaluations a))
    (descriptors . ,(map descriptor-spec descriptors)) (kind . ,(archive-kind a)) (shape . ,(archive-shape a))
    (tournament . ,tournament) ,@(if resumed? '((resumed . #t)) '())
    (friction-model . ,(assq-ref (task-settings task) 'friction-model))
    ,@(if (eq? task-name 'balance) `((beam-width . ,(assq-ref (task-settings task) 'beam-width))) '())
    (wall-seconds . ,seconds) (load-before . ,load-before) (load-after . ,(load-average))
    (filled . ,(archive-filled a)) (cells . ,(archive-size a)) (coverage . ,(archive-coverage a))
    (qd-score . ,(archive-qd-score a))
    (best-fitness . ,(and best (elite-fitness best))) (best-cell . ,(and best (elite-cell best)))
    (best-distance . ,(and best (elite-distance best))) (best-exit . ,(and best (assq-ref (elite-stats best) 'exit)))
    (best-hash . ,(and best (assq-ref (elite-stats best) 'hash)))
    (cells-over-10-m . ,(length far))
    (far-cells . ,(map (lambda (e) (list (elite-cell e) (elite-distance e) (elite-features e))) far))
    (crossed-cells . ,(map elite-cell crossed))))
(call-with-output-file (string-append out "/summary.scm")
  (lambda (port) (write summary port) (newline port)))
(format #t "~a seed ~a: ~a of ~a cells (~,1f%), QD-score ~,2f, best ~,4f (~,2f m, ~a), ~a cells over 10 m, ~a crossed, ~,1f s~%"
        task-name seed (archive-filled a) (archive-size a) (* 100 (archive-coverage a)) (archive-qd-score a)
        (if best (elite-fitness best) 0) (or (and best (elite-distance best)) 0)
        (and best (assq-ref (elite-stats best) 'exit)) (length far) (length crossed) seconds)
