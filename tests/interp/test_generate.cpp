// Tests of random generation and limits.
#include <catch2/catch.hpp>

#include <set>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "interp/interp.hpp"

using namespace evo;

namespace {

/// A set with the given primitive names and `n` inputs.
OperatorSet set_of(const std::vector<std::string>& names, int n) {
  std::vector<std::string> inputs;
  for (int i = 0; i < n; ++i) inputs.push_back("in" + std::to_string(i));
  return make_operator_set(names, inputs, -2.0, 3.0);
}

/// True if every function node uses an op of `ops` and every leaf is valid.
bool only_allowed(const Genome& g, const OperatorSet& ops) {
  for (const Node& n : g.nodes) {
    if (n.kind == NodeKind::Apply && !ops.has(n.op)) return false;
    if (n.kind == NodeKind::Const && !(n.value >= ops.const_min && n.value < ops.const_max)) return false;
    if (n.kind == NodeKind::Input && n.slot >= ops.inputs.size()) return false;
  }
  return true;
}

/// True if every terminal sits at exactly depth `d` (a full tree).
bool leaves_at_depth(const Genome& g, int d) {
  // Depth of each node, computed from the root down: walk postfix backwards
  // with a stack of (remaining children, depth of those children).
  std::vector<std::pair<int, int>> st;
  for (size_t i = g.nodes.size(); i-- > 0;) {
    const int depth = st.empty() ? 1 : st.back().second;
    if (!st.empty() && --st.back().first == 0) st.pop_back();
    const Node& n = g.nodes[i];
    if (n.arity() == 0) {
      if (depth != d) return false;
    } else {
      st.push_back({n.arity(), depth + 1});
    }
  }
  return true;
}

}  // namespace

TEST_CASE("limits and the buffer", "[interp][generate]") {
  Limits l;
  CHECK(l.type == LimitType::Size);
  CHECK(l.max == 200);
  CHECK(l.bound() == 220);
  l.max = 10;
  CHECK(l.bound() == 11);
  l.buffer = 0.0;
  CHECK(l.bound() == 10);
  l.max = 100;
  l.buffer = 0.07;
  CHECK(l.bound() == 107);
  l.max = 17;
  l.buffer = 0.5;
  CHECK(l.bound() == 25);  // floor(25.5)

  Genome g = constant_genome(1.0);
  Limits s{LimitType::Size, 1, 0.0};
  CHECK(s.admits(g));
  Node plus;
  plus.kind = NodeKind::Apply;
  plus.op = Op::Add;
  g.nodes = {g.nodes[0], g.nodes[0], plus};
  recompute_lengths(g);
  CHECK_FALSE(s.admits(g));
  Limits d{LimitType::Depth, 2, 0.0};
  CHECK(d.admits(g));
  d.max = 1;
  CHECK_FALSE(d.admits(g));
}

TEST_CASE("random_terminal", "[interp][generate]") {
  Rng rng(1);
  const OperatorSet no_inputs = set_of({"+"}, 0);
  for (int i = 0; i < 1000; ++i) {
    const Node n = random_terminal(rng, no_inputs);
    REQUIRE(n.kind == NodeKind::Const);
    REQUIRE(n.value >= -2.0);
    REQUIRE(n.value < 3.0);
  }
  OperatorSet ops = set_of({"+"}, 5);
  ops.const_share = 0.3;
  int consts = 0;
  std::vector<int> slots(5, 0);
  for (int i = 0; i < 10000; ++i) {
    const Node n = random_terminal(rng, ops);
    if (n.kind == NodeKind::Const) {
      ++consts;
    } else {
      REQUIRE(n.kind == NodeKind::Input);
      REQUIRE(n.slot < 5);
      ++slots[n.slot];
    }
  }
  CHECK(std::abs(consts - 3000) < 200);
  for (int c : slots) CHECK(std::abs(c - 1400) < 150);
}

