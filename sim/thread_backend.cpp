// The thread backend: a fixed pool of worker threads mapping controllers to run records.
// Jobs are handed out by an atomic counter; each record goes to its job's slot, so the
// outcome does not depend on which thread ran what. A batch is started, then waited for in
// slices (wait(timeout)), so the caller can poll for interrupts between slices.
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
#include "sim/timing.hpp"

namespace evo::sim {

EvaluatorTiming& EvaluatorTiming::operator+=(const EvaluatorTiming& o) {
  steps.steps += o.steps.steps;
  steps.total_seconds += o.steps.total_seconds;
  steps.world_step_seconds += o.steps.world_step_seconds;
  steps.genome_seconds += o.steps.genome_seconds;
  episode_seconds += o.episode_seconds;
  episodes += o.episodes;
  return *this;
}

void check_batch(const TaskDef& task, std::span<const evo::Controller* const> jobs) {
  validate(task);
  const ControllerChecker checker(task.creature);
  for (size_t i = 0; i < jobs.size(); ++i) {
    if (!jobs[i]) throw evo::UsageError("evaluate: job " + std::to_string(i) + " has no controller");
    // Consecutive jobs are usually views of one population: check each distinct object once.
    if (i > 0 && jobs[i] == jobs[i - 1]) continue;
    try {
      checker.check(*jobs[i]);
    } catch (const evo::UsageError& e) {
      throw evo::UsageError("evaluate: controller " + std::to_string(i) + ": " + e.what());
    }
  }
}

std::vector<RunRecord> EvaluationBackend::evaluate(const TaskDef& task,
                                                   std::span<const evo::Controller* const> jobs) {
  check_batch(task, jobs);
  std::vector<RunRecord> out(jobs.size());
  if (jobs.empty()) return out;
  start(task, jobs, out.data());
  while (wait(1000) < jobs.size()) {
  }
  return out;
}

std::vector<RunRecord> EvaluationBackend::evaluate(const TaskDef& task, std::span<const evo::Controller> controllers) {
  std::vector<const evo::Controller*> ptrs;
  ptrs.reserve(controllers.size());
  for (const evo::Controller& c : controllers) ptrs.push_back(&c);
  return evaluate(task, std::span<const evo::Controller* const>(ptrs));
}

struct ThreadBackend::Pool {
  std::vector<std::thread> workers;

  std::mutex m;
  std::condition_variable wake, done;
  uint64_t batch = 0;       // incremented per start()
  bool stop = false;
  bool active = false;      // a batch was started and not yet fully waited for or cancelled
  unsigned running = 0;     // workers still inside the current batch

  // The current batch (valid while active).
  const TaskDef* task = nullptr;
  const evo::Controller* const* jobs = nullptr;
  size_t count = 0;
  RunRecord* out = nullptr;
  std::vector<std::exception_ptr> errors;
  std::atomic<size_t> next{0};      // next job to hand out
  std::atomic<size_t> finished{0};  // jobs finished
  // Per job: 1 once out[i] is final (finished without error). Read by ready() on the waiting
  // thread, which alone advances `prefix` (the leading jobs known final) and resets both.
  std::unique_ptr<std::atomic<uint8_t>[]> final_flags;
  size_t flags_size = 0;
  size_t batch_size = 0;  // jobs of the last batch started (kept after it closes)
  size_t prefix = 0;

  // An open batch (start_open): jobs are handed out under `m` up to `count`, which extend()
  // raises; idle workers wait on `wake` until it does or the batch is cancelled.
  bool open = false;
  std::unique_ptr<std::atomic<uint8_t>[]> failed_flags;  // open batch: 1 if job i threw

  bool timed = false;       // set_timing: time every episode into `timing`
  EvaluatorTiming timing;   // summed over workers, under m

