;;; bench/serial-work.scm: a fixed evolve of thesis-walk-task for bench/counts, which counts the
;;; instructions outside the episodes (breeding, scoring, statistics, the Scheme loop and glue:
;;; the serial work of a generation) under callgrind. Episodes are cut to 50 steps, which
;;; leaves the per-individual serial work as it is and keeps valgrind's run short.
;;;
;;;   build/bin/evomotion bench/serial-work.scm POP GENERATIONS
;;;
;;; bench/counts runs it at GENERATIONS 1 and 2: the difference is one bred generation.
(use-modules (evomotion))

(define (argument k)
  "The K-th command-line argument as a positive integer, or exit with the usage."
  (let* ((args (cdr (command-line)))
         (n (and (> (length args) k) (string->number (list-ref args k)))))
    (unless (and (exact-integer? n) (> n 0))
      (format (current-error-port) "usage: evomotion bench/serial-work.scm POP GENERATIONS (positive integers)~%")
      (exit 2))
    n))

(define pop (argument 0))
(define generations (argument 1))
(evolve (task-with thesis-walk-task #:max-steps 50) #:pop pop #:generations generations #:seed 1 #:threads 1
        #:progress #f)
(format #t "individuals: ~a~%" (* pop generations))
