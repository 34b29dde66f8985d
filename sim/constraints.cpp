// The hard constraints (thesis 5.2) and episode validation.
#include "sim/constraints.hpp"
#include "sim/checks.hpp"

#include <cmath>
#include <string>

namespace evo::sim {

namespace {

constexpr detail::DefinitionCheck require{"EpisodeDef"};

// splitmix64: the push directions' generator (a pure function of seed and push number).
uint64_t splitmix(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

}  // namespace

Vec3 EpisodeDef::push_at(int step, double dt) const {
  if (!(push_force > 0)) return {};
  const double t = step * dt;
  const long n = static_cast<long>(std::floor(t / push_interval));  // pushes started by time t
  if (n < 1 || t - n * push_interval >= push_duration) return {};
  const uint64_t r = splitmix(push_seed * 0x100000001B3ull + static_cast<uint64_t>(n));
  const double angle = static_cast<double>(r >> 11) * 0x1.0p-53 * 2.0 * 3.14159265358979323846;
  return {push_force * std::cos(angle), 0.0, push_force * std::sin(angle)};
}

void validate(const EpisodeDef& e) {
  require(std::isfinite(e.push_force) && e.push_force >= 0 && e.push_force <= 1e5, "push_force must be in [0, 1e5] N");
  require(std::isfinite(e.push_interval) && e.push_interval > 0 && e.push_interval <= 1e4,
          "push_interval must be in (0, 1e4] s");
  require(std::isfinite(e.push_duration) && e.push_duration > 0 && e.push_duration < e.push_interval,
          "push_duration must be positive and shorter than push_interval");
  require(e.max_steps >= 1 && e.max_steps <= 100000000, "max_steps must be in [1, 1e8]");
  require(e.push_seed <= 2147483647u, "push_seed must be in [0, 2147483647]");
  require(std::isfinite(e.max_height_factor) && e.max_height_factor > 0, "max_height_factor must be positive");
  require(e.inactivity_period >= 1, "inactivity_period must be >= 1");
  require(std::isfinite(e.inactivity_min_move) && e.inactivity_min_move >= 0, "inactivity_min_move must be >= 0");
  require(std::isfinite(e.inactivity_min_move_lengths) && e.inactivity_min_move_lengths >= 0,
          "inactivity_min_move_lengths must be >= 0");
  require(std::isfinite(e.fallen_fraction) && e.fallen_fraction > 0 && e.fallen_fraction <= 1,
          "fallen_fraction must be in (0, 1]");
  require(std::isfinite(e.off_clip_distance) && e.off_clip_distance > 0 && e.off_clip_distance <= 1e4,
          "off_clip_distance must be in (0, 1e4]");
  require(std::isfinite(e.clip_start) && e.clip_start >= 0 && e.clip_start <= 1e6, "clip_start must be in [0, 1e6] s");
  require(e.starts >= 1 && e.starts <= 1000, "starts must be in [1, 1000]");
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
  require(e.gait_first_stance == -1 || e.gait_first_stance == 1, "gait_first_stance must be -1 (left) or 1 (right)");
  require(std::isfinite(e.gait_dwell) && e.gait_dwell >= 0 && e.gait_dwell <= 100, "gait_dwell must be in [0, 100] s");
  require(std::isfinite(e.gait_timeout) && e.gait_timeout > e.gait_dwell && e.gait_timeout <= 1000,
          "gait_timeout must be longer than gait_dwell and at most 1000 s");
  require(e.control == EpisodeDef::Control::Joint || e.control == EpisodeDef::Control::Simbicon ||
              e.control == EpisodeDef::Control::Residual,
          "unknown control mode");
  require(std::isfinite(e.simbicon_torso_kp) && e.simbicon_torso_kp >= 0 && e.simbicon_torso_kp <= 1e6,
          "simbicon_torso_kp must be in [0, 1e6]");
  require(std::isfinite(e.simbicon_torso_kd) && e.simbicon_torso_kd >= 0 && e.simbicon_torso_kd <= 1e6,
          "simbicon_torso_kd must be in [0, 1e6]");
}

namespace detail {

ExitReason check_constraints(const EpisodeDef& e, const ConstraintView& s, double last_check[3]) {
  if (e.max_height_on && s.root[1] - s.floor_y > e.max_height_factor * s.standing_height) return ExitReason::MaxHeight;
  if (e.forward_on && s.forward < e.forward_min) return ExitReason::Backwards;
  if (e.horizontal_on && s.up < e.horizontal_min) return ExitReason::Horizontal;
  if (e.fallen_on && (s.root[1] - s.floor_y < e.fallen_fraction * s.standing_height ||
                      (e.fallen_contact_on && s.nonfoot_touched)))
    return ExitReason::Fallen;
  if (e.off_clip_on && s.clip_distance > e.off_clip_distance) return ExitReason::OffClip;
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
