// bench-sim: the simulator's cost per step, where it goes, and its parallel efficiency.
//
// Random controllers with ~50-node and ~200-node genomes (full method under a size limit,
// thesis operator set over the creature's inputs) run full-length walk-task episodes (the hard
// constraints are off, so every run lasts --steps unless the health guard ends it). Everything
// goes through sim::ThreadBackend's public interface (constructor, evaluate, set_timing, timing).
//
// Each repetition measures, for every subject (a creature and a genome size), back to back:
//   - every controller twice in a row, once on a worker with the workers' timing on (the
//     worker times the episode itself) and once with run_episode on this thread, untimed (the
//     order alternating), so that the timed and the untimed cost of a repetition come from the
//     same seconds of the machine and neither includes handing the job to a thread;
//   - the throughput of all controllers on 1 and on 2 workers, back to back (order alternating);
//   - one round of the busy-loop calibration (a pure integer loop on 1, then 2 threads).
// Shares and ratios are computed within a repetition, then summarised over the repetitions:
//   us_per_step_N                 wall time per step, whole episodes, one thread, timing off
//   cpu_us_per_step_N             the same in the thread's CPU time (leaves out the time other
//                                 processes held the core)
//   step_loop_us_per_step_timed_N the step loop per step with timing on (4 clock reads a step)
//   worldstep_us_per_step_N       of which inside dWorldStep
//   outside_worldstep_share_N     1 - dWorldStep / step loop, both from the same timed runs
//   genome_share_N                genome evaluation / step loop, the same timed runs
//   timed_over_untimed_N          whole timed episodes / whole untimed episodes (the cost of
//                                 the clock reads, as a ratio; near 1)
//   evals_per_sec_1thread_N, evals_per_sec_2threads_N, efficiency_2threads_N (= e2 / (2 e1))
//   calibration_efficiency_2threads_N  the busy loop's efficiency in the same repetition
//   efficiency_vs_calibration_N   efficiency_2threads / calibration of the same repetition
//   efficiency_2threads_quickstep_lock_N  the 2-thread pass again with every QuickStep under the
//                                 process-wide lock (sim::set_quickstep_lock), over the same e1
// With --creature FILE (a BVH rig and its limits sidecar) the same figures are printed for
// that figure, prefixed creature_, and its ratios to the five-box creature of the same
// repetition (creature_over_box_*). The calibration (best-of-3 rounds' spread) is printed
// before and after the whole run (--calibration MILLIONS iterations a pass; a repetition's
// round uses half). Every timing prints _median, _min, _max and _reps
// (bench/spread.hpp); a share outside 0-100% is reported as a bug (stderr, exit status 1).
//
//   bench-sim [--controllers N] [--steps N] [--reps N] [--nodes N]
//             [--creature FILE.bvh [--limits FILE.limits] [--creature-controllers N]
//              [--creature-steps N]]
//   bench-sim --calibrate     only the calibration (bench/thesis-run prints it beside its run)
//   bench-sim --counts ...    one untimed pass of every subject on one worker (with --creature:
//                             of the creature's only), printing the steps simulated: the
//                             workload bench/counts runs under callgrind
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "bench/arguments.hpp"
#include "bench/spread.hpp"
#include "interp/interp.hpp"
#include "sim/sim.hpp"
#include "sim/timing.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using evo::bench::Spread;

constexpr const char* kUsage =
    "bench-sim [--controllers N] [--steps N] [--reps N] [--nodes N] [--creature FILE.bvh "
    "[--limits FILE.limits] [--creature-controllers N] [--creature-steps N]] [--calibration MILLIONS] [--counts] "
    "| --calibrate [--calibration MILLIONS]";

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/// A controller whose every DOF genome is a full tree of about `nodes` nodes.
evo::Controller make_controller(const evo::sim::CreatureDef& creature, const evo::OperatorSet& ops, int nodes,
                                uint64_t index) {
  evo::Controller c;
  c.dofs = creature.dof_names();
  for (size_t d = 0; d < c.dofs.size(); ++d) {
    evo::Rng rng = evo::Rng::stream(2024, static_cast<uint64_t>(nodes), index * 1024 + d, evo::Purpose::Experiment);
    c.genomes.push_back(evo::full(rng, ops, evo::LimitType::Size, nodes));
  }
  return c;
}

