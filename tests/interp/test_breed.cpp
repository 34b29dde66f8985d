// Breeding: selection, elitism, the NaN rule, limits and oversize policies, stream keys.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "interp/interp.hpp"

using namespace evo;

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

/// The DOFs of the test creature.
const std::vector<std::string> kDofs = {"left-elbow", "right-elbow", "neck"};

/// Thesis operators over one input slot per DOF.
OperatorSet test_ops() { return thesis_operators({"in-left-elbow", "in-right-elbow", "in-neck"}); }

/// A population of `n` random controllers within `limits`.
std::vector<Controller> population(size_t n, const OperatorSet& ops, const Limits& limits, uint64_t seed = 1) {
  std::vector<Controller> pop;
  for (size_t i = 0; i < n; ++i) {
    Rng rng = Rng::stream(seed, 0, i, Purpose::Init);
    pop.push_back(random_controller(rng, kDofs, ops, limits, i));
  }
  return pop;
}

/// Fitness values 0, 1, ..., n-1 shuffled deterministically: a stride of 13, a permutation
/// for every n that 13 does not divide.
std::vector<double> spread_fitness(size_t n) {
  REQUIRE(n % 13 != 0);
  std::vector<double> f(n);
  for (size_t i = 0; i < n; ++i) f[i] = static_cast<double>((i * 13 + 3) % n);
  return f;
}

/// True if every genome of every controller satisfies `limits`.
bool all_admitted(const std::vector<Controller>& pop, const Limits& limits) {
  for (const Controller& c : pop)
    for (const Genome& g : c.genomes)
      if (!limits.admits(g)) return false;
  return true;
}

}  // namespace

TEST_CASE("best_index ranks NaN below everything, ties to the lower index", "[breed][selection]") {
  CHECK(best_index({1.0, 3.0, 2.0}) == 1);
  CHECK(best_index({kNaN, -1.0, -1.0}) == 1);
  CHECK(best_index({kNaN, -kInf}) == 1);
  CHECK(best_index({-kInf, kNaN}) == 0);
  CHECK(best_index({kNaN, kNaN}) == 0);
  CHECK(best_index({2.0, kInf, kNaN}) == 1);
  CHECK(best_index({5.0, 5.0}) == 0);
  CHECK_THROWS_AS(best_index({}), UsageError);
}

TEST_CASE("tournament of the whole population always picks the best", "[breed][selection]") {
  const std::vector<double> f = {3.0, -2.0, 9.0, kNaN, 9.0, 1.0};
  for (uint64_t s = 0; s < 200; ++s) {
    Rng rng(s);
    REQUIRE(tournament_select(rng, f, 6) == 2);
    REQUIRE(tournament_select(rng, f, 100) == 2);
  }
  // A large but partial tournament (the Fisher-Yates path) picks the best most of the time.
  std::vector<double> big(40);
  for (size_t i = 0; i < big.size(); ++i) big[i] = static_cast<double>(i);
  int top = 0;
  for (uint64_t s = 0; s < 1000; ++s) {
    Rng rng(s);
    const size_t w = tournament_select(rng, big, 39);
    REQUIRE(w >= 38);  // 39 distinct of 40: only the best can be missing
    top += w == 39 ? 1 : 0;
  }
  CHECK(top > 950);  // 39/40 expected
}

TEST_CASE("tournaments draw distinct contestants uniformly", "[breed][selection]") {
  const std::vector<double> f = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19};
  std::vector<int> wins(f.size(), 0);
  const int trials = 20000;
  for (int s = 0; s < trials; ++s) {
    Rng rng(static_cast<uint64_t>(s));
    ++wins[tournament_select(rng, f, 2)];
  }
  // Size 2 without replacement: individual i wins with probability i / C(20, 2) = i / 190.
  CHECK(wins[0] == 0);
  for (size_t i = 1; i < f.size(); ++i) {
    INFO("individual " << i);
    const double expected = trials * static_cast<double>(i) / 190.0;
    CHECK(std::abs(wins[i] - expected) < 0.2 * expected + 40);
  }
  Rng rng(0);
  CHECK_THROWS_AS(tournament_select(rng, f, 0), UsageError);
  CHECK_THROWS_AS(tournament_select(rng, {}, 2), UsageError);
}

TEST_CASE("NaN never wins a tournament or the roulette against a finite value", "[breed][nan]") {
  std::vector<double> f(12, -1.0);
  f[0] = kNaN;
  for (uint64_t s = 0; s < 2000; ++s) {
    Rng rng(s);
    const int size = 2 + static_cast<int>(s % 11);
    REQUIRE(tournament_select(rng, f, size) != 0);
    REQUIRE(roulette_select(rng, f) != 0);
  }
  // A size-1 tournament has no opponent, so there NaN can be drawn; that is the only way.
  int drawn = 0;
  for (uint64_t s = 0; s < 1200; ++s) {
    Rng rng(s);
    drawn += tournament_select(rng, f, 1) == 0 ? 1 : 0;
  }
  CHECK(drawn > 50);
  CHECK(drawn < 150);
}

