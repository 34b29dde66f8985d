// sim/model.hpp: the definitions of a task (part of the contract, sim/sim.hpp): WorldDef,
// CreatureDef (sim/creature.hpp), SceneDef, EpisodeDef and TaskDef, plain immutable values with
// documented defaults, apart from the mutable state of a run (as MuJoCo keeps mjmodel.h apart
// from mujoco.h).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "sim/creature.hpp"
#include "sim/record.hpp"
#include "sim/vec.hpp"

namespace evo::sim {

// ---------------------------------------------------------------------------
// World
// ---------------------------------------------------------------------------

struct CreatureDef;

/// World and contact settings. Defaults are the thesis's appendix F.
struct WorldDef {
  Vec3 gravity{0.0, -9.81, 0.0};        ///< gravity (m/s^2), -9.81 on Y
  double step = 0.009;                  ///< simulation step (s)
  double linear_damping = 0.0001;       ///< dWorldSetLinearDamping
  double angular_damping = 0.005;       ///< dWorldSetAngularDamping
  double max_angular_speed = 200.0;     ///< dWorldSetMaxAngularSpeed (rad/s), clamps every body
  double contact_max_correcting_vel = 0.1;  ///< dWorldSetContactMaxCorrectingVel (m/s)
  double contact_surface_layer = 0.001; ///< dWorldSetContactSurfaceLayer (m)
  double cfm = 1e-5;                    ///< dWorldSetCFM
  double erp = 0.4;                     ///< dWorldSetERP

  // Contact surface (dSurfaceParameters). Appendix F sets the mode to
  // dContactBounce only, so soft_cfm/soft_erp are inert unless the two
  // flags below switch dContactSoftCFM / dContactSoftERP on.
  double mu = -1.0;                     ///< friction bound (see `friction`); negative means dInfinity (the default)
  double mu2 = 0.0;                     ///< second friction (used only with dContactMu2, never set)
  double bounce = 0.05;                 ///< restitution
  double bounce_vel = 0.5;              ///< minimum incoming speed for a bounce (m/s)
  double soft_cfm = 0.001;              ///< contact CFM (only with soft_cfm_on)
  double soft_erp = 0.6;                ///< contact ERP (only with soft_erp_on)
  bool soft_cfm_on = false;             ///< add dContactSoftCFM to the mode (appendix F: off)
  bool soft_erp_on = false;             ///< add dContactSoftERP to the mode (appendix F: off)
  int max_contacts_per_pair = 4;        ///< contact points generated per geom pair (1..16)
  bool self_collision = false;          ///< also collide creature bodies not joined by a joint
  /// How a finite `mu` bounds each contact's friction (docs/sim.md, "Friction").
  enum class Friction : uint8_t {
    ForceLimit,  ///< ODE's default: at most mu newtons in each friction direction, whatever the
                 ///< load (every task's friction so far: with mu 1 a 29 kg humanoid standing on
                 ///< 8 foot contacts is held by at most 8 N, and slides)
    Coulomb,     ///< at most mu times the contact's normal force in each friction direction
                 ///< (dContactApprox1, the friction pyramid): Coulomb's law
  };
  Friction friction = Friction::ForceLimit;  ///< the model of a finite mu (inert when mu is infinite)

