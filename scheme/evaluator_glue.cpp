// scheme/evaluator_glue.cpp: the <evaluator> foreign object, which runs a population, and
// Ctrl-C's flag (one episode on the Guile thread, %simulate, is scheme/run_glue.cpp).
//
// An <evaluator> owns a
// sim::PopulationEvaluator (the previous call's records, equal controllers folded) over a
// backend from the backend factory: a sim::ThreadBackend, or the MPI backend under mpirun.
// (%evaluate EV CONTROLLERS PROGRESS) starts the population's jobs and waits for them in
// 100 ms slices with Guile mode released (scm_without_guile), so other Guile threads and the
// collector carry on. The simulation never calls Scheme: PROGRESS, if a procedure, is called on
// the Guile thread between slices. SIGINT, once (%catch-interrupts #t) has installed the
// handler, sets a flag (and stops running episodes at their next step); %evaluate checks it
// between slices, abandons the call and returns #f.
#include "scheme/arguments.hpp"
#include "scheme/boundary.hpp"
#include "scheme/glue.hpp"
#include "scheme/sim_glue.hpp"

#include <atomic>
#include <cmath>
#include <csignal>
#include <exception>
#include <iterator>
#include <memory>

namespace evo::guile {
namespace {

SCM g_evaluator_type = SCM_BOOL_F;

/// Set by the SIGINT handler; cleared by %clear-interrupt.
std::atomic<bool> g_interrupted{false};
/// Set by the SIGINT handler only (not by %raise-interrupt): the user pressed Ctrl-C.
std::atomic<bool> g_signalled{false};
/// The SIGINT disposition before %catch-interrupts installed ours.
struct sigaction g_old_sigint;
/// Whether our handler is installed.
bool g_catching = false;

/// The SIGINT handler: async-signal-safe, only sets the flag. A second Ctrl-C while the flag
/// is still set restores the previous disposition, so a third one acts as it would have.
extern "C" void on_sigint(int) {
  g_signalled.store(true);
  if (g_interrupted.exchange(true)) sigaction(SIGINT, &g_old_sigint, nullptr);
  // Then (release: whoever sees it sees the flag above too) running episodes stop at their
  // next step; %evaluate discards their records.
  sim::set_episode_interrupt(true);
}


/// The C++ value behind a Scheme <evaluator>: the population evaluator (task, backend, the
/// previous call's records).
struct EvaluatorBox {
  std::shared_ptr<sim::EvaluationBackend> backend;  ///< where episodes run (a stream shares it)
  sim::PopulationEvaluator evaluator;  ///< the evaluation policy over the backend
  /// Evaluates `t` on `b`.
  EvaluatorBox(sim::TaskDef t, std::shared_ptr<sim::EvaluationBackend> b) : backend(b), evaluator(std::move(t), b) {}
};

SCM g_stream_type = SCM_BOOL_F;

/// The C++ value behind a Scheme <stream>: evaluations kept in flight one by one (the
/// asynchronous steady state), over an evaluator's backend.
struct StreamBox {
  sim::StreamEvaluator stream;  ///< the jobs in flight
  long profile_batch = -1;      ///< under a profile: its batch_steps entry the stream's episodes go to
  /// Streams `t` on `backend`.
  StreamBox(sim::TaskDef t, std::shared_ptr<sim::EvaluationBackend> backend, size_t capacity)
      : stream(std::move(t), std::move(backend), capacity) {}
};

bool is_stream(SCM x) { return is_instance(x, g_stream_type); }
StreamBox& stream_of(SCM x) { return *static_cast<StreamBox*>(scm_foreign_object_ref(x, 0)); }

/// Runs `f` outside Guile mode (scm_without_guile), rethrowing its exception back in Guile mode.
template <class F>
void without_guile(F&& f) {
  struct Call {
    F* f;
    std::exception_ptr error;
  } call{&f, nullptr};
  scm_without_guile(
      [](void* data) -> void* {
        auto* c = static_cast<Call*>(data);
        try {
          (*c->f)();
        } catch (...) {
          c->error = std::current_exception();
        }
        return nullptr;
      },
      &call);
  if (call.error) std::rethrow_exception(call.error);
}


bool is_evaluator(SCM x) { return is_instance(x, g_evaluator_type); }
EvaluatorBox& evaluator_of(SCM x) { return *static_cast<EvaluatorBox*>(scm_foreign_object_ref(x, 0)); }

/// (%make-evaluator DEF THREADS): THREADS 0 means one per core (or, under MPI, see docs/cluster.md).
SCM prim_make_evaluator(SCM def, SCM threads) {
  require(is_task_def(def), def, 1, "make-evaluator", "task definition");
  require(is_int_in(threads, 0, 1024), threads, 2, "make-evaluator", "thread count (0..1024)");
  return guarded("make-evaluator", [&] {
    auto* box = new EvaluatorBox(task_def_of(def).def, make_backend(static_cast<unsigned>(to_int(threads))));
    return scm_make_foreign_object_1(g_evaluator_type, box);
  });
}

/// What one scm_without_guile call does to the population evaluator: begin a call, or wait
/// for it a slice of time, or cancel it. Exceptions are kept for the Guile side.
struct Slice {
  enum class What { Begin, Wait, Cancel } what;
  sim::PopulationEvaluator* evaluator;
  std::span<const Controller* const> population;  // Begin
  size_t done = 0;                                // Wait: jobs finished so far
  long ms = 100;                                  // Wait: the slice's length
  std::exception_ptr error;
};

/// How long one wait slice lasts: Ctrl-C and the progress procedure are seen this often.
constexpr long kSliceMs = 100;
/// The slice with a READY procedure: records are handed on within this of arriving, so that
/// scoring them overlaps the episodes still running.
constexpr long kReadySliceMs = 5;

/// Runs a slice outside Guile mode. Never throws (scm_without_guile is C).
void* run_slice(void* data) {
  auto* s = static_cast<Slice*>(data);
  try {
    switch (s->what) {
      case Slice::What::Begin: s->evaluator->begin(s->population); break;
      case Slice::What::Wait: s->done = s->evaluator->wait(s->ms); break;
      case Slice::What::Cancel: s->evaluator->cancel(); break;
    }
  } catch (...) {
    s->error = std::current_exception();
  }
  return nullptr;
}

/// (%evaluate EV CONTROLLERS PROGRESS [READY]): a vector of run records, one per controller of
/// the vector CONTROLLERS, or #f if SIGINT arrived. The population evaluator simulates equal
/// controllers once and reuses the previous call's records (sim::PopulationEvaluator). PROGRESS
/// is #f or a procedure (DONE TOTAL) called on this thread while the jobs run. READY is #f or a
/// procedure (START END RECORDS) called on this thread as records arrive, in order and once
/// per index: entries START..END-1 of the vector RECORDS (the vector returned at the end) are
/// then final, while later ones may still run; the last call has END = the population size.
SCM prim_evaluate(SCM ev, SCM controllers, SCM progress, SCM ready) {
  const char* subr = "evaluate";
  if (SCM_UNBNDP(ready)) ready = SCM_BOOL_F;
  require(is_evaluator(ev), ev, 1, subr, "evaluator");
  require(scm_is_vector(controllers), controllers, 2, subr, "vector of controllers");
  const size_t n = scm_c_vector_length(controllers);
  for (size_t i = 0; i < n; ++i)
    require(is_controller(scm_c_vector_ref(controllers, i)), controllers, 2, subr, "vector of controllers");
  require(scm_is_false(progress) || is_procedure(progress), progress, 3, subr, "procedure or #f");
  require(scm_is_false(ready) || is_procedure(ready), ready, 4, subr, "procedure or #f");
  return guarded(subr, [&](Frame& frame) -> SCM {
    EvaluatorBox& box = evaluator_of(ev);
    sim::PopulationEvaluator& pe = box.evaluator;
    Profile* prof = active_profile();
    const ScopedSeconds timer(prof ? &prof->evaluate_seconds : nullptr);
    pe.backend().set_timing(prof != nullptr);
    std::vector<const Controller*> pop(n);
    for (size_t i = 0; i < n; ++i) {
      const ControllerBox& c = controller_of(scm_c_vector_ref(controllers, i));
      if (i == 0 || c.ops != controller_of(scm_c_vector_ref(controllers, i - 1)).ops) check_fits(pe.task(), c);
      pop[i] = &c.controller;
    }
    const sim::EvaluationStats before = pe.stats();
    const bool streaming = scm_is_true(ready);
    auto slice = [&](Slice::What what) {
      Slice s{what, &pe, pop, 0, streaming ? kReadySliceMs : kSliceMs, nullptr};
      scm_without_guile(run_slice, &s);
      if (s.error) std::rethrow_exception(s.error);
      return s.done;
    };
    slice(Slice::What::Begin);
    // The call is cancelled if anything below leaves early (an interrupt, a raising PROGRESS).
    struct CancelOnExit {
      sim::PopulationEvaluator& pe;
      bool armed = true;
      ~CancelOnExit() {
        if (armed) pe.cancel();
      }
    } guard{pe};
    const size_t total = pe.jobs();
    size_t reported = 0;
    SCM out = scm_c_make_vector(n, SCM_BOOL_F);
    size_t delivered = 0;  // entries of `out` handed to READY
    // Hands entries delivered..upto-1 to READY, setting them first from the call in progress
    // (`early`: episodes still run) or not (after finish(), which set them).
    auto deliver = [&](size_t upto, bool early) {
      if (upto <= delivered) return;
      const ScopedSeconds timing(prof ? (early ? &prof->ready_early_seconds : &prof->ready_late_seconds) : nullptr);
      if (prof) (early ? prof->scored_early : prof->scored_late) += upto - delivered;
      if (early)
        for (size_t i = delivered; i < upto; ++i)
          scm_c_vector_set_x(out, i, wrap_run(run_box(pe.task(), sim::RunRecord(pe.record(i)))));
      const size_t from = delivered;
      delivered = upto;
      frame.call(ready, scm_list_3(scm_from_size_t(from), scm_from_size_t(upto), out));
    };
    {
      const ScopedSeconds simulating(prof ? &prof->simulate_seconds : nullptr);
      if (streaming && total > 0) deliver(pe.ready(), true);  // the cached and repeated ones at the front
      for (size_t done = 0; done < total;) {
        if (g_interrupted.load()) {
          slice(Slice::What::Cancel);
          guard.armed = false;
          return SCM_BOOL_F;
        }
        done = slice(Slice::What::Wait);
        if (scm_is_true(progress) && done > reported) {
          reported = done;
          frame.call(progress, scm_list_2(scm_from_size_t(done), scm_from_size_t(total)));
        }
        if (streaming && done < total && !g_interrupted.load()) deliver(pe.ready(), true);
      }
    }
    // An interrupt that came after the last slice may have cut episodes short (ended
    // `interrupted`): those records must not enter the cache. The guard abandons the call.
    if (g_interrupted.load()) return SCM_BOOL_F;
    guard.armed = false;
    const std::vector<size_t> job_individuals = prof ? pe.job_individuals() : std::vector<size_t>{};
    std::vector<sim::RunRecord> records = pe.finish();
    if (prof) {
      std::vector<int>& steps = prof->batch_steps.emplace_back();
      for (size_t i : job_individuals) steps.push_back(records[i].steps);
      const sim::EvaluationStats after = pe.stats();
      prof->evaluated += n;
      prof->simulated += after.simulated - before.simulated;
      prof->cache_hits += after.cache_hits - before.cache_hits;
      prof->duplicate_hits += after.duplicate_hits - before.duplicate_hits;
      prof->running_seconds += after.running_seconds - before.running_seconds;
      prof->threads = pe.backend().parallelism();
      prof->workers += pe.backend().timing();
      prof->backend = pe.backend().counters();
    }
    // The records not handed on yet (all of them without READY); deliver() skips those set here.
    for (size_t i = delivered; i < n; ++i) scm_c_vector_set_x(out, i, wrap_run(run_box(pe.task(), std::move(records[i]))));
    if (streaming) deliver(n, false);
    return out;
  });
}

/// (%make-stream EV CAPACITY): a <stream> over evaluator EV's task and backend (evaluations one
/// by one), of at most CAPACITY jobs over its life (sim::StreamEvaluator: one open batch on a
/// backend that has them).
SCM prim_make_stream(SCM ev, SCM capacity) {
  require(is_evaluator(ev), ev, 1, "make-stream", "evaluator");
  require(is_int_in(capacity, 1, 1 << 30), capacity, 2, "make-stream", "capacity (1..2^30)");
  return guarded("make-stream", [&] {
    EvaluatorBox& box = evaluator_of(ev);
    StreamBox* s = nullptr;
    const size_t cap = static_cast<size_t>(to_int(capacity));
    without_guile([&] { s = new StreamBox(box.evaluator.task(), box.backend, cap); });
    if (Profile* prof = active_profile()) {
      // bench/cluster-run's trace: the stream's episodes, in the order they are taken, as one batch
      prof->batch_steps.emplace_back();
      s->profile_batch = static_cast<long>(prof->batch_steps.size()) - 1;
    }
    return scm_make_foreign_object_1(g_stream_type, s);
  });
}

/// (%stream-submit! S ID CONTROLLER): queues CONTROLLER as job ID (a non-negative integer).
SCM prim_stream_submit(SCM s, SCM id, SCM controller) {
  const char* subr = "stream-submit!";
  require(is_stream(s), s, 1, subr, "stream");
  require(is_u64(id), id, 2, subr, "non-negative integer");
  require(is_controller(controller), controller, 3, subr, "controller");
  return guarded(subr, [&] {
    sim::StreamEvaluator& st = stream_of(s).stream;
    const ControllerBox& c = controller_of(controller);
    check_fits(st.task(), c);
    Controller copy = c.controller;
    const uint64_t n = to_u64(id);
    without_guile([&] { st.submit(n, std::move(copy)); });
    return SCM_UNSPECIFIED;
  });
}

/// (%stream-wait S): the ids of S's jobs finished since the last call, in the order seen,
/// after waiting at most 100 ms with Guile mode released (returning as soon as one is in); ()
/// when none came; #f if SIGINT arrived (the jobs in flight are then abandoned).
SCM prim_stream_wait(SCM s) {
  require(is_stream(s), s, 1, "stream-wait", "stream");
  return guarded("stream-wait", [&] {
    sim::StreamEvaluator& st = stream_of(s).stream;
    if (g_interrupted.load()) {
      without_guile([&] { st.cancel(); });
      return SCM_BOOL_F;
    }
    std::vector<uint64_t> ids;
    {
      Profile* prof = active_profile();
      const ScopedSeconds timer(prof ? &prof->simulate_seconds : nullptr);
      without_guile([&] { ids = st.wait(kSliceMs); });
    }
    if (g_interrupted.load()) {
      without_guile([&] { st.cancel(); });
      return SCM_BOOL_F;
    }
    SCM out = SCM_EOL;
    for (auto it = ids.rbegin(); it != ids.rend(); ++it) out = scm_cons(scm_from_uint64(*it), out);
    return out;
  });
}

/// (%stream-take! S ID): the run record of S's finished job ID.
SCM prim_stream_take(SCM s, SCM id) {
  require(is_stream(s), s, 1, "stream-take!", "stream");
  require(is_u64(id), id, 2, "stream-take!", "non-negative integer");
  return guarded("stream-take!", [&] {
    StreamBox& box = stream_of(s);
    sim::RunRecord r = box.stream.take(to_u64(id));
    Profile* prof = active_profile();
    if (prof && box.profile_batch >= 0 && static_cast<size_t>(box.profile_batch) < prof->batch_steps.size()) {
      prof->batch_steps[static_cast<size_t>(box.profile_batch)].push_back(r.steps);
      ++prof->evaluated;
      ++prof->simulated;
    }
    return wrap_run(run_box(box.stream.task(), std::move(r)));
  });
}

/// (%stream-cancel! S): abandons every job of S in flight.
SCM prim_stream_cancel(SCM s) {
  require(is_stream(s), s, 1, "stream-cancel!", "stream");
  return guarded("stream-cancel!", [&] {
    sim::StreamEvaluator& st = stream_of(s).stream;
    without_guile([&] { st.cancel(); });
    return SCM_UNSPECIFIED;
  });
}

/// (%evaluator-stats EV): ((hits . N) (simulated . N) (threads . N) (cached . N) (backend . TEXT)
/// COUNTER ...), the COUNTERs being the backend's own (NAME . NUMBER) pairs.
SCM prim_evaluator_stats(SCM ev) {
  require(is_evaluator(ev), ev, 1, "evaluator-stats", "evaluator");
  return guarded("evaluator-stats", [&] {
    sim::PopulationEvaluator& pe = evaluator_of(ev).evaluator;
    const sim::EvaluationStats s = pe.stats();
    SCM extra = SCM_EOL;
    const auto counters = pe.backend().counters();
    for (auto it = counters.rbegin(); it != counters.rend(); ++it)
      extra = scm_cons(scm_cons(make_symbol(it->first), scm_from_double(it->second)), extra);
    SCM base = scm_list_5(scm_cons(scm_from_utf8_symbol("hits"), scm_from_size_t(s.cache_hits + s.duplicate_hits)),
                          scm_cons(scm_from_utf8_symbol("simulated"), scm_from_size_t(s.simulated)),
                          scm_cons(scm_from_utf8_symbol("threads"), scm_from_uint(pe.backend().parallelism())),
                          scm_cons(scm_from_utf8_symbol("cached"), scm_from_size_t(s.cached)),
                          scm_cons(scm_from_utf8_symbol("backend"), make_string(pe.backend().describe())));
    return scm_append(scm_list_2(base, extra));
  });
}

/// (%catch-interrupts ON): installs (#t) or removes (#f) the SIGINT flag handler; clears the flag.
SCM prim_catch_interrupts(SCM on) {
  g_interrupted.store(false);
  sim::set_episode_interrupt(false);
  g_signalled.store(false);
  if (scm_is_true(on) && !g_catching) {
    struct sigaction sa {};
    sa.sa_handler = on_sigint;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &g_old_sigint);
    g_catching = true;
  } else if (scm_is_false(on) && g_catching) {
    sigaction(SIGINT, &g_old_sigint, nullptr);
    g_catching = false;
  }
  return SCM_UNSPECIFIED;
}

/// (%interrupted?): whether SIGINT arrived since %catch-interrupts.
SCM prim_interrupted() { return scm_from_bool(g_interrupted.load()); }

/// (%interrupt-signalled?): whether the flag was set by SIGINT itself (Ctrl-C) rather than by
/// %raise-interrupt, since %catch-interrupts.
SCM prim_interrupt_signalled() { return scm_from_bool(g_signalled.load()); }

/// (%raise-interrupt): sets the flag as SIGINT would (for tests and hooks).
SCM prim_raise_interrupt() {
  g_interrupted.store(true);
  sim::set_episode_interrupt(true);
  return SCM_UNSPECIFIED;
}

}  // namespace

