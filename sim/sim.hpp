// evomotion sim: the simulator layer on ODE.
//
// The contract of the sim layer. Definitions (WorldDef, CreatureDef, SceneDef,
// EpisodeDef) are plain immutable descriptions with documented defaults; all
// mutable physics state lives inside run_episode and never escapes (in the
// style of MuJoCo's mjModel/mjData). sim links interp and ODE only: no Guile,
// no GL. See docs/sim.md for the derivations, thresholds and determinism rules.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "interp/interp.hpp"

namespace evo::sim {

// ---------------------------------------------------------------------------
// Small value types
// ---------------------------------------------------------------------------

/// A 3-vector in world or body coordinates (metres, Y up).
struct Vec3 {
  double x = 0.0, y = 0.0, z = 0.0;  ///< components
  /// Component by index 0..2 (x, y, z).
  double operator[](int i) const { return i == 0 ? x : i == 1 ? y : z; }
  /// Bitwise equality (so NaN equals itself): what determinism checks need.
  bool operator==(const Vec3& o) const;
  /// Bitwise inequality.
  bool operator!=(const Vec3& o) const { return !(*this == o); }
};

/// A unit quaternion in ODE's order (w, x, y, z); identity by default.
struct Quat {
  double w = 1.0, x = 0.0, y = 0.0, z = 0.0;  ///< scalar part, then vector part
  /// Bitwise equality.
  bool operator==(const Quat& o) const;
  /// Bitwise inequality.
  bool operator!=(const Quat& o) const { return !(*this == o); }
};

/// The quaternion of a rotation by `radians` about `axis` (normalised here;
/// a zero or non-finite input gives the identity).
Quat axis_angle(Vec3 axis, double radians);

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

/// Counts of ODE's non-fatal messages (dMessage), e.g. "LCP internal error, s <= 0", which
/// dWorldStep's solver reports for a degenerate pivot with finite friction and then carries
/// on. sim installs a handler that counts them instead of printing them (set the environment
/// variable EVO_ODE_MESSAGES to print them to stderr as well); they never change a run.
struct OdeMessageCounts {
  uint64_t thread = 0;   ///< messages raised on the calling thread
  uint64_t process = 0;  ///< messages raised on every thread of the process
};

/// The message counts so far (initialises ODE on the calling thread if needed).
OdeMessageCounts ode_message_counts();

/// For benchmarks and tests: true makes every dWorldQuickStep of the process run under one
/// process-wide lock, as all did before QuickStep's reordering draws became per thread
/// (docs/sim.md, "Determinism"); records are the same either way, only the overlap of threads
/// changes. False (the default) lets them overlap.
void set_quickstep_lock(bool on);

// ---------------------------------------------------------------------------
// BVH skeletons (the data; reading, writing and creatures from BVH: "BVH import and export")
// ---------------------------------------------------------------------------

/// A BVH channel.
enum class BvhChannel : uint8_t { Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation };

/// The channel's name as written in a BVH file, e.g. "Zrotation".
std::string_view bvh_channel_name(BvhChannel c);
/// True for Xrotation, Yrotation and Zrotation.
bool bvh_is_rotation(BvhChannel c);
/// The axis of a channel: 0 for X, 1 for Y, 2 for Z.
int bvh_channel_axis(BvhChannel c);

/// One ROOT or JOINT of a BVH hierarchy.
struct BvhJoint {
  std::string name;                  ///< as written after ROOT/JOINT (inner spaces kept as single spaces)
  int parent = -1;                   ///< index of the parent joint, -1 for the root
  Vec3 offset;                       ///< OFFSET: position relative to the parent joint (file units)
  std::vector<BvhChannel> channels;  ///< CHANNELS in file order
  bool has_end_site = false;         ///< whether an End Site block is present
  Vec3 end_site;                     ///< the End Site's OFFSET (valid if has_end_site)
  int line = 0;                      ///< 1-based line of the ROOT/JOINT keyword
};

/// A BVH file: hierarchy (joints in file order, parents before children) and motion.
struct BvhSkeleton {
  std::vector<BvhJoint> joints;  ///< joints[0] is the ROOT
  int frames = 0;                ///< "Frames:" (equal to the rows present)
  double frame_time = 0.0;       ///< "Frame Time:" in seconds (> 0)
  std::vector<double> motion;    ///< frames * channel_count() values, row-major, in channel order

