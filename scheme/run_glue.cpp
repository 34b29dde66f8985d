// scheme/run_glue.cpp: the <run-record> and <evaluator> foreign objects: simulation from Scheme.
//
// (%simulate C DEF) runs one episode on the Guile thread. An <evaluator> owns a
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

SCM g_run_type = SCM_BOOL_F;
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
  sim::PopulationEvaluator evaluator;  ///< the evaluation policy over the backend
  /// Evaluates `t` on `backend`.
  EvaluatorBox(sim::TaskDef t, std::shared_ptr<sim::EvaluationBackend> backend)
      : evaluator(std::move(t), std::move(backend)) {}
};


bool is_evaluator(SCM x) { return is_instance(x, g_evaluator_type); }
EvaluatorBox& evaluator_of(SCM x) { return *static_cast<EvaluatorBox*>(scm_foreign_object_ref(x, 0)); }

/// The accessor primitives: one template per field, (%run-FIELD RUN).
template <SCM (*Get)(const RunBox&)>
SCM run_accessor(SCM run) {
  require(is_run(run), run, 1, "run-record accessor", "run-record");
  return guarded("run-record accessor", [&] { return Get(run_of(run)); });
}

SCM get_steps(const RunBox& b) { return scm_from_int(b.record.steps); }
SCM get_exit(const RunBox& b) { return make_symbol(sim::exit_reason_name(b.record.exit)); }
SCM get_failed(const RunBox& b) { return scm_from_bool(b.record.failed); }
SCM get_start(const RunBox& b) { return vec3_to_scm(b.record.start_pos); }
SCM get_final(const RunBox& b) { return vec3_to_scm(b.record.final_pos); }
SCM get_max(const RunBox& b) { return vec3_to_scm(b.record.max_pos); }
SCM get_min(const RunBox& b) { return vec3_to_scm(b.record.min_pos); }
SCM get_min_forward(const RunBox& b) { return scm_from_double(b.record.min_forward); }
SCM get_min_up(const RunBox& b) { return scm_from_double(b.record.min_up); }
SCM get_energy(const RunBox& b) { return scm_from_double(b.record.energy); }
SCM get_contacts(const RunBox& b) {
  SCM out = SCM_EOL;
  for (auto it = b.record.ground_contacts.rbegin(); it != b.record.ground_contacts.rend(); ++it)
    out = scm_cons(scm_from_int(*it), out);
  return out;
}
SCM get_final_target(const RunBox& b) { return scm_from_double(b.record.final_target_distance); }
SCM get_min_target(const RunBox& b) { return scm_from_double(b.record.min_target_distance); }
SCM get_hash(const RunBox& b) { return scm_from_uint64(b.record.trajectory_hash); }
SCM get_pose_error(const RunBox& b) { return scm_from_double(b.record.pose_error); }
SCM get_root_error(const RunBox& b) { return scm_from_double(b.record.root_error); }
SCM get_reference_final(const RunBox& b) { return vec3_to_scm(b.record.reference_final_pos); }
SCM get_max_steps(const RunBox& b) { return scm_from_int(b.max_steps); }
SCM get_body_height(const RunBox& b) { return scm_from_double(b.body_height); }
SCM get_max_heading(const RunBox& b) { return scm_from_double(b.record.max_heading); }
SCM get_touchdowns(const RunBox& b) { return scm_from_int(b.record.touchdowns); }
SCM get_landing_step(const RunBox& b) { return b.record.landing_step > 0 ? scm_from_int(b.record.landing_step) : SCM_BOOL_F; }
SCM get_max_y_after_landing(const RunBox& b) {
  return b.record.landing_step > 0 ? scm_from_double(b.record.max_y_after_landing) : SCM_BOOL_F;
}
SCM get_score_by(const RunBox& b) { return make_symbol(b.score_by_target ? "target" : "final-z"); }
SCM get_offset(const RunBox& b) { return vec3_to_scm(b.offset); }
SCM get_step(const RunBox& b) { return scm_from_double(b.step); }
SCM get_mean_position(const RunBox& b) { return vec3_to_scm(b.record.mean_pos); }
SCM get_heading_change(const RunBox& b) { return scm_from_double(b.record.heading_change); }
SCM get_trace_names(const RunBox& b) {
  SCM out = SCM_EOL;
  for (auto it = b.record.traces.rbegin(); it != b.record.traces.rend(); ++it) out = scm_cons(make_string(it->name), out);
  return out;
}
/// The record of each start (sim::RunRecord::starts), each with the run's task facts: a list,
/// empty for a run of one start.
SCM get_starts(const RunBox& b) {
  SCM out = SCM_EOL;
  for (auto it = b.record.starts.rbegin(); it != b.record.starts.rend(); ++it) {
    RunBox one = b;
    one.record = *it;
    out = scm_cons(wrap_run(std::move(one)), out);
  }
  return out;
}

