;;; examples/gallery/track-task.scm: the task of the gallery's tracking humanoid
;;; (docs/gallery.md): track-task on the mocap clip's own figure, for the clip's first 10 s,
;;; with the limits that hold the whole clip (tests/data/mocapbank-walk-track.limits), on
;;; track-task's Coulomb friction 1.
;;; Loaded by anything that replays examples/gallery/track.gp:
;;;
;;;   (load "examples/gallery/track-task.scm")
;;;   (simulate (read-controller "examples/gallery/track.gp") humanoid-track-task)
;;;
;;; The BVH file is ../shared/data/mocapbank-walk.bvh beside the checkout (or the directory
;;; named by EVO_SHARED_DATA). The same task is what examples/track.scm builds with
;;; --limits tests/data/mocapbank-walk-track.limits --seconds 10.
(use-modules (evomotion))

(define track-checkout-root
  ;; the checkout: this file is examples/gallery/track-task.scm in it
  (dirname (dirname (dirname (canonicalize-path (current-filename))))))

(define humanoid-track-task
  (track-task (string-append (or (getenv "EVO_SHARED_DATA") (string-append (dirname track-checkout-root) "/shared/data"))
                             "/mocapbank-walk.bvh")
              #:limits (string-append track-checkout-root "/tests/data/mocapbank-walk-track.limits")
              #:seconds 10))
