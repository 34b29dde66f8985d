// Controllers: one genome per DOF (thesis 4.0.4.3). Random initialisation and the
// homologous controller-level operators that breed() is built from. See docs/evolution.md.
#include "interp/interp.hpp"

#include <algorithm>
#include <set>
#include <string>

namespace evo {
namespace {

/// Default ramp depths of random_controller (Koza's ramped half-and-half, as BreedOptions).
constexpr int kInitMinDepth = 2;
constexpr int kInitMaxDepth = 6;
/// Ramped attempts fresh_genome makes before falling back to a grown genome.
constexpr int kFreshAttempts = 4;

/// Throws UsageError unless `c` has one genome per DOF.
void require_shape(const Controller& c, const char* what) {
  if (c.dofs.size() != c.genomes.size())
    throw UsageError(std::string(what) + ": controller has " + std::to_string(c.dofs.size()) + " DOFs but " +
                     std::to_string(c.genomes.size()) + " genomes");
}

}  // namespace

Genome fresh_genome(Rng& rng, const OperatorSet& ops, const Limits& limits, int min_depth, int max_depth,
                    size_t index) {
  if (limits.max < 1) throw UsageError("fresh_genome: limits.max must be >= 1");
  if (min_depth < 1 || max_depth < min_depth)
    throw UsageError("fresh_genome: need 1 <= min_depth <= max_depth, got " + std::to_string(min_depth) + ".." +
                     std::to_string(max_depth));
  int hi = max_depth, lo = min_depth;
  if (limits.type == LimitType::Depth) {
    hi = std::min(hi, limits.max);
  } else {
    // Under a size limit, a depth-d full tree can hold up to (a^d - 1) / (a - 1) nodes for
    // maximum arity a: cap the depth so that no attempt builds more than 64 times the limit
    // (depth 50 would otherwise build 2^50 nodes before the size check rejects it).
    int arity = 1;
    for (Op op : ops.ops) arity = std::max(arity, primitive(op).arity);
    const double budget = 64.0 * limits.max;
    int cap = 1;
    for (double nodes = 1, level = 1; cap < hi; ++cap) {
      level *= arity;
      nodes += level;
      if (nodes > budget) break;
    }
    hi = std::min(hi, cap);
  }
  lo = std::min(lo, hi);
  for (int attempt = 0; attempt < kFreshAttempts; ++attempt) {
    Genome g = ramped(rng, ops, LimitType::Depth, lo, hi, index);
    const int measure = limits.type == LimitType::Size ? static_cast<int>(g.size()) : g.depth();
    if (measure <= limits.max && limits.admits(g)) return g;
  }
  Genome g = grow(rng, ops, limits.type, limits.max);
  if (limits.admits(g)) return g;
  // Only past kMaxGenomeDepth (a size limit above it over mostly unary operators): a terminal.
  Genome t;
  t.nodes.push_back(random_terminal(rng, ops));
  recompute_lengths(t);
  return t;
}

Controller random_controller(Rng& rng, const std::vector<std::string>& dofs, const OperatorSet& ops,
                             const Limits& limits, size_t index, int min_depth, int max_depth) {
  if (dofs.empty()) throw UsageError("random_controller: no DOFs");
  std::set<std::string> seen;
  for (const std::string& d : dofs)
    if (!seen.insert(d).second) throw UsageError("random_controller: duplicate DOF '" + d + "'");
  Controller c;
  c.dofs = dofs;
  c.genomes.reserve(dofs.size());
  for (size_t d = 0; d < dofs.size(); ++d)
    c.genomes.push_back(fresh_genome(rng, ops, limits, min_depth, max_depth, index));
  return c;
}

Controller random_controller(Rng& rng, const std::vector<std::string>& dofs, const OperatorSet& ops,
                             const Limits& limits, size_t index) {
  return random_controller(rng, dofs, ops, limits, index, kInitMinDepth, kInitMaxDepth);
}

std::pair<Controller, Controller> crossover(Rng& rng, const Controller& a, const Controller& b,
                                            double internal_bias) {
  require_shape(a, "crossover");
  require_shape(b, "crossover");
  if (a.dofs != b.dofs) throw UsageError("crossover: controllers have different DOF lists");
  std::pair<Controller, Controller> out;
  out.first.dofs = a.dofs;
  out.second.dofs = b.dofs;
  out.first.genomes.reserve(a.genomes.size());
  out.second.genomes.reserve(b.genomes.size());
  for (size_t d = 0; d < a.genomes.size(); ++d) {
    auto [x, y] = crossover(rng, a.genomes[d], b.genomes[d], internal_bias);
    out.first.genomes.push_back(std::move(x));
    out.second.genomes.push_back(std::move(y));
  }
  return out;
}

std::pair<Controller, Controller> crossover(Rng& rng, const Controller& a, const Controller& b, size_t k,
                                            CrossoverPoint point, const std::vector<unsigned char>* varied) {
  require_shape(a, "crossover");
  require_shape(b, "crossover");
  if (a.dofs != b.dofs) throw UsageError("crossover: controllers have different DOF lists");
  const size_t n = a.genomes.size();
  std::vector<unsigned char> crossed(n, 1);
  if (varied) {
    if (varied->size() != n) throw UsageError("crossover: the varied flags must be one per DOF");
    std::vector<size_t> idx;
    for (size_t d = 0; d < n; ++d)
      if ((*varied)[d]) idx.push_back(d);
    crossed = *varied;
    const size_t m = idx.size();
    if (k > 0 && k < m) {
      std::fill(crossed.begin(), crossed.end(), 0);
      for (size_t i = 0; i < k; ++i) {
        std::swap(idx[i], idx[i + static_cast<size_t>(rng.below(m - i))]);
        crossed[idx[i]] = 1;
      }
    }
  } else if (k > 0 && k < n) {
    // k distinct DOFs, uniformly: the first k places of a partial Fisher-Yates shuffle.
    std::vector<size_t> idx(n);
    for (size_t d = 0; d < n; ++d) idx[d] = d;
    std::fill(crossed.begin(), crossed.end(), 0);
    for (size_t i = 0; i < k; ++i) {
      std::swap(idx[i], idx[i + static_cast<size_t>(rng.below(n - i))]);
      crossed[idx[i]] = 1;
    }
  }
  std::pair<Controller, Controller> out;
  out.first.dofs = a.dofs;
  out.second.dofs = b.dofs;
  out.first.genomes.reserve(n);
  out.second.genomes.reserve(n);
  for (size_t d = 0; d < n; ++d) {
    if (!crossed[d]) {
      out.first.genomes.push_back(a.genomes[d]);
      out.second.genomes.push_back(b.genomes[d]);
      continue;
    }
    auto [x, y] = crossover(rng, a.genomes[d], b.genomes[d], point);
    out.first.genomes.push_back(std::move(x));
    out.second.genomes.push_back(std::move(y));
  }
  return out;
}

Controller mutate(Rng& rng, const Controller& c, const OperatorSet& ops, double rate, double subtree_share,
                  int max_subtree, size_t* mutations, size_t* subtree) {
  require_shape(c, "mutate");
  return mutate(rng, Controller(c), ops, rate, subtree_share, max_subtree, mutations, subtree);
}

Controller mutate(Rng& rng, Controller&& c, const OperatorSet& ops, double rate, double subtree_share,
                  int max_subtree, size_t* mutations, size_t* subtree, const std::vector<unsigned char>* varied) {
  require_shape(c, "mutate");
  if (!(rate >= 0.0 && rate <= 1.0)) throw UsageError("mutate: rate must be in [0, 1]");
  if (!(subtree_share >= 0.0 && subtree_share <= 1.0))
    throw UsageError("mutate: subtree_share must be in [0, 1]");
  Controller out = std::move(c);
  if (varied && varied->size() != out.genomes.size()) throw UsageError("mutate: the varied flags must be one per DOF");
  for (size_t d = 0; d < out.genomes.size(); ++d) {
    Genome& g = out.genomes[d];
    if (varied && !(*varied)[d]) continue;
    if (!rng.chance(rate)) continue;
    const bool whole_subtree = rng.chance(subtree_share);
    g = whole_subtree ? subtree_mutation(rng, g, ops, max_subtree) : point_mutation(rng, g, ops);
    if (mutations) ++*mutations;
    if (subtree && whole_subtree) ++*subtree;
  }
  return out;
}

std::vector<unsigned char> mirror_varied_dofs(const std::vector<std::string>& dofs) {
  auto twin = [](const std::string& name) {
    std::string out;
    for (size_t i = 0; i < name.size();) {
      if (name.compare(i, 4, "left") == 0) {
        out += "right";
        i += 4;
      } else if (name.compare(i, 5, "right") == 0) {
        out += "left";
        i += 5;
      } else {
        out += name[i++];
      }
    }
    return out;
  };
  std::vector<unsigned char> varied(dofs.size(), 1);
  bool any = false;
  for (size_t d = 0; d < dofs.size(); ++d) {
    if (dofs[d].find("left") == std::string::npos) continue;
    if (std::find(dofs.begin(), dofs.end(), twin(dofs[d])) == dofs.end()) continue;
    varied[d] = 0;
    any = true;
  }
  if (!any) throw UsageError("mirror: no DOF name holds \"left\" with a \"right\" twin among the DOFs");
  return varied;
}

}  // namespace evo
