;;; examples/experiments/tune-constants.scm: the measured example of docs/tuning-constants.md:
;;; a controller's constants tuned by CMA-ES (tune) on walk-task, before and after.
;;;
;;;   build/bin/evomotion examples/experiments/tune-constants.scm --controller FILE
;;;       [--friction-model force-limit|coulomb] [--evaluations N] [--seed N] [--threads N]
;;;       [--out FILE]
;;;
;;; The task is walk-task with --friction-model (default: the controller's own, as its
;;; metadata records it, else walk-task's). Prints the settings, the wall time, and for the
;;; controller before and after tuning its fitness (walk-task's, phase 1), its distance along +Z,
;;; steps, exit reason and trajectory hash; then the record of the search. --out writes the
;;; tuned controller (a .gp file that replays by itself: replay FILE).
(use-modules (evomotion) (ice-9 getopt-long) (ice-9 format) (ice-9 popen) (ice-9 rdelim) (srfi srfi-11))

(define options
  (getopt-long (command-line)
               '((controller (value #t) (required? #t)) (friction-model (value #t)) (evaluations (value #t))
                 (seed (value #t)) (threads (value #t)) (out (value #t)))))
(define (number-option name default)
  (let ((v (option-ref options name #f))) (if v (string->number v) default)))

(define start-controller (read-controller (option-ref options 'controller #f)))
(define base (controller-task start-controller #:task walk-task))
(define model (option-ref options 'friction-model #f))
(unless (or (not model) (member model '("force-limit" "coulomb")))
  (error "--friction-model must be force-limit or coulomb, not" model))
(define task (if model (task-with base #:friction-model (string->symbol model)) base))
(define evaluations (number-option 'evaluations 2000))
(define seed (number-option 'seed 1))

(define (describe label c fitness)
  (let* ((run (simulate c task))
         (dz (- (vector-ref (run-final-position run) 2) (vector-ref (run-start-position run) 2))))
    (format #t "~a: fitness ~a, ~,2f m along +Z, ~a steps, ~a, trajectory hash ~a~%"
            label fitness dz (run-steps run) (run-exit-reason run) (run-trajectory-hash run))))

(format #t "tune ~a on walk-task, friction model ~a, ~a evaluations, seed ~a, ~a constants~%"
        (option-ref options 'controller #f) (assq-ref (task-settings task) 'friction-model) evaluations seed
        (length (controller-constants start-controller)))
(define clock (get-internal-real-time))
(define-values (tuned record)
  (tune start-controller task #:evaluations evaluations #:seed seed #:threads (number-option 'threads 0)
        #:progress #f))
(define seconds (/ (- (get-internal-real-time) clock) 1.0 internal-time-units-per-second))
(define load-average
  ;; the machine's load, beside the wall time (other work shares its cores)
  (let* ((port (open-input-pipe "uptime")) (line (read-line port)))
    (close-pipe port)
    (if (eof-object? line) "uptime: no output" (string-trim-both line))))
(format #t "wall time ~,1f s (~a)~%" seconds load-average)
(describe "before" start-controller (tuning-start-fitness record))
(describe "after " tuned (tuning-fitness record))
(format #t "record: ~a iterations of ~a, final sigma ~a, stopped: ~a~%" (tuning-iterations record)
        (tuning-popsize record) (tuning-sigma record) (tuning-stop record))
(format #t "best per iteration: ~{~,4f~^ ~}~%" (tuning-history record))
(let ((out (option-ref options 'out #f)))
  (when out
    (write-controller tuned out)
    (format #t "wrote ~a~%" out)))