TEST_CASE("roulette picks in proportion to fitness", "[breed][selection]") {
  const std::vector<double> f = {1.0, 2.0, 3.0, 4.0};
  std::vector<int> hits(4, 0);
  const int trials = 20000;
  for (int s = 0; s < trials; ++s) {
    Rng rng(static_cast<uint64_t>(s));
    ++hits[roulette_select(rng, f)];
  }
  for (size_t i = 0; i < 4; ++i) {
    INFO("individual " << i);
    CHECK(std::abs(hits[i] / static_cast<double>(trials) - (i + 1) / 10.0) < 0.02);
  }
  // Negative fitness is shifted so the worst has weight 0: {-1, 0, 1} -> {0, 1, 2}.
  std::vector<int> shifted(3, 0);
  for (int s = 0; s < 6000; ++s) {
    Rng rng(static_cast<uint64_t>(s));
    ++shifted[roulette_select(rng, {-1.0, 0.0, 1.0})];
  }
  CHECK(shifted[0] == 0);
  CHECK(std::abs(shifted[2] / 6000.0 - 2.0 / 3.0) < 0.03);
  // Nothing to weigh: uniform over the finite ones; +inf takes the whole wheel.
  for (uint64_t s = 0; s < 200; ++s) {
    Rng rng(s);
    REQUIRE(roulette_select(rng, {kNaN, 2.0, 2.0, -kInf}) != 0);
    REQUIRE(roulette_select(rng, {kNaN, 2.0, 2.0, -kInf}) != 3);
    REQUIRE(roulette_select(rng, {1.0, kInf, 5.0}) == 1);
  }
}

TEST_CASE("breed keeps the population size and the elites", "[breed][elitism]") {
  const OperatorSet ops = test_ops();
  BreedOptions opt;
  for (size_t n : {size_t{1}, size_t{2}, size_t{7}, size_t{20}}) {
    const auto pop = population(n, ops, opt.limits);
    const auto f = spread_fitness(n);
    for (int elitism : {0, 1, 3}) {
      if (static_cast<size_t>(elitism) > n) continue;
      opt.elitism = elitism;
      const auto next = breed(42, 1, pop, f, ops, opt);
      REQUIRE(next.size() == n);
      for (const Controller& c : next) REQUIRE(c.dofs == kDofs);
      // Elites in rank order: fitness n-1, n-2, ... sit in the first slots, unchanged.
      for (int e = 0; e < elitism; ++e) {
        const double want = static_cast<double>(n - 1 - static_cast<size_t>(e));
        const size_t idx = static_cast<size_t>(std::find(f.begin(), f.end(), want) - f.begin());
        REQUIRE(next[static_cast<size_t>(e)] == pop[idx]);
      }
    }
  }
}

TEST_CASE("elitism breaks ties by lower index and never picks NaN or -inf", "[breed][elitism][nan]") {
  const OperatorSet ops = test_ops();
  const auto pop = population(6, ops, Limits{});
  BreedOptions opt;
  opt.elitism = 2;
  auto next = breed(1, 1, pop, {1.0, 5.0, 2.0, 5.0, kNaN, 0.0}, ops, opt);
  CHECK(next[0] == pop[1]);
  CHECK(next[1] == pop[3]);

  // One NaN, all others -1: the NaN individual is never an elite.
  std::vector<double> f(6, -1.0);
  f[0] = kNaN;
  opt.elitism = 1;
  next = breed(1, 1, pop, f, ops, opt);
  CHECK(next[0] == pop[1]);
  opt.elitism = 6;  // only the five finite individuals qualify; the last slot is bred
  next = breed(1, 1, pop, f, ops, opt);
  for (size_t i = 0; i < 5; ++i) CHECK(next[i] == pop[i + 1]);

  // -inf and NaN are never elite even when nothing else is left.
  opt.elitism = 2;
  next = breed(3, 1, pop, {-kInf, kNaN, -kInf, kNaN, 7.0, -kInf}, ops, opt);
  CHECK(next[0] == pop[4]);
  BreedStats st;
  opt.crossover_rate = 0.0;
  opt.mutation_rate = 0.0;
  breed(3, 1, pop, {-kInf, kNaN, -kInf, kNaN, 7.0, -kInf}, ops, opt, &st);
  CHECK(st.reproductions == 5);  // one elite, five bred slots
}

TEST_CASE("breed is a pure function of (seed, generation)", "[breed][determinism]") {
  const OperatorSet ops = test_ops();
  BreedOptions opt;
  opt.mutation_rate = 0.3;
  const auto pop = population(30, ops, opt.limits);
  const auto f = spread_fitness(30);
  const auto a = breed(9, 4, pop, f, ops, opt);
  breed(123, 77, pop, f, ops, opt);  // no hidden state carries over between calls
  CHECK(a == breed(9, 4, pop, f, ops, opt));
  CHECK(a != breed(9, 5, pop, f, ops, opt));
  CHECK(a != breed(10, 4, pop, f, ops, opt));
}

TEST_CASE("breed statistics count crossovers, reproductions and mutations", "[breed][stats]") {
  const OperatorSet ops = test_ops();
  BreedOptions opt;
  opt.elitism = 2;
  const auto pop = population(11, ops, opt.limits);
  const auto f = spread_fitness(11);
  BreedStats st;
  opt.crossover_rate = 1.0;
  opt.mutation_rate = 0.0;
  breed(5, 1, pop, f, ops, opt, &st);
  CHECK(st.crossovers == 5);  // 9 bred slots: four pairs and a single
  CHECK(st.reproductions == 0);
  CHECK(st.mutations == 0);

  opt.crossover_rate = 0.0;
  opt.mutation_rate = 1.0;
  breed(5, 1, pop, f, ops, opt, &st);
  CHECK(st.crossovers == 0);
  CHECK(st.reproductions == 9);
  CHECK(st.mutations == 9 * kDofs.size());

  // Reproduction alone, no mutation: every child is a copy of an individual.
  opt.mutation_rate = 0.0;
  const auto copies = breed(5, 1, pop, f, ops, opt, &st);
  for (const Controller& c : copies) CHECK(std::find(pop.begin(), pop.end(), c) != pop.end());
  // ... and with a whole-population tournament, a copy of the best.
  // (The two elites are the best and the second best.)
  opt.tournament = 11;
  const auto best = breed(5, 1, pop, f, ops, opt);
  for (size_t i = 0; i < best.size(); ++i) CHECK((best[i] == pop[best_index(f)]) == (i != 1));
}

