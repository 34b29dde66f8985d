// sim/creature.hpp: the figure definitions (part of the contract, sim/sim.hpp): BVH skeleton
// data, bodies, joints, DOFs, sensors, reference clips and CreatureDef, plain immutable values.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "sim/vec.hpp"

namespace evo::sim {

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

/// The solid of a body: its collision geom, and what its mass and inertia are computed from.
enum class Shape : uint8_t {
  Box,      ///< a box of extents BodyDef::size (dCreateBox)
  Capsule,  ///< a capsule along the body's local Y: diameter size.x (= size.z), total length
            ///< size.y including both caps (dCreateCapsule, turned from ODE's Z onto Y)
  Sphere,   ///< a sphere of diameter size.x (= size.y = size.z) (dCreateSphere)
};

/// Canonical name of a shape: "box", "capsule" or "sphere".
std::string_view shape_name(Shape s);
/// Inverse of shape_name; false if unknown.
bool find_shape(std::string_view name, Shape* out);

/// A triangle mesh of a solid, for the drawers (the viewer, the glTF export): the surface
/// ODE collides, in the body's own frame (centred on its origin, a capsule along Y).
struct ShapeMesh {
  std::vector<float> position;  ///< x y z per vertex (m)
  std::vector<float> normal;    ///< the unit outward surface normal per vertex
  std::vector<uint16_t> index;  ///< three vertex indices per triangle, counter-clockwise seen from outside
  /// Number of vertices.
  size_t vertices() const { return position.size() / 3; }
};

/// The most segments shape_mesh takes (its indices are 16-bit).
inline constexpr int kMaxShapeSegments = 64;

/// The mesh of `shape` with bounding extents `size` (BodyDef::size's meaning):
/// - a box: 24 vertices, 4 per face with the face's normal, two triangles a face (the flat
///   faces of the solid, drawn as before capsules and spheres existed);
/// - a sphere of diameter size.x, or a capsule (diameter size.x, total length size.y along Y):
///   a latitude-longitude mesh with `segments` vertices around each ring and segments / 4 rings
///   from each pole to the equator, its normals the smooth surface's (a capsule's cylinder
///   the ring's horizontal normals between the two hemispheres' equators, at y = +-(size.y -
///   size.x) / 2); a capsule whose length equals its diameter is the sphere.
/// Throws evo::UsageError for `segments` outside [8, kMaxShapeSegments] or not a multiple of 4,
/// or a size that is not finite and positive.
ShapeMesh shape_mesh(Shape shape, Vec3 size, int segments = 24);

/// One rigid body of a creature.
struct BodyDef {
  std::string name;              ///< unique name, used in sensor names, e.g. "left-forearm"
  /// The solid's bounding extents along the body's x, y, z (m): a box's extents; a capsule's
  /// diameter, total length and diameter; a sphere's diameter three times (see `shape`).
  Vec3 size{1.0, 1.0, 1.0};
  double density = 1.0;          ///< mass per unit volume, used when `mass` is 0
  Vec3 position;                 ///< initial centre in world coordinates (before the scene's offset)
  Quat orientation;              ///< initial orientation in world coordinates
  int parent = -1;               ///< index of the parent body in the hierarchy, -1 for the root
  std::string source_name;       ///< the name in the file the body came from (a BVH joint, "LeftKnee"); empty if none
  Vec3 source_origin;            ///< with source_name: that joint's initial position (like `position`), where exports pivot the body
  /// The segment's far end (world, initial pose) when it is not the box's far end: a BVH End
  /// Site of a foot, whose box is flat. BvhWriter writes it as the End Site of a leaf.
  bool has_tip = false;
  Vec3 tip;                      ///< valid if has_tip
  Shape shape = Shape::Box;      ///< the solid (box, capsule or sphere)
  /// Mass (kg), or 0: density x the solid's volume (a box: size.x * size.y * size.z).
  double mass = 0.0;
  /// The solid's volume (m^3).
  double volume() const;
  /// The body's mass: `mass`, or density x volume().
  double body_mass() const;
};

/// Joint kinds.
enum class JointType : uint8_t {
  Hinge,      ///< one axis (dJointCreateHinge)
  Universal,  ///< two perpendicular axes (dJointCreateUniversal)
  /// Three axes: a ball joint (dJointCreateBall) with an angular motor in Euler mode
  /// (dJointCreateAMotor, dAMotorEuler) that reads the three angles and carries the stops and
  /// motors of each. Axis 0 is fixed to body1, axis 2 to body2, axis 1 is perpendicular to
  /// both; axis 1's angle must stay inside (-pi/2, pi/2), so its stops do (docs/sim.md,
  /// "Ball joints"). The thesis avoided ball joints because their limits misbehaved (4.0.6);
  /// ODE's Euler-mode motor is what gives them per-axis stops.
  Ball,
  Fixed,      ///< no axes: the child is welded to the parent (dJointCreateFixed)
};

/// Canonical name of a joint type: "hinge", "universal", "ball" or "fixed".
std::string_view joint_type_name(JointType t);

/// The most axes a joint has (a ball joint's three).
inline constexpr int kMaxJointAxes = 3;

/// A joint between a parent body (body1) and a child body (body2). Anchor and
/// axes are world coordinates in the initial pose. Angles are ODE's: 0 in the
/// initial pose, positive for a right-handed rotation of body1 relative to body2
/// about the axis (so the child turns left-handed about the axis relative to the parent).
struct JointDef {
  std::string name;                  ///< unique name, used in sensor names, e.g. "left-shoulder"
  JointType type = JointType::Hinge; ///< hinge, universal, ball or fixed
  int body1 = -1;                    ///< parent body index
  int body2 = -1;                    ///< child body index
  Vec3 anchor;                       ///< joint centre (world, initial pose)
  /// Axis 0 (fixed to body1), axis 1 (fixed to body2 for a universal joint; for a ball joint
  /// the middle Euler axis, perpendicular to both) and axis 2 (a ball joint's, fixed to body2).
  Vec3 axis[kMaxJointAxes] = {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}};
  std::string axis_label[kMaxJointAxes] = {"y", "z", "x"}; ///< names of the axes in sensor names: "(angle z left-shoulder)"
  double lo[kMaxJointAxes] = {-0.5, -0.5, -0.5};  ///< lower stop per axis (radians, >= -pi)
  double hi[kMaxJointAxes] = {0.5, 0.5, 0.5};     ///< upper stop per axis (radians, <= pi)
  /// Motor torque limit per axis (N m, dParamFMax); negative: CreatureDef::motor_fmax.
  /// BVH creatures set it from the load the joint carries (docs/bvh.md, "Motor strength").
  double fmax[kMaxJointAxes] = {-1.0, -1.0, -1.0};
  /// Under CreatureDef::Motor::PD: the servo's stiffness (N m / rad) and damping (N m s / rad),
  /// the same on every axis; 0 for either: CreatureDef::pd_kp / pd_kd.
  double kp = 0.0, kd = 0.0;
  /// Number of axes: 1 for a hinge, 2 for a universal joint, 3 for a ball joint, 0 fixed.
  int axes() const {
    return type == JointType::Hinge ? 1 : type == JointType::Universal ? 2 : type == JointType::Ball ? 3 : 0;
  }
};

