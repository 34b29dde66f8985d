// evomotion sim: evaluation, a part of the sim engine's API (sim/sim.hpp includes it at its
// end, and it includes sim/sim.hpp): the EvaluationBackend interface, the thread backend and
// the PopulationEvaluator (sim/thread_backend.cpp, sim/population_evaluator.cpp; docs/ARCHITECTURE.md,
// "Evaluation").
#pragma once

#include "sim/sim.hpp"

namespace evo::sim {

// ---------------------------------------------------------------------------
// Evaluation: backends, and the population evaluator over them
// ---------------------------------------------------------------------------
// docs/ARCHITECTURE.md, "Evaluation". A backend runs batches of (task, controller) jobs
// wherever its episodes run (threads of this process, MPI ranks); the population evaluator
// adds the evaluation policy every driver shares: equal controllers simulated once, records
// of the previous call reused. Records are a pure function of (task, controller), so neither
// the backend, its parallelism nor the order of jobs changes them.

/// Wall-clock split of a backend's work (sim/timing.hpp, which defines it): for benchmarks,
/// never part of a RunRecord.
struct EvaluatorTiming;

/// Throws evo::UsageError if the task's definitions do not validate, or (naming the job's
/// index) if a job is null or its controller does not fit the creature.
void check_batch(const TaskDef& task, std::span<const evo::Controller* const> jobs);

/// Where episodes run (in the style of Operon's EvaluatorBase and Box2D's task callbacks).
/// A batch is started, then waited for in slices, so that a caller can poll for interrupts
/// and report progress while it runs; one batch at a time. Implementations: ThreadBackend
/// here, the MPI backend in cluster/.
class EvaluationBackend {
 public:
  /// Backends are used through pointers to this base.
  virtual ~EvaluationBackend() = default;
  /// What it is, for progress lines and profiles: "2 threads", "4 ranks (3 workers x 1 thread)".
  virtual std::string describe() const = 0;
  /// How many episodes it runs at once (threads, or ranks times threads).
  virtual unsigned parallelism() const = 0;
  /// Starts a batch: out[i] becomes the record of *jobs[i]. The task, the controllers and
  /// `out` must stay alive and unchanged until wait() has returned jobs.size() or cancel()
  /// has returned. The jobs must have passed check_batch. UsageError if a batch is running.
  virtual void start(const TaskDef& task, std::span<const evo::Controller* const> jobs, RunRecord* out) = 0;
  /// Waits at most `timeout_ms` milliseconds (0: only looks) and returns the number of jobs
  /// of the batch finished so far. Once every job has finished the batch is over: an
  /// exception a job threw is rethrown then (the lowest index wins).
  virtual size_t wait(long timeout_ms) = 0;
  /// The number of leading jobs of the current batch that finished without error: out[i] for
  /// i below it is final and may be read while the batch still runs (from the thread that
  /// calls wait). It never decreases during a batch and is at most wait(0). A backend that
  /// does not track it returns 0, and records are then known only once wait() returned all.
  virtual size_t ready() const { return 0; }
  /// Whether job `i` of the current batch finished without error: out[i] is then final and may
  /// be read while the batch still runs (from the thread that calls wait), whatever the jobs
  /// before it do. By default, i < ready(). For StreamEvaluator.
  virtual bool finished(size_t i) const { return i < ready(); }
  /// Starts an open batch, one that grows: jobs[i] and out[i] for i below `capacity` are the
  /// caller's arrays, and only the first `count` jobs are handed out until extend() says more
  /// are set. wait() returns the jobs finished so far and never ends an open batch (nor
  /// rethrows its errors: a job that threw is never finished()); cancel() ends it. Returns
  /// false, starting nothing, if the backend has no open batches (the default): StreamEvaluator
  /// then runs consecutive batches.
  virtual bool start_open(const TaskDef& task, const evo::Controller* const* jobs, RunRecord* out, size_t count,
                          size_t capacity) {
    (void)task, (void)jobs, (void)out, (void)count, (void)capacity;
    return false;
  }
  /// The open batch's first `count` jobs are set (count at most its capacity, never less than before).
  virtual void extend(size_t count) { (void)count; }
  /// Whether job i of an open batch threw (its error is then lost; the record is not final).
  virtual bool failed(size_t i) const { (void)i; return false; }
  /// Abandons the current batch: hands out no more of its jobs and returns once none runs.
  /// Its records are then unspecified. A no-op without a batch.
  virtual void cancel() = 0;
  /// Switches wall-clock timing of episodes on or off and clears what timing() holds.
  /// Records are the same either way. Not during a batch.
  virtual void set_timing(bool on) = 0;
  /// What was measured since set_timing(true).
  virtual EvaluatorTiming timing() const = 0;
  /// Backend-specific counters as (name, value) pairs, e.g. the MPI backend's bytes sent and
  /// received (docs/cluster.md); none by default.
  virtual std::vector<std::pair<std::string, double>> counters() const { return {}; }