TEST_CASE("limits hold after breeding under every oversize policy", "[breed][limits]") {
  const OperatorSet ops = test_ops();
  BreedOptions opt;
  opt.limits = Limits{LimitType::Size, 20, 0.1};  // bound 22
  opt.mutation_rate = 0.5;
  opt.tournament = 3;
  opt.init_min = 2;
  opt.init_max = 4;
  REQUIRE(opt.limits.bound() == 22);
  const auto start = population(40, ops, opt.limits);
  REQUIRE(all_admitted(start, opt.limits));

  auto run = [&](OversizePolicy policy) {
    opt.oversize = policy;
    BreedStats total;
    auto pop = start;
    for (uint64_t gen = 1; gen <= 8; ++gen) {
      std::vector<double> f(pop.size());
      for (size_t i = 0; i < pop.size(); ++i) f[i] = static_cast<double>(pop[i].genomes[0].size());  // reward bloat
      BreedStats st;
      pop = breed(17, gen, pop, f, ops, opt, &st);
      REQUIRE(pop.size() == start.size());
      REQUIRE(all_admitted(pop, opt.limits));
      total.oversize_koza += st.oversize_koza;
      total.oversize_regenerated += st.oversize_regenerated;
    }
    return total;
  };
  const BreedStats koza = run(OversizePolicy::Koza);
  CHECK(koza.oversize_koza > 0);
  CHECK(koza.oversize_regenerated == 0);
  const BreedStats regen = run(OversizePolicy::Regenerate);
  CHECK(regen.oversize_koza == 0);
  CHECK(regen.oversize_regenerated > 0);
  const BreedStats mixed = run(OversizePolicy::Mixed);
  CHECK(mixed.oversize_koza > 0);
  CHECK(mixed.oversize_regenerated > 0);

  // The same under a depth limit.
  opt.limits = Limits{LimitType::Depth, 4, 0.1};  // bound 4
  auto pop = population(30, ops, opt.limits);
  REQUIRE(all_admitted(pop, opt.limits));
  opt.oversize = OversizePolicy::Mixed;
  BreedStats st;
  for (uint64_t gen = 1; gen <= 5; ++gen) {
    pop = breed(2, gen, pop, spread_fitness(30), ops, opt, &st);
    REQUIRE(all_admitted(pop, opt.limits));
  }
}

TEST_CASE("Koza's policy restores the parent's genome for the oversized DOF", "[breed][limits]") {
  // Identical parents of single constant nodes 0.5 (a value no random draw gives), a limit
  // of one node, reproduction and subtree mutation of every DOF: a grown replacement that
  // breaks the limit is undone to the parent's genome (Koza) or replaced by a fresh one.
  const OperatorSet ops = test_ops();
  BreedOptions opt;
  opt.limits = Limits{LimitType::Size, 1, 0.1};  // bound 1
  opt.crossover_rate = 0.0;
  opt.mutation_rate = 1.0;
  opt.subtree_mutation_share = 1.0;
  opt.elitism = 0;
  const Genome marker = constant_genome(0.5);
  Controller parent;
  parent.dofs = kDofs;
  parent.genomes.assign(kDofs.size(), marker);
  const std::vector<Controller> pop(30, parent);
  auto count_marker = [&](const std::vector<Controller>& next) {
    size_t n = 0;
    for (const Controller& c : next)
      for (const Genome& g : c.genomes) {
        REQUIRE(g.size() == 1);
        n += g == marker ? 1 : 0;
      }
    return n;
  };
  BreedStats st;
  opt.oversize = OversizePolicy::Koza;
  auto next = breed(4, 1, pop, std::vector<double>(30, 1.0), ops, opt, &st);
  CHECK(st.mutations == 90);
  CHECK(st.oversize_koza > 20);
  CHECK(st.oversize_regenerated == 0);
  CHECK(count_marker(next) == st.oversize_koza);
  opt.oversize = OversizePolicy::Regenerate;
  next = breed(4, 1, pop, std::vector<double>(30, 1.0), ops, opt, &st);
  CHECK(st.oversize_regenerated > 20);
  CHECK(st.oversize_koza == 0);
  CHECK(count_marker(next) == 0);
}

TEST_CASE("homologous crossover never moves a genome between DOFs", "[breed][homology]") {
  // DOF d's genomes use only input slot d and no constants, so a genome (or any part of
  // one) that changed DOF would show a foreign slot.
  OperatorSet ops = test_ops();
  ops.const_share = 0.0;
  BreedOptions opt;
  opt.crossover_rate = 1.0;
  opt.mutation_rate = 0.0;
  opt.oversize = OversizePolicy::Koza;
  opt.tournament = 3;
  std::vector<Controller> pop;
  for (size_t i = 0; i < 24; ++i) {
    Controller c;
    c.dofs = kDofs;
    for (size_t d = 0; d < kDofs.size(); ++d) {
      OperatorSet own = ops;
      own.inputs = {ops.inputs[d]};
      Rng rng = Rng::stream(1, 0, i * 10 + d, Purpose::Init);
      Genome g = fresh_genome(rng, own, opt.limits, 2, 5, i);
      for (Node& n : g.nodes)
        if (n.kind == NodeKind::Input) n.slot = static_cast<uint16_t>(d);
      c.genomes.push_back(std::move(g));
    }
    pop.push_back(std::move(c));
  }
  size_t changed = 0;
  for (uint64_t gen = 1; gen <= 5; ++gen) {
    const auto next = breed(8, gen, pop, spread_fitness(pop.size()), ops, opt);
    for (const Controller& c : next)
      for (size_t d = 0; d < kDofs.size(); ++d)
        for (const Node& n : c.genomes[d].nodes) {
          REQUIRE(n.kind != NodeKind::Const);
          if (n.kind == NodeKind::Input) REQUIRE(n.slot == d);
        }
    for (size_t i = 0; i < next.size(); ++i) changed += std::find(pop.begin(), pop.end(), next[i]) == pop.end();
    pop = next;
  }
  CHECK(changed > 50);  // crossover really produced new controllers
}