/// One actuated degree of freedom: one axis of one joint, driven by one genome.
struct DofDef {
  std::string name;  ///< unique name, the controller's DOF name, e.g. "left-shoulder-z"
  int joint = -1;    ///< joint index
  int axis = 0;      ///< which axis of the joint: 0 .. axes() - 1
};

/// What one sensor input reads (docs/sim.md, "Sensors"). Each kind is one case of the
/// episode's sensor read and one rule of CreatureDef::sensors().
enum class SensorKind : uint8_t {
  Time,         ///< "time": seconds since the start (step x WorldDef::step)
  Position,     ///< "(pos AXIS BODY)": a body centre's world coordinate (m)
  Angle,        ///< "(angle LABEL JOINT)": a DOF's joint angle (radians, ODE's)
  FootContact,  ///< "(contact FOOT)": 1 if the foot touched the ground in the last step, else 0
  Pitch,        ///< "(pitch B)": lean of body B's up axis (its local Y) toward world +Z (radians)
  Roll,         ///< "(roll B)": lean of body B's up axis toward world +X (radians)
  Velocity,     ///< "(vel AXIS ROOT)": the root's linear velocity (m/s)
  ComOffset,    ///< "(com AXIS)": centre of mass minus the support point (m)
  ComVelocity,  ///< "(com-vel AXIS)": centre-of-mass velocity minus the support feet's (m/s)
  Phase,        ///< "phase": time / duration of the reference clip, modulo 1
  Reference,    ///< "(ref LABEL JOINT)": the reference clip's angle of a DOF at the current time (radians)
  RefPosition,  ///< "(ref pos AXIS ROOT)": the reference clip's root centre at the current time (m, world, as Position)
  RefPitch,     ///< "(ref pitch ROOT)": the reference clip's root pitch at the current time (radians, as Pitch)
  RefRoll,      ///< "(ref roll ROOT)": the reference clip's root roll at the current time (radians, as Roll)
  Stance,       ///< "(stance)": the latched stance foot, -1 left or +1 right (docs/sim.md, "Gait sensors")
  StateTime,    ///< "(state-time)": seconds since the stance last changed (or since the start)
  Yaw,          ///< "(yaw B)": heading of body B's forward axis (local Z) about world Y, 0 along +Z, positive toward +X (radians)
  ComStance,    ///< "(com-stance x|z)": centre of mass minus the stance ankle, in the heading frame (x left, z forward; m)
  ComStanceVelocity,  ///< "(com-stance-vel x|z)": the centre of mass's velocity in the heading frame (m/s)
  RefVelocity,  ///< "(ref-vel LABEL JOINT)": the reference clip's joint velocity of a DOF at the current time (rad/s)
};

