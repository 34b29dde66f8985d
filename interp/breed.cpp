// One generation of breeding: elitism, selection, homologous crossover, mutation and the
// size/depth limits with the thesis's oversize policies (5.5). See docs/evolution.md.
//
// Stream keys: the bred slots after the elites are cut into fixed units of two slots
// (the last unit has one slot when the count is odd). The unit whose first slot is s draws
// every selection, crossover, mutation and policy coin from
// Rng::stream(seed, generation, s, Purpose::Breed); a regenerated genome for DOF d of the
// child in slot c draws from Rng::stream(seed, generation, c * dofs + d, Purpose::Regenerate).
// No unit reads another unit's draws, so the result is a pure function of
// (seed, generation, pop, fitness, ops, opt): independent of thread count and order.
// The island model (opt.islands > 1) breeds each island this way with a seed of its own,
// Rng::stream(seed, 0, island, Purpose::Island).next(), after the migration (breed_islands).
#include "interp/interp.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

namespace evo {
namespace {

/// Largest subtree a breeding subtree mutation grows (the subtree_mutation default).
constexpr int kBreedMaxSubtree = 15;

/// True if fitness `x` ranks strictly ahead of `y`: higher is better, NaN is below everything
/// (including -inf) and equal to another NaN.
bool fitter(double x, double y) {
  if (std::isnan(x)) return false;
  if (std::isnan(y)) return true;
  return x > y;
}

/// True if an individual with fitness `f` may be an elite: neither NaN nor -inf.
bool elite_eligible(double f) { return !std::isnan(f) && f != -std::numeric_limits<double>::infinity(); }

/// Throws UsageError "breed: ..." on any inconsistent breed() argument.
void validate(const std::vector<const Controller*>& pop, const std::vector<double>& fitness, const BreedOptions& opt) {
  if (pop.empty()) throw UsageError("breed: empty population");
  if (fitness.size() != pop.size())
    throw UsageError("breed: " + std::to_string(fitness.size()) + " fitness values for " +
                     std::to_string(pop.size()) + " individuals");
  try {
    validate(opt);
  } catch (const UsageError& e) {
    throw UsageError(std::string("breed: ") + e.what());
  }
  if (static_cast<size_t>(opt.elitism) > pop.size()) throw UsageError("breed: elitism must be in [0, population size]");
  if (opt.islands > 1) {
    const size_t islands = static_cast<size_t>(opt.islands);
    if (pop.size() % islands != 0)
      throw UsageError("breed: the population (" + std::to_string(pop.size()) + ") must be a multiple of islands (" +
                       std::to_string(islands) + ")");
    const size_t m = pop.size() / islands;
    if (static_cast<size_t>(opt.migrants) > m)
      throw UsageError("breed: migrants (" + std::to_string(opt.migrants) + ") must be at most the island population (" +
                       std::to_string(m) + ")");
    if (static_cast<size_t>(opt.elitism) > m)
      throw UsageError("breed: elitism (" + std::to_string(opt.elitism) + ") must be at most the island population (" +
                       std::to_string(m) + ")");
  }
  size_t dofs = pop.front() ? pop.front()->dofs.size() : 0;
  if (opt.mirror && pop.front()) {
    const std::vector<unsigned char> varied = mirror_varied_dofs(pop.front()->dofs);
    dofs = static_cast<size_t>(std::count(varied.begin(), varied.end(), 1));
  }
  if (static_cast<size_t>(opt.crossover_dofs) > dofs)
    throw UsageError("breed: crossover_dofs must be 0 (every DOF) or in [1, " + std::to_string(dofs) + "] (the DOFs" +
                     (opt.mirror ? " breeding varies under mirror" : "") + "), not " +
                     std::to_string(opt.crossover_dofs));
  for (const Controller* p : pop) {
    if (!p) throw UsageError("breed: null individual");
    const Controller& c = *p;
    if (c.dofs != pop.front()->dofs) throw UsageError("breed: individuals have different DOF lists");
    if (c.genomes.size() != c.dofs.size()) throw UsageError("breed: a controller's genome count differs from its DOFs");
    for (const Genome& g : c.genomes)
      if (g.nodes.empty()) throw UsageError("breed: empty genome");
  }
}

/// Index of the parent chosen by the configured selection method.
size_t select(Rng& rng, const std::vector<double>& fitness, const BreedOptions& opt) {
  return opt.selection == Selection::Tournament ? tournament_select(rng, fitness, opt.tournament)
                                                : roulette_select(rng, fitness);
}

/// Breeds the unit of `count` (1 or 2) slots starting at `slot` into out[slot...].
void breed_unit(uint64_t seed, uint64_t generation, size_t slot, size_t count, const std::vector<const Controller*>& pop,
                const std::vector<double>& fitness, const OperatorSet& ops, const BreedOptions& opt,
                std::vector<Controller>& out, BreedStats& st, const std::vector<unsigned char>* varied) {
  Rng rng = Rng::stream(seed, generation, slot, Purpose::Breed);
  Controller children[2];
  const Controller* parents[2] = {nullptr, nullptr};
  Origin origin[2];  // lineage: recorded alongside, never drawn from
  if (rng.chance(opt.crossover_rate)) {
    const size_t a = select(rng, fitness, opt);
    const size_t b = select(rng, fitness, opt);
    auto kids = crossover(rng, *pop[a], *pop[b], static_cast<size_t>(opt.crossover_dofs), opt.crossover_point, varied);
    children[0] = std::move(kids.first);
    children[1] = std::move(kids.second);
    parents[0] = pop[a];
    parents[1] = pop[b];
    origin[0].op = origin[1].op = BreedOp::Crossover;
    origin[0].parents[0] = origin[1].parents[1] = static_cast<int64_t>(a);
    origin[0].parents[1] = origin[1].parents[0] = static_cast<int64_t>(b);
    ++st.crossovers;
  } else {
    for (size_t k = 0; k < count; ++k) {
      const size_t p = select(rng, fitness, opt);
      children[k] = *pop[p];
      parents[k] = pop[p];
      origin[k].op = BreedOp::Reproduction;
      origin[k].parents[0] = static_cast<int64_t>(p);
      ++st.reproductions;
    }
  }
  const size_t dofs = pop.front()->dofs.size();
  for (size_t k = 0; k < count; ++k) {
    size_t mutated = 0, subtree = 0;
    Controller child = std::move(children[k]);
    if (opt.mutation_scope == MutationScope::Genome) {
      child = mutate(rng, std::move(child), ops, opt.mutation_rate, opt.subtree_mutation_share, kBreedMaxSubtree,
                     &mutated, &subtree, varied);
    } else if (origin[k].op == BreedOp::Crossover && rng.chance(opt.mutation_rate)) {
      // MutationScope::Child: one DOF genome of a crossover child, drawn uniformly (of the
      // varied ones under mirror).
      size_t pick = static_cast<size_t>(rng.below(varied ? static_cast<uint64_t>(std::count(varied->begin(), varied->end(), 1)) : dofs));
      if (varied)
        for (size_t d = 0;; ++d)
          if ((*varied)[d] && pick-- == 0) {
            pick = d;
            break;
          }
      Genome& g = child.genomes[pick];
      const bool whole_subtree = rng.chance(opt.subtree_mutation_share);
      g = whole_subtree ? subtree_mutation(rng, g, ops, kBreedMaxSubtree) : point_mutation(rng, g, ops);
      mutated = 1;
      subtree = whole_subtree ? 1 : 0;
    }
    st.mutations += mutated;
    origin[k].point_mutations = static_cast<uint32_t>(mutated - subtree);
    origin[k].subtree_mutations = static_cast<uint32_t>(subtree);
    if (opt.oversize == OversizePolicy::KozaChild) {
      // Koza 1992 (thesis 5.5): a child with any oversized genome is discarded whole and
      // replaced by a copy of the parent it carries, if that parent is within the limits;
      // else (a population handed in over the limits) its oversized genomes are regenerated.
      uint32_t over = 0;
      for (size_t d = 0; d < dofs; ++d)
        if (!opt.limits.admits(child.genomes[d], parents[k]->genomes[d])) ++over;
      bool parent_fits = true;
      for (size_t d = 0; d < dofs && over; ++d)
        parent_fits = parent_fits && opt.limits.admits(parents[k]->genomes[d], parents[k]->genomes[d]);
      if (over && parent_fits) {
        child = *parents[k];
        st.oversize_koza += over;
        origin[k].koza = over;
        out[slot + k] = std::move(child);
        st.origins[slot + k] = origin[k];
        continue;
      }
    }
    for (size_t d = 0; d < dofs; ++d) {
      if (opt.limits.admits(child.genomes[d], parents[k]->genomes[d])) continue;
      const bool regenerate = opt.oversize == OversizePolicy::Regenerate ||
                              (opt.oversize == OversizePolicy::Mixed && rng.chance(opt.regenerate_share));
      const Genome& parent = parents[k]->genomes[d];
      // Koza falls back to a fresh genome only if the parent itself breaks the limit,
      // which happens only when the population handed in already did.
      if (!regenerate && opt.oversize != OversizePolicy::KozaChild && opt.limits.admits(parent, parent)) {
        child.genomes[d] = parent;
        ++st.oversize_koza;
        ++origin[k].koza;
      } else {
        const uint64_t key = (slot + k) * dofs + d;
        Rng fresh = Rng::stream(seed, generation, key, Purpose::Regenerate);
        child.genomes[d] = fresh_genome(fresh, ops, opt.limits, opt.init_min, opt.init_max, key);
        ++st.oversize_regenerated;
        ++origin[k].regenerated;
      }
    }
    out[slot + k] = std::move(child);
    st.origins[slot + k] = origin[k];
  }
}

}  // namespace

/// The largest tournament, elitism and genome limit accepted (2^20).
constexpr int kMaxBreedCount = 1 << 20;

void validate(const BreedOptions& o) {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw UsageError(what);
  };
  auto share = [&](double p, const char* name) { require(p >= 0.0 && p <= 1.0, std::string(name) + " must be in [0, 1]"); };
  require(o.tournament >= 1 && o.tournament <= kMaxBreedCount, "tournament must be in [1, 1048576]");
  share(o.crossover_rate, "crossover (crossover_rate)");
  share(o.mutation_rate, "mutation (mutation_rate)");
  share(o.subtree_mutation_share, "subtree-mutation-share");
  share(o.regenerate_share, "regenerate-share");
  require(o.elitism >= 0 && o.elitism <= kMaxBreedCount, "elitism must be in [0, 1048576]");
  require(o.limits.max >= 1 && o.limits.max <= kMaxBreedCount, "max-size (limits.max) must be in [1, 1048576]");
  require(o.limits.type != LimitType::Depth || o.limits.max <= kMaxGenomeDepth,
          "max-size of a depth limit must be at most " + std::to_string(kMaxGenomeDepth) +
              " (the deepest genome a .gp file holds)");
  require(std::isfinite(o.limits.buffer) && o.limits.buffer >= 0.0, "buffer (limits.buffer) must be finite and >= 0");
  require(o.init_min >= 1 && o.init_min <= 100, "init-min must be in [1, 100]");
  require(o.init_max >= o.init_min && o.init_max <= 100, "init-max must be in [init-min, 100]");
  require(o.crossover_dofs >= 0 && o.crossover_dofs <= kMaxBreedCount,
          "crossover-dofs must be all (0) or in [1, 1048576] (at most the DOFs, checked when breeding)");
  require(o.crossover_point == CrossoverPoint::Koza || o.crossover_point == CrossoverPoint::Uniform,
          "unknown crossover-point");
  require(o.islands >= 1 && o.islands <= kMaxBreedCount, "islands must be in [1, 1048576]");
  require(o.migrants >= 0 && o.migrants <= kMaxBreedCount,
          "migrants must be in [0, 1048576] (at most the island population, checked when breeding)");
  require(o.migration_every >= 1 && o.migration_every <= kMaxBreedCount, "migration-every must be in [1, 1048576]");
  require(o.topology == Topology::Ring || o.topology == Topology::Random || o.topology == Topology::Full,
          "unknown topology");
  require(o.in_flight >= 0 && o.in_flight <= kMaxBreedCount, "in-flight must be in [0, 1048576] (0: the evaluator's slots)");
  require(o.arrival == Arrival::Any || o.arrival == Arrival::InOrder, "unknown arrival");
}

