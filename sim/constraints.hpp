// Internal to sim/: the hard constraints of thesis 5.2 and the health guard.
// Never included outside sim/*.cpp.
#pragma once

#include <cmath>

#include "sim/sim.hpp"

namespace evo::sim::detail {

/// The health guard on one body's state (position, quaternion, linear and
/// angular velocity, as ODE hands them out). Returns Completed when healthy,
/// else NonFinite, OutOfBounds or TooFast.
inline ExitReason body_health(const double* p, const double* q, const double* v, const double* w,
                              const EpisodeDef& e) {
  // Sum first: one non-finite term makes the sum non-finite.
  const double s = p[0] + p[1] + p[2] + q[0] + q[1] + q[2] + q[3] + v[0] + v[1] + v[2] + w[0] + w[1] + w[2];
  if (!std::isfinite(s)) return ExitReason::NonFinite;
  const double lim = e.max_abs_position;
  if (std::fabs(p[0]) > lim || std::fabs(p[1]) > lim || std::fabs(p[2]) > lim) return ExitReason::OutOfBounds;
  const double v2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
  const double w2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
  if (!std::isfinite(v2) || !std::isfinite(w2)) return ExitReason::TooFast;
  if (v2 > e.max_linear_speed * e.max_linear_speed || w2 > e.max_angular_speed * e.max_angular_speed)
    return ExitReason::TooFast;
  return ExitReason::Completed;
}

/// What the constraints look at after a step.
struct ConstraintView {
  int steps;            ///< steps taken so far (>= 1)
  const double* root;   ///< root position
  double floor_y;       ///< height of the surface the creature started on
  double standing_height; ///< CreatureDef::standing_height()
  double inactivity_min_move; ///< the inactivity threshold in metres (EpisodeDef's, or in body lengths)
  bool nonfoot_touched; ///< a body not among CreatureDef::feet touched the plane or a scene box in this step
  double forward;       ///< body Z axis . world Z
  double up;            ///< body Y axis . world Y
  double clip_distance; ///< the root's distance from the reference clip's root (0 without a clip)
};

/// Checks the hard constraints in a fixed order (max height, backwards, horizontal,
/// fallen, off-clip, inactivity), after the scene's endings (SceneDef::endings), which the episode
/// checks first. `last_check` is the root position at the
/// previous inactivity check and is updated at each check. Returns Completed if
/// the run goes on.
ExitReason check_constraints(const EpisodeDef& e, const ConstraintView& s, double last_check[3]);

}  // namespace evo::sim::detail