TEST_CASE("breed validates its inputs", "[breed][validation]") {
  const OperatorSet ops = test_ops();
  const auto pop = population(4, ops, Limits{});
  const std::vector<double> f = {1, 2, 3, 4};
  BreedOptions opt;
  CHECK_THROWS_AS(breed(1, 1, {}, {}, ops, opt), UsageError);
  CHECK_THROWS_AS(breed(1, 1, pop, {1, 2, 3}, ops, opt), UsageError);
  auto bad = [&](auto edit) {
    BreedOptions o;
    edit(o);
    return breed(1, 1, pop, f, ops, o);
  };
  CHECK_THROWS_AS(bad([](BreedOptions& o) { o.tournament = 0; }), UsageError);
  CHECK_THROWS_AS(bad([](BreedOptions& o) { o.crossover_rate = 1.1; }), UsageError);
  CHECK_THROWS_AS(bad([](BreedOptions& o) { o.mutation_rate = -0.1; }), UsageError);
  CHECK_THROWS_AS(bad([](BreedOptions& o) { o.subtree_mutation_share = kNaN; }), UsageError);
  CHECK_THROWS_AS(bad([](BreedOptions& o) { o.regenerate_share = 2.0; }), UsageError);
  CHECK_THROWS_AS(bad([](BreedOptions& o) { o.elitism = -1; }), UsageError);
  CHECK_THROWS_AS(bad([](BreedOptions& o) { o.elitism = 5; }), UsageError);
  CHECK_THROWS_AS(bad([](BreedOptions& o) { o.init_min = 4; o.init_max = 3; }), UsageError);
  CHECK_THROWS_AS(bad([](BreedOptions& o) { o.crossover_dofs = -1; }), UsageError);
  CHECK_THROWS_AS(bad([](BreedOptions& o) { o.crossover_dofs = 4; }), UsageError);  // 3 DOFs
  CHECK_NOTHROW(bad([](BreedOptions& o) { o.crossover_dofs = 3; }));
  CHECK_NOTHROW(bad([](BreedOptions& o) { o.selection = Selection::Roulette; }));
  auto mixed = pop;
  mixed[2].dofs = {"other", "dofs", "here"};
  CHECK_THROWS_AS(breed(1, 1, mixed, f, ops, opt), UsageError);
}

TEST_CASE("a bred pair draws only from the stream of its first slot", "[breed][determinism]") {
  // Rebuild the unit at slots 3 and 4 by hand from Rng::stream(seed, generation, 3, Breed),
  // following the documented draw order: crossover coin, two selections, homologous
  // crossover, then each child's mutation.
  const OperatorSet ops = test_ops();
  BreedOptions opt;
  opt.elitism = 1;  // units start at slots 1, 3, 5, ...
  opt.tournament = 4;
  opt.mutation_rate = 0.3;
  opt.limits = Limits{LimitType::Size, 100000, 0.1};  // no oversize events
  const auto pop = population(12, ops, Limits{});
  const auto f = spread_fitness(12);
  bool crossed = false;
  for (uint64_t gen = 6; gen < 40 && !crossed; ++gen) {
    const auto bred = breed(21, gen, pop, f, ops, opt);
    Rng rng = Rng::stream(21, gen, 3, Purpose::Breed);
    if (!rng.chance(opt.crossover_rate)) continue;
    crossed = true;
    const size_t a = tournament_select(rng, f, opt.tournament);
    const size_t b = tournament_select(rng, f, opt.tournament);
    auto [c1, c2] = crossover(rng, pop[a], pop[b]);
    const Controller m1 = mutate(rng, c1, ops, opt.mutation_rate, opt.subtree_mutation_share, 15);
    const Controller m2 = mutate(rng, c2, ops, opt.mutation_rate, opt.subtree_mutation_share, 15);
    CHECK(bred[3] == m1);
    CHECK(bred[4] == m2);
  }
  CHECK(crossed);
}

TEST_CASE("fresh genomes with a deep ramp under a small size limit stay cheap and fit", "[breed][init]") {
  // Depth 50 full trees would hold 3^50 nodes: the ramp must be capped before building them.
  const OperatorSet ops = thesis_operators({"time", "(pos y root)"});
  Limits limits;
  limits.type = LimitType::Size;
  limits.max = 50;
  for (size_t i = 0; i < 40; ++i) {
    Rng rng = Rng::stream(5, 0, i, Purpose::Init);
    const Genome g = fresh_genome(rng, ops, limits, 12, 50, i);
    REQUIRE(g.size() <= 50);
    g.validate(ops);
  }
  // The default ramp (depths 2..6 under size 200) is not capped: full trees reach depth 6.
  limits.max = 200;
  int deepest = 0;
  for (size_t i = 0; i < 40; i += 2) {
    Rng rng = Rng::stream(5, 0, i, Purpose::Init);
    deepest = std::max(deepest, fresh_genome(rng, ops, limits, 2, 6, i).depth());
  }
  CHECK(deepest == 6);
}

TEST_CASE("breed_from over parents held elsewhere equals breed over a copy", "[breed][determinism]") {
  const OperatorSet ops = test_ops();
  auto pop = population(40, ops, Limits{});
  std::vector<double> f(pop.size());
  for (size_t i = 0; i < f.size(); ++i) f[i] = static_cast<double>((i * 7) % 11);
  BreedOptions opt;
  opt.elitism = 2;
  for (uint64_t g = 1; g <= 5; ++g) {
    std::vector<const Controller*> view;
    for (const auto& c : pop) view.push_back(&c);
    BreedStats a, b;
    const auto copied = breed(9, g, pop, f, ops, opt, &a);
    const auto viewed = breed_from(9, g, view, f, ops, opt, &b);
    REQUIRE(copied == viewed);
    CHECK(a.crossovers == b.crossovers);
    CHECK(a.mutations == b.mutations);
    CHECK(copied != pop);  // a real generation, not the parents handed back
    pop = copied;
  }
  std::vector<const Controller*> with_null = {&pop[0], nullptr};
  CHECK_THROWS_AS(breed_from(9, 1, with_null, {1, 2}, ops, opt), UsageError);
}