  /// Total number of channels over all joints (values per motion row).
  int channel_count() const;
  /// Index of the joint named `name`, or -1.
  int joint_index(std::string_view name) const;
  /// Indices of the children of joint `j`, in file order.
  std::vector<int> children(int j) const;
};

// ---------------------------------------------------------------------------
// Creatures
// ---------------------------------------------------------------------------

/// One rigid box of a creature.
struct BodyDef {
  std::string name;              ///< unique name, used in sensor names, e.g. "left-forearm"
  Vec3 size{1.0, 1.0, 1.0};      ///< full box extents along the body's x, y, z (m)
  double density = 1.0;          ///< mass per unit volume; mass = density * size.x * size.y * size.z
  Vec3 position;                 ///< initial centre in world coordinates (before the scene's offset)
  Quat orientation;              ///< initial orientation in world coordinates
  int parent = -1;               ///< index of the parent body in the hierarchy, -1 for the root
  std::string source_name;       ///< the name in the file the body came from (a BVH joint, "LeftKnee"); empty if none
  Vec3 source_origin;            ///< with source_name: that joint's initial position (like `position`), where exports pivot the body
  /// The segment's far end (world, initial pose) when it is not the box's far end: a BVH End
  /// Site of a foot, whose box is flat. BvhWriter writes it as the End Site of a leaf.
  bool has_tip = false;
  Vec3 tip;                      ///< valid if has_tip
};

/// Joint kinds. Ball joints are never used (thesis 4.0.6: their limits misbehave).
enum class JointType : uint8_t {
  Hinge,      ///< one axis (dJointCreateHinge)
  Universal,  ///< two perpendicular axes (dJointCreateUniversal)
};

/// Canonical name of a joint type: "hinge" or "universal".
std::string_view joint_type_name(JointType t);

/// A joint between a parent body (body1) and a child body (body2). Anchor and
/// axes are world coordinates in the initial pose. Angles are ODE's: 0 in the
/// initial pose, positive for a right-handed rotation of body1 relative to body2
/// about the axis (so the child turns left-handed about the axis relative to the parent).
struct JointDef {
  std::string name;                  ///< unique name, used in sensor names, e.g. "left-shoulder"
  JointType type = JointType::Hinge; ///< hinge or universal
  int body1 = -1;                    ///< parent body index
  int body2 = -1;                    ///< child body index
  Vec3 anchor;                       ///< joint centre (world, initial pose)
  Vec3 axis[2] = {{0, 1, 0}, {0, 0, 1}};  ///< axis 1 (fixed to body1) and axis 2 (fixed to body2; universal only)
  std::string axis_label[2] = {"y", "z"}; ///< names of the axes in sensor names: "(angle z left-shoulder)"
  double lo[2] = {-0.5, -0.5};       ///< lower stop per axis (radians, >= -pi)
  double hi[2] = {0.5, 0.5};         ///< upper stop per axis (radians, <= pi)
  /// Motor torque limit per axis (N m, dParamFMax); negative: CreatureDef::motor_fmax.
  /// BVH creatures set it from the load the joint carries (docs/bvh.md, "Motor strength").
  double fmax[2] = {-1.0, -1.0};
  /// Number of axes: 1 for a hinge, 2 for a universal joint.
  int axes() const { return type == JointType::Hinge ? 1 : 2; }
};

/// One actuated degree of freedom: one axis of one joint, driven by one genome.
struct DofDef {
  std::string name;  ///< unique name, the controller's DOF name, e.g. "left-shoulder-z"
  int joint = -1;    ///< joint index
  int axis = 0;      ///< which axis of the joint: 0, or 1 for a universal joint's second axis
};

/// What one sensor input reads (docs/sim.md, "Sensors"). Each kind is one case of the
/// episode's sensor read and one rule of CreatureDef::sensors().
enum class SensorKind : uint8_t {
  Time,         ///< "time": seconds since the start (step x WorldDef::step)
  Position,     ///< "(pos AXIS BODY)": a body centre's world coordinate (m)
  Angle,        ///< "(angle LABEL JOINT)": a DOF's joint angle (radians, ODE's)
  FootContact,  ///< "(contact FOOT)": 1 if the foot touched the ground in the last step, else 0
  Pitch,        ///< "(pitch ROOT)": lean of the root's up axis toward world +Z (radians)
  Roll,         ///< "(roll ROOT)": lean of the root's up axis toward world +X (radians)
  Velocity,     ///< "(vel AXIS ROOT)": the root's linear velocity (m/s)
  ComOffset,    ///< "(com AXIS)": centre of mass minus the support point (m)
  ComVelocity,  ///< "(com-vel AXIS)": centre-of-mass velocity minus the support feet's (m/s)
  Phase,        ///< "phase": time / duration of the reference clip, modulo 1
  Reference,    ///< "(ref LABEL JOINT)": the reference clip's angle of a DOF at the current time (radians)
  RefPosition,  ///< "(ref pos AXIS ROOT)": the reference clip's root centre at the current time (m, world, as Position)
  RefPitch,     ///< "(ref pitch ROOT)": the reference clip's root pitch at the current time (radians, as Pitch)
  RefRoll,      ///< "(ref roll ROOT)": the reference clip's root roll at the current time (radians, as Roll)
};

/// One entry of a creature's sensor list: what it reads and its input name.
struct Sensor {
  SensorKind kind = SensorKind::Time;  ///< what it reads
  int index = 0;                       ///< body (Position, FootContact), DOF (Angle, Reference); else 0
  int axis = 0;                        ///< 0 x, 1 y, 2 z (Position, Velocity, ComOffset, ComVelocity, RefPosition); else 0
  std::string name;                    ///< the input name in canonical text, e.g. "(pos y root)"
};

/// A motion clip in a creature's own DOFs, read by the "phase" and "(ref L J)" sensors and by
/// track tasks (reference_clip() makes one from a BVH clip of the creature's skeleton).
struct ReferenceClip {
  std::string name;            ///< where it came from (the BVH file's stem); "" for none
  double frame_time = 0.0;     ///< seconds per frame (> 0 when there are frames)
  int frames = 0;              ///< number of frames (0: no clip)
  std::vector<double> angles;  ///< frames x DOFs, row-major: each DOF's ODE joint angle in each frame (radians)
  std::vector<Vec3> root;      ///< per frame: the root body's centre (world, the creature's own placement)
  /// Where an episode of a creature with this clip starts: per body, its centre (world, before
  /// the scene's offset), the clip's first frame as the creature's joints can take it
  /// (reference_clip(); docs/sim.md, "Reference clips"). Empty: the initial pose.
  std::vector<Vec3> start_position;
  /// Per body, its orientation (world) in that start; empty exactly when start_position is.
  std::vector<Quat> start_orientation;
  /// Per frame: the root body's Y axis (world) posed as in the clip, what its up-axis sensors
  /// and the horizontal constraint would read; the "(ref pitch ROOT)" and "(ref roll ROOT)"
  /// inputs read it.
  std::vector<Vec3> root_up;
  /// Bodies other than feet that the clip itself puts on the floor (indices, ascending): a
  /// kneel's shin, a hand on the ground. The fallen constraint's contact clause lets them
  /// touch down (docs/sim.md, "Reference clips").
  std::vector<int> grounded;
  /// Whether body `b` is in `grounded`.
  bool is_grounded(int b) const;
  /// The clip's length in seconds (frames x frame_time).
  double duration() const { return frames * frame_time; }
  /// Time t as a fraction of the clip, in [0, 1): the clip loops.
  double phase(double t) const;
  /// DOF `dof`'s angle at time t: linear between frames, looping after the last.
  double angle(int dof, double t) const;
  /// The root's position at time t (linear between frames; clamped to the clip's last frame).
  Vec3 root_at(double t) const;
  /// The root body's up axis at time t: linear between frames, looping as angle() does.
  Vec3 root_up_at(double t) const;
};

/// A creature: bodies, joints, ordered DOFs and motor settings.
/// Motor law (docs/sim.md): each step the DOF's genome value v is read as a
/// target angle in radians, clamped to [lo + stop_margin, hi - stop_margin];
/// the joint's velocity motor gets dParamVel = motor_gain * (target - angle),
/// bounded by dParamFMax = motor_fmax.
struct CreatureDef {
  std::string name = "creature";   ///< name used by controller files: (creature NAME)
  std::vector<BodyDef> bodies;     ///< bodies; the hierarchy is given by BodyDef::parent
  std::vector<JointDef> joints;    ///< joints
  std::vector<DofDef> dofs;        ///< actuated DOFs in controller order
  int root = 0;                    ///< index of the root body (constraints and records use it)
  double motor_gain = 10.0;        ///< velocity motor gain (1/s): speed per radian of error
  double motor_fmax = 20.0;        ///< velocity motor torque limit (N m), dParamFMax, for joints without their own
  double stop_margin = 0.01;       ///< targets stay this far (radians) inside the stops
  /// dParamFudgeFactor of every joint axis, in [0, 1]: how much of the excess force ODE applies
  /// for one step when a motor drives a joint away from a stop (ODE's default 1, the Sims
  /// creature's). BVH creatures use 0.1: their rest pose often sits at a stop (straight knees).
  double stop_fudge = 1.0;
  /// Bodies the figure stands on (indices, ascending): the fallen constraint's contact
  /// clause and foot contacts use them. Empty for the Sims creature (it has no feet).
  std::vector<int> feet;
  /// Offer the balance sensors after the thesis's (docs/sim.md, "Sensors"): contact per foot,
  /// root pitch and roll, root velocity, centre of mass offset and velocity relative to the
  /// support feet. Off by default: the thesis tasks keep exactly the thesis's terminals.
  bool balance_sensors = false;
  /// A reference clip (frames > 0) adds "phase" and "(ref L J)" per DOF after the others.
  ReferenceClip reference;
  /// The hierarchy of the BVH file the creature was built from (bvh_to_creature): joint i,
  /// body i, with its name, OFFSET in file units, CHANNELS and End Site; no motion. BvhWriter
  /// writes this hierarchy (docs/bvh.md, "Export in the source's skeleton"). Empty for every
  /// other creature.
  BvhSkeleton source_skeleton;
  /// Metres per file unit of source_skeleton (0.01 for a file in centimetres); 0 without one.
  double source_scale = 0.0;

