// The MPI job around the backend: detecting the launcher, initialising MPI, the build identity,
// options from the environment, the process-wide backend of rank 0 and its orderly end, and
// the message printed when the launcher ends rank 0 because another rank died.
#include <mpi.h>
#include <ode/ode.h>
#include <time.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <string>

#include "cluster/cluster.hpp"
#include "cluster/protocol.hpp"
#include "cluster/sha256.hpp"
#include "cluster/source_identity.h"  // EVO_SOURCE_COMMIT, EVO_SOURCE_STATE (written at each build)

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <thread>

#ifndef EVO_VERSION
#define EVO_VERSION "unknown"
#endif
#ifndef EVO_SOURCE_COMMIT
#define EVO_SOURCE_COMMIT "unknown"
#endif
#ifndef EVO_SOURCE_STATE
#define EVO_SOURCE_STATE "unknown"
#endif

namespace evo::cluster {
namespace {

std::shared_ptr<MpiBackend>& backend_slot() {
  static std::shared_ptr<MpiBackend> b;
  return b;
}

/// The abnormal-end message, kept ready for the signal handler (no allocation there).
char g_message[8192] = "\nevomotion: the MPI job is ending (a rank died or the job was cancelled); "
                       "no checkpoint had been written yet\n";
volatile sig_atomic_t g_message_len = 0;

extern "C" void on_terminate(int sig) {
  const ssize_t n = g_message_len > 0 ? g_message_len : static_cast<ssize_t>(std::strlen(g_message));
  ssize_t off = 0;
  while (off < n) {
    const ssize_t w = ::write(2, g_message + off, static_cast<size_t>(n - off));
    if (w <= 0) break;
    off += w;
  }
  // mpirun forwards a rank's stderr from a pipe, and once the rank is gone it may exit before
  // reading what is left there (the likely way a CI run lost this message, 2026-12-18). 200 ms
  // more give it time to read the message (nanosleep is async-signal-safe; mpirun's SIGKILL comes
  // later than that).
  const timespec linger{0, 200 * 1000 * 1000};
  nanosleep(&linger, nullptr);
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

unsigned env_count(const char* name, unsigned fallback, unsigned lo, unsigned hi) {
  const char* v = std::getenv(name);
  if (!v || !*v) return fallback;
  char* end = nullptr;
  const long n = std::strtol(v, &end, 10);
  if (*end != '\0' || n < static_cast<long>(lo) || n > static_cast<long>(hi))
    throw std::runtime_error(std::string("evomotion: environment variable ") + name + "=" + v +
                             ": expected an integer from " + std::to_string(lo) + " to " + std::to_string(hi));
  return static_cast<unsigned>(n);
}

}  // namespace

bool launched_under_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (const char* s = std::getenv(v); s && *s) return true;
  return false;
}

Place init(int* argc, char*** argv) {
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (!initialized) {
    int provided = 0;
    if (MPI_Init_thread(argc, argv, MPI_THREAD_SERIALIZED, &provided) != MPI_SUCCESS)
      throw std::runtime_error("evomotion: MPI_Init_thread failed");
    if (provided < MPI_THREAD_SERIALIZED)
      throw std::runtime_error("evomotion: this MPI library does not support MPI_THREAD_SERIALIZED");
  }
  Place p;
  MPI_Comm_rank(MPI_COMM_WORLD, &p.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &p.size);
  return p;
}

std::string build_identity() {
  char ode[512] = {0};
  dGetConfiguration();  // ensures the string exists (no initialisation needed)
  std::snprintf(ode, sizeof ode, "%s", dGetConfiguration());
  std::string id = std::string("evomotion ") + EVO_VERSION + " wire 2 commit " + EVO_SOURCE_COMMIT + " " +
                   EVO_SOURCE_STATE + " compiler " + __VERSION__ + " ode [" + ode + "]";
  id += " sizes " + std::to_string(sizeof(sim::TaskDef)) + "/" + std::to_string(sizeof(sim::RunRecord)) + "/" +
        std::to_string(sizeof(evo::Node));
  return id;
}

Options options_from_environment() {
  Options o;
  o.worker_threads = env_count("EVO_MPI_WORKER_THREADS", 1, 1, 1024);
  o.root_threads = env_count("EVO_MPI_ROOT_THREADS", 0, 0, 1024);
  o.chunk = env_count("EVO_MPI_CHUNK", 0, 0, 1 << 20);
  o.timeout_seconds = env_count("EVO_MPI_TIMEOUT", 60, 1, 86400);
  return o;
}

namespace detail {

void abort_job(const std::string& message, int code) {
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  std::fprintf(stderr, "evomotion: %s\n", message.c_str());
  if (rank == 0 && g_message_len > 0) std::fputs(g_message + 1, stderr);  // the checkpoint to resume from
  std::fflush(stderr);
  MPI_Abort(MPI_COMM_WORLD, code);
  std::_Exit(code);  // MPI_Abort does not return; if it did, end anyway
}

std::string file_digest(const char* path) {
  Sha256 file;
  bool readable = false;
  if (std::FILE* f = std::fopen(path, "rb")) {
    char buf[1 << 16];
    size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) file.update(buf, n);
    readable = !std::ferror(f);
    std::fclose(f);
  }
  std::string digest = file.digest();
  if (readable) return digest;
  file.update("unreadable");
  return file.digest();
}

std::string handshake_answer(std::string_view nonce, const std::string& identity, const std::string& executable_digest) {
  Sha256 h;
  h.update(nonce);
  std::string framed;
  put_bytes(framed, identity);  // length-prefixed: the nonce, identity and file digest cannot run together
  h.update(framed);
  h.update(executable_digest);
  return h.digest();
}

bool probe_for(int source, int tag, double seconds, MPI_Status& st) {
  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  auto idle = std::chrono::microseconds(20);
  for (;;) {
    int flag = 0;
    MPI_Iprobe(source, tag, MPI_COMM_WORLD, &flag, &st);
    if (flag) return true;
    if (Clock::now() >= deadline) return false;
    std::this_thread::sleep_for(idle);
    idle = std::min(idle * 2, std::chrono::microseconds(2000));
  }
}

}  // namespace detail

std::shared_ptr<MpiBackend> current() { return backend_slot(); }

std::shared_ptr<MpiBackend> install(Place place, Options options) {
  auto b = std::make_shared<MpiBackend>(place, options);
  backend_slot() = b;
  std::atexit([] {
    if (auto& s = backend_slot()) s->stop();
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (!finalized) MPI_Finalize();
  });
  return b;
}

void note_checkpoint(const std::string& path) {
  const std::string msg = "\nevomotion: the MPI job is ending (a rank died or the job was cancelled); the last "
                          "complete checkpoint is " +
                          path + "\nevomotion: resume it on any number of ranks with (resume \"" +
                          path.substr(0, path.rfind('/') == std::string::npos ? 0 : path.rfind('/')) + "\")\n";
  g_message_len = 0;  // the handler falls back to strlen while the text changes
  const size_t n = std::min(msg.size(), sizeof g_message - 1);
  std::memcpy(g_message, msg.data(), n);
  g_message[n] = '\0';
  g_message_len = static_cast<sig_atomic_t>(n);
}

void install_abnormal_end_message() {
  struct sigaction sa {};
  sa.sa_handler = on_terminate;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGHUP, &sa, nullptr);
}

}  // namespace evo::cluster
