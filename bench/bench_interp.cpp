// bench-interp: nanoseconds per genome node for the compiled Program and the reference tree
// walk, on random genomes over a fixed set of thirteen primitives (kFunctions), and microseconds per child for one
// generation of breeding.
//
// The evaluation workload mimics the simulator: genomes are evaluated in groups of six (one
// controller), every genome of the group once per "physics step", with the 12 input slots
// changing from step to step. Each repetition times the compiled pass and the reference pass
// back to back (the order alternating between repetitions), so the speedup of a repetition
// compares two passes that saw the same machine. The checksum keeps the work from being
// optimised away and shows that both evaluators agree.
//
// Breeding: one generation (evo::breed, the thesis's settings: tournament 10, crossover 0.9,
// mutation 0.1, size limit 200) of a population of six-DOF controllers with ~50-node genomes
// (full trees, as the evaluation workload) and random fitness; every repetition breeds the same
// generation from the same parents (the same work).
//
//   bench-interp [--nodes N] [--genomes N] [--steps N] [--reps N] [--pop N]
//
// --nodes runs one genome size instead of 50 and 200. Every figure is printed with its median,
// minimum, maximum and repetition count (bench/spread.hpp), in wall time and, as *_cpu_*, in
// the thread's CPU time (which leaves out the time the machine's other processes held the core). The work done is printed too
// (nodes_evaluated_N, breed_children), so that bench/counts can turn callgrind's instruction
// counts into instructions per node and per child.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "bench/arguments.hpp"
#include "bench/spread.hpp"
#include "interp/interp.hpp"