TEST_CASE("grow and full respect size and depth limits", "[interp][generate]") {
  const OperatorSet sets[] = {
      set_of({"+", "-", "*", "/", "abs", "iflz", ">", "<"}, 4),
      set_of({"+", "-", "*", "/", "abs", "iflz", ">", "<", "sin", "cos", "min", "max", "neg"}, 12),
      set_of({"+", "*"}, 0),   // binary only
      set_of({"iflz"}, 2),     // ternary only
      set_of({}, 3),           // terminals only
  };
  for (const OperatorSet& ops : sets) {
    for (uint64_t seed = 0; seed < 60; ++seed) {
      Rng rng(seed);
      for (int limit : {1, 2, 3, 5, 8, 20, 64, 200, 257}) {
        const Genome gs = grow(rng, ops, LimitType::Size, limit);
        const Genome fs = full(rng, ops, LimitType::Size, limit);
        INFO("seed " << seed << " limit " << limit);
        gs.validate(ops);
        fs.validate(ops);
        REQUIRE(static_cast<int>(gs.size()) <= limit);
        REQUIRE(static_cast<int>(fs.size()) <= limit);
        REQUIRE(only_allowed(gs, ops));
        REQUIRE(only_allowed(fs, ops));
        // Full fills the budget: at most (max arity - 1) nodes short of it.
        int max_arity = 0;
        for (Op op : ops.ops) max_arity = std::max(max_arity, primitive(op).arity);
        if (max_arity > 0) REQUIRE(static_cast<int>(fs.size()) >= limit - (max_arity - 1));
        if (ops.ops.empty()) REQUIRE(fs.size() == 1);
        if (limit <= 12) {
          const Genome gd = grow(rng, ops, LimitType::Depth, limit);
          const Genome fd = full(rng, ops, LimitType::Depth, limit);
          gd.validate(ops);
          fd.validate(ops);
          REQUIRE(gd.depth() <= limit);
          REQUIRE(only_allowed(gd, ops));
          REQUIRE(only_allowed(fd, ops));
          if (!ops.ops.empty()) REQUIRE(leaves_at_depth(fd, limit));  // full means full
          else REQUIRE(fd.size() == 1);
        }
      }
    }
  }
}

TEST_CASE("full under a size limit is bushy, not a spine", "[interp][generate]") {
  const OperatorSet ops = set_of({"+", "-", "*"}, 2);
  Rng rng(3);
  const Genome g = full(rng, ops, LimitType::Size, 127);
  CHECK(g.size() == 127);
  CHECK(g.depth() == 7);  // a perfect binary tree of 127 nodes
}

TEST_CASE("grow makes varied shapes", "[interp][generate]") {
  const OperatorSet ops = set_of({"+", "-", "*", "/", "abs", "iflz", ">", "<"}, 4);
  Rng rng(9);
  std::vector<int> depths(9, 0);
  for (int i = 0; i < 500; ++i) ++depths[static_cast<size_t>(grow(rng, ops, LimitType::Depth, 8).depth())];
  int distinct = 0;
  for (int c : depths) distinct += c > 0;
  CHECK(distinct >= 5);
  CHECK(depths[1] > 0);  // a terminal root is possible
  CHECK(depths[8] > 0);  // and so is reaching the limit
}

