// A worker rank: the handshake, then a loop that evaluates the chunks rank 0 sends with a
// local thread backend and sends back their run records. It never calls Scheme (Guile is not
// even booted in a worker). While idle it polls with a growing sleep (20 us to 2 ms) rather
// than spinning inside a blocking receive, so idle workers leave the cores to rank 0's serial
// work on an oversubscribed machine.
#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <string>
#include <thread>
#include <vector>

#include "cluster/cluster.hpp"
#include "cluster/protocol.hpp"

namespace evo::cluster {

using namespace detail;

namespace {

using Clock = std::chrono::steady_clock;

/// Evaluates `controllers` on `local`, sending rank 0 an Alive message every second until
/// they are done (rank 0 bounds a worker's silence, not its episodes' length).
std::vector<sim::RunRecord> evaluate_alive(sim::ThreadBackend& local, const sim::TaskDef& task,
                                           const std::vector<evo::Controller>& controllers) {
  std::vector<const evo::Controller*> jobs;
  jobs.reserve(controllers.size());
  for (const evo::Controller& c : controllers) jobs.push_back(&c);
  sim::check_batch(task, jobs);
  std::vector<sim::RunRecord> records(jobs.size());
  if (jobs.empty()) return records;
  local.start(task, jobs, records.data());
  auto last = Clock::now();
  while (local.wait(100) < jobs.size())
    if (Clock::now() - last >= std::chrono::seconds(1)) {
      send(std::string(), 0, kAlive);
      last = Clock::now();
    }
  return records;
}

}  // namespace

int run_worker(const Options& options) {
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  const double timeout = options.timeout_seconds;
  std::string buf;
  {
    // The handshake: rank 0's nonce, then the identity and the answer computed over this
    // process's own executable file, then the verdict. Each wait is bounded.
    MPI_Status st;
    if (!probe_for(0, kChallenge, timeout, st)) {
      std::fprintf(stderr, "evomotion: rank %d: no handshake from rank 0 within %u s (EVO_MPI_TIMEOUT)\n", rank,
                   options.timeout_seconds);
      return 1;
    }
    try {
      receive(st, buf, static_cast<int>(kNonceBytes));
    } catch (const std::exception&) {
    }
    if (buf.size() != kNonceBytes)
      abort_job("rank " + std::to_string(rank) + ": rank 0's challenge is " + std::to_string(buf.size()) +
                    " bytes, not " + std::to_string(kNonceBytes),
                4);
    const std::string identity = build_identity();
    std::string hello;
    put_bytes(hello, identity);
    hello += handshake_answer(buf, identity, file_digest("/proc/self/exe"));
    send(hello, 0, kHello);
    if (!probe_for(0, kVerdict, timeout, st)) {
      std::fprintf(stderr, "evomotion: rank %d: no verdict from rank 0 within %u s (EVO_MPI_TIMEOUT)\n", rank,
                   options.timeout_seconds);
      return 1;
    }
    try {
      receive(st, buf, kMaxHelloBytes);
    } catch (const std::exception& e) {
      abort_job("rank " + std::to_string(rank) + ": rank 0's verdict: " + e.what(), 4);
    }
    if (buf.empty() || buf[0] != 1) {
      // Rank 0 prints the refusal and aborts the job; say it here too, in case it cannot.
      std::fprintf(stderr, "evomotion: rank %d refused by rank 0: %s\n", rank, buf.size() > 1 ? buf.c_str() + 1 : "");
      return 1;
    }
  }
  sim::ThreadBackend local(options.worker_threads);
  sim::TaskDef task;
  uint64_t task_version = 0;
  bool have_task = false;
  std::vector<evo::Controller> controllers;
  std::string out;
  auto idle = std::chrono::microseconds(20);
  for (;;) {
    // Rank 0 may be busy with Scheme work between batches for any time: this wait has no
    // bound (if rank 0 dies, the launcher ends the job).
    int flag = 0;
    MPI_Status st;
    MPI_Iprobe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
    if (!flag) {
      std::this_thread::sleep_for(idle);
      idle = std::min(idle * 2, std::chrono::microseconds(2000));
      continue;
    }
    idle = std::chrono::microseconds(20);
    try {
      receive(st, buf);
      if (st.MPI_TAG == kStop) break;
      Cursor c{buf};
      if (st.MPI_TAG == kTask) {
        task_version = c.u64();
        task = sim::decode_task(buf.substr(c.at));
        have_task = true;
        continue;
      }
      if (st.MPI_TAG != kChunk) throw std::runtime_error("unexpected message tag " + std::to_string(st.MPI_TAG));
      const uint64_t batch = c.u64();
      const uint64_t version = c.u64();
      const uint64_t first = c.u64();
      const uint64_t count = c.u64();
      // Each job is at least its 8-byte length: a count the message cannot hold is malformed.
      if (count == 0 || count > c.left() / 8)
        throw std::runtime_error("a chunk of " + std::to_string(count) + " jobs in " + std::to_string(buf.size()) +
                                 " bytes");
      out.clear();
      put_u64(out, batch);
      put_u64(out, first);
      put_u64(out, count);
      std::string error;
      if (!have_task || version != task_version)
        error = "worker holds task version " + std::to_string(task_version) + ", the chunk needs " +
                std::to_string(version);
      controllers.clear();
      for (uint64_t i = 0; i < count; ++i) {
        std::string_view bytes = c.bytes();
        if (error.empty()) controllers.push_back(sim::decode_controller(bytes));
      }
      c.end();
      std::vector<sim::RunRecord> records;
      if (error.empty()) {
        try {
          records = evaluate_alive(local, task, controllers);
        } catch (const std::exception& e) {
          error = e.what();
        }
      }
      std::string rec;
      for (uint64_t i = 0; i < count; ++i) {
        if (!error.empty()) {
          out.push_back(0);
          put_bytes(out, "rank " + std::to_string(rank) + ": " + error);
        } else {
          out.push_back(1);
          rec.clear();
          sim::encode(rec, records[i]);
          put_bytes(out, rec);
        }
      }
      send(out, 0, kResult);
    } catch (const std::exception& e) {
      abort_job("rank " + std::to_string(rank) + ": a malformed message from rank 0 (tag " +
                    std::to_string(st.MPI_TAG) + "): " + e.what(),
                1);
    }
  }
  return 0;
}

}  // namespace evo::cluster
