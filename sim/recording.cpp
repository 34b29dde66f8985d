// The run record as an episode fills it (sim/recording.hpp).
#include "sim/recording.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

namespace evo::sim::detail {

Recorder::Recorder(const CreatureDef& c, const SceneDef& s, const EpisodeDef& e, double dt, const double* root,
                   const double* rot)
    : cd_(c), sd_(s), dt_(dt) {
  rec_.ground_contacts.assign(c.bodies.size(), 0);
  rec_.traces.reserve(e.trace.size());
  for (const std::string& n : e.trace) {
    rec_.traces.push_back({n, {}});
    rec_.traces.back().values.reserve(static_cast<size_t>(e.max_steps));
  }
  rec_.start_pos = rec_.final_pos = rec_.max_pos = rec_.min_pos = {root[0], root[1], root[2]};
  rec_.min_forward = rot[10];
  rec_.min_up = rot[5];
  if (s.has_target) rec_.final_target_distance = rec_.min_target_distance = target_distance(root);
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
  if (cd_.reference.frames > 0 && !cd_.dofs.empty()) {
    rec_.pose_error = pose_terms_ > 0 ? pose_error_ / static_cast<double>(pose_terms_) : 0.0;
    rec_.root_error = pose_terms_ > 0 ? root_error_ / static_cast<double>(pose_terms_) : 0.0;
    rec_.reference_final_pos = cd_.reference.root_at(rec_.steps * dt_);
  }
  rec_.trajectory_hash = hash;
  return std::move(rec_);
}

}  // namespace evo::sim::detail