/// A pure integer loop: `iterations` steps of a 64-bit LCG; returns the state so the
/// compiler cannot drop it.
uint64_t busy(uint64_t iterations, uint64_t seed) {
  uint64_t x = seed;
  for (uint64_t i = 0; i < iterations; ++i) x = x * 6364136223846793005ull + 1442695040888963407ull;
  return x;
}

/// Iterations of one calibration pass (--calibration, in millions; 200 M by default).
uint64_t calibration_iterations = 200'000'000;

/// One round of the calibration: the efficiency of two threads doing `iterations` each
/// against one thread doing it once, timed back to back.
double calibration_round(uint64_t iterations, uint64_t seed) {
  static volatile uint64_t sink = 0;
  auto t0 = Clock::now();
  sink = sink + busy(iterations, seed);
  const double one = seconds_since(t0);
  uint64_t r[2] = {0, 0};
  t0 = Clock::now();
  std::thread a([&] { r[0] = busy(iterations, seed + 1); });
  std::thread b([&] { r[1] = busy(iterations, seed + 2); });
  a.join();
  b.join();
  const double two = seconds_since(t0);
  sink = sink + r[0] + r[1];
  return one / two;  // (2 * work / two) / (2 * work / one)
}

/// `rounds` calibration rounds.
Spread calibration(uint64_t iterations, int rounds) {
  Spread s;
  for (int r = 0; r < rounds; ++r) s.add(calibration_round(iterations, 1 + 3 * static_cast<uint64_t>(r)));
  return s;
}

void print_calibration(const std::string& name, const Spread& s) {
  // An efficiency is a ratio of two rates, not a part of a whole: noise can put it above 100%.
  evo::bench::print_spread(name, s, "%", 1, 100.0);
}

/// A creature, a genome size and its controllers; the figures gathered for it.
struct Subject {
  std::string prefix;  ///< "" for the five-box creature, "creature_" for --creature
  int nodes = 50;      ///< genome size
  evo::sim::TaskDef task;
  std::vector<evo::Controller> controllers;
  double mean_nodes = 0;
  long steps = -1;     ///< steps of one pass (the same in every pass: the runs are deterministic)
  long failed = 0;     ///< runs the health guard ended
  uint64_t hash = 0;   ///< combined trajectory hash of the first pass
  long other_records = 0;     ///< passes (1 or 2 workers) whose records differ from the first pass's
  bool steps_agree = true;    ///< timed and untimed passes simulated the same steps
  Spread us_per_step, cpu_us_per_step, loop_us_timed, world_us, outside, genome, timed_over_untimed;
  Spread eps1, eps2, efficiency, efficiency_locked, calibration, vs_calibration;
  std::string name(const std::string& figure) const { return prefix + figure + "_" + std::to_string(nodes); }
};

uint64_t combined_hash(const std::vector<evo::sim::RunRecord>& records) {
  uint64_t h = 0;
  for (const auto& r : records) h = h * 1099511628211ull ^ r.trajectory_hash;
  return h;
}

/// Checks a pass's records against the subject's first pass.
void check_records(Subject& s, const std::vector<evo::sim::RunRecord>& records) {
  const uint64_t h = combined_hash(records);
  if (s.steps < 0) {
    s.hash = h;
    s.steps = 0;
    s.failed = 0;
    for (const auto& r : records) {
      s.steps += r.steps;
      s.failed += r.failed ? 1 : 0;
    }
  } else if (h != s.hash) {
    ++s.other_records;
  }
}

/// The workers for one repetition.
struct Workers {
  evo::sim::ThreadBackend one{1};
  evo::sim::ThreadBackend two{2};
};

