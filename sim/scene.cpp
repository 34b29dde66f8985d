// Scenes (ground plane, balance beam, target) and bundled tasks.
#include <algorithm>
#include <cmath>
#include <string>

#include "sim/checks.hpp"
#include "sim/sim.hpp"

namespace evo::sim {

namespace {

constexpr detail::DefinitionCheck require{"SceneDef"};

}  // namespace

SceneDef ground_scene() { return SceneDef{}; }

namespace {

// The lowest y of any corner of any of the creature's boxes, in its definition.
double lowest_point(const CreatureDef& c) {
  double low = INFINITY;
  for (const BodyDef& b : c.bodies) {
    const Quat& q = b.orientation;
    // Row 1 (the y row) of the rotation matrix of q.
    const double r10 = 2 * (q.x * q.y + q.w * q.z), r11 = 1 - 2 * (q.x * q.x + q.z * q.z),
                 r12 = 2 * (q.y * q.z - q.w * q.x);
    const double half = std::fabs(r10) * b.size.x / 2 + std::fabs(r11) * b.size.y / 2 + std::fabs(r12) * b.size.z / 2;
    low = std::min(low, b.position.y - half);
  }
  return std::isfinite(low) ? low : 0.0;
}

}  // namespace

SceneDef beam_scene(const CreatureDef& c) {
  // Lift the creature so that its lowest point rests on the beam's top face
  // (for the Sims creature, whose lowest point is y = 0: by the beam height).
  SceneDef s;
  s.kind = SceneDef::Kind::Beam;
  s.creature_offset = {0.0, s.beam_height - lowest_point(c), 0.0};
  return s;
}

void validate(const SceneDef& s) {
  require(s.kind == SceneDef::Kind::Ground || s.kind == SceneDef::Kind::Beam, "unknown scene kind");
  auto in = [](double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; };
  auto within = [&](Vec3 v, double lim) { return in(v.x, -lim, lim) && in(v.y, -lim, lim) && in(v.z, -lim, lim); };
  require(within(s.creature_offset, 1e4), "creature_offset must be finite and within 1e4 on each axis");
  require(within(s.target, 1e9), "target must be finite and within 1e9 on each axis");
  require(!s.has_start_height || in(s.start_height, 0.0, 1e4), "start_height must be in [0, 1e4]");
  if (s.kind == SceneDef::Kind::Beam) {
    require(in(s.beam_width, 1e-3, 1e4), "beam_width must be in [1e-3, 1e4]");
    require(in(s.beam_height, 1e-3, 1e4), "beam_height must be in [1e-3, 1e4]");
    require(in(s.beam_length, 1e-3, 1e4), "beam_length must be in [1e-3, 1e4]");
    require(in(s.beam_start_z, -1e4, 1e4), "beam_start_z must be in [-1e4, 1e4]");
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
