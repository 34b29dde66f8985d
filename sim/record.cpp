// Run records: exit-reason names and bitwise comparison of records.
#include <array>
#include <cstring>

#include "sim/sim.hpp"

namespace evo::sim {

namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

/// The exit reasons in enum order with their canonical names (what records, files and
/// Scheme symbols spell): one row per reason.
struct ExitName {
  ExitReason reason;
  std::string_view name;
};
constexpr std::array<ExitName, 15> kExitNames = {{
    {ExitReason::Completed, "completed"},
    {ExitReason::MaxHeight, "max-height"},
    {ExitReason::Inactive, "inactive"},
    {ExitReason::Backwards, "backwards"},
    {ExitReason::Horizontal, "horizontal"},
    {ExitReason::GroundContact, "ground-contact"},
    {ExitReason::BadOutput, "bad-output"},
    {ExitReason::NonFinite, "non-finite"},
    {ExitReason::OutOfBounds, "out-of-bounds"},
    {ExitReason::TooFast, "too-fast"},
    {ExitReason::Crossed, "crossed"},
    {ExitReason::OutOfTime, "out-of-time"},
    {ExitReason::Interrupted, "interrupted"},
    {ExitReason::Fallen, "fallen"},
    {ExitReason::OffClip, "off-clip"},
}};

constexpr bool in_enum_order() {
  for (size_t i = 0; i < kExitNames.size(); ++i)
    if (static_cast<size_t>(kExitNames[i].reason) != i) return false;
  return true;
}
static_assert(in_enum_order(), "kExitNames lists every exit reason once, in enum order");
static_assert(static_cast<size_t>(ExitReason::OffClip) + 1 == kExitNames.size(), "a new exit reason needs a row");

constexpr std::array<ExitReason, kExitNames.size()> reasons() {
  std::array<ExitReason, kExitNames.size()> out{};
  for (size_t i = 0; i < kExitNames.size(); ++i) out[i] = kExitNames[i].reason;
  return out;
}
constexpr std::array<ExitReason, kExitNames.size()> kReasons = reasons();

}  // namespace

bool Vec3::operator==(const Vec3& o) const { return same_bits(x, o.x) && same_bits(y, o.y) && same_bits(z, o.z); }

bool Quat::operator==(const Quat& o) const {
  return same_bits(w, o.w) && same_bits(x, o.x) && same_bits(y, o.y) && same_bits(z, o.z);
}

std::string_view exit_reason_name(ExitReason r) {
  const size_t i = static_cast<size_t>(r);
  return i < kExitNames.size() ? kExitNames[i].name : "unknown";
}

bool find_exit_reason(std::string_view name, ExitReason* out) {
  for (const ExitName& e : kExitNames) {
    if (e.name == name) {
      if (out) *out = e.reason;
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
         final_pos == o.final_pos && max_pos == o.max_pos && min_pos == o.min_pos && mean_pos == o.mean_pos &&
         same_bits(heading_change, o.heading_change) &&
         same_bits(min_forward, o.min_forward) && same_bits(min_up, o.min_up) && same_bits(energy, o.energy) &&
         ground_contacts == o.ground_contacts && same_bits(final_target_distance, o.final_target_distance) &&
         same_bits(min_target_distance, o.min_target_distance) && trajectory_hash == o.trajectory_hash &&
         traces == o.traces && same_bits(pose_error, o.pose_error) && same_bits(root_error, o.root_error) && reference_final_pos == o.reference_final_pos &&
         landing_step == o.landing_step && same_bits(max_y_after_landing, o.max_y_after_landing) &&
         same_bits(max_heading, o.max_heading) && touchdowns == o.touchdowns && starts == o.starts;
}

}  // namespace evo::sim