size_t best_index(const std::vector<double>& fitness) {
  if (fitness.empty()) throw UsageError("best_index: no fitness values");
  size_t best = 0;
  for (size_t i = 1; i < fitness.size(); ++i)
    if (fitter(fitness[i], fitness[best])) best = i;
  return best;
}

size_t tournament_select(Rng& rng, const std::vector<double>& fitness, int size) {
  if (fitness.empty()) throw UsageError("tournament_select: no fitness values");
  if (size < 1) throw UsageError("tournament_select: size must be >= 1");
  const size_t n = fitness.size();
  const size_t k = static_cast<size_t>(size);
  if (k >= n) return best_index(fitness);  // everyone competes; no draw needed
  // k distinct contestants, uniformly: Floyd's algorithm for small k, else partial Fisher-Yates.
  std::vector<size_t> contestants;
  contestants.reserve(k);
  if (k * 4 < n) {
    for (size_t j = n - k; j < n; ++j) {
      const size_t t = static_cast<size_t>(rng.below(j + 1));
      const bool taken = std::find(contestants.begin(), contestants.end(), t) != contestants.end();
      contestants.push_back(taken ? j : t);
    }
  } else {
    std::vector<size_t> idx(n);
    std::iota(idx.begin(), idx.end(), size_t{0});
    for (size_t i = 0; i < k; ++i) std::swap(idx[i], idx[i + static_cast<size_t>(rng.below(n - i))]);
    contestants.assign(idx.begin(), idx.begin() + static_cast<std::ptrdiff_t>(k));
  }
  size_t best = contestants.front();
  for (size_t c : contestants)
    if (fitter(fitness[c], fitness[best]) || (!fitter(fitness[best], fitness[c]) && c < best)) best = c;
  return best;
}