  void work() {
    detail::ensure_ode_thread();
    uint64_t seen = 0;
    bool open_batch = false;  // the batch joined is open (read under m)
    for (;;) {
      {
        std::unique_lock<std::mutex> lk(m);
        wake.wait(lk, [&] { return stop || batch != seen; });
        if (stop) break;
        seen = batch;
        open_batch = open;
      }
      EvaluatorTiming mine;
      for (;;) {
        size_t i;
        if (open_batch) {
          std::unique_lock<std::mutex> lk(m);
          wake.wait(lk, [&] { return stop || !open || next.load(std::memory_order_relaxed) < count; });
          if (stop || !open) break;
          i = next.fetch_add(1, std::memory_order_relaxed);
        } else {
          i = next.fetch_add(1, std::memory_order_relaxed);
          if (i >= count) break;
        }
        try {
          if (timed) {
            const auto t0 = std::chrono::steady_clock::now();
            out[i] = run_episode_timed(*task, *jobs[i], &mine.steps);
            mine.episode_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            ++mine.episodes;
          } else {
            out[i] = run_episode(*task, *jobs[i]);
          }
          final_flags[i].store(1, std::memory_order_release);
        } catch (...) {
          if (open_batch)
            failed_flags[i].store(1, std::memory_order_release);
          else
            errors[i] = std::current_exception();
        }
        if (open_batch) {
          finished.fetch_add(1, std::memory_order_acq_rel);
          continue;
        }
        if (finished.fetch_add(1, std::memory_order_acq_rel) + 1 == count) {
          std::lock_guard<std::mutex> lk(m);
          done.notify_all();
        }
      }
      std::lock_guard<std::mutex> lk(m);
      if (timed) timing += mine;
      if (--running == 0) done.notify_all();
    }
    // ODE releases this thread's data itself at thread exit (dInitODE2(0)).
  }