/// (%run-trace RUN NAME): the values of channel NAME as a vector, or #f if not recorded.
SCM prim_run_trace(SCM run, SCM name) {
  require(is_run(run), run, 1, "run-trace", "run-record");
  require(is_name(name), name, 2, "run-trace", "channel name");
  return guarded("run-trace", [&]() -> SCM {
    const std::string n = to_string(name);
    for (const auto& t : run_of(run).record.traces)
      if (t.name == n) {
        SCM out = scm_c_make_vector(t.values.size(), SCM_BOOL_F);
        for (size_t i = 0; i < t.values.size(); ++i) scm_c_vector_set_x(out, i, scm_from_double(t.values[i]));
        return out;
      }
    return SCM_BOOL_F;
  });
}

/// (%run? X)
SCM prim_run_p(SCM x) { return scm_from_bool(is_run(x)); }

/// (%run=? A B): bitwise equality of the records and their task facts.
SCM prim_run_equal(SCM a, SCM b) {
  require(is_run(a), a, 1, "run=?", "run-record");
  require(is_run(b), b, 2, "run=?", "run-record");
  const RunBox& x = run_of(a);
  const RunBox& y = run_of(b);
  return scm_from_bool(x.record == y.record && x.max_steps == y.max_steps && x.body_height == y.body_height &&
                       x.offset == y.offset && x.step == y.step && x.score_by_target == y.score_by_target);
}

/// A finite real from a fields value; throws UsageError otherwise.
double real_field(const std::string& key, SCM v) { return finite_real("make-run-record: " + key, v); }

/// A #(x y z) or (x y z) of finite reals from a fields value; throws UsageError otherwise.
sim::Vec3 vec3_field(const std::string& key, SCM v) { return finite_vec3("make-run-record: " + key, v); }

/// The fields %make-run-record reads, each spelled once in kRunFields.
enum class RunField {
  Steps, ExitReason, Failed, StartPosition, FinalPosition, MaxPosition, MinPosition, MinForward, MinUp,
  Energy, GroundContacts, FinalTargetDistance, MinTargetDistance, MaxSteps, BodyHeight, SceneOffset,
  MeanPosition, HeadingChange, Step, LandingStep, MaxYAfterLanding, ScoreBy, MaxHeading, Touchdowns,
};
const SymbolName<RunField> kRunFields[] = {
    {RunField::Steps, "steps"},
    {RunField::ExitReason, "exit-reason"},
    {RunField::Failed, "failed"},
    {RunField::StartPosition, "start-position"},
    {RunField::FinalPosition, "final-position"},
    {RunField::MaxPosition, "max-position"},
    {RunField::MinPosition, "min-position"},
    {RunField::MinForward, "min-forward"},
    {RunField::MinUp, "min-up"},
    {RunField::Energy, "energy"},
    {RunField::GroundContacts, "ground-contacts"},
    {RunField::FinalTargetDistance, "final-target-distance"},
    {RunField::MinTargetDistance, "min-target-distance"},
    {RunField::MaxSteps, "max-steps"},
    {RunField::BodyHeight, "body-height"},
    {RunField::SceneOffset, "scene-offset"},
    {RunField::MeanPosition, "mean-position"},
    {RunField::HeadingChange, "heading-change"},
    {RunField::Step, "step"},
    {RunField::LandingStep, "landing-step"},
    {RunField::MaxYAfterLanding, "max-y-after-landing"},
    {RunField::ScoreBy, "score-by"},
    {RunField::MaxHeading, "max-heading"},
    {RunField::Touchdowns, "touchdowns"},
};
static_assert(std::size(kRunFields) == static_cast<size_t>(RunField::Touchdowns) + 1, "a run field needs a row");

