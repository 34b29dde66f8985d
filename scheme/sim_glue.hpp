// scheme/sim_glue.hpp: what the simulator-facing glue files share (task_glue.cpp, run_glue.cpp,
// population_glue.cpp, xml_glue.cpp): the wrapped sim values and their init functions.
//
// Like glue.hpp's boxes, every wrapped value is immutable once wrapped: primitives that
// "change" a creature or task definition return a new object.
#pragma once

#include <libguile.h>

#include "scheme/glue.hpp"
#include "sim/sim.hpp"
#include "sim/timing.hpp"

#include <functional>
#include <optional>
#include <utility>
#include <vector>
#include <memory>
#include <string>

namespace evo::guile {

/// The C++ value behind a Scheme <creature>: a validated creature definition.
struct CreatureBox {
  sim::CreatureDef def;  ///< the figure
};

/// The C++ value behind a Scheme <task-def>: everything a run depends on besides the
/// controller (the Scheme <task> record adds the operators, fitness and style points).
struct TaskDefBox {
  sim::TaskDef def;  ///< world, creature, scene, episode
};

/// The C++ value behind a Scheme <run-record>: a run's record plus the few task facts the
/// thesis's fitness reads alongside it (MaxSimSteps, the root's height, the scene offset).
struct RunBox {
  sim::RunRecord record;     ///< what the run produced
  int max_steps = 0;         ///< EpisodeDef::max_steps of the task that ran
  double body_height = 0.0;  ///< CreatureDef::standing_height() of the figure (2 for Sims: its root box)
  sim::Vec3 offset;          ///< SceneDef::creature_offset (the beam lifts the figure)
  double step = 0.009;       ///< WorldDef::step of the task that ran (seconds per step)
  bool score_by_target = false;  ///< SceneDef::score_by_target: thesis-base-fitness scores the target distance
};

/// True if `x` is a <creature>.
bool is_creature(SCM x);
/// The box of a checked <creature>.
const CreatureBox& creature_of(SCM x);
/// Wraps a creature in a new <creature>. Callable inside a guarded body.
SCM wrap_creature(sim::CreatureDef def);

/// True if `x` is a <task-def>.
bool is_task_def(SCM x);
/// The box of a checked <task-def>.
const TaskDefBox& task_def_of(SCM x);
/// Wraps a task definition in a new <task-def>. Callable inside a guarded body.
SCM wrap_task_def(sim::TaskDef def);

/// Throws UsageError unless controller `c` fits the task's creature (its input names and
/// DOFs). Inside a guarded body only.
void check_fits(const sim::TaskDef& task, const ControllerBox& c);
/// A Scheme vector #(x y z). Never raises.
SCM vec3_to_scm(const sim::Vec3& v);
/// The value `v` named `label` (e.g. "task setting gravity") as a vector #(x y z) or a list
/// (x y z) of finite reals; throws UsageError "LABEL must be #(x y z)", "LABEL must have three
/// numbers" or "LABEL must be finite" otherwise. Inside a guarded body only.
sim::Vec3 finite_vec3(const std::string& label, SCM v);

/// True if `x` is a <run-record>.
bool is_run(SCM x);
/// The box of a checked <run-record>.
const RunBox& run_of(SCM x);
/// Wraps a run record in a new <run-record>. Callable inside a guarded body.
SCM wrap_run(RunBox box);
/// The RunBox of `record` produced on `task`.
RunBox run_box(const sim::TaskDef& task, sim::RunRecord record);

/// Makes `def` known to creature_inputs() and known_creatures() under its name, so .gp files
/// naming it can be read (the built-in "sims" is always known). A later definition with the
/// same name replaces the earlier one. The registry holds the figure: figure_of(def) without
/// the sensor groups that are task settings (balance, ref-vel).
void register_creature(const sim::CreatureDef& def);
/// The registered creature named `name` (an old NAME+balance or NAME+refvel name: NAME's, with
/// those groups on; sim::legacy_figure_name); throws UsageError listing the known names.
sim::CreatureDef registered_creature(const std::string& name);
/// Whether registered_creature(name) finds one.
bool is_known_creature(const std::string& name);
/// The name of the figure `name` stands for: an old NAME+balance's NAME when NAME is
/// registered, else `name`.
std::string figure_name(const std::string& name);
/// `def` under its figure's name: an old creature form named NAME+balance (or +refvel) that
/// offers those groups is NAME's (docs/sim.md, "Sensors").
sim::CreatureDef figure_of(sim::CreatureDef def);
/// The inputs of the registered creature `name` with exactly the sensor groups `sensors`
/// (a controller file's (sensors GROUP ...)), or its own without; throws UsageError.
std::vector<std::string> figure_inputs(const std::string& name, const std::optional<std::vector<std::string>>& sensors);
/// The sensor groups a controller over the registered creature `name` with the input names
/// `inputs` reads, for its file's (sensors GROUP ...): none when they are the figure's own
/// (or `name` is unknown, or no set of groups gives them).
std::optional<std::vector<std::string>> sensors_for_inputs(const std::string& name, const std::vector<std::string>& inputs);

/// Makes the backend a new <evaluator> runs its episodes on, given evolve's #:threads.
using BackendFactory = std::function<std::shared_ptr<sim::EvaluationBackend>(unsigned threads)>;
/// Replaces the backend factory (the default makes a sim::ThreadBackend of `threads` threads).
/// The executable installs the MPI backend's factory when it runs as rank 0 of an MPI job
/// (docs/cluster.md). Call before any evaluator is made; an empty function restores the default.
void set_backend_factory(BackendFactory factory);
/// A backend from the current factory.
std::shared_ptr<sim::EvaluationBackend> make_backend(unsigned threads);

/// Called with the path of each checkpoint once it is completely written ((%checkpoint-written
/// PATH)); the executable under MPI uses it for the message printed if the job dies.
void set_checkpoint_observer(std::function<void(const std::string&)> observer);

/// Wall-clock counters of the evolve loop's C++ side, gathered between (%profile-start!) and
/// (%profile-stop!): for benchmarks (bench/thesis-run), never part of a run record. Touched
/// only on the Guile thread that calls the primitives (profile_glue.cpp).
struct Profile {
  double evaluate_seconds = 0.0;  ///< inside %evaluate: cache, simulation, wrapping the records
  double simulate_seconds = 0.0;  ///< of which with Guile released, waiting for the workers
  double breed_seconds = 0.0;     ///< inside %breed and %random-controllers
  size_t evaluated = 0;           ///< individuals passed to %evaluate
  size_t simulated = 0;           ///< of which simulated
  size_t cache_hits = 0;          ///< of which found in the cache (the previous call's records)
  size_t duplicate_hits = 0;      ///< of which identical to an earlier individual of the same call
  size_t scored_early = 0;        ///< records handed to %evaluate's READY while episodes still ran
  size_t scored_late = 0;         ///< records handed to READY after the last episode ended
  double ready_early_seconds = 0.0;  ///< in READY while episodes still ran (overlapped)
  double ready_late_seconds = 0.0;   ///< in READY after the last episode ended (serial)
  double running_seconds = 0.0;      ///< from each call's jobs starting to the last one seen done
  unsigned threads = 0;           ///< worker threads of the last evaluator used
  sim::EvaluatorTiming workers;   ///< the workers' own split of the simulations
  /// The backend's own counters after the last %evaluate (EvaluationBackend::counters, e.g.
  /// the MPI backend's bytes and rank-0 seconds, cumulative over the backend's life).
  std::vector<std::pair<std::string, double>> backend;
  /// Per %evaluate call, the steps of each episode it simulated, in the order its jobs were
  /// handed to the backend: the trace bench/cluster-run schedules onto modelled clusters.
  std::vector<std::vector<int>> batch_steps;
};

/// The counters being gathered, or null when no profile is running.
Profile* active_profile();

/// Adds the wall-clock time of its own lifetime to `*seconds` (nothing when it is null).
class ScopedSeconds {
 public:
  /// Starts timing into `seconds` (may be null).
  explicit ScopedSeconds(double* seconds);
  /// Adds the elapsed time.
  ~ScopedSeconds();
  /// Not copyable: one timer, one addition.
  ScopedSeconds(const ScopedSeconds&) = delete;
  /// Not copyable.
  ScopedSeconds& operator=(const ScopedSeconds&) = delete;

