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

/// The lowest Y of any corner of body `b`'s box with its centre at `centre` and turned to
/// `orientation` (world); defined in sim/creature.cpp.
double lowest_corner(const BodyDef& b, Vec3 centre, const Quat& orientation);

}  // namespace evo::sim::detail
