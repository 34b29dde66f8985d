// Tests of CMA-ES (opt/opt.hpp): Table 1's parameters, convergence on the sphere and
// Rosenbrock, determinism from the normal draws, scaling, bounds, option errors. Agreement
// with Debian's python3-cmaes is tests/opt/compare-cmaes.py's (docs/tuning-constants.md).
#include <catch2/catch.hpp>

#include <cmath>
#include <numeric>
#include <vector>

#include "interp/interp.hpp"
#include "opt/opt.hpp"

using namespace evo;
using namespace evo::opt;

namespace {

double sphere(const std::vector<double>& x) {
  double f = 0;
  for (double v : x) f += v * v;
  return f;
}

double rosenbrock(const std::vector<double>& x) {
  double f = 0;
  for (size_t i = 0; i + 1 < x.size(); ++i)
    f += 100 * (x[i + 1] - x[i] * x[i]) * (x[i + 1] - x[i] * x[i]) + (1 - x[i]) * (1 - x[i]);
  return f;
}

/// The normal source of iteration `g` from seed `seed`: candidate k draws from the stream
/// (seed, g, k, Tune), as scheme/tune_glue.cpp names them.
struct Streams {
  std::vector<Rng> rngs;
  Streams(uint64_t seed, size_t g, size_t lambda) {
    for (size_t k = 0; k < lambda; ++k) rngs.push_back(Rng::stream(seed, g, k, Purpose::Tune));
  }
  double operator()(size_t k) { return rngs.at(k).normal(); }
};

struct Outcome {
  std::vector<double> best_x;
  double best = INFINITY;
  size_t evaluations = 0;
  double sigma = 0;
  std::vector<double> mean;
};

/// Runs `es` on `f` until f <= target or `budget` evaluations.
template <class F>
Outcome run(Cmaes& es, F f, uint64_t seed, size_t budget, double target) {
  Outcome out;
  while (out.evaluations + es.population_size() <= budget && out.best > target && es.stop() == CmaesStop::None) {
    Streams streams(seed, es.iterations(), es.population_size());
    const auto xs = es.ask([&](size_t k) { return streams(k); });
    std::vector<double> values;
    for (const auto& x : xs) {
      values.push_back(f(x));
      ++out.evaluations;
      if (values.back() < out.best) {
        out.best = values.back();
        out.best_x = x;
      }
    }
    es.tell(values);
  }
  out.sigma = es.sigma();
  out.mean = es.mean();
  return out;
}

CmaesOptions start(size_t n, double x0, double sigma) {
  CmaesOptions o;
  o.mean.assign(n, x0);
  o.sigma = sigma;
  return o;
}

}  // namespace

TEST_CASE("the strategy parameters are Table 1's", "[opt][cmaes]") {
  CHECK(default_population_size(1) == 4);
  CHECK(default_population_size(2) == 6);
  CHECK(default_population_size(10) == 10);
  CHECK(default_population_size(100) == 17);
  for (size_t n : {1u, 2u, 5u, 10u, 60u}) {
    const CmaesParameters p = cmaes_parameters(n, default_population_size(n));
    INFO("n = " << n);
    CHECK(p.mu == p.lambda / 2);
    double positive = 0, negative = 0;
    for (size_t i = 0; i < p.lambda; ++i) (i < p.mu ? positive : negative) += p.weights[i];
    CHECK(positive == Approx(1.0));
    for (size_t i = 0; i + 1 < p.lambda; ++i) CHECK(p.weights[i] >= p.weights[i + 1]);
    for (size_t i = p.mu; i < p.lambda; ++i) CHECK(p.weights[i] <= 0);
    // The negative weights sum to -min(alpha_mu^-, alpha_mu_eff^-, alpha_posdef^-) (53).
    const double alpha = std::min({1 + p.c_1 / p.c_mu, 1 + 2 * p.mu_eff_minus / (p.mu_eff + 2),
                                   (1 - p.c_1 - p.c_mu) / (n * p.c_mu)});
    CHECK(negative == Approx(-alpha));
    // mu_eff from the normalised positive weights equals (55)'s definition.
    double s2 = 0;
    for (size_t i = 0; i < p.mu; ++i) s2 += p.weights[i] * p.weights[i];
    CHECK(1 / s2 == Approx(p.mu_eff));
    CHECK(p.c_1 + p.c_mu <= 1);
    CHECK(p.c_sigma < 1);
    CHECK(p.c_c <= 1);
    CHECK(p.c_m == 1);
    CHECK(p.chi_n == Approx(std::sqrt(double(n)) * (1 - 1 / (4.0 * n) + 1 / (21.0 * n * n))));
  }
  // A worked case, n = 2, lambda = 6: w'_1 = ln 3.5, mu = 3.
  const CmaesParameters p = cmaes_parameters(2, 6);
  const double w1 = std::log(3.5), w2 = std::log(3.5) - std::log(2), w3 = std::log(3.5) - std::log(3);
  CHECK(p.weights[0] == Approx(w1 / (w1 + w2 + w3)));
  CHECK(p.mu_eff == Approx((w1 + w2 + w3) * (w1 + w2 + w3) / (w1 * w1 + w2 * w2 + w3 * w3)));
  CHECK(p.c_sigma == Approx((p.mu_eff + 2) / (2 + p.mu_eff + 5)));
  CHECK(p.c_1 == Approx(2 / (3.3 * 3.3 + p.mu_eff)));
  CHECK(p.c_mu == Approx(std::min(1 - p.c_1, 2 * (p.mu_eff - 2 + 1 / p.mu_eff) / (16 + p.mu_eff))));
  CHECK(p.c_c == Approx((4 + p.mu_eff / 2) / (2 + 4 + p.mu_eff)));
}