  // Solver and contact rows (docs/sim.md, "Solver choice"). The defaults are the thesis's
  // exact solver with max_contacts_per_pair everywhere, so the Sims creature is unchanged.
  /// Which ODE stepper advances the world.
  enum class Solver : uint8_t {
    Step,       ///< dWorldStep: exact (Dantzig LCP), O(rows^3)
    QuickStep,  ///< dWorldQuickStep: iterative (SOR), O(rows x iterations); deterministic by
                ///< a per-episode generator state swapped in under a process-wide lock
    Auto,       ///< Step for a creature of at most kAutoStepJoints joints (the Sims creature
                ///< has 4), QuickStep for larger figures
  };
  static constexpr int kAutoStepJoints = 8;  ///< Solver::Auto's threshold (joints)
  /// Whether a run of `c` uses dWorldQuickStep under this solver setting.
  bool uses_quickstep(const CreatureDef& c) const;
  Solver solver = Solver::Step;         ///< the stepper (thesis: dWorldStep)
  int quickstep_iterations = 60;        ///< dWorldSetQuickStepNumIterations (1..1000), QuickStep only (docs/sim.md, "Solver choice")
  double quickstep_w = 1.3;             ///< dWorldSetQuickStepW, SOR over-relaxation (0, 2), QuickStep only
  /// Contact points per pair for bodies that are not feet (CreatureDef::feet); 0: max_contacts_per_pair.
  /// A shin lying on the ground needs fewer points than a foot standing flat.
  int nonfoot_contacts_per_pair = 0;
};

/// Throws evo::UsageError if a setting is non-finite or outside its accepted
/// range (e.g. step [1e-4, 0.05], cfm [1e-10, 1], |gravity| <= 1e3; docs/sim.md).
void validate(const WorldDef& w);


// ---------------------------------------------------------------------------
// Scenes
// ---------------------------------------------------------------------------


/// One static box of a scene: the environment is the plane y = 0 plus these boxes.
struct SceneBox {
  std::string tag;     ///< what endings and settings call it ("beam", "step"; may repeat; never "ground")
  Vec3 size;           ///< full extents along the box's own X, Y and Z (m)
  Vec3 position;       ///< centre (m)
  Quat orientation;    ///< rotation (identity: axis-aligned), a unit quaternion
};

/// A rule of a scene that ends a run (as a constraint: failed only with
/// EpisodeDef::constraints_fail). Endings are checked after every step, in list order,
/// before the constraints of thesis 5.2.
struct SceneEnding {
  enum class Kind : uint8_t {
    Touch,  ///< a creature body touched a geom tagged `tag` ("ground": the plane) in this step;
            ///< in force only while EpisodeDef::ground_contact_on
    Pass,   ///< the root passed the plane through `point` with normal `normal`:
            ///< (root - point) . normal >= 0
  };
  Kind kind = Kind::Touch;  ///< which rule
  std::string tag = "ground";  ///< Touch: the tag touched
  Vec3 point;               ///< Pass: a point of the plane
  Vec3 normal{0.0, 0.0, 1.0};  ///< Pass: the plane's normal, pointing to the side that ends the run
  ExitReason exit{};        ///< the record's exit reason when the rule fires (never Completed)
};

/// The environment: the ground plane y = 0, static boxes, the rules that end a run there,
/// optionally a target. ground_scene() and beam_scene() are the two built-in values; a
/// scene of other boxes (steps, a gap, a slope) is built the same way (docs/sim.md, "Scenes").
struct SceneDef {
  std::string name = "ground";    ///< what task settings call it ("ground", "beam" or a user's name)
  Vec3 creature_offset;           ///< added to every body's initial position
  double floor_height = 0.0;      ///< height of the surface the creature starts on (m)
  bool rest_on_floor = false;     ///< place_creature lifts the creature's lowest point to floor_height
  std::vector<SceneBox> boxes;    ///< static boxes, collided in this order
  std::vector<SceneEnding> endings;  ///< rules that end a run, checked in this order
  bool has_target = false;        ///< whether `target` is used
  bool has_start_height = false;  ///< whether `start_height` is used (else the figure starts resting)
  Vec3 target;                    ///< a target point (records track the root's distance to it)
  /// With has_start_height: the root body's centre starts this high above the floor (the
  /// plane, or the beam's top), every body lifted by the same amount, so the figure drops
  /// (appendix C's frame 0: the Sims creature's root at y = 2, 1 m above its resting height).
  /// Positions stay relative to the floor (creature_offset), not to the lifted start.
  double start_height = 2.0;
  bool has_start_z = false;       ///< whether `start_z` is used (else the figure starts where it is defined)
  /// With has_start_z: the root body's centre starts at this Z (relative to creature_offset),
  /// every body moved with it (appendix C's frame 0: Zposition 1). Positions stay relative to
  /// creature_offset, so a run's final Z includes the start, as appendix A's getPosition does.
  double start_z = 1.0;
  bool has_start_rotation = false;  ///< whether `start_rotation` is used
  /// With has_start_rotation: the whole figure starts rigidly rotated by this unit quaternion
  /// about its root body's centre (bodies, joint anchors and axes; joint angles stay 0).
  /// Appendix C's frame 0 gives the root Yrotation 90, Zrotation 0, Xrotation 90.
  Quat start_rotation;
  /// The thesis's base fitness (Scheme's thesis-base-fitness) scores the root's final distance
  /// to `target` instead of its final Z (5.4: "the distance between the character and the
  /// target position"); needs has_target. The simulation itself never reads it.
  bool score_by_target = false;
};

/// The beam scene's defaults: a box tagged "beam" along Z, 2 m wide and 12 m long, its top
/// 1 m above the plane, from z = -2 to z = 10 (docs/tuning.md gives the width's reason).
inline constexpr double kBeamWidth = 2.0, kBeamHeight = 1.0, kBeamLength = 12.0, kBeamStartZ = -2.0;

/// The walk scene: the ground plane, no boxes, no endings, no target.
SceneDef ground_scene();
/// The balance-beam scene for `c`: a box tagged "beam" (the kBeam* defaults) under the
/// creature, which starts on it (place_creature, with floor_height the beam's top); touching
/// the plane ends the run (ground-contact), and so does the root passing z = 10, the beam's
/// far end (crossed).
SceneDef beam_scene(const CreatureDef& c);
/// The rule for a scene whose creature changes: with rest_on_floor, creature_offset.y lifts
/// `c`'s lowest box corner to floor_height (x and z stay 0); otherwise the scene is unchanged.
void place_creature(SceneDef& s, const CreatureDef& c);
/// Sets the height of the boxes tagged "beam" (top at `h`, bottom on the plane) and the
/// floor, then places `c`; throws evo::UsageError if the scene has no box tagged "beam".
void set_beam_height(SceneDef& s, double h, const CreatureDef& c);
/// Sets the X extent of the boxes tagged "beam"; throws evo::UsageError if there are none.
void set_beam_width(SceneDef& s, double w);
/// The first box tagged `tag`, or nullptr.
const SceneBox* find_box(const SceneDef& s, std::string_view tag);
/// Throws evo::UsageError if the scene's numbers are non-finite or out of range, a box's
/// tag is empty or "ground", or an ending names a tag no geom carries.
void validate(const SceneDef& s);

// ---------------------------------------------------------------------------
// Episodes
// ---------------------------------------------------------------------------

/// How long a run lasts and when it ends early (thesis 5.2), plus the health guard.
/// Constraints end a run early without failing it (unless constraints_fail);
/// the health guard ends it as failed.
struct EpisodeDef {
  int max_steps = 2500;               ///< appendix D MaxSimSteps

