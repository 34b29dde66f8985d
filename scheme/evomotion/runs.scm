;;; (evomotion runs): run records, what one simulated episode produced.
;;;
;;; A run record is an immutable value made by `simulate' (or by `make-run-record', for tests
;;; and experiments). Positions are the root body's, in world coordinates (metres, Y up, the
;;; figure facing +Z), as vectors #(X Y Z). Besides the simulator's record a run carries three
;;; facts of the task it ran on, which the thesis's fitness reads: run-max-steps,
;;; run-body-height and run-scene-offset.
(define-module (evomotion runs)
  #:use-module (evomotion primitives)
  #:use-module (evomotion errors)
  #:use-module ((oop goops) #:select (define-method))
  #:export (run-record?
            run-steps
            run-exit-reason
            run-failed?
            run-start-position
            run-final-position
            run-max-position
            run-min-position
            run-mean-position
            run-heading-change
            run-min-forward
            run-min-up
            run-landing-step
            run-max-heading
            run-touchdowns
            run-max-y-after-landing
            run-score-by
            run-energy
            run-ground-contacts
            run-final-target-distance
            run-min-target-distance
            run-trajectory-hash
            run-pose-error
            run-root-error
            run-reference-final-position
            run-trace
            run-trace-names
            run-starts
            run-max-steps
            run-body-height
            run-step
            run-scene-offset
            run=?
            make-run-record
            exit-reasons)
  #:re-export (<run-record>))

(define (check-run subr run)
  "Raise wrong-type-arg for argument 1 of SUBR unless RUN is a run record."
  (unless (%run? run)
    (throw 'wrong-type-arg subr "Wrong type argument in position ~A (expecting ~A): ~S" (list 1 "run-record" run)
           (list run))))

(define (run-record? obj)
  "True if OBJ is a run record."
  (%run? obj))

(define (run-steps run)
  "The number of simulation steps RUN took."
  (begin (check-run "run-steps" run) (%run-steps run)))

(define (run-exit-reason run)
  "Why RUN ended, a symbol: completed, max-height, inactive, backwards, horizontal,
ground-contact, fallen, off-clip (constraint exits), bad-output, non-finite, out-of-bounds, too-fast (the
health guard, which fails the run), crossed (a beam run whose root passed the beam's far
end: the task is done), out-of-time (the task's episode-seconds budget ran out; failed, and
dependent on the machine) or interrupted (Ctrl-C stopped the episode; failed)."
  (begin (check-run "run-exit-reason" run) (%run-exit-reason run)))

(define (run-failed? run)
  "True if RUN failed: the health guard fired (or a constraint, when the task's
constraints-fail setting is on)."
  (begin (check-run "run-failed?" run) (%run-failed? run)))

(define (run-start-position run)
  "The root's position at step 0, #(X Y Z)."
  (begin (check-run "run-start-position" run) (%run-start-position run)))

(define (run-final-position run)
  "The root's position at the end of RUN, #(X Y Z)."
  (begin (check-run "run-final-position" run) (%run-final-position run)))

(define (run-max-position run)
  "The per-axis maximum of the root's position over RUN (step 0 included), #(X Y Z)."
  (begin (check-run "run-max-position" run) (%run-max-position run)))

(define (run-min-position run)
  "The per-axis minimum of the root's position over RUN (step 0 included), #(X Y Z)."
  (begin (check-run "run-min-position" run) (%run-min-position run)))

(define (run-min-forward run)
  "The minimum over RUN of the root's Z axis dotted with the world's Z axis (1: always facing
forward, -1: facing backwards at some point). Appendix A's getMinDirection().m_z."
  (begin (check-run "run-min-forward" run) (%run-min-forward run)))

(define (run-min-up run)
  "The minimum over RUN of the root's Y axis dotted with the world's Y axis (1: upright)."
  (begin (check-run "run-min-up" run) (%run-min-up run)))

