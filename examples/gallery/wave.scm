;;; examples/gallery/wave.scm: evolve the gallery's waving creature, a custom fitness in a few
;;; lines (the task is in wave-task.scm, next to this file).
;;;
;;;   build/bin/evomotion examples/gallery/wave.scm [--pop N] [--generations N] [--seed N] [--out DIR]
;;;
;;; docs/gallery.md shows the result and how to replay examples/gallery/wave.gp.
(use-modules (evomotion) (ice-9 getopt-long) (ice-9 format))

(define options
  (getopt-long (command-line) '((pop (value #t)) (generations (value #t)) (seed (value #t)) (out (value #t)))))
(define (number-option name default)
  (let ((v (option-ref options name #f))) (if v (string->number v) default)))
(define out (option-ref options 'out "out/wave"))

(load (string-append (dirname (current-filename)) "/wave-task.scm"))

(define result
  (evolve wave-task #:pop (number-option 'pop 200) #:generations (number-option 'generations 15)
          #:seed (number-option 'seed 1) #:out out))
(let ((run (result-best-run result)))
  (format #t "best: the hand travelled ~,2f m; the body drifted ~,2f m; ~a after ~a steps~%"
          (hand-travel run) (drift run) (run-exit-reason run) (run-steps run)))
