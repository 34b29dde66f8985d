;;; The gallery's replay reports (docs/gallery.md): one self-contained HTML page per gallery
;;; controller, each replayed on its task with the settings its file records (its friction
;;; model among them) and played in the browser (docs/scheme.md, "The run
;;; report"). No evolution: a few seconds in all.
;;;
;;;   build/bin/evomotion examples/gallery/reports.scm docs/gallery
(use-modules (evomotion) (srfi srfi-1))

(define here (canonicalize-path (dirname (car (command-line)))))
(load (string-append here "/wave-task.scm"))
(load (string-append here "/stand-task.scm"))
(load (string-append here "/track-task.scm"))

(define out (if (> (length (command-line)) 1) (cadr (command-line)) "docs/gallery"))
(unless (file-exists? out) (mkdir out))

(for-each
 (lambda (entry)
   (let* ((name (car entry))
          (best (read-controller (string-append here "/" name ".gp")))
          (task (controller-task best #:task (cdr entry)))   ; with the settings the file records
          (file (string-append out "/" name ".html")))
     (write-run-report file #:task task #:best best
                       #:status (string-append "replay of examples/gallery/" name ".gp"))
     (format #t "wrote ~a~%" file)))
 `(("walker" . ,walk-task) ("walker-coulomb" . ,walk-task) ("beam" . ,balance-task) ("wave" . ,wave-task) ("stand" . ,humanoid-stand-task)
   ("track" . ,humanoid-track-task)))
