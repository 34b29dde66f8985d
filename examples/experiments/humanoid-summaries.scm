;;; examples/experiments/humanoid-summaries.scm: the table of docs/humanoid.md's humanoid
;;; walking runs, from the summary.scm files examples/experiments/humanoid.scm writes.
;;;
;;;   build/bin/evomotion examples/experiments/humanoid-summaries.scm [--file NAME] DIR...
;;;
;;; One Markdown row per run directory DIR (its DIR/summary.scm, or DIR/NAME with --file, e.g.
;;; summary-20.scm): the seed, pop x generations, the best's fitness, its unpushed walk
;;; (seconds, fell, forward, drift, touchdowns, largest heading, energy), its pushed walk
;;; (seconds and forward), the wall time and the replay hash; then how many runs walk at least
;;; 10 m in 20 s without a fall (issue 31's target).
(use-modules (ice-9 format) (ice-9 getopt-long))

(define options (getopt-long (command-line) '((file (value #t)))))
(define file (option-ref options 'file "summary.scm"))
(define dirs (option-ref options '() '()))
(when (null? dirs)
  (format (current-error-port) "usage: humanoid-summaries.scm [--file NAME] DIR...~%")
  (exit 2))

(define (summary-of dir)
  (let ((path (string-append dir "/" file)))
    (unless (file-exists? path)
      (format (current-error-port) "humanoid-summaries.scm: ~a: no such file~%" path)
      (exit 1))
    (call-with-input-file path read)))

(define (round* x) (inexact->exact (round x)))

(define (walks? walk)
  (and (not (assq-ref walk 'fell)) (>= (assq-ref walk 'forward) 10.0)))

(format #t "| run | seed | pop x gens | best fitness | seconds | fell | forward (m) | drift (m) | touchdowns | heading at most | energy (J) | pushed: seconds, forward | wall (s) | replay hash |~%")
(format #t "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|~%")
(define walking
  (let loop ((dirs dirs) (n 0))
    (if (null? dirs)
        n
        (let* ((s (summary-of (car dirs)))
               (best (assq-ref s 'best))
               (u (assq-ref best 'unpushed))
               (p (assq-ref best 'pushed)))
          (format #t "| ~a | ~a | ~a x ~a | ~,3f | ~,2f | ~a | ~,2f | ~,2f | ~a | ~,1f° | ~a | ~,2f s, ~,2f m | ~a~a | ~a |~%"
                  (basename (car dirs)) (assq-ref s 'seed) (assq-ref s 'pop) (assq-ref s 'generations)
                  (assq-ref s 'best-fitness) (assq-ref u 'seconds) (if (assq-ref u 'fell) "yes" "no")
                  (assq-ref u 'forward) (assq-ref u 'drift) (assq-ref u 'touchdowns) (assq-ref u 'max-heading)
                  (round* (assq-ref u 'energy)) (assq-ref p 'seconds) (assq-ref p 'forward) (round* (assq-ref s 'wall-seconds))
                  (if (assq-ref s 'resumed) " (resumed part)" "") (assq-ref u 'trajectory-hash))
          (loop (cdr dirs) (+ n (if (walks? u) 1 0)))))))
(format #t "~%~a of ~a runs walk at least 10 m in 20 s without a fall.~%" walking (length dirs))
