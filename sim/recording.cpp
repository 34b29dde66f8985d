// The run record as an episode fills it (sim/recording.hpp).
#include "sim/recording.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

namespace evo::sim::detail {

namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

Recorder::Recorder(const CreatureDef& c, const SceneDef& s, const EpisodeDef& e, double dt, const double* root,
                   const double* rot)
    : cd_(c), sd_(s), dt_(dt), clip_start_(e.clip_start) {
  rec_.ground_contacts.assign(c.bodies.size(), 0);
  rec_.traces.reserve(e.trace.size());
  for (const std::string& n : e.trace) {
    rec_.traces.push_back({n, {}});
    rec_.traces.back().values.reserve(static_cast<size_t>(e.max_steps));
  }
  rec_.start_pos = rec_.final_pos = rec_.max_pos = rec_.min_pos = pos_sum_ = {root[0], root[1], root[2]};
  turn(rot);
  rec_.min_forward = rot[10];
  rec_.min_up = rot[5];
  if (s.has_target) rec_.final_target_distance = rec_.min_target_distance = target_distance(root);
}

void Recorder::turn(const double* rot) {
  // The root's Z axis in world coordinates is the third column of ODE's row-major 3x4 matrix.
  const double fx = rot[2], fz = rot[10];
  if (fx * fx + fz * fz < 0.01) return;  // within 0.1 of vertical: no heading this step
  const double h = std::atan2(fx, fz);
  if (std::fabs(h) > rec_.max_heading) rec_.max_heading = std::fabs(h);
  if (heading_known_) {
    double d = h - heading_;
    if (d > kPi) d -= 2 * kPi;
    if (d <= -kPi) d += 2 * kPi;
    rec_.heading_change += d;
  }
  heading_ = h;
  heading_known_ = true;
}

double Recorder::target_distance(const double* p) const {
  const double dx = p[0] - sd_.target.x, dy = p[1] - sd_.target.y, dz = p[2] - sd_.target.z;
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

bool Recorder::after_step(const double* rp, const double* rr, const std::vector<unsigned char>& touched,
                          double energy) {
  energy_ += energy;
  rec_.final_pos = {rp[0], rp[1], rp[2]};
  rec_.max_pos = {std::max(rec_.max_pos.x, rp[0]), std::max(rec_.max_pos.y, rp[1]), std::max(rec_.max_pos.z, rp[2])};
  rec_.min_pos = {std::min(rec_.min_pos.x, rp[0]), std::min(rec_.min_pos.y, rp[1]), std::min(rec_.min_pos.z, rp[2])};
  pos_sum_ = {pos_sum_.x + rp[0], pos_sum_.y + rp[1], pos_sum_.z + rp[2]};
  ++samples_;
  turn(rr);
  rec_.min_forward = std::min(rec_.min_forward, rr[10]);
  rec_.min_up = std::min(rec_.min_up, rr[5]);
  if (sd_.has_target) {
    rec_.final_target_distance = target_distance(rp);
    rec_.min_target_distance = std::min(rec_.min_target_distance, rec_.final_target_distance);
  }
  bool ground = false;
  for (size_t i = 0; i < touched.size(); ++i)
    if (touched[i]) {
      ++rec_.ground_contacts[i];
      ground = true;
    }
  return ground;
}

RunRecord Recorder::finish(ExitReason exit, bool failed, uint64_t hash) {
  rec_.exit = exit;
  rec_.failed = failed;
  rec_.energy = energy_;
  // Step 0 and each healthy step's position were summed: steps + 1 of them, or fewer when the
  // health guard refused the last step (its position was never recorded).
  const double n = static_cast<double>(samples_);
  rec_.mean_pos = {pos_sum_.x / n, pos_sum_.y / n, pos_sum_.z / n};
  if (cd_.reference.frames > 0 && !cd_.dofs.empty()) {
    rec_.pose_error = pose_terms_ > 0 ? pose_error_ / static_cast<double>(pose_terms_) : 0.0;
    rec_.root_error = pose_terms_ > 0 ? root_error_ / static_cast<double>(pose_terms_) : 0.0;
    rec_.reference_final_pos = cd_.reference.root_at(rec_.steps * dt_ + clip_start_);
  }
  rec_.trajectory_hash = hash;
  return std::move(rec_);
}

}  // namespace evo::sim::detail
