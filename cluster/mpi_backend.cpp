// Rank 0's backend: dynamic load balancing of a batch's jobs over the worker ranks (and rank
// 0's own threads). Jobs go out in chunks, guided self-scheduling style (a chunk is about a
// quarter of the remaining jobs per slot, at most 16 and at least 1, so chunks shrink toward
// the end of a batch and the last ones balance the ranks), with two chunks in flight per
// worker so a worker's next chunk is already there when it finishes one. Which rank runs which
// job never matters: a record is a pure function of (task, controller).
#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <list>
#include <random>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include "cluster/cluster.hpp"
#include "cluster/protocol.hpp"
#include "sim/timing.hpp"

namespace evo::cluster {

using namespace detail;
using Clock = std::chrono::steady_clock;

struct MpiBackend::State {
  Place place;
  Options options;
  std::unique_ptr<sim::ThreadBackend> local;  // rank 0's own threads, if any
  bool stopped = false;

  std::mutex mpi;                 // every MPI call of rank 0 (MPI_THREAD_SERIALIZED)
  std::mutex m;                   // the batch slot
  std::condition_variable free;   // signalled when a batch ends
  bool active = false;

  // Per worker rank (index = rank; 0 unused).
  std::vector<int> in_flight;
  std::vector<uint64_t> worker_task;  // task version each worker holds (0: none)
  /// A chunk sent and not answered yet: a worker answers its chunks in order, so its next
  /// result message must name exactly the front one.
  struct Outstanding {
    uint64_t batch, first, count;
  };
  std::vector<std::deque<Outstanding>> outstanding;
  std::vector<Clock::time_point> last_heard;  // when each worker's last message (or first chunk) came

  // The task: its wire form, versioned by content.
  std::string task_bytes;
  uint64_t task_version = 0;

  // The batch.
  uint64_t batch = 0;
  const sim::TaskDef* task = nullptr;
  std::span<const evo::Controller* const> jobs;
  sim::RunRecord* out = nullptr;
  size_t next = 0;     // next job to hand out
  size_t done = 0;     // jobs whose records are in
  std::vector<std::string> errors;  // per job: "" or the error text
  std::vector<uint8_t> final_flags;  // per job of the last batch: 1 once its record is in (no error)
  size_t prefix = 0;                 // leading jobs known final (ready())
  bool local_busy = false;
  size_t local_first = 0, local_count = 0;
  bool open = false;                  // an open batch (start_open): `jobs` grows by extend()
  const evo::Controller* const* open_jobs = nullptr;

  struct Send {
    MPI_Request request;
    std::string buffer;
    int dest;
  };
  std::list<Send> sends;  // Isends in progress (their buffers must live until complete)
  std::string recv_buf, scratch;
  Traffic traffic;

  int workers() const { return place.size - 1; }

  void isend(std::string buffer, int dest, int tag) {
    traffic.bytes_sent += buffer.size();
    ++traffic.messages;
    sends.push_back(Send{MPI_REQUEST_NULL, std::move(buffer), dest});
    Send& s = sends.back();
    MPI_Isend(s.buffer.data(), static_cast<int>(s.buffer.size()), MPI_BYTE, dest, tag, MPI_COMM_WORLD, &s.request);
  }

  void reap_sends() {
    for (auto it = sends.begin(); it != sends.end();) {
      int flag = 0;
      MPI_Test(&it->request, &flag, MPI_STATUS_IGNORE);
      it = flag ? sends.erase(it) : std::next(it);
    }
  }

  size_t chunk_size(size_t slots) const {
    if (options.chunk > 0) return options.chunk;
    const size_t remaining = jobs.size() - next;
    return std::clamp<size_t>(remaining / (4 * std::max<size_t>(1, slots)), 1, 16);
  }

  unsigned slots() const {
    return static_cast<unsigned>(workers()) * options.worker_threads + options.root_threads;
  }

