// tests/cluster/impostor.cpp: a misbehaving worker rank, for tools/mpi-test (docs/cluster.md).
//
//   test-cluster-impostor MODE [EVOMOTION]
//
// Run as rank 1 of an MPMD job whose rank 0 is the real evomotion. MODE:
//   foreign      says hello with an identity no evomotion build has (rank 0 must refuse it)
//   echo         says hello with the real build identity (this program links the same
//                cluster layer, so the text is rank 0's), answering the challenge over its own
//                executable: rank 0 must refuse it (echoing the identity is not enough)
//   silent       never says hello: MPI_Init, MPI_Finalize, exit 0 (rank 0 must end the job
//                after EVO_MPI_TIMEOUT, naming rank 1)
// and, after passing the handshake by answering over the bytes of EVOMOTION (as a worker
// running that very executable would), on its first chunk:
//   first-outside  a result whose first job is outside the batch
//   count-huge     a result claiming 2^40 jobs
//   truncated      a result that ends inside its first job
//   bad-flag       a job flag other than 0 and 1
//   bad-record     a record whose bytes do not decode
//   trailing       a well-formed result followed by extra bytes
//   wrong-batch    a result for a batch it was not sent
//   bad-tag        a message with a tag workers do not send
//   hang           never answers and sends no alive message
// Rank 0 must end the job with a message naming rank 1 in each case. The program then waits
// to be ended (at most 120 s).
#include <mpi.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>

#include "cluster/cluster.hpp"
#include "cluster/protocol.hpp"

using namespace evo::cluster::detail;

namespace {

void linger() {
  std::this_thread::sleep_for(std::chrono::seconds(120));
  std::fprintf(stderr, "impostor: nobody ended the job\n");
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  const std::string mode = argc > 1 ? argv[1] : "foreign";
  if (mode == "silent") {
    MPI_Finalize();
    return 0;
  }
  MPI_Status st;
  std::string nonce;
  MPI_Probe(0, kChallenge, MPI_COMM_WORLD, &st);
  receive(st, nonce);
  std::string hello;
  if (mode == "foreign") {
    put_bytes(hello, "evomotion 0.0.0-impostor wire 0");
    hello += std::string(kAnswerBytes, '\0');
  } else {
    const std::string identity = evo::cluster::build_identity();
    put_bytes(hello, identity);
    const char* exe = mode == "echo" ? "/proc/self/exe" : (argc > 2 ? argv[2] : "");
    hello += handshake_answer(nonce, identity, file_digest(exe));
  }
  send(hello, 0, kHello);
  MPI_Probe(0, kVerdict, MPI_COMM_WORLD, &st);
  std::string msg;
  receive(st, msg);
  const bool welcome = !msg.empty() && msg[0] == 1;
  std::printf("impostor: rank 0 %s\n", welcome ? "welcomed me" : "refused me");
  std::fflush(stdout);
  if (!welcome) {
    linger();
    MPI_Finalize();
    return 0;
  }
  for (;;) {  // the task, then the first chunk
    MPI_Probe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &st);
    receive(st, msg);
    if (st.MPI_TAG == kChunk) break;
    if (st.MPI_TAG == kStop) {
      MPI_Finalize();
      return 0;
    }
  }
  Cursor c{msg};
  const uint64_t batch = c.u64();
  (void)c.u64();  // task version
  const uint64_t first = c.u64();
  const uint64_t count = c.u64();
  std::string out;
  auto header = [&](uint64_t b, uint64_t f, uint64_t n) {
    put_u64(out, b);
    put_u64(out, f);
    put_u64(out, n);
  };
  auto error_jobs = [&](uint64_t n) {
    for (uint64_t i = 0; i < n; ++i) {
      out.push_back(0);
      put_bytes(out, "impostor");
    }
  };
  int tag = kResult;
  if (mode == "first-outside") {
    header(batch, first + (uint64_t{1} << 40), count);
    error_jobs(count);
  } else if (mode == "count-huge") {
    header(batch, first, uint64_t{1} << 40);
  } else if (mode == "truncated") {
    header(batch, first, count);
    out.push_back(1);
    put_u64(out, 1000);
    out += "short";
  } else if (mode == "bad-flag") {
    header(batch, first, count);
    out.push_back(7);
    put_bytes(out, "x");
  } else if (mode == "bad-record") {
    header(batch, first, count);
    for (uint64_t i = 0; i < count; ++i) {
      out.push_back(1);
      put_bytes(out, "garbage, not a run record");
    }
  } else if (mode == "trailing") {
    header(batch, first, count);
    error_jobs(count);
    out += "extra";
  } else if (mode == "wrong-batch") {
    header(batch + 1, first, count);
    error_jobs(count);
  } else if (mode == "bad-tag") {
    tag = kHello;
    out = "hello again";
  } else if (mode == "hang") {
    linger();
    MPI_Finalize();
    return 0;
  } else {
    std::fprintf(stderr, "impostor: unknown mode %s\n", mode.c_str());
    MPI_Abort(MPI_COMM_WORLD, 9);
  }
  send(out, 0, tag);
  linger();
  MPI_Finalize();
  return 0;
}
