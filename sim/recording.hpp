// Internal to sim/: the run record as an episode fills it, step by step.
// Never included outside sim/*.cpp.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "sim/sim.hpp"

namespace evo::sim::detail {

/// Fills one RunRecord from what the episode hands it: the root's state at the start and
/// after every step, each step's contacts, energy, pose error and trace values. It reads no
/// ODE state itself, and nothing it does in a step allocates (the traces are reserved for
/// EpisodeDef::max_steps values).
class Recorder {
 public:
  /// Starts the record of an episode of creature `c` in scene `s` under `e`, stepped by `dt`
  /// seconds: the root at `root` (position) with rotation `rot` (ODE's 3x4 row-major matrix)
  /// before the first step.
  Recorder(const CreatureDef& c, const SceneDef& s, const EpisodeDef& e, double dt, const double* root,
           const double* rot);

  /// One step's mean |joint angle - the reference clip's angle| over the DOFs, and the root's
  /// distance from the clip's.
  void pose_error(double mean, double root_distance) {
    pose_error_ += mean;
    root_error_ += root_distance;
    ++pose_terms_;
  }
  /// Appends `v` to the trace of channel `c` (EpisodeDef::trace order).
  void trace(size_t c, double v) { rec_.traces[c].values.push_back(v); }
  /// `steps` steps have been taken (counted before the health guard looks at the last one).
  void stepped(int steps) { rec_.steps = steps; }
  /// After a healthy step: the root's position and rotation, which bodies touched the
  /// ground plane (one flag per body) and the joints' energy over the step. Returns true if
  /// some body touched the ground plane.
  bool after_step(const double* root, const double* rot, const std::vector<unsigned char>& touched, double energy);
  /// After after_step: whether some body touched the ground plane or a scene box in this
  /// step (landing_step, max_y_after_landing), the root at `root`.
  void contact(bool touched, const double* root) {
    if (rec_.landing_step == 0 && !touched) return;
    if (rec_.landing_step == 0) {
      rec_.landing_step = rec_.steps;
      rec_.max_y_after_landing = root[1];
    } else if (root[1] > rec_.max_y_after_landing) {
      rec_.max_y_after_landing = root[1];
    }
  }
  /// The stance flipped on a touchdown (RunRecord::touchdowns).
  void touchdown() { ++rec_.touchdowns; }
  /// The finished record: why the run ended, whether that is a failure, the trajectory hash.
  RunRecord finish(ExitReason exit, bool failed, uint64_t hash);

 private:
  double target_distance(const double* p) const;

  const CreatureDef& cd_;
  const SceneDef& sd_;
  const double dt_;
  const double clip_start_;  // EpisodeDef::clip_start: the clip's time at step 0
  RunRecord rec_;
  double energy_ = 0.0;
  double pose_error_ = 0.0;
  double root_error_ = 0.0;
  long pose_terms_ = 0;
  Vec3 pos_sum_;                 ///< the root's positions so far, summed (mean_pos)
  long samples_ = 1;             ///< how many: step 0 and each healthy step
  double heading_ = 0.0;         ///< the last defined heading (heading_change)
  bool heading_known_ = false;   ///< whether heading_ holds one
  void turn(const double* rot);  ///< adds the step's change of heading
};

}  // namespace evo::sim::detail
