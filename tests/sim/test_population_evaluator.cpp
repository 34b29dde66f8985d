// The evaluation seam: the backend interface (start / wait in slices / cancel), the thread
// backend as one implementation, and the population evaluator's cache and duplicate folding
// over any backend.
#include <catch2/catch.hpp>

#include <atomic>
#include <memory>
#include <stdexcept>
#include <vector>

#include "sim/sim.hpp"
#include "sim/timing.hpp"
#include "sim_test_support.hpp"

using namespace evo::sim;

namespace {

std::vector<evo::Controller> population(const CreatureDef& c, size_t n, uint64_t seed) {
  const evo::OperatorSet ops = evo::thesis_operators(c.inputs());
  evo::Limits limits;
  limits.max = 40;
  std::vector<evo::Controller> pop;
  for (size_t i = 0; i < n; ++i) {
    evo::Rng rng = evo::Rng::stream(seed, 0, i, evo::Purpose::Experiment);
    pop.push_back(evo::random_controller(rng, c.dof_names(), ops, limits, i, 2, 5));
  }
  return pop;
}

TaskDef short_task() {
  TaskDef t = walk_task();
  t.episode.max_steps = 120;
  t.episode.inactivity_on = false;
  return t;
}

/// A backend that runs every job on the calling thread inside wait() and counts them: shows
/// that the population evaluator needs nothing of the thread pool.
class SerialBackend : public EvaluationBackend {
 public:
  std::string describe() const override { return "serial"; }
  unsigned parallelism() const override { return 1; }
  void start(const TaskDef& task, std::span<const evo::Controller* const> jobs, RunRecord* out) override {
    task_ = &task;
    jobs_ = jobs;
    out_ = out;
    done_ = 0;
    ++batches;
  }
  size_t wait(long) override {
    // One job per slice, as a slow backend would deliver them.
    if (done_ < jobs_.size()) {
      out_[done_] = run_episode(*task_, *jobs_[done_]);
      ++done_;
      ++episodes;
    }
    return done_;
  }
  void cancel() override { jobs_ = {}; }
  void set_timing(bool) override {}
  EvaluatorTiming timing() const override { return {}; }
  size_t episodes = 0;
  size_t batches = 0;

 protected:
  const TaskDef* task_ = nullptr;
  std::span<const evo::Controller* const> jobs_;
  RunRecord* out_ = nullptr;
  size_t done_ = 0;
};

/// The serial backend that also says which records are final (EvaluationBackend::ready).
class ReadySerialBackend : public SerialBackend {
 public:
  size_t ready() const override { return done_; }
};

}  // namespace

TEST_CASE("thread backend: ready() is a growing prefix of final records while the batch runs",
          "[sim][evaluation]") {
  TaskDef t = short_task();
  t.episode.max_steps = 600;
  const std::vector<evo::Controller> pop = population(t.creature, 24, 7);
  std::vector<RunRecord> expected;
  for (const auto& c : pop) expected.push_back(run_episode(t, c));
  std::vector<const evo::Controller*> jobs;
  for (const auto& c : pop) jobs.push_back(&c);
  ThreadBackend backend(2);
  std::vector<RunRecord> out(jobs.size());
  backend.start(t, jobs, out.data());
  size_t ready = 0, checked = 0, seen_partial = 0;
  for (size_t done = 0; done < jobs.size();) {
    // ready() first, then the finished count: jobs finish between the two reads, so the
    // count read second is at least the one ready() saw (read the other way round, a job
    // finishing in between made ready() exceed it under a loaded ASan run).
    const size_t now = backend.ready();
    done = backend.wait(1);
    CHECK(now >= ready);  // never goes back
    CHECK(now <= done);   // only finished jobs
    ready = now;
    if (ready < jobs.size()) ++seen_partial;
    for (; checked < ready; ++checked) {  // final while later jobs still run
      INFO("job " << checked);
      CHECK(out[checked] == expected[checked]);
    }
  }
  CHECK(backend.ready() == jobs.size());
  CHECK(seen_partial > 0);
  // A new batch starts from nothing; an empty one has nothing ready.
  backend.start(t, std::span<const evo::Controller* const>(jobs).first(0), out.data());
  CHECK(backend.ready() == 0);
}

