;;; examples/gallery/stand-task.scm: the task of the gallery's standing humanoid
;;; (docs/gallery.md): stand-task on the mocap walk's figure, pushed on the root with 60 N
;;; (about a fifth of its weight) for 0.2 s every 2 s, in directions drawn from push seed 1,
;;; on stand-task's Coulomb friction 1.
;;; Loaded by anything that replays examples/gallery/stand.gp:
;;;
;;;   (load "examples/gallery/stand-task.scm")
;;;   (simulate (read-controller "examples/gallery/stand.gp") humanoid-stand-task)
;;;
;;; The BVH file is ../shared/data/mocapbank-walk.bvh beside the checkout (or the directory
;;; named by EVO_SHARED_DATA); its limits are tests/data/mocapbank-walk.limits. The same task
;;; is what examples/stand.scm builds with --push 60 (its other options at their defaults).
(use-modules (evomotion))

(define checkout-root
  ;; the checkout: this file is examples/gallery/stand-task.scm in it
  (dirname (dirname (dirname (canonicalize-path (current-filename))))))

(define mocap-walk-bvh
  (string-append (or (getenv "EVO_SHARED_DATA") (string-append (dirname checkout-root) "/shared/data"))
                 "/mocapbank-walk.bvh"))

(define humanoid-stand-task
  (task-with stand-task
             #:creature (bvh->creature mocap-walk-bvh
                                       #:limits (string-append checkout-root "/tests/data/mocapbank-walk.limits"))
             #:max-steps 2500
             #:settings '((pushes 60.0 2.0) (push-seed . 1))))
