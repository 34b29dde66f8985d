// evo-demo: the genome language end to end, until the evolve loop exists.
//
// Generates a population of random genomes by ramped half-and-half, prints a
// few, simplifies them, evaluates them compiled and by the reference walk on
// random inputs, breeds one generation, and writes a controller file (.gp)
// atomically into the output directory.
//
//   evo-demo [--seed N] [--count N] [--out DIR]
#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "interp/interp.hpp"

namespace {

struct Args {
  uint64_t seed = 1;
  size_t count = 100;
  std::string out = "out/demo";
};

Args parse_args(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    std::string k = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw evo::UsageError("missing value after " + k);
      return argv[++i];
    };
    if (k == "--seed") {
      a.seed = std::stoull(value());
    } else if (k == "--count") {
      a.count = std::stoull(value());
    } else if (k == "--out") {
      a.out = value();
    } else if (k == "--help" || k == "-h") {
      std::puts("usage: evo-demo [--seed N] [--count N] [--out DIR]");
      std::exit(0);
    } else {
      throw evo::UsageError("unknown argument " + k + " (try --help)");
    }
  }
  if (a.count < 2) throw evo::UsageError("--count must be at least 2");
  return a;
}

}  // namespace

int main(int argc, char** argv) try {
  const Args args = parse_args(argc, argv);
  const std::vector<std::string> dofs = {"left-shoulder-z", "left-shoulder-y", "left-elbow",
                                         "right-shoulder-z", "right-shoulder-y", "right-elbow"};
  const std::vector<std::string> inputs = {"time", "(pos x root)", "(pos y root)", "(pos z root)",
                                           "(angle z left-shoulder)", "(angle z right-shoulder)"};
  const evo::OperatorSet ops = evo::thesis_operators(inputs);
  evo::Limits limits;  // size 200, 10% buffer

  // 1. Generate.
  std::vector<evo::Genome> genomes;
  for (size_t i = 0; i < args.count; ++i) {
    evo::Rng rng = evo::Rng::stream(args.seed, 0, i, evo::Purpose::Init);
    genomes.push_back(evo::ramped(rng, ops, evo::LimitType::Depth, 2, 6, i));
  }
  size_t total = 0, total_simplified = 0;
  for (const auto& g : genomes) total += g.size();
  std::printf("generated %zu genomes by ramped half-and-half (depth 2..6), mean size %.1f\n", genomes.size(),
              double(total) / double(genomes.size()));

  // 2. Print, simplify, evaluate.
  evo::Rng input_rng = evo::Rng::stream(args.seed, 0, 0, evo::Purpose::Experiment);
  std::vector<double> in(inputs.size());
  for (auto& v : in) v = input_rng.uniform(-2.0, 2.0);
  size_t mismatches = 0;
  for (size_t i = 0; i < genomes.size(); ++i) {
    const evo::Genome& g = genomes[i];
    const evo::SimplifyResult s = evo::simplify(g);
    total_simplified += s.genome.size();
    const evo::Program p(g), ps(s.genome);
    const double a = p.eval(in.data()), b = evo::eval_reference(g, in.data()), c = ps.eval(in.data());
    if (std::memcmp(&a, &b, sizeof a) != 0 || a != c) ++mismatches;
    if (i < 4) {
      std::printf("\ngenome %zu (%zu nodes, depth %d):\n  %s\n", i, g.size(), g.depth(),
                  evo::print_genome(g, ops).c_str());
      std::printf("simplified (%zu nodes, %.0f%% introns):\n  %s\n", s.genome.size(), 100.0 * s.intron_share,
                  evo::print_genome(s.genome, ops).c_str());
      std::printf("value at inputs: %.17g\n", a);
    }
  }
  std::printf("\nsimplifier: %zu -> %zu nodes (%.1f%% dead code)\n", total, total_simplified,
              100.0 * double(total - total_simplified) / double(total));
  std::printf("compiled vs reference vs simplified: %zu mismatches over %zu genomes\n", mismatches, genomes.size());

  // 3. Breed one generation of controllers on a toy fitness: output near 1 at the inputs.
  std::vector<evo::Controller> pop;
  for (size_t i = 0; i < args.count; ++i) {
    evo::Rng rng = evo::Rng::stream(args.seed, 0, i, evo::Purpose::Init);
    pop.push_back(evo::random_controller(rng, dofs, ops, limits, i));
  }
  auto fitness_of = [&](const std::vector<evo::Controller>& p) {
    std::vector<double> f;
    for (const auto& c : p) {
      double err = 0;
      for (const auto& g : c.genomes) err += std::fabs(evo::Program(g).eval(in.data()) - 1.0);
      f.push_back(-err);
    }
    return f;
  };
  std::vector<double> fit = fitness_of(pop);
  evo::BreedOptions opt;
  opt.limits = limits;
  evo::BreedStats stats;
  for (uint64_t gen = 0; gen < 5; ++gen) {
    const size_t best = evo::best_index(fit);
    std::printf("generation %" PRIu64 ": best %.6f\n", gen, fit[best]);
    pop = evo::breed(args.seed, gen, pop, fit, ops, opt, &stats);
    fit = fitness_of(pop);
  }
  const size_t best = evo::best_index(fit);
  std::printf("after 5 generations: best %.6f (%zu crossovers, %zu mutations, %zu oversize)\n", fit[best],
              stats.crossovers, stats.mutations, stats.oversize_koza + stats.oversize_regenerated);

  // 4. Write the best controller as a .gp file.
  evo::ControllerFile file;
  file.creature = "sims";
  for (evo::Op op : ops.ops) file.operators.push_back(evo::primitive(op).name);
  file.controller = pop[best];
  file.meta = {{"fitness", evo::format_number(fit[best])}, {"generation", "5"},
               {"seed", std::to_string(args.seed)}};
  const std::string text = evo::write_controller_file(file, ops);
  std::filesystem::create_directories(args.out);
  const std::string path = args.out + "/best.gp";
  evo::write_file_atomic(path, text);
  std::printf("wrote %s (%zu bytes)\n", path.c_str(), text.size());
  return mismatches == 0 ? 0 : 1;
} catch (const std::exception& e) {
  std::fprintf(stderr, "evo-demo: %s\n", e.what());
  return 2;
}
