// Breeding under BreedOptions::mirror: the left twins are never varied (docs/evolution.md,
// "Mirror symmetry"; the run loop rewrites them, scheme/evomotion/mirror.scm).
#include <catch2/catch.hpp>

#include <set>
#include <string>
#include <vector>

#include "interp/interp.hpp"

using namespace evo;

namespace {

const std::vector<std::string> kDofs = {"left_hip-x", "right_hip-x", "chest-x", "left_knee-x", "right_knee-x"};

OperatorSet ops() { return thesis_operators({"(stance)", "(pitch root)"}); }

std::vector<Controller> population(size_t n, const OperatorSet& o, const Limits& limits) {
  std::vector<Controller> pop;
  for (size_t i = 0; i < n; ++i) {
    Rng rng = Rng::stream(7, 0, i, Purpose::Init);
    pop.push_back(random_controller(rng, kDofs, o, limits, i));
  }
  return pop;
}

}  // namespace

TEST_CASE("mirror_varied_dofs flags each left DOF that has a right twin", "[breed][mirror]") {
  CHECK(mirror_varied_dofs(kDofs) == std::vector<unsigned char>{0, 1, 1, 0, 1});
  // A left DOF without its twin is varied; none at all is an error.
  CHECK(mirror_varied_dofs({"left-arm", "right-arm", "left-foot"}) == std::vector<unsigned char>{0, 1, 1});
  CHECK_THROWS_WITH(mirror_varied_dofs({"left-foot", "neck"}), Catch::Contains("no DOF name holds \"left\""));
}

TEST_CASE("breed under mirror copies the left twins from the first parent and varies the rest", "[breed][mirror]") {
  const OperatorSet o = ops();
  Limits limits;
  limits.max = 40;
  const std::vector<Controller> pop = population(60, o, limits);
  std::vector<double> fitness(pop.size());
  for (size_t i = 0; i < pop.size(); ++i) fitness[i] = static_cast<double>((i * 7) % pop.size());
  std::set<uint64_t> left_parents[2];
  for (const Controller& c : pop) {
    left_parents[0].insert(hash(c.genomes[0]));
    left_parents[1].insert(hash(c.genomes[3]));
  }
  BreedOptions opt;
  opt.mirror = true;
  opt.mutation_rate = 1.0;  // every varied genome mutated
  opt.crossover_dofs = 1;
  opt.limits = limits;
  BreedStats st;
  const std::vector<Controller> kids = breed(3, 1, pop, fitness, o, opt, &st);
  REQUIRE(kids.size() == pop.size());
  size_t right_changed = 0;
  for (size_t i = 0; i < kids.size(); ++i) {
    // The left twins are some parent's, never a new genome.
    CHECK(left_parents[0].count(hash(kids[i].genomes[0])) == 1);
    CHECK(left_parents[1].count(hash(kids[i].genomes[3])) == 1);
    if (st.origins[i].op == BreedOp::Elite) continue;
    const int64_t p = st.origins[i].parents[0];
    REQUIRE(p >= 0);
    // ... and exactly the first parent's.
    CHECK(kids[i].genomes[0] == pop[static_cast<size_t>(p)].genomes[0]);
    CHECK(kids[i].genomes[3] == pop[static_cast<size_t>(p)].genomes[3]);
    if (!(kids[i].genomes[1] == pop[static_cast<size_t>(p)].genomes[1])) ++right_changed;
  }
  CHECK(right_changed > kids.size() / 2);  // mutation rate 1: the varied genomes change

  // Without mirror the same call varies the left genomes too.
  opt.mirror = false;
  const std::vector<Controller> plain = breed(3, 1, pop, fitness, o, opt, &st);
  size_t left_new = 0;
  for (const Controller& c : plain) left_new += left_parents[0].count(hash(c.genomes[0])) == 0;
  CHECK(left_new > 0);
}

TEST_CASE("crossover_dofs under mirror counts the varied DOFs only", "[breed][mirror][validation]") {
  const OperatorSet o = ops();
  Limits limits;
  const std::vector<Controller> pop = population(10, o, limits);
  const std::vector<double> fitness(pop.size(), 1.0);
  BreedOptions opt;
  opt.mirror = true;
  opt.crossover_dofs = 3;  // the varied DOFs: right_hip-x, chest-x, right_knee-x
  CHECK_NOTHROW(breed(1, 0, pop, fitness, o, opt));
  opt.crossover_dofs = 4;
  CHECK_THROWS_WITH(breed(1, 0, pop, fitness, o, opt), Catch::Contains("breeding varies under mirror"));
}

TEST_CASE("the mirror option reads #t or #f and nothing else", "[breed][mirror][validation]") {
  BreedOptions opt;
  apply_breed_option(opt, "mirror", Datum::boolean(true));
  CHECK(opt.mirror);
  apply_breed_option(opt, "mirror", Datum::boolean(false));
  CHECK_FALSE(opt.mirror);
  CHECK_THROWS_WITH(apply_breed_option(opt, "mirror", Datum::symbol("yes")), Catch::Contains("#t or #f"));
  CHECK_THROWS(apply_breed_option(opt, "mirror", Datum::integer(1)));
}
