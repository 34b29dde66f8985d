;;; examples/gallery/track-task.scm: the task of the gallery's tracking humanoid
;;; (docs/gallery.md): track-task on the mocap clip's own figure, for the clip's first 10 s,
;;; with the limits that hold the whole clip (data/mocap/mocapbank-walk-track.limits), on
;;; track-task's Coulomb friction 1.
;;; Loaded by anything that replays examples/gallery/track.gp:
;;;
;;;   (load "examples/gallery/track-task.scm")
;;;   (simulate (read-controller "examples/gallery/track.gp") humanoid-track-task)
;;;
;;; The clip and its limits are evomotion's own data (data/mocap in the source tree,
;;; share/evomotion/mocap once installed; evomotion-data-file finds them either way). The same
;;; task is what examples/track.scm builds with --seconds 10 (its default clip and limits).
(use-modules (evomotion))

(define humanoid-track-task
  (track-task (evomotion-data-file "mocap/mocapbank-walk.bvh")
              #:limits (evomotion-data-file "mocap/mocapbank-walk-track.limits")
              #:seconds 10))