TEST_CASE("mutate on a controller given up equals mutate on a copy", "[breed][mutation]") {
  const OperatorSet ops = test_ops();
  const auto pop = population(30, ops, Limits{});
  size_t changed = 0;
  for (size_t i = 0; i < pop.size(); ++i) {
    Rng a = Rng::stream(5, 1, i, Purpose::Breed), b = Rng::stream(5, 1, i, Purpose::Breed);
    size_t ma = 0, mb = 0;
    const Controller copied = mutate(a, pop[i], ops, 0.5, 0.5, 15, &ma);
    Controller given = pop[i];
    const Controller moved = mutate(b, std::move(given), ops, 0.5, 0.5, 15, &mb);
    REQUIRE(copied == moved);
    CHECK(ma == mb);
    CHECK(a.next() == b.next());  // the same number of draws
    changed += copied != pop[i];
  }
  CHECK(changed > 5);  // rate 0.5 really mutates
}

TEST_CASE("breed reports each child's origin without changing any draw", "[breed][lineage]") {
  const OperatorSet ops = test_ops();
  BreedOptions opt;
  opt.elitism = 2;
  opt.mutation_rate = 0.3;
  opt.crossover_rate = 0.7;
  opt.limits = Limits{LimitType::Size, 12, 0.1};  // small: some children are oversized
  opt.init_max = 4;
  const auto pop = population(41, ops, Limits{LimitType::Size, 12, 0.0});
  const auto f = spread_fitness(41);
  BreedStats st;
  const auto with = breed(8, 3, pop, f, ops, opt, &st);
  CHECK(with == breed(8, 3, pop, f, ops, opt));  // the same children with or without stats
  REQUIRE(st.origins.size() == pop.size());

  // The elites: the best two, in order.
  CHECK(st.origins[0].op == BreedOp::Elite);
  CHECK(st.origins[0].parents[0] == static_cast<int64_t>(best_index(f)));
  CHECK(st.origins[1].op == BreedOp::Elite);
  CHECK(with[1] == pop[static_cast<size_t>(st.origins[1].parents[0])]);

  size_t crossovers = 0, reproductions = 0, mutations = 0, koza = 0, regenerated = 0;
  for (size_t i = 2; i < pop.size(); ++i) {
    const Origin& o = st.origins[i];
    mutations += o.point_mutations + o.subtree_mutations;
    koza += o.koza;
    regenerated += o.regenerated;
    if (o.op == BreedOp::Crossover) {
      ++crossovers;
      REQUIRE(o.parents[0] >= 0);
      REQUIRE(o.parents[1] >= 0);
      // a bred pair shares its parents, each child carrying the other's first parent second
      if ((i - 2) % 2 == 0 && i + 1 < pop.size()) {
        CHECK(st.origins[i + 1].op == BreedOp::Crossover);
        CHECK(st.origins[i + 1].parents[0] == o.parents[1]);
        CHECK(st.origins[i + 1].parents[1] == o.parents[0]);
      }
    } else {
      REQUIRE(o.op == BreedOp::Reproduction);
      ++reproductions;
      CHECK(o.parents[1] == -1);
      // an untouched reproduction is a copy of its parent
      if (o.point_mutations + o.subtree_mutations + o.koza + o.regenerated == 0)
        CHECK(with[i] == pop[static_cast<size_t>(o.parents[0])]);
    }
  }
  CHECK(mutations == st.mutations);
  CHECK(koza == st.oversize_koza);
  CHECK(regenerated == st.oversize_regenerated);
  CHECK(reproductions == st.reproductions);
  CHECK(crossovers > 0);
  CHECK(reproductions > 0);
  CHECK(mutations > 0);
}

TEST_CASE("KozaChild replaces the whole oversized child by a copy of its parent", "[breed][limits]") {
  // Parents whose DOF genomes are distinct constants (each within the limit of one node),
  // reproduction and subtree mutation of every DOF, a limit of one node: a child with any
  // genome grown past one node is a copy of its parent, every genome included (the genomes
  // that grew a single terminal are not oversized; the difference from per-genome Koza shows
  // with crossover below).
  const OperatorSet ops = test_ops();
  BreedOptions opt;
  opt.limits = Limits{LimitType::Size, 1, 0.1};
  opt.crossover_rate = 0.0;
  opt.mutation_rate = 1.0;
  opt.subtree_mutation_share = 1.0;
  opt.elitism = 0;
  opt.oversize = OversizePolicy::KozaChild;
  std::vector<Controller> pop;
  for (int i = 0; i < 10; ++i) {
    Controller c;
    c.dofs = kDofs;
    for (size_t d = 0; d < kDofs.size(); ++d) c.genomes.push_back(constant_genome(0.25 + i + 0.125 * d));
    pop.push_back(c);
  }
  BreedStats st;
  const auto next = breed(4, 1, pop, spread_fitness(10), ops, opt, &st);
  size_t copies = 0, koza = 0;
  for (size_t i = 0; i < next.size(); ++i) {
    const auto p = static_cast<size_t>(st.origins[i].parents[0]);
    koza += st.origins[i].koza;
    if (st.origins[i].koza == 0) continue;
    CHECK(next[i] == pop[p]);  // mutated genomes of the child that stayed within the limit are dropped too
    ++copies;
  }
  CHECK(copies >= 8);
  CHECK(koza == st.oversize_koza);
  CHECK(st.oversize_koza > 10);
  CHECK(st.oversize_regenerated == 0);
}