(define (run-energy run)
  "The work of the motors over RUN: the sum over steps and DOFs of |torque * joint rate| * dt,
in joules."
  (begin (check-run "run-energy" run) (%run-energy run)))

(define (run-pose-error run)
  "On a task whose creature has a reference clip (track-task): the mean over steps and DOFs
of |joint angle - the clip's angle at that time|, in radians; 0 without a clip."
  (begin (check-run "run-pose-error" run) (%run-pose-error run)))

(define (run-root-error run)
  "On a task whose creature has a reference clip (track-task): the mean over the same steps as
run-pose-error of the distance in metres between the root body's centre and the clip's root at
that time (height included); 0 without a clip."
  (begin (check-run "run-root-error" run) (%run-root-error run)))

(define (run-reference-final-position run)
  "On a task whose creature has a reference clip: the clip's root position at the run's end
time (where the clip's root would be), a vector #(X Y Z); #(0 0 0) without a clip."
  (begin (check-run "run-reference-final-position" run) (%run-reference-final-position run)))

(define (run-ground-contacts run)
  "Per body of the creature, in order: the number of steps in which it touched the ground
plane."
  (begin (check-run "run-ground-contacts" run) (%run-ground-contacts run)))

(define (run-final-target-distance run)
  "The root's distance to the scene's target at the end (0 when the scene has no target)."
  (begin (check-run "run-final-target-distance" run) (%run-final-target-distance run)))

(define (run-min-target-distance run)
  "The minimum distance of the root to the scene's target (0 when there is no target)."
  (begin (check-run "run-min-target-distance" run) (%run-min-target-distance run)))

(define (run-trajectory-hash run)
  "A hash of every body's position and orientation at every step: equal hashes mean
bit-identical runs (on the same machine kind)."
  (begin (check-run "run-trajectory-hash" run) (%run-trajectory-hash run)))

(define (run-trace run channel)
  "The values of CHANNEL at each step, as a vector, if the task recorded it (its #:trace
setting), else #f. CHANNEL is a name such as \"(pos y root)\", '(pos y root), 'time,
\"(output left-elbow)\" or \"(up root)\"."
  (check-run "run-trace" run)
  (%run-trace run (if (pair? channel)
                      (call-with-output-string (lambda (port) (display channel port)))
                      channel)))

(define (run-trace-names run)
  "The channel names RUN recorded, as strings."
  (begin (check-run "run-trace-names" run) (%run-trace-names run)))

(define (run-starts run)
  "The run record of each start of RUN, in order, for a task with the setting starts K > 1
(K records, the first RUN's own copy: RUN's other accessors read that first start); the empty
list for a run of one start. Scoring averages over them (score, docs/scheme.md)."
  (begin (check-run "run-starts" run) (%run-starts run)))

(define (run-max-steps run)
  "The max-steps setting of the task RUN ran on (appendix A's MaxSimSteps)."
  (begin (check-run "run-max-steps" run) (%run-max-steps run)))

(define (run-body-height run)
  "The standing height of the creature RUN simulated (creature-height: appendix A's
characterHeight, the root box's height, for the Sims creature)."
  (begin (check-run "run-body-height" run) (%run-body-height run)))

(define (run-mean-position run)
  "The mean of RUN's root position over step 0 and every step after, #(X Y Z)."
  (begin (check-run "run-mean-position" run) (%run-mean-position run)))

(define (run-heading-change run)
  "How far RUN's root turned about world +Y, in radians, unwrapped (two full turns are 4 pi),
positive from +Z towards +X: the sum of each step's change of the heading of the root's Z
axis, skipping the steps where that axis is within 0.1 of vertical."
  (begin (check-run "run-heading-change" run) (%run-heading-change run)))

(define (run-step run)
  "The step, in seconds, of the task RUN ran on (the world's step: 0.009 s in the thesis's
tasks); (* (run-steps RUN) (run-step RUN)) is the simulated time."
  (begin (check-run "run-step" run) (%run-step run)))

