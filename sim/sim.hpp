// evomotion sim: the simulator layer on ODE.
//
// The contract of the sim layer. Definitions (WorldDef, CreatureDef, SceneDef,
// EpisodeDef) are plain immutable descriptions with documented defaults; all
// mutable physics state lives inside run_episode and never escapes (in the
// style of MuJoCo's mjModel/mjData). sim links interp and ODE only: no Guile,
// no GL. See docs/sim.md for the derivations, thresholds and determinism rules.
//
// The definitions are in parts this header includes: sim/vec.hpp (Vec3, Quat),
// sim/creature.hpp (bodies, joints, DOFs, sensors, clips, CreatureDef), sim/deepmimic.hpp
// (DeepMimic's character files), sim/model.hpp (WorldDef, SceneDef, EpisodeDef, TaskDef),
// sim/record.hpp (exit reasons, RunRecord) and sim/spec.hpp (the definitions as data: every
// field a row with its Datum form, the task settings).
// This file is the engine's API: frames, running, the wire form, BVH I/O; evaluation (the
// backends and the population evaluator) is sim/evaluation.hpp, which it includes.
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
#include "sim/creature.hpp"
#include "sim/deepmimic.hpp"
#include "sim/model.hpp"
#include "sim/record.hpp"
#include "sim/spec.hpp"
#include "sim/vec.hpp"

namespace evo::sim {

// ---------------------------------------------------------------------------
// ODE diagnostics
// ---------------------------------------------------------------------------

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
    Vec3 size;         ///< dGeomBoxGetLengths (a capsule's or sphere's BodyDef::size)
  };
  /// One joint as built.
  struct Joint {
    std::string name;    ///< JointDef::name
    JointType type;      ///< from dJointGetType
    Vec3 anchor;         ///< dJointGet*Anchor
    Vec3 axis[kMaxJointAxes];  ///< dJointGet*Axis / Axis1, Axis2 / dJointGetAMotorAxis (world)
    double lo[kMaxJointAxes], hi[kMaxJointAxes];  ///< dParamLoStop/HiStop (and 2, 3)
    double fmax[kMaxJointAxes];  ///< dParamFMax (and 2, 3)
    double angle[kMaxJointAxes]; ///< current angles (0 in the initial pose)
  };
  std::vector<Body> bodies;    ///< in CreatureDef order
  std::vector<Joint> joints;   ///< in CreatureDef order
  int environment_geoms = 0;   ///< plane, plus the beam in the beam scene
};

/// Builds the world for (world, creature, scene) without stepping it and reports what ODE holds.
BuildReport inspect_build(const WorldDef& world, const CreatureDef& creature, const SceneDef& scene);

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

/// The body segment a BVH joint moves, as the anthropometric rules class it (docs/bvh.md,
/// "Mass and strength rules"): matched by the joint's name, else by its place in the tree.
enum class SegmentClass : uint8_t {
  Trunk,     ///< the root (pelvis), spine and chest segments, and anything not matched below
  Clavicle,  ///< a collar bone ("collar", "clavicle"; a "shoulder" with an "arm" below it)
  Head,      ///< head and neck
  UpperArm,  ///< "shoulder" (with no "arm" below it), "arm", "upperarm"
  Forearm,   ///< "forearm", "elbow", "lowerarm"
  Hand,      ///< "hand", "wrist" and the fingers
  Thigh,     ///< "hip" (not "hips"), "upleg", "thigh"
  Shank,     ///< "knee", "shin", "calf", "leg"
  Foot,      ///< "ankle", "foot", "heel", "toe"
};
/// Number of SegmentClass values.
inline constexpr int kSegmentClasses = 9;
/// "trunk", "clavicle", "head", "upper-arm", "forearm", "hand", "thigh", "shank", "foot".
std::string_view segment_class_name(SegmentClass c);

/// One row of the anthropometric table (docs/bvh.md, "Mass and strength rules").
struct SegmentClassRow {
  SegmentClass cls;
  /// de Leva (1996), Table 4, males: the segment's mass as a percentage of body mass (the
  /// trunk's 43.46 includes the clavicles, the head's 6.94 the neck; clavicles have 0 of
  /// their own). Per segment: a figure has two thighs, each 14.16.
  double mass_percent;
  /// DeepMimic's humanoid3d.txt TorqueLim (N m) of the joint moving this segment, on its
  /// 45 kg figure: the torque rule's anchor (a wrist is fixed there: the elbow's 60; a
  /// clavicle the shoulder's 100). The rule's N m per kg is this / 45.
  double deepmimic_torque;
};
/// The table, one row per SegmentClass in enum order.
extern const SegmentClassRow kSegmentClassTable[kSegmentClasses];
/// DeepMimic's humanoid's body mass (kg), the torque table's denominator.
inline constexpr double kDeepMimicBodyMass = 45.0;

/// The class of each joint's segment (by joint index): by name (lower-cased, the first rule
/// of SegmentClass's list that matches, toes and hands before legs and arms), else its
/// parent's class if that is not the trunk (a finger under a hand), else the trunk; the root
/// is the trunk.
std::vector<SegmentClass> bvh_segment_classes(const BvhSkeleton& skeleton);