TEST_CASE("KozaChild discards a crossover child with one oversized genome whole; Koza keeps its other genomes",
          "[breed][limits]") {
  // Crossover of large parents under a tight size limit: many children have some genomes
  // within the limit and some over it. KozaChild children are then exact copies of the
  // parent they carry; per-genome Koza children mix crossed genomes with restored ones.
  const OperatorSet ops = test_ops();
  BreedOptions opt;
  opt.limits = Limits{LimitType::Size, 200, 0.1};
  const std::vector<Controller> pop = population(40, ops, opt.limits, 7);
  opt.limits = Limits{LimitType::Size, 30, 0.0};
  opt.crossover_rate = 1.0;
  opt.mutation_rate = 0.0;
  opt.elitism = 0;
  auto copies = [&](OversizePolicy policy) {
    opt.oversize = policy;
    BreedStats st;
    const auto next = breed(9, 3, pop, spread_fitness(40), ops, opt, &st);
    size_t parent_copies = 0, partial = 0;
    for (size_t i = 0; i < next.size(); ++i) {
      const Controller& carried = pop[static_cast<size_t>(st.origins[i].parents[0])];
      if (next[i] == carried) ++parent_copies;
      else if (st.origins[i].koza > 0) ++partial;
      if (policy == OversizePolicy::KozaChild && st.origins[i].koza > 0) CHECK(next[i] == carried);
    }
    return std::make_pair(parent_copies, partial);
  };
  const auto whole = copies(OversizePolicy::KozaChild);
  const auto per_genome = copies(OversizePolicy::Koza);
  CHECK(whole.first > per_genome.first);  // whole copies: the flooding of thesis 5.5
  CHECK(whole.second == 0);
  CHECK(per_genome.second > 0);
}

TEST_CASE("MutationScope::Child mutates one genome of a crossover child with the rate", "[breed][mutation]") {
  const OperatorSet ops = test_ops();
  BreedOptions opt;
  opt.mutation_rate = 1.0;
  opt.mutation_scope = MutationScope::Child;
  opt.elitism = 0;
  const std::vector<Controller> pop = population(60, ops, opt.limits, 3);
  BreedStats st;
  opt.crossover_rate = 1.0;
  breed(5, 1, pop, spread_fitness(60), ops, opt, &st);
  CHECK(st.mutations == 60);  // every child of crossover, one genome each
  for (const Origin& o : st.origins) CHECK(o.point_mutations + o.subtree_mutations == 1);
  opt.crossover_rate = 0.0;  // reproduction: copies stay copies
  const auto next = breed(5, 1, pop, spread_fitness(60), ops, opt, &st);
  CHECK(st.mutations == 0);
  for (size_t i = 0; i < next.size(); ++i) CHECK(next[i] == pop[static_cast<size_t>(st.origins[i].parents[0])]);
  // At rate 0.1 about a tenth of the crossover children mutate, against about 27% of them
  // (1 - 0.9^3) with the per-genome rate on these three DOFs.
  opt.crossover_rate = 1.0;
  opt.mutation_rate = 0.1;
  size_t mutated = 0;
  for (uint64_t g = 0; g < 20; ++g) {
    breed(5, g, pop, spread_fitness(60), ops, opt, &st);
    mutated += st.mutations;
  }
  CHECK(mutated > 1200 * 0.06);
  CHECK(mutated < 1200 * 0.14);
}

TEST_CASE("a buffer of the current size bounds a child by its parent's genome", "[breed][limits]") {
  Limits l{LimitType::Size, 200, 0.1};
  CHECK(l.bound() == 220);
  CHECK(l.bound(50) == 220);  // BufferOf::Limit ignores the current size
  l.buffer_of = BufferOf::Current;
  CHECK(l.bound(0) == 200);
  CHECK(l.bound(50) == 205);
  CHECK(l.bound(200) == 220);
  CHECK(l.bound(220) == 222);
  const Genome small = constant_genome(1.0);
  std::string text = "1";
  for (int i = 0; i < 101; ++i) text = "(+ 1 " + text + ")";
  const Genome g = read_genome(text, test_ops());  // 203 nodes
  REQUIRE(g.size() == 203);
  CHECK_FALSE(l.admits(g, small));  // a one-node parent: bound 200
  CHECK(l.admits(g, g));            // a parent of the same size S: bound 200 + S/10
  l.buffer_of = BufferOf::Limit;
  CHECK(l.admits(g, small));
}

