// CMA-ES (Hansen, "The CMA Evolution Strategy: A Tutorial", arXiv:1604.00772): the strategy
// parameters of its Table 1 and the algorithm of its Appendix A, equation numbers as printed
// there, over Eigen. See opt/opt.hpp and docs/tuning-constants.md.
#include "opt/opt.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

namespace evo::opt {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

/// Throws OptionError with `what` unless `ok`.
void require(bool ok, const std::string& what) {
  if (!ok) throw OptionError(what);
}

/// True if every entry of `v` is finite.
bool all_finite(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

VectorXd to_vector(const std::vector<double>& v) {
  VectorXd out(static_cast<Eigen::Index>(v.size()));
  for (size_t i = 0; i < v.size(); ++i) out(static_cast<Eigen::Index>(i)) = v[i];
  return out;
}

}  // namespace

size_t default_population_size(size_t n) {
  require(n >= 1, "CMA-ES needs a dimension of at least 1");
  return 4 + static_cast<size_t>(std::floor(3.0 * std::log(static_cast<double>(n))));  // (48)
}

CmaesParameters cmaes_parameters(size_t n, size_t lambda) {
  require(n >= 1, "CMA-ES needs a dimension of at least 1");
  require(lambda >= 2, "CMA-ES needs a population size of at least 2, not " + std::to_string(lambda));
  CmaesParameters p;
  p.n = n;
  p.lambda = lambda;
  p.mu = lambda / 2;
  const double dn = static_cast<double>(n);
  // (49): w'_i = ln((lambda + 1) / 2) - ln i, i = 1..lambda.
  std::vector<double> wp(lambda);
  for (size_t i = 0; i < lambda; ++i) wp[i] = std::log((static_cast<double>(lambda) + 1.0) / 2.0) - std::log(static_cast<double>(i + 1));
  auto mass = [&](size_t from, size_t to) {  // (sum w')^2 / sum w'^2 over [from, to)
    double s = 0, s2 = 0;
    for (size_t i = from; i < to; ++i) {
      s += wp[i];
      s2 += wp[i] * wp[i];
    }
    return s2 > 0 ? s * s / s2 : 0.0;
  };
  p.mu_eff = mass(0, p.mu);
  p.mu_eff_minus = mass(p.mu, lambda);
  // (54)-(58), alpha_cov = 2.
  const double alpha_cov = 2.0;
  p.c_m = 1.0;
  p.c_sigma = (p.mu_eff + 2.0) / (dn + p.mu_eff + 5.0);
  p.d_sigma = 1.0 + 2.0 * std::max(0.0, std::sqrt((p.mu_eff - 1.0) / (dn + 1.0)) - 1.0) + p.c_sigma;
  p.c_c = (4.0 + p.mu_eff / dn) / (dn + 4.0 + 2.0 * p.mu_eff / dn);
  p.c_1 = alpha_cov / ((dn + 1.3) * (dn + 1.3) + p.mu_eff);
  p.c_mu = std::min(1.0 - p.c_1, alpha_cov * (p.mu_eff - 2.0 + 1.0 / p.mu_eff) /
                                     ((dn + 2.0) * (dn + 2.0) + alpha_cov * p.mu_eff / 2.0));
  // (50)-(53): the positive weights sum to 1, the negative ones to -min(alpha_mu^-,
  // alpha_mu_eff^-, alpha_posdef^-). With c_mu = 0 (mu_eff = 1) the first and third are
  // unbounded.
  const double inf = std::numeric_limits<double>::infinity();
  const double alpha_mu = p.c_mu > 0 ? 1.0 + p.c_1 / p.c_mu : inf;                          // (50)
  const double alpha_mu_eff = 1.0 + 2.0 * p.mu_eff_minus / (p.mu_eff + 2.0);                 // (51)
  const double alpha_posdef = p.c_mu > 0 ? (1.0 - p.c_1 - p.c_mu) / (dn * p.c_mu) : inf;     // (52)
  const double alpha_min = std::min({alpha_mu, alpha_mu_eff, alpha_posdef});
  double positive = 0, negative = 0;
  for (double w : wp) (w >= 0 ? positive : negative) += std::fabs(w);
  p.weights.resize(lambda);
  for (size_t i = 0; i < lambda; ++i) p.weights[i] = wp[i] >= 0 ? wp[i] / positive : alpha_min * wp[i] / negative;  // (53)
  p.chi_n = std::sqrt(dn) * (1.0 - 1.0 / (4.0 * dn) + 1.0 / (21.0 * dn * dn));
  return p;
}

struct Cmaes::State {
  CmaesOptions options;
  CmaesParameters p;
  size_t n = 0;
  VectorXd scale;         // s_i
  VectorXd mean;          // m, scaled coordinates
  double sigma = 1;       // sigma
  double sigma0 = 1;      // sigma(0)
  double spread0 = 1;     // sigma(0) * max(D(0)) = sigma(0)
  MatrixXd C;             // covariance, scaled coordinates
  MatrixXd B;             // eigenvectors of C (columns)
  VectorXd D;             // sqrt of the eigenvalues of C
  bool decomposed = false;  // B and D are C's
  VectorXd p_sigma, p_c;  // evolution paths
  bool bounded = false;
  VectorXd lower, upper;  // scaled
  MatrixXd X;             // the last ask's candidates (columns), scaled coordinates
  bool asked = false;
  size_t g = 0;           // iterations told