/// One entry of a creature's sensor list: what it reads and its input name.
struct Sensor {
  SensorKind kind = SensorKind::Time;  ///< what it reads
  int index = 0;                       ///< body (Position, FootContact, Pitch, Roll, Yaw), DOF (Angle, Reference); else 0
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
  /// Per frame: the root body's rotation from its initial orientation (world), as the clip
  /// turns it; with `root` and `angles` it poses the whole figure (detail::pose_bodies). Empty
  /// for a clip made before it was recorded (then starts and exports need the first frame).
  std::vector<Quat> root_turn;
  /// A cycle whose last frame is its first one cycle on (DeepMimic's "Loop": "wrap"): the clip
  /// lasts (frames - 1) x frame_time, time goes on from frame 0 after the last frame, and
  /// root_at carries the root forward by cycle_shift each cycle. False: the clip lasts frames
  /// x frame_time, loops from its last frame to its first, and root_at stops at the last frame.
  bool wrap = false;
  /// With `wrap`: how far the root moves per cycle (m, world; DeepMimic's
  /// cKinCharacter::CalcCycleRootDelta, the root joint's last position minus its first).
  Vec3 cycle_shift;
  /// Bodies other than feet that the clip itself puts on the floor (indices, ascending): a
  /// kneel's shin, a hand on the ground. The fallen constraint's contact clause lets them
  /// touch down (docs/sim.md, "Reference clips").
  std::vector<int> grounded;
  /// Whether body `b` is in `grounded`.
  bool is_grounded(int b) const;
  /// The clip's length in seconds: frames x frame_time, or (frames - 1) x frame_time with `wrap`.
  double duration() const { return (wrap && frames > 1 ? frames - 1 : frames) * frame_time; }
  /// Time t as a fraction of the clip, in [0, 1): the clip loops.
  double phase(double t) const;
  /// DOF `dof`'s angle at time t: linear between frames, looping after the last.
  double angle(int dof, double t) const;
  /// DOF `dof`'s velocity at time t (rad/s): the slope of angle() there, (next frame - this
  /// frame) / frame_time of the frame interval holding t (at a frame's time, the interval it
  /// starts); 0 without frames.
  double angle_rate(int dof, double t) const;
  /// The root's position at time t (linear between frames; clamped to the clip's last frame,
  /// or with `wrap` carried forward cycle after cycle).
  Vec3 root_at(double t) const;
  /// The root body's rotation from its initial orientation at time t (normalised linear blend
  /// between frames, looping as angle() does); the identity without root_turn.
  Quat root_turn_at(double t) const;
  /// The root body's up axis at time t: linear between frames, looping as angle() does.
  Vec3 root_up_at(double t) const;
};

/// How a DOF's target angle becomes joint torque (docs/sim.md, "Motors").
enum class Motor : uint8_t {
  /// ODE's velocity motor: dParamVel = motor_gain x (target - angle), at most the joint's FMax
  /// (the thesis's creatures and BVH figures).
  Velocity,
  /// A PD servo, tau = kp (target - angle) - kd rate, at most the joint's FMax, with the
  /// damping implicit: ODE's motor row with dParamVel = (kp / kd) (target - angle) and a
  /// constraint force mixing of 1 / kd, so that the torque is kd times the gap between that
  /// velocity and the joint's rate at the end of the step (stable for any kd and step).
  PD,
};

/// Canonical name of a motor model: "velocity" or "pd".
std::string_view motor_name(Motor m);