size_t roulette_select(Rng& rng, const std::vector<double>& fitness) {
  if (fitness.empty()) throw UsageError("roulette_select: no fitness values");
  const size_t n = fitness.size();
  const double inf = std::numeric_limits<double>::infinity();
  // +inf outranks everything: the wheel is just the +inf individuals.
  std::vector<size_t> pool;
  for (size_t i = 0; i < n; ++i)
    if (fitness[i] == inf) pool.push_back(i);
  if (!pool.empty()) return pool[rng.below(pool.size())];
  double lo = 0.0;
  for (double f : fitness)
    if (std::isfinite(f)) lo = std::min(lo, f);
  std::vector<double> w(n, 0.0);
  double total = 0.0;
  for (size_t i = 0; i < n; ++i)
    if (std::isfinite(fitness[i])) total += (w[i] = fitness[i] - lo);
  if (!std::isfinite(total)) {  // huge spreads: the same proportions, scaled down
    total = 0.0;
    const double s = 0.5 / static_cast<double>(n);
    for (size_t i = 0; i < n; ++i)
      if (std::isfinite(fitness[i])) total += (w[i] = fitness[i] * s - lo * s);
  }
  if (total > 0.0) {
    const double r = rng.uniform() * total;
    double acc = 0.0;
    size_t last = n;
    for (size_t i = 0; i < n; ++i) {
      if (w[i] <= 0.0) continue;
      acc += w[i];
      last = i;
      if (r < acc) return i;
    }
    return last;  // rounding left r at the very end of the wheel
  }
  // No weight anywhere (all equal, or nothing finite): uniform over the best class present.
  for (size_t i = 0; i < n; ++i)
    if (std::isfinite(fitness[i])) pool.push_back(i);
  if (pool.empty())
    for (size_t i = 0; i < n; ++i)
      if (!std::isnan(fitness[i])) pool.push_back(i);
  if (pool.empty()) return static_cast<size_t>(rng.below(n));
  return pool[rng.below(pool.size())];
}

