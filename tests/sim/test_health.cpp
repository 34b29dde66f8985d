// The health guard: saturated genome outputs and absurd physics end a run as
// failed with a reason; the process carries on. Non-finite settings are refused.
#include <catch2/catch.hpp>

#include <cmath>

#include "sim/sim.hpp"
#include "sim_test_support.hpp"

using namespace evo::sim;
using Catch::Matchers::Contains;
using sim_test::constant_controller;
using sim_test::gait;

TEST_CASE("a genome at the interp clamp (1e12) fails the run as bad-output", "[sim][health]") {
  const TaskDef t = walk_task();
  evo::Controller c = constant_controller(t.creature, 0.0);
  c.genomes[4] = evo::constant_genome(1e12);
  const RunRecord r = run_episode(t, c);
  CHECK(r.failed);
  CHECK(r.exit == ExitReason::BadOutput);
  CHECK(exit_reason_name(r.exit) == "bad-output");
  CHECK(r.steps == 0);
  CHECK(r.final_pos == r.start_pos);

  // A genome that overflows on the way: (* (* time 1e12) 1e12) saturates after step 0.
  evo::Controller grow = constant_controller(t.creature, 0.0);
  grow.genomes[0] = evo::read_genome("(* (* time 1e12) 1e12)", sim_test::test_operators(t.creature));
  const RunRecord g = run_episode(t, grow);
  CHECK(g.failed);
  CHECK(g.exit == ExitReason::BadOutput);
  CHECK(g.steps == 1);

  // Just below the clamp, the target saturates at the stop and the run goes on.
  c.genomes[4] = evo::constant_genome(9.9e11);
  const RunRecord big = run_episode(t, c);
  CHECK_FALSE(big.failed);
  CHECK(big.steps > 0);

  // With the check off, a saturated genome only pins its joint at the stop.
  TaskDef lax = t;
  lax.episode.fail_on_saturated_output = false;
  c.genomes[4] = evo::constant_genome(1e12);
  const RunRecord pinned = run_episode(lax, c);
  CHECK_FALSE(pinned.failed);
  CHECK(pinned.exit == ExitReason::Inactive);
}

TEST_CASE("absurd physics ends as failed with a reason, without a crash", "[sim][health]") {
  SECTION("the strongest gravity accepted, pointing up") {
    TaskDef t = walk_task();
    t.world.gravity = {0, 1e3, 0};
    t.episode.max_height_on = false;
    const RunRecord r = run_episode(t, constant_controller(t.creature, 0.0));
    CHECK(r.failed);
    CHECK(r.exit == ExitReason::TooFast);  // 9 m/s more each step: past 100 m/s at step 12
    CHECK(r.steps == 12);
    CHECK(std::isfinite(r.final_pos.y));
    CHECK(r.final_pos.y > 5.0);
  }
  SECTION("feather-weight creature with enormous motors") {
    TaskDef t = walk_task();
    for (BodyDef& b : t.creature.bodies) b.density = 1e-3;  // the lightest accepted
    t.creature.motor_fmax = 1e6;                             // the strongest accepted
    t.creature.motor_gain = 1e4;
    t.world.max_angular_speed = 1e6;
    t.episode.max_steps = 500;
    const RunRecord r = run_episode(t, gait(t.creature, 7, -0.5, 3.14, true));
    CHECK(r.failed);
    CHECK((r.exit == ExitReason::TooFast || r.exit == ExitReason::OutOfBounds || r.exit == ExitReason::NonFinite));
    CHECK(std::isfinite(r.energy));
  }
  SECTION("tight bounds") {
    TaskDef t = walk_task();
    t.episode.max_abs_position = 3.0;
    const RunRecord r = run_episode(t, gait(t.creature, 7, -0.5, 3.14, false));
    CHECK(r.failed);
    CHECK(r.exit == ExitReason::OutOfBounds);
    t = walk_task();
    t.episode.max_linear_speed = 0.5;
    const RunRecord s = run_episode(t, gait(t.creature, 7, -0.5, 3.14, false));
    CHECK(s.failed);
    CHECK(s.exit == ExitReason::TooFast);
  }
  // The process carries on: a normal run afterwards is unaffected.
  const TaskDef t = walk_task();
  CHECK(run_episode(t, gait(t.creature, 7, -0.5, 3.14, false)).exit == ExitReason::Completed);
}

