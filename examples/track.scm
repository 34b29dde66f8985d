;;; examples/track.scm: a figure follows its BVH clip (track-task, docs/scheme.md "Tasks").
;;; Generation 0 is seeded with the open-loop controller that plays the clip
;;; ((ref AXIS JOINT) on every DOF), which follows closely but cannot balance, the same with room
;;; for feedback ((+ (ref AXIS JOINT) 0)), the player with hand-written balance feedback on the
;;; hips and ankles (below), and the one that holds the initial pose (every genome 0), which
;;; stands but does not follow; evolution mixes and extends them. The best run is exported as BVH
;;; for the clip's skeleton, to lay next to the source clip in Blender.
;;;
;;;   build/bin/evomotion examples/track.scm [--bvh FILE [--limits FILE]] [--seconds S] [--pop N]
;;;                       [--generations N] [--seed N] [--threads N] [--start clip|rest]
;;;                       [--friction-model force-limit|coulomb] [--out DIR] [--overwrite | --resume]
;;;                       [--help]
;;;
;;; --start: where the figure starts, the clip's first frame (the default) or its initial pose.
;;; --friction-model: coulomb (the default, track-task's: friction 1 times the contact's load)
;;; or force-limit (ODE's own, walk-task's: at most 1 N per contact and direction, on which feet
;;; slide; docs/sim.md, "Friction").
;;;
;;; Without --bvh the clip is the mocap walk that evomotion ships, with (unless --limits names
;;; others) the limits that hold all of it: data/mocap/mocapbank-walk.bvh and
;;; mocapbank-walk-track.limits (share/evomotion/mocap once installed). The walking limits,
;;; mocapbank-walk.limits, clip the clip's kneel: the script lists where.
(use-modules (evomotion) (ice-9 format) (srfi srfi-1))

