// sim/record.hpp: what a run produces (part of the contract, sim/sim.hpp): exit reasons,
// traces and the RunRecord, a pure function of (task, controller).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "sim/vec.hpp"

namespace evo::sim {

// ---------------------------------------------------------------------------
// Results
// ---------------------------------------------------------------------------

/// Why a run ended.
enum class ExitReason : uint8_t {
  Completed,      ///< ran max_steps
  MaxHeight,      ///< root above max_height_factor * body height
  Inactive,       ///< moved less than inactivity_min_move in a period
  Backwards,      ///< forward direction below forward_min
  Horizontal,     ///< up direction below horizontal_min
  GroundContact,  ///< a Touch ending (beam scene: touched the plane)
  BadOutput,      ///< health: a genome value was non-finite or saturated (failed)
  NonFinite,      ///< health: a body's state became non-finite (failed)
  OutOfBounds,    ///< health: a body left max_abs_position (failed)
  TooFast,        ///< health: a body exceeded a speed limit (failed)
  Crossed,        ///< a Pass ending (beam scene: the root passed the beam's far end); the task is done
  OutOfTime,      ///< the episode outran EpisodeDef::wall_seconds (failed; depends on the machine)
  Interrupted,    ///< set_episode_interrupt(true) stopped it (failed; Ctrl-C: the record is discarded)
  Fallen,         ///< root below fallen_fraction of standing height, or a non-foot body touched down
  OffClip,        ///< the root strayed farther than off_clip_distance from the reference clip's root
};

/// Canonical name: "completed", "max-height", "inactive", "backwards",
/// "horizontal", "ground-contact", "bad-output", "non-finite", "out-of-bounds", "too-fast",
/// "crossed", "out-of-time", "interrupted", "fallen", "off-clip".
std::string_view exit_reason_name(ExitReason r);
/// Inverse of exit_reason_name; returns false if unknown.
bool find_exit_reason(std::string_view name, ExitReason* out);
/// All exit reasons in enum order.
std::span<const ExitReason> exit_reasons();

/// One recorded channel: its name and one value per step.
struct Trace {
  std::string name;            ///< the channel name as given in EpisodeDef::trace
  std::vector<double> values;  ///< value after each step (size = RunRecord::steps)
  bool operator==(const Trace& o) const;  ///< bitwise on values
};

/// What a run produced. A pure function of (task, controller).
struct RunRecord {
  int steps = 0;                    ///< steps taken (dWorldStep calls)
  ExitReason exit = ExitReason::Completed;  ///< why it ended
  bool failed = false;              ///< health guard fired (or a constraint with constraints_fail)
  Vec3 start_pos;                   ///< root position at step 0
  Vec3 final_pos;                   ///< root position at the end
  Vec3 max_pos;                     ///< per-axis maximum of the root position (step 0 included)
  Vec3 min_pos;                     ///< per-axis minimum of the root position (step 0 included)
  Vec3 mean_pos;                    ///< mean of the root position over step 0 and every step after
  /// The root's total turn about world +Y over the run (radians, unwrapped: two turns are 4 pi),
  /// positive from +Z towards +X: the sum of each step's change of the heading
  /// atan2(forward.x, forward.z) of its Z axis, skipping steps where that axis is within 0.1 of
  /// vertical (no heading).
  double heading_change = 0.0;
  double min_forward = 1.0;         ///< minimum of (body Z axis . world Z) over the run
  double min_up = 1.0;              ///< minimum of (body Y axis . world Y) over the run
  double energy = 0.0;              ///< sum over steps and DOFs of |joint torque * joint rate| * dt (J)
  std::vector<int> ground_contacts; ///< per body: steps in which it touched the ground plane
  double final_target_distance = 0.0; ///< root-to-target distance at the end (0 without a target)
  double min_target_distance = 0.0;   ///< minimum root-to-target distance (0 without a target)
  uint64_t trajectory_hash = 0;     ///< hash of the bit patterns of every body's position and quaternion at every step
  std::vector<Trace> traces;        ///< the channels EpisodeDef::trace asked for
  /// With a reference clip (CreatureDef::reference): the mean over steps and DOFs of
  /// |joint angle - the clip's angle| (radians), each step's sensors against the clip at that
  /// step's time; 0 without a clip.
  double pose_error = 0.0;
  /// With a reference clip: the mean over the same steps of the distance (m) between the root
  /// body's centre and the clip's root at that step's time (ReferenceClip::root_at, placed as
  /// the creature is); 0 without a clip.
  double root_error = 0.0;
  /// With a reference clip: the clip's root position at the run's end time
  /// (ReferenceClip::root_at(steps x step)), to set against final_pos; else (0, 0, 0).
  Vec3 reference_final_pos;
  /// The first step after which some body touched the ground plane or a scene box (the
  /// figure's landing: under a drop start, the end of the fall; on the beam, its top); 0 if
  /// nothing was touched. Contacts of the figure with itself do not count.
  int landing_step = 0;
  /// The root's highest Y (world) from landing_step to the end, that step included: how high
  /// the figure rose once it had landed (a vault, 6.2); 0 when landing_step is 0. Unlike
  /// max_pos.y it does not see the drop start's height.
  double max_y_after_landing = 0.0;
  /// The largest |heading| of the root over the run (radians; the heading_change's heading,
  /// atan2(forward.x, forward.z), over the steps that have one): how far it ever turned from +Z.
  double max_heading = 0.0;
  /// With the gait sensors (CreatureDef::gait_sensors): how many times the stance flipped on a
  /// touchdown of the swing foot (EpisodeDef::gait_dwell; flips at the timeout do not count);
  /// 0 without.
  int touchdowns = 0;
  /// With EpisodeDef::starts > 1: the record of each start, in order (the first is the record
  /// itself, whose other fields are its copy); empty with one start. Scheme scores such a record
  /// as the mean over its starts (docs/sim.md, "Reference clips").
  std::vector<RunRecord> starts;
  /// Bitwise equality of every field.
  bool operator==(const RunRecord& o) const;
  /// Some field differs in its bits.
  bool operator!=(const RunRecord& o) const { return !(*this == o); }
};

}  // namespace evo::sim