  void send_chunk(int w) {
    const size_t n = std::min(chunk_size(slots()) * options.worker_threads, jobs.size() - next);
    if (worker_task[w] != task_version) {
      std::string t;
      put_u64(t, task_version);
      t += task_bytes;
      isend(std::move(t), w, kTask);
      worker_task[w] = task_version;
    }
    std::string msg;
    put_u64(msg, batch);
    put_u64(msg, task_version);
    put_u64(msg, next);
    put_u64(msg, n);
    for (size_t i = next; i < next + n; ++i) {
      scratch.clear();
      sim::encode(scratch, *jobs[i]);
      put_bytes(msg, scratch);
    }
    isend(std::move(msg), w, kChunk);
    if (in_flight[w] == 0) last_heard[w] = Clock::now();  // its silence is counted from here
    ++in_flight[w];
    outstanding[w].push_back(Outstanding{batch, next, n});
    traffic.jobs_remote += n;
    next += n;
  }

  /// Ends the job: rank `w` sent a message that does not fit the conversation.
  [[noreturn]] void malformed(int w, int tag, const std::string& what) {
    abort_job("rank " + std::to_string(w) + " sent a malformed message (tag " + std::to_string(tag) + "): " + what +
                  "; ending the job (is it running this build of evomotion?)",
              4);
  }

  /// Receives one message of a worker announced by `st` (a result or an alive message).
  /// Every field is checked: the sender is a worker, a result names exactly the chunk that
  /// worker was sent next (batch, first job, count), each job's flag is 0 or 1, its length fits
  /// the message, its record decodes, and nothing follows the last job. Anything else ends
  /// the job naming the rank. Records of a cancelled batch are checked and dropped.
  void take_message(const MPI_Status& st) {
    const int w = st.MPI_SOURCE;
    if (w < 1 || w > workers()) abort_job("a message from rank " + std::to_string(w) + ", which is not a worker", 4);
    try {
      receive(st, recv_buf, st.MPI_TAG == kResult ? -1 : 0);
    } catch (const std::exception& e) {
      malformed(w, st.MPI_TAG, e.what());
    }
    traffic.bytes_received += recv_buf.size();
    last_heard[w] = Clock::now();
    if (st.MPI_TAG == kAlive) return;  // not counted in traffic.messages
    ++traffic.messages;
    if (st.MPI_TAG != kResult) malformed(w, st.MPI_TAG, "a worker sends only results and alive messages");
    try {
      Cursor c{recv_buf};
      const uint64_t b = c.u64();
      const uint64_t first = c.u64();
      const uint64_t count = c.u64();
      if (outstanding[w].empty())
        malformed(w, st.MPI_TAG, "a result for batch " + std::to_string(b) + " jobs " + std::to_string(first) + "+" +
                                     std::to_string(count) + ", but it holds no chunk");
      const Outstanding o = outstanding[w].front();
      if (b != o.batch || first != o.first || count != o.count)
        malformed(w, st.MPI_TAG, "a result for batch " + std::to_string(b) + " jobs " + std::to_string(first) + "+" +
                                     std::to_string(count) + ", but its next chunk is batch " +
                                     std::to_string(o.batch) + " jobs " + std::to_string(o.first) + "+" +
                                     std::to_string(o.count));
      const bool live = b == batch && active;
      if (live && (first > jobs.size() || count > jobs.size() - first))
        malformed(w, st.MPI_TAG, "jobs " + std::to_string(first) + "+" + std::to_string(count) + " outside the batch of " +
                                     std::to_string(jobs.size()));
      for (uint64_t i = first; i < first + count; ++i) {
        const uint8_t ok = c.u8();
        std::string_view bytes = c.bytes();
        if (ok > 1) malformed(w, st.MPI_TAG, "job " + std::to_string(i) + " has the flag " + std::to_string(ok));
        if (ok) {
          sim::RunRecord r = sim::decode_run_record(bytes);
          if (live) {
            out[i] = std::move(r);
            final_flags[i] = 1;
          }
        } else if (live) {
          errors[i] = std::string(bytes.substr(0, 4096));
        }
      }
      c.end();
      outstanding[w].pop_front();
      --in_flight[w];
      if (live) done += count;  // a cancelled batch's records: dropped
    } catch (const std::exception& e) {
      malformed(w, st.MPI_TAG, e.what());
    }
  }