  /// The DOF names in order (what a Controller must list).
  std::vector<std::string> dof_names() const;
  /// The sensor list, in input-slot order: THE one definition of the input layout, which
  /// both inputs() and run_episode's sensor read follow. "time", then "(pos x B)" "(pos y B)"
  /// "(pos z B)" for each body B in order, then "(angle L J)" for each DOF (L its axis label,
  /// J its joint); with balance_sensors, "(contact F)" per foot, "(pitch R)" "(roll R)",
  /// "(vel x R)" "(vel y R)" "(vel z R)" (R the root), "(com x)" "(com y)" "(com z)",
  /// "(com-vel x)" "(com-vel y)" "(com-vel z)"; with a reference clip, "phase" and
  /// "(ref L J)" per DOF.
  std::vector<Sensor> sensors() const;
  /// The sensor input names (sensors()' names), what an OperatorSet's inputs must be.
  std::vector<std::string> inputs() const;
  /// Height of the root body: its box extent along its own Y axis.
  double body_height() const;
  /// Standing height: the highest box corner minus the lowest over every body in the
  /// initial (rest) pose. The max-height and fallen constraints use it; 2 for the Sims creature.
  double standing_height() const;
  /// Body length: the largest extent (X, Y or Z) of the rest pose's bounding box of every box
  /// corner (5.2 m for the Sims creature's arm span, the height for a standing humanoid).
  /// Reports give distances in it; inactivity can be stated in it.
  double body_length() const;
  /// The motor torque limit of axis `axis` of joint `joint` (its own fmax, else motor_fmax).
  double joint_fmax(int joint, int axis) const;
  /// Whether body `b` is listed in `feet`.
  bool is_foot(int b) const;
  /// Total mass: sum of density * volume.
  double total_mass() const;
  /// Index of a body by name, or -1.
  int body_index(std::string_view name) const;
  /// Index of a joint by name, or -1.
  int joint_index(std::string_view name) const;
  /// Index of a DOF by name, or -1.
  int dof_index(std::string_view name) const;
};

/// Throws evo::UsageError naming the problem if `c` is inconsistent (indices,
/// names, stops outside [-pi, pi] or crossed, a universal joint's axes not
/// perpendicular) or outside the accepted ranges that keep ODE finite (size
/// [0.01, 1000], density [1e-3, 1e3], mass [1e-6, 1e9], positions within 1e4,
/// motor_gain <= 1e4, motor_fmax <= 1e6, at most kMaxCreatureJoints joints; docs/sim.md).
void validate(const CreatureDef& c);

/// The most joints a creature may have: dWorldStep costs O(rows^3), so a 100-joint figure
/// already costs tens of milliseconds per step and a 400-joint chain 8-9 s.
inline constexpr size_t kMaxCreatureJoints = 100;
/// Why `c` cannot stand in its rest pose, or "" if it can: "no feet" (CreatureDef::feet is
/// empty), or its centre of mass over the ground lies outside the support area (the convex
/// hull of its feet's box corners seen from above, in X and Z). The stand check of
/// docs/bvh.md ("Rigs that cannot stand"); a flag, never an exception.
std::string stance_problem(const CreatureDef& c);

/// Karl Sims' five-box creature (thesis 4.0.6.1, Table 4.1, appendix C): a
/// body and two 2-segment arms, facing +Z, Y up, resting on the plane y = 0.
/// Bodies: root, left-upper-arm, left-forearm, right-upper-arm, right-forearm.
/// Joints: left-shoulder, left-elbow, right-shoulder, right-elbow.
/// DOFs: left-shoulder-z left-shoulder-y left-elbow right-shoulder-z right-shoulder-y right-elbow.
/// Named "sims". Derivation of every number: docs/sim.md.
CreatureDef sims_creature();

// ---------------------------------------------------------------------------
// Scenes
// ---------------------------------------------------------------------------

enum class ExitReason : uint8_t;  // Results, below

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

/// Throws evo::UsageError unless the task's world, creature, scene and episode each validate.
void validate(const TaskDef& t);

/// The Sims creature walking on the ground plane with all defaults.
TaskDef walk_task();
/// The Sims creature on the balance beam with all defaults.
TaskDef beam_task();

// ---------------------------------------------------------------------------
// Results
// ---------------------------------------------------------------------------

/// Why a run ended.
enum class ExitReason : uint8_t {
  Completed,      ///< ran max_steps
  MaxHeight,      ///< root above max_height_factor * body height
  Inactive,       ///< moved less than inactivity_min_move in a period
  Backwards,      ///< forward direction below forward_min
  Horizontal,     ///< up direction below horizontal_min
  GroundContact,  ///< a Touch ending (beam scene: touched the plane)
  BadOutput,      ///< health: a genome value was non-finite or saturated (failed)
  NonFinite,      ///< health: a body's state became non-finite (failed)
  OutOfBounds,    ///< health: a body left max_abs_position (failed)
  TooFast,        ///< health: a body exceeded a speed limit (failed)
  Crossed,        ///< a Pass ending (beam scene: the root passed the beam's far end); the task is done
  OutOfTime,      ///< the episode outran EpisodeDef::wall_seconds (failed; depends on the machine)
  Interrupted,    ///< set_episode_interrupt(true) stopped it (failed; Ctrl-C: the record is discarded)
  Fallen,         ///< root below fallen_fraction of standing height, or a non-foot body touched down
  OffClip,        ///< the root strayed farther than off_clip_distance from the reference clip's root
};

/// Canonical name: "completed", "max-height", "inactive", "backwards",
/// "horizontal", "ground-contact", "bad-output", "non-finite", "out-of-bounds", "too-fast",
/// "crossed", "out-of-time", "interrupted", "fallen", "off-clip".
std::string_view exit_reason_name(ExitReason r);
/// Inverse of exit_reason_name; returns false if unknown.
bool find_exit_reason(std::string_view name, ExitReason* out);
/// All exit reasons in enum order.
std::span<const ExitReason> exit_reasons();

/// One recorded channel: its name and one value per step.
struct Trace {
  std::string name;            ///< the channel name as given in EpisodeDef::trace
  std::vector<double> values;  ///< value after each step (size = RunRecord::steps)
  bool operator==(const Trace& o) const;  ///< bitwise on values
};

/// What a run produced. A pure function of (task, controller).
struct RunRecord {
  int steps = 0;                    ///< steps taken (dWorldStep calls)
  ExitReason exit = ExitReason::Completed;  ///< why it ended
  bool failed = false;              ///< health guard fired (or a constraint with constraints_fail)
  Vec3 start_pos;                   ///< root position at step 0
  Vec3 final_pos;                   ///< root position at the end
  Vec3 max_pos;                     ///< per-axis maximum of the root position (step 0 included)
  Vec3 min_pos;                     ///< per-axis minimum of the root position (step 0 included)
  double min_forward = 1.0;         ///< minimum of (body Z axis . world Z) over the run
  double min_up = 1.0;              ///< minimum of (body Y axis . world Y) over the run
  double energy = 0.0;              ///< sum over steps and DOFs of |joint torque * joint rate| * dt (J)
  std::vector<int> ground_contacts; ///< per body: steps in which it touched the ground plane
  double final_target_distance = 0.0; ///< root-to-target distance at the end (0 without a target)
  double min_target_distance = 0.0;   ///< minimum root-to-target distance (0 without a target)
  uint64_t trajectory_hash = 0;     ///< hash of the bit patterns of every body's position and quaternion at every step
  std::vector<Trace> traces;        ///< the channels EpisodeDef::trace asked for
  /// With a reference clip (CreatureDef::reference): the mean over steps and DOFs of
  /// |joint angle - the clip's angle| (radians), each step's sensors against the clip at that
  /// step's time; 0 without a clip.
  double pose_error = 0.0;
  /// With a reference clip: the mean over the same steps of the distance (m) between the root
  /// body's centre and the clip's root at that step's time (ReferenceClip::root_at, placed as
  /// the creature is); 0 without a clip.
  double root_error = 0.0;
  /// With a reference clip: the clip's root position at the run's end time
  /// (ReferenceClip::root_at(steps x step)), to set against final_pos; else (0, 0, 0).
  Vec3 reference_final_pos;
  /// Bitwise equality of every field.
  bool operator==(const RunRecord& o) const;
  /// Some field differs in its bits.
  bool operator!=(const RunRecord& o) const { return !(*this == o); }
};

// ---------------------------------------------------------------------------
// Frames
// ---------------------------------------------------------------------------

/// One body's pose in world coordinates.
struct BodyTransform {
  Vec3 position;     ///< centre
  Quat orientation;  ///< orientation
};

/// Receives a run as it happens (like Box2D's b2Draw): the viewer and the BVH
/// writer implement it. Called on the thread running the episode.
class FrameSink {
 public:
  /// Sinks are used through pointers to this base.
  virtual ~FrameSink() = default;
  /// Before the first frame: the creature (bodies in BodyTransform order) and scene.
  virtual void begin(const CreatureDef& creature, const SceneDef& scene) = 0;
  /// A frame: step 0 is the initial pose, then one per dWorldStep (steps + 1 frames in all).
  /// `time` = step * WorldDef::step. `bodies` has one entry per CreatureDef body.
  virtual void frame(int step, double time, std::span<const BodyTransform> bodies) = 0;
  /// After the last frame, with the finished record.
  virtual void end(const RunRecord& record) = 0;
};

// ---------------------------------------------------------------------------
// Running
// ---------------------------------------------------------------------------

/// Throws evo::UsageError unless `c` lists exactly the creature's DOFs in
/// order, with one genome each whose input slots fit the creature's inputs.
void check_controller(const CreatureDef& creature, const evo::Controller& c);

/// check_controller with the creature's DOF and input names computed once, for checking many
/// controllers against one creature (check_batch).
class ControllerChecker {
 public:
  /// Takes the names of `creature` (which need not outlive the checker).
  explicit ControllerChecker(const CreatureDef& creature);
  /// Throws evo::UsageError as check_controller(creature, c) does.
  void check(const evo::Controller& c) const;

