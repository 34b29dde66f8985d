// bench-sim: the simulator's cost per step and its parallel efficiency.
//
// For random controllers with ~50-node and ~200-node genomes (full method under a size
// limit, thesis operator set over the Sims creature's inputs) on full-length walk-task runs
// (the hard constraints are switched off so that every run lasts max_steps unless the
// health guard ends it), prints:
//   us_per_step_N              wall time per simulated step, one thread, untimed runs
//   outside_worldstep_share_N  1 - (dWorldStep time per step, from timed runs) / us_per_step_N
//   outside_worldstep_share_timed_runs_N  the same within the timed runs, whose own clock
//                              reads (four per step) count as outside time
//   clock_read_ns              the cost of one steady_clock::now(), for judging the above
//   genome_share_N             of the step loop, the share spent evaluating the genomes
//   evals_per_sec_1thread_N    episodes per second with an Evaluator of 1 thread
//   evals_per_sec_2threads_N   the same with 2 threads
//   efficiency_2threads_N      evals_per_sec_2 / (2 * evals_per_sec_1)
// and, in the same run, a busy-loop calibration of the two cores:
//   calibration_efficiency_2threads  the same ratio for a pure integer loop
// Every figure is one `name: value unit` line.
//
//   bench-sim [--controllers N] [--steps N] [--rounds N]   (best of N passes, default 3)
//   bench-sim --calibrate                                 (only the calibration)
//   bench-sim --calibrate     only the calibration line (bench/thesis-run prints it beside its run)
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "interp/interp.hpp"
#include "sim/sim.hpp"

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// A controller whose every DOF genome is a full tree of about `nodes` nodes.
evo::Controller make_controller(const evo::sim::CreatureDef& creature, const evo::OperatorSet& ops,
                                int nodes, uint64_t index) {
  evo::Controller c;
  c.dofs = creature.dof_names();
  for (size_t d = 0; d < c.dofs.size(); ++d) {
    evo::Rng rng = evo::Rng::stream(2024, static_cast<uint64_t>(nodes), index * 16 + d, evo::Purpose::Experiment);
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

/// Efficiency of two threads doing `iterations` each against one thread doing it once, each
/// side the best of `rounds` alternating passes (as the episode throughput below).
double calibration_efficiency(uint64_t iterations, int rounds = 3) {
  volatile uint64_t sink = 0;
  double one = 0, two = 0;
  for (int round = 0; round < rounds; ++round) {
    auto t0 = Clock::now();
    sink = sink + busy(iterations, 1 + round);
    const double t1 = seconds_since(t0);
    uint64_t r[2] = {0, 0};
    t0 = Clock::now();
    std::thread a([&] { r[0] = busy(iterations, 2 + round); });
    std::thread b([&] { r[1] = busy(iterations, 3 + round); });
    a.join();
    b.join();
    const double t2 = seconds_since(t0);
    sink = sink + r[0] + r[1];
    one = round == 0 ? t1 : std::min(one, t1);
    two = round == 0 ? t2 : std::min(two, t2);
  }
  return one / two;  // 2 * work in `two` seconds vs 1 * work in `one`: (2/two) / (2 * 1/one)
}

void run_size(const evo::sim::TaskDef& task, const evo::OperatorSet& ops, int nodes, size_t count, int rounds) {
  std::vector<evo::Controller> controllers;
  size_t genome_nodes = 0;
  for (size_t i = 0; i < count; ++i) {
    controllers.push_back(make_controller(task.creature, ops, nodes, i));
    for (const auto& g : controllers.back().genomes) genome_nodes += g.size();
  }
  const double mean_nodes = double(genome_nodes) / double(count * task.creature.dofs.size());

  // Per-step split, one thread: the best of `rounds` passes (the machine is a shared VM, so a
  // pass can be slowed by others; the fastest pass is the closest to the code's own cost).
  evo::sim::StepTiming timing;
  long failed = 0;
  for (int round = 0; round < rounds; ++round) {
    evo::sim::StepTiming pass;
    failed = 0;
    for (const auto& c : controllers) failed += evo::sim::run_episode_timed(task, c, &pass).failed ? 1 : 0;
    if (round == 0 || pass.total_seconds < timing.total_seconds) timing = pass;
  }
  // The step's true cost comes from untimed runs (the timed ones read the clock four times a
  // step); dWorldStep's share is its timed cost over that. Best of `rounds` passes again.
  double untimed = 0;
  long untimed_steps = 0;
  for (int round = 0; round < rounds; ++round) {
    long steps = 0;
    auto t0 = Clock::now();
    for (const auto& c : controllers) steps += evo::sim::run_episode(task, c).steps;
    const double t = seconds_since(t0);
    if (round == 0 || t < untimed) untimed = t;
    untimed_steps = steps;
  }
  const double us_per_step = 1e6 * untimed / double(untimed_steps);
  const double world_us = 1e6 * timing.world_step_seconds / double(timing.steps);
  const double outside = 1.0 - world_us / us_per_step;
  const double timed_outside = 1.0 - timing.world_step_seconds / timing.total_seconds;

  // Throughput with 1 and 2 worker threads: passes alternate 1, 2, 1, 2, ... and the best of
  // each is kept, so that a slow moment of the machine does not land on one side only.
  double eps[2] = {0, 0};
  uint64_t hash[2] = {0, 0};
  for (int round = 0; round < rounds; ++round) {
    for (unsigned t = 1; t <= 2; ++t) {
      evo::sim::ThreadBackend ev(t);
      auto t0 = Clock::now();
      const auto records = ev.evaluate(task, controllers);
      eps[t - 1] = std::max(eps[t - 1], double(count) / seconds_since(t0));
      uint64_t h = 0;
      for (const auto& r : records) h = h * 1099511628211ull ^ r.trajectory_hash;
      if (round == 0) hash[t - 1] = h;
      else if (h != hash[t - 1]) hash[t - 1] = ~hash[t - 1];  // a pass disagreeing with the first
    }
  }

  std::printf("mean_genome_nodes_%d: %.1f nodes\n", nodes, mean_nodes);
  std::printf("steps_simulated_%d: %ld steps\n", nodes, timing.steps);
  std::printf("failed_runs_%d: %ld runs\n", nodes, failed);
  std::printf("us_per_step_%d: %.2f us\n", nodes, us_per_step);
  std::printf("worldstep_us_per_step_%d: %.2f us\n", nodes, world_us);
  std::printf("outside_worldstep_share_%d: %.1f %%\n", nodes, 100.0 * outside);
  std::printf("outside_worldstep_share_timed_runs_%d: %.1f %%\n", nodes, 100.0 * timed_outside);
  std::printf("genome_share_%d: %.1f %%\n", nodes, 100.0 * timing.genome_seconds / timing.total_seconds);
  std::printf("evals_per_sec_1thread_%d: %.1f evals/s\n", nodes, eps[0]);
  std::printf("evals_per_sec_2threads_%d: %.1f evals/s\n", nodes, eps[1]);
  std::printf("efficiency_2threads_%d: %.1f %%\n", nodes, 100.0 * eps[1] / (2.0 * eps[0]));
  std::printf("records_identical_1_vs_2_threads_%d: %s\n", nodes, hash[0] == hash[1] ? "yes" : "NO");
}

}  // namespace

int main(int argc, char** argv) {
  size_t count = 40;
  int steps = 2500;
  int rounds = 3;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--calibrate") == 0) {  // only the calibration (bench/thesis-run)
      std::printf("hardware_threads: %u threads\n", std::thread::hardware_concurrency());
      std::printf("calibration_efficiency_2threads: %.1f %%\n", 100.0 * calibration_efficiency(200'000'000));
      return 0;
    }
    if (i + 1 >= argc) break;
    if (std::strcmp(argv[i], "--controllers") == 0) count = std::stoul(argv[++i]);
    else if (std::strcmp(argv[i], "--steps") == 0) steps = std::stoi(argv[++i]);
    else if (std::strcmp(argv[i], "--rounds") == 0) rounds = std::max(1, std::stoi(argv[++i]));
  }
  evo::sim::TaskDef task = evo::sim::walk_task();
  task.episode.max_steps = steps;
  task.episode.max_height_on = false;
  task.episode.inactivity_on = false;
  task.episode.forward_on = false;
  task.episode.horizontal_on = false;
  const evo::OperatorSet ops = evo::thesis_operators(task.creature.inputs());

  std::printf("hardware_threads: %u threads\n", std::thread::hardware_concurrency());
  std::printf("calibration_efficiency_2threads: %.1f %%\n", 100.0 * calibration_efficiency(200'000'000));
  {
    const int n = 10'000'000;
    auto t0 = Clock::now();
    Clock::rep acc = 0;
    for (int i = 0; i < n; ++i) acc += Clock::now().time_since_epoch().count() & 1;
    const double ns = 1e9 * seconds_since(t0) / n;
    std::printf("clock_read_ns: %.1f ns%s\n", ns, acc < 0 ? " " : "");
  }
  run_size(task, ops, 50, count, rounds);
  run_size(task, ops, 200, count, rounds);
  std::printf("calibration_efficiency_2threads_after: %.1f %%\n", 100.0 * calibration_efficiency(200'000'000));
  return 0;
}