  bool max_height_on = true;          ///< end if root Y > max_height_factor * body height
  double max_height_factor = 2.0;     ///< "over twice its body's height"

  bool inactivity_on = true;          ///< every inactivity_period steps, end if the root moved less
  int inactivity_period = 100;        ///< steps between checks
  double inactivity_min_move = 0.02;  ///< metres of root displacement (3-D distance) per period
  /// If > 0, the inactivity threshold is this many body lengths (CreatureDef::body_length())
  /// instead of inactivity_min_move metres: a threshold that belongs to the figure.
  double inactivity_min_move_lengths = 0.0;

  bool fallen_on = false;             ///< end if root Y - floor < fallen_fraction * standing height
  double fallen_fraction = 0.4;       ///< fraction of CreatureDef::standing_height() (0, 1]
  bool fallen_contact_on = false;     ///< with fallen_on: also end if a non-foot body touches the plane or beam
  /// End if the root is farther than off_clip_distance (m, 3-D) from the reference clip's root
  /// at the same time (CreatureDef::reference; run_episode refuses it without a clip).
  bool off_clip_on = false;
  double off_clip_distance = 0.5;     ///< metres, in (0, 1e4]
  /// Reference state initialisation (DeepMimic's, Peng et al. 2018): the reference clip's time
  /// at step 0 (s, in [0, 1e6]). Every read of the clip (phase, the (ref ...) inputs, residual
  /// targets, the pose and root errors, off-clip, RunRecord::reference_final_pos) is at
  /// clip_start + the step's time, and a creature whose clip has a start pose
  /// (ReferenceClip::start_position) starts in the clip's pose at clip_start as its joints can
  /// take it (detail::start_state). 0: the clip's own start pose.
  double clip_start = 0.0;
  /// With a start pose in the clip: start every body with the clip's linear and angular
  /// velocity at clip_start (central differences of the clip's pose over +-1 ms), not at rest.
  bool clip_velocities = false;
  /// Starts per evaluation (the task setting starts, in [1, 1000]; > 1 needs a reference
  /// clip): run_episode runs the episode once per start k = 0..starts-1, the clip's time at
  /// step 0 being clip_start + k x ReferenceClip::duration() / starts (evenly spaced over one
  /// length of the clip, the first at clip_start), each with clip_velocities as set, and
  /// returns the first start's record with every start's record in RunRecord::starts.
  int starts = 1;

  bool forward_on = true;             ///< end if (body Z axis . world Z) < forward_min
  double forward_min = 0.2;           ///< thesis: 0.2 (allows sideways, not backwards)

  bool horizontal_on = true;          ///< end if (body Y axis . world Y) < horizontal_min
  double horizontal_min = 0.3;        ///< about 72.5 degrees of tilt

  bool ground_contact_on = true;      ///< the scene's Touch endings are in force (the beam scene's: touching the plane ends the run)

  bool constraints_fail = false;      ///< thesis 5.2's first variant: a constraint exit also fails the run

