;;; examples/experiments/chatter.scm: how much of a controller's motion is buzz: for each
;;; .gp file, replayed on the task it records (controller-task), the share of steps in which a
;;; DOF's target angle (the genome's output) jumps by more than 0.3 rad from the step before,
;;; per DOF, and the largest. A gait that swings its arms has none; a target that flips every
;;; few steps drives the joint at tens of hertz (docs/tuning.md, "Buzz").
;;;
;;;   build/bin/evomotion examples/experiments/chatter.scm FILE.gp...
(use-modules (evomotion) (ice-9 format) (srfi srfi-1))

(define (jumps v)
  "The share of the steps of V where the value moves by more than 0.3 from the step before."
  (let loop ((i 1) (n 0))
    (if (>= i (vector-length v))
        (if (< (vector-length v) 2) 0.0 (/ n (- (vector-length v) 1.0)))
        (loop (+ i 1) (if (> (abs (- (vector-ref v i) (vector-ref v (- i 1)))) 0.3) (+ n 1) n)))))

(for-each
 (lambda (file)
   (let* ((c (read-controller file))
          (dofs (controller-dofs c))
          (channels (map (lambda (d) (format #f "(output ~a)" d)) dofs))
          (task (task-with (controller-task c) #:trace channels))
          (r (simulate c task))
          (shares (map (lambda (ch) (jumps (run-trace r ch))) channels)))
     (format #t "~a: ~,2f m along +Z; jumps per DOF ~{~,3f~^ ~}; largest ~,3f (~a)~%"
             file (- (vector-ref (run-final-position r) 2) (vector-ref (run-start-position r) 2))
             shares (apply max shares) (list-ref dofs (list-index (lambda (s) (= s (apply max shares))) shares)))))
 (cdr (command-line)))
