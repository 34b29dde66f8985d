// Backend timing (for benchmarks): switching it on changes no record, and it counts every
// episode and step it ran. Only counts are checked here; durations are not (no timing in tests).
#include <catch2/catch.hpp>

#include <vector>

#include "sim/sim.hpp"
#include "sim/timing.hpp"
#include "sim_test_support.hpp"

using namespace evo::sim;

TEST_CASE("evaluator timing changes no record and counts episodes and steps", "[sim][evaluator]") {
  TaskDef t = walk_task();
  t.episode.max_steps = 200;
  const std::vector<evo::Controller> pop = {sim_test::gait(t.creature, 7, -0.5, 3.14, false),
                                            sim_test::gait(t.creature, 12, -0.7, 1.57, true),
                                            sim_test::constant_controller(t.creature, 0.2)};
  ThreadBackend ev(2);
  const std::vector<RunRecord> plain = ev.evaluate(t, pop);
  CHECK(ev.timing().episodes == 0);  // off by default

  ev.set_timing(true);
  const std::vector<RunRecord> timed = ev.evaluate(t, pop);
  REQUIRE(timed.size() == plain.size());
  long steps = 0;
  for (size_t i = 0; i < pop.size(); ++i) {
    INFO("controller " << i);
    CHECK(timed[i] == plain[i]);
    steps += timed[i].steps;
  }
  const EvaluatorTiming first = ev.timing();
  CHECK(first.episodes == 3);
  CHECK(first.steps.steps == steps);
  CHECK(first.steps.world_step_seconds <= first.steps.total_seconds);
  CHECK(first.steps.genome_seconds <= first.steps.total_seconds);
  CHECK(first.steps.total_seconds <= first.episode_seconds);

  ev.evaluate(t, pop);  // accumulates
  CHECK(ev.timing().episodes == 6);
  CHECK(ev.timing().steps.steps == 2 * steps);

  ev.set_timing(false);  // clears and stops
  ev.evaluate(t, pop);
  CHECK(ev.timing().episodes == 0);
  CHECK(ev.timing().steps.steps == 0);
}