TEST_CASE("crossover granularity: all DOFs by default, k drawn from the pair's stream", "[breed][crossover]") {
  const OperatorSet ops = test_ops();
  const auto pop = population(40, ops, Limits{});
  const auto f = spread_fitness(40);
  BreedOptions opt;
  // k = the DOF count is the default (0, every DOF): the same population, bit for bit.
  BreedOptions all = opt;
  all.crossover_dofs = static_cast<int>(kDofs.size());
  for (uint64_t gen = 1; gen <= 4; ++gen) REQUIRE(breed(5, gen, pop, f, ops, opt) == breed(5, gen, pop, f, ops, all));
  // k = 1: each crossover child differs from the parent it carries in at most one DOF genome
  // before mutation (mutation off), and the draws come from the unit's Breed stream only.
  BreedOptions one = opt;
  one.crossover_dofs = 1;
  one.mutation_rate = 0.0;
  one.crossover_point = CrossoverPoint::Uniform;
  one.limits = Limits{LimitType::Size, 100000, 0.1};  // no oversize events
  BreedStats st;
  const auto bred = breed(5, 2, pop, f, ops, one, &st);
  REQUIRE(bred == breed(5, 2, pop, f, ops, one));
  size_t crossed = 0;
  for (size_t i = 0; i < bred.size(); ++i) {
    const Origin& o = st.origins[i];
    if (o.op != BreedOp::Crossover) continue;
    const Controller& p = pop[static_cast<size_t>(o.parents[0])];
    size_t differ = 0;
    for (size_t d = 0; d < kDofs.size(); ++d) differ += bred[i].genomes[d] != p.genomes[d] ? 1 : 0;
    REQUIRE(differ <= 1);
    ++crossed;
  }
  CHECK(crossed > 20);
  // The unit at slot 3, rebuilt by hand: coin, two selections, then the k-DOF crossover.
  Rng rng = Rng::stream(5, 2, 3, Purpose::Breed);
  if (rng.chance(one.crossover_rate)) {
    const size_t a = tournament_select(rng, f, one.tournament);
    const size_t b = tournament_select(rng, f, one.tournament);
    auto [c1, c2] = crossover(rng, pop[a], pop[b], 1, CrossoverPoint::Uniform);
    CHECK(bred[3] == c1);
    CHECK(bred[4] == c2);
  }
}

// ---------------------------------------------------------------------------
// The island model (BreedOptions::islands; docs/evolution.md, "Islands")

TEST_CASE("islands: migration sources of each topology", "[breed][islands]") {
  using Sources = std::vector<std::vector<size_t>>;
  CHECK(migration_sources(1, 0, 4, Topology::Ring) == Sources{{3}, {0}, {1}, {2}});
  CHECK(migration_sources(1, 0, 3, Topology::Full) == Sources{{1, 2}, {0, 2}, {0, 1}});
  CHECK(migration_sources(1, 0, 1, Topology::Ring) == Sources{{}});
  // Random: a ring in a drawn order: one source each, never itself, every island sending once;
  // a pure function of (seed, generation), and not the same ring at every migration.
  std::set<Sources> seen;
  for (uint64_t g = 0; g < 20; ++g) {
    const Sources s = migration_sources(7, g, 5, Topology::Random);
    CHECK(s == migration_sources(7, g, 5, Topology::Random));
    std::set<size_t> senders;
    for (size_t j = 0; j < 5; ++j) {
      REQUIRE(s[j].size() == 1);
      CHECK(s[j][0] != j);
      senders.insert(s[j][0]);
    }
    CHECK(senders.size() == 5);
    seen.insert(s);
  }
  CHECK(seen.size() > 3);
}

TEST_CASE("islands: each island bred apart from a seed of its own, without migration", "[breed][islands]") {
  const OperatorSet ops = test_ops();
  const Limits limits{LimitType::Size, 60, 0.1};
  const auto pop = population(24, ops, limits);
  const auto f = spread_fitness(24);
  BreedOptions opt;
  opt.limits = limits;
  opt.tournament = 3;
  opt.elitism = 1;
  opt.islands = 3;
  opt.migrants = 2;
  opt.migration_every = 4;  // generation 1: 2 is not a multiple of 4, no migration
  BreedStats st;
  const auto bred = breed(9, 1, pop, f, ops, opt, &st);
  REQUIRE(bred == breed(9, 1, pop, f, ops, opt));
  REQUIRE(bred.size() == 24);
  BreedOptions one = opt;
  one.islands = 1;
  for (size_t j = 0; j < 3; ++j) {
    const std::vector<Controller> island(pop.begin() + static_cast<std::ptrdiff_t>(j * 8),
                                         pop.begin() + static_cast<std::ptrdiff_t>(j * 8 + 8));
    const std::vector<double> fi(f.begin() + static_cast<std::ptrdiff_t>(j * 8),
                                 f.begin() + static_cast<std::ptrdiff_t>(j * 8 + 8));
    BreedStats sj;
    const auto alone = breed(Rng::stream(9, 0, j, Purpose::Island).next(), 1, island, fi, ops, one, &sj);
    for (size_t i = 0; i < 8; ++i) {
      CHECK(bred[j * 8 + i] == alone[i]);
      for (int p = 0; p < 2; ++p) {
        const int64_t local = sj.origins[i].parents[p];
        CHECK(st.origins[j * 8 + i].parents[p] == (local < 0 ? -1 : local + static_cast<int64_t>(j * 8)));
      }
    }
  }
  // islands 1 is the single population, whatever the migration settings
  BreedOptions single = opt;
  single.islands = 1;
  BreedOptions plain;
  plain.limits = limits;
  plain.tournament = 3;
  CHECK(breed(9, 1, pop, f, ops, single) == breed(9, 1, pop, f, ops, plain));
}

