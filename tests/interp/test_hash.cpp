// Tests of structural hashing.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <set>

#include "interp/interp.hpp"
#include "tests/interp/genome_builders.hpp"

using namespace evo;
using namespace evo::test;

namespace {
/// (+ (abs in1) 2.5)
Genome sample() { return make({I(1), A(Op::Abs), C(2.5), A(Op::Add)}); }
}  // namespace

TEST_CASE("equal genomes hash equal", "[interp][hash]") {
  CHECK(hash(sample()) == hash(sample()));
  // Fields that do not belong to the node's kind are not part of the structure.
  Genome g = sample();
  g.nodes[0].value = 99.0;  // an input's value
  g.nodes[2].slot = 7;      // a constant's slot
  CHECK(g == sample());
  CHECK(hash(g) == hash(sample()));
  // Equal genomes from independent generation.
  const OperatorSet ops = thesis_operators({"a", "b"});
  Rng r1(5), r2(5);
  for (int i = 0; i < 50; ++i) {
    const Genome x = ramped(r1, ops, LimitType::Depth, 2, 6, static_cast<size_t>(i));
    const Genome y = ramped(r2, ops, LimitType::Depth, 2, 6, static_cast<size_t>(i));
    REQUIRE(hash(x) == hash(y));
  }
}

TEST_CASE("small changes change the hash", "[interp][hash]") {
  const uint64_t h = hash(sample());
  Genome g = sample();
  g.nodes[2].value = std::nextafter(2.5, 3.0);  // one ulp
  CHECK(hash(g) != h);
  g = sample();
  g.nodes[0].slot = 0;
  CHECK(hash(g) != h);
  g = sample();
  g.nodes[3].op = Op::Sub;
  CHECK(hash(g) != h);
  g = sample();
  g.nodes[1].op = Op::Neg;
  CHECK(hash(g) != h);
  g = sample();
  g.nodes[2] = I(0);  // constant -> input
  CHECK(hash(g) != h);
  CHECK(hash(constant_genome(0.0)) != hash(constant_genome(-0.0)));  // by bit pattern
  // Swapped arguments: (+ 2.5 (abs in1)).
  CHECK(hash(make({C(2.5), I(1), A(Op::Abs), A(Op::Add)})) != h);

  // Many random genomes: no collisions.
  const OperatorSet ops = thesis_operators({"a", "b", "c"});
  Rng rng(12);
  std::set<uint64_t> hashes;
  std::vector<Genome> distinct;
  for (int i = 0; i < 3000; ++i) {
    const Genome x = ramped(rng, ops, LimitType::Size, 3, 60, static_cast<size_t>(i));
    if (std::find(distinct.begin(), distinct.end(), x) == distinct.end()) {
      distinct.push_back(x);
      hashes.insert(hash(x));
    }
  }
  CHECK(hashes.size() == distinct.size());
}

TEST_CASE("genome hash golden value", "[interp][hash]") {
  // Pinned once from this implementation (FNV-1a 64 over the node encoding):
  // if this fails, the hash function changed and stored hashes are invalid.
  CHECK(hash(sample()) == 0x2946acfa7a3bf09fULL);
}

TEST_CASE("controller hash covers DOF names and genomes", "[interp][hash]") {
  Controller c;
  c.dofs = {"left-hip", "right-hip"};
  c.genomes = {sample(), constant_genome(1.0)};
  const uint64_t h = hash(c);
  Controller d = c;
  CHECK(hash(d) == h);
  d.dofs[1] = "right-knee";
  CHECK(hash(d) != h);
  d = c;
  std::swap(d.genomes[0], d.genomes[1]);
  CHECK(hash(d) != h);
  d = c;
  d.genomes[1] = constant_genome(2.0);
  CHECK(hash(d) != h);
  // Name boundaries matter: ("ab", "c") is not ("a", "bc").
  Controller e1, e2;
  e1.dofs = {"ab", "c"};
  e2.dofs = {"a", "bc"};
  e1.genomes = e2.genomes = {constant_genome(1.0), constant_genome(1.0)};
  CHECK(hash(e1) != hash(e2));
  CHECK(hash(Controller{}) != hash(c));
}