  /// Runs a whole batch: check_batch, start, wait until every job is done.
  std::vector<RunRecord> evaluate(const TaskDef& task, std::span<const evo::Controller* const> jobs);
  /// Same, on controllers by value.
  std::vector<RunRecord> evaluate(const TaskDef& task, std::span<const evo::Controller> controllers);
};

/// A pool of worker threads in this process. Each worker owns its ODE thread data; each
/// episode its own world and threading implementation. Jobs are handed out one at a time by
/// an atomic counter and each record goes to its job's slot.
class ThreadBackend : public EvaluationBackend {
 public:
  /// Starts `threads` workers (0: std::thread::hardware_concurrency(), at least 1).
  explicit ThreadBackend(unsigned threads = 0);
  /// Abandons any batch, stops and joins the workers.
  ~ThreadBackend() override;
  /// Not copyable: it owns threads.
  ThreadBackend(const ThreadBackend&) = delete;
  /// Not copyable: it owns threads.
  ThreadBackend& operator=(const ThreadBackend&) = delete;
  /// Number of worker threads.
  unsigned threads() const;
  /// "N thread(s)".
  std::string describe() const override;
  /// threads().
  unsigned parallelism() const override;
  /// See EvaluationBackend::start.
  void start(const TaskDef& task, std::span<const evo::Controller* const> jobs, RunRecord* out) override;
  /// See EvaluationBackend::wait.
  size_t wait(long timeout_ms) override;
  /// The leading jobs finished without error (EvaluationBackend::ready).
  size_t ready() const override;
  /// Job i finished without error (EvaluationBackend::finished).
  bool finished(size_t i) const override;
  /// An open batch (EvaluationBackend::start_open): idle workers wait for extend().
  bool start_open(const TaskDef& task, const evo::Controller* const* jobs, RunRecord* out, size_t count,
                  size_t capacity) override;
  /// See EvaluationBackend::extend.
  void extend(size_t count) override;
  /// See EvaluationBackend::failed.
  bool failed(size_t i) const override;
  /// See EvaluationBackend::cancel.
  void cancel() override;
  /// See EvaluationBackend::set_timing.
  void set_timing(bool on) override;
  /// Summed over the workers.
  EvaluatorTiming timing() const override;
  using EvaluationBackend::evaluate;

