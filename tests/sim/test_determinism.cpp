// Determinism: bit-identical run records for any thread count and any
// evaluation order, and repeatable single runs.
#include <catch2/catch.hpp>

#include <algorithm>
#include <numeric>
#include <set>
#include <string>
#include <vector>

#include "sim/sim.hpp"
#include "sim_test_support.hpp"

using namespace evo::sim;

namespace {

std::vector<evo::Controller> random_population(const CreatureDef& c, size_t n, uint64_t seed) {
  const evo::OperatorSet ops = evo::thesis_operators(c.inputs());
  evo::Limits limits;
  limits.max = 60;
  std::vector<evo::Controller> pop;
  for (size_t i = 0; i < n; ++i) {
    evo::Rng rng = evo::Rng::stream(seed, 0, i, evo::Purpose::Experiment);
    pop.push_back(evo::random_controller(rng, c.dof_names(), ops, limits, i, 2, 6));
  }
  return pop;
}

}  // namespace

TEST_CASE("records are bit-identical for 1, 2 and 8 threads and any order", "[sim][determinism]") {
  TaskDef t = walk_task();
  t.episode.max_steps = 300;
  t.episode.inactivity_on = false;  // keep the runs long enough to diverge if anything is off
  t.episode.trace = {"(pos z root)", "(target right-elbow)"};
  std::vector<evo::Controller> pop = random_population(t.creature, 56, 11);
  // Add two hand-written ones that move a lot.
  pop.push_back(sim_test::gait(t.creature, 7, -0.5, 3.14, false));
  pop.push_back(sim_test::gait(t.creature, 12, -0.7, 1.57, true));

  ThreadBackend one(1), two(2), eight(8);
  CHECK(one.threads() == 1);
  CHECK(eight.threads() == 8);
  const std::vector<RunRecord> a = one.evaluate(t, pop);
  const std::vector<RunRecord> b = two.evaluate(t, pop);
  const std::vector<RunRecord> c = eight.evaluate(t, pop);
  REQUIRE(a.size() == pop.size());
  REQUIRE(b.size() == pop.size());
  REQUIRE(c.size() == pop.size());
  std::set<uint64_t> hashes;
  for (size_t i = 0; i < pop.size(); ++i) {
    INFO("controller " << i);
    CHECK(a[i].trajectory_hash == b[i].trajectory_hash);
    CHECK(a[i].trajectory_hash == c[i].trajectory_hash);
    CHECK(a[i] == b[i]);
    CHECK(a[i] == c[i]);
    hashes.insert(a[i].trajectory_hash);
  }
  // The controllers really differ (the comparison is not vacuous).
  CHECK(hashes.size() > pop.size() / 2);

  // Shuffled order, evaluated again on 8 threads: each record follows its controller.
  std::vector<size_t> order(pop.size());
  std::iota(order.begin(), order.end(), 0);
  evo::Rng rng(5);
  for (size_t i = order.size() - 1; i > 0; --i) std::swap(order[i], order[rng.below(i + 1)]);
  std::vector<const evo::Controller*> shuffled;
  for (size_t i : order) shuffled.push_back(&pop[i]);
  const std::vector<RunRecord> d = eight.evaluate(t, std::span<const evo::Controller* const>(shuffled));
  for (size_t j = 0; j < order.size(); ++j) {
    INFO("position " << j << " holds controller " << order[j]);
    CHECK(d[j] == a[order[j]]);
  }

  // And a single direct run on this thread matches too.
  CHECK(run_episode(t, pop[3]) == a[3]);
  CHECK(run_episode(t, pop.back()) == a.back());
}

TEST_CASE("the trajectory hash sees a one-ulp change", "[sim][determinism]") {
  TaskDef t = walk_task();
  t.episode.max_steps = 200;
  const evo::Controller c = sim_test::gait(t.creature, 7, -0.5, 3.14, false);
  const RunRecord r1 = run_episode(t, c);
  const RunRecord r2 = run_episode(t, c);
  CHECK(r1 == r2);
  TaskDef u = t;
  u.scene.creature_offset.z = std::nextafter(0.0, 1.0);
  const RunRecord r3 = run_episode(u, c);
  CHECK(r3.trajectory_hash != r1.trajectory_hash);
  CHECK(r3 != r1);
}