 private:
  std::string creature_;
  std::vector<std::string> dofs_;
  evo::OperatorSet slots_;
};

/// Runs one episode in a fresh ODE world and returns its record. Deterministic:
/// the same arguments give a bitwise-identical record on any thread. Throws
/// evo::UsageError for invalid definitions or a controller that does not fit;
/// physical blow-ups never throw: they end the run as failed. Thread-safe.
RunRecord run_episode(const WorldDef& world, const CreatureDef& creature, const SceneDef& scene,
                      const EpisodeDef& episode, const evo::Controller& controller,
                      FrameSink* sink = nullptr);
/// run_episode on a bundled task.
RunRecord run_episode(const TaskDef& task, const evo::Controller& controller, FrameSink* sink = nullptr);

/// Asks every running episode (in any thread) to stop at its next step, ending it failed with
/// ExitReason::Interrupted; false lets episodes run again. Async-signal-safe (one lock-free
/// atomic store): a SIGINT handler may call it. The caller discards interrupted records.
void set_episode_interrupt(bool on);
/// Whether set_episode_interrupt(true) is in force.
bool episode_interrupt_requested();

/// What ODE reports about a built world, read back from the ODE objects
/// (dBodyGetMass, dJointGetType, dJointGet*Param, ...): for tests and diagnostics.
struct BuildReport {
  /// One body as built.
  struct Body {
    std::string name;  ///< BodyDef::name
    double mass;       ///< dBodyGetMass
    Vec3 position;     ///< dBodyGetPosition (scene offset applied)
    Vec3 size;         ///< dGeomBoxGetLengths
  };
  /// One joint as built.
  struct Joint {
    std::string name;    ///< JointDef::name
    JointType type;      ///< from dJointGetType
    Vec3 anchor;         ///< dJointGet*Anchor
    Vec3 axis[2];        ///< dJointGet*Axis / Axis1, Axis2 (world)
    double lo[2], hi[2]; ///< dParamLoStop/HiStop (and 2)
    double fmax[2];      ///< dParamFMax (and 2)
    double angle[2];     ///< current angles (0 in the initial pose)
  };
  std::vector<Body> bodies;    ///< in CreatureDef order
  std::vector<Joint> joints;   ///< in CreatureDef order
  int environment_geoms = 0;   ///< plane, plus the beam in the beam scene
};

/// Builds the world for (world, creature, scene) without stepping it and reports what ODE holds.
BuildReport inspect_build(const WorldDef& world, const CreatureDef& creature, const SceneDef& scene);

// ---------------------------------------------------------------------------
// Evaluation: backends, and the population evaluator over them
// ---------------------------------------------------------------------------
// docs/ARCHITECTURE.md, "Evaluation". A backend runs batches of (task, controller) jobs
// wherever its episodes run (threads of this process, MPI ranks); the population evaluator
// adds the evaluation policy every driver shares: equal controllers simulated once, records
// of the previous call reused. Records are a pure function of (task, controller), so neither
// the backend, its parallelism nor the order of jobs changes them.

/// Wall-clock split of a backend's work (sim/timing.hpp, which defines it): for benchmarks,
/// never part of a RunRecord.
struct EvaluatorTiming;

/// Throws evo::UsageError if the task's definitions do not validate, or (naming the job's
/// index) if a job is null or its controller does not fit the creature.
void check_batch(const TaskDef& task, std::span<const evo::Controller* const> jobs);

/// Where episodes run (in the style of Operon's EvaluatorBase and Box2D's task callbacks).
/// A batch is started, then waited for in slices, so that a caller can poll for interrupts
/// and report progress while it runs; one batch at a time. Implementations: ThreadBackend
/// here, the MPI backend in cluster/.
class EvaluationBackend {
 public:
  /// Backends are used through pointers to this base.
  virtual ~EvaluationBackend() = default;
  /// What it is, for progress lines and profiles: "2 threads", "4 ranks (3 workers x 1 thread)".
  virtual std::string describe() const = 0;
  /// How many episodes it runs at once (threads, or ranks times threads).
  virtual unsigned parallelism() const = 0;
  /// Starts a batch: out[i] becomes the record of *jobs[i]. The task, the controllers and
  /// `out` must stay alive and unchanged until wait() has returned jobs.size() or cancel()
  /// has returned. The jobs must have passed check_batch. UsageError if a batch is running.
  virtual void start(const TaskDef& task, std::span<const evo::Controller* const> jobs, RunRecord* out) = 0;
  /// Waits at most `timeout_ms` milliseconds (0: only looks) and returns the number of jobs
  /// of the batch finished so far. Once every job has finished the batch is over: an
  /// exception a job threw is rethrown then (the lowest index wins).
  virtual size_t wait(long timeout_ms) = 0;
  /// The number of leading jobs of the current batch that finished without error: out[i] for
  /// i below it is final and may be read while the batch still runs (from the thread that
  /// calls wait). It never decreases during a batch and is at most wait(0). A backend that
  /// does not track it returns 0, and records are then known only once wait() returned all.
  virtual size_t ready() const { return 0; }
  /// Abandons the current batch: hands out no more of its jobs and returns once none runs.
  /// Its records are then unspecified. A no-op without a batch.
  virtual void cancel() = 0;
  /// Switches wall-clock timing of episodes on or off and clears what timing() holds.
  /// Records are the same either way. Not during a batch.
  virtual void set_timing(bool on) = 0;
  /// What was measured since set_timing(true).
  virtual EvaluatorTiming timing() const = 0;
  /// Backend-specific counters as (name, value) pairs, e.g. the MPI backend's bytes sent and
  /// received (docs/cluster.md); none by default.
  virtual std::vector<std::pair<std::string, double>> counters() const { return {}; }

