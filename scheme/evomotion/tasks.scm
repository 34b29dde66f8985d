;;; (evomotion tasks): tasks, and running a controller on a task. A task is built over a
;;; creature ((evomotion creatures)) and a scene ((evomotion scenes)); the breeding options
;;; evolve takes are (evomotion breeding).
;;;
;;; A task is an immutable value: a simulator definition (world, creature, scene, episode
;;; length and constraints: a <task-def>) plus what evolution needs on the Scheme side: the
;;; operator set, the fitness function (lambda (run phase) ...), the style points
;;; ((NAME . (lambda (run) PENALTY)) ...) and the phase procedure (lambda (gen gens) ...).
;;; walk-task and balance-task are thesis 6.1 and 6.2; make-task builds others and task-with
;;; derives one task from another. An expression task (make-expression-task) has no physics:
;;; its fitness receives the controller itself, for symbolic regression (examples/quartic.scm).
;;;
;;; Tasks are registered by name (register-task!) so that resume can find a checkpointed
;;; run's fitness code again: see docs/scheme.md, "Checkpoints". The task record, its
;;; accessors, the settings table and the registry are (evomotion task-record), whose public
;;; names this module re-exports.
(define-module (evomotion tasks)
  #:use-module (evomotion primitives)
  #:use-module (evomotion errors)
  #:use-module (evomotion operators)
  #:use-module (evomotion controllers)
  #:use-module (evomotion runs)
  #:use-module (evomotion fitness)
  #:use-module (evomotion creatures)
  #:use-module (evomotion scenes)
  #:use-module (evomotion breeding)
  #:use-module (evomotion task-record)
  #:use-module (srfi srfi-1)
  #:use-module (srfi srfi-9)
  #:use-module (srfi srfi-9 gnu)
  #:export (make-task
            make-expression-task
            task-with
            stand-summary
            walk-task
            balance-task
            thesis-walk-task
            thesis-balance-task
            thesis-beam-width
            stand-task
            stand-fitness
            track-task
            track-fitness
            track-progress
            track-root-error
            track-style-points
            creature-clip-seconds
            creature-clip-grounded
            creature-clip-outside-stops
            simulate
            export-bvh
            random-controller)
  #:re-export (task?
               task-name
               task-kind
               task-def
               task-creature
               task-creature-name
               task-dofs
               task-operators
               task-fitness
               task-style-points
               task-phase
               task-evaluate
               task-summary
               task-settings
               task-setting-names
               task-setting-doc
               task-scene
               task-max-steps
               default-operator-names
               thesis-operator-names
               appendix-e-operator-names
               register-task!
               find-task
               registered-tasks))

