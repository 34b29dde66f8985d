// The hard constraints (thesis 5.2) and episode validation.
#include "sim/constraints.hpp"
#include "sim/checks.hpp"

#include <string>

namespace evo::sim {

namespace {

constexpr detail::DefinitionCheck require{"EpisodeDef"};

}  // namespace

void validate(const EpisodeDef& e) {
  require(e.max_steps >= 0 && e.max_steps <= 100000000, "max_steps must be in [0, 1e8]");
  require(std::isfinite(e.max_height_factor) && e.max_height_factor > 0, "max_height_factor must be positive");
  require(e.inactivity_period >= 1, "inactivity_period must be >= 1");
  require(std::isfinite(e.inactivity_min_move) && e.inactivity_min_move >= 0, "inactivity_min_move must be >= 0");
  require(std::isfinite(e.inactivity_min_move_lengths) && e.inactivity_min_move_lengths >= 0,
          "inactivity_min_move_lengths must be >= 0");
  require(std::isfinite(e.fallen_fraction) && e.fallen_fraction > 0 && e.fallen_fraction <= 1,
          "fallen_fraction must be in (0, 1]");
  require(std::isfinite(e.forward_min) && e.forward_min >= -1 && e.forward_min <= 1, "forward_min must be in [-1, 1]");
  require(std::isfinite(e.horizontal_min) && e.horizontal_min >= -1 && e.horizontal_min <= 1,
          "horizontal_min must be in [-1, 1]");
  // The guard's bounds are capped so that a state it accepts stays far from overflow.
  require(std::isfinite(e.max_abs_position) && e.max_abs_position > 0 && e.max_abs_position <= 1e6,
          "max_abs_position must be in (0, 1e6]");
  require(std::isfinite(e.max_linear_speed) && e.max_linear_speed > 0 && e.max_linear_speed <= 1e6,
          "max_linear_speed must be in (0, 1e6]");
  require(std::isfinite(e.max_angular_speed) && e.max_angular_speed > 0 && e.max_angular_speed <= 1e6,
          "max_angular_speed must be in (0, 1e6]");
  require(e.output_limit > 0 && !std::isnan(e.output_limit), "output_limit must be positive");
  require(std::isfinite(e.wall_seconds) && e.wall_seconds >= 0, "wall_seconds must be finite and >= 0");
}

namespace detail {

ExitReason check_constraints(const EpisodeDef& e, const ConstraintView& s, double last_check[3]) {
  if (e.max_height_on && s.root[1] - s.floor_y > e.max_height_factor * s.standing_height) return ExitReason::MaxHeight;
  if (e.forward_on && s.forward < e.forward_min) return ExitReason::Backwards;
  if (e.horizontal_on && s.up < e.horizontal_min) return ExitReason::Horizontal;
  if (e.fallen_on && (s.root[1] - s.floor_y < e.fallen_fraction * s.standing_height ||
                      (e.fallen_contact_on && s.nonfoot_touched)))
    return ExitReason::Fallen;
  if (e.inactivity_on && s.steps % e.inactivity_period == 0) {
    const double dx = s.root[0] - last_check[0], dy = s.root[1] - last_check[1], dz = s.root[2] - last_check[2];
    last_check[0] = s.root[0];
    last_check[1] = s.root[1];
    last_check[2] = s.root[2];
    if (dx * dx + dy * dy + dz * dz < s.inactivity_min_move * s.inactivity_min_move) return ExitReason::Inactive;
  }
  return ExitReason::Completed;
}

}  // namespace detail

}  // namespace evo::sim
