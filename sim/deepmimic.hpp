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

}  // namespace evo::sim
