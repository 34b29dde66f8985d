// Scenes (ground plane, balance beam, target) and bundled tasks.
#include <cmath>
#include <string>

#include "sim/sim.hpp"

namespace evo::sim {

namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw evo::UsageError("SceneDef: " + what);
}

bool finite(Vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

}  // namespace

SceneDef ground_scene() { return SceneDef{}; }

SceneDef beam_scene(const CreatureDef&) {
  // The Sims creature's lowest point is y = 0 in its definition, so lifting
  // it by the beam's height puts it on the beam's top face.
  SceneDef s;
  s.kind = SceneDef::Kind::Beam;
  s.creature_offset = {0.0, s.beam_height, 0.0};
  return s;
}

void validate(const SceneDef& s) {
  require(s.kind == SceneDef::Kind::Ground || s.kind == SceneDef::Kind::Beam, "unknown scene kind");
  require(finite(s.creature_offset), "creature_offset must be finite");
  require(finite(s.target), "target must be finite");
  if (s.kind == SceneDef::Kind::Beam) {
    require(std::isfinite(s.beam_width) && s.beam_width > 0, "beam_width must be positive");
    require(std::isfinite(s.beam_height) && s.beam_height > 0, "beam_height must be positive");
    require(std::isfinite(s.beam_length) && s.beam_length > 0, "beam_length must be positive");
    require(std::isfinite(s.beam_start_z), "beam_start_z must be finite");
  }
}

TaskDef walk_task() {
  TaskDef t;
  t.creature = sims_creature();
  t.scene = ground_scene();
  return t;
}

TaskDef beam_task() {
  TaskDef t;
  t.creature = sims_creature();
  t.scene = beam_scene(t.creature);
  return t;
}

}  // namespace evo::sim
