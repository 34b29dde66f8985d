;;; examples/gallery/clips.scm: the five-box creature's gallery clips (docs/gallery.md), each
;;; replayed from its .gp file on the task it records (controller-task: its friction model
;;; among the settings) and written with record: a 640 x 360 mp4 at 30 fps and a 320 x 180 GIF.
;;;
;;;   xvfb-run -a build/bin/evomotion examples/gallery/clips.scm OUT-DIR [NAME...]
;;;
;;; NAME is walker, walker-coulomb, beam or wave (default: every one); OUT-DIR is
;;; docs/img/gallery for the gallery's own.
(use-modules (evomotion) (srfi srfi-1))

(define here (dirname (canonicalize-path (car (command-line)))))
(load (string-append here "/wave-task.scm"))

(define clips
  ;; (NAME TASK GIF-FPS LABEL): the labels of docs/gallery.md's GIFs. walker and beam were
  ;; evolved on the force limit and record no friction model, so they replay on it;
  ;; walker-coulomb and wave (evolved again on 2026-12-25) record Coulomb friction.
  `(("walker" ,walk-task 8 "walk-task seed 1")
    ("walker-coulomb" ,walk-task 8 "walk-task seed 5, Coulomb friction")
    ("beam" ,balance-task 8 "balance-task seed 1")
    ("wave" ,wave-task 10 "wave-task seed 1, Coulomb friction")))

(define args (cdr (command-line)))
(when (null? args)
  (format (current-error-port) "usage: clips.scm OUT-DIR [NAME...]~%")
  (exit 2))
(define out (car args))
(define names (if (null? (cdr args)) (map car clips) (cdr args)))

(for-each
 (lambda (name)
   (let ((entry (assoc name clips)))
     (unless entry (format (current-error-port) "clips.scm: no clip ~a (known: ~a)~%" name (map car clips)) (exit 2))
     (let* ((c (read-controller (string-append here "/" name ".gp")))
            (task (controller-task c #:task (cadr entry)))
            (label (cadddr entry)))
       (record c task (string-append out "/" name ".mp4") #:width 640 #:height 360 #:label label #:progress #f)
       (record c task (string-append out "/" name ".gif") #:width 320 #:height 180 #:fps (caddr entry) #:label label
               #:progress #f)
       (format #t "wrote ~a/~a.mp4 and .gif~%" out name))))
 names)