 private:
  struct Pool;                 // workers, job queue and synchronisation (thread_backend.cpp)
  std::unique_ptr<Pool> pool_; // the pool
};

/// Appends the wire form of a task to `out` (for backends whose episodes run in another
/// process). Every field travels as its bit pattern: decoding gives a bit-identical value.
void encode(std::string& out, const TaskDef& task);
/// Appends the wire form of a controller (its DOF names and flat postfix genomes).
void encode(std::string& out, const evo::Controller& controller);
/// Appends the wire form of a run record.
void encode(std::string& out, const RunRecord& record);
/// Decodes a whole task (UsageError if truncated, malformed, or the task does not validate).
TaskDef decode_task(std::string_view bytes);
/// Decodes a whole controller (UsageError if truncated or malformed).
evo::Controller decode_controller(std::string_view bytes);
/// Decodes a whole run record (UsageError if truncated or malformed).
RunRecord decode_run_record(std::string_view bytes);

/// What a PopulationEvaluator has done over its life.
struct EvaluationStats {
  size_t evaluated = 0;       ///< individuals asked for
  size_t cache_hits = 0;      ///< answered by a record of the previous call
  size_t duplicate_hits = 0;  ///< answered by an equal controller earlier in the same call
  size_t simulated = 0;       ///< episodes run on the backend
  size_t cached = 0;          ///< records held now for the next call
  /// Wall seconds from the start of each call's jobs until wait() saw the last one finish:
  /// the time episodes could run. What a driver spends outside it is serial (docs/cluster.md).
  double running_seconds = 0.0;
};

/// The evaluation policy of an evolution over a backend: one task; in each call, controllers
/// equal to one of the previous call (elites and clones recur one generation later: found by
/// hash, verified by equality) or to an earlier one of the same call are not simulated again.
/// Only the previous call's records are kept (all 25,000 records of a 500 x 50 run would
/// cost about 700 MB). A call is begin(), wait() in slices, finish(); evaluate() does all three.
class PopulationEvaluator {
 public:
  /// Evaluates on `task` (validated here: UsageError) through `backend` (not null).
  PopulationEvaluator(TaskDef task, std::shared_ptr<EvaluationBackend> backend);
  /// Abandons a call in progress.
  ~PopulationEvaluator();
  /// Not copyable: a call in progress points into it.
  PopulationEvaluator(const PopulationEvaluator&) = delete;
  /// Not copyable.
  PopulationEvaluator& operator=(const PopulationEvaluator&) = delete;
  /// The task every run uses.
  const TaskDef& task() const { return task_; }
  /// The backend.
  EvaluationBackend& backend() { return *backend_; }
  /// Checks the population (UsageError naming the index), resolves each individual to a
  /// cached record, an earlier equal individual or a new job, and starts the jobs. The
  /// controllers must stay alive and unchanged until finish() or cancel().
  void begin(std::span<const evo::Controller* const> population);
  /// The number of episodes this call simulates (its distinct, uncached controllers).
  size_t jobs() const { return jobs_.size(); }
  /// For each job of the call in progress, in the order the backend is given them, the
  /// individual whose controller it runs (the first of equal ones). For profiles (bench/).
  std::vector<size_t> job_individuals() const;
  /// The backend's wait: jobs finished so far (rethrows a job's error once all are done).
  size_t wait(long timeout_ms);
  /// The number of leading individuals of the call whose records are known (cached, or their
  /// job finished: EvaluationBackend::ready), so that a caller can score them while the rest
  /// run. Equals the population size once wait() returned jobs(). Never decreases.
  size_t ready();
  /// The record of individual `i` < ready() of the call in progress: the one finish() returns.
  const RunRecord& record(size_t i) const;
  /// Abandons the call (the cache stays the previous call's).
  void cancel();
  /// After wait() returned jobs(): one record per individual of begin()'s population; the
  /// cache becomes this call's records.
  std::vector<RunRecord> finish();
  /// begin, wait until done, finish.
  std::vector<RunRecord> evaluate(std::span<const evo::Controller* const> population);
  /// Same, on controllers by value.
  std::vector<RunRecord> evaluate(std::span<const evo::Controller> population);
  /// Counters so far.
  EvaluationStats stats() const;