namespace {

using evo::bench::Spread;

constexpr int kSlots = 12;  ///< input slots per genome
constexpr int kGroup = 6;   ///< genomes evaluated per step (one controller)
constexpr const char* kUsage =
    "bench-interp [--nodes N] [--genomes N (multiple of 6)] [--steps N] [--reps N] [--pop N]";

/// The evaluation workload's function set: the thirteen primitives the published figures
/// (bench/README.md, bench/HISTORY.md) were measured over, named rather than taken from the
/// registry, so that a primitive added later does not change the workload under them.
const std::vector<std::string> kFunctions{"+", "-", "*", "/", "abs", "iflz", ">", "<", "sin", "cos", "min", "max", "neg"};

/// What to run.
struct Settings {
  std::vector<int> sizes{50, 200};  ///< genome sizes (nodes)
  int genomes = 1200;               ///< genomes per size (200 controllers of six)
  int steps = 200;                  ///< steps per controller
  int reps = 7;                     ///< repetitions of every timing
  int pop = 500;                    ///< breeding population
};

/// Wall-clock and thread-CPU seconds of one call of `f`.
template <class F>
evo::bench::Elapsed seconds(F&& f) {
  const double c0 = evo::bench::thread_cpu_seconds();
  const auto t0 = std::chrono::steady_clock::now();
  f();
  const auto t1 = std::chrono::steady_clock::now();
  return {std::chrono::duration<double>(t1 - t0).count(), evo::bench::thread_cpu_seconds() - c0};
}

/// Input vectors for every step: smooth signals plus a few large values.
std::vector<double> make_inputs(evo::Rng& rng, int steps) {
  std::vector<double> in(static_cast<size_t>(steps) * kSlots);
  for (int s = 0; s < kSlots; ++s) {
    const double freq = rng.uniform(0.01, 0.2), amp = rng.uniform(0.1, 10.0), phase = rng.uniform(0.0, 6.3);
    for (int t = 0; t < steps; ++t) in[static_cast<size_t>(t) * kSlots + s] = amp * std::sin(freq * t + phase);
  }
  for (int k = 0; k < steps / 10; ++k) in[rng.below(in.size())] = rng.uniform(-1e6, 1e6);
  return in;
}

/// The 12 input names in0..in11.
std::vector<std::string> input_names() {
  std::vector<std::string> names;
  for (int i = 0; i < kSlots; ++i) names.push_back("in" + std::to_string(i));
  return names;
}

/// Runs one size: prints the figures for `nodes`-node genomes.
void bench_size(const Settings& s, int nodes) {
  evo::Rng rng = evo::Rng::stream(2024, 0, static_cast<uint64_t>(nodes), evo::Purpose::Experiment);
  const evo::OperatorSet ops = evo::make_operator_set(kFunctions, input_names());

  std::vector<evo::Genome> genomes;
  std::vector<evo::Program> programs;
  size_t total_nodes = 0;
  for (int i = 0; i < s.genomes; ++i) {
    genomes.push_back(evo::full(rng, ops, evo::LimitType::Size, nodes));
    programs.emplace_back(genomes.back());
    total_nodes += genomes.back().size();
  }
  const std::vector<double> inputs = make_inputs(rng, s.steps);
  const double evaluated_nodes = static_cast<double>(total_nodes) * s.steps;

  double sum_compiled = 0, sum_reference = 0;
  auto run_compiled = [&] {
    double sum = 0;
    for (int g0 = 0; g0 < s.genomes; g0 += kGroup)
      for (int t = 0; t < s.steps; ++t) {
        const double* in = &inputs[static_cast<size_t>(t) * kSlots];
        for (int g = g0; g < g0 + kGroup; ++g) sum += programs[static_cast<size_t>(g)].eval(in);
      }
    sum_compiled = sum;
  };
  auto run_reference = [&] {
    double sum = 0;
    for (int g0 = 0; g0 < s.genomes; g0 += kGroup)
      for (int t = 0; t < s.steps; ++t) {
        const double* in = &inputs[static_cast<size_t>(t) * kSlots];
        for (int g = g0; g < g0 + kGroup; ++g) sum += evo::eval_reference(genomes[static_cast<size_t>(g)], in);
      }
    sum_reference = sum;
  };
  Spread compiled, reference, speedup, compiled_cpu, reference_cpu, speedup_cpu;
  for (int r = 0; r < s.reps; ++r) {  // interleaved, the order alternating
    evo::bench::Elapsed c, ref;
    if (r % 2 == 0) {
      c = seconds(run_compiled);
      ref = seconds(run_reference);
    } else {
      ref = seconds(run_reference);
      c = seconds(run_compiled);
    }
    compiled.add(c.wall * 1e9 / evaluated_nodes);
    reference.add(ref.wall * 1e9 / evaluated_nodes);
    speedup.add(ref.wall / c.wall);
    compiled_cpu.add(c.cpu * 1e9 / evaluated_nodes);
    reference_cpu.add(ref.cpu * 1e9 / evaluated_nodes);
    speedup_cpu.add(ref.cpu / c.cpu);
  }
  const std::string n = std::to_string(nodes);
  evo::bench::print_value("mean_genome_nodes_" + n, double(total_nodes) / s.genomes, "nodes", 1);
  evo::bench::print_count("nodes_evaluated_" + n, static_cast<long long>(evaluated_nodes), "nodes");
  evo::bench::print_spread("compiled_ns_per_node_" + n, compiled, "ns", 2);
  evo::bench::print_spread("reference_ns_per_node_" + n, reference, "ns", 2);
  evo::bench::print_spread("speedup_" + n, speedup, "x", 2);
  evo::bench::print_spread("compiled_cpu_ns_per_node_" + n, compiled_cpu, "ns", 2);
  evo::bench::print_spread("reference_cpu_ns_per_node_" + n, reference_cpu, "ns", 2);
  evo::bench::print_spread("speedup_cpu_" + n, speedup_cpu, "x", 2);
  std::printf("checksum_%d: %.17g %s\n", nodes, sum_compiled, sum_compiled == sum_reference ? "agree" : "DISAGREE");
}

/// One generation of breeding, `reps` times on the same parents.
void bench_breed(const Settings& s) {
  const std::vector<std::string> dofs{"d0", "d1", "d2", "d3", "d4", "d5"};
  const evo::OperatorSet ops = evo::thesis_operators(input_names());
  const evo::BreedOptions opt;  // the thesis's settings (5.3.2)
  std::vector<evo::Controller> pop;
  std::vector<double> fitness;
  evo::Rng rng = evo::Rng::stream(2024, 1, 0, evo::Purpose::Experiment);
  size_t parent_nodes = 0;
  for (int i = 0; i < s.pop; ++i) {
    evo::Controller c;
    c.dofs = dofs;
    for (size_t d = 0; d < dofs.size(); ++d) c.genomes.push_back(evo::full(rng, ops, evo::LimitType::Size, 50));
    for (const evo::Genome& g : c.genomes) parent_nodes += g.size();
    pop.push_back(std::move(c));
    fitness.push_back(rng.uniform(-10.0, 10.0));
  }
  Spread per_child, per_child_cpu;
  size_t child_nodes = 0;
  for (int r = 0; r < s.reps; ++r) {
    std::vector<evo::Controller> children;
    const evo::bench::Elapsed t = seconds([&] { children = evo::breed(7, 1, pop, fitness, ops, opt); });
    per_child.add(1e6 * t.wall / double(children.size()));
    per_child_cpu.add(1e6 * t.cpu / double(children.size()));
    child_nodes = 0;
    for (const evo::Controller& c : children)
      for (const evo::Genome& g : c.genomes) child_nodes += g.size();
  }
  evo::bench::print_count("breed_children", s.pop, "children");
  evo::bench::print_value("breed_mean_parent_nodes", double(parent_nodes) / (s.pop * dofs.size()), "nodes", 1);
  evo::bench::print_value("breed_mean_child_nodes", double(child_nodes) / (s.pop * dofs.size()), "nodes", 1);
  evo::bench::print_spread("breed_us_per_child", per_child, "us", 3);
  evo::bench::print_spread("breed_cpu_us_per_child", per_child_cpu, "us", 3);
}

}  // namespace

int main(int argc, char** argv) {
  evo::bench::program_name() = "bench-interp";
  Settings s;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--nodes") == 0) s.sizes = {int(evo::bench::int_option(argc, argv, i, 1, 100000, kUsage))};
    else if (std::strcmp(argv[i], "--genomes") == 0) s.genomes = int(evo::bench::int_option(argc, argv, i, 6, 1000000, kUsage));
    else if (std::strcmp(argv[i], "--steps") == 0) s.steps = int(evo::bench::int_option(argc, argv, i, 1, 1000000, kUsage));
    else if (std::strcmp(argv[i], "--reps") == 0) s.reps = int(evo::bench::int_option(argc, argv, i, 1, 1000, kUsage));
    else if (std::strcmp(argv[i], "--pop") == 0) s.pop = int(evo::bench::int_option(argc, argv, i, 2, 1000000, kUsage));
    else evo::bench::usage_error(std::string("unknown option '").append(argv[i]).append("'"), kUsage);
  }
  if (s.genomes % kGroup != 0)
    evo::bench::usage_error("--genomes expects a multiple of " + std::to_string(kGroup) + ", got " +
                                std::to_string(s.genomes),
                            kUsage);
  for (int nodes : s.sizes) bench_size(s, nodes);
  bench_breed(s);
  return evo::bench::exit_status();
}
