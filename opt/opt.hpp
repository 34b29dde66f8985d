// evomotion opt: numerical optimisation over real vectors.
//
// The contract of the opt layer: CMA-ES, the covariance matrix adaptation evolution strategy,
// as an ask/tell object that minimises. Every default is Table 1 of Hansen's tutorial (N.
// Hansen, "The CMA Evolution Strategy: A Tutorial", arXiv:1604.00772, 2016), equation numbers
// as printed there; docs/tuning-constants.md lists them. The layer links Eigen (the matrix
// algebra and the eigendecomposition, kept out of this header) and the C++ standard library,
// nothing else: it knows nothing of genomes, physics or Guile, and it draws no random numbers
// of its own. The caller supplies the standard normal draws, one source per candidate, so
// which random stream feeds which candidate is the caller's to name (scheme/tune_glue.cpp:
// evo::Rng streams named by seed, iteration and candidate).
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <stdexcept>
#include <vector>

namespace evo::opt {

/// A misuse of the API: an option out of range, sizes that do not match, tell without ask.
class OptionError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// CMA-ES's strategy parameters for a dimension n and a population size lambda: Table 1 of the
/// tutorial, with its negative weights (the "active" covariance update; the mean still
/// recombines only the best mu, so selection is (mu/mu_w, lambda)).
struct CmaesParameters {
  size_t n = 0;                 ///< the dimension
  size_t lambda = 0;            ///< the population size (48 by default)
  size_t mu = 0;                ///< the parents recombined into the mean: floor(lambda / 2)
  std::vector<double> weights;  ///< w_1 >= ... >= w_lambda (53): the first mu positive, summing to 1
  double mu_eff = 0;            ///< (sum_{i<=mu} w'_i)^2 / sum_{i<=mu} w'_i^2
  double mu_eff_minus = 0;      ///< the same over i > mu
  double c_m = 0;               ///< the mean's learning rate (54): 1
  double c_sigma = 0;           ///< the step-size path's cumulation (55)
  double d_sigma = 0;           ///< the step-size damping (55)
  double c_c = 0;               ///< the rank-one path's cumulation (56)
  double c_1 = 0;               ///< the rank-one learning rate (57), alpha_cov = 2
  double c_mu = 0;              ///< the rank-mu learning rate (58), alpha_cov = 2
  double chi_n = 0;             ///< E||N(0, I)|| ~ sqrt(n) (1 - 1/(4n) + 1/(21 n^2))
};

/// The default population size (48): 4 + floor(3 ln n). Throws OptionError for n = 0.
size_t default_population_size(size_t n);
/// Table 1's parameters for dimension n >= 1 and population size lambda >= 2; throws
/// OptionError otherwise.
CmaesParameters cmaes_parameters(size_t n, size_t lambda);

/// How a search starts and what it may sample. Sizes: `mean` has n >= 1 entries; `scales`,
/// `lower` and `upper` are empty or have n entries each.
struct CmaesOptions {
  std::vector<double> mean;    ///< the initial mean m(0), finite
  double sigma = 1.0;          ///< the initial step size sigma(0) > 0, in scaled coordinates
  /// Per-coordinate scales s_i > 0 (empty: all 1). The search runs on x_i / s_i with C(0) = I
  /// there, so coordinate i starts with standard deviation sigma * s_i; results are those of
  /// the unscaled search on the scaled function, exactly.
  std::vector<double> scales;
  size_t lambda = 0;           ///< the population size; 0: default_population_size(n)
  /// Box bounds (both empty: none; else lower_i <= mean_i <= upper_i): a sample outside them
  /// is drawn again from the same candidate's source, at most `max_resamples` draws in all,
  /// and the last one is clipped into the box if none fell inside (the tutorial's Appendix
  /// B.5, resampling; the limit of 100 and the clipping are the cmaes package's).
  std::vector<double> lower, upper;
  int max_resamples = 100;     ///< draws per candidate before clipping, >= 1
  /// TolX (tutorial, Appendix B.3): stop when sigma * sqrt(C_ii) and sigma * |p_c,i| are below
  /// tol_x * sigma(0) in every scaled coordinate.
  double tol_x = 1e-12;
  /// ConditionCov (Appendix B.3): stop when C's condition number exceeds this.
  double tol_condition = 1e14;
  /// TolXUp (Appendix B.3): stop when sigma * max(D) grew by more than this factor.
  double tol_x_up = 1e4;
};

/// Why a search stopped, as far as the distribution tells (values and budgets are the caller's).
enum class CmaesStop {
  None,          ///< it goes on
  TolX,          ///< the distribution has shrunk below tol_x (Appendix B.3)
  ConditionCov,  ///< C's condition number exceeds tol_condition (Appendix B.3)
  TolXUp,        ///< sigma * max(D) grew by more than tol_x_up (Appendix B.3): diverging
  NoEffectCoord, ///< adding 0.2 standard deviations in some coordinate leaves the mean unchanged (B.3)
};

/// A standard normal draw for candidate k (0 <= k < lambda) of the current ask: each call
/// gives the next draw of that candidate's own source.
using NormalSource = std::function<double(size_t k)>;

/// The (mu/mu_w, lambda)-CMA-ES of the tutorial's Appendix A: sampling (39-40), weighted
/// recombination (41-42), cumulative step-size adaptation (43-44), rank-one and rank-mu
/// covariance updates (45-47); C is decomposed at every iteration (no lazy update, B.2). It
/// minimises. Mutable state: one search.
class Cmaes {
 public:
  /// A search from `options`; throws OptionError for an option out of range.
  explicit Cmaes(const CmaesOptions& options);
  ~Cmaes();
  Cmaes(Cmaes&&) noexcept;
  Cmaes& operator=(Cmaes&&) noexcept;
  Cmaes(const Cmaes&) = delete;
  Cmaes& operator=(const Cmaes&) = delete;

  /// The lambda candidates of the next iteration, in the original (unscaled) coordinates:
  /// x_k = s * (m + sigma B D z_k) (39-40), z_k from `normal(k)` (n draws per attempt).
  /// Asking again before tell gives a fresh sample that replaces the last one.
  std::vector<std::vector<double>> ask(const NormalSource& normal);
  /// Ends the iteration: `values[k]` is the objective of candidate k of the last ask (lower is
  /// better; +inf is allowed and ranks last; ties rank by k). Throws OptionError without an
  /// ask, on a size mismatch or on a NaN.
  void tell(const std::vector<double>& values);

  /// The strategy parameters in use.
  const CmaesParameters& parameters() const;
  /// The dimension n.
  size_t dimension() const;
  /// The population size lambda.
  size_t population_size() const;
  /// Iterations told so far (g).
  size_t iterations() const;
  /// The step size sigma (scaled coordinates).
  double sigma() const;
  /// The mean, in the original coordinates.
  std::vector<double> mean() const;
  /// The covariance matrix C (scaled coordinates), row-major n x n.
  std::vector<double> covariance() const;
  /// The condition number of C: its largest eigenvalue over its smallest.
  double condition() const;
  /// The first stop criterion that holds, or CmaesStop::None.
  CmaesStop stop() const;

 private:
  struct State;
  std::unique_ptr<State> s_;
};

/// A stop reason's name: "none", "tol-x", "condition-cov", "tol-x-up", "no-effect-coord".
const char* stop_name(CmaesStop stop);

}  // namespace evo::opt