 private:
  void stop_clock();          // adds the running call's time to stats_.running_seconds
  struct Entry {              // one cached run
    evo::Controller controller;
    RunRecord record;
  };
  TaskDef task_;
  std::shared_ptr<EvaluationBackend> backend_;
  std::vector<std::pair<uint64_t, Entry>> cache_;    // sorted by hash: the previous call's records
  // The call in progress.
  bool active_ = false;
  std::vector<const evo::Controller*> population_;
  std::vector<uint64_t> hashes_;                     // per individual
  std::vector<long> cached_;                         // per individual: index into cache_, or -1
  std::vector<long> job_of_;                         // per individual: job index, or -1
  std::vector<const evo::Controller*> jobs_;         // distinct uncached controllers
  std::vector<RunRecord> records_;                   // one per job
  size_t ready_ = 0;                                 // individuals known to ready()
  std::chrono::steady_clock::time_point started_;    // when the call's jobs were started
  bool running_ = false;                             // jobs started and not all seen finished
  EvaluationStats stats_;
};

/// Evaluations kept in flight one by one, for an asynchronous steady-state run (docs/evolution.md,
/// "Asynchronous steady state"): submit() a controller under an id of the caller's; wait()
/// reports the ids whose records have come in since the last call, in the order it saw them;
/// take() hands a record over. No cache and no folding of equal controllers. With a capacity,
/// on a backend with open batches (the thread and MPI backends), every job joins one open batch;
/// otherwise the jobs submitted while a batch runs start as the backend's next batch the moment
/// the running one ends. Records are seen as each job finishes (EvaluationBackend::finished),
/// not at the end of its batch (sim/stream_evaluator.cpp).
class StreamEvaluator {
 public:
  /// Evaluates on `task` (validated here: UsageError) through `backend` (not null). With a
  /// `capacity` > 0 and a backend that has open batches (EvaluationBackend::start_open), every
  /// job runs in one open batch and starts as soon as a slot is free: at most `capacity` jobs
  /// over the stream's life (submit refuses more).
  StreamEvaluator(TaskDef task, std::shared_ptr<EvaluationBackend> backend, size_t capacity = 0);
  /// Abandons what is in flight.
  ~StreamEvaluator();
  /// Not copyable: a batch in progress points into it.
  StreamEvaluator(const StreamEvaluator&) = delete;
  /// Not copyable.
  StreamEvaluator& operator=(const StreamEvaluator&) = delete;
  /// The task every run uses.
  const TaskDef& task() const { return task_; }
  /// Queues `controller` as job `id` (UsageError if it does not fit the task, or `id` is in
  /// flight or finished and not taken). It starts at once if no batch runs, else with the next.
  void submit(uint64_t id, evo::Controller controller);
  /// Drives the evaluation for at most `timeout_ms` (0: only looks) and returns the ids that
  /// finished since the last call, in the order seen (ties in one look: submission order);
  /// returns as soon as there is one. Rethrows a job's error (the backend's batch is then over).
  std::vector<uint64_t> wait(long timeout_ms);
  /// The record of finished id `id` (UsageError if it is not finished or was taken).
  RunRecord take(uint64_t id);
  /// Jobs submitted and not taken.
  size_t in_flight() const { return in_flight_; }
  /// Abandons every job in flight (finished ones not taken included).
  void cancel();
  /// Episodes started on the backend so far.
  size_t simulated() const { return simulated_; }

 private:
  void start_batch();  // the queued jobs as the backend's next batch
  void collect(bool all);  // finished jobs of the running batch into done_
  void collect_open();     // finished jobs of the open batch into done_
  // The open batch (capacity_ > 0 and the backend has them).
  size_t capacity_ = 0;
  bool open_ = false;                                // start_open succeeded
  size_t count_ = 0;                                 // jobs set
  std::vector<uint64_t> open_ids_;
  std::vector<std::unique_ptr<evo::Controller>> open_controllers_;
  std::vector<const evo::Controller*> open_jobs_;
  std::vector<RunRecord> open_out_;
  std::vector<size_t> open_pending_;                 // indices not finished yet
  TaskDef task_;
  std::shared_ptr<EvaluationBackend> backend_;
  std::vector<std::pair<uint64_t, std::unique_ptr<evo::Controller>>> queued_;  // not started yet
  // The running batch.
  bool running_ = false;
  std::vector<uint64_t> batch_ids_;
  std::vector<std::unique_ptr<evo::Controller>> batch_controllers_;
  std::vector<const evo::Controller*> batch_jobs_;
  std::vector<RunRecord> batch_out_;
  std::vector<uint8_t> seen_;                        // per job of the batch: collected
  std::vector<std::pair<uint64_t, RunRecord>> done_; // finished, not taken
  std::vector<uint64_t> fresh_;                      // finished since the last wait()
  size_t in_flight_ = 0;
  size_t simulated_ = 0;
};

}  // namespace evo::sim