/// Sets field `f` (spelled `key`) of `b` from `v`; throws UsageError for a bad value.
void set_run_field(RunBox& b, RunField f, const std::string& key, SCM v) {
  sim::RunRecord& r = b.record;
  switch (f) {
    case RunField::Steps:
      if (!is_int_in(v, 0, 1 << 30)) throw UsageError("make-run-record: steps must be a non-negative integer");
      r.steps = scm_to_int(v);
      return;
    case RunField::ExitReason:
      if (!is_name(v) || !sim::find_exit_reason(to_string(v), &r.exit))
        throw UsageError("make-run-record: unknown exit-reason");
      return;
    case RunField::Failed: r.failed = scm_is_true(v); return;
    case RunField::StartPosition: r.start_pos = vec3_field(key, v); return;
    case RunField::FinalPosition: r.final_pos = vec3_field(key, v); return;
    case RunField::MaxPosition: r.max_pos = vec3_field(key, v); return;
    case RunField::MinPosition: r.min_pos = vec3_field(key, v); return;
    case RunField::MinForward: r.min_forward = real_field(key, v); return;
    case RunField::MinUp: r.min_up = real_field(key, v); return;
    case RunField::Energy: r.energy = real_field(key, v); return;
    case RunField::GroundContacts:
      if (!is_list_of(v, [](SCM x) { return scm_is_exact_integer(x) != 0; }))
        throw UsageError("make-run-record: ground-contacts must be a list of integers");
      for (SCM c = v; scm_is_pair(c); c = SCM_CDR(c)) {
        if (!is_int_in(SCM_CAR(c), 0, 1 << 30)) throw UsageError("make-run-record: bad ground-contacts count");
        r.ground_contacts.push_back(scm_to_int(SCM_CAR(c)));
      }
      return;
    case RunField::FinalTargetDistance: r.final_target_distance = real_field(key, v); return;
    case RunField::MinTargetDistance: r.min_target_distance = real_field(key, v); return;
    case RunField::MaxSteps:
      if (!is_int_in(v, 1, 1 << 30)) throw UsageError("make-run-record: max-steps must be a positive integer");
      b.max_steps = scm_to_int(v);
      return;
    case RunField::BodyHeight: b.body_height = real_field(key, v); return;
    case RunField::SceneOffset: b.offset = vec3_field(key, v); return;
    case RunField::MeanPosition: b.record.mean_pos = vec3_field(key, v); return;
    case RunField::HeadingChange: b.record.heading_change = real_field(key, v); return;
    case RunField::Step:
      b.step = real_field(key, v);
      if (!(b.step > 0)) throw UsageError("make-run-record: step must be a positive number of seconds");
      return;
    case RunField::LandingStep:
      if (!is_int_in(v, 0, 1 << 30)) throw UsageError("make-run-record: landing-step must be a non-negative integer");
      r.landing_step = scm_to_int(v);
      return;
    case RunField::MaxYAfterLanding: r.max_y_after_landing = real_field(key, v); return;
    case RunField::MaxHeading: r.max_heading = real_field(key, v); return;
    case RunField::Touchdowns:
      if (!is_int_in(v, 0, 1 << 30)) throw UsageError("make-run-record: touchdowns must be a non-negative integer");
      r.touchdowns = scm_to_int(v);
      return;
    case RunField::ScoreBy: {
      const std::string s = is_name(v) ? to_string(v) : "";
      if (s != "final-z" && s != "target") throw UsageError("make-run-record: score-by must be final-z or target");
      b.score_by_target = s == "target";
      return;
    }
  }
}

/// (%make-run-record FIELDS): a run record built from an alist, for tests and experiments.
/// Unlisted fields keep RunRecord's defaults; max-steps defaults to 2500 and body-height to 2
/// (the walk task's).
SCM prim_make_run(SCM fields) {
  require(is_list_of(fields, is_symbol_entry), fields, 1, "make-run-record", "alist of (SYMBOL . VALUE)");
  return guarded("make-run-record", [&] {
    RunBox b;
    b.max_steps = 2500;
    b.body_height = 2.0;
    for (SCM f = fields; scm_is_pair(f); f = SCM_CDR(f)) {
      const std::string key = to_string(SCM_CAR(SCM_CAR(f)));
      RunField field;
      if (!value_of(kRunFields, key, &field))
        throw UsageError("make-run-record: unknown field " + key + " (known: " + symbols_of(kRunFields) + ")");
      set_run_field(b, field, key, SCM_CDR(SCM_CAR(f)));
    }
    return wrap_run(std::move(b));
  });
}