  /// B and D from C (symmetrised; a negative eigenvalue, from rounding, is clipped to 1e-300).
  void decompose() {
    if (decomposed) return;
    C = (C + C.transpose()) * 0.5;
    Eigen::SelfAdjointEigenSolver<MatrixXd> eig(C);
    B = eig.eigenvectors();
    VectorXd d2 = eig.eigenvalues();
    for (Eigen::Index i = 0; i < d2.size(); ++i) d2(i) = std::sqrt(std::max(d2(i), 1e-300));
    D = d2;
    decomposed = true;
  }

  bool feasible(const VectorXd& x) const {
    if (!bounded) return true;
    for (Eigen::Index i = 0; i < x.size(); ++i)
      if (x(i) < lower(i) || x(i) > upper(i)) return false;
    return true;
  }
};

Cmaes::Cmaes(const CmaesOptions& o) : s_(std::make_unique<State>()) {
  const size_t n = o.mean.size();
  require(n >= 1, "CMA-ES needs a mean of at least one number");
  require(all_finite(o.mean), "the mean must be finite");
  require(std::isfinite(o.sigma) && o.sigma > 0, "sigma must be a positive finite number");
  require(o.scales.empty() || o.scales.size() == n, "scales must be empty or one per coordinate");
  for (double s : o.scales) require(std::isfinite(s) && s > 0, "every scale must be a positive finite number");
  require(o.lower.size() == o.upper.size(), "lower and upper bounds must both be given, or neither");
  require(o.lower.empty() || o.lower.size() == n, "bounds must be one per coordinate");
  for (size_t i = 0; i < o.lower.size(); ++i) {
    require(!std::isnan(o.lower[i]) && !std::isnan(o.upper[i]) && o.lower[i] <= o.upper[i],
            "bound " + std::to_string(i) + " must have lower <= upper");
    require(o.lower[i] <= o.mean[i] && o.mean[i] <= o.upper[i], "the mean must lie within the bounds");
  }
  require(o.max_resamples >= 1, "max_resamples must be at least 1");
  require(o.tol_x >= 0 && o.tol_condition > 1 && o.tol_x_up > 1, "the stop tolerances must be tol_x >= 0, tol_condition > 1, tol_x_up > 1");
  const size_t lambda = o.lambda ? o.lambda : default_population_size(n);
  State& s = *s_;
  s.options = o;
  s.p = cmaes_parameters(n, lambda);
  s.n = n;
  s.scale = o.scales.empty() ? VectorXd::Ones(static_cast<Eigen::Index>(n)) : to_vector(o.scales);
  s.mean = to_vector(o.mean).cwiseQuotient(s.scale);
  s.sigma = s.sigma0 = s.spread0 = o.sigma;
  s.C = MatrixXd::Identity(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  s.p_sigma = VectorXd::Zero(static_cast<Eigen::Index>(n));
  s.p_c = VectorXd::Zero(static_cast<Eigen::Index>(n));
  s.bounded = !o.lower.empty();
  if (s.bounded) {
    s.lower = to_vector(o.lower).cwiseQuotient(s.scale);
    s.upper = to_vector(o.upper).cwiseQuotient(s.scale);
  }
}

Cmaes::~Cmaes() = default;
Cmaes::Cmaes(Cmaes&&) noexcept = default;
Cmaes& Cmaes::operator=(Cmaes&&) noexcept = default;

std::vector<std::vector<double>> Cmaes::ask(const NormalSource& normal) {
  State& s = *s_;
  require(static_cast<bool>(normal), "ask needs a normal source");
  s.decompose();
  const auto n = static_cast<Eigen::Index>(s.n);
  const size_t lambda = s.p.lambda;
  s.X.resize(n, static_cast<Eigen::Index>(lambda));
  std::vector<std::vector<double>> out(lambda, std::vector<double>(s.n));
  VectorXd z(n), x(n);
  for (size_t k = 0; k < lambda; ++k) {
    for (int attempt = 0; attempt < s.options.max_resamples; ++attempt) {
      for (Eigen::Index i = 0; i < n; ++i) z(i) = normal(k);         // z ~ N(0, I)
      x = s.mean + s.sigma * (s.B * s.D.cwiseProduct(z));            // (39)-(40): m + sigma B D z
      if (s.feasible(x)) break;
    }
    if (!s.feasible(x)) x = x.cwiseMax(s.lower).cwiseMin(s.upper);   // the last draw, clipped
    s.X.col(static_cast<Eigen::Index>(k)) = x;
    for (Eigen::Index i = 0; i < n; ++i) out[k][static_cast<size_t>(i)] = x(i) * s.scale(i);
  }
  s.asked = true;
  return out;
}

void Cmaes::tell(const std::vector<double>& values) {
  State& s = *s_;
  const CmaesParameters& p = s.p;
  require(s.asked, "tell needs an ask first");
  require(values.size() == p.lambda,
          "tell needs " + std::to_string(p.lambda) + " values, one per candidate, not " + std::to_string(values.size()));
  for (double v : values) require(!std::isnan(v), "tell: a value is NaN");
  const auto n = static_cast<Eigen::Index>(s.n);
  const double dn = static_cast<double>(s.n);

  // Rank the candidates: by value, ties by index.
  std::vector<size_t> order(p.lambda);
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return values[a] < values[b]; });