(define (run-scene-offset run)
  "The offset the scene added to the creature's start, #(X Y Z): #(0 1 0) on the default
beam, #(0 0 0) on the ground."
  (begin (check-run "run-scene-offset" run) (%run-scene-offset run)))

(define (run-landing-step run)
  "The first step after which some body of the figure touched the ground plane or a scene box
(its landing: the end of a drop start's fall; the beam's top), or #f if nothing was touched."
  (begin (check-run "run-landing-step" run) (%run-landing-step run)))

(define (run-max-heading run)
  "The largest |heading| of RUN's root over the run, in radians: how far its forward axis ever
turned from +Z about the vertical (atan2(forward.x, forward.z), over the steps that have one)."
  (begin (check-run "run-max-heading" run) (%run-max-heading run)))

(define (run-touchdowns run)
  "How many times RUN's stance flipped on a touchdown of the swing foot (the gait sensors' latch,
docs/sim.md, \"Gait sensors\"; flips at the timeout do not count); 0 for a figure without them."
  (begin (check-run "run-touchdowns" run) (%run-touchdowns run)))

(define (run-max-y-after-landing run)
  "The root's highest Y (world) from its landing step to the end, or #f if it never landed:
how high the figure rose once it had landed (a vault, thesis 6.2), which the drop start's
height does not enter, unlike run-max-position's Y."
  (begin (check-run "run-max-y-after-landing" run) (%run-max-y-after-landing run)))

(define (run-score-by run)
  "What the task of RUN scores with thesis-base-fitness: final-z (appendix A) or target (the
root's final distance to the task's target; the task setting score-by)."
  (begin (check-run "run-score-by" run) (%run-score-by run)))

(define (run=? a b)
  "True if run records A and B are bitwise equal in every field."
  (%run=? a b))

(define exit-reasons
  ;; Every exit reason, in the simulator's order.
  '(completed max-height inactive backwards horizontal ground-contact
              bad-output non-finite out-of-bounds too-fast crossed out-of-time interrupted fallen
              off-clip))

(define*/checked (make-run-record #:key steps exit-reason (failed #f) start-position final-position
                          max-position min-position min-forward min-up energy ground-contacts
                          final-target-distance min-target-distance max-steps body-height
                          scene-offset mean-position heading-change step landing-step max-y-after-landing
                          score-by max-heading touchdowns)
  "A run record made by hand, for testing fitness functions and descriptors: every field not
given keeps the simulator's default (0 steps, completed, not failed, positions #(0 0 0),
min-forward and min-up 1, energy 0, heading-change 0, no landing, score-by final-z), with
#:max-steps 2500, #:body-height 2 and #:step 0.009 (the walk task's) unless given.
Positions are #(X Y Z) vectors or (X Y Z) lists."
  (%make-run-record
   (filter cdr
           `((steps . ,steps) (exit-reason . ,exit-reason) (failed . ,failed)
             (start-position . ,start-position) (final-position . ,final-position)
             (max-position . ,max-position) (min-position . ,min-position)
             (min-forward . ,min-forward) (min-up . ,min-up) (energy . ,energy)
             (ground-contacts . ,ground-contacts)
             (final-target-distance . ,final-target-distance)
             (min-target-distance . ,min-target-distance)
             (max-steps . ,max-steps) (body-height . ,body-height)
             (scene-offset . ,scene-offset) (mean-position . ,mean-position)
             (heading-change . ,heading-change) (step . ,step) (landing-step . ,landing-step)
             (max-y-after-landing . ,max-y-after-landing) (score-by . ,score-by)
             (max-heading . ,max-heading) (touchdowns . ,touchdowns)))))

(define-method (write (run <run-record>) port)
  "Write RUN as #<run-record STEPS EXIT-REASON FINAL-POSITION>."
  (format port "#<run-record ~a steps ~a~a ~a>" (%run-steps run) (%run-exit-reason run)
          (if (%run-failed? run) " failed" "") (%run-final-position run)))