  /// Runs a whole batch: check_batch, start, wait until every job is done.
  std::vector<RunRecord> evaluate(const TaskDef& task, std::span<const evo::Controller* const> jobs);
  /// Same, on controllers by value.
  std::vector<RunRecord> evaluate(const TaskDef& task, std::span<const evo::Controller> controllers);
};

/// A pool of worker threads in this process. Each worker owns its ODE thread data; each
/// episode its own world and threading implementation. Jobs are handed out one at a time by
/// an atomic counter and each record goes to its job's slot.
class ThreadBackend : public EvaluationBackend {
 public:
  /// Starts `threads` workers (0: std::thread::hardware_concurrency(), at least 1).
  explicit ThreadBackend(unsigned threads = 0);
  /// Abandons any batch, stops and joins the workers.
  ~ThreadBackend() override;
  /// Not copyable: it owns threads.
  ThreadBackend(const ThreadBackend&) = delete;
  /// Not copyable: it owns threads.
  ThreadBackend& operator=(const ThreadBackend&) = delete;
  /// Number of worker threads.
  unsigned threads() const;
  /// "N thread(s)".
  std::string describe() const override;
  /// threads().
  unsigned parallelism() const override;
  /// See EvaluationBackend::start.
  void start(const TaskDef& task, std::span<const evo::Controller* const> jobs, RunRecord* out) override;
  /// See EvaluationBackend::wait.
  size_t wait(long timeout_ms) override;
  /// The leading jobs finished without error (EvaluationBackend::ready).
  size_t ready() const override;
  /// See EvaluationBackend::cancel.
  void cancel() override;
  /// See EvaluationBackend::set_timing.
  void set_timing(bool on) override;
  /// Summed over the workers.
  EvaluatorTiming timing() const override;
  using EvaluationBackend::evaluate;