  // y_k = (x_k - m) / sigma, in rank order.
  MatrixXd Y(n, static_cast<Eigen::Index>(p.lambda));
  for (size_t i = 0; i < p.lambda; ++i)
    Y.col(static_cast<Eigen::Index>(i)) = (s.X.col(static_cast<Eigen::Index>(order[i])) - s.mean) / s.sigma;

  // Selection and recombination (41)-(42).
  VectorXd y_w = VectorXd::Zero(n);
  for (size_t i = 0; i < p.mu; ++i) y_w += p.weights[i] * Y.col(static_cast<Eigen::Index>(i));
  s.mean += p.c_m * s.sigma * y_w;

  // Step-size control (43)-(44). C^-1/2 = B D^-1 B^T, from the decomposition ask sampled with.
  const MatrixXd C_inv_sqrt = s.B * s.D.cwiseInverse().asDiagonal() * s.B.transpose();
  s.p_sigma = (1.0 - p.c_sigma) * s.p_sigma + std::sqrt(p.c_sigma * (2.0 - p.c_sigma) * p.mu_eff) * (C_inv_sqrt * y_w);
  const double ps_norm = s.p_sigma.norm();

  // Covariance matrix adaptation (45)-(47). h_sigma: ||p_sigma|| / sqrt(1 - (1 - c_sigma)^(2(g+1)))
  // < (1.4 + 2/(n+1)) E||N(0,I)||, g the iterations before this one.
  const double h_left = ps_norm / std::sqrt(1.0 - std::pow(1.0 - p.c_sigma, 2.0 * static_cast<double>(s.g + 1)));
  const double h_sigma = h_left < (1.4 + 2.0 / (dn + 1.0)) * p.chi_n ? 1.0 : 0.0;
  s.p_c = (1.0 - p.c_c) * s.p_c + h_sigma * std::sqrt(p.c_c * (2.0 - p.c_c) * p.mu_eff) * y_w;  // (45)
  const double delta_h = (1.0 - h_sigma) * p.c_c * (2.0 - p.c_c);
  double weight_sum = 0;
  for (double w : p.weights) weight_sum += w;
  MatrixXd rank_mu = MatrixXd::Zero(n, n);
  for (size_t i = 0; i < p.lambda; ++i) {
    const auto col = static_cast<Eigen::Index>(i);
    double w = p.weights[i];
    if (w < 0) {
      // (46): w_i^o = w_i n / ||C^-1/2 y_i||^2; a zero y_i adds nothing whatever its weight.
      const double q = (C_inv_sqrt * Y.col(col)).squaredNorm();
      w = q > 0 ? w * dn / q : 0.0;
    }
    if (w != 0) rank_mu.noalias() += w * Y.col(col) * Y.col(col).transpose();
  }
  s.C = (1.0 + p.c_1 * delta_h - p.c_1 - p.c_mu * weight_sum) * s.C + p.c_1 * (s.p_c * s.p_c.transpose()) +
        p.c_mu * rank_mu;  // (47)
  s.sigma *= std::exp((p.c_sigma / p.d_sigma) * (ps_norm / p.chi_n - 1.0));  // (44)
  s.decomposed = false;
  s.asked = false;
  ++s.g;
}