/// (%simulate C DEF): one episode on this thread.
SCM prim_simulate(SCM c, SCM def) {
  require(is_controller(c), c, 1, "simulate", "controller");
  require(is_task_def(def), def, 2, "simulate", "task definition");
  return guarded("simulate", [&] {
    const sim::TaskDef& task = task_def_of(def).def;
    check_fits(task, controller_of(c));
    return wrap_run(run_box(task, sim::run_episode(task, controller_of(c).controller)));
  });
}

/// (%export-bvh C DEF FILE STRIDE [FPS]): replays C and writes FILE, every STRIDE-th step or,
/// with FPS > 0 (STRIDE then 1), at FPS frames per second; returns the run record.
SCM prim_export_bvh(SCM c, SCM def, SCM file, SCM stride, SCM fps) {
  if (SCM_UNBNDP(fps)) fps = scm_from_int(0);
  require(is_controller(c), c, 1, "export-bvh", "controller");
  require(is_task_def(def), def, 2, "export-bvh", "task definition");
  require(scm_is_string(file), file, 3, "export-bvh", "string");
  require(is_int_in(stride, 1, 1000000), stride, 4, "export-bvh", "positive integer");
  require(is_real(fps) && scm_to_double(fps) >= 0 && scm_to_double(fps) <= 10000, fps, 5, "export-bvh",
          "frame rate in (0, 10000], or 0 for the stride");
  require(scm_to_double(fps) == 0 || scm_to_int(stride) == 1, fps, 5, "export-bvh", "either #:fps or #:stride, not both");
  return guarded("export-bvh", [&] {
    const sim::TaskDef& task = task_def_of(def).def;
    check_fits(task, controller_of(c));
    sim::BvhWriteOptions opt;
    opt.stride = to_int(stride);
    opt.fps = to_double(fps);
    return wrap_run(run_box(task, sim::export_bvh(task, controller_of(c).controller, to_string(file), opt)));
  });
}

/// (%export-clip-bvh DEF FILE STRIDE FPS): DEF's reference clip played as it is (sim::play_clip)
/// and written to FILE as BVH, as %export-bvh writes a run; returns the record.
SCM prim_export_clip_bvh(SCM def, SCM file, SCM stride, SCM fps) {
  require(is_task_def(def), def, 1, "export-bvh", "task definition");
  require(scm_is_string(file), file, 2, "export-bvh", "string");
  require(is_int_in(stride, 1, 1000000), stride, 3, "export-bvh", "positive integer");
  require(is_real(fps) && scm_to_double(fps) >= 0 && scm_to_double(fps) <= 10000, fps, 4, "export-bvh",
          "frame rate in (0, 10000], or 0 for the stride");
  require(scm_to_double(fps) == 0 || scm_to_int(stride) == 1, fps, 4, "export-bvh", "either #:fps or #:stride, not both");
  return guarded("export-bvh", [&] {
    const sim::TaskDef& task = task_def_of(def).def;
    sim::BvhWriteOptions opt;
    opt.stride = to_int(stride);
    opt.fps = to_double(fps);
    opt.step = task.world.step;
    sim::BvhWriter w(to_string(file), opt);
    return wrap_run(run_box(task, sim::play_clip(task, &w)));
  });
}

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

void check_fits(const sim::TaskDef& task, const ControllerBox& c) {
  if (c.ops->inputs != task.creature.inputs())
    throw UsageError("the controller's operator set has other input names than creature " + task.creature.name +
                     " offers");
  sim::check_controller(task.creature, c.controller);
}

SCM vec3_to_scm(const sim::Vec3& v) {
  SCM out = scm_c_make_vector(3, SCM_BOOL_F);
  scm_c_vector_set_x(out, 0, scm_from_double(v.x));
  scm_c_vector_set_x(out, 1, scm_from_double(v.y));
  scm_c_vector_set_x(out, 2, scm_from_double(v.z));
  return out;
}

sim::Vec3 finite_vec3(const std::string& label, SCM v) {
  if (!is_real_sequence(v)) throw UsageError(label + " must be #(x y z)");
  std::vector<double> d = to_doubles(v);
  if (d.size() != 3) throw UsageError(label + " must have three numbers");
  for (double x : d)
    if (!std::isfinite(x)) throw UsageError(label + " must be finite");
  return {d[0], d[1], d[2]};
}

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

