;;; examples/gallery/gaits.scm: four MAP-Elites gaits for the gallery, picked from an archive
;;; of evolve-archive (its archive.scm; docs/experiments.md, "Issue 33", has the four it picks
;;; from docs/data/issue-33/me-walk-t3-1, and why the gallery does not show them). Among the
;;; elites that travel more than
;;; 5 body lengths (10 m) along +Z, the farthest first, then each next one the elite farthest
;;; in descriptor space (ranges scaled to [0, 1]) from those already picked, so that the four
;;; differ as much as the archive allows. Writes OUT-DIR/gait-a.gp .. gait-d.gp (each elite's
;;; file, as write-archive makes it: replay scores it to its fitness) and prints a Markdown row
;;; per gait: cell, descriptor values, distance, fitness, exit and replay hash.
;;;
;;;   build/bin/evomotion examples/gallery/gaits.scm ARCHIVE.scm OUT-DIR
(use-modules (evomotion) (ice-9 format) (srfi srfi-1))

(define args (cdr (command-line)))
(unless (= (length args) 2)
  (format (current-error-port) "usage: gaits.scm ARCHIVE.scm OUT-DIR~%")
  (exit 2))
(define a (read-archive (car args)))
(define out (cadr args))

(define (scaled e)
  (map (lambda (d v) (let ((r (descriptor-range d))) (/ (- v (car r)) (- (cdr r) (car r)))))
       (archive-descriptors a) (vector->list (elite-features e))))
(define (gap e f) (sqrt (apply + (map (lambda (x y) (expt (- x y) 2)) (scaled e) (scaled f)))))

(define far (sort (filter (lambda (e) (> (or (elite-distance e) 0) 10)) (archive-elites a))
                  (lambda (x y) (> (elite-distance x) (elite-distance y)))))
(when (< (length far) 4)
  (format (current-error-port) "gaits.scm: only ~a elites travel more than 10 m~%" (length far))
  (exit 1))
(define picked-elites
  (let loop ((chosen (list (car far))))
    (if (= (length chosen) 4)
        (reverse chosen)
        (let* ((rest (remove (lambda (e) (memq e chosen)) far))
               (spread (lambda (e) (apply min (map (lambda (c) (gap e c)) chosen))))
               (next (fold (lambda (e best) (if (or (not best) (> (spread e) (spread best))) e best)) #f rest)))
          (loop (cons next chosen))))))

(format #t "| gait | cell | ~{~a~^ | ~} | +Z (m) | fitness | exit | replay hash |~%"
        (map descriptor-name (archive-descriptors a)))
(format #t "|---|---|~{~a~}---|---|---|---|~%" (map (lambda (d) "---|") (archive-descriptors a)))
(for-each
 (lambda (e letter)
   (let ((file (format #f "~a/gait-~a.gp" out letter)))
     (write-controller ((@ (evomotion archive-files) elite-with-meta) e a) file)
     (format #t "| ~a | ~a | ~{~,3f~^ | ~} | ~,2f | ~,4f | ~a | ~a |~%" letter (elite-cell e)
             (vector->list (elite-features e)) (elite-distance e) (elite-fitness e)
             (assq-ref (elite-stats e) 'exit) (assq-ref (elite-stats e) 'hash))))
 picked-elites '("a" "b" "c" "d"))