namespace {
BackendFactory& backend_factory() {
  static BackendFactory f;
  return f;
}
}  // namespace

namespace {
std::function<void(const std::string&)>& checkpoint_observer() {
  static std::function<void(const std::string&)> f;
  return f;
}

/// (%checkpoint-written PATH): tells the checkpoint observer, if any, that PATH is complete.
SCM prim_checkpoint_written(SCM path) {
  require(scm_is_string(path), path, 1, "checkpoint-written", "string");
  return guarded("checkpoint-written", [&] {
    if (checkpoint_observer()) checkpoint_observer()(to_string(path));
    return SCM_UNSPECIFIED;
  });
}
}  // namespace

void set_checkpoint_observer(std::function<void(const std::string&)> observer) {
  checkpoint_observer() = std::move(observer);
}

void set_backend_factory(BackendFactory factory) { backend_factory() = std::move(factory); }

std::shared_ptr<sim::EvaluationBackend> make_backend(unsigned threads) {
  if (backend_factory()) return backend_factory()(threads);
  return std::make_shared<sim::ThreadBackend>(threads);
}

void init_evaluator_glue() {
  define_foreign_type(g_evaluator_type, "evaluator", {"box"}, delete_box<EvaluatorBox>, false);
  define_primitive("%make-evaluator", prim_make_evaluator);
  define_primitive<1>("%evaluate", prim_evaluate);
  define_primitive("%evaluator-stats", prim_evaluator_stats);
  define_foreign_type(g_stream_type, "stream", {"box"}, delete_box<StreamBox>, false);
  define_primitive("%make-stream", prim_make_stream);
  define_primitive("%stream-submit!", prim_stream_submit);
  define_primitive("%stream-wait", prim_stream_wait);
  define_primitive("%stream-take!", prim_stream_take);
  define_primitive("%stream-cancel!", prim_stream_cancel);
  define_primitive("%checkpoint-written", prim_checkpoint_written);
  define_primitive("%catch-interrupts", prim_catch_interrupts);
  define_primitive("%interrupted?", prim_interrupted);
  define_primitive("%raise-interrupt", prim_raise_interrupt);
  define_primitive("%interrupt-signalled?", prim_interrupt_signalled);
}

}  // namespace evo::guile
