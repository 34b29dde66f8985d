// The per-thread generator of dWorldQuickStep (sim/quickstep_random.cpp): its draws are
// libode's own, libode really calls it, and records are those of the process-wide lock.
#include <catch2/catch.hpp>

#include <dlfcn.h>

#include <cstdint>
#include <string>
#include <vector>

#include "sim/ode_world.hpp"
#include "sim/sim.hpp"
#include "sim_test_support.hpp"

using namespace evo::sim;

TEST_CASE("quickstep_draw is libode's dRandInt, draw for draw", "[sim][quickstep]") {
  detail::ensure_ode_thread();
  // This process's dRandInt is sim/'s; libode's own is found in libode itself.
  void* ode = dlopen("libode.so.8", RTLD_NOW | RTLD_NOLOAD);
  REQUIRE(ode != nullptr);
  auto libode_rand_int = reinterpret_cast<int (*)(int)>(dlsym(ode, "dRandInt"));
  REQUIRE(libode_rand_int != nullptr);
  REQUIRE(libode_rand_int != &dRandInt);
  const unsigned long saved = dRandGetSeed();
  // Every size class of n and its edges, from many states, each followed for a few draws.
  const std::vector<int> ns = {0, 1, 2, 3, 4, 5, 15, 16, 17, 100, 255, 256, 257, 1000, 65535, 65536, 65537, 1 << 20, 2147483647};
  long compared = 0;
  for (uint32_t start = 0; start < 4000; ++start) {
    uint32_t mine = start * 2654435761u;
    dRandSetSeed(mine);
    for (int n : ns) {
      const int theirs = libode_rand_int(n);
      const int ours = static_cast<int>(detail::quickstep_draw(mine, n));
      if (theirs != ours || dRandGetSeed() != mine) {
        INFO("start " << start << ", n " << n);
        CHECK(theirs == ours);
        CHECK(dRandGetSeed() == mine);
      }
      ++compared;
    }
  }
  CHECK(compared == 4000 * static_cast<long>(ns.size()));
  dRandSetSeed(saved);
  dlclose(ode);
}

TEST_CASE("libode's QuickStep draws from the episode's own generator, so records match the lock's", "[sim][quickstep][humanoid]") {
  TaskDef t = walk_task();
  t.creature = bvh_to_creature_file(std::string(EVO_MOCAP_DATA) + "/mocapbank-walk.bvh",
                                    std::string(EVO_MOCAP_DATA) + "/mocapbank-walk.limits");
  t.world.solver = WorldDef::Solver::QuickStep;
  t.episode.max_steps = 60;
  t.episode.max_height_on = t.episode.inactivity_on = t.episode.forward_on = t.episode.horizontal_on = false;
  const evo::OperatorSet ops = evo::thesis_operators(t.creature.inputs());
  evo::Limits limits;
  limits.max = 40;
  std::vector<evo::Controller> pop;
  for (size_t i = 0; i < 3; ++i) {
    evo::Rng rng = evo::Rng::stream(5, 0, i, evo::Purpose::Experiment);
    pop.push_back(evo::random_controller(rng, t.creature.dof_names(), ops, limits, i, 2, 5));
  }
  std::vector<RunRecord> per_thread;
  for (const auto& c : pop) per_thread.push_back(run_episode(t, c));
  // In this build libode's call binds to sim/'s dRandInt (seen at the first QuickStep that
  // draws): QuickSteps of different threads overlap from then on.
  CHECK(detail::quickstep_random_per_thread());
  evo::sim::set_quickstep_lock(true);
  CHECK_FALSE(detail::quickstep_random_per_thread());
  const unsigned long before = dRandGetSeed();
  std::vector<RunRecord> locked;
  for (const auto& c : pop) locked.push_back(run_episode(t, c));
  evo::sim::set_quickstep_lock(false);
  for (size_t i = 0; i < pop.size(); ++i) {
    INFO("controller " << i);
    CHECK(per_thread[i] == locked[i]);
  }
  // The lock's path really used libode's generator (and restored nothing to it), the
  // per-thread path never touches it.
  CHECK(dRandGetSeed() != before);
  const unsigned long after_lock = dRandGetSeed();
  run_episode(t, pop[0]);
  CHECK(dRandGetSeed() == after_lock);
}