std::vector<std::vector<size_t>> migration_sources(uint64_t seed, uint64_t generation, size_t islands,
                                                  Topology topology) {
  std::vector<std::vector<size_t>> from(islands);
  if (islands < 2) return from;
  switch (topology) {
    case Topology::Ring:
      for (size_t j = 0; j < islands; ++j) from[j] = {(j + islands - 1) % islands};
      break;
    case Topology::Random: {
      // A ring in a random order: a Fisher-Yates shuffle of the islands, each receiving from its predecessor.
      std::vector<size_t> order(islands);
      std::iota(order.begin(), order.end(), size_t{0});
      Rng rng = Rng::stream(seed, generation, 0, Purpose::Migrate);
      for (size_t i = islands - 1; i > 0; --i) std::swap(order[i], order[static_cast<size_t>(rng.below(i + 1))]);
      for (size_t i = 0; i < islands; ++i) from[order[i]] = {order[(i + islands - 1) % islands]};
      break;
    }
    case Topology::Full:
      for (size_t j = 0; j < islands; ++j)
        for (size_t s = 0; s < islands; ++s)
          if (s != j) from[j].push_back(s);
      break;
  }
  return from;
}

namespace {

/// The island model's breeding (breed()'s doc comment): migration, then each island bred apart.
std::vector<Controller> breed_islands(uint64_t seed, uint64_t generation, const std::vector<const Controller*>& pop,
                                      const std::vector<double>& fitness, const OperatorSet& ops,
                                      const BreedOptions& opt, BreedStats* stats) {
  const size_t islands = static_cast<size_t>(opt.islands);
  const size_t m = pop.size() / islands;
  const size_t k = static_cast<size_t>(opt.migrants);
  // members[j][i]: the index in `pop` of slot i of island j's parents (an immigrant: its source's).
  std::vector<std::vector<size_t>> members(islands, std::vector<size_t>(m));
  for (size_t j = 0; j < islands; ++j)
    for (size_t i = 0; i < m; ++i) members[j][i] = j * m + i;
  // Best first, ties by lower index (NaN last).
  auto best_first = [&](std::vector<size_t>& v) {
    std::stable_sort(v.begin(), v.end(), [&](size_t x, size_t y) { return fitter(fitness[x], fitness[y]); });
  };
  if (k > 0 && (generation + 1) % static_cast<uint64_t>(opt.migration_every) == 0) {
    const std::vector<std::vector<size_t>> from = migration_sources(seed, generation, islands, opt.topology);
    std::vector<std::vector<size_t>> emigrants(islands);  // each island's best k, chosen before any replacement
    for (size_t j = 0; j < islands; ++j) {
      std::vector<size_t> v = members[j];
      best_first(v);
      emigrants[j].assign(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k));
    }
    for (size_t j = 0; j < islands; ++j) {
      std::vector<size_t> in;
      for (size_t s : from[j]) in.insert(in.end(), emigrants[s].begin(), emigrants[s].end());
      best_first(in);  // full: the best k of all the others together
      in.resize(std::min(in.size(), k));
      // The worst slots, worst first: ties by higher index (the elites copied to an island's first slots stay).
      std::vector<size_t> slots(m);
      std::iota(slots.begin(), slots.end(), size_t{0});
      std::stable_sort(slots.begin(), slots.end(), [&](size_t x, size_t y) {
        const double fx = fitness[members[j][x]], fy = fitness[members[j][y]];
        if (fitter(fy, fx)) return true;
        if (fitter(fx, fy)) return false;
        return x > y;
      });
      for (size_t r = 0; r < in.size(); ++r) members[j][slots[r]] = in[r];
    }
  }
  BreedOptions one = opt;
  one.islands = 1;
  std::vector<Controller> out(pop.size());
  BreedStats total;
  total.origins.resize(pop.size());
  for (size_t j = 0; j < islands; ++j) {
    std::vector<const Controller*> parents(m);
    std::vector<double> f(m);
    for (size_t i = 0; i < m; ++i) {
      parents[i] = pop[members[j][i]];
      f[i] = fitness[members[j][i]];
    }
    const uint64_t island_seed = Rng::stream(seed, 0, j, Purpose::Island).next();
    BreedStats st;
    std::vector<Controller> children = breed_from(island_seed, generation, parents, f, ops, one, &st);
    for (size_t i = 0; i < m; ++i) {
      out[j * m + i] = std::move(children[i]);
      Origin o = st.origins[i];
      for (int64_t& p : o.parents)
        if (p >= 0) p = static_cast<int64_t>(members[j][static_cast<size_t>(p)]);
      total.origins[j * m + i] = o;
    }
    total.crossovers += st.crossovers;
    total.reproductions += st.reproductions;
    total.mutations += st.mutations;
    total.oversize_koza += st.oversize_koza;
    total.oversize_regenerated += st.oversize_regenerated;
  }
  if (stats) *stats = std::move(total);
  return out;
}

}  // namespace