TEST_CASE("islands: migration copies each source's best over the destination's worst", "[breed][islands]") {
  const OperatorSet ops = test_ops();
  const Limits limits{LimitType::Size, 60, 0.1};
  const auto pop = population(12, ops, limits, 3);
  // island 0: slots 0-5, fitness 0..5 (best slot 5); island 1: slots 6-11, fitness 10..15 (best 11, 10).
  std::vector<double> f = {0, 1, 2, 3, 4, 5, 10, 11, 12, 13, 14, 15};
  f[1] = -kInf;  // island 0's worst slots: 1 (-inf), then 0
  BreedOptions opt;
  opt.limits = limits;
  opt.islands = 2;
  opt.migrants = 2;
  opt.migration_every = 3;
  opt.elitism = 6;  // every child an elite: each island's parents, best first
  BreedStats st;
  const auto bred = breed(4, 2, pop, f, ops, opt, &st);  // 2 + 1 = 3: a migration
  // Island 0 (receiving from island 1, ring): 11, 10, then its own 5, 4, 3, 2 (0 and 1 replaced).
  const std::vector<int64_t> want0 = {11, 10, 5, 4, 3, 2};
  // Island 1 (receiving from island 0): its own 11..8 then island 0's 5 and 4 over its 6 and 7.
  const std::vector<int64_t> want1 = {11, 10, 9, 8, 5, 4};
  for (size_t i = 0; i < 6; ++i) {
    CHECK(st.origins[i].op == BreedOp::Elite);
    CHECK(st.origins[i].parents[0] == want0[i]);
    CHECK(bred[i] == pop[static_cast<size_t>(want0[i])]);
    CHECK(st.origins[6 + i].parents[0] == want1[i]);
    CHECK(bred[6 + i] == pop[static_cast<size_t>(want1[i])]);
  }
  // The generation before (1 + 1 = 2): no migration.
  BreedStats before;
  breed(4, 1, pop, f, ops, opt, &before);
  for (size_t i = 0; i < 12; ++i) CHECK(before.origins[i].parents[0] / 6 == static_cast<int64_t>(i / 6));
  // Full topology over three islands: the best 2 of the two others together.
  const auto pop3 = population(9, ops, limits, 5);
  const std::vector<double> f3 = {0, 1, 2, 30, 31, 32, 20, 21, 22};
  BreedOptions full = opt;
  full.islands = 3;
  full.elitism = 3;
  full.migrants = 2;
  full.topology = Topology::Full;
  BreedStats s3;
  breed(4, 2, pop3, f3, ops, full, &s3);
  CHECK(std::vector<int64_t>{s3.origins[0].parents[0], s3.origins[1].parents[0], s3.origins[2].parents[0]} ==
        std::vector<int64_t>{5, 4, 2});  // island 0: 5 and 4 from island 1 over its 0 and 1
  CHECK(std::vector<int64_t>{s3.origins[6].parents[0], s3.origins[7].parents[0], s3.origins[8].parents[0]} ==
        std::vector<int64_t>{5, 4, 8});  // island 2: 5 and 4 from island 1 over its 6 and 7
}

TEST_CASE("islands: bad settings are refused with what is accepted", "[breed][islands][faults]") {
  const OperatorSet ops = test_ops();
  const Limits limits{LimitType::Size, 60, 0.1};
  const auto pop = population(12, ops, limits);
  const auto f = spread_fitness(12);
  auto message = [&](const BreedOptions& o) -> std::string {
    try {
      breed(1, 0, pop, f, ops, o);
    } catch (const UsageError& e) {
      return e.what();
    }
    return "";
  };
  BreedOptions o;
  o.limits = limits;
  o.islands = 0;
  CHECK(message(o) == "breed: islands must be in [1, 1048576]");
  o.islands = 5;
  CHECK(message(o) == "breed: the population (12) must be a multiple of islands (5)");
  o.islands = 4;
  o.migrants = 4;
  CHECK(message(o) == "breed: migrants (4) must be at most the island population (3)");
  o.migrants = 3;
  o.elitism = 4;
  CHECK(message(o) == "breed: elitism (4) must be at most the island population (3)");
  o.elitism = 1;
  o.migration_every = 0;
  CHECK(message(o) == "breed: migration-every must be in [1, 1048576]");
  o.migration_every = 1;
  CHECK(message(o).empty());
}

TEST_CASE("steady state: breed_child is a pure function of (seed, t, population, fitness, options)", "[breed][steady]") {
  const OperatorSet ops = test_ops();
  Limits limits;
  limits.max = 30;
  const std::vector<Controller> pop = population(20, ops, limits);
  std::vector<const Controller*> view;
  for (const Controller& c : pop) view.push_back(&c);
  const std::vector<double> f = spread_fitness(20);
  BreedOptions opt;
  opt.limits = limits;
  opt.tournament = 3;
  opt.elitism = 5;  // ignored: a steady-state child is never an elite
  const Controller a = breed_child(4, 17, view, f, ops, opt);
  CHECK(a == breed_child(4, 17, view, f, ops, opt));
  std::set<uint64_t> distinct;
  for (uint64_t t = 0; t < 30; ++t) distinct.insert(hash(breed_child(4, t, view, f, ops, opt)));
  CHECK(distinct.size() > 20);  // children of other t differ (a few reproductions may repeat a parent)
  CHECK_FALSE(a == breed_child(5, 17, view, f, ops, opt));
  // Not a stream of generational breeding: child t is not slot 0's child of generation t.
  BreedOptions no_elite = opt;
  no_elite.elitism = 0;
  CHECK_FALSE(a == breed(4, 17, pop, f, ops, no_elite)[0]);
  Origin o;
  breed_child(4, 17, view, f, ops, opt, &o);
  CHECK(o.op != BreedOp::Elite);
  CHECK(o.parents[0] >= 0);
  CHECK_THROWS_AS(breed_child(4, 0, view, std::vector<double>(19, 0.0), ops, opt), UsageError);
}

TEST_CASE("steady state: a child replaces the worst unless it is worse", "[breed][steady]") {
  CHECK(steady_replacement({3.0, 1.0, 2.0}, 1.5) == 1);
  CHECK(steady_replacement({3.0, 1.0, 2.0}, 1.0) == 1);  // equal to the worst: enters
  CHECK(steady_replacement({3.0, 1.0, 2.0}, 0.5) == static_cast<size_t>(-1));
  CHECK(steady_replacement({1.0, 3.0, 1.0}, 2.0) == 2);  // ties: the higher slot
  CHECK(steady_replacement({1.0, kNaN, -kInf}, -kInf) == 1);  // NaN is the worst
  CHECK(steady_replacement({1.0, -kInf, 2.0}, -kInf) == 1);
  CHECK(steady_replacement({1.0, 2.0}, kNaN) == static_cast<size_t>(-1));  // a NaN child never enters
  CHECK_THROWS_AS(steady_replacement({}, 1.0), UsageError);
}