/// How bvh_to_creature sets the bodies' masses.
enum class BvhMassRule : uint8_t {
  Volume,  ///< density x box volume (the default, and every creature before the option)
  DeLeva,  ///< de Leva's segment fractions of BvhCreatureOptions::body_mass
};
/// How bvh_to_creature sets the motors' torque limits.
enum class BvhTorqueRule : uint8_t {
  Load,   ///< strength x the largest gravity torque the joint carries (the default)
  PerKg,  ///< strength x the segment class's DeepMimic torque per kg x the figure's mass
};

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
  /// The masses: the volume rule, or de Leva's fractions (docs/bvh.md, "Mass and strength
  /// rules"): each connected run of segments of one class (a thigh; a hand with its fingers;
  /// the trunk with its clavicles) gets its class's percentage of body_mass, shared among its
  /// boxes by volume; percentages are scaled to sum to 100 over the runs the figure has.
  BvhMassRule mass_rule = BvhMassRule::Volume;
  /// Body mass (kg) under BvhMassRule::DeLeva; 0: the volume rule's total, so only the
  /// distribution changes. Must be 0 under BvhMassRule::Volume.
  double body_mass = 0.0;
  /// The torque limits: the load rule (`strength` x gravity torque) or the per-kg rule.
  BvhTorqueRule torque_rule = BvhTorqueRule::Load;
  /// A joint with three free rotation channels becomes a ball joint with three DOFs (hip yaw
  /// and ankle roll too) instead of a universal joint on the two widest (docs/bvh.md, "Ball
  /// joints").
  bool ball_joints = false;
  /// Joints to fold into their parents (docs/bvh.md, "Folding joints"): glob patterns on the
  /// BVH joint names (`*` any run of characters, `?` one character, `[abc]`, `[a-z]`, `[!a]`
  /// one of a set, `\\` quotes the next character; case-sensitive, matching the whole name).
  /// A joint any pattern matches loses its body, joint and DOFs: its segment's box, with its
  /// mass, becomes rigidly part of the nearest unfolded ancestor's body (fixed at the rest
  /// pose), and its children hang from that body. Empty: nothing folded.
  std::vector<std::string> fold;
};

/// Builds a creature from a skeleton: one box per BVH joint (the segment the
/// joint moves; feet are flat boxes on the ground, CreatureDef::feet lists them;
/// each joint's torque limit follows its load, or its class with BvhTorqueRule::PerKg), one
/// ODE joint per non-root BVH joint on its rotation channels
/// (1 free channel: hinge; 2 or 3: universal on the two widest, ties to the
/// earlier channel; 3 with BvhCreatureOptions::ball_joints: a ball joint), named from lower-cased BVH names ("lefthip", DOF
/// "lefthip-z"). Throws evo::ParseError (at the sidecar's line) for a limits
/// entry naming an unknown joint, the root, or an axis the joint has no channel
/// for; evo::UsageError if the result does not validate.
CreatureDef bvh_to_creature(const BvhSkeleton& skeleton, const JointLimits& limits,
                            const BvhCreatureOptions& options = {});
/// Reads both files and builds the creature; the name defaults to the BVH file's stem.
/// An empty `limits_path` means no sidecar (defaults everywhere).
CreatureDef bvh_to_creature_file(const std::string& bvh_path, const std::string& limits_path,
                                 BvhCreatureOptions options = {});

/// Whether the glob `pattern` (BvhCreatureOptions::fold's syntax) matches the whole of `name`.
/// Throws evo::UsageError naming `who` for a bad pattern (empty, an unclosed `[`, an empty
/// set, a trailing `\\`).
bool bvh_glob_match(std::string_view pattern, std::string_view name, std::string_view who = "bvh_to_creature");
/// The joints of `skeleton` the fold patterns match, in file order. Throws evo::UsageError
/// naming `who` for a bad pattern, a pattern that matches no joint, or one that matches the
/// ROOT (which cannot be folded).
std::vector<std::string> bvh_fold_matches(const BvhSkeleton& skeleton, const std::vector<std::string>& patterns,
                                          std::string_view who = "bvh_to_creature");
/// `skeleton` without the joints named in `folded` (exact names, none the ROOT): each one's
/// children take its parent, their OFFSETs the sum along the removed path (the rest pose), and
/// its channels leave every motion row, so each remaining joint keeps its own channels'
/// values. A remaining joint left with no children and no End Site gets one at its single
/// folded child's OFFSET, if it had one child. Throws evo::UsageError naming `who` if a name
/// is not a joint of the skeleton, or is the ROOT.
BvhSkeleton fold_bvh_skeleton(const BvhSkeleton& skeleton, const std::vector<std::string>& folded,
                              std::string_view who = "fold_bvh_skeleton");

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

/// Plays the reference clip of `task`'s creature into `sink` without simulating: the frames a
/// run of task.episode.max_steps steps gives (step k at time k x task.world.step, k = 0 ..
/// max_steps), each body where the clip puts it at that time (ReferenceClip::angle, root_at and
/// root_turn_at through detail::pose_bodies, not clamped to the stops: the clip as it is, its
/// root path carried forward if it wraps), plus the scene's creature_offset. The record has
/// max_steps steps, the root's start and final positions, and the clip's final root; its
/// trajectory hash is 0. Throws evo::UsageError without a clip or without root turns, and for
/// a scene that drops, moves or turns the creature at its start.
RunRecord play_clip(const TaskDef& task, FrameSink* sink);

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

// Evaluation (backends, the population evaluator) is a part of this API of its own.
#include "sim/evaluation.hpp"
