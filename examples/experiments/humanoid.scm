;;; examples/experiments/humanoid.scm: one measured humanoid walking run of docs/humanoid.md.
;;;
;;;   build/bin/evomotion examples/experiments/humanoid.scm [--seed N] [--pop N]
;;;       [--generations N] [--threads N] [--from FILE] [--pushes] [--crossover-dofs K]
;;;       [--mirror] [--step H] [--fitness walk|steady] [--resume] --out DIR
;;;
;;; Evolves humanoid-walk-task (DeepMimic's humanoid, 20 s, Coulomb friction 1, the gait
;;; inputs and the SIMBICON control mode) from scratch, or with --from FILE seeded with that
;;; controller (examples/gallery/simbicon.gp), under 100 N pushes for 0.2 s every 2 s with
;;; --pushes; --crossover-dofs K crosses K of a pair's 28 DOF genomes (default 1: crossing all
;;; of them at once breaks a walking structure); --mirror evolves mirror-symmetric controllers
;;; (evolve #:mirror #t: each left DOF is its right twin's mirror image, docs/evolution.md);
;;; --step H runs the task at H seconds a step (20 s: 20 / H steps; default 0.002, the
;;; task's own); --fitness steady runs humanoid-steady-walk-task instead (5 ms steps, scored by
;;; humanoid-steady-walk-fitness: docs/humanoid.md, "From scratch"); --resume continues the run
;;; in DIR (killed, or run with fewer --generations) to --generations, with the same other
;;; options (they name the task the summary replays on). Checkpoints in DIR/checkpoints (a killed run
;;; continues with (resume "DIR/checkpoints")); writes DIR/best.gp, DIR/stats.tsv and
;;; DIR/summary.scm: the wall time and load, and what humanoid-walk-summary reads from the
;;; best's walk without and with pushes (seconds, fell, forward, drift, touchdowns, heading)
;;; with its energy and trajectory hash, and the same for the --from controller.
(use-modules (evomotion) (ice-9 getopt-long) (ice-9 format) (srfi srfi-1))

(define options
  (getopt-long (command-line)
               '((seed (value #t)) (pop (value #t)) (generations (value #t)) (threads (value #t))
                 (from (value #t)) (pushes) (crossover-dofs (value #t)) (mirror) (step (value #t)) (fitness (value #t)) (resume)
                 (out (value #t) (required? #t)))))
(define (number-option name default)
  (let ((v (option-ref options name #f)))
    (if v
        (or (string->number v) (error (format #f "humanoid.scm: --~a: not a number: ~a" name v)))
        default)))

(define step (number-option 'step 0.002))
(define fitness-name (string->symbol (option-ref options 'fitness "walk")))
(unless (memq fitness-name '(walk steady))
  (error (format #f "humanoid.scm: --fitness: walk or steady, not ~a" fitness-name)))
(when (and (eq? fitness-name 'steady) (option-ref options 'step #f))
  (error "humanoid.scm: --fitness steady runs humanoid-steady-walk-task, whose step is 5 ms: no --step"))
(define walk-task
  (cond ((eq? fitness-name 'steady) humanoid-steady-walk-task)
        ((= step 0.002) humanoid-walk-task)
        (else (task-with humanoid-walk-task #:step step #:max-steps (inexact->exact (round (/ 20.0 step)))))))
(define pushed-task (task-with walk-task #:pushes '(100.0 2.0 0.2)))
(define task (if (option-ref options 'pushes #f) pushed-task walk-task))
(define from (let ((f (option-ref options 'from #f))) (and f (read-controller f))))
(define out (option-ref options 'out #f))
(define seed (number-option 'seed 1))
(define (load-average)
  (call-with-input-file "/proc/loadavg" (lambda (port) (list (read port) (read port) (read port)))))

(define (walk-summary c)
  "What humanoid-walk-summary reads from C's walk without and with pushes, with energy and hash."
  (map (lambda (label t)
         (let ((run (simulate c t)))
           `(,label ,@(humanoid-walk-summary run)
                    (energy . ,(run-energy run))
                    (fitness . ,(humanoid-walk-fitness run 1.0))
                    (steady-fitness . ,(humanoid-steady-walk-fitness run 1.0))
                    (trajectory-hash . ,(run-trajectory-hash run)))))
       '(unpushed pushed) (list walk-task pushed-task)))

(define load-before (load-average))
(define start (get-internal-real-time))
(define result
  (if (option-ref options 'resume #f)
      ;; continue a killed run, or one of fewer generations, to --generations: the same
      ;; generations as one uninterrupted run (docs/scheme.md, "resume")
      (resume (string-append out "/checkpoints") #:generations (number-option 'generations 50)
              #:threads (number-option 'threads 0))
  (evolve task #:pop (number-option 'pop 500) #:generations (number-option 'generations 50)
          #:seed seed #:threads (number-option 'threads 0)
          #:crossover-dofs (number-option 'crossover-dofs 1)
          #:mirror (option-ref options 'mirror #f)
          #:seeds (if from (list from) '())
          #:checkpoint (string-append out "/checkpoints") #:out out)))
(define seconds (/ (- (get-internal-real-time) start) 1.0 internal-time-units-per-second))

(define summary
  `((seed . ,seed) (pop . ,(number-option 'pop 500)) (generations . ,(number-option 'generations 50))
    (pushes . ,(and (option-ref options 'pushes #f) #t))
    (crossover-dofs . ,(number-option 'crossover-dofs 1))
    (mirror . ,(option-ref options 'mirror #f)) (step . ,(assq-ref (task-settings walk-task) (quote step))) (fitness . ,fitness-name)
    (from . ,(option-ref options 'from #f)) (resumed . ,(option-ref options 'resume #f))
    (wall-seconds . ,seconds) (load-before . ,load-before) (load-after . ,(load-average))
    (best-fitness . ,(result-best-fitness result))
    (best . ,(walk-summary (result-best result)))
    ,@(if from `((seed-controller . ,(walk-summary from))) '())))
(let ((tmp (string-append out "/summary.scm.tmp")))
  (call-with-output-file tmp (lambda (port) (write summary port) (newline port)))
  (rename-file tmp (string-append out "/summary.scm")))
(format #t "seed ~a: best fitness ~,3f, ~,1f s~%~s~%" seed (result-best-fitness result) seconds
        (assq-ref summary 'best))