TEST_CASE("settings at the edges of the accepted ranges never abort the process", "[sim][health]") {
  // Each combination of extremes runs (ending as it may) instead of letting
  // ODE assert on a NaN; a density of 1e-300, for instance, would abort, and
  // is refused. The (density, scale) pairs keep every mass inside [1e-6, 1e6].
  const TaskDef base = walk_task();
  const evo::Controller strong = gait(base.creature, 7, -0.5, 3.14, true);
  int runs = 0;
  const std::pair<double, double> bodies[] = {{1e-3, 0.3}, {1e-3, 4.0}, {1e3, 0.03}, {1e3, 4.0}};
  for (const auto& [density, scale] : bodies)
      for (double fmax : {0.0, 1e6})
        for (double step : {1e-4, 0.05})
          for (double cfm : {1e-10, 1.0}) {
            TaskDef t = base;
            for (BodyDef& b : t.creature.bodies) {
              b.density = density;
              b.size = {b.size.x * scale, b.size.y * scale, b.size.z * scale};
              b.position = {b.position.x * scale, b.position.y * scale, b.position.z * scale};
            }
            for (JointDef& j : t.creature.joints)
              j.anchor = {j.anchor.x * scale, j.anchor.y * scale, j.anchor.z * scale};
            t.creature.motor_fmax = fmax;
            t.creature.motor_gain = 1e4;
            t.world.step = step;
            t.world.gravity = {1e3, -1e3, 1e3};
            t.world.max_angular_speed = 1e6;
            t.world.cfm = cfm;
            t.world.erp = 1;
            t.episode.max_steps = 20;
            t.episode.max_abs_position = 1e6;
            t.episode.max_linear_speed = 1e6;
            t.episode.max_angular_speed = 1e6;
            const RunRecord r = run_episode(t, strong);
            CHECK(std::isfinite(r.final_pos.x + r.final_pos.y + r.final_pos.z + r.energy));
            ++runs;
          }
  CHECK(runs == 32);
  TaskDef t = base;
  for (BodyDef& b : t.creature.bodies) b.density = 1e-300;
  CHECK_THROWS_WITH(run_episode(t, strong), Contains("density"));
  t = base;
  t.creature.bodies[0].size.x = 1e-200;
  CHECK_THROWS_WITH(run_episode(t, strong), Contains("size"));
  t = base;
  for (BodyDef& b : t.creature.bodies) b.size = {0.01, 0.01, 0.01};
  CHECK_THROWS_WITH(run_episode(t, strong), Contains("mass"));
  t = base;
  t.scene.creature_offset.x = 1e300;
  CHECK_THROWS_WITH(run_episode(t, strong), Contains("creature_offset"));
  t = base;
  t.world.gravity.y = -1e300;
  CHECK_THROWS_WITH(run_episode(t, strong), Contains("gravity"));
  t = base;
  t.world.cfm = 0;
  CHECK_THROWS_WITH(run_episode(t, strong), Contains("cfm"));
}

TEST_CASE("non-finite or out-of-range settings are refused before ODE sees them", "[sim][health]") {
  TaskDef t = walk_task();
  const evo::Controller c = constant_controller(t.creature, 0.0);
  t.world.gravity.y = NAN;
  CHECK_THROWS_WITH(run_episode(t, c), Contains("gravity"));
  t = walk_task();
  t.world.step = 0;
  CHECK_THROWS_WITH(run_episode(t, c), Contains("step"));
  t = walk_task();
  t.world.erp = INFINITY;
  CHECK_THROWS_WITH(run_episode(t, c), Contains("erp"));
  t = walk_task();
  t.scene.creature_offset.z = -INFINITY;
  CHECK_THROWS_WITH(run_episode(t, c), Contains("creature_offset"));
  t = walk_task();
  t.episode.inactivity_period = 0;
  CHECK_THROWS_WITH(run_episode(t, c), Contains("inactivity_period"));
  t = walk_task();
  t.episode.max_linear_speed = NAN;
  CHECK_THROWS_WITH(run_episode(t, c), Contains("max_linear_speed"));
}
