// scheme/tune_glue.cpp: the <cmaes> foreign object (an evo::opt::Cmaes search) and the
// primitives (evomotion tune) drives it with: %make-cmaes, %cmaes-ask, %cmaes-tell,
// %cmaes-state, %tune-seed. The candidates' normal draws come from evo::Rng streams named
// (seed, iteration, candidate, Purpose::Tune), so a search depends on its seed and options
// only (docs/tuning-constants.md).
#include "opt/opt.hpp"
#include "scheme/arguments.hpp"
#include "scheme/boundary.hpp"
#include "scheme/glue.hpp"

#include <cmath>

namespace evo::guile {
namespace {

SCM g_cmaes_type = SCM_BOOL_F;  ///< <cmaes>: slot (CmaesBox*), finalized

/// The C++ value behind a <cmaes>: one search, mutated by ask and tell (the one mutable
/// foreign object of the glue: a search's state is what it is for).
struct CmaesBox {
  opt::Cmaes es;
};

bool is_cmaes(SCM x) { return is_instance(x, g_cmaes_type); }
CmaesBox& cmaes_of(SCM x) { return *static_cast<CmaesBox*>(scm_foreign_object_ref(x, 0)); }

/// True for #f or a list or vector of reals.
bool is_optional_reals(SCM x) { return scm_is_false(x) || is_real_sequence(x); }

/// The reals of a checked optional sequence (empty for #f).
std::vector<double> optional_doubles(SCM x) { return scm_is_false(x) ? std::vector<double>{} : to_doubles(x); }

/// A Scheme vector of the reals `v`. Callable inside a guarded body.
SCM real_vector(const std::vector<double>& v) {
  SCM out = scm_c_make_vector(v.size(), SCM_BOOL_F);
  for (size_t i = 0; i < v.size(); ++i) scm_c_vector_set_x(out, i, scm_from_double(v[i]));
  return out;
}

/// (%make-cmaes MEAN SIGMA SCALES LAMBDA LOWER UPPER): a search from MEAN (reals) with step
/// size SIGMA, per-coordinate SCALES (#f: all 1), population LAMBDA (0: Table 1's default)
/// and bounds LOWER and UPPER (#f: none). opt::CmaesOptions says what each means.
SCM prim_make_cmaes(SCM mean, SCM sigma, SCM scales, SCM lambda, SCM lower, SCM upper) {
  const char* subr = "make-cmaes";
  require(is_real_sequence(mean), mean, 1, subr, "list or vector of reals");
  require(is_real(sigma), sigma, 2, subr, "real");
  require(is_optional_reals(scales), scales, 3, subr, "#f or list or vector of reals");
  require(is_int_in(lambda, 0, 1 << 20), lambda, 4, subr, "integer in [0, 2^20]");
  require(is_optional_reals(lower), lower, 5, subr, "#f or list or vector of reals");
  require(is_optional_reals(upper), upper, 6, subr, "#f or list or vector of reals");
  return guarded(subr, [&] {
    opt::CmaesOptions o;
    o.mean = to_doubles(mean);
    o.sigma = to_double(sigma);
    o.scales = optional_doubles(scales);
    o.lambda = static_cast<size_t>(to_int(lambda));
    o.lower = optional_doubles(lower);
    o.upper = optional_doubles(upper);
    try {
      auto* box = new CmaesBox{opt::Cmaes(o)};
      return scm_make_foreign_object_1(g_cmaes_type, box);
    } catch (const opt::OptionError& e) {
      throw UsageError(e.what());
    }
  });
}

/// (%cmaes-ask ES SEED): a vector of the next iteration's candidates (each a vector of reals, in
/// the original coordinates); candidate k of iteration g draws from the stream (SEED, g, k,
/// Tune).
SCM prim_cmaes_ask(SCM es, SCM seed) {
  const char* subr = "cmaes-ask";
  require(is_cmaes(es), es, 1, subr, "cmaes");
  require(is_u64(seed), seed, 2, subr, "integer in [0, 2^64)");
  return guarded(subr, [&] {
    opt::Cmaes& search = cmaes_of(es).es;
    std::vector<Rng> streams;
    streams.reserve(search.population_size());
    for (size_t k = 0; k < search.population_size(); ++k)
      streams.push_back(Rng::stream(to_u64(seed), search.iterations(), k, Purpose::Tune));
    const std::vector<std::vector<double>> xs = search.ask([&](size_t k) { return streams[k].normal(); });
    SCM out = scm_c_make_vector(xs.size(), SCM_BOOL_F);
    for (size_t k = 0; k < xs.size(); ++k) scm_c_vector_set_x(out, k, real_vector(xs[k]));
    return out;
  });
}

/// (%cmaes-tell ES VALUES): ends the iteration with the objective VALUES (reals, lower better,
/// +inf allowed, one per candidate of the last ask).
SCM prim_cmaes_tell(SCM es, SCM values) {
  const char* subr = "cmaes-tell";
  require(is_cmaes(es), es, 1, subr, "cmaes");
  require(is_real_sequence(values), values, 2, subr, "list or vector of reals");
  return guarded(subr, [&] {
    try {
      cmaes_of(es).es.tell(to_doubles(values));
    } catch (const opt::OptionError& e) {
      throw UsageError(e.what());
    }
    return SCM_UNSPECIFIED;
  });
}

/// (%cmaes-state ES): ((iterations . G) (lambda . L) (sigma . S) (mean . #(...)) (condition . K)
/// (stop . SYMBOL)), SYMBOL a stop name of opt::stop_name (none: it goes on).
SCM prim_cmaes_state(SCM es) {
  const char* subr = "cmaes-state";
  require(is_cmaes(es), es, 1, subr, "cmaes");
  return guarded(subr, [&] {
    const opt::Cmaes& search = cmaes_of(es).es;
    auto entry = [](const char* key, SCM value) { return scm_cons(scm_from_utf8_symbol(key), value); };
    return scm_list_n(entry("iterations", scm_from_size_t(search.iterations())),
                      entry("lambda", scm_from_size_t(search.population_size())),
                      entry("sigma", scm_from_double(search.sigma())), entry("mean", real_vector(search.mean())),
                      entry("condition", scm_from_double(search.condition())),
                      entry("stop", scm_from_utf8_symbol(opt::stop_name(search.stop()))), SCM_UNDEFINED);
  });
}

/// (%cmaes-parameters N LAMBDA): Table 1's parameters for dimension N and population LAMBDA (0:
/// the default), as an alist (docs and tests read them).
SCM prim_cmaes_parameters(SCM n, SCM lambda) {
  const char* subr = "cmaes-parameters";
  require(is_int_in(n, 1, 1 << 20), n, 1, subr, "positive integer");
  require(is_int_in(lambda, 0, 1 << 20), lambda, 2, subr, "integer in [0, 2^20]");
  return guarded(subr, [&] {
    try {
      const size_t dim = static_cast<size_t>(to_int(n));
      const size_t pop = to_int(lambda) ? static_cast<size_t>(to_int(lambda)) : opt::default_population_size(dim);
      const opt::CmaesParameters p = opt::cmaes_parameters(dim, pop);
      auto entry = [](const char* key, SCM value) { return scm_cons(scm_from_utf8_symbol(key), value); };
      return scm_list_n(entry("lambda", scm_from_size_t(p.lambda)), entry("mu", scm_from_size_t(p.mu)),
                        entry("weights", real_vector(p.weights)), entry("mu-eff", scm_from_double(p.mu_eff)),
                        entry("c-m", scm_from_double(p.c_m)), entry("c-sigma", scm_from_double(p.c_sigma)),
                        entry("d-sigma", scm_from_double(p.d_sigma)), entry("c-c", scm_from_double(p.c_c)),
                        entry("c-1", scm_from_double(p.c_1)), entry("c-mu", scm_from_double(p.c_mu)),
                        entry("chi-n", scm_from_double(p.chi_n)), SCM_UNDEFINED);
    } catch (const opt::OptionError& e) {
      throw UsageError(e.what());
    }
  });
}

/// (%tune-seed SEED GENERATION): the tune seed evolve's #:tune-every uses after GENERATION of a
/// run seeded SEED: the first draw of the stream (SEED, GENERATION, 0, TuneSeed).
SCM prim_tune_seed(SCM seed, SCM generation) {
  require(is_u64(seed), seed, 1, "tune-seed", "integer in [0, 2^64)");
  require(is_u64(generation), generation, 2, "tune-seed", "integer in [0, 2^64)");
  return scm_from_uint64(Rng::stream(to_u64(seed), to_u64(generation), 0, Purpose::TuneSeed).next());
}

}  // namespace

void init_tune_glue() {
  define_foreign_type(g_cmaes_type, "cmaes", {"box"}, delete_box<CmaesBox>);
  define_primitive("%make-cmaes", prim_make_cmaes);
  define_primitive("%cmaes-ask", prim_cmaes_ask);
  define_primitive("%cmaes-tell", prim_cmaes_tell);
  define_primitive("%cmaes-state", prim_cmaes_state);
  define_primitive("%cmaes-parameters", prim_cmaes_parameters);
  define_primitive("%tune-seed", prim_tune_seed);
}

}  // namespace evo::guile