  // Pushes (stand tasks, docs/sim.md "Pushes"): every push_interval seconds a horizontal force
  // of push_force newtons in a direction drawn from push_seed hits the root body's centre
  // for push_duration seconds. A pure function of the seed and the step: runs stay deterministic.
  double push_force = 0.0;            ///< N; 0: no pushes
  double push_interval = 2.0;         ///< seconds from the start to the first push and between pushes
  double push_duration = 0.2;         ///< seconds each push lasts (< push_interval)
  uint64_t push_seed = 1;             ///< the directions' seed
  /// The push force on the root at step `step` (zero between pushes), for this definition.
  Vec3 push_at(int step, double dt) const;

  /// A wall-clock budget per episode in seconds (0: none). An episode still running past it
  /// ends failed with ExitReason::OutOfTime: the one exit that depends on the machine, so a
  /// run that ends so is a flagged result, never a reproducible one (docs/reliability.md).
  double wall_seconds = 0.0;

  // Health guard: always on. Ends the run as failed.
  double max_abs_position = 1000.0;   ///< |any body coordinate| above this: out-of-bounds (m)
  double max_linear_speed = 100.0;    ///< any body's speed above this: too-fast (m/s)
  double max_angular_speed = 1000.0;  ///< any body's angular speed above this: too-fast (rad/s)
  bool fail_on_saturated_output = true; ///< a genome value with |v| >= output_limit (or non-finite) fails: bad-output
  double output_limit = evo::kValueLimit; ///< interp clamps to +-kValueLimit, so reaching it means overflow

  /// Channels to record each step into RunRecord::traces, by name: any input
  /// name ("time", "(pos y root)", "(angle z left-shoulder)"), "(output DOF)"
  /// (the genome value), "(target DOF)" (the clamped target angle), or
  /// "(up root)" / "(forward root)" (the two dot products). Unknown: UsageError.
  std::vector<std::string> trace;

  // Gait state (docs/sim.md, "Gait sensors"): with CreatureDef::gait_sensors the stance foot is
  // latched. It starts as gait_first_stance and flips to the other foot when that foot touches
  // the ground after the stance has lasted gait_dwell seconds, or when it has lasted
  // gait_timeout seconds (SIMBICON's state switch, Yin et al. 2007, with its dT as the dwell).
  int gait_first_stance = 1;          ///< the stance foot at the start: -1 left, +1 right
  double gait_dwell = 0.2;            ///< seconds before a touchdown of the swing foot flips the stance
  double gait_timeout = 1.0;          ///< seconds after which the stance flips anyway (> gait_dwell)

  /// How the genomes' outputs drive the figure (docs/sim.md, "Control modes").
  enum class Control : uint8_t {
    Joint,     ///< every DOF's genome gives its joint's target angle (the default)
    /// SIMBICON's (Yin et al. 2007): needs the gait sensors and a figure whose root has two
    /// hips leading to its two feet, each with DOFs about the lateral (X) and forward (Z)
    /// axes. The swing hip's X and Z genomes give the swing thigh's world-frame pitch and roll
    /// targets (the sensors' (pitch B) and (roll B)); the stance hip's give the root's (the
    /// torso's). The swing thigh and the root are driven by world-frame PD torques (the hip's
    /// kp and kd; simbicon_torso_kp/kd for the root), and the stance hip takes tau_stance =
    /// -tau_torso - tau_swing (each hip's torque at most its FMax in norm), so that the hips'
    /// torques on the root add up to tau_torso. Every other DOF, the hips' twists among them
    /// (which steer: docs/sim.md, "Control modes"), stays in joint space.
    Simbicon,
    /// Residual control around a reference clip: every DOF's target angle is the clip's angle
    /// at the step's time (what its "(ref L J)" input reads) plus its genome's output, so the
    /// reference is a fixed part of the controller that no crossover or mutation can delete,
    /// and a genome of 0 plays the clip. Needs a creature with a reference clip.
    Residual,
  };
  Control control = Control::Joint;   ///< the control mode
  double simbicon_torso_kp = 1000.0;  ///< Control::Simbicon: the root's world-frame stiffness (N m / rad)
  double simbicon_torso_kd = 100.0;   ///< Control::Simbicon: the root's world-frame damping (N m s / rad)
};

/// Throws evo::UsageError if a threshold is non-finite or out of range.
void validate(const EpisodeDef& e);

/// Everything a run depends on besides the controller.
struct TaskDef {
  WorldDef world;        ///< physics settings
  CreatureDef creature;  ///< the figure
  SceneDef scene;        ///< the environment
  EpisodeDef episode;    ///< length, constraints, guard
};

/// Throws evo::UsageError unless the task's world, creature, scene and episode each validate
/// and agree: the fallen constraint's contact clause needs a creature with feet, the off-clip
/// constraint one with a reference clip.
void validate(const TaskDef& t);

/// The Sims creature walking on the ground plane with all defaults.
TaskDef walk_task();
/// The Sims creature on the balance beam with all defaults.
TaskDef beam_task();

}  // namespace evo::sim
