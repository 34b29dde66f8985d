// A worker rank: the handshake, then a loop that evaluates the chunks rank 0 sends with a
// local thread backend and sends back their run records. It never calls Scheme (Guile is not
// even booted in a worker). While idle it polls with a growing sleep (20 us to 2 ms) rather
// than spinning inside a blocking receive, so idle workers leave the cores to rank 0's serial
// work on an oversubscribed machine.
#include <mpi.h>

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

int run_worker(const Options& options) {
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  send(build_identity(), 0, kHello);
  std::string buf;
  {
    MPI_Status st;
    MPI_Probe(0, kVerdict, MPI_COMM_WORLD, &st);
    receive(st, buf);
    if (buf.empty() || buf[0] != 1) {
      // Rank 0 prints the refusal and aborts the job; say it here too, in case it cannot.
      std::fprintf(stderr, "evomotion: rank %d refused by rank 0: %s\n", rank, buf.size() > 1 ? buf.c_str() + 1 : "");
      return 1;
    }
  }
  sim::ThreadBackend local(options.worker_threads);
  sim::TaskDef task;
  uint64_t task_version = 0;
  std::vector<evo::Controller> controllers;
  std::string out;
  auto idle = std::chrono::microseconds(20);
  for (;;) {
    int flag = 0;
    MPI_Status st;
    MPI_Iprobe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
    if (!flag) {
      std::this_thread::sleep_for(idle);
      idle = std::min(idle * 2, std::chrono::microseconds(2000));
      continue;
    }
    idle = std::chrono::microseconds(20);
    receive(st, buf);
    if (st.MPI_TAG == kStop) break;
    try {
      Cursor c{buf};
      if (st.MPI_TAG == kTask) {
        task_version = c.u64();
        task = sim::decode_task(buf.substr(c.at));
        continue;
      }
      if (st.MPI_TAG != kChunk) throw std::runtime_error("unexpected message tag " + std::to_string(st.MPI_TAG));
      const uint64_t batch = c.u64();
      const uint64_t version = c.u64();
      const uint64_t first = c.u64();
      const uint64_t count = c.u64();
      out.clear();
      put_u64(out, batch);
      put_u64(out, first);
      put_u64(out, count);
      std::string error;
      if (version != task_version) error = "worker holds task version " + std::to_string(task_version) +
                                           ", the chunk needs " + std::to_string(version);
      controllers.clear();
      for (uint64_t i = 0; i < count && error.empty(); ++i) controllers.push_back(sim::decode_controller(c.bytes()));
      std::vector<sim::RunRecord> records;
      if (error.empty()) {
        try {
          records = local.evaluate(task, std::span<const evo::Controller>(controllers));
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
      std::fprintf(stderr, "evomotion: rank %d: %s\n", rank, e.what());
      MPI_Abort(MPI_COMM_WORLD, 1);
    }
  }
  return 0;
}

}  // namespace evo::cluster