bool is_run(SCM x) { return is_instance(x, g_run_type); }
const RunBox& run_of(SCM x) { return *static_cast<RunBox*>(scm_foreign_object_ref(x, 0)); }
SCM wrap_run(RunBox box) {
  auto* heap = new RunBox(std::move(box));
  return scm_make_foreign_object_1(g_run_type, heap);
}

RunBox run_box(const sim::TaskDef& task, sim::RunRecord record) {
  RunBox b;
  b.record = std::move(record);
  b.max_steps = task.episode.max_steps;
  b.body_height = task.creature.standing_height();  // the Sims creature's root box height, 2
  b.offset = task.scene.creature_offset;
  b.step = task.world.step;
  b.score_by_target = task.scene.score_by_target;
  return b;
}

void init_run_glue() {
  define_foreign_type(g_run_type, "run-record", {"box"}, delete_box<RunBox>);
  define_foreign_type(g_evaluator_type, "evaluator", {"box"}, delete_box<EvaluatorBox>, false);
  define_primitive("%run-steps", run_accessor<get_steps>);
  define_primitive("%run-exit-reason", run_accessor<get_exit>);
  define_primitive("%run-failed?", run_accessor<get_failed>);
  define_primitive("%run-start-position", run_accessor<get_start>);
  define_primitive("%run-final-position", run_accessor<get_final>);
  define_primitive("%run-max-position", run_accessor<get_max>);
  define_primitive("%run-min-position", run_accessor<get_min>);
  define_primitive("%run-min-forward", run_accessor<get_min_forward>);
  define_primitive("%run-min-up", run_accessor<get_min_up>);
  define_primitive("%run-energy", run_accessor<get_energy>);
  define_primitive("%run-ground-contacts", run_accessor<get_contacts>);
  define_primitive("%run-final-target-distance", run_accessor<get_final_target>);
  define_primitive("%run-min-target-distance", run_accessor<get_min_target>);
  define_primitive("%run-trajectory-hash", run_accessor<get_hash>);
  define_primitive("%run-pose-error", run_accessor<get_pose_error>);
  define_primitive("%run-root-error", run_accessor<get_root_error>);
  define_primitive("%run-reference-final-position", run_accessor<get_reference_final>);
  define_primitive("%run-max-steps", run_accessor<get_max_steps>);
  define_primitive("%run-body-height", run_accessor<get_body_height>);
  define_primitive("%run-step", run_accessor<get_step>);
  define_primitive("%run-mean-position", run_accessor<get_mean_position>);
  define_primitive("%run-heading-change", run_accessor<get_heading_change>);
  define_primitive("%run-scene-offset", run_accessor<get_offset>);
  define_primitive("%run-landing-step", run_accessor<get_landing_step>);
  define_primitive("%run-max-heading", run_accessor<get_max_heading>);
  define_primitive("%run-touchdowns", run_accessor<get_touchdowns>);
  define_primitive("%run-max-y-after-landing", run_accessor<get_max_y_after_landing>);
  define_primitive("%run-score-by", run_accessor<get_score_by>);
  define_primitive("%run-trace-names", run_accessor<get_trace_names>);
  define_primitive("%run-starts", run_accessor<get_starts>);
  define_primitive("%run-trace", prim_run_trace);
  define_primitive("%run?", prim_run_p);
  define_primitive("%run=?", prim_run_equal);
  define_primitive("%make-run-record", prim_make_run);
  define_primitive("%simulate", prim_simulate);
  define_primitive<1>("%export-bvh", prim_export_bvh);
  define_primitive("%export-clip-bvh", prim_export_clip_bvh);
  define_primitive("%make-evaluator", prim_make_evaluator);
  define_primitive<1>("%evaluate", prim_evaluate);
  define_primitive("%evaluator-stats", prim_evaluator_stats);
  define_primitive("%checkpoint-written", prim_checkpoint_written);
  define_primitive("%catch-interrupts", prim_catch_interrupts);
  define_primitive("%interrupted?", prim_interrupted);
  define_primitive("%raise-interrupt", prim_raise_interrupt);
  define_primitive("%interrupt-signalled?", prim_interrupt_signalled);
}

}  // namespace evo::guile