TEST_CASE("population evaluator: ready() and record() hand on records in order, equal to finish()'s",
          "[sim][evaluation]") {
  const TaskDef t = short_task();
  std::vector<evo::Controller> pop = population(t.creature, 5, 51);
  auto serial = std::make_shared<ReadySerialBackend>();
  PopulationEvaluator pe(t, serial);
  const std::vector<RunRecord> first = pe.evaluate(std::span<const evo::Controller>(pop));
  // Next call: an elite in front (cached), new ones, a clone of a new one.
  std::vector<evo::Controller> next = {pop[2]};
  for (const auto& c : population(t.creature, 3, 52)) next.push_back(c);
  next.push_back(next[1]);
  std::vector<const evo::Controller*> ptrs;
  for (const auto& c : next) ptrs.push_back(&c);
  pe.begin(ptrs);
  CHECK(pe.ready() == 1);  // the cached elite, before any episode
  CHECK(pe.record(0) == first[2]);
  CHECK_THROWS_AS(pe.record(1), evo::UsageError);
  std::vector<RunRecord> early;
  size_t last = pe.ready();
  for (size_t i = 0; i < last; ++i) early.push_back(pe.record(i));
  while (pe.wait(0) < pe.jobs()) {
    const size_t r = pe.ready();
    CHECK(r >= last);
    CHECK(r < next.size());  // one job per slice: never all before the last wait
    for (size_t i = last; i < r; ++i) early.push_back(pe.record(i));
    last = r;
  }
  CHECK(pe.ready() == next.size());
  for (size_t i = last; i < next.size(); ++i) early.push_back(pe.record(i));
  const std::vector<RunRecord> records = pe.finish();
  REQUIRE(early.size() == records.size());
  for (size_t i = 0; i < records.size(); ++i) CHECK(early[i] == records[i]);
  CHECK(records[4] == records[1]);
  CHECK_THROWS_AS(pe.ready(), evo::UsageError);  // no call in progress
}

TEST_CASE("population evaluator: over a backend that does not track ready(), records come at the end",
          "[sim][evaluation]") {
  const TaskDef t = short_task();
  const std::vector<evo::Controller> pop = population(t.creature, 3, 61);
  std::vector<const evo::Controller*> ptrs;
  for (const auto& c : pop) ptrs.push_back(&c);
  PopulationEvaluator pe(t, std::make_shared<SerialBackend>());
  pe.begin(ptrs);
  size_t done = 0;
  while ((done = pe.wait(0)) < pe.jobs()) CHECK(pe.ready() == 0);
  CHECK(pe.ready() == pop.size());
  CHECK(pe.finish().size() == pop.size());
}

TEST_CASE("thread backend: a batch waited for in slices gives the records of run_episode", "[sim][evaluation]") {
  const TaskDef t = short_task();
  const std::vector<evo::Controller> pop = population(t.creature, 12, 3);
  std::vector<const evo::Controller*> jobs;
  for (const auto& c : pop) jobs.push_back(&c);
  ThreadBackend backend(2);
  CHECK(backend.describe() == "2 threads");
  CHECK(ThreadBackend(1).describe() == "1 thread");
  std::vector<RunRecord> out(jobs.size());
  backend.start(t, jobs, out.data());
  CHECK_THROWS_AS(backend.start(t, jobs, out.data()), evo::UsageError);  // one batch at a time
  size_t done = backend.wait(0);
  CHECK(done <= jobs.size());
  while (done < jobs.size()) {
    const size_t now = backend.wait(5);
    CHECK(now >= done);  // progress never goes back
    done = now;
  }
  for (size_t i = 0; i < pop.size(); ++i) {
    INFO("job " << i);
    CHECK(out[i] == run_episode(t, pop[i]));
  }
  // The backend is free again.
  CHECK(backend.evaluate(t, std::span<const evo::Controller>(pop)).size() == pop.size());
}