std::vector<Controller> breed(uint64_t seed, uint64_t generation, const std::vector<Controller>& pop,
                              const std::vector<double>& fitness, const OperatorSet& ops, const BreedOptions& opt,
                              BreedStats* stats) {
  std::vector<const Controller*> view(pop.size());
  for (size_t i = 0; i < pop.size(); ++i) view[i] = &pop[i];
  return breed_from(seed, generation, view, fitness, ops, opt, stats);
}

std::vector<Controller> breed_from(uint64_t seed, uint64_t generation, const std::vector<const Controller*>& pop,
                              const std::vector<double>& fitness, const OperatorSet& ops, const BreedOptions& opt,
                              BreedStats* stats) {
  validate(pop, fitness, opt);
  if (opt.islands > 1) return breed_islands(seed, generation, pop, fitness, ops, opt, stats);
  const size_t n = pop.size();
  std::vector<Controller> out(n);
  BreedStats st;
  st.origins.resize(n);

  // Elites: best first, ties by lower index; NaN and -inf are never elite.
  std::vector<size_t> order;
  for (size_t i = 0; i < n; ++i)
    if (elite_eligible(fitness[i])) order.push_back(i);
  std::stable_sort(order.begin(), order.end(), [&](size_t x, size_t y) { return fitter(fitness[x], fitness[y]); });
  const size_t elites = std::min(order.size(), static_cast<size_t>(opt.elitism));
  for (size_t e = 0; e < elites; ++e) {
    out[e] = *pop[order[e]];
    st.origins[e].op = BreedOp::Elite;
    st.origins[e].parents[0] = static_cast<int64_t>(order[e]);
  }

  // Under mirror the left twins are copied, never varied: the run loop rewrites them.
  const std::vector<unsigned char> varied = opt.mirror ? mirror_varied_dofs(pop.front()->dofs) : std::vector<unsigned char>();
  for (size_t slot = elites; slot < n; slot += 2)
    breed_unit(seed, generation, slot, std::min<size_t>(2, n - slot), pop, fitness, ops, opt, out, st,
               opt.mirror ? &varied : nullptr);
  if (stats) *stats = std::move(st);
  return out;
}

