;;; bench/fold-stand.scm: do BVH rigs stand under stand-task (docs/bvh.md, "Folding joints" and
;;; "Mass and strength rules")? Each figure holds its rest pose with the all-zero controller on
;;; stand-task (Coulomb friction 1, 2500 steps of 9 ms, 40 N pushes on the root for 0.2 s every
;;; 2 s), with its pushes and without; one line per run: steps stood, how it ended, the replay
;;; hash and the wall time per step (a loaded machine's: print `uptime' beside it).
;;;
;;;   build/bin/evomotion bench/fold-stand.scm        (from the repository root)
(use-modules (evomotion) (ice-9 format))

(define (stand fig . settings)
  (let* ((t (apply task-with stand-task #:creature fig settings))
         (zero (make-controller (map (lambda (d) (cons d (string->genome "0" (task-operators t))))
                                     (creature-dofs fig))))
         (t0 (get-internal-real-time))
         (r (simulate zero t))
         (s (/ (- (get-internal-real-time) t0) 1.0 internal-time-units-per-second)))
    (format #t "~a (~a bodies, ~a DOFs)~a: ~a of ~a steps, ~a, hash ~a, ~a us/step~%"
            (creature-name fig) (length (creature-bodies fig)) (length (creature-dofs fig))
            (if (null? settings) "" " without pushes") (run-steps r) (run-max-steps r)
            (run-exit-reason r) (run-trajectory-hash r) (inexact->exact (round (* 1e6 (/ s (run-steps r))))))))

(define (both fig) (stand fig) (stand fig #:pushes #f))

(define rig "tests/data/mixamo-rig.bvh")
(define fold '("*Hand?*" "*_End" "*ToeBase"))
(both (bvh->creature rig #:name 'mixamo-folded #:fold fold))
(both (bvh->creature rig #:name 'mixamo-whole))
(both (bvh->creature rig #:name 'mixamo-folded-de-leva-70 #:fold fold #:mass 'de-leva #:body-mass 70 #:torque 'per-kg))

(define mocap (evomotion-data-file "mocap/mocapbank-walk.bvh"))
(define limits (evomotion-data-file "mocap/mocapbank-walk.limits"))
(both (bvh->creature mocap #:limits limits #:name 'mocap))
(both (bvh->creature mocap #:limits limits #:name 'mocap-ball-de-leva #:ball-joints #t #:mass 'de-leva))
(both (bvh->creature mocap #:name 'mocap-nosidecar-ball-de-leva #:ball-joints #t #:mass 'de-leva))
