// sim/deepmimic.hpp: DeepMimic's character and controller files (part of the contract,
// sim/sim.hpp). DeepMimic (Peng et al. 2018, github.com/xbpeng/DeepMimic) describes a figure in
// JSON: "Skeleton.Joints" (a tree of `none` root, `spherical`, `revolute` and `fixed` joints with
// attach points, limits and torque limits) and "BodyDefs" (one sphere, capsule or box per joint,
// with its mass). docs/deepmimic.md gives the rules; tests/sim/test_deepmimic.cpp checks them.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "sim/creature.hpp"

namespace evo::sim {

/// One PD servo of a DeepMimic controller file ("PDControllers": Name, Kp, Kd).
struct DeepMimicGain {
  std::string name;          ///< the joint's name in the character file
  double kp = 0.0, kd = 0.0; ///< stiffness (N m / rad) and damping (N m s / rad)
  int line = 0, column = 0;  ///< where the entry starts
};

/// Reads the "PDControllers" of a DeepMimic controller file (data/controllers/*_ctrl.txt).
/// Throws evo::ParseError with file, line and column for bad JSON, a missing or non-numeric
/// Name/Kp/Kd, a negative or non-finite gain, or a name given twice.
std::vector<DeepMimicGain> read_deepmimic_gains(std::string_view text, const std::string& file = {});
/// Reads a controller file (read_file + read_deepmimic_gains).
std::vector<DeepMimicGain> read_deepmimic_gains_file(const std::string& path);

/// How deepmimic_to_creature builds the figure.
struct DeepMimicOptions {
  std::string name = "deepmimic";  ///< CreatureDef::name
  /// PD gains by joint name (read_deepmimic_gains); a joint without an entry, or with kd 0,
  /// gets CreatureDef::pd_kp / pd_kd. A name that is not a joint of the file is an error.
  std::vector<DeepMimicGain> gains;
  /// Feet: the bodies whose lowest point at rest lies within this many metres of the figure's
  /// lowest point (the humanoid's two foot boxes).
  double foot_tolerance = 0.02;
  double lift = 0.0;               ///< gap between the lowest point at rest and y = 0 (m)
};

/// Reads a DeepMimic character file and builds its creature, turned to evomotion's frame: the
/// file's figure faces +X with Y up; evomotion's faces +Z with Y up (the file's X becomes Z,
/// its Z becomes -X), resting with its lowest point on y = 0 (plus DeepMimicOptions::lift).
/// - every joint of the file is a body (named as the joint: "right_hip" is the thigh) with
///   the shape of its BodyDef (sphere: Param0 the diameter; capsule along Y: Param0 the
///   diameter, Param1 the length between the caps' centres; box: Param0..2 the extents) and
///   its Mass;
/// - every joint but the root becomes a JointDef between its parent's body and its own:
///   `spherical` a ball joint with DOFs "NAME-x" (about the lateral axis), "NAME-y" (about the
///   vertical) and "NAME-z" (about the forward), `revolute` a hinge "NAME-x" (DeepMimic turns
///   revolute joints about their Z, evomotion's lateral axis), `fixed` a fixed joint. Axes are
///   chosen so that each DOF's angle equals DeepMimic's rotation about the same axis, so the
///   file's LimLow/LimHigh are the stops as they stand (a spherical joint's Y range is cut to
///   (-1.56, 1.56), inside the Euler angles' domain) and TorqueLim each axis's FMax;
/// - the motor model is Motor::PD with the gains of `options`; the feet are found as
///   DeepMimicOptions::foot_tolerance says.
/// Throws evo::ParseError naming the file, line and column for bad JSON, a missing or
/// mistyped field, an unknown joint type or shape (planar and prismatic joints are not
/// supported), a parent that does not come before its child, a BodyDef count or ID that does
/// not match the joints, a non-positive size or mass, inverted limits, a non-zero AttachTheta
/// (turned joint or body frames are not supported), or a gain naming an unknown joint; and
/// evo::UsageError if the result does not validate.
CreatureDef read_deepmimic_character(std::string_view text, const std::string& file = {},
                                     const DeepMimicOptions& options = {});
/// Reads a character file (read_file + read_deepmimic_character with the path as the file
/// name); the name defaults to the file's stem when options.name is "deepmimic".
CreatureDef read_deepmimic_character_file(const std::string& path, DeepMimicOptions options = {});

/// Reads a DeepMimic motion file (JSON: {"Loop": "wrap" or "none", "Frames": [[...], ...]})
/// into a reference clip for `c`, the creature read_deepmimic_character built from the
/// character file the motion was made for (body i is the file's joint i). Each frame is
/// [duration, root position x y z, root quaternion w x y z, then per joint after the root in
/// the character file's order: a spherical joint's quaternion w x y z (its rotation relative to
/// its parent), a revolute joint's angle, nothing for a fixed joint]; the shipped humanoid's
/// frames have 44 values. Turned into evomotion's frame as the character is (a vector (x, y, z)
/// becomes (-z, y, x), a quaternion's vector part likewise), each frame poses every body, and
/// the clip keeps, per frame:
/// - each DOF's angle as run_episode's sensors read that pose (detail::posed_dof_angles: a
///   revolute joint's angle is the file's; a spherical joint's three are the Euler angles of
///   ODE's motor, so that detail::pose_bodies of them poses the figure as the file does);
/// - the root body's centre: the file's root joint carried to the body's centre, shifted
///   horizontally so that frame 0 lies above where the creature stands, heights as in the file
///   (DeepMimic's floor is y = 0, as evomotion's); its up axis; its rotation (root_turn);
/// and the bodies other than feet that the clip puts on the floor, as reference_clip() does.
/// The frame time is the frames' duration, which must be the same (within 1e-6 s) for every
/// frame but the last (whose duration DeepMimic ignores). "Loop": "wrap" (ReferenceClip::wrap)
/// keeps every frame, the last ending the cycle, and carries the root forward each cycle by the
/// root joint's last position minus its first (cycle_shift, as DeepMimic does); "none" or no "Loop" keeps them as a BVH clip
/// is kept (loops from the last frame to the first). Quaternions whose norm is within 0.01 of
/// 1 are normalised. The start pose is frame 0's as the joints can take it (detail::start_at).
/// Throws evo::ParseError naming the file, line and column for bad JSON (NaN included), a
/// missing or mistyped member, an unknown "Loop", no frames, a frame of the wrong width for the
/// figure (naming the width it needs), a non-number, a duration that is not positive or differs
/// from the first's, a root position outside 1e4 m, or a quaternion further from unit norm;
/// evo::UsageError if `c` is not a DeepMimic figure (body i + 1 the child of joint i).
ReferenceClip read_deepmimic_motion(std::string_view text, const CreatureDef& c, const std::string& file = {},
                                    const std::string& name = {});
/// Reads a motion file (read_file + read_deepmimic_motion), the clip named after the file's stem.
ReferenceClip read_deepmimic_motion_file(const std::string& path, const CreatureDef& c);

/// The number of values in one frame of a DeepMimic motion file for `c` (44 for the humanoid).
int deepmimic_frame_width(const CreatureDef& c);

}  // namespace evo::sim