const CmaesParameters& Cmaes::parameters() const { return s_->p; }
size_t Cmaes::dimension() const { return s_->n; }
size_t Cmaes::population_size() const { return s_->p.lambda; }
size_t Cmaes::iterations() const { return s_->g; }
double Cmaes::sigma() const { return s_->sigma; }

std::vector<double> Cmaes::mean() const {
  std::vector<double> out(s_->n);
  for (size_t i = 0; i < s_->n; ++i) out[i] = s_->mean(static_cast<Eigen::Index>(i)) * s_->scale(static_cast<Eigen::Index>(i));
  return out;
}

std::vector<double> Cmaes::covariance() const {
  std::vector<double> out(s_->n * s_->n);
  for (size_t i = 0; i < s_->n; ++i)
    for (size_t j = 0; j < s_->n; ++j)
      out[i * s_->n + j] = s_->C(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
  return out;
}

double Cmaes::condition() const {
  s_->decompose();
  const double hi = s_->D.maxCoeff(), lo = s_->D.minCoeff();
  return (hi * hi) / (lo * lo);
}

CmaesStop Cmaes::stop() const {
  State& s = *s_;
  s.decompose();
  const CmaesOptions& o = s.options;
  const auto n = static_cast<Eigen::Index>(s.n);
  // TolX: every coordinate's standard deviation and sigma * p_c below tol_x * sigma(0).
  bool small = true;
  for (Eigen::Index i = 0; i < n && small; ++i)
    small = s.sigma * std::sqrt(s.C(i, i)) < o.tol_x * s.sigma0 && s.sigma * std::fabs(s.p_c(i)) < o.tol_x * s.sigma0;
  if (small) return CmaesStop::TolX;
  if (condition() > o.tol_condition) return CmaesStop::ConditionCov;
  if (s.sigma * s.D.maxCoeff() > o.tol_x_up * s.spread0) return CmaesStop::TolXUp;
  for (Eigen::Index i = 0; i < n; ++i)
    if (s.mean(i) == s.mean(i) + 0.2 * s.sigma * std::sqrt(s.C(i, i))) return CmaesStop::NoEffectCoord;
  return CmaesStop::None;
}

const char* stop_name(CmaesStop stop) {
  switch (stop) {
    case CmaesStop::None: return "none";
    case CmaesStop::TolX: return "tol-x";
    case CmaesStop::ConditionCov: return "condition-cov";
    case CmaesStop::TolXUp: return "tol-x-up";
    case CmaesStop::NoEffectCoord: return "no-effect-coord";
  }
  return "none";
}

}  // namespace evo::opt