 private:
  struct Pool;                 // workers, job queue and synchronisation (thread_backend.cpp)
  std::unique_ptr<Pool> pool_; // the pool
};

/// Appends the wire form of a task to `out` (for backends whose episodes run in another
/// process). Every field travels as its bit pattern: decoding gives a bit-identical value.
void encode(std::string& out, const TaskDef& task);
/// Appends the wire form of a controller (its DOF names and flat postfix genomes).
void encode(std::string& out, const evo::Controller& controller);
/// Appends the wire form of a run record.
void encode(std::string& out, const RunRecord& record);
/// Decodes a whole task (UsageError if truncated, malformed, or the task does not validate).
TaskDef decode_task(std::string_view bytes);
/// Decodes a whole controller (UsageError if truncated or malformed).
evo::Controller decode_controller(std::string_view bytes);
/// Decodes a whole run record (UsageError if truncated or malformed).
RunRecord decode_run_record(std::string_view bytes);

/// What a PopulationEvaluator has done over its life.
struct EvaluationStats {
  size_t evaluated = 0;       ///< individuals asked for
  size_t cache_hits = 0;      ///< answered by a record of the previous call
  size_t duplicate_hits = 0;  ///< answered by an equal controller earlier in the same call
  size_t simulated = 0;       ///< episodes run on the backend
  size_t cached = 0;          ///< records held now for the next call
  /// Wall seconds from the start of each call's jobs until wait() saw the last one finish:
  /// the time episodes could run. What a driver spends outside it is serial (docs/cluster.md).
  double running_seconds = 0.0;
};

/// The evaluation policy of an evolution over a backend: one task; in each call, controllers
/// equal to one of the previous call (elites and clones recur one generation later: found by
/// hash, verified by equality) or to an earlier one of the same call are not simulated again.
/// Only the previous call's records are kept (all 25,000 records of a 500 x 50 run would
/// cost about 700 MB). A call is begin(), wait() in slices, finish(); evaluate() does all three.
class PopulationEvaluator {
 public:
  /// Evaluates on `task` (validated here: UsageError) through `backend` (not null).
  PopulationEvaluator(TaskDef task, std::shared_ptr<EvaluationBackend> backend);
  /// Abandons a call in progress.
  ~PopulationEvaluator();
  /// Not copyable: a call in progress points into it.
  PopulationEvaluator(const PopulationEvaluator&) = delete;
  /// Not copyable.
  PopulationEvaluator& operator=(const PopulationEvaluator&) = delete;
  /// The task every run uses.
  const TaskDef& task() const { return task_; }
  /// The backend.
  EvaluationBackend& backend() { return *backend_; }
  /// Checks the population (UsageError naming the index), resolves each individual to a
  /// cached record, an earlier equal individual or a new job, and starts the jobs. The
  /// controllers must stay alive and unchanged until finish() or cancel().
  void begin(std::span<const evo::Controller* const> population);
  /// The number of episodes this call simulates (its distinct, uncached controllers).
  size_t jobs() const { return jobs_.size(); }
  /// For each job of the call in progress, in the order the backend is given them, the
  /// individual whose controller it runs (the first of equal ones). For profiles (bench/).
  std::vector<size_t> job_individuals() const;
  /// The backend's wait: jobs finished so far (rethrows a job's error once all are done).
  size_t wait(long timeout_ms);
  /// The number of leading individuals of the call whose records are known (cached, or their
  /// job finished: EvaluationBackend::ready), so that a caller can score them while the rest
  /// run. Equals the population size once wait() returned jobs(). Never decreases.
  size_t ready();
  /// The record of individual `i` < ready() of the call in progress: the one finish() returns.
  const RunRecord& record(size_t i) const;
  /// Abandons the call (the cache stays the previous call's).
  void cancel();
  /// After wait() returned jobs(): one record per individual of begin()'s population; the
  /// cache becomes this call's records.
  std::vector<RunRecord> finish();
  /// begin, wait until done, finish.
  std::vector<RunRecord> evaluate(std::span<const evo::Controller* const> population);
  /// Same, on controllers by value.
  std::vector<RunRecord> evaluate(std::span<const evo::Controller> population);
  /// Counters so far.
  EvaluationStats stats() const;