Controller breed_child(uint64_t seed, uint64_t t, const std::vector<const Controller*>& pop,
                       const std::vector<double>& fitness, const OperatorSet& ops, const BreedOptions& opt,
                       Origin* origin) {
  BreedOptions one = opt;
  one.elitism = 0;
  one.islands = 1;
  // breed()'s checks, but one controller's DOF names only: a child is bred per evaluation, and
  // comparing every individual's names each time was most of its cost. The others must have as
  // many DOFs and genomes (what breeding indexes); a wrong name gives a child the task refuses.
  if (pop.empty()) throw UsageError("breed: empty population");
  if (fitness.size() != pop.size())
    throw UsageError("breed: " + std::to_string(fitness.size()) + " fitness values for " + std::to_string(pop.size()) +
                     " individuals");
  try {
    validate(one);
  } catch (const UsageError& e) {
    throw UsageError(std::string("breed: ") + e.what());
  }
  validate(std::vector<const Controller*>{pop.front()}, std::vector<double>{fitness.front()}, one);
  const size_t dofs = pop.front()->dofs.size();
  for (const Controller* p : pop) {
    if (!p) throw UsageError("breed: null individual");
    if (p->dofs.size() != dofs || p->genomes.size() != dofs)
      throw UsageError("breed: individuals have different DOF lists");
    for (const Genome& g : p->genomes)
      if (g.nodes.empty()) throw UsageError("breed: empty genome");
  }
  const uint64_t base = Rng::stream(seed, 0, 0, Purpose::Steady).next();
  std::vector<Controller> out(1);
  BreedStats st;
  st.origins.resize(1);
  // Under mirror (which evolve does not combine with the steady state) the left twins are copied.
  const std::vector<unsigned char> varied = one.mirror ? mirror_varied_dofs(pop.front()->dofs) : std::vector<unsigned char>();
  breed_unit(base, t, 0, 1, pop, fitness, ops, one, out, st, one.mirror ? &varied : nullptr);
  if (origin) *origin = st.origins[0];
  return std::move(out[0]);
}

size_t steady_replacement(const std::vector<double>& fitness, double f) {
  if (fitness.empty()) throw UsageError("steady_replacement: no fitness values");
  size_t worst = fitness.size() - 1;
  for (size_t i = fitness.size() - 1; i-- > 0;)
    if (fitter(fitness[worst], fitness[i])) worst = i;
  if (std::isnan(f) || fitter(fitness[worst], f)) return static_cast<size_t>(-1);
  return worst;
}

}  // namespace evo
