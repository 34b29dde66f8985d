// The stream evaluator (sim/stream_evaluator.cpp): jobs submitted one by one over a backend
// come back under their ids with the records a batch gives, each as soon as it is seen; jobs
// submitted while a batch runs start as the next; misuse is refused.
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <map>
#include <memory>
#include <set>
#include <vector>

#include "sim/sim.hpp"
#include "sim_test_support.hpp"

using namespace evo::sim;

namespace {

std::vector<evo::Controller> controllers(const CreatureDef& c, size_t n) {
  const evo::OperatorSet ops = evo::thesis_operators(c.inputs());
  evo::Limits limits;
  limits.max = 40;
  std::vector<evo::Controller> pop;
  for (size_t i = 0; i < n; ++i) {
    evo::Rng rng = evo::Rng::stream(11, 0, i, evo::Purpose::Experiment);
    pop.push_back(evo::random_controller(rng, c.dof_names(), ops, limits, i, 2, 5));
  }
  return pop;
}

TaskDef short_task() {
  TaskDef t = walk_task();
  t.episode.max_steps = 100;
  t.episode.inactivity_on = false;
  return t;
}

/// Waits until `id` has come back (at most 60 s), collecting every id seen into `seen`.
void wait_for(StreamEvaluator& s, uint64_t id, std::vector<uint64_t>& seen) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::find(seen.begin(), seen.end(), id) == seen.end()) {
    REQUIRE(std::chrono::steady_clock::now() < deadline);
    for (uint64_t x : s.wait(100)) seen.push_back(x);
  }
}

}  // namespace

TEST_CASE("stream evaluator: ids come back with the records of a batch", "[stream][evaluation]") {
  const TaskDef task = short_task();
  const std::vector<evo::Controller> pop = controllers(task.creature, 12);
  auto backend = std::make_shared<ThreadBackend>(2);
  const std::vector<RunRecord> batch = backend->evaluate(task, std::span<const evo::Controller>(pop));
  // capacity 0: consecutive batches; 12: the thread backend's open batch
  const size_t capacity = GENERATE(size_t{0}, size_t{12});
  StreamEvaluator s(task, backend, capacity);
  std::vector<uint64_t> seen;
  // Submitted in three waves, the later ones while earlier jobs still run; ids of our own.
  for (size_t i = 0; i < 4; ++i) s.submit(100 + i, pop[i]);
  for (uint64_t x : s.wait(0)) seen.push_back(x);
  for (size_t i = 4; i < 12; ++i) s.submit(100 + i, pop[i]);
  CHECK(s.in_flight() == 12);
  for (size_t i = 0; i < 12; ++i) wait_for(s, 100 + i, seen);
  CHECK(std::set<uint64_t>(seen.begin(), seen.end()).size() == 12);
  CHECK(seen.size() == 12);  // each id reported once
  for (size_t i = 0; i < 12; ++i) CHECK(s.take(100 + i) == batch[i]);
  CHECK(s.in_flight() == 0);
  CHECK(s.simulated() == 12);
}

TEST_CASE("stream evaluator: a record can be taken while others still run", "[stream][evaluation]") {
  const TaskDef task = short_task();
  const std::vector<evo::Controller> pop = controllers(task.creature, 6);
  StreamEvaluator s(task, std::make_shared<ThreadBackend>(2), GENERATE(size_t{0}, size_t{7}));
  std::vector<uint64_t> seen;
  for (size_t i = 0; i < 6; ++i) s.submit(i, pop[i]);
  wait_for(s, seen.empty() ? 0 : seen.front(), seen);
  const uint64_t first = seen.front();
  const RunRecord r = s.take(first);
  CHECK(r == run_episode(task, pop[first]));
  CHECK(s.in_flight() == 5);
  // One more submitted after a take: it runs too.
  s.submit(99, pop[0]);
  wait_for(s, 99, seen);
  CHECK(s.take(99) == run_episode(task, pop[0]));
  s.cancel();
  CHECK(s.in_flight() == 0);
}

TEST_CASE("stream evaluator: misuse is refused", "[stream][evaluation][faults]") {
  const TaskDef task = short_task();
  const std::vector<evo::Controller> pop = controllers(task.creature, 2);
  StreamEvaluator s(task, std::make_shared<ThreadBackend>(1));
  s.submit(1, pop[0]);
  CHECK_THROWS_WITH(s.submit(1, pop[1]), Catch::Contains("job 1 is already in flight"));
  CHECK_THROWS_WITH(s.take(7), Catch::Contains("job 7 has not finished"));
  evo::Controller wrong = pop[0];
  wrong.dofs.pop_back();
  wrong.genomes.pop_back();
  CHECK_THROWS_AS(s.submit(2, wrong), evo::UsageError);
  CHECK_THROWS_AS(StreamEvaluator(task, nullptr), evo::UsageError);
  // An open batch holds at most its capacity.
  StreamEvaluator open(task, std::make_shared<ThreadBackend>(1), 1);
  open.submit(1, pop[0]);
  CHECK_THROWS_WITH(open.submit(2, pop[1]), Catch::Contains("capacity of 1 jobs is used up"));
  CHECK_THROWS_WITH(open.submit(1, pop[1]), Catch::Contains("job 1 is already in flight"));
}

TEST_CASE("thread backend: an open batch hands out jobs as extend() sets them", "[stream][evaluation]") {
  const TaskDef task = short_task();
  const std::vector<evo::Controller> pop = controllers(task.creature, 5);
  ThreadBackend b(2);
  std::vector<const evo::Controller*> jobs(5, nullptr);
  std::vector<RunRecord> out(5);
  REQUIRE(b.start_open(task, jobs.data(), out.data(), 0, 5));
  CHECK_THROWS_AS(b.start(task, std::span<const evo::Controller* const>(jobs.data(), 0), out.data()), evo::UsageError);
  for (size_t i = 0; i < 5; ++i) {
    jobs[i] = &pop[i];
    b.extend(i + 1);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (b.wait(50) < 5) REQUIRE(std::chrono::steady_clock::now() < deadline);
  for (size_t i = 0; i < 5; ++i) {
    CHECK(b.finished(i));
    CHECK_FALSE(b.failed(i));
    CHECK(out[i] == run_episode(task, pop[i]));
  }
  CHECK_THROWS_AS(b.extend(6), evo::UsageError);  // above the capacity
  b.cancel();
  // A plain batch runs after it as before.
  CHECK(b.evaluate(task, std::span<const evo::Controller>(pop)).size() == 5);
}