 private:
  void stop_clock();          // adds the running call's time to stats_.running_seconds
  struct Entry {              // one cached run
    evo::Controller controller;
    RunRecord record;
  };
  TaskDef task_;
  std::shared_ptr<EvaluationBackend> backend_;
  std::vector<std::pair<uint64_t, Entry>> cache_;    // sorted by hash: the previous call's records
  // The call in progress.
  bool active_ = false;
  std::vector<const evo::Controller*> population_;
  std::vector<uint64_t> hashes_;                     // per individual
  std::vector<long> cached_;                         // per individual: index into cache_, or -1
  std::vector<long> job_of_;                         // per individual: job index, or -1
  std::vector<const evo::Controller*> jobs_;         // distinct uncached controllers
  std::vector<RunRecord> records_;                   // one per job
  size_t ready_ = 0;                                 // individuals known to ready()
  std::chrono::steady_clock::time_point started_;    // when the call's jobs were started
  bool running_ = false;                             // jobs started and not all seen finished
  EvaluationStats stats_;
};

// ---------------------------------------------------------------------------
// BVH import and export (sim/bvh_reader.cpp, sim/bvh_writer.cpp)
// ---------------------------------------------------------------------------
// Rules, file subset and the limits sidecar format: docs/sim.md, "BVH import and export".

// The BVH data types (BvhChannel, BvhJoint, BvhSkeleton) are above, before the creatures,
// which keep the hierarchy they were built from (CreatureDef::source_skeleton).

/// Reads BVH text. Throws evo::ParseError with `file`, line and column for:
/// an empty file, unknown keywords, missing or unbalanced braces, bad or
/// non-finite numbers, bad channel names, a CHANNELS count that disagrees with
/// the names, duplicate joint names, nesting deeper than 1000, a "Frames:"
/// count exceeding the rows present, a row with too few or too many values,
/// and trailing text. Accepts LF and CRLF line ends, spaces and tabs. Iterative
/// (never recurses on the input's nesting).
BvhSkeleton read_bvh(std::string_view text, const std::string& file = {});
/// Reads a .bvh file (read_file + read_bvh with the path as the file name).
BvhSkeleton read_bvh_file(const std::string& path);

/// Serialises a skeleton as BVH text: tab-indented hierarchy, numbers in the
/// shortest form that reads back to the same double, Frame Time with at least
/// 12 significant digits. read_bvh(write_bvh(s)) == s (names, offsets, motion).
/// Throws evo::UsageError on a non-finite number, an inconsistent hierarchy or
/// a motion array whose size is not frames * channel_count().
std::string write_bvh(const BvhSkeleton& s);

/// The quaternion of BVH Euler angles in degrees: `order` names the three
/// rotation axes in channel order (e.g. "ZXY" for Zrotation Xrotation
/// Yrotation) and R = R_order[0](deg[0]) * R_order[1](deg[1]) * R_order[2](deg[2]),
/// each a right-handed rotation about a parent-frame axis applied to column
/// vectors (the BVH convention). Throws evo::UsageError for a bad order.
Quat bvh_euler_to_quat(std::string_view order, const double deg[3]);
/// The inverse of bvh_euler_to_quat: fills deg[3] with the angles (degrees) in
/// `order`; the middle angle lies in [-90, 90], the others in [-180, 180]. At
/// gimbal lock (middle angle +-90) the third angle is 0. `q` need not be unit.
void bvh_quat_to_euler(const Quat& q, std::string_view order, double deg[3]);

/// Joint limits for building a creature from BVH: the sidecar file's contents.
/// Format (S-expressions, degrees, BVH's sign convention: positive is a
/// right-handed rotation of the child about the parent's axis):
///   (limits (default -30 30)
///     (joint LeftKnee (x 0 120))
///     (joint LeftHip (z -10 30) (x -90 30))
///     (joint LeftCollar))
/// A joint absent from the file gets `default` on every rotation channel; a
/// listed joint gets exactly the axes it lists (the others are locked); an axis
/// given (0 0) is locked. Joint names match BVH names exactly.
struct JointLimits {
  /// One axis range of a listed joint.
  struct Range {
    int axis = 0;               ///< 0 x, 1 y, 2 z
    double lo = 0.0, hi = 0.0;  ///< degrees, lo <= hi, within [-180, 180]
    int line = 0, column = 0;   ///< where the range was written
  };
  /// One (joint NAME RANGE...) form.
  struct Joint {
    std::string name;           ///< BVH joint name
    std::vector<Range> ranges;  ///< in file order, at most one per axis
    int line = 0, column = 0;   ///< where the form starts
  };
  std::vector<Joint> joints;   ///< listed joints, in file order, names unique
  /// One (strength NAME NEWTON-METRES) form: the joint's motor torque limit on every axis,
  /// replacing the one computed from its load.
  struct Strength {
    std::string name;           ///< BVH joint name
    double fmax = 0.0;          ///< N m, in [0, 1e6]
    int line = 0, column = 0;   ///< where the form starts
  };
  std::vector<Strength> strengths;  ///< in file order, names unique
  /// (feet NAME...): the BVH joints whose segments are the feet, replacing the detection
  /// from the rest pose. Empty (and has_feet false) when the form is absent.
  std::vector<std::string> feet;
  bool has_feet = false;       ///< a (feet ...) form was given (it may list no joint: no feet)
  int feet_line = 0, feet_column = 0;  ///< where the (feet ...) form starts
  double default_lo = -30.0;   ///< (default LO HI) in degrees; -30 if absent
  double default_hi = 30.0;    ///< upper default in degrees; 30 if absent
  std::string file;            ///< file name for error messages
  /// The entry for a joint name, or nullptr.
  const Joint* find(std::string_view name) const;
};

/// Reads a limits sidecar (see JointLimits). Throws evo::ParseError with line
/// and column on a bad form, unknown key, axis other than x/y/z, repeated
/// joint or axis, non-numeric or out-of-range degrees, or lo > hi.
JointLimits read_joint_limits(std::string_view text, const std::string& file = {});
/// Reads a limits sidecar file.
JointLimits read_joint_limits_file(const std::string& path);

/// How bvh_to_creature builds boxes (docs/sim.md, "BVH import and export").
struct BvhCreatureOptions {
  std::string name = "bvh";      ///< CreatureDef::name
  double scale = 0.0;            ///< file units to metres; 0: auto (figure height > 10 units: centimetres, 0.01; else 1)
  double thickness_ratio = 0.25; ///< box cross-section as a fraction of its length
  double min_thickness = 0.02;   ///< smallest box extent (m)
  double density = 1000.0;       ///< every box's density (kg/m^3, about a human's)
  double lift = 0.0;             ///< gap between the lowest box corner and y = 0 (m)
  /// Feet: a segment whose joint and lowest end both lie within this fraction of the rest
  /// pose's height above its lowest point is a foot (unless the sidecar lists (feet ...)).
  double foot_tolerance = 0.1;
  double foot_width_ratio = 0.4; ///< a foot box's width as a fraction of its length
  double heel_ratio = 0.25;      ///< a foot box reaches this fraction of its length behind the ankle
  /// Motor torque limit of each joint = strength x the largest gravity torque it can carry
  /// (docs/bvh.md, "Motor strength"); sidecar (strength NAME N) entries override it.
  double strength = 1.0;
};

/// Builds a creature from a skeleton: one box per BVH joint (the segment the
/// joint moves; feet are flat boxes on the ground, CreatureDef::feet lists them;
/// each joint's torque limit follows its load), one ODE joint per non-root BVH joint on its rotation channels
/// (1 free channel: hinge; 2 or 3: universal on the two widest, ties to the
/// earlier channel), named from lower-cased BVH names ("lefthip", DOF
/// "lefthip-z"). Throws evo::ParseError (at the sidecar's line) for a limits
/// entry naming an unknown joint, the root, or an axis the joint has no channel
/// for; evo::UsageError if the result does not validate.
CreatureDef bvh_to_creature(const BvhSkeleton& skeleton, const JointLimits& limits,
                            const BvhCreatureOptions& options = {});
/// Reads both files and builds the creature; the name defaults to the BVH file's stem.
/// An empty `limits_path` means no sidecar (defaults everywhere).
CreatureDef bvh_to_creature_file(const std::string& bvh_path, const std::string& limits_path,
                                 BvhCreatureOptions options = {});

/// The reference clip of `clip` for `c`, a creature built from the same skeleton
/// (bvh_to_creature): per frame, the angle each DOF's joint reads with every body turned as in
/// the frame (its sensors' "(angle L J)" values), and the root body's path, starting where the
/// creature stands (the clip's displacement since its first frame, in metres at the creature's
/// scale). The clip loops after its last frame (ReferenceClip::angle). Its start pose is the
/// first frame as the creature's joints can take it: each DOF at the frame's angle clamped
/// inside the stops (CreatureDef::stop_margin), the root body turned as in the frame, the
/// figure lifted so that its lowest box corner is as high as in the initial pose (a track
/// task starts there; clear start_position and start_orientation to start in the initial
/// pose). Throws evo::UsageError
/// naming the joints if the clip's skeleton differs (joints missing, extra, or with another
/// parent or order), or if the creature was not built from BVH.
ReferenceClip reference_clip(const CreatureDef& c, const BvhSkeleton& clip, const std::string& name);

/// BVH export settings.
struct BvhWriteOptions {
  int stride = 1;                  ///< write frames 0, k, 2k, ... (k >= 1); Frame Time = k * step
  std::string rotation_order = "ZXY"; ///< the three rotation channels of every joint, in order
  double step = 0.0;               ///< simulation step (s); 0: time / step of the frames (WorldDef's default if only frame 0 arrives)
  /// Frames per second of the file (> 0; then stride must be 1), or 0: every stride-th step.
  /// Frame k shows the simulation step nearest to time k / fps (no interpolation: a pose is
  /// at most half a step, 4.5 ms, off its time); Frame Time = 1 / fps; frames up to the run's
  /// last step. E.g. 30 or 24 for a Blender or Houdini scene at that rate.
  double fps = 0.0;
};

/// A FrameSink that records a run and writes it as BVH at end(): ROOT (the
/// creature's root body, at its centre) with Xposition Yposition Zposition and
/// three rotations, every other body a JOINT at its joint anchor with three
/// rotations, an End Site on every leaf, Y up, metres. Rotations are each
/// body's rotation since the initial pose relative to its parent's. A creature
/// built from BVH (CreatureDef::source_skeleton) is written in that file's own
/// hierarchy instead: its joint names, OFFSETs, channels and End Sites, the
/// root joint's position in file units, each joint's rotation in its own
/// channel order, axes without a DOF at 0 (rotation_order is not used; docs/bvh.md,
/// "Export in the source's skeleton"). Non-finite
/// values throw std::runtime_error at frame() or end(), and no file is written.
/// The file is written with evo::write_file_atomic (never partial).
class BvhWriter : public FrameSink {
 public:
  /// Writes to `path` at end(); an empty path keeps the text in memory only.
  explicit BvhWriter(std::string path, BvhWriteOptions options = {});
  /// Builds the hierarchy from the creature's initial pose (UsageError if it is not a tree).
  void begin(const CreatureDef& creature, const SceneDef& scene) override;
  /// Records frame `step` if step % stride == 0; `time` gives the step length.
  void frame(int step, double time, std::span<const BodyTransform> bodies) override;
  /// Writes the file.
  void end(const RunRecord& record) override;
  /// The skeleton and motion recorded so far (complete after end()).
  const BvhSkeleton& skeleton() const { return skel_; }
  /// The BVH text written at end().
  const std::string& text() const { return text_; }

