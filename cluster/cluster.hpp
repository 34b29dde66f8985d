// evomotion cluster: evaluation across MPI ranks (Open MPI).
//
// The contract of the cluster layer. `mpirun -np N evomotion script.scm` starts N copies of
// the executable: rank 0 boots Guile and runs the script (breeding, fitness lambdas, files);
// ranks 1..N-1 never boot Guile: they run run_worker(), which evaluates the episodes rank 0
// hands out and sends back run records. On rank 0, MpiBackend is a sim::EvaluationBackend, so
// `evolve` and every other driver use it unchanged. Records are a pure function of (task,
// controller), so results are bit-identical to the thread backend at any rank and thread
// count. cluster links sim and MPI only (no Guile). docs/cluster.md.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "sim/sim.hpp"

namespace evo::cluster {

/// True if this process was started by an MPI launcher (Open MPI's mpirun, or a PMI/PMIx
/// launcher such as Slurm's srun), judged from the environment; MPI is not initialised.
bool launched_under_mpi();

/// This process's place in the job.
struct Place {
  int rank = 0;  ///< MPI_COMM_WORLD rank
  int size = 1;  ///< number of ranks
};

/// Initialises MPI (MPI_THREAD_SERIALIZED) once and returns the rank and size. Throws
/// std::runtime_error if MPI cannot be initialised.
Place init(int* argc, char*** argv);

/// The identity every rank states at start: the program version, the wire format, the source
/// commit with a dirty flag and a digest of the uncommitted changes (as of the build), the
/// compiler and ODE's configuration. Mismatched binaries could give other records, so a worker
/// whose identity differs from rank 0's is refused; so is one whose answer to rank 0's nonce,
/// computed over its own executable file, differs (docs/cluster.md, "The handshake").
std::string build_identity();

/// How the ranks share the work (from the environment: docs/cluster.md).
struct Options {
  unsigned worker_threads = 1;  ///< threads per worker rank (EVO_MPI_WORKER_THREADS, 1..1024)
  unsigned root_threads = 0;    ///< rank 0's own evaluating threads (EVO_MPI_ROOT_THREADS, 0..1024)
  unsigned chunk = 0;           ///< jobs per message (EVO_MPI_CHUNK, 0: automatic)
  /// Seconds any wait for another rank may last (EVO_MPI_TIMEOUT, 1..86400, default 60): a
  /// worker's handshake, a worker holding chunks that sends nothing (no record and no alive
  /// message, which a busy worker sends every second), the end of the job's traffic at
  /// stop(), and a worker's wait for rank 0's challenge and verdict. Past it the job ends
  /// with a message naming the rank.
  unsigned timeout_seconds = 60;
};

/// Options from the environment; throws std::runtime_error naming a malformed variable.
Options options_from_environment();

/// Ranks 1..N-1: the handshake with rank 0, then evaluate until rank 0 says stop; returns the
/// process's exit status (0, or 1 after printing why to stderr). Never calls Scheme.
int run_worker(const Options& options);

/// Traffic and time counters of an MpiBackend (for bench/ and docs/cluster.md).
struct Traffic {
  uint64_t bytes_sent = 0;       ///< bytes rank 0 sent (tasks, controllers)
  uint64_t bytes_received = 0;   ///< bytes rank 0 received (run records)
  uint64_t messages = 0;         ///< messages sent and received
  uint64_t jobs_remote = 0;      ///< episodes run by worker ranks
  uint64_t jobs_local = 0;       ///< episodes run by rank 0's own threads
  double root_seconds = 0.0;     ///< rank 0's time encoding, decoding, sending and receiving
};

/// Rank 0's backend: hands the jobs of a batch out to the worker ranks in chunks as they
/// finish (two chunks in flight per worker, so a worker never waits for rank 0), and to rank
/// 0's own threads when Options::root_threads > 0. A task is sent to a worker only when it
/// differs from the last one that worker has; each controller goes once, to the rank that
/// runs it. One instance per process (it owns the conversation with the workers).
class MpiBackend : public sim::EvaluationBackend {
 public:
  /// Performs the handshake with every worker rank (refusing mismatched builds: the job is
  /// aborted with a message naming the rank and both identities; a rank silent for
  /// Options::timeout_seconds ends the job naming it).
  MpiBackend(Place place, Options options);
  /// Tells the workers to stop (they exit) if stop() was not called.
  ~MpiBackend() override;
  /// Not copyable.
  MpiBackend(const MpiBackend&) = delete;
  /// Not copyable.
  MpiBackend& operator=(const MpiBackend&) = delete;
  /// "N ranks (W workers x T threads[, rank 0 x R threads])".
  std::string describe() const override;
  /// Workers x worker threads + rank 0's threads.
  unsigned parallelism() const override;
  /// See sim::EvaluationBackend::start. Waits for a batch of another caller to end first.
  void start(const sim::TaskDef& task, std::span<const evo::Controller* const> jobs, sim::RunRecord* out) override;
  /// Drives the exchange for up to `timeout_ms`; see sim::EvaluationBackend::wait.
  size_t wait(long timeout_ms) override;
  /// The leading jobs whose records are in (sim::EvaluationBackend::ready).
  size_t ready() const override;
  /// Job i's record is in (sim::EvaluationBackend::finished).
  bool finished(size_t i) const override;
  /// An open batch (sim::EvaluationBackend::start_open): its jobs go out in chunks as extend()
  /// sets them, to any worker holding fewer than two chunks. Waits for another batch to end first.
  bool start_open(const sim::TaskDef& task, const evo::Controller* const* jobs, sim::RunRecord* out, size_t count,
                  size_t capacity) override;
  /// See sim::EvaluationBackend::extend: the new jobs are handed out at once.
  void extend(size_t count) override;
  /// See sim::EvaluationBackend::failed.
  bool failed(size_t i) const override;
  /// Stops handing out jobs; records still arriving for the batch are discarded.
  void cancel() override;
  /// Timing of rank 0's own threads only (workers' episodes are not timed).
  void set_timing(bool on) override;
  /// Rank 0's own threads' timing.
  sim::EvaluatorTiming timing() const override;
  /// Counters since construction.
  Traffic traffic() const;
  /// traffic() as (name, value) pairs: bytes-sent, bytes-received, messages, jobs-remote,
  /// jobs-local, root-seconds.
  std::vector<std::pair<std::string, double>> counters() const override;
  /// Sends every worker the stop message (idempotent).
  void stop();

 private:
  struct State;                    // MPI conversation (mpi_backend.cpp)
  std::unique_ptr<State> state_;
};

/// The process-wide backend of rank 0 in a job of more than one rank, or null (not under
/// MPI, or a job of one rank). Set by install().
std::shared_ptr<MpiBackend> current();

/// Rank 0 of an MPI job: makes the process's MpiBackend (the handshake) and registers an
/// atexit handler that stops the workers and finalises MPI. Returns it.
std::shared_ptr<MpiBackend> install(Place place, Options options);

/// Records the newest checkpoint file rank 0 has written completely, so that the message
/// printed when the job ends abnormally (a rank died and the launcher terminates rank 0) can
/// name it. Async-signal-safe to read; call from one thread.
void note_checkpoint(const std::string& path);

/// Installs SIGTERM/SIGHUP handlers on rank 0 that print which checkpoint to resume from
/// before the process ends (Open MPI terminates the surviving ranks when one dies).
void install_abnormal_end_message();

}  // namespace evo::cluster