 private:
  double* seconds_;  ///< where to add, or null
  double start_;     ///< steady-clock seconds at construction
};

/// Creates the <creature> and <task-def> types (once) and defines their primitives.
void init_task_glue();
/// Registers the reference-clip primitives (%creature-with-clip, %creature-clip-...).
void init_clip_glue();
/// Creates the <run-record> type (once) and defines the simulation primitives.
void init_run_glue();
/// Defines the <evaluator> type and its primitives (%make-evaluator, %evaluate,
/// %evaluator-stats), Ctrl-C's flag (%catch-interrupts, %interrupted?, ...) and
/// %checkpoint-written (evaluator_glue.cpp).
void init_evaluator_glue();
/// Defines the population primitives: random populations, breeding, .gp text, atomic writes.
void init_population_glue();
/// Defines the XML primitives: the appendix D config, appendix B controllers.
void init_xml_glue();
/// Defines the profile primitives: %profile-start!, %profile-stop!, %profile.
void init_profile_glue();
/// Defines the glTF export and run report primitives (gltf_glue.cpp).
void init_gltf_glue();
/// Defines %series-svg, the SVG text of a series plot (viewer_glue.cpp, beside %plot-series,
/// whose plot it is; defined with the extension, not with the viewer's primitives).
void init_plot_glue();

}  // namespace evo::guile
