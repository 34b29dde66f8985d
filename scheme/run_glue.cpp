// scheme/run_glue.cpp: the <run-record> foreign object: simulation from Scheme.
//
// (%simulate C DEF) runs one episode on the Guile thread; the run record's accessors, and
// make-run-record's fields (kRunFields). The <evaluator>, which runs a population, is
// scheme/evaluator_glue.cpp.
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
}

}  // namespace evo::guile