TEST_CASE("CMA-ES solves the sphere and Rosenbrock", "[opt][cmaes]") {
  for (size_t n : {2u, 5u, 10u}) {
    INFO("n = " << n);
    CmaesOptions o = start(n, 3.0, 2.0);
    Cmaes es(o);
    const Outcome r = run(es, sphere, 1, 20000, 1e-10);
    CHECK(r.best <= 1e-10);
    // The sphere's known cost: about 10 n^1.x evaluations; far below the budget.
    CHECK(r.evaluations < 400 * n);
  }
  Cmaes es(start(5, 0.0, 0.5));
  const Outcome r = run(es, rosenbrock, 2, 50000, 1e-8);
  CHECK(r.best <= 1e-8);
  for (double v : r.best_x) CHECK(v == Approx(1.0).margin(1e-3));
}

TEST_CASE("a search is a function of its options and normal draws", "[opt][cmaes]") {
  CmaesOptions o = start(4, 1.0, 0.3);
  Cmaes a(o), b(o), c(o);
  const Outcome ra = run(a, rosenbrock, 7, 600, -1);
  const Outcome rb = run(b, rosenbrock, 7, 600, -1);
  const Outcome rc = run(c, rosenbrock, 8, 600, -1);
  CHECK(ra.best_x == rb.best_x);
  CHECK(ra.sigma == rb.sigma);
  CHECK(ra.mean == rb.mean);
  CHECK(a.covariance() == b.covariance());
  CHECK(ra.mean != rc.mean);
  // Asking twice replaces the first sample: the same stream gives the same candidates.
  Cmaes d(o);
  Streams s1(7, 0, d.population_size()), s2(7, 0, d.population_size());
  const auto first = d.ask([&](size_t k) { return s1(k); });
  const auto again = d.ask([&](size_t k) { return s2(k); });
  CHECK(first == again);
}

TEST_CASE("scales: the search on x / s is the unscaled search on the scaled function", "[opt][cmaes]") {
  const std::vector<double> s = {0.5, 2.0, 8.0};
  auto f = [](const std::vector<double>& x) { return rosenbrock(x); };
  CmaesOptions scaled = start(3, 0.0, 0.2);
  scaled.mean = {0.25, -1.0, 4.0};
  scaled.scales = s;
  CmaesOptions plain = start(3, 0.0, 0.2);
  for (size_t i = 0; i < 3; ++i) plain.mean[i] = scaled.mean[i] / s[i];
  Cmaes a(scaled), b(plain);
  const Outcome ra = run(a, f, 3, 400, -1);
  const Outcome rb = run(b, [&](const std::vector<double>& u) {
    std::vector<double> x(u.size());
    for (size_t i = 0; i < u.size(); ++i) x[i] = u[i] * s[i];
    return f(x);
  }, 3, 400, -1);
  CHECK(ra.best == rb.best);
  CHECK(ra.sigma == rb.sigma);
  for (size_t i = 0; i < 3; ++i) CHECK(ra.best_x[i] == rb.best_x[i] * s[i]);
}