/// One repetition of every measurement of `s`.
void measure(Subject& s, Workers& w, int rep) {
  // Step split: each controller timed (on the worker) and untimed (on this thread), back to back.
  double untimed = 0, untimed_cpu = 0, timed_episode = 0, loop = 0, world = 0, genome = 0;
  long untimed_steps = 0, timed_steps = 0;
  std::vector<evo::sim::RunRecord> records;
  for (size_t i = 0; i < s.controllers.size(); ++i) {
    const std::span<const evo::Controller> one(&s.controllers[i], 1);
    for (int k = 0; k < 2; ++k) {
      const bool timed = (k == 0) == (rep % 2 == 0);
      if (timed) {  // on the worker, which times its own episode (no hand-over in the figure)
        w.one.set_timing(true);
        (void)w.one.evaluate(s.task, one);
        const evo::sim::EvaluatorTiming et = w.one.timing();
        timed_episode += et.episode_seconds;
        loop += et.steps.total_seconds;
        world += et.steps.world_step_seconds;
        genome += et.steps.genome_seconds;
        timed_steps += et.steps.steps;
      } else {      // on this thread: the episode alone, no hand-over to a worker either
        const double c0 = evo::bench::thread_cpu_seconds();
        const auto t0 = Clock::now();
        evo::sim::RunRecord r = evo::sim::run_episode(s.task, s.controllers[i]);
        untimed += seconds_since(t0);
        untimed_cpu += evo::bench::thread_cpu_seconds() - c0;
        untimed_steps += r.steps;
        records.push_back(std::move(r));
      }
    }
  }
  w.one.set_timing(false);
  check_records(s, records);
  if (timed_steps != untimed_steps) s.steps_agree = false;
  const double steps = double(std::max(1L, untimed_steps));
  s.us_per_step.add(1e6 * untimed / steps);
  s.cpu_us_per_step.add(1e6 * untimed_cpu / steps);
  s.loop_us_timed.add(1e6 * loop / steps);
  s.world_us.add(1e6 * world / steps);
  s.outside.add(loop > 0 ? 1.0 - world / loop : 0.0);
  s.genome.add(loop > 0 ? genome / loop : 0.0);
  s.timed_over_untimed.add(timed_episode / untimed);

  // Throughput on 1 and 2 workers, back to back, the order alternating.
  double eps[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    const int t = (rep % 2 == 0) ? k : 1 - k;
    evo::sim::ThreadBackend& ev = t == 0 ? w.one : w.two;
    const auto t0 = Clock::now();
    const auto r = ev.evaluate(s.task, s.controllers);
    eps[t] = double(s.controllers.size()) / seconds_since(t0);
    if (combined_hash(r) != s.hash) ++s.other_records;
  }
  const double efficiency = eps[1] / (2.0 * eps[0]);
  // The same 2 threads with every QuickStep under the process-wide lock (sim::set_quickstep_lock):
  // what the per-thread generator gains; nothing for dWorldStep figures such as the box.
  evo::sim::set_quickstep_lock(true);
  const auto tl = Clock::now();
  if (combined_hash(w.two.evaluate(s.task, s.controllers)) != s.hash) ++s.other_records;
  const double eps_locked = double(s.controllers.size()) / seconds_since(tl);
  evo::sim::set_quickstep_lock(false);
  s.efficiency_locked.add(eps_locked / (2.0 * eps[0]));
  const double calib = calibration_round(calibration_iterations / 2, 11 + static_cast<uint64_t>(rep));
  s.eps1.add(eps[0]);
  s.eps2.add(eps[1]);
  s.efficiency.add(efficiency);
  s.calibration.add(calib);
  s.vs_calibration.add(efficiency / calib);
}

void print_subject(const Subject& s) {
  evo::bench::print_value(s.name("mean_genome_nodes"), s.mean_nodes, "nodes", 1);
  evo::bench::print_count(s.name("controllers"), static_cast<long long>(s.controllers.size()), "controllers");
  evo::bench::print_count(s.name("steps_simulated"), s.steps, "steps");
  evo::bench::print_count(s.name("failed_runs"), s.failed, "runs");
  evo::bench::print_spread(s.name("us_per_step"), s.us_per_step, "us", 2);
  evo::bench::print_spread(s.name("cpu_us_per_step"), s.cpu_us_per_step, "us", 2);
  evo::bench::print_spread(s.name("step_loop_us_per_step_timed"), s.loop_us_timed, "us", 2);
  evo::bench::print_spread(s.name("worldstep_us_per_step"), s.world_us, "us", 2);
  evo::bench::print_share(s.name("outside_worldstep_share"), s.outside);
  evo::bench::print_share(s.name("genome_share"), s.genome);
  evo::bench::print_spread(s.name("timed_over_untimed"), s.timed_over_untimed, "x", 3);
  evo::bench::print_spread(s.name("evals_per_sec_1thread"), s.eps1, "evals/s", 1);
  evo::bench::print_spread(s.name("evals_per_sec_2threads"), s.eps2, "evals/s", 1);
  evo::bench::print_spread(s.name("efficiency_2threads"), s.efficiency, "%", 1, 100.0);
  evo::bench::print_spread(s.name("efficiency_2threads_quickstep_lock"), s.efficiency_locked, "%", 1, 100.0);
  evo::bench::print_spread(s.name("calibration_efficiency_2threads"), s.calibration, "%", 1, 100.0);
  evo::bench::print_spread(s.name("efficiency_vs_calibration"), s.vs_calibration, "%", 1, 100.0);
  evo::bench::print_count(s.name("passes_with_other_records"), s.other_records, "passes");
  if (!s.steps_agree) {
    std::fprintf(stderr, "%s: bug: %s: timed and untimed passes simulated different step counts\n",
                 evo::bench::program_name(), s.name("steps").c_str());
    evo::bench::bug_reported() = true;
  }
  if (s.other_records != 0) {
    std::fprintf(stderr, "%s: bug: %s: a pass gave other records than the first\n", evo::bench::program_name(),
                 s.name("records").c_str());
    evo::bench::bug_reported() = true;
  }
}

