// Run records: exit-reason names and bitwise comparison of records.
#include <array>
#include <cstring>

#include "sim/sim.hpp"

namespace evo::sim {

namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

constexpr std::array<ExitReason, 14> kReasons = {
    ExitReason::Completed, ExitReason::MaxHeight,   ExitReason::Inactive,  ExitReason::Backwards,
    ExitReason::Horizontal, ExitReason::GroundContact, ExitReason::BadOutput, ExitReason::NonFinite,
    ExitReason::OutOfBounds, ExitReason::TooFast, ExitReason::Crossed, ExitReason::OutOfTime,
    ExitReason::Interrupted, ExitReason::Fallen,
};

}  // namespace

bool Vec3::operator==(const Vec3& o) const { return same_bits(x, o.x) && same_bits(y, o.y) && same_bits(z, o.z); }

bool Quat::operator==(const Quat& o) const {
  return same_bits(w, o.w) && same_bits(x, o.x) && same_bits(y, o.y) && same_bits(z, o.z);
}

std::string_view exit_reason_name(ExitReason r) {
  switch (r) {
    case ExitReason::Completed: return "completed";
    case ExitReason::MaxHeight: return "max-height";
    case ExitReason::Inactive: return "inactive";
    case ExitReason::Backwards: return "backwards";
    case ExitReason::Horizontal: return "horizontal";
    case ExitReason::GroundContact: return "ground-contact";
    case ExitReason::BadOutput: return "bad-output";
    case ExitReason::NonFinite: return "non-finite";
    case ExitReason::OutOfBounds: return "out-of-bounds";
    case ExitReason::TooFast: return "too-fast";
    case ExitReason::Crossed: return "crossed";
    case ExitReason::OutOfTime: return "out-of-time";
    case ExitReason::Interrupted: return "interrupted";
    case ExitReason::Fallen: return "fallen";
  }
  return "unknown";
}

bool find_exit_reason(std::string_view name, ExitReason* out) {
  for (ExitReason r : kReasons) {
    if (exit_reason_name(r) == name) {
      if (out) *out = r;
      return true;
    }
  }
  return false;
}

std::span<const ExitReason> exit_reasons() { return kReasons; }

bool Trace::operator==(const Trace& o) const {
  if (name != o.name || values.size() != o.values.size()) return false;
  return values.empty() || std::memcmp(values.data(), o.values.data(), values.size() * sizeof(double)) == 0;
}

bool RunRecord::operator==(const RunRecord& o) const {
  return steps == o.steps && exit == o.exit && failed == o.failed && start_pos == o.start_pos &&
         final_pos == o.final_pos && max_pos == o.max_pos && min_pos == o.min_pos &&
         same_bits(min_forward, o.min_forward) && same_bits(min_up, o.min_up) && same_bits(energy, o.energy) &&
         ground_contacts == o.ground_contacts && same_bits(final_target_distance, o.final_target_distance) &&
         same_bits(min_target_distance, o.min_target_distance) && trajectory_hash == o.trajectory_hash &&
         traces == o.traces && same_bits(pose_error, o.pose_error) && reference_final_pos == o.reference_final_pos;
}

}  // namespace evo::sim