(define options
  (script-options "track.scm" "A figure learns to follow its BVH clip (track-task)."
                  '((bvh "FILE" string #f "the clip (default: the mocap walk evomotion ships)")
                    (limits "FILE" string #f "its limits sidecar (default with the shipped clip: mocapbank-walk-track.limits)")
                    (seconds "S" positive #f "follow the clip's first S seconds (default: all of it)")
                    (pop "N" count 100 "population size")
                    (generations "N" count 10 "generations")
                    (seed "N" natural 1 "the run's seed")
                    (threads "N" natural 0 "simulation threads (0: one per core)")
                    (start "WHERE" (clip rest) clip "start at the clip's first frame or in the rest pose")
                    (friction-model "MODEL" (force-limit coulomb) coulomb "how friction 1 bounds each contact"))
                  #:out "out/track"))

(define bvh (or (script-option options 'bvh) (evomotion-data-file "mocap/mocapbank-walk.bvh")))
(define limits (or (script-option options 'limits)
                   (and (not (script-option options 'bvh)) (evomotion-data-file "mocap/mocapbank-walk-track.limits"))))
(define out (script-out options))
(define start (script-option options 'start))
(define friction-model (script-option options 'friction-model))
(define task (track-task bvh #:limits limits #:seconds (script-option options 'seconds)
                         #:start start #:settings `((friction-model . ,friction-model))))

;; The open-loop player: every DOF's genome is its (ref AXIS JOINT) input.
(define (ref-input dof)
  (find (lambda (input) (and (pair? input) (eq? (car input) 'ref)
                             (eq? dof (string->symbol (format #f "~a-~a" (caddr input) (cadr input))))))
        (operator-set-inputs (task-operators task))))
(define player
  (make-controller (map (lambda (dof)
                          (cons dof (string->genome (input->string (ref-input dof)) (task-operators task))))
                        (task-dofs task))
                   #:creature (task-creature-name task)))

;; The player with room for feedback: (+ (ref AXIS JOINT) 0) on every DOF, so that crossover and
;; mutation can replace the 0 with a correction and keep the clip.
(define player+
  (make-controller (map (lambda (dof)
                          (cons dof (string->genome (format #f "(+ ~a 0)" (input->string (ref-input dof)))
                                                    (task-operators task))))
                        (task-dofs task))
                   #:creature (task-creature-name task)))

;; The player with hand-written balance feedback, for the joints whose names say hip, thigh or
;; upleg (x: the torso's pitch against the clip's; z: the centre of mass's sideways offset and the
;; roll against the clip's) and ankle or foot (x: the centre of mass's offset and velocity along
;; +Z). On the shared mocap clip it stands 4.5 s against the player's 0.9 (docs/experiments.md).
(define (named? dof . words)
  (let ((s (string-downcase (symbol->string dof))))
    (any (lambda (w) (string-contains s w)) words)))
(define (axis? dof a) (string-suffix? (string-append "-" a) (symbol->string dof)))
(define root-name  ; the root body, from the clip's (ref pitch ROOT) input
  (caddr (find (lambda (input) (and (pair? input) (eq? (car input) 'ref) (eq? (cadr input) 'pitch)))
               (operator-set-inputs (task-operators task)))))
(define (feedback-dof? dof)
  (or (and (named? dof "ankle" "foot") (axis? dof "x"))
      (and (named? dof "hip" "thigh" "upleg") (or (axis? dof "x") (axis? dof "z")))))
(define balance
  (make-controller
   (map (lambda (dof)
          (let ((ref (input->string (ref-input dof))))
            (cons dof
                  (string->genome
                   (cond ((and (named? dof "ankle" "foot") (axis? dof "x"))
                          (format #f "(+ ~a (+ (* 3 (com z)) (com-vel z)))" ref))
                         ((and (named? dof "hip" "thigh" "upleg") (axis? dof "x"))
                          (format #f "(+ ~a (- (pitch ~a) (ref pitch ~a)))" ref root-name root-name))
                         ((and (named? dof "hip" "thigh" "upleg") (axis? dof "z"))
                          (format #f "(+ ~a (+ (* 3 (com x)) (- (roll ~a) (ref roll ~a))))" ref root-name root-name))
                         (else ref))
                   (task-operators task)))))
        (task-dofs task))
   #:creature (task-creature-name task)))

;; Holding the initial pose: every genome 0. It does not follow the clip, but it stands.
(define hold
  (make-controller (map (lambda (dof) (cons dof (string->genome "0" (task-operators task)))) (task-dofs task))
                   #:creature (task-creature-name task)))

(let ((outside (creature-clip-outside-stops (task-creature task))))
  (if (null? outside)
      (format #t "the clip lies inside the joint stops~%")
      (format #t "the clip leaves the joint stops on ~a DOFs (the figure cannot follow it there; widen --limits):~%~{~a~%~}"
              (length outside)
              (map (lambda (row)
                     (apply (lambda (dof share mn mx lo hi)
                              (format #f "  ~a: ~,0f% of frames, the clip ~,1f..~,1f deg, the stops ~,1f..~,1f"
                                      dof (* 100 share) (* 57.29578 mn) (* 57.29578 mx) (* 57.29578 lo) (* 57.29578 hi)))
                            row))
                   outside))))

(define open-loop (simulate player task))
(format #t "open loop: ~,2f s of ~,2f, ended ~a, mean joint error ~,4f rad~%"
        (* 0.009 (run-steps open-loop)) (* 0.009 (run-max-steps open-loop)) (run-exit-reason open-loop)
        (run-pose-error open-loop))
(let ((still (simulate hold task)))
  (format #t "holding still: ~,2f s of ~,2f, ended ~a, mean joint error ~,4f rad~%"
          (* 0.009 (run-steps still)) (* 0.009 (run-max-steps still)) (run-exit-reason still)
          (run-pose-error still)))
(let ((fed (simulate balance task)))
  (format #t "with balance feedback on ~a DOFs (~{~a~^ ~}): ~,2f s of ~,2f, ended ~a, mean joint error ~,4f rad~%"
          (count feedback-dof? (task-dofs task)) (filter feedback-dof? (task-dofs task)) (* 0.009 (run-steps fed)) (* 0.009 (run-max-steps fed)) (run-exit-reason fed)
          (run-pose-error fed)))

(define result
  (script-evolve options task
                 #:pop (script-option options 'pop)
                 #:generations (script-option options 'generations)
                 #:seed (script-option options 'seed)
                 #:threads (script-option options 'threads)
                 #:seeds (list player player+ balance hold)))

(let ((run (result-best-run result)))
  (format #t "best fitness ~,4f: ~,2f s of ~,2f, ended ~a, mean joint error ~,4f rad, root ~,3f m from the clip's on average and ~,3f m at the end, travel ~,1f% of the clip's along its direction, final position ~a (clip ~a), replay hash ~a~%"
          (result-best-fitness result) (* 0.009 (run-steps run)) (* 0.009 (run-max-steps run))
          (run-exit-reason run) (run-pose-error run) (run-root-error run) (track-root-error run) (* 100 (track-progress run))
          (run-final-position run) (run-reference-final-position run) (run-trajectory-hash run)))