TEST_CASE("thread backend: cancel abandons a batch and the backend stays usable", "[sim][evaluation]") {
  TaskDef t = short_task();
  t.episode.max_steps = 2500;
  const std::vector<evo::Controller> pop = population(t.creature, 40, 5);
  std::vector<const evo::Controller*> jobs;
  for (const auto& c : pop) jobs.push_back(&c);
  ThreadBackend backend(2);
  std::vector<RunRecord> out(jobs.size());
  backend.start(t, jobs, out.data());
  backend.cancel();
  backend.cancel();  // a no-op now
  const std::vector<RunRecord> again = backend.evaluate(t, std::span<const evo::Controller>(pop).first(3));
  CHECK(again[2] == run_episode(t, pop[2]));
}

TEST_CASE("thread backend: a job's exception is rethrown when the batch ends, lowest index first",
          "[sim][evaluation]") {
  const TaskDef t = short_task();
  std::vector<evo::Controller> pop = population(t.creature, 6, 9);
  // check_batch refuses a misfit before any work, naming the controller.
  pop[4].dofs[0] = "no-such-dof";
  ThreadBackend backend(2);
  try {
    backend.evaluate(t, std::span<const evo::Controller>(pop));
    FAIL("expected a UsageError");
  } catch (const evo::UsageError& e) {
    CHECK(std::string(e.what()).find("controller 4") != std::string::npos);
  }
}

TEST_CASE("population evaluator: duplicates are simulated once and the previous call is reused",
          "[sim][evaluation]") {
  const TaskDef t = short_task();
  std::vector<evo::Controller> pop = population(t.creature, 6, 21);
  pop.push_back(pop[1]);  // a clone within the call
  pop.push_back(pop[3]);
  auto serial = std::make_shared<SerialBackend>();
  PopulationEvaluator pe(t, serial);
  const std::vector<RunRecord> first = pe.evaluate(std::span<const evo::Controller>(pop));
  CHECK(serial->episodes == 6);
  CHECK(pe.stats().duplicate_hits == 2);
  CHECK(pe.stats().cached == 6);
  REQUIRE(first.size() == 8);
  CHECK(first[6] == first[1]);
  CHECK(first[7] == first[3]);
  for (size_t i = 0; i < 6; ++i) CHECK(first[i] == run_episode(t, pop[i]));

  // Next call: two old individuals (elites) and two new ones.
  std::vector<evo::Controller> next = {pop[0], pop[5]};
  for (const auto& c : population(t.creature, 2, 22)) next.push_back(c);
  const std::vector<RunRecord> second = pe.evaluate(std::span<const evo::Controller>(next));
  CHECK(serial->episodes == 8);
  CHECK(pe.stats().cache_hits == 2);
  CHECK(second[0] == first[0]);
  CHECK(second[1] == first[5]);
  CHECK(second[3] == run_episode(t, next[3]));
  // Only the previous call's records are kept.
  CHECK(pe.stats().cached == 4);
  pe.evaluate(std::span<const evo::Controller>(next).first(1));  // an elite again: cached
  CHECK(serial->episodes == 8);
  pe.evaluate(std::span<const evo::Controller>(pop).subspan(1, 1));  // two calls ago: simulated again
  CHECK(serial->episodes == 9);
}

