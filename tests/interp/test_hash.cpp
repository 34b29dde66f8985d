// Tests of structural hashing.
#include <catch2/catch.hpp>

#include <algorithm>
#include <bit>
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

namespace {
/// The hash as first defined, one FNV-1a step per byte of the node encoding (kind, the
/// kind's field, length), for the test below: the faster feed must give the same values.
uint64_t reference_hash(const Genome& g) {
  uint64_t h = 0xcbf29ce484222325ULL;
  auto feed = [&h](uint64_t v, int bytes) {
    for (int i = 0; i < bytes; ++i) {
      h ^= (v >> (8 * i)) & 0xff;
      h *= 0x100000001b3ULL;
    }
  };
  feed(g.nodes.size(), 8);
  for (const Node& n : g.nodes) {
    feed(static_cast<uint64_t>(n.kind), 1);
    switch (n.kind) {
      case NodeKind::Const: feed(std::bit_cast<uint64_t>(n.value), 8); break;
      case NodeKind::Input: feed(n.slot, 2); break;
      case NodeKind::Apply: feed(static_cast<uint64_t>(n.op), 1); break;
    }
    feed(n.length, 4);
  }
  return h;
}
}  // namespace

TEST_CASE("the hash is the byte-by-byte FNV-1a of the node encoding", "[interp][hash]") {
  CHECK(hash(sample()) == reference_hash(sample()));
  CHECK(hash(constant_genome(0.0)) == reference_hash(constant_genome(0.0)));
  CHECK(hash(constant_genome(-0.0)) == reference_hash(constant_genome(-0.0)));
  // Slots of one and two bytes, lengths of one to three bytes, zero bytes in the middle.
  Genome wide = make({I(0), I(256), A(Op::Add)});
  CHECK(hash(wide) == reference_hash(wide));
  const OperatorSet ops = thesis_operators({"a", "b", "c"});
  Rng rng(77);
  for (int i = 0; i < 300; ++i) {
    const Genome g = ramped(rng, ops, LimitType::Depth, 2, 12, static_cast<size_t>(i));
    REQUIRE(hash(g) == reference_hash(g));
  }
  // A chain (+ ... (+ (+ in0 in1) in1) ...) of 70001 nodes: lengths of one, two and three
  // significant bytes (the root's past 65535), some with zero bytes below the highest.
  std::vector<Node> chain = {I(0)};
  while (chain.size() < 70000) {
    chain.push_back(I(1));
    chain.push_back(A(Op::Add));
  }
  const Genome big = make(chain);
  CHECK(big.nodes.back().length > 65535);
  CHECK(hash(big) == reference_hash(big));
}
