// Internal to sim/: how a controller binds to a creature (sensor layout,
// motor mapping, trace channels). Never included outside sim/*.cpp.
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include "sim/sim.hpp"

namespace evo::sim::detail {

/// Slot of "time" in the input array.
inline constexpr int kTimeSlot = 0;
/// Slot of "(pos AXIS BODY)": 1 + 3 * body + axis.
inline int pos_slot(int body, int axis) { return 1 + 3 * body + axis; }
/// Slot of "(angle L J)" of DOF d.
inline int angle_slot(int bodies, int dof) { return 1 + 3 * bodies + dof; }

/// The motor mapping: a genome value (radians) to a target angle strictly
/// inside the stops [lo + margin, hi - margin]. Non-finite values give the
/// middle of the range (the health guard normally fails such runs first).
inline double target_angle(double value, double lo, double hi, double margin) {
  const double a = lo + margin, b = hi - margin;
  if (!(value == value) || value - value != 0.0) return 0.5 * (a + b);
  return std::clamp(value, a, b);
}

/// What a trace channel reads.
enum class ChannelKind : unsigned char { Input, Output, Target, Up, Forward };

/// A resolved trace channel.
struct Channel {
  ChannelKind kind;
  int index;  ///< input slot (Input) or DOF index (Output, Target)
};

/// Resolves EpisodeDef::trace names; throws evo::UsageError on an unknown one.
std::vector<Channel> resolve_trace(const CreatureDef& c, const std::vector<std::string>& inputs,
                                   const std::vector<std::string>& names);

}  // namespace evo::sim::detail