  /// Waits, under `lk`, until no worker is inside the batch, and forgets it.
  void close(std::unique_lock<std::mutex>& lk) {
    done.wait(lk, [&] { return running == 0; });
    active = false;
    task = nullptr;
    jobs = nullptr;
    count = 0;
    out = nullptr;
  }
};

ThreadBackend::ThreadBackend(unsigned threads) : pool_(std::make_unique<Pool>()) {
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  pool_->workers.reserve(threads);
  for (unsigned i = 0; i < threads; ++i) pool_->workers.emplace_back([p = pool_.get()] { p->work(); });
}

ThreadBackend::~ThreadBackend() {
  cancel();
  {
    std::lock_guard<std::mutex> lk(pool_->m);
    pool_->stop = true;
  }
  pool_->wake.notify_all();
  for (std::thread& t : pool_->workers) t.join();
}

unsigned ThreadBackend::threads() const { return static_cast<unsigned>(pool_->workers.size()); }
unsigned ThreadBackend::parallelism() const { return threads(); }

std::string ThreadBackend::describe() const {
  const unsigned n = threads();
  return std::to_string(n) + (n == 1 ? " thread" : " threads");
}

void ThreadBackend::set_timing(bool on) {
  std::lock_guard<std::mutex> lk(pool_->m);
  if (pool_->active) throw evo::UsageError("ThreadBackend::set_timing: a batch is running");
  pool_->timed = on;
  pool_->timing = EvaluatorTiming{};
}

EvaluatorTiming ThreadBackend::timing() const {
  std::lock_guard<std::mutex> lk(pool_->m);
  return pool_->timing;
}

bool ThreadBackend::start_open(const TaskDef& task, const evo::Controller* const* jobs, RunRecord* out, size_t count,
                              size_t capacity) {
  std::unique_lock<std::mutex> lk(pool_->m);
  if (pool_->active) throw evo::UsageError("ThreadBackend::start_open: a batch is already running");
  if (!jobs || !out || capacity == 0 || count > capacity)
    throw evo::UsageError("ThreadBackend::start_open: no arrays, or count above capacity");
  pool_->active = true;
  pool_->open = true;
  pool_->task = &task;
  pool_->jobs = jobs;
  pool_->count = count;
  pool_->out = out;
  pool_->errors.clear();
  pool_->final_flags = std::make_unique<std::atomic<uint8_t>[]>(capacity);
  pool_->failed_flags = std::make_unique<std::atomic<uint8_t>[]>(capacity);
  for (size_t i = 0; i < capacity; ++i) {
    pool_->final_flags[i].store(0, std::memory_order_relaxed);
    pool_->failed_flags[i].store(0, std::memory_order_relaxed);
  }
  pool_->flags_size = capacity;
  pool_->batch_size = capacity;
  pool_->prefix = 0;
  pool_->next.store(0, std::memory_order_relaxed);
  pool_->finished.store(0, std::memory_order_relaxed);
  pool_->running = static_cast<unsigned>(pool_->workers.size());
  ++pool_->batch;
  lk.unlock();
  pool_->wake.notify_all();
  return true;
}

void ThreadBackend::extend(size_t count) {
  {
    std::lock_guard<std::mutex> lk(pool_->m);
    if (!pool_->active || !pool_->open) throw evo::UsageError("ThreadBackend::extend: no open batch");
    if (count < pool_->count || count > pool_->flags_size)
      throw evo::UsageError("ThreadBackend::extend: count below the jobs set or above the capacity");
    pool_->count = count;
  }
  pool_->wake.notify_all();
}

bool ThreadBackend::failed(size_t i) const {
  const Pool& p = *pool_;
  return p.open && i < p.flags_size && p.failed_flags[i].load(std::memory_order_acquire);
}

void ThreadBackend::start(const TaskDef& task, std::span<const evo::Controller* const> jobs, RunRecord* out) {
  std::unique_lock<std::mutex> lk(pool_->m);
  if (pool_->active) throw evo::UsageError("ThreadBackend::start: a batch is already running");
  pool_->batch_size = 0;
  pool_->prefix = 0;
  if (jobs.empty()) return;
  if (!out) throw evo::UsageError("ThreadBackend::start: no output array");
  pool_->active = true;
  pool_->task = &task;
  pool_->jobs = jobs.data();
  pool_->count = jobs.size();
  pool_->out = out;
  pool_->errors.assign(jobs.size(), nullptr);
  if (pool_->flags_size < jobs.size()) {
    pool_->final_flags = std::make_unique<std::atomic<uint8_t>[]>(jobs.size());
    pool_->flags_size = jobs.size();
  }
  for (size_t i = 0; i < jobs.size(); ++i) pool_->final_flags[i].store(0, std::memory_order_relaxed);
  pool_->batch_size = jobs.size();
  pool_->next.store(0, std::memory_order_relaxed);
  pool_->finished.store(0, std::memory_order_relaxed);
  pool_->running = static_cast<unsigned>(pool_->workers.size());
  ++pool_->batch;
  lk.unlock();
  pool_->wake.notify_all();
}

size_t ThreadBackend::wait(long timeout_ms) {
  std::unique_lock<std::mutex> lk(pool_->m);
  if (!pool_->active) return pool_->finished.load(std::memory_order_acquire);
  if (pool_->open) {
    if (timeout_ms > 0) {
      const size_t before = pool_->finished.load(std::memory_order_acquire);
      lk.unlock();
      // Workers of an open batch do not signal each job: look every millisecond.
      const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
      while (pool_->finished.load(std::memory_order_acquire) == before && std::chrono::steady_clock::now() < until)
        std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
    return pool_->finished.load(std::memory_order_acquire);
  }
  const size_t count = pool_->count;
  auto all_done = [&] { return pool_->finished.load(std::memory_order_acquire) >= count; };
  if (timeout_ms > 0) pool_->done.wait_for(lk, std::chrono::milliseconds(timeout_ms), all_done);
  const size_t n = pool_->finished.load(std::memory_order_acquire);
  if (n < count) return n;
  pool_->close(lk);
  std::vector<std::exception_ptr> errors = std::move(pool_->errors);
  pool_->errors.clear();
  lk.unlock();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
  return n;
}

size_t ThreadBackend::ready() const {
  Pool& p = *pool_;
  // The flags and the prefix outlive the batch until the next start().
  while (p.prefix < p.batch_size && p.final_flags[p.prefix].load(std::memory_order_acquire)) ++p.prefix;
  return p.prefix;
}

bool ThreadBackend::finished(size_t i) const {
  const Pool& p = *pool_;
  return i < p.batch_size && p.final_flags[i].load(std::memory_order_acquire);
}

void ThreadBackend::cancel() {
  std::unique_lock<std::mutex> lk(pool_->m);
  if (!pool_->active) return;
  pool_->next.store(pool_->count, std::memory_order_relaxed);
  if (pool_->open) {
    pool_->open = false;  // idle workers leave the batch
    pool_->wake.notify_all();
  }
  pool_->close(lk);
  pool_->errors.clear();
}

}  // namespace evo::sim
