// bench-interp: nanoseconds per genome node for the compiled Program and the
// reference tree walk, on random genomes over the full function set.
//
// The workload mimics the simulator: genomes are evaluated in groups of six
// (one controller), every genome of the group once per "physics step", with
// the 12 input slots changing from step to step. Each figure is the best of
// several repetitions. The checksum keeps the work from being optimised away
// and also shows that both evaluators agree.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "interp/interp.hpp"

namespace {

constexpr int kSlots = 12;       ///< input slots per genome
constexpr int kGenomes = 1200;   ///< genomes per size (200 controllers of six)
constexpr int kGroup = 6;        ///< genomes evaluated per step (one controller)
constexpr int kSteps = 200;      ///< steps per controller
constexpr int kRepeats = 7;      ///< repetitions; the fastest is reported

/// Wall-clock seconds of one call of `f`.
template <class F>
double seconds(F&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  const auto t1 = std::chrono::steady_clock::now();
  return std::chrono::duration<double>(t1 - t0).count();
}

/// Input vectors for every step: smooth signals plus a few large values.
std::vector<double> make_inputs(evo::Rng& rng) {
  std::vector<double> in(static_cast<size_t>(kSteps) * kSlots);
  for (int s = 0; s < kSlots; ++s) {
    const double freq = rng.uniform(0.01, 0.2), amp = rng.uniform(0.1, 10.0), phase = rng.uniform(0.0, 6.3);
    for (int t = 0; t < kSteps; ++t) in[static_cast<size_t>(t) * kSlots + s] = amp * std::sin(freq * t + phase);
  }
  for (int k = 0; k < kSteps / 10; ++k) in[rng.below(in.size())] = rng.uniform(-1e6, 1e6);
  return in;
}

/// Runs one size: prints the three figures for `nodes`-node genomes.
void bench_size(int nodes) {
  evo::Rng rng = evo::Rng::stream(2024, 0, static_cast<uint64_t>(nodes), evo::Purpose::Experiment);
  std::vector<std::string> names;
  for (int i = 0; i < kSlots; ++i) names.push_back("in" + std::to_string(i));
  std::vector<std::string> all;
  for (const evo::Primitive& p : evo::primitives()) all.push_back(p.name);
  const evo::OperatorSet ops = evo::make_operator_set(all, names);

  std::vector<evo::Genome> genomes;
  std::vector<evo::Program> programs;
  size_t total_nodes = 0;
  for (int i = 0; i < kGenomes; ++i) {
    genomes.push_back(evo::full(rng, ops, evo::LimitType::Size, nodes));
    programs.emplace_back(genomes.back());
    total_nodes += genomes.back().size();
  }
  const std::vector<double> inputs = make_inputs(rng);
  const double evaluated_nodes = static_cast<double>(total_nodes) * kSteps;

  double sum_compiled = 0, sum_reference = 0;
  auto run_compiled = [&] {
    double sum = 0;
    for (int g0 = 0; g0 < kGenomes; g0 += kGroup)
      for (int t = 0; t < kSteps; ++t) {
        const double* in = &inputs[static_cast<size_t>(t) * kSlots];
        for (int g = g0; g < g0 + kGroup; ++g) sum += programs[static_cast<size_t>(g)].eval(in);
      }
    sum_compiled = sum;
  };
  auto run_reference = [&] {
    double sum = 0;
    for (int g0 = 0; g0 < kGenomes; g0 += kGroup)
      for (int t = 0; t < kSteps; ++t) {
        const double* in = &inputs[static_cast<size_t>(t) * kSlots];
        for (int g = g0; g < g0 + kGroup; ++g) sum += evo::eval_reference(genomes[static_cast<size_t>(g)], in);
      }
    sum_reference = sum;
  };
  double best_compiled = 1e30, best_reference = 1e30;
  for (int r = 0; r < kRepeats; ++r) {  // interleaved so both see the same machine state
    best_compiled = std::min(best_compiled, seconds(run_compiled));
    best_reference = std::min(best_reference, seconds(run_reference));
  }
  const double c = best_compiled * 1e9 / evaluated_nodes;
  const double ref = best_reference * 1e9 / evaluated_nodes;
  std::printf("compiled_ns_per_node_%d: %.2f ns\n", nodes, c);
  std::printf("reference_ns_per_node_%d: %.2f ns\n", nodes, ref);
  std::printf("speedup_%d: %.2f x\n", nodes, ref / c);
  std::printf("checksum_%d: %.17g %s\n", nodes, sum_compiled, sum_compiled == sum_reference ? "agree" : "DISAGREE");
}

}  // namespace

int main() {
  bench_size(50);
  bench_size(200);
  return 0;
}
