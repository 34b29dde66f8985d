;;; examples/gallery/stand-task.scm: the task of the gallery's standing humanoid
;;; (docs/gallery.md): stand-task on the mocap walk's figure, pushed on the root with 60 N
;;; (about a fifth of its weight) for 0.2 s every 2 s, in directions drawn from push seed 1,
;;; on stand-task's Coulomb friction 1.
;;; Loaded by anything that replays examples/gallery/stand.gp:
;;;
;;;   (load "examples/gallery/stand-task.scm")
;;;   (simulate (read-controller "examples/gallery/stand.gp") humanoid-stand-task)
;;;
;;; The clip and its limits (data/mocap/mocapbank-walk.bvh and mocapbank-walk.limits) are
;;; evomotion's own data (share/evomotion/mocap once installed; evomotion-data-file finds them
;;; either way). The same task is what examples/stand.scm builds with --push 60 (its other
;;; options, the clip and limits among them, at their defaults).
(use-modules (evomotion))

(define mocap-walk-bvh (evomotion-data-file "mocap/mocapbank-walk.bvh"))

(define humanoid-stand-task
  (task-with stand-task
             #:creature (bvh->creature mocap-walk-bvh
                                       #:limits (evomotion-data-file "mocap/mocapbank-walk.limits"))
             #:max-steps 2500
             #:settings '((pushes 60.0 2.0) (push-seed . 1))))
