;;; (evomotion creatures): the figures a task simulates. A creature is the simulator's
;;; definition (a <creature>: bodies, joints, DOFs, feet), either Karl Sims' five-box creature
;;; or one built from a BVH file (docs/bvh.md); it is registered by name, so .gp files naming it
;;; can be read. Tasks (evomotion tasks) take one as #:creature.
(define-module (evomotion creatures)
  #:use-module (evomotion primitives)
  #:use-module (evomotion errors)
  #:use-module ((oop goops) #:select (define-method))
  #:use-module ((evomotion config) #:select (%evomotion-data-dir))
  #:export (sims-creature
            bvh->creature
            deepmimic->creature
            deepmimic-humanoid
            write-creature
            read-creature
            creature->string
            string->creature
            evomotion-data-file
            creature?
            creature-name
            creature-dofs
            creature-bodies
            creature-mass
            creature-height
            creature-length
            creature-feet
            creature-stance-problem)
  #:re-export (<creature>))

(define (sims-creature)
  "Karl Sims' five-box creature (thesis 4.0.6.1): a body and two two-segment arms, six DOFs."
  (%sims-creature))

(define*/checked (bvh->creature file #:key (limits #f) (name #f) (strength 1.0) (ball-joints #f)
                                (mass 'volume) (body-mass 0) (torque 'load) (fold '()) (gait-sensors #f))
  "A creature built from the hierarchy of the BVH FILE: one box per BVH joint (flat boxes on
the ground for the feet), one hinge or universal joint per non-root joint, each joint's torque
limit #:strength times the largest gravity torque it carries (docs/bvh.md). #:limits names a
joint-limits sidecar file (ranges, (strength JOINT N) and (feet JOINT...) entries); #:name the
creature (default: the file's stem). #:ball-joints #t makes a joint with three free rotation
channels a ball joint with three DOFs. #:mass 'de-leva shares #:body-mass kg (0: the volume
rule's total) by de Leva's segment fractions instead of by box volume; #:torque 'per-kg gives
each joint #:strength times its segment class's DeepMimic torque per kg of the figure's mass
(docs/bvh.md, \"Mass and strength rules\"). #:fold is a list of glob patterns on the BVH's
joint names (* ? [a-z], case-sensitive; e.g. '(\"*Hand?*\" \"*_End\")): each joint matched is
folded into its parent, its box and mass rigidly part of the parent's body at the rest pose and
its channels no DOFs (docs/bvh.md, \"Folding joints\"); a pattern matching no joint, or the
ROOT, is an error. #:gait-sensors #t (a figure with two feet) offers the gait sensors
(docs/sim.md, \"Gait sensors\"). The creature is registered by name, so .gp files naming it can
be read."
  (%bvh->creature file limits name strength ball-joints mass body-mass torque fold gait-sensors))

(define*/checked (deepmimic->creature file #:key (gains #f) (name #f) (gait-sensors #f))
  "A creature built from the DeepMimic character FILE (JSON; docs/deepmimic.md): one sphere,
capsule or box body per joint with the file's masses, ball joints for its spherical joints (3
DOFs: NAME-x, NAME-y, NAME-z), hinges for its revolute ones, fixed joints for its fixed ones, the
file's limits and torque limits, the PD motor model with the gains of the DeepMimic controller
file #:gains (its PDControllers; default none: every joint 300/30), turned to face +Z. With
#:gait-sensors #t (a figure with two feet) it offers the gait sensors (docs/sim.md, \"Gait
sensors\"). #:name names it (default: the file's stem). The creature is registered by name, so
.gp files naming it can be read."
  (unless (boolean? gait-sensors)
    (raise-usage-error "deepmimic->creature" "#:gait-sensors must be #t or #f, not ~s" gait-sensors))
  (%deepmimic->creature file gains name gait-sensors))

(define (write-creature creature file)
  "Write CREATURE to FILE in the creature form (docs/sim.md, \"The creature form\"): (creature
NAME (body ...) ... (joint ...) ... (dof ...) ... ROW ...), a row per field of the definition,
numbers printed so they read back bit for bit; atomically (a temporary file, then a rename).
read-creature reads it back as the same creature: the same run, bit for bit."
  (%write-creature creature file))

(define (read-creature file)
  "The creature of FILE, in the creature form write-creature writes (or written by hand: a row
left out takes the definition's default), validated, and registered by name, so .gp files
naming it can be read. Errors: evomotion-parse-error naming the file, line and column of what is
wrong and what was expected there."
  (%read-creature file))

(define (creature->string creature)
  "The creature form of CREATURE, as write-creature writes it, as a string."
  (%creature->string creature))

(define (string->creature text)
  "The creature of the creature form TEXT (as read-creature, with no file name), registered by
name."
  (%string->creature text))

(define (evomotion-data-file name)
  "The path of NAME (e.g. \"deepmimic/humanoid3d.txt\") in the data evomotion ships: the source
tree's data/ for a build tree, share/evomotion once installed; an error naming the path if it is
not there."
  (unless (string? name) (raise-usage-error "evomotion-data-file" "NAME must be a string, not ~s" name))
  (let ((path (string-append %evomotion-data-dir "/" name)))
    (unless (file-exists? path)
      (raise-usage-error "evomotion-data-file" "~a is not among evomotion's data (~a)" name %evomotion-data-dir))
    path))

(define (deepmimic-humanoid)
  "DeepMimic's humanoid (Peng et al. 2018), as evomotion ships it: data/deepmimic/humanoid3d.txt
with the PD gains of humanoid3d_ctrl.txt and the gait sensors, named humanoid3d (15 bodies,
28 DOFs, 45 kg, 1.62 m)."
  (deepmimic->creature (evomotion-data-file "deepmimic/humanoid3d.txt")
                       #:gains (evomotion-data-file "deepmimic/humanoid3d_ctrl.txt") #:gait-sensors #t))

(define (creature? obj)
  "True if OBJ is a creature."
  (%creature? obj))

(define (creature-name creature)
  "The name of CREATURE, a symbol (what .gp files write in (creature NAME))."
  (%creature-name creature))

(define (creature-dofs creature)
  "The degrees of freedom of CREATURE, as symbols in controller order."
  (%creature-dofs creature))

(define (creature-bodies creature)
  "The body names of CREATURE, as symbols, root first."
  (%creature-bodies creature))

(define (creature-mass creature)
  "The total mass of CREATURE."
  (%creature-mass creature))

(define (creature-height creature)
  "The standing height of CREATURE: its rest pose's highest box corner minus its lowest (2 for
the Sims creature, whose root box is the whole height: appendix A's characterHeight). The
max-height and fallen constraints and the height style point use it."
  (%creature-height creature))

(define (creature-length creature)
  "The body length of CREATURE: the largest extent of its rest pose (5.2 m for the Sims
creature's arm span, the height for a standing humanoid). Distances in body lengths use it."
  (%creature-length creature))

(define (creature-feet creature)
  "The bodies CREATURE stands on, as symbols ('() for the Sims creature)."
  (%creature-feet creature))

(define (creature-stance-problem creature)
  "#f if CREATURE's rest pose can stand (its centre of mass over the support area of its feet),
else why not, a string: \"no feet\" or where the centre of mass lies (docs/bvh.md, \"Rigs that
cannot stand\")."
  (%creature-stance-problem creature))

(define-method (write (creature <creature>) port)
  "Write CREATURE as #<creature NAME, N DOFs>."
  (format port "#<creature ~a, ~a DOFs>" (%creature-name creature) (length (%creature-dofs creature))))
