// test-cmaes-driver: runs evomotion's CMA-ES (opt/) on a standard function for a range of
// seeds and prints, per seed, "SEED EVALUATIONS BEST": the evaluations until the first value at
// or below the target (-1 if the budget or a stop came first) and the best value. With
// --parameters N it prints Table 1's parameters for dimension N instead. The other half of
// tests/opt/compare-cmaes.py, which runs Debian's python3-cmaes the same way.
//
//   test-cmaes-driver FUNCTION N FIRST-SEED LAST-SEED X0 SIGMA TARGET BUDGET
//   test-cmaes-driver --parameters N
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "interp/interp.hpp"
#include "opt/opt.hpp"

namespace {

double evaluate(const std::string& function, const std::vector<double>& x) {
  double f = 0;
  if (function == "sphere") {
    for (double v : x) f += v * v;
  } else {
    for (size_t i = 0; i + 1 < x.size(); ++i)
      f += 100 * (x[i + 1] - x[i] * x[i]) * (x[i + 1] - x[i] * x[i]) + (1 - x[i]) * (1 - x[i]);
  }
  return f;
}

int usage() {
  std::fprintf(stderr,
               "usage: test-cmaes-driver sphere|rosenbrock N FIRST-SEED LAST-SEED X0 SIGMA TARGET BUDGET\n"
               "       test-cmaes-driver --parameters N\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 3 && std::string(argv[1]) == "--parameters") {
    const size_t n = std::strtoul(argv[2], nullptr, 10);
    const evo::opt::CmaesParameters p = evo::opt::cmaes_parameters(n, evo::opt::default_population_size(n));
    std::printf("lambda %zu\nmu %zu\nmu_eff %.17g\nc_sigma %.17g\nd_sigma %.17g\nc_c %.17g\nc_1 %.17g\nc_mu %.17g\nchi_n %.17g\nweights",
                p.lambda, p.mu, p.mu_eff, p.c_sigma, p.d_sigma, p.c_c, p.c_1, p.c_mu, p.chi_n);
    for (double w : p.weights) std::printf(" %.17g", w);
    std::printf("\n");
    return 0;
  }
  if (argc != 9) return usage();
  const std::string function = argv[1];
  if (function != "sphere" && function != "rosenbrock") return usage();
  const size_t n = std::strtoul(argv[2], nullptr, 10);
  const uint64_t first = std::strtoull(argv[3], nullptr, 10), last = std::strtoull(argv[4], nullptr, 10);
  const double x0 = std::atof(argv[5]), sigma = std::atof(argv[6]), target = std::atof(argv[7]);
  const size_t budget = std::strtoul(argv[8], nullptr, 10);
  for (uint64_t seed = first; seed <= last; ++seed) {
    evo::opt::CmaesOptions o;
    o.mean.assign(n, x0);
    o.sigma = sigma;
    evo::opt::Cmaes es(o);
    size_t evaluations = 0;
    long reached = -1;
    double best = INFINITY;
    while (reached < 0 && evaluations < budget && es.stop() == evo::opt::CmaesStop::None) {
      std::vector<evo::Rng> rngs;
      for (size_t k = 0; k < es.population_size(); ++k)
        rngs.push_back(evo::Rng::stream(seed, es.iterations(), k, evo::Purpose::Tune));
      const auto xs = es.ask([&](size_t k) { return rngs[k].normal(); });
      std::vector<double> values;
      for (const auto& x : xs) {
        values.push_back(evaluate(function, x));
        ++evaluations;
        if (values.back() < best) best = values.back();
        if (reached < 0 && values.back() <= target) reached = static_cast<long>(evaluations);
      }
      es.tell(values);
    }
    std::printf("%llu %ld %.17g\n", static_cast<unsigned long long>(seed), reached, best);
  }
  return 0;
}