(define*/checked-also (make-task #:key (name #f) (creature (sims-creature)) (scene 'ground) (max-steps 2500)
                    (constraints 'all) (constraints-fail #f) (gravity -9.81) (target #f) (trace '())
                    (friction 1.0) (friction-model 'coulomb) (motor-gain 20.0) (motor-fmax 50.0) (solver 'auto) (start-height #f)
                    (operators default-operator-names) (withheld '()) (fitness #f)
                    (style-points unset) (phase gritz-phase) (summary #f) (settings '()) #:allow-other-keys #:rest rest)
  setting-keywords
  "A simulation task: CREATURE in SCENE ('ground, 'beam or a make-scene description) for at
most MAX-STEPS steps with
the #:constraints (see docs/scheme.md: 'all, 'none or a list such as '(max-height (forward .
0.5))), #:gravity (Y acceleration, or #(X Y Z)), #:target #(X Y Z) or #f, #:trace channel
names to record; #:start-height #f (the figure starts resting on the floor) or the height in
metres of the root's centre above the floor at the start, from which the figure drops
(appendix C's frame 0: 2 for the Sims creature, 1 m above its resting height); #:friction the
friction of every contact (#f: infinite, appendix F's dInfinity): under the default
#:friction-model 'coulomb a coefficient, each contact's bound in each friction direction that
times its normal force (Coulomb's law, ODE's friction pyramid); under #:friction-model
'force-limit, ODE's own default, a bound of that many newtons whatever the load, on which the
five-box creature's contacts skate (docs/sim.md, \"Friction\"); #:motor-gain and #:motor-fmax
the creature's joint motors (docs/tuning.md gives the reasons for the defaults 1.0, 20 and 50; a BVH creature's joints carry their own
torque limits, docs/bvh.md); #:solver 'step (dWorldStep), '(quickstep ITERATIONS) or 'auto
(dWorldStep for the Sims creature and other figures of at most 8 joints, QuickStep with 60
iterations for larger ones; docs/sim.md, \"Solver choice\"); #:operators an operator set or a list of
primitive names (the creature's inputs are added); #:withheld the creature inputs evolution
never draws as terminals (generation and mutation; a genome read from text may still name
them), e.g. '(time) for the thesis's terminals, positions and angles only (4.0.4.1); #:fitness (lambda (run phase) ...),
default thesis-base-fitness; #:style-points ((NAME . (lambda (run) PENALTY)) ...), added to
the fitness times the phase: default-style-points when #:fitness is not given, none ('())
with a #:fitness of your own (pass #:style-points default-style-points to keep them);
#:phase (lambda (generation generations) ...), default gritz-phase. #:summary #f (the default:
the best's distance, in metres and body lengths, and its steps) or (lambda (run) TEXT), what
evolve's progress line shows of each generation's best run, for a task that does not score
distance (stand-task: stand-summary). #:settings is a raw
settings alist applied last (keys as task-settings). Every other task setting is a keyword
too (task-setting-names, e.g. #:beam-height 0.5 or #:episode-seconds 10), applied after
#:constraints. With a #:name the task is also registered; the built-in names (walk-task,
balance-task, thesis-walk-task, thesis-balance-task) are refused."
  (define extra (keyword-settings "make-task" make-task rest))
  (unless (or (not summary) (procedure? summary))
    (raise-usage-error "make-task" "#:summary must be #f or a procedure (lambda (run) TEXT), not ~s" summary))
  (when (and name (memq name builtin-task-names) (find-task name))
    (raise-usage-error "make-task" "~a is a built-in task and cannot be replaced; choose another #:name (or derive a task with (task-with ~a ...))"
                       name name))
  (let* ((style-points (cond ((not (eq? style-points unset)) style-points)
                             (fitness '())
                             (else default-style-points)))
         (fitness (or fitness thesis-base-fitness))
         (base (%task-def-with (if (eq? scene 'beam) (%beam-task-def) (%walk-task-def))
                               `((creature . ,creature) (scene . ,scene))))
         (def (%task-def-with base
                              (append `((max-steps . ,max-steps) (gravity . ,gravity) (target . ,target)
                                        (trace . ,(trace-names trace))
                                        (friction . ,friction) (friction-model . ,friction-model)
                                        (motor-gain . ,motor-gain)
                                        (motor-fmax . ,motor-fmax) (solver . ,solver)
                                        (start-height . ,start-height)
                                        (constraints-fail . ,constraints-fail))
                                      (constraint-settings constraints)
                                      extra
                                      settings)))
         (cr (%task-def-creature def))   ; settings may change its sensors (balance-sensors)
         (inputs (%creature-inputs cr))
         (task (%make-task name 'simulation def (%creature-name cr) (%creature-dofs cr)
                           (task-operator-set operators inputs "make-task" withheld)
                           fitness style-points phase #f summary)))
    (when name (register-task! task))
    task))

(define*/checked (make-expression-task #:key (name #f) (inputs '(x)) (dofs '(f))
                               (operators '(+ - * /)) (constants '(-5 5)) (constant-share 0.5)
                               fitness (style-points '()) (phase gritz-phase))
  "A task without physics: each individual is a controller with one genome per DOF in #:dofs
over the input names #:inputs, and #:fitness is (lambda (controller phase) ...): it receives
the controller itself (evaluate its genomes with genome-eval). #:operators are primitive
names, #:constants the constant range and #:constant-share the chance that a terminal is a
constant (0: inputs only). With a #:name the task is also registered."
  (unless (procedure? fitness)
    (raise-usage-error "make-expression-task" "#:fitness must be a procedure (lambda (controller phase) ...)"))
  ;; names its controllers' .gp files must hold (issue 35)
  (%check-expression-names dofs inputs)
  (let* ((ops (%operator-set-with-constant-share
               (operator-set operators #:constants constants #:inputs inputs) constant-share))
         (task (%make-task name 'expression #f 'expression dofs ops fitness style-points phase
                           (lambda (controller) controller) #f)))
    (when name (register-task! task))
    task))

(define unchanged (list 'unchanged))

(define*/checked-also (task-with task #:key (name unchanged) (creature unchanged) (scene unchanged)
                    (constraints unchanged) (operators unchanged) (withheld unchanged) (fitness unchanged) (style-points unchanged)
                    (phase unchanged) (summary unchanged) (settings '()) #:allow-other-keys #:rest rest)
  setting-keywords
  "A new task: TASK with the given fields changed (same keywords as make-task: every task
setting, task-setting-names, is one), e.g. (task-with walk-task #:max-steps 500). The name is kept unless #:name is given; a derived task
is not registered (register-task! it under a new name if a checkpointed run must find it)."
  (define (pick value old) (if (eq? value unchanged) old value))
  (define extra (keyword-settings "task-with" task-with rest))
  (unless (task? task) (raise-usage-error "task-with" "the first argument must be a task, not ~s" task))
  (unless (or (eq? summary unchanged) (not summary) (procedure? summary))
    (raise-usage-error "task-with" "#:summary must be #f or a procedure (lambda (run) TEXT), not ~s" summary))
  (if (eq? (task-kind task) 'expression)
      (%make-task (pick name (task-name task)) 'expression #f 'expression (task-dofs task)
                  (task-operators task) (pick fitness (task-fitness task))
                  (pick style-points (task-style-points task)) (pick phase (task-phase task))
                  (task-evaluate task) #f)
      (let* ((def (task-def task))
             (def (if (eq? creature unchanged) def (%task-def-with def `((creature . ,creature)))))
             (def (if (eq? scene unchanged) def (%task-def-with def `((scene . ,scene)))))
             (changes (append
                       (if (eq? constraints unchanged) '() (constraint-settings constraints))
                       extra
                       settings))
             (def (%task-def-with def changes))
             (cr (%task-def-creature def))
             (inputs (%creature-inputs cr)))
        (%make-task (pick name (task-name task)) 'simulation def (%creature-name cr) (%creature-dofs cr)
                    (task-operator-set (pick operators (task-operators task)) inputs "task-with"
                                       (if (eq? withheld unchanged)
                                           (filter (lambda (w) (member w inputs))
                                                   (operator-set-withheld (task-operators task)))
                                           withheld))
                    (pick fitness (task-fitness task)) (pick style-points (task-style-points task))
                    (pick phase (task-phase task)) #f (pick summary (task-summary task))))))

(define walk-task
  ;; Thesis 6.1 with evomotion's tuned defaults (docs/tuning.md): the Sims creature on the
  ;; ground plane, 2500 steps, every constraint of 5.2, Coulomb friction 1 (a contact holds
  ;; by its load; docs/sim.md, "Friction"), motors gain 20 and FMax 50, the thesis's operators plus sin and cos; appendix A's fitness with the height term
  ;; a penalty only (default-style-points), phased in by gritz-phase.
  (make-task #:name 'walk-task))

(define balance-task
  ;; Thesis 6.2 with the same defaults: the Sims creature on a 2 m wide beam 1 m above the
  ;; plane (docs/tuning.md, "The beam"); touching the plane ends the run. Positions are taken
  ;; relative to the beam top.
  (make-task #:name 'balance-task #:scene 'beam))

(define thesis-beam-width
  ;; The thesis's "thin beam ... reducing the contact area beneath the character" (6.2) gives
  ;; no width; 0.6 m is ours: half the Sims body's 1.2 m, so the body overhangs on both sides.
  0.6)

(define thesis-walk-task
  ;; Thesis 6.1 as the thesis set it up: appendix F's physics (infinite friction), the six
  ;; operators of 4.0.4.1 over its terminals (positions and angles; the time input withheld),
  ;; appendix C's drop start (the root at y = 2), appendix A's style points taken literally.
  ;; The motors (gain 10, FMax 20) are evomotion's choice: the thesis gives none.
  (make-task #:name 'thesis-walk-task #:friction #f #:motor-gain 10.0 #:motor-fmax 20.0
             #:operators thesis-operator-names #:withheld '(time) #:start-height 2.0
             #:style-points thesis-style-points))

(define thesis-balance-task
  ;; Thesis 6.2 as the thesis set it up (see thesis-walk-task), on a thin beam
  ;; (thesis-beam-width, ours) 1 m above the plane.
  (make-task #:name 'thesis-balance-task #:scene 'beam #:friction #f #:motor-gain 10.0
             #:motor-fmax 20.0 #:operators thesis-operator-names #:withheld '(time) #:start-height 2.0
             #:style-points thesis-style-points #:settings `((beam-width . ,thesis-beam-width))))

(define (stand-fitness run phase)
  "stand-task's fitness: 4 times the fraction of the episode the figure stayed up (steps over
max-steps: a fall or any other early exit ends the run), plus its worst uprightness, the
minimum over the run of the root's up axis dotted with world Y, when positive (so at most 5);
0 for a failed run. PHASE is not used."
  (if (run-failed? run)
      0
      (+ (* 4.0 (/ (exact->inexact (run-steps run)) (run-max-steps run)))
         (max 0.0 (run-min-up run)))))

(define (stand-summary run)
  "stand-task's progress text for RUN: how long the figure stayed up and its worst
uprightness, what stand-fitness scores (\"up 2500/2500 steps, min up 0.97\"), or the exit of a
failed run."
  (if (run-failed? run)
      (format #f "failed: ~a after ~a steps" (run-exit-reason run) (run-steps run))
      (format #f "up ~a/~a steps, min up ~,2f" (run-steps run) (run-max-steps run) (run-min-up run))))

(define stand-task
  ;; Stay upright for 22.5 s (2500 steps) under pushes: every 2 s a 40 N horizontal push in a
  ;; direction drawn from push-seed hits the root for 0.2 s (settings pushes and push-seed);
  ;; the balance sensors are on; inactivity and forward are off (standing still is the goal,
  ;; and a push may turn the figure), fallen (root below 0.4 of the standing height) and
  ;; horizontal end a fall. Friction is Coulomb, coefficient 1, as every task's (a foot
  ;; holds by its load, docs/sim.md, "Friction"; on the 1 N force limit a humanoid slides). For a BVH figure: (task-with stand-task #:creature HUMANOID);
  ;; add #:settings '((fallen 0.4 contact)) to count a knee or hand on the ground as a fall.
  (make-task #:name 'stand-task #:constraints '(max-height horizontal fallen) #:fitness stand-fitness
             #:style-points '() #:summary stand-summary
             #:settings '((balance-sensors . #t) (pushes 40.0 2.0 0.2) (push-seed . 1))))

(define (creature-clip-seconds creature)
  "The length in seconds of CREATURE's reference clip (a track-task's creature), or #f."
  (%creature-clip-seconds creature))

(define (creature-clip-grounded creature)
  "The bodies other than feet (symbols) that CREATURE's reference clip puts on the floor, such
as a kneel's shin; the fallen constraint's contact clause lets them touch down. '() without a
clip or without feet."
  (%creature-clip-grounded creature))

(define (creature-clip-outside-stops creature)
  "The DOFs whose angle in CREATURE's reference clip leaves the joint's stops in some frame, as
a list of (DOF SHARE MIN MAX LO HI): the share of the clip's frames outside the stops, the
clip's smallest and largest angle and the stops, in radians. A DOF listed cannot follow the
clip there (its targets are clamped inside the stops); widen the limits file to follow it.
'() when the whole clip lies inside the stops, or without a clip."
  (%creature-clip-outside-stops creature))

(define (clip-displacement run)
  "The clip's root displacement over RUN's time, horizontal: (DX . DZ) in metres."
  (let ((start (run-start-position run))
        (ref (run-reference-final-position run)))
    (cons (- (vector-ref ref 0) (vector-ref start 0)) (- (vector-ref ref 2) (vector-ref start 2)))))

(define (track-progress run)
  "The root's travel over RUN along the clip's travel direction, as a fraction of the clip's
travel over the same time (horizontal X and Z); 1 when the clip does not travel."
  (let* ((start (run-start-position run))
         (final (run-final-position run))
         (clip (clip-displacement run))
         (cx (car clip))
         (cz (cdr clip))
         (len2 (+ (* cx cx) (* cz cz))))
    (if (< len2 1e-12)
        1.0
        (/ (+ (* cx (- (vector-ref final 0) (vector-ref start 0)))
              (* cz (- (vector-ref final 2) (vector-ref start 2))))
           len2))))

(define (track-root-error run)
  "The horizontal distance in metres (X and Z) between where RUN's root ended and where the
clip's root ended over the same time, both relative to the start."
  (let ((final (run-final-position run))
        (ref (run-reference-final-position run)))
    (sqrt (+ (expt (- (vector-ref final 0) (vector-ref ref 0)) 2)
             (expt (- (vector-ref final 2) (vector-ref ref 2)) 2)))))

(define (track-fitness run phase)
  "track-task's fitness, in [0, 4]: the fraction of the episode survived (not falling) times
the sum of a pose term, 2 exp(-E / 0.5) for a mean joint error E (run-pose-error, radians),
and a root term, 2 (1 - D / S) clamped to [0, 2], for D the root's mean distance from the
clip's root along the way, height included (run-root-error), and S the clip's travel over the
same time or half the figure's standing height, whichever is larger (docs/scheme.md,
\"Tasks\"). 0 for a failed run. PHASE is not used."
  (if (run-failed? run)
      0
      (let* ((survived (/ (exact->inexact (run-steps run)) (run-max-steps run)))
             (clip (clip-displacement run))
             (travel (sqrt (+ (* (car clip) (car clip)) (* (cdr clip) (cdr clip)))))
             (scale (max travel (* 0.5 (run-body-height run))))
             (pose (* 2.0 (exp (- (/ (run-pose-error run) 0.5)))))
             (root (* 2.0 (max 0.0 (- 1.0 (/ (run-root-error run) scale))))))
        (* survived (+ pose root)))))

(define track-style-points
  ;; track-task's style points: default-terms' failed, direction and early-exit penalties.
  (map (lambda (name) (cons name (lambda (run) (assq-ref (default-terms run) name))))
       '(failed direction early-exit)))

(define*/checked (track-task clip #:key (creature #f) (limits #f) (seconds #f) (balance #t) (start 'clip) (off-clip 0.15)
                     (residual #f) (starts 1) (ref-vel #f)
                     (operators default-operator-names) (fitness track-fitness)
                     (style-points track-style-points) (phase gritz-phase) (settings '()))
  "A task to follow CLIP (a file) with a simulated figure. CLIP is a BVH file or a DeepMimic
motion file (JSON, such as (evomotion-data-file \"deepmimic/humanoid3d_walk.txt\");
docs/deepmimic.md, \"Motion files\"). For BVH, #:creature (default (bvh->creature CLIP
#:limits LIMITS)) must have the clip's skeleton (else a usage error names the joints that
differ); for a DeepMimic motion, #:creature (default (deepmimic-humanoid)) must be the figure
of the character file it was made for, whose frames must have that figure's width. The creature gets the clip as its reference: the inputs \"phase\" and
(ref AXIS JOINT) for every DOF give the clip's angles at the current time (a genome
(ref z leftknee) plays the clip open loop), plus the balance sensors unless #:balance is #f;
#:ref-vel #t (setting ref-velocities) adds (ref-vel AXIS JOINT) for every DOF, the clip's joint
velocity at the current time in rad/s (the creature keeps its name).
The figure starts in the clip's first frame as its joints can take it (#:start 'clip, the
default; docs/sim.md, \"Reference clips\") or in its initial pose (#:start 'rest).
The episode lasts #:seconds (default the clip's length, at most 22.5 s); constraints
max-height, horizontal (the root's up axis below 0.3 or half the clip's lowest, whichever is
lower), off-clip (the root farther from the clip's root than #:off-clip, default 0.15, times the
standing height; #f: off) and fallen (the root below 0.4 of the standing height or 0.8 of the clip's lowest root
height, whichever is lower; with the contact clause for a figure with feet, which lets the
bodies the clip itself puts on the floor touch down: creature-clip-grounded); fitness
track-fitness, style points track-style-points. #:residual #t sets the control mode residual
(setting control; docs/sim.md, \"Control modes\"): each DOF's target is the clip's angle plus
its genome's output, the reference outside the genome where no crossover or mutation can delete
it, so an all-zero controller plays the clip (seed evolve with one: #:seeds). #:starts K (an
exact integer in [1, 1000], default 1; setting starts) scores each controller from K starts
evenly spaced over the clip, at clip-start plus k/K of its length (k = 0 .. K-1; with
clip-velocities as set, e.g. #:settings '((clip-velocities . #t)) for DeepMimic's reference
state initialisation), its fitness the mean of the K starts' fitness. #:operators,
#:fitness, #:style-points, #:phase and #:settings are make-task's (defaults
default-operator-names, track-fitness, track-style-points, gritz-phase and '(); settings:
task-setting-names). Friction is Coulomb, coefficient 1, as in
every task (setting friction-model; #:settings '((friction-model . force-limit)) for ODE's
force limit)."
  (unless (string? clip) (raise-usage-error "track-task" "CLIP must be a BVH or DeepMimic motion file name, not ~s" clip))
  (unless (boolean? ref-vel)
    (raise-usage-error "track-task" "#:ref-vel must be #t or #f, not ~s" ref-vel))
  (unless (boolean? residual)
    (raise-usage-error "track-task" "#:residual must be #t or #f, not ~s" residual))
  (unless (and (exact-integer? starts) (>= starts 1) (<= starts 1000))
    (raise-usage-error "track-task" "#:starts must be an exact integer in [1, 1000], not ~s" starts))
  (unless (memq start '(clip rest))
    (raise-usage-error "track-task" "#:start must be clip or rest, not ~s" start))
  (unless (or (not off-clip) (and (real? off-clip) (> off-clip 0) (<= off-clip 10)))
    (raise-usage-error "track-task" "#:off-clip must be #f or a fraction of the standing height in (0, 10], not ~s"
                       off-clip))
  (let* ((figure (or creature
                     (if (eq? (%clip-format clip) 'deepmimic)
                         (deepmimic-humanoid)
                         (bvh->creature clip #:limits limits))))
         (_ (unless (creature? figure) (raise-usage-error "track-task" "#:creature must be a creature, not ~s" figure)))
         (tracked (%creature-with-clip figure clip (eq? start 'clip)))
         (length-s (%creature-clip-seconds tracked))
         (secs (or seconds (min length-s 22.5)))
         (_ (unless (and (real? secs) (> secs 0))
              (raise-usage-error "track-task" "#:seconds must be a positive number, not ~s" secs)))
         (steps (max 1 (inexact->exact (round (/ secs 0.009)))))
         ;; A clip may crouch: the root counts as fallen below 0.4 of the standing height or
         ;; 0.8 of the clip's own lowest root height, whichever is lower.
         (fraction (min 0.4 (* 0.8 (/ (%creature-clip-lowest-root tracked) (creature-height tracked)))))
         (fallen (if (null? (%creature-feet tracked)) `(fallen . ,fraction) `(fallen ,fraction contact)))
         ;; A clip may bend over: the root counts as tipped over (horizontal) below 0.3 or half
         ;; the clip's own lowest up axis, whichever is lower.
         (horizontal `(horizontal . ,(min 0.3 (* 0.5 (%creature-clip-lowest-up tracked))))))
    (make-task #:creature tracked #:max-steps steps
               #:constraints `(max-height ,horizontal ,fallen
                               ,@(if off-clip `((off-clip . ,(* off-clip (creature-height tracked)))) '()))
               #:operators operators #:fitness fitness #:style-points style-points #:phase phase
               #:settings (append `((balance-sensors . ,(and balance #t)))
                                  (if residual '((control . residual)) '())
                                  (if (= starts 1) '() `((starts . ,starts)))
                                  (if ref-vel '((ref-velocities . #t)) '())
                                  settings))))

;; Docstrings for the values above, for ,describe and object-documentation.
(for-each
 (lambda (entry) (set-object-property! (car entry) 'documentation (cdr entry)))
 `((,walk-task . "walk-task: thesis 6.1 with evomotion's tuned defaults (docs/tuning.md): the Sims
creature on the ground plane for 2500 steps (0.009 s each), every constraint of thesis 5.2,
Coulomb friction 1 (friction-model coulomb: each contact's friction bounded by its load;
docs/sim.md, \"Friction\"), motors gain 20 and FMax 50, the thesis's operators plus sin and cos. Fitness:
thesis-base-fitness (final +Z distance mapped from [0, 20] m to [0, 4]) plus the phase
(gritz-phase) times default-style-points. Derive variants with task-with, e.g.
(task-with walk-task #:max-steps 1000).")
   (,balance-task . "balance-task: thesis 6.2 with the same defaults as walk-task: the Sims creature on a
2 m wide beam 1 m above the plane; touching the plane ends the run.")
   (,thesis-walk-task . "thesis-walk-task: thesis 6.1 as the thesis set it up: infinite friction and the
rest of appendix F, the six operators of 4.0.4.1 (+ - * / abs iflz: thesis-operator-names) over
its terminals (positions and angles; the time input is withheld), the drop start of appendix C (root at y = 2), every constraint of
5.2 and appendix A's style points (thesis-style-points). The motors, gain 10 and FMax 20, are
evomotion's: the thesis gives none. Evolve it with thesis-breeding:
(evolve thesis-walk-task #:breeding thesis-breeding).")
   (,thesis-balance-task . "thesis-balance-task: thesis 6.2 as the thesis set it up (see thesis-walk-task),
on a thin beam 0.6 m wide (thesis-beam-width; the width is evomotion's, the thesis gives none)
1 m above the plane.")
   (,thesis-beam-width . "thesis-beam-width: the width of thesis-balance-task's beam, 0.6 m (half the body's
width; evomotion's choice, thesis 6.2 says only \"thin\").")
   (,stand-task . "stand-task: stay upright for 22.5 s (2500 steps) while a 40 N push hits the root for 0.2 s
every 2 s, in a direction drawn from push-seed (settings pushes (NEWTONS INTERVAL DURATION)
and push-seed). Balance sensors on; constraints max-height, horizontal and fallen; Coulomb
friction 1 (friction-model coulomb: a foot holds by its load; docs/sim.md, \"Friction\").
Fitness: stand-fitness. Use (task-with stand-task #:creature HUMANOID) for a BVH figure.")
   (,default-operator-names . "default-operator-names: the primitives of make-task's default operator set,
appendix E's plus sin and cos.")
   (,thesis-operator-names . "thesis-operator-names: the six nodes the thesis ran (4.0.4.1 and appendix D's
configuration): + - * / abs iflz.")
   (,appendix-e-operator-names . "appendix-e-operator-names: appendix E's complete set of functions coded, the
six of 4.0.4.1 with > and <, which the thesis coded but did not run.")))

;;; Running

(define (check-simulation-task task subr)
  "Raise a usage error unless TASK is a simulation task."
  (unless (and (task? task) (task-def task))
    (raise-usage-error subr "needs a simulation task, not ~s" task)))

(define (simulate controller task)
  "Run CONTROLLER on TASK once and return the run record. Deterministic: the same controller
and task give a bitwise-identical record."
  (check-simulation-task task "simulate")
  (%simulate controller (task-def task)))

(define*/checked (export-bvh controller task file #:key (fps unset) (stride unset))
  "Replay CONTROLLER on TASK and write the motion to FILE as BVH at #:fps frames per second
(default 30, a rate Blender and Houdini scenes use: frame k is the simulation step nearest to
time k/fps; steps are 0.009 s), or, with #:stride N instead, every N-th simulation step
(Frame Time N x 0.009 s; #:stride 1 writes every step). Returns the run record. See
docs/bvh.md for importing into Blender and Houdini. CONTROLLER 'clip writes TASK's reference
clip instead (a track-task's: the clip played as it is, no simulation, for the task's steps;
docs/deepmimic.md, \"Exports\"), in the same skeleton as a tracker's export."
  (check-simulation-task task "export-bvh")
  (when (and (not (eq? fps unset)) (not (eq? stride unset)))
    (raise-usage-error "export-bvh" "give #:fps or #:stride, not both (#:fps ~s, #:stride ~s)" fps stride))
  (unless (or (eq? fps unset) (and (real? fps) (> fps 0) (<= fps 10000)))
    (raise-usage-error "export-bvh" "#:fps must be a frame rate in (0, 10000], not ~s" fps))
  (unless (or (eq? stride unset) (and (exact-integer? stride) (>= stride 1)))
    (raise-usage-error "export-bvh" "#:stride must be a positive integer, not ~s" stride))
  (let ((export (if (eq? controller 'clip)
                    (lambda (def file stride fps) (%export-clip-bvh def file stride fps))
                    (lambda (def file stride fps) (%export-bvh controller def file stride fps)))))
    (if (eq? stride unset)
        (export (task-def task) file 1 (if (eq? fps unset) 30 fps))
        (export (task-def task) file stride 0))))

(define*/checked (random-controller task #:key (seed 0) (index 0) (limit (breed-option-default 'limit))
                            (max-size (breed-option-default 'max-size))
                            (init-min (breed-option-default 'init-min)) (init-max (breed-option-default 'init-max)))
  "A random controller for TASK's creature and operator set: individual #:index of generation 0
of a run with #:seed (ramped half-and-half over depths #:init-min..#:init-max, within
#:max-size nodes per genome, or depth with #:limit 'depth)."
  (unless (task? task) (raise-usage-error "random-controller" "the first argument must be a task, not ~s" task))
  (vector-ref (%random-controllers seed index 1 (task-dofs task) (task-operators task)
                                   (task-creature-name task)
                                   (evolution-options #:limit limit #:max-size max-size
                                                      #:init-min init-min #:init-max init-max))
              0))