/// A creature: bodies, joints, ordered DOFs and motor settings.
/// Motor law (docs/sim.md): each step the DOF's genome value v is read as a
/// target angle in radians, clamped to [lo + stop_margin, hi - stop_margin];
/// under Motor::Velocity the joint's velocity motor gets dParamVel = motor_gain *
/// (target - angle), bounded by dParamFMax = motor_fmax; under Motor::PD see Motor.
struct CreatureDef {
  std::string name = "creature";   ///< name used by controller files: (creature NAME)
  std::vector<BodyDef> bodies;     ///< bodies; the hierarchy is given by BodyDef::parent
  std::vector<JointDef> joints;    ///< joints
  std::vector<DofDef> dofs;        ///< actuated DOFs in controller order
  int root = 0;                    ///< index of the root body (constraints and records use it)
  double motor_gain = 10.0;        ///< velocity motor gain (1/s): speed per radian of error
  double motor_fmax = 20.0;        ///< velocity motor torque limit (N m), dParamFMax, for joints without their own
  double stop_margin = 0.01;       ///< targets stay this far (radians) inside the stops
  Motor motor = Motor::Velocity;   ///< how targets become torques
  double pd_kp = 300.0;            ///< Motor::PD stiffness (N m / rad) of joints without their own kp
  double pd_kd = 30.0;             ///< Motor::PD damping (N m s / rad) of joints without their own kd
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
  /// Offer the gait sensors after those (docs/sim.md, "Gait sensors"): the latched stance foot
  /// and the time since it last changed, every body's world-frame pitch, roll and yaw, the
  /// heading, and the centre of mass and its velocity against the stance ankle in the heading
  /// frame. Needs exactly two feet (the left one: the foot of larger rest X).
  bool gait_sensors = false;
  /// With a reference clip: also offer "(ref-vel L J)" per DOF after the clip's other inputs,
  /// the clip's joint velocity (ReferenceClip::angle_rate). Off by default (the task setting
  /// ref-velocities).
  bool reference_velocities = false;
  /// A reference clip (frames > 0) adds "phase" and "(ref L J)" per DOF after the others.
  ReferenceClip reference;
  /// The hierarchy of the BVH file the creature was built from (bvh_to_creature): joint i,
  /// body i, with its name, OFFSET in file units, CHANNELS and End Site; no motion. BvhWriter
  /// writes this hierarchy (docs/bvh.md, "Export in the source's skeleton"). Empty for every
  /// other creature.
  BvhSkeleton source_skeleton;
  /// Metres per file unit of source_skeleton (0.01 for a file in centimetres); 0 without one.
  double source_scale = 0.0;
  /// The joints of the BVH file that bvh_to_creature folded into their parents
  /// (BvhCreatureOptions::fold), in file order: source_skeleton is the file's hierarchy without
  /// them, and reference_clip folds a clip of the file's full skeleton the same way. Empty for
  /// a figure with nothing folded.
  std::vector<std::string> folded_joints;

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
  /// Total mass: the sum of every body's mass (BodyDef::body_mass).
  double total_mass() const;
  /// Under Motor::PD, joint `joint`'s stiffness: its own kp, else pd_kp.
  double joint_kp(int joint) const;
  /// Under Motor::PD, joint `joint`'s damping: its own kd, else pd_kd.
  double joint_kd(int joint) const;
  /// With two feet: the left foot's body index (the foot of larger rest X: the figure faces
  /// +Z with Y up, so its left is +X), else -1.
  int left_foot() const;
  /// With two feet: the right foot's body index, else -1.
  int right_foot() const;
  /// Index of a body by name, or -1.
  int body_index(std::string_view name) const;
  /// Index of a joint by name, or -1.
  int joint_index(std::string_view name) const;
  /// Index of a DOF by name, or -1.
  int dof_index(std::string_view name) const;
};

/// A sensor group: inputs a creature offers besides time, body positions and joint angles
/// (docs/sim.md, "Sensors"), under the name that the creature form's (sensors GROUP ...) row
/// and a controller file's (sensors GROUP ...) form use. A `task` group is a task setting
/// (`setting`: balance-sensors, ref-velocities): a task switches it on over any figure, and
/// the figure keeps its own name.
struct SensorGroup {
  std::string_view name;    ///< balance, gait or ref-vel
  bool CreatureDef::*flag;  ///< the flag that switches it on
  bool task;                ///< a task setting (true) or chosen with the figure (gait)
};
/// The sensor groups, in input order: balance, gait, ref-vel.
std::span<const SensorGroup> sensor_groups();
/// The names of the groups `c` offers, in sensor_groups() order.
std::vector<std::string> sensor_group_names(const CreatureDef& c);
/// Switches on exactly the groups named in `names` (every other one off); throws
/// evo::UsageError naming the known groups for an unknown or repeated name.
void set_sensor_groups(CreatureDef& c, std::span<const std::string> names);
/// Before the sensors were task settings, a task with the balance sensors renamed its creature
/// NAME+balance, and with the clip's velocities NAME+refvel (.gp files, checkpoints and
/// creature forms of then name it so). The figure such a name stands for: `name` without its
/// "+balance" and "+refvel" parts (after its first character, at the end or before another
/// '+' part), each part's group appended to `*groups`; `name` itself if it has neither.
std::string legacy_figure_name(std::string_view name, std::vector<std::string>* groups);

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

}  // namespace evo::sim