/// Per-repetition ratios of `a`'s figure over `b`'s.
Spread ratio(const Spread& a, const Spread& b) {
  Spread r;
  for (size_t i = 0; i < a.values.size() && i < b.values.size(); ++i) r.add(a.values[i] / b.values[i]);
  return r;
}

/// The walk task with its hard constraints off and `steps` steps, on `creature`.
evo::sim::TaskDef bench_task(const evo::sim::CreatureDef* creature, int steps) {
  evo::sim::TaskDef task = evo::sim::walk_task();
  if (creature) task.creature = *creature;
  // The solver the Scheme tasks use (#:solver 'auto): dWorldStep for the five-box creature,
  // QuickStep for a large figure (docs/sim.md, "Solver choice").
  task.world.solver = evo::sim::WorldDef::Solver::Auto;
  task.episode.max_steps = steps;
  task.episode.max_height_on = false;
  task.episode.inactivity_on = false;
  task.episode.forward_on = false;
  task.episode.horizontal_on = false;
  return task;
}

Subject make_subject(const std::string& prefix, const evo::sim::TaskDef& task, int nodes, size_t count) {
  Subject s;
  s.prefix = prefix;
  s.nodes = nodes;
  s.task = task;
  const evo::OperatorSet ops = evo::thesis_operators(task.creature.inputs());
  size_t genome_nodes = 0;
  for (size_t i = 0; i < count; ++i) {
    s.controllers.push_back(make_controller(task.creature, ops, nodes, i));
    for (const auto& g : s.controllers.back().genomes) genome_nodes += g.size();
  }
  s.mean_nodes = double(genome_nodes) / double(count * task.creature.dofs.size());
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  evo::bench::program_name() = "bench-sim";
  long long count = 20, steps = 2500, reps = -1, creature_count = 4, creature_steps = 200;
  std::vector<int> sizes;
  std::string creature_file, limits_file;
  bool counts = false, calibrate_only = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--calibrate") calibrate_only = true;
    else if (a == "--counts") counts = true;
    else if (a == "--controllers") count = evo::bench::int_option(argc, argv, i, 2, 100000, kUsage);
    else if (a == "--steps") steps = evo::bench::int_option(argc, argv, i, 1, 10'000'000, kUsage);
    else if (a == "--reps") reps = evo::bench::int_option(argc, argv, i, 1, 1000, kUsage);
    else if (a == "--nodes") sizes.push_back(int(evo::bench::int_option(argc, argv, i, 1, 100000, kUsage)));
    else if (a == "--calibration")
      calibration_iterations = uint64_t(evo::bench::int_option(argc, argv, i, 1, 100000, kUsage)) * 1'000'000;
    else if (a == "--creature") creature_file = evo::bench::string_option(argc, argv, i, kUsage);
    else if (a == "--limits") limits_file = evo::bench::string_option(argc, argv, i, kUsage);
    else if (a == "--creature-controllers") creature_count = evo::bench::int_option(argc, argv, i, 2, 100000, kUsage);
    else if (a == "--creature-steps") creature_steps = evo::bench::int_option(argc, argv, i, 1, 10'000'000, kUsage);
    else evo::bench::usage_error(std::string("unknown option '").append(a).append("'"), kUsage);
  }
  if (!limits_file.empty() && creature_file.empty()) evo::bench::usage_error("--limits needs --creature", kUsage);
  if (calibrate_only) {
    std::printf("hardware_threads: %u threads\n", std::thread::hardware_concurrency());
    print_calibration("calibration_efficiency_2threads", calibration(calibration_iterations, 3));
    return 0;
  }
  const bool with_creature = !creature_file.empty();
  if (sizes.empty()) sizes = with_creature ? std::vector<int>{50} : std::vector<int>{50, 200};
  if (reps < 0) reps = with_creature ? 3 : 5;

  std::vector<Subject> subjects;
  try {
    const evo::sim::TaskDef box = bench_task(nullptr, int(steps));
    evo::sim::CreatureDef figure;
    if (with_creature) {
      if (limits_file.empty()) {
        const std::filesystem::path sibling = std::filesystem::path(creature_file).replace_extension(".limits");
        if (std::filesystem::exists(sibling)) limits_file = sibling.string();
        else
          std::fprintf(stderr, "bench-sim: %s has no limits sidecar (%s) and no --limits was given: every rotation "
                       "channel gets the default -30..30 degrees\n", creature_file.c_str(), sibling.c_str());
      }
      figure = evo::sim::bvh_to_creature_file(creature_file, limits_file);
    }
    for (int n : sizes) {
      subjects.push_back(make_subject("", box, n, size_t(count)));
      if (with_creature)
        subjects.push_back(make_subject("creature_", bench_task(&figure, int(creature_steps)), n, size_t(creature_count)));
    }
    if (with_creature) {
      std::printf("creature_name: %s name\n", figure.name.c_str());
      evo::bench::print_count("creature_bodies", static_cast<long long>(figure.bodies.size()), "bodies");
      evo::bench::print_count("creature_dofs", static_cast<long long>(figure.dofs.size()), "dofs");
      evo::bench::print_count("box_bodies", static_cast<long long>(box.creature.bodies.size()), "bodies");
      evo::bench::print_count("box_dofs", static_cast<long long>(box.creature.dofs.size()), "dofs");
    }

    if (counts) {  // the callgrind workload: one untimed pass, one worker
      evo::sim::ThreadBackend one(1);
      for (Subject& s : subjects) {
        if (with_creature && s.prefix.empty()) continue;  // the box is counted without --creature
        check_records(s, one.evaluate(s.task, s.controllers));
        evo::bench::print_count(s.name("steps_simulated"), s.steps, "steps");
        evo::bench::print_count(s.name("episodes"), static_cast<long long>(s.controllers.size()), "episodes");
      }
      return 0;
    }

    std::printf("hardware_threads: %u threads\n", std::thread::hardware_concurrency());
    print_calibration("calibration_efficiency_2threads_before", calibration(calibration_iterations, 3));
    {
      const int n = 1'000'000;
      auto t0 = Clock::now();
      Clock::rep acc = 0;
      for (int i = 0; i < n; ++i) acc += Clock::now().time_since_epoch().count() & 1;
      const double ns = 1e9 * seconds_since(t0) / n;
      std::printf("clock_read_ns: %.1f ns%s\n", ns, acc < 0 ? " " : "");
    }
    Workers workers;
    for (int r = 0; r < reps; ++r)
      for (Subject& s : subjects) measure(s, workers, r);
    for (const Subject& s : subjects) print_subject(s);
    if (with_creature) {
      for (size_t i = 0; i + 1 < subjects.size(); i += 2) {
        const Subject& b = subjects[i];
        const Subject& c = subjects[i + 1];
        const std::string n = std::string(1, '_').append(std::to_string(b.nodes));
        evo::bench::print_spread("creature_over_box_us_per_step" + n, ratio(c.us_per_step, b.us_per_step), "x", 1);
        evo::bench::print_spread("creature_over_box_cpu_us_per_step" + n, ratio(c.cpu_us_per_step, b.cpu_us_per_step), "x", 1);
        evo::bench::print_spread("creature_over_box_worldstep_us_per_step" + n, ratio(c.world_us, b.world_us), "x", 1);
        evo::bench::print_spread("creature_over_box_step_loop_us_per_step_timed" + n, ratio(c.loop_us_timed, b.loop_us_timed), "x", 1);
      }
    }
    print_calibration("calibration_efficiency_2threads_after", calibration(calibration_iterations, 3));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench-sim: %s\n", e.what());
    return 2;
  }
  return evo::bench::exit_status();
}