 private:
  /// begin() for a creature with a source_skeleton: that hierarchy, its channels and orders.
  void begin_source(const CreatureDef& creature);
  /// frame() for a creature with a source_skeleton: appends one row in the file's channels.
  void frame_source(std::span<const BodyTransform> bodies);

  std::string path_;             ///< output file ("" for memory only)
  BvhWriteOptions opt_;          ///< stride, rotation order, step
  BvhSkeleton skel_;             ///< hierarchy from begin(), motion from frame()
  std::string text_;             ///< the BVH text, set by end()
  std::vector<int> order_;       ///< BVH joint index -> body index (depth-first from the root)
  std::vector<int> parent_body_; ///< per BVH joint: the parent's body index, -1 for the root
  std::vector<Quat> rest_;       ///< per body: its initial orientation
  bool source_ = false;          ///< writing the creature's source_skeleton (a BVH creature)
  std::vector<std::string> source_order_;   ///< source mode, per joint: Euler order (its rotation channels, then the rest)
  std::vector<unsigned char> source_moved_; ///< source mode, per joint: axes written from the run (bit 0 X, 1 Y, 2 Z)
  Vec3 root_pivot_;              ///< source mode: the root joint minus the root body's centre, initial pose (m)
  double scale_ = 1.0;           ///< source mode: metres per file unit
  double step_length_ = 0.0;     ///< simulation step (s), from options or the first frame after step 0
  int last_step_ = -1;           ///< the last step received (steps must increase)
  bool begun_ = false;           ///< begin() has run
};

/// Replays `controller` on `task` with run_episode and writes the run to `path`
/// as BVH through a BvhWriter; returns the run's record.
RunRecord export_bvh(const TaskDef& task, const evo::Controller& controller, const std::string& path,
                     const BvhWriteOptions& options = {});

}  // namespace evo::sim
