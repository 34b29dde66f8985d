// Internal to sim/: how a controller binds to a creature (motor mapping, trace
// channels). The sensor layout is CreatureDef::sensors(), and nowhere else. Never included outside sim/*.cpp.
#pragma once

#include <algorithm>
#include <span>
#include <string>
#include <vector>

#include "sim/sim.hpp"

namespace evo::sim::detail {

/// The motor mapping: a genome value (radians) to a target angle strictly
/// inside the stops [lo + margin, hi - margin]. Non-finite values give the
/// middle of the range (the health guard normally fails such runs first).
inline double target_angle(double value, double lo, double hi, double margin) {
  const double a = lo + margin, b = hi - margin;
  if (!(value == value) || value - value != 0.0) return 0.5 * (a + b);
  return std::clamp(value, a, b);
}

/// What a trace channel reads.
enum class ChannelKind : unsigned char { Input, Output, Target, Up, Forward, Torque };

/// A resolved trace channel.
struct Channel {
  ChannelKind kind;
  int index;  ///< input slot (Input), DOF index (Output, Target), or 0..8 (Torque: torso, swing hip, stance hip; x y z)
};

/// Resolves EpisodeDef::trace names; throws evo::UsageError on an unknown one. `simbicon`: the
/// run is under EpisodeDef::Control::Simbicon, whose torques "(torque torso|swing-hip|stance-hip
/// x|y|z)" may then be traced.
std::vector<Channel> resolve_trace(const CreatureDef& c, const std::vector<std::string>& inputs,
                                   const std::vector<std::string>& names, bool simbicon = false);

/// Each DOF's joint angle, as run_episode's sensors read it, with the creature's bodies
/// turned to `orientations` (bodies.size() per pose, poses one after another): one row of
/// dofs.size() angles per pose. Builds one ODE world (sim/episode.cpp).
std::vector<double> posed_dof_angles(const CreatureDef& c, std::span<const Quat> orientations);

/// The figure posed by joint angles: each body's centre and orientation (world, before the
/// scene's offset) with the root body's centre at `root_centre`, turned by `root_turn` from its
/// initial orientation, and DOF d at angles[d] (ODE's angle, what the sensors read). Each joint
/// turns its child by minus each axis's angle about that axis (world, initial pose), axis 0
/// outermost: a hinge R(a0, -t0), a universal joint R(a0, -t0) R(a1, -t1), a ball joint
/// R(a0, -t0) R(a1, -t1) R(a2, -t2), the pose whose Euler angles ODE's motor reads back as
/// (t0, t1, t2) (tests/sim/test_deepmimic_motion.cpp). Axes without a DOF stay at 0. `clamp`:
/// each angle first taken inside its stops as the motors' targets are (target_angle). The
/// orientations are unit up to rounding (not renormalised).
void pose_bodies(const CreatureDef& c, Vec3 root_centre, const Quat& root_turn, const double* angles, bool clamp,
                 std::vector<Vec3>& centre, std::vector<Quat>& orientation);

/// The clip's state at time t for a start there: each body's centre and orientation in the
/// clip's pose at t (ReferenceClip::angle, root_at, root_turn_at) as the creature's joints can
/// take it (clamped inside the stops), lifted so that its lowest box corner is as high as the
/// initial pose's; and, if asked for, each body's linear and angular velocity (world, m/s and
/// rad/s) in the clip as it is (not clamped), by central differences over +-1 ms (forward at
/// t < 1 ms).
void start_state(const CreatureDef& c, const ReferenceClip& clip, double t, std::vector<Vec3>& position,
                 std::vector<Quat>& orientation, std::vector<Vec3>* linear, std::vector<Vec3>* angular);

/// Sets clip.start_position and start_orientation to the clip's pose at time t (angle(),
/// root_at(), root_turn_at()) as the creature's joints can take it (clamped inside the stops),
/// lifted so that its lowest box corner is as high as the initial pose's (docs/sim.md,
/// "Reference clips"). `clip` is c's reference clip or one made for c.
void start_at(const CreatureDef& c, ReferenceClip& clip, double t);

/// The lowest Y of any corner of body `b`'s box with its centre at `centre` and turned to
/// `orientation` (world); defined in sim/creature.cpp.
double lowest_corner(const BodyDef& b, Vec3 centre, const Quat& orientation);

}  // namespace evo::sim::detail