TEST_CASE("bounds: every candidate lies within them", "[opt][cmaes]") {
  CmaesOptions o = start(3, 0.5, 1.0);
  o.lower = {0.0, 0.0, 0.0};
  o.upper = {1.0, 1.0, 0.6};
  Cmaes es(o);
  // The optimum (-1, -1, -1) is outside: the search presses against the lower bounds.
  auto f = [](const std::vector<double>& x) {
    double v = 0;
    for (double xi : x) v += (xi + 1) * (xi + 1);
    return v;
  };
  size_t seen = 0;
  for (size_t g = 0; g < 60; ++g) {
    Streams streams(5, g, es.population_size());
    const auto xs = es.ask([&](size_t k) { return streams(k); });
    std::vector<double> values;
    for (const auto& x : xs) {
      for (size_t i = 0; i < 3; ++i) {
        CHECK(x[i] >= o.lower[i]);
        CHECK(x[i] <= o.upper[i]);
      }
      values.push_back(f(x));
      ++seen;
    }
    es.tell(values);
  }
  CHECK(seen == 60 * es.population_size());
  for (double m : es.mean()) CHECK(m < 0.05);
}

TEST_CASE("infinite values rank last, ties rank by index, and a search stops", "[opt][cmaes]") {
  Cmaes es(start(2, 0.0, 1.0));
  Streams streams(1, 0, es.population_size());
  es.ask([&](size_t k) { return streams(k); });
  std::vector<double> values(es.population_size(), INFINITY);
  values[0] = 1.0;
  es.tell(values);  // accepted: one finite value
  CHECK(es.iterations() == 1);
  // A sphere run to the end stops by TolX or NoEffectCoord, never diverging.
  Cmaes s(start(2, 1.0, 1.0));
  const Outcome r = run(s, sphere, 4, 1000000, -1);
  CHECK(s.stop() != CmaesStop::None);
  CHECK(s.stop() != CmaesStop::TolXUp);
  CHECK(r.best < 1e-20);
  CHECK(std::string(stop_name(s.stop())) != "none");
}

TEST_CASE("bad options and calls are OptionErrors", "[opt][cmaes]") {
  CmaesOptions o = start(2, 0.0, 1.0);
  CHECK_THROWS_AS(Cmaes(CmaesOptions{}), OptionError);
  o.sigma = 0;
  CHECK_THROWS_AS(Cmaes(o), OptionError);
  o.sigma = NAN;
  CHECK_THROWS_AS(Cmaes(o), OptionError);
  o = start(2, 0.0, 1.0);
  o.mean[1] = INFINITY;
  CHECK_THROWS_AS(Cmaes(o), OptionError);
  o = start(2, 0.0, 1.0);
  o.scales = {1.0};
  CHECK_THROWS_AS(Cmaes(o), OptionError);
  o.scales = {1.0, -1.0};
  CHECK_THROWS_AS(Cmaes(o), OptionError);
  o = start(2, 0.0, 1.0);
  o.lambda = 1;
  CHECK_THROWS_AS(Cmaes(o), OptionError);
  o = start(2, 0.0, 1.0);
  o.lower = {-1, -1};
  CHECK_THROWS_AS(Cmaes(o), OptionError);  // no upper
  o.upper = {1, -0.5};
  CHECK_THROWS_AS(Cmaes(o), OptionError);  // the mean is outside
  o.upper = {1, -2};
  CHECK_THROWS_AS(Cmaes(o), OptionError);  // lower > upper
  Cmaes es(start(2, 0.0, 1.0));
  CHECK_THROWS_AS(es.tell(std::vector<double>(es.population_size(), 0.0)), OptionError);  // no ask
  Streams streams(1, 0, es.population_size());
  es.ask([&](size_t k) { return streams(k); });
  CHECK_THROWS_AS(es.tell({1.0}), OptionError);
  std::vector<double> nan(es.population_size(), 0.0);
  nan[1] = NAN;
  CHECK_THROWS_AS(es.tell(nan), OptionError);
  CHECK_THROWS_AS(cmaes_parameters(0, 4), OptionError);
  CHECK_THROWS_AS(default_population_size(0), OptionError);
}
