// viewer/recording.cpp: runs kept frame by frame (Recorder, replay) and clip timing.
#include "viewer/viewer.hpp"

#include <algorithm>
#include <cmath>

namespace evo::viewer {

sim::Vec3 Recording::root_position(int i) const {
  if (frames.empty() || creature.bodies.empty()) return {};
  const int f = std::clamp(i, 0, frame_count() - 1);
  const int root = std::clamp(creature.root, 0, static_cast<int>(frames[f].size()) - 1);
  return frames[f][root].position;
}

void Recorder::begin(const sim::CreatureDef& creature, const sim::SceneDef& scene) {
  rec_.creature = creature;
  rec_.scene = scene;
  rec_.frames.clear();
  rec_.record = {};
}

void Recorder::frame(int, double time, std::span<const sim::BodyTransform> bodies) {
  // The step length follows from the first frame after step 0 (time = step * WorldDef::step).
  if (rec_.frames.size() == 1 && time > 0.0) rec_.step = time;
  rec_.frames.emplace_back(bodies.begin(), bodies.end());
}

void Recorder::end(const sim::RunRecord& record) { rec_.record = record; }

Recording replay(const sim::TaskDef& task, const evo::Controller& controller) {
  Recorder recorder(task.world.step);
  sim::run_episode(task, controller, &recorder);
  Recording rec = recorder.take();
  rec.step = task.world.step;
  return rec;
}

int frame_at_time(const Recording& rec, double seconds) {
  if (rec.frames.empty()) return 0;
  const double f = std::round(seconds / rec.step);
  if (!(f > 0)) return 0;
  return static_cast<int>(std::min<double>(f, rec.frame_count() - 1));
}

int clip_frame_count(const Recording& rec, double fps) {
  if (!(fps > 0) || !std::isfinite(fps)) throw UsageError("fps must be a positive number");
  const double duration = std::max(0, rec.frame_count() - 1) * rec.step;
  // A small tolerance so that 2.25 s at 4 fps gives 10 frames, not 9, despite rounding.
  return static_cast<int>(std::floor(duration * fps + 1e-9)) + 1;
}

}  // namespace evo::viewer
