;;; examples/experiments/track-walk.scm: a tracker of DeepMimic's walk clip, built from the
;;; hand-written SIMBICON walker and tuned by CMA-ES (docs/humanoid.md, "Tracking the walk").
;;;
;;;   build/bin/evomotion examples/experiments/track-walk.scm --seed S --out DIR
;;;       [--from FILE] [--threads N]
;;;
;;; Starts from examples/gallery/simbicon.gp (or --from FILE), the SIMBICON walker of
;;; humanoid-walk-task, and tunes its constants (tune: CMA-ES, structure fixed) on
;;; humanoid-track-walk-task, whose fitness (humanoid-track-fitness) rewards staying up 20 s,
;;; a small joint error against the clip and a root near the clip's root. Four stages, each
;;; from the one before:
;;;   1. every DOF as in the walker: 600 evaluations, step size 0.2 (relative), seed S;
;;;   2. the legs (hips, knees, ankles) as tuned, every other DOF the clip's own angle
;;;      (ref AXIS JOINT): 800 evaluations, 0.2, seed S;
;;;   3. the same controller again, small steps: 1000 evaluations, 0.05, seed S + 2;
;;;   4. stage 3's controller on humanoid-track-pushed-task (10 s, 100 N for 0.2 s every 2 s):
;;;      800 evaluations, 0.05, seed S + 3.
;;; (The stage seeds are those of the first run, seed 1, which found the gallery's trackers.)
;;; Writes DIR/walk.gp (stage 3), DIR/pushed.gp (stage 4) and DIR/summary.scm: each stage's
;;; evaluations, wall and CPU seconds and load, and humanoid-track-summary of both
;;; controllers on both tasks with their fitness and trajectory hashes. Deterministic: the
;;; files depend on S and --from only, never on --threads.
(use-modules (evomotion) (ice-9 getopt-long) (ice-9 format) (srfi srfi-1) (srfi srfi-11))

(define options
  (getopt-long (command-line)
               '((seed (value #t)) (out (value #t) (required? #t)) (from (value #t)) (threads (value #t)))))
(define (number-option name default)
  (let ((v (option-ref options name #f)))
    (if v
        (or (string->number v) (error (format #f "track-walk.scm: --~a: not a number: ~a" name v)))
        default)))
(define seed (number-option 'seed 1))
(define threads (number-option 'threads 0))
(define out (option-ref options 'out #f))
(define from (option-ref options 'from
                         (string-append (dirname (dirname (current-filename))) "/gallery/simbicon.gp")))
(unless (file-exists? out) (mkdir out))

(define walk-task humanoid-track-walk-task)
(define pushed-task humanoid-track-pushed-task)
(define ops (task-operators walk-task))

(define (dof-joint dof)
  "DOF's joint name and axis, as two strings (\"right_hip-x\" gives \"right_hip\" and \"x\")."
  (let* ((name (symbol->string dof)) (i (string-index name #\-)))
    (values (substring name 0 i) (substring name (+ i 1)))))
(define (leg-joint? joint)
  (any (lambda (suffix) (string-suffix? suffix joint)) '("_hip" "_knee" "_ankle")))

(define (over-task c legs-only?)
  "C's genomes over the tracking task's creature and operators; with LEGS-ONLY?, every DOF
but the legs' plays the clip's angle, (ref AXIS JOINT)."
  (make-controller
   (map (lambda (dof)
          (let-values (((joint axis) (dof-joint dof)))
            (cons dof (string->genome (if (or (not legs-only?) (leg-joint? joint))
                                          (genome->string (controller-genome c dof))
                                          (format #f "(ref ~a ~a)" axis joint))
                                      ops))))
        (task-dofs walk-task))
   #:creature (task-creature-name walk-task)))

(define (load-average) (call-with-input-file "/proc/loadavg" read))
(define (cpu-seconds)
  (let ((t (times))) (exact->inexact (/ (+ (tms:utime t) (tms:stime t)) internal-time-units-per-second))))

(define (stage name c task evaluations sigma stage-seed)
  "Tune C on TASK; print and return the best controller with the stage's record."
  (let* ((wall0 (get-internal-real-time)) (cpu0 (cpu-seconds)) (load0 (load-average)))
    (let-values (((best record) (tune c task #:evaluations evaluations #:sigma sigma #:seed stage-seed
                                      #:threads threads #:progress #f)))
      (let ((entry `(,name (evaluations . ,(tuning-evaluations record)) (stop . ,(tuning-stop record))
                           (seed . ,stage-seed) (sigma . ,sigma)
                           (fitness . ,(humanoid-track-fitness (simulate best task) 1.0))
                           (wall-seconds . ,(/ (- (get-internal-real-time) wall0) 1.0 internal-time-units-per-second))
                           (cpu-seconds . ,(- (cpu-seconds) cpu0))
                           (load . (,load0 ,(load-average))))))
        (format #t "stage ~a: fitness ~,4f after ~a evaluations, ~,0f s~%" name (assq-ref (cdr entry) 'fitness)
                (tuning-evaluations record) (assq-ref (cdr entry) 'wall-seconds))
        (values best entry)))))

(define start (over-task (read-controller from) #f))
(define-values (c1 e1) (stage 'all start walk-task 600 0.2 seed))
(define-values (c2 e2) (stage 'legs (over-task c1 #t) walk-task 800 0.2 seed))
(define-values (c3 e3) (stage 'legs-fine c2 walk-task 1000 0.05 (+ seed 2)))
(define-values (c4 e4) (stage 'pushed c3 pushed-task 800 0.05 (+ seed 3)))

(define (report c)
  (map (lambda (label task)
         (let ((run (simulate c task)))
           `(,label ,@(humanoid-track-summary run)
                    (fitness . ,(humanoid-track-fitness run 1.0))
                    (trajectory-hash . ,(run-trajectory-hash run)))))
       '(walk pushed) (list walk-task pushed-task)))

(define clip-meta '((clip . "deepmimic/humanoid3d_walk.txt")))
(write-controller c3 (string-append out "/walk.gp") #:meta clip-meta)
(write-controller c4 (string-append out "/pushed.gp") #:meta clip-meta)
(define summary
  `((seed . ,seed) (from . ,from) (stages ,e1 ,e2 ,e3 ,e4)
    (walk.gp ,@(report c3)) (pushed.gp ,@(report c4))))
(call-with-output-file (string-append out "/summary.scm.tmp")
  (lambda (port) (write summary port) (newline port)))
(rename-file (string-append out "/summary.scm.tmp") (string-append out "/summary.scm"))
(for-each (lambda (file)
            (for-each (lambda (r)
                        (format #t "~a on ~a: ~,2f s~a, joint error ~,3f rad, root error ~,3f m, travel ~,1f%, hash ~a~%"
                                (car file) (car r) (assq-ref (cdr r) 'seconds) (if (assq-ref (cdr r) 'fell) " (fell)" "")
                                (assq-ref (cdr r) 'pose-error) (assq-ref (cdr r) 'root-error)
                                (* 100 (assq-ref (cdr r) 'travel)) (assq-ref (cdr r) 'trajectory-hash)))
                      (cdr file)))
          (list (assq 'walk.gp summary) (assq 'pushed.gp summary)))