  /// Ends the job if a worker holding chunks has sent nothing for the timeout.
  void check_silence() {
    const auto now = Clock::now();
    for (int w = 1; w <= workers(); ++w)
      if (in_flight[w] > 0 && now - last_heard[w] > std::chrono::seconds(options.timeout_seconds))
        abort_job("rank " + std::to_string(w) + " has sent nothing for " + std::to_string(options.timeout_seconds) +
                      " s while holding " + std::to_string(in_flight[w]) +
                      (in_flight[w] == 1 ? " chunk" : " chunks") +
                      " of episodes (a busy worker says it is alive every second; EVO_MPI_TIMEOUT sets the "
                      "limit): it is hung or gone; ending the job",
                  5);
  }

  /// One round of the exchange; true if anything happened. Only the MPI side (sends,
  /// receives, encoding, decoding) counts into traffic.root_seconds.
  bool pump() {
    bool moved = false;
    auto t0 = Clock::now();
    reap_sends();
    for (;;) {
      int flag = 0;
      MPI_Status st;
      MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
      if (!flag) break;
      const bool alive = st.MPI_TAG == kAlive;
      take_message(st);
      if (!alive) moved = true;
    }
    check_silence();
    if (active)
      for (int w = 1; w <= workers() && next < jobs.size(); ++w)
        while (in_flight[w] < 2 && next < jobs.size()) {
          send_chunk(w);
          moved = true;
        }
    traffic.root_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
    if (local_busy && wait_local(0)) moved = true;
    if (active && local && !local_busy && next < jobs.size()) {
      local_first = next;
      local_count = std::min(chunk_size(slots()) * options.root_threads, jobs.size() - next);
      local->start(*task, jobs.subspan(local_first, local_count), out + local_first);
      local_busy = true;
      traffic.jobs_local += local_count;
      next += local_count;
      moved = true;
    }
    return moved;
  }

  /// Waits up to `timeout_ms` for rank 0's own chunk (0: only looks); true once it has ended,
  /// its records (or its error) then counted in.
  bool wait_local(long timeout_ms) {
    try {
      if (local->wait(timeout_ms) < local_count) return false;
      std::fill_n(final_flags.begin() + static_cast<long>(local_first), local_count, uint8_t{1});
    } catch (const std::exception& e) {
      for (size_t i = local_first; i < local_first + local_count; ++i) errors[i] = std::string("rank 0: ") + e.what();
    }
    local_busy = false;
    done += local_count;
    return true;
  }

  /// The pause between two rounds of the exchange when nothing happened: it grows from 50 us
  /// to 2 ms while nothing arrives and starts again at 50 us once something does. It is kept
  /// across wait() calls (the glue calls wait in 5 ms slices). 2 ms is far below a chunk (at
  /// least one episode, 10-30 ms on the five-box creature) and every worker holds a second
  /// chunk while it runs one, so a worker never waits for it; the pauses keep the
  /// coordinating thread from taking CPU from the episodes on a machine whose cores all run
  /// them (bench/cluster-run: it used 0.5 s of CPU in a 15 s run polling at most every 0.5 ms).
  std::chrono::microseconds idle{50};
  static constexpr std::chrono::microseconds kIdleMin{50}, kIdleMax{2000};

  /// Pauses `idle` (at most until `deadline`): on rank 0's own chunk when one runs, so that
  /// its end is seen at once; then lets the pause grow.
  void pause(Clock::time_point deadline) {
    auto d = std::min<Clock::duration>(idle, std::max<Clock::duration>(deadline - Clock::now(), Clock::duration::zero()));
    const long ms = static_cast<long>(std::chrono::duration_cast<std::chrono::milliseconds>(d).count());
    if (local_busy && ms >= 1) {
      std::lock_guard<std::mutex> mpi_lock(mpi);
      wait_local(ms);
    } else if (d > Clock::duration::zero()) {
      std::this_thread::sleep_for(d);
    }
    idle = std::min(idle * 2, kIdleMax);
  }