TEST_CASE("the evaluator is reusable, handles empty input and rethrows job errors", "[sim][determinism]") {
  ThreadBackend ev(3);
  TaskDef t = walk_task();
  t.episode.max_steps = 50;
  CHECK(ev.evaluate(t, std::vector<evo::Controller>{}).empty());
  const std::vector<evo::Controller> pop = random_population(t.creature, 7, 3);
  const auto first = ev.evaluate(t, pop);
  const auto second = ev.evaluate(t, pop);
  CHECK(first == second);
  // A bad trace name is only found when the episode starts: the job's error comes back.
  t.episode.trace = {"(pos q root)"};
  CHECK_THROWS_AS(ev.evaluate(t, pop), evo::UsageError);
  t.episode.trace.clear();
  CHECK(ev.evaluate(t, pop) == first);
  ThreadBackend def;
  CHECK(def.threads() >= 1);
}

TEST_CASE("QuickStep humanoid records are bit-identical for 1, 2 and 3 threads", "[sim][determinism][humanoid]") {
  // dWorldQuickStep reorders rows with dRandInt; each episode starts its own generator from the
  // same state and draws from it alone (sim/quickstep_random.cpp), without a lock.
  TaskDef t = walk_task();
  t.creature = bvh_to_creature_file(std::string(EVO_MOCAP_DATA) + "/mocapbank-walk.bvh",
                                    std::string(EVO_MOCAP_DATA) + "/mocapbank-walk.limits");
  t.world.solver = WorldDef::Solver::QuickStep;
  t.world.mu = 1.0;
  t.episode.max_steps = 100;
  t.episode.max_height_on = false;
  t.episode.inactivity_on = false;
  t.episode.forward_on = false;
  t.episode.horizontal_on = false;
  t.episode.trace = {"(pos y hips)"};
  const std::vector<evo::Controller> pop = random_population(t.creature, 6, 21);
  ThreadBackend one(1), two(2), three(3);
  const std::vector<RunRecord> a = one.evaluate(t, pop);
  const std::vector<RunRecord> b = two.evaluate(t, pop);
  const std::vector<RunRecord> c = three.evaluate(t, pop);
  std::set<uint64_t> hashes;
  for (size_t i = 0; i < pop.size(); ++i) {
    INFO("controller " << i);
    CHECK(a[i] == b[i]);
    CHECK(a[i] == c[i]);
    hashes.insert(a[i].trajectory_hash);
  }
  CHECK(hashes.size() > pop.size() / 2);
  // Every run starts the generator afresh: a run does not depend on the runs before it.
  CHECK(run_episode(t, pop[4]) == a[4]);
  CHECK(run_episode(t, pop[4]) == a[4]);
  // The solver is really in use: dWorldStep gives other bits.
  TaskDef exact = t;
  exact.world.solver = WorldDef::Solver::Step;
  exact.episode.max_steps = 20;
  TaskDef quick = t;
  quick.episode.max_steps = 20;
  CHECK(run_episode(exact, pop[0]).trajectory_hash != run_episode(quick, pop[0]).trajectory_hash);
  // Auto picks QuickStep for the humanoid (18 joints) and dWorldStep for the Sims creature.
  TaskDef autos = quick;
  autos.world.solver = WorldDef::Solver::Auto;
  CHECK(run_episode(autos, pop[0]) == run_episode(quick, pop[0]));
  CHECK(autos.world.uses_quickstep(t.creature));
  CHECK_FALSE(autos.world.uses_quickstep(sims_creature()));
  TaskDef sims = walk_task(), sims_auto = walk_task();
  sims.episode.max_steps = sims_auto.episode.max_steps = 300;
  sims_auto.world.solver = WorldDef::Solver::Auto;
  const evo::Controller walker = sim_test::gait(sims.creature, 7, -0.5, 3.14, false);
  CHECK(run_episode(sims_auto, walker) == run_episode(sims, walker));
}