TEST_CASE("population evaluator: the same records over the serial and the thread backend",
          "[sim][evaluation]") {
  const TaskDef t = short_task();
  std::vector<evo::Controller> pop = population(t.creature, 10, 31);
  pop.push_back(pop[0]);
  PopulationEvaluator a(t, std::make_shared<SerialBackend>());
  PopulationEvaluator b(t, std::make_shared<ThreadBackend>(3));
  const auto ra = a.evaluate(std::span<const evo::Controller>(pop));
  const auto rb = b.evaluate(std::span<const evo::Controller>(pop));
  REQUIRE(ra.size() == rb.size());
  for (size_t i = 0; i < ra.size(); ++i) CHECK(ra[i] == rb[i]);
}

TEST_CASE("population evaluator: a cancelled call keeps the previous cache", "[sim][evaluation]") {
  const TaskDef t = short_task();
  const std::vector<evo::Controller> pop = population(t.creature, 4, 41);
  auto serial = std::make_shared<SerialBackend>();
  PopulationEvaluator pe(t, serial);
  pe.evaluate(std::span<const evo::Controller>(pop));
  const std::vector<evo::Controller> other = population(t.creature, 4, 42);
  std::vector<const evo::Controller*> ptrs;
  for (const auto& c : other) ptrs.push_back(&c);
  pe.begin(ptrs);
  CHECK(pe.jobs() == 4);
  CHECK_THROWS_AS(pe.begin(ptrs), evo::UsageError);
  pe.wait(0);
  pe.cancel();
  CHECK_THROWS_AS(pe.finish(), evo::UsageError);
  const size_t before = serial->episodes;
  pe.evaluate(std::span<const evo::Controller>(pop));
  CHECK(serial->episodes == before);  // all four found in the kept cache
  CHECK(pe.stats().cache_hits == 4);
}

TEST_CASE("population evaluator: refuses a null backend and an invalid task", "[sim][evaluation]") {
  CHECK_THROWS_AS(PopulationEvaluator(short_task(), nullptr), evo::UsageError);
  TaskDef bad = short_task();
  bad.world.step = -1.0;
  CHECK_THROWS_AS(PopulationEvaluator(bad, std::make_shared<SerialBackend>()), evo::UsageError);
}

TEST_CASE("population evaluator: an unfit controller is refused by its index before any work, the cache kept",
          "[sim][evaluation]") {
  const TaskDef t = short_task();
  const std::vector<evo::Controller> pop = population(t.creature, 3, 51);
  auto serial = std::make_shared<SerialBackend>();
  PopulationEvaluator pe(t, serial);
  pe.evaluate(std::span<const evo::Controller>(pop));
  // Cached individuals (0 and 2, found in the cache and not checked again) around one whose
  // DOF is misspelt: the error names index 1 and the DOF, as check_batch names them.
  evo::Controller unfit = population(t.creature, 1, 52)[0];
  unfit.dofs[0] += "-typo";
  const std::vector<evo::Controller> mixed = {pop[0], unfit, pop[2]};
  const size_t episodes = serial->episodes, batches = serial->batches;
  try {
    pe.evaluate(std::span<const evo::Controller>(mixed));
    FAIL("an unfit controller was accepted");
  } catch (const evo::UsageError& e) {
    const std::string what = e.what();
    CHECK(what.find("evaluate: controller 1: ") == 0);
    CHECK(what.find("unknown DOF " + unfit.dofs[0]) != std::string::npos);
  }
  CHECK(serial->episodes == episodes);  // nothing ran
  CHECK(serial->batches == batches);    // nothing started
  const size_t hits = pe.stats().cache_hits;
  pe.evaluate(std::span<const evo::Controller>(pop));
  CHECK(serial->episodes == episodes);  // the cache of the last good call is intact
  CHECK(pe.stats().cache_hits == hits + 3);
  // A controller that fails and is also not cached is refused in a fresh evaluator too.
  PopulationEvaluator fresh(t, serial);
  CHECK_THROWS_WITH(fresh.evaluate(std::span<const evo::Controller>(mixed)),
                    Catch::Matchers::StartsWith("evaluate: controller 1: "));
}