TEST_CASE("ramped half-and-half", "[interp][generate]") {
  const OperatorSet ops = set_of({"+", "-", "*", "/", "abs", "iflz", ">", "<"}, 4);
  // Every depth of an even-length ramp gets full trees (full trees reach their limit exactly);
  // keying the depth by index alone would give full trees only at depths 2 and 4 of 2..5.
  std::set<int> full_depths;
  for (size_t index = 0; index < 8; index += 2) {
    Rng r(index);
    full_depths.insert(ramped(r, ops, LimitType::Depth, 2, 5, index).depth());
  }
  CHECK(full_depths == std::set<int>{2, 3, 4, 5});
  for (size_t index = 0; index < 40; ++index) {
    const int limit = 2 + static_cast<int>((index / 2) % 5);  // min 2, max 6
    Rng a(index), b(index);
    const Genome r = ramped(a, ops, LimitType::Depth, 2, 6, index);
    const Genome e = index % 2 == 0 ? full(b, ops, LimitType::Depth, limit) : grow(b, ops, LimitType::Depth, limit);
    INFO("index " << index);
    REQUIRE(r == e);
    REQUIRE(r.depth() <= limit);
  }
  Rng rng(1);
  CHECK_THROWS_AS(ramped(rng, ops, LimitType::Depth, 0, 6, 0), UsageError);
  CHECK_THROWS_AS(ramped(rng, ops, LimitType::Depth, 5, 4, 0), UsageError);
  CHECK_THROWS_AS(grow(rng, ops, LimitType::Size, 0), UsageError);
  CHECK_THROWS_AS(full(rng, ops, LimitType::Depth, -1), UsageError);
}

TEST_CASE("generation is deterministic per seed", "[interp][generate]") {
  const OperatorSet ops = set_of({"+", "-", "*", "/", "abs", "iflz", ">", "<", "sin"}, 6);
  for (uint64_t seed = 0; seed < 20; ++seed) {
    Rng a = Rng::stream(seed, 0, 0, Purpose::Init), b = Rng::stream(seed, 0, 0, Purpose::Init);
    for (size_t i = 0; i < 10; ++i) {
      REQUIRE(ramped(a, ops, LimitType::Size, 5, 100, i) == ramped(b, ops, LimitType::Size, 5, 100, i));
      REQUIRE(grow(a, ops, LimitType::Depth, 6) == grow(b, ops, LimitType::Depth, 6));
    }
  }
  Rng a(1), b(2);
  CHECK(full(a, ops, LimitType::Size, 50) != full(b, ops, LimitType::Size, 50));
}

TEST_CASE("generation does not recurse on the limit", "[interp][generate]") {
  // A unary-only set makes a chain as long as the limit: this would overflow
  // the stack if generation (or depth, validate, Program) recursed.
  const OperatorSet ops = set_of({"abs", "neg"}, 1);
  Rng rng(2);
  const Genome g = full(rng, ops, LimitType::Size, 200000);
  CHECK(g.size() == 200000);
  CHECK(g.depth() == 200000);
  g.validate(ops);
  const double in[1] = {-4.0};
  const Node& leaf = g.nodes[0];
  const double magnitude = leaf.kind == NodeKind::Input ? 4.0 : std::fabs(leaf.value);
  CHECK(std::fabs(Program(g).eval(in)) == magnitude);
}

TEST_CASE("terminals: generation and point mutation draw only the listed input slots", "[generate][terminals]") {
  OperatorSet ops = thesis_operators({"time", "(pos x root)", "(pos y root)", "(angle y left-elbow)"});
  ops.const_share = 0.0;
  ops.terminals = {1, 3};  // "time" and "(pos y root)" withheld
  REQUIRE(ops.drawn_count() == 2);
  size_t seen[4] = {0, 0, 0, 0};
  for (uint64_t i = 0; i < 200; ++i) {
    Rng rng = Rng::stream(3, 0, i, Purpose::Init);
    Genome g = ramped(rng, ops, LimitType::Depth, 2, 5, i);
    for (int m = 0; m < 5; ++m) g = point_mutation(rng, g, ops);
    for (const Node& n : g.nodes)
      if (n.kind == NodeKind::Input) ++seen[n.slot];
  }
  CHECK(seen[0] == 0);
  CHECK(seen[2] == 0);
  CHECK(seen[1] > 100);
  CHECK(seen[3] > 100);
  // A genome naming a withheld input (read from text) mutates onto a drawn one.
  const Genome t = read_genome("time", ops);
  Rng rng = Rng::stream(3, 1, 0, Purpose::Init);
  const Genome m = point_mutation(rng, t, ops);
  CHECK((m.nodes[0].slot == 1 || m.nodes[0].slot == 3));
}
