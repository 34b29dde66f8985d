// WorldDef (sim/world.cpp, and the contact surface it gives episodes): the friction models.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "sim/sim.hpp"
#include "sim_test_support.hpp"

using namespace evo::sim;

namespace {

/// The five-box creature holding its rest pose, pushed on the root (10 N for 0.2 s every
/// second) on a floor of friction `mu` under `model`: how far its root slides (m).
double slide(double mu, WorldDef::Friction model, RunRecord* out = nullptr) {
  TaskDef t = walk_task();
  t.world.mu = mu;
  t.world.friction = model;
  t.episode.max_steps = 300;
  t.episode.inactivity_on = false;
  t.episode.push_force = 10.0;
  t.episode.push_interval = 1.0;
  t.episode.push_duration = 0.2;
  const RunRecord r = run_episode(t, sim_test::constant_controller(t.creature, 0.0));
  if (out) *out = r;
  return std::hypot(r.final_pos.x - r.start_pos.x, r.final_pos.z - r.start_pos.z);
}

}  // namespace

TEST_CASE("friction: ODE's force limit bounds each contact by mu newtons, Coulomb by mu times its load", "[sim][world][friction]") {
  // The creature weighs far more than 1 N per contact: under the force limit of 1 N the pushes
  // slide it along (7 cm when this was written); under Coulomb friction 1 it stays put (under
  // a millimetre), as under a force limit of 1000 N.
  const double limited = slide(1.0, WorldDef::Friction::ForceLimit);
  const double coulomb = slide(1.0, WorldDef::Friction::Coulomb);
  CHECK(limited > 0.03);
  CHECK(coulomb < 0.1 * limited);
  CHECK(slide(1000.0, WorldDef::Friction::ForceLimit) < 0.1 * limited);
  // Infinite friction has no bound under either model: the runs are the same, bit for bit.
  RunRecord a, b;
  slide(-1.0, WorldDef::Friction::ForceLimit, &a);
  slide(-1.0, WorldDef::Friction::Coulomb, &b);
  CHECK(a == b);
}

TEST_CASE("validate(WorldDef) refuses an unknown friction model", "[sim][world][friction]") {
  WorldDef w;
  CHECK_NOTHROW(validate(w));
  w.friction = WorldDef::Friction::Coulomb;
  CHECK_NOTHROW(validate(w));
  w.friction = static_cast<WorldDef::Friction>(7);
  CHECK_THROWS_WITH(validate(w), Catch::Contains("friction model"));
}
