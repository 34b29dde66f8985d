;;; examples/gallery/humanoid-clips.scm: the walking humanoid's gallery clips (docs/gallery.md,
;;; docs/humanoid.md): SIMBICON's walk, the same under 100 N pushes, the walk evolved from
;;; it, the walk evolved from scratch, the trackers of DeepMimic's walk clip, unpushed and pushed,
;;; and of its run clip, each replayed from its .gp file and written with record (a 640 x 360 mp4 at 30 fps and
;;; a 320 x 180 GIF at 10 fps) and export-gltf (a .glb of the figure and its motion).
;;;
;;;   xvfb-run -a build/bin/evomotion examples/gallery/humanoid-clips.scm OUT-DIR [NAME...]
;;;
;;; NAME is simbicon, simbicon-pushed, simbicon-evolved, scratch-walk, track-walk, track-walk-pushed
;;; or track-run
;;; (default: every one); OUT-DIR is
;;; docs/img/gallery for the gallery's own.
(use-modules (evomotion) (srfi srfi-1))

(define here (dirname (canonicalize-path (car (command-line)))))
(define pushed (task-with humanoid-walk-task #:pushes '(100.0 2.0 0.2)))

(define clips
  ;; (NAME FILE TASK LABEL)
  `(("simbicon" "simbicon.gp" ,humanoid-walk-task "SIMBICON, DeepMimic humanoid, Coulomb friction")
    ("simbicon-pushed" "simbicon.gp" ,pushed "SIMBICON under 100 N pushes every 2 s")
    ("simbicon-evolved" "simbicon-evolved.gp" ,pushed "SIMBICON evolved 50 x 10 under pushes")
    ("scratch-walk" "scratch-walk.gp" ,humanoid-steady-walk-task "Evolved from scratch, mirror, 500 x 50, seed 1")
    ("track-walk" "track-walk.gp" ,humanoid-track-walk-task "Tracking DeepMimic's walk clip, 20 s")
    ("track-walk-pushed" "track-walk-pushed.gp" ,humanoid-track-pushed-task "Tracking the walk under 100 N pushes")
    ("track-run" "track-run.gp" ,humanoid-track-run-task "Tracking DeepMimic's run clip, 10 s")))

(define args (cdr (command-line)))
(when (null? args)
  (format (current-error-port) "usage: humanoid-clips.scm OUT-DIR [NAME...]~%")
  (exit 2))
(define out (car args))
(define names (if (null? (cdr args)) (map car clips) (cdr args)))
(for-each (lambda (name)
            (unless (assoc name clips)
              (format (current-error-port) "humanoid-clips.scm: no clip ~a (known: ~a)~%" name (map car clips))
              (exit 2)))
          names)

(for-each
 (lambda (name)
   (let* ((entry (assoc name clips))
          (c (read-controller (string-append here "/" (cadr entry))))
          (task (caddr entry))
          (label (cadddr entry)))
     (record c task (string-append out "/" name ".mp4") #:width 640 #:height 360 #:label label #:progress #f)
     (record c task (string-append out "/" name ".gif") #:width 320 #:height 180 #:fps 10 #:label label
             #:progress #f)
     (export-gltf c task (string-append out "/" name ".glb"))
     (format #t "~a: ~a.mp4, ~a.gif, ~a.glb~%" name name name name)))
 names)
