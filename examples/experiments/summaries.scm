;;; examples/experiments/summaries.scm: Markdown tables of the runs of docs/experiments.md and
;;; docs/tuning.md from their summary.scm files (written by run.scm and archive.scm).
;;;
;;;   build/bin/evomotion examples/experiments/summaries.scm DIR...
;;;
;;; One table for the evolve runs (run.scm) and one for the MAP-Elites runs (archive.scm) among
;;; the DIRs, a row per run, then the median of each table's distance column. A body length is
;;; 2 m (the Sims creature's body box).
(use-modules (ice-9 format) (srfi srfi-1))

(define dirs (cdr (command-line)))
(define (summary dir)
  (let ((f (string-append dir "/summary.scm")))
    (and (file-exists? f) (cons dir (call-with-input-file f read)))))
(define runs (filter-map summary dirs))
(for-each (lambda (d) (unless (assoc d runs) (format (current-error-port) "no summary.scm in ~a: skipped~%" d))) dirs)
(define (ref s k) (assq-ref (cdr s) k))
(define (archive? s) (ref s 'qd-score))
(define (median xs)
  (let* ((s (sort xs <)) (n (length s)))
    (cond ((zero? n) +nan.0)
          ((odd? n) (list-ref s (quotient n 2)))
          (else (/ (+ (list-ref s (- (quotient n 2) 1)) (list-ref s (quotient n 2))) 2)))))
(define (load-text s)
  (let ((a (ref s 'load-before)) (b (ref s 'load-after)))
    (if (and a b) (format #f "~,1f / ~,1f" (car a) (car b)) "-")))

(define ga (remove archive? runs))
(define me (filter archive? runs))

(unless (null? ga)
  (format #t "| run | seed | pop x gens | friction | gain / FMax | final Z (m) | body lengths | exit @ steps | quarters (m) | best fitness | best size | wall (s) | load (1 min, before / after) | replay hash |~%")
  (format #t "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|~%")
  (for-each
   (lambda (s)
     (format #t "| ~a | ~a | ~a x ~a | ~a | ~a / ~a | ~,2f | ~,2f | ~a @ ~a | ~{~,2f~^ / ~} | ~,3f | ~a | ~d | ~a | ~a |~%"
             (basename (car s)) (ref s 'seed) (ref s 'pop) (ref s 'generations) (or (ref s 'friction-model) "-")
             (ref s 'motor-gain) (ref s 'motor-fmax) (ref s 'final-z) (/ (ref s 'final-z) 2.0)
             (ref s 'exit) (ref s 'steps) (ref s 'quarters) (ref s 'best-fitness) (ref s 'best-size)
             (inexact->exact (round (ref s 'wall-seconds))) (load-text s) (ref s 'trajectory-hash)))
   ga)
  (format #t "~%Median final Z of these ~a runs: ~,2f m (~,2f body lengths).~%~%"
          (length ga) (median (map (lambda (s) (ref s 'final-z)) ga)) (/ (median (map (lambda (s) (ref s 'final-z)) ga)) 2.0)))

(unless (null? me)
  (format #t "| run | seed | evaluations | descriptors | cells filled | coverage | QD-score | best fitness | best +Z (m) | best exit | cells over 10 m | crossed | wall (s) | load (1 min, before / after) | best's replay hash |~%")
  (format #t "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|~%")
  (for-each
   (lambda (s)
     (format #t "| ~a | ~a | ~a | ~a | ~a of ~a | ~,1f% | ~,2f | ~,3f | ~,2f | ~a | ~a | ~a | ~d | ~a | ~a |~%"
             (basename (car s)) (ref s 'seed) (ref s 'evaluations) (ref s 'descriptors)
             (ref s 'filled) (ref s 'cells) (* 100 (ref s 'coverage)) (ref s 'qd-score)
             (or (ref s 'best-fitness) 0) (or (ref s 'best-distance) 0) (ref s 'best-exit)
             (ref s 'cells-over-10-m) (length (or (ref s 'crossed-cells) '()))
             (inexact->exact (round (ref s 'wall-seconds))) (load-text s) (ref s 'best-hash)))
   me)
  (format #t "~%Median best +Z of these ~a archives: ~,2f m; median cells over 10 m: ~a; median coverage ~,1f%.~%"
          (length me) (median (map (lambda (s) (or (ref s 'best-distance) 0)) me))
          (exact->inexact (median (map (lambda (s) (ref s 'cells-over-10-m)) me)))
          (* 100 (median (map (lambda (s) (ref s 'coverage)) me)))))