  void end_batch(std::unique_lock<std::mutex>& lk) {
    active = false;
    open = false;
    task = nullptr;
    jobs = {};
    out = nullptr;
    lk.unlock();
    free.notify_all();
  }
};

MpiBackend::MpiBackend(Place place, Options options) : state_(std::make_unique<State>()) {
  State& s = *state_;
  s.place = place;
  s.options = options;
  if (place.rank != 0) throw std::logic_error("MpiBackend: only rank 0 makes the backend");
  if (options.root_threads > 0) s.local = std::make_unique<sim::ThreadBackend>(options.root_threads);
  s.in_flight.assign(static_cast<size_t>(place.size), 0);
  s.worker_task.assign(static_cast<size_t>(place.size), 0);
  s.outstanding.assign(static_cast<size_t>(place.size), {});
  s.last_heard.assign(static_cast<size_t>(place.size), Clock::now());
  // The handshake (docs/cluster.md, "The handshake"): each worker gets a fresh nonce and must
  // answer with its identity and SHA-256(nonce, identity, digest of its own executable file).
  // The identity says what a refused build is; the answer, which a worker can compute only from
  // the bytes of rank 0's executable, is what admits it, so echoing the identity rank 0 prints
  // is not enough. Answers are never printed.
  const std::string mine = build_identity();
  const std::string my_exe = file_digest("/proc/self/exe");
  std::random_device entropy;
  std::vector<std::string> nonces(static_cast<size_t>(place.size));
  std::lock_guard<std::mutex> lk(s.mpi);
  for (int w = 1; w < place.size; ++w) {
    std::string& nonce = nonces[static_cast<size_t>(w)];
    while (nonce.size() < kNonceBytes) {
      const unsigned v = entropy();
      nonce.append(reinterpret_cast<const char*>(&v), std::min(sizeof v, kNonceBytes - nonce.size()));
    }
    send(nonce, w, kChallenge);
  }
  std::string hello;
  for (int w = 1; w < place.size; ++w) {
    MPI_Status st;
    if (!probe_for(w, kHello, options.timeout_seconds, st))
      abort_job("rank " + std::to_string(w) + " sent no handshake within " + std::to_string(options.timeout_seconds) +
                    " s (EVO_MPI_TIMEOUT); every rank must run this evomotion executable",
                3);
    std::string theirs, answer;
    try {
      receive(st, hello, kMaxHelloBytes);
      Cursor c{hello};
      theirs = std::string(c.bytes());
      answer = std::string(c.raw(kAnswerBytes));
      c.end();
    } catch (const std::exception& e) {
      s.malformed(w, kHello, e.what());
    }
    const bool same_identity = theirs == mine;
    const bool ok = same_identity && answer == handshake_answer(nonces[static_cast<size_t>(w)], mine, my_exe);
    std::string verdict(1, ok ? 1 : 0);
    if (!ok) verdict += "rank 0 runs another build";
    send(verdict, w, kVerdict);
    if (!ok) {
      std::string text = "rank " + std::to_string(w) + " runs another build of evomotion than rank 0; every rank must "
                         "run the same binary (results would differ).";
      if (same_identity)
        text += "\n  It states rank 0's identity, but its answer to rank 0's challenge, computed over its own "
                "executable file, is not rank 0's: its executable differs.\n  both: " + mine;
      else
        text += "\n  rank 0: " + mine + "\n  rank " + std::to_string(w) + ": " + theirs;
      abort_job(text, 3);
    }
  }
}

MpiBackend::~MpiBackend() { stop(); }

std::string MpiBackend::describe() const {
  const State& s = *state_;
  std::string d = std::to_string(s.place.size) + " ranks (" + std::to_string(s.workers()) + " workers x " +
                  std::to_string(s.options.worker_threads) + (s.options.worker_threads == 1 ? " thread" : " threads");
  if (s.options.root_threads > 0)
    d += ", rank 0 x " + std::to_string(s.options.root_threads) + (s.options.root_threads == 1 ? " thread" : " threads");
  return d + ")";
}

unsigned MpiBackend::parallelism() const { return std::max(1u, state_->slots()); }

void MpiBackend::start(const sim::TaskDef& task, std::span<const evo::Controller* const> jobs, sim::RunRecord* out) {
  State& s = *state_;
  std::unique_lock<std::mutex> lk(s.m);
  s.free.wait(lk, [&] { return !s.active; });
  if (s.stopped) throw evo::UsageError("MpiBackend::start: the workers have been stopped");
  s.final_flags.assign(jobs.size(), 0);
  s.prefix = 0;
  if (jobs.empty()) return;
  if (!out) throw evo::UsageError("MpiBackend::start: no output array");
  std::string bytes;
  sim::encode(bytes, task);
  if (bytes != s.task_bytes) {
    s.task_bytes = std::move(bytes);
    ++s.task_version;
  }
  if (s.workers() == 0 && !s.local) s.local = std::make_unique<sim::ThreadBackend>(1);
  s.active = true;
  ++s.batch;
  s.task = &task;
  s.jobs = jobs;
  s.out = out;
  s.next = 0;
  s.done = 0;
  s.errors.assign(jobs.size(), std::string());
  std::lock_guard<std::mutex> mpi(s.mpi);
  s.pump();  // hand out the first chunks at once
}

bool MpiBackend::start_open(const sim::TaskDef& task, const evo::Controller* const* jobs, sim::RunRecord* out,
                            size_t count, size_t capacity) {
  State& s = *state_;
  std::unique_lock<std::mutex> lk(s.m);
  s.free.wait(lk, [&] { return !s.active; });
  if (s.stopped) throw evo::UsageError("MpiBackend::start_open: the workers have been stopped");
  if (!jobs || !out || capacity == 0 || count > capacity)
    throw evo::UsageError("MpiBackend::start_open: no arrays, or count above capacity");
  std::string bytes;
  sim::encode(bytes, task);
  if (bytes != s.task_bytes) {
    s.task_bytes = std::move(bytes);
    ++s.task_version;
  }
  if (s.workers() == 0 && !s.local) s.local = std::make_unique<sim::ThreadBackend>(1);
  s.final_flags.assign(capacity, 0);
  s.errors.assign(capacity, std::string());
  s.prefix = 0;
  s.active = true;
  s.open = true;
  ++s.batch;
  s.task = &task;
  s.open_jobs = jobs;
  s.jobs = std::span<const evo::Controller* const>(jobs, count);
  s.out = out;
  s.next = 0;
  s.done = 0;
  std::lock_guard<std::mutex> mpi(s.mpi);
  s.pump();
  return true;
}

void MpiBackend::extend(size_t count) {
  State& s = *state_;
  std::unique_lock<std::mutex> lk(s.m);
  if (!s.active || !s.open) throw evo::UsageError("MpiBackend::extend: no open batch");
  if (count < s.jobs.size() || count > s.final_flags.size())
    throw evo::UsageError("MpiBackend::extend: count below the jobs set or above the capacity");
  s.jobs = std::span<const evo::Controller* const>(s.open_jobs, count);
  std::lock_guard<std::mutex> mpi(s.mpi);
  s.pump();  // the new jobs go out at once to any worker with room
}

bool MpiBackend::failed(size_t i) const {
  State& s = *state_;
  std::lock_guard<std::mutex> lk(s.m);
  return s.open && i < s.errors.size() && !s.errors[i].empty();
}

size_t MpiBackend::wait(long timeout_ms) {
  State& s = *state_;
  std::unique_lock<std::mutex> lk(s.m);
  if (!s.active) return s.done;
  const auto deadline = Clock::now() + std::chrono::milliseconds(std::max(0L, timeout_ms));
  const size_t before = s.done;
  for (;;) {
    bool moved;
    {
      std::lock_guard<std::mutex> mpi(s.mpi);
      moved = s.pump();
    }
    // An open batch never ends here: it returns once a record has come in, or at the deadline.
    if (s.open) {
      if (s.done > before || Clock::now() >= deadline) return s.done;
    } else if (s.done >= s.jobs.size()) {
      break;
    }
    if (Clock::now() >= deadline) return s.done;
    if (moved)
      s.idle = State::kIdleMin;
    else
      s.pause(deadline);
  }
  const size_t n = s.done;
  std::string first_error;
  for (const std::string& e : s.errors)
    if (!e.empty()) {
      first_error = e;
      break;
    }
  s.errors.clear();
  s.end_batch(lk);
  if (!first_error.empty()) throw std::runtime_error(first_error);
  return n;
}

size_t MpiBackend::ready() const {
  State& s = *state_;
  std::lock_guard<std::mutex> lk(s.m);
  while (s.prefix < s.final_flags.size() && s.final_flags[s.prefix]) ++s.prefix;
  return s.prefix;
}

bool MpiBackend::finished(size_t i) const {
  State& s = *state_;
  std::lock_guard<std::mutex> lk(s.m);
  return i < s.final_flags.size() && s.final_flags[i];
}

void MpiBackend::cancel() {
  State& s = *state_;
  std::unique_lock<std::mutex> lk(s.m);
  if (!s.active) return;
  s.next = s.jobs.size();
  if (s.local_busy) {
    s.local->cancel();
    s.local_busy = false;
  }
  s.end_batch(lk);  // chunks still out are dropped when their records arrive
}

void MpiBackend::set_timing(bool on) {
  if (state_->local) state_->local->set_timing(on);
}

sim::EvaluatorTiming MpiBackend::timing() const {
  return state_->local ? state_->local->timing() : sim::EvaluatorTiming{};
}

Traffic MpiBackend::traffic() const { return state_->traffic; }

std::vector<std::pair<std::string, double>> MpiBackend::counters() const {
  const Traffic t = state_->traffic;
  return {{"bytes-sent", static_cast<double>(t.bytes_sent)},
          {"bytes-received", static_cast<double>(t.bytes_received)},
          {"messages", static_cast<double>(t.messages)},
          {"jobs-remote", static_cast<double>(t.jobs_remote)},
          {"jobs-local", static_cast<double>(t.jobs_local)},
          {"root-seconds", t.root_seconds}};
}

void MpiBackend::stop() {
  State& s = *state_;
  cancel();
  std::lock_guard<std::mutex> lk(s.m);
  if (s.stopped) return;
  s.stopped = true;
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (finalized) return;
  std::lock_guard<std::mutex> mpi(s.mpi);
  // Drain what cancelled batches left out, so no worker is blocked sending a record nobody
  // receives, then tell every worker to stop. Each wait is bounded (EVO_MPI_TIMEOUT).
  for (int w = 1; w <= s.workers(); ++w)
    while (s.in_flight[w] > 0) {
      MPI_Status st;
      if (!probe_for(w, MPI_ANY_TAG, s.options.timeout_seconds, st))
        abort_job("rank " + std::to_string(w) + " sent nothing for " + std::to_string(s.options.timeout_seconds) +
                      " s (EVO_MPI_TIMEOUT) at the end of the job while holding " + std::to_string(s.in_flight[w]) +
                      " chunks: it is hung or gone",
                  5);
      s.take_message(st);
    }
  const auto deadline = Clock::now() + std::chrono::seconds(s.options.timeout_seconds);
  for (auto& snd : s.sends)
    for (;;) {
      int flag = 0;
      MPI_Test(&snd.request, &flag, MPI_STATUS_IGNORE);
      if (flag) break;
      if (Clock::now() >= deadline)
        abort_job("rank " + std::to_string(snd.dest) + " did not take a message for " +
                      std::to_string(s.options.timeout_seconds) + " s (EVO_MPI_TIMEOUT) at the end of the job",
                  5);
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  s.sends.clear();
  const std::string empty;
  for (int w = 1; w <= s.workers(); ++w) send(empty, w, kStop);
}

}  // namespace evo::cluster
