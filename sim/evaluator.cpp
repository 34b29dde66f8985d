// The evaluator: a fixed pool of worker threads mapping controllers to run
// records. Jobs are handed out by an atomic counter; each result goes to its
// individual's slot, so the outcome does not depend on which thread ran what.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "sim/ode_world.hpp"
#include "sim/sim.hpp"

namespace evo::sim {

struct Evaluator::Pool {
  std::vector<std::thread> workers;
  std::mutex call;  // serialises evaluate()

  std::mutex m;
  std::condition_variable wake, done;
  uint64_t batch = 0;       // incremented per evaluate() call
  bool stop = false;
  unsigned running = 0;     // workers still inside the current batch

  // The current batch (valid while running > 0).
  const TaskDef* task = nullptr;
  const evo::Controller* const* controllers = nullptr;
  size_t count = 0;
  RunRecord* out = nullptr;
  std::exception_ptr* errors = nullptr;
  std::atomic<size_t> next{0};

  bool timed = false;       // set_timing: time every episode into `timing`
  EvaluatorTiming timing;   // summed over workers, under m

  void work() {
    detail::ensure_ode_thread();
    uint64_t seen = 0;
    for (;;) {
      {
        std::unique_lock<std::mutex> lk(m);
        wake.wait(lk, [&] { return stop || batch != seen; });
        if (stop) break;
        seen = batch;
      }
      EvaluatorTiming mine;
      for (;;) {
        const size_t i = next.fetch_add(1, std::memory_order_relaxed);
        if (i >= count) break;
        try {
          if (timed) {
            const auto t0 = std::chrono::steady_clock::now();
            out[i] = run_episode_timed(*task, *controllers[i], &mine.steps);
            mine.episode_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            ++mine.episodes;
          } else {
            out[i] = run_episode(*task, *controllers[i]);
          }
        } catch (...) {
          errors[i] = std::current_exception();
        }
      }
      std::lock_guard<std::mutex> lk(m);
      if (timed) {
        timing.steps.steps += mine.steps.steps;
        timing.steps.total_seconds += mine.steps.total_seconds;
        timing.steps.world_step_seconds += mine.steps.world_step_seconds;
        timing.steps.genome_seconds += mine.steps.genome_seconds;
        timing.episode_seconds += mine.episode_seconds;
        timing.episodes += mine.episodes;
      }
      if (--running == 0) done.notify_all();
    }
    // ODE releases this thread's data itself at thread exit (dInitODE2(0)).
  }
};

Evaluator::Evaluator(unsigned threads) : pool_(std::make_unique<Pool>()) {
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  pool_->workers.reserve(threads);
  for (unsigned i = 0; i < threads; ++i) pool_->workers.emplace_back([p = pool_.get()] { p->work(); });
}

Evaluator::~Evaluator() {
  {
    std::lock_guard<std::mutex> lk(pool_->m);
    pool_->stop = true;
  }
  pool_->wake.notify_all();
  for (std::thread& t : pool_->workers) t.join();
}

unsigned Evaluator::threads() const { return static_cast<unsigned>(pool_->workers.size()); }

void Evaluator::set_timing(bool on) {
  std::lock_guard<std::mutex> lk(pool_->m);
  pool_->timed = on;
  pool_->timing = EvaluatorTiming{};
}

EvaluatorTiming Evaluator::timing() const {
  std::lock_guard<std::mutex> lk(pool_->m);
  return pool_->timing;
}

std::vector<RunRecord> Evaluator::evaluate(const TaskDef& task, std::span<const evo::Controller> controllers) {
  std::vector<const evo::Controller*> ptrs;
  ptrs.reserve(controllers.size());
  for (const evo::Controller& c : controllers) ptrs.push_back(&c);
  return evaluate(task, std::span<const evo::Controller* const>(ptrs));
}

std::vector<RunRecord> Evaluator::evaluate(const TaskDef& task, std::span<const evo::Controller* const> controllers) {
  std::lock_guard<std::mutex> serial(pool_->call);
  // Check everything on the calling thread first, so bad input fails fast and clearly.
  validate(task.world);
  validate(task.creature);
  validate(task.scene);
  validate(task.episode);
  for (size_t i = 0; i < controllers.size(); ++i) {
    if (!controllers[i]) throw evo::UsageError("Evaluator: controller " + std::to_string(i) + " is null");
    try {
      check_controller(task.creature, *controllers[i]);
    } catch (const evo::UsageError& e) {
      throw evo::UsageError("Evaluator: controller " + std::to_string(i) + ": " + e.what());
    }
  }
  std::vector<RunRecord> out(controllers.size());
  if (controllers.empty()) return out;
  std::vector<std::exception_ptr> errors(controllers.size());
  {
    std::lock_guard<std::mutex> lk(pool_->m);
    pool_->task = &task;
    pool_->controllers = controllers.data();
    pool_->count = controllers.size();
    pool_->out = out.data();
    pool_->errors = errors.data();
    pool_->next.store(0, std::memory_order_relaxed);
    pool_->running = static_cast<unsigned>(pool_->workers.size());
    ++pool_->batch;
  }
  pool_->wake.notify_all();
  {
    std::unique_lock<std::mutex> lk(pool_->m);
    pool_->done.wait(lk, [&] { return pool_->running == 0; });
    pool_->task = nullptr;
    pool_->controllers = nullptr;
    pool_->count = 0;
    pool_->out = nullptr;
    pool_->errors = nullptr;
  }
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
  return out;
}

}  // namespace evo::sim
