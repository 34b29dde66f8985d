// Tests of evaluation: the compiled Program against the reference tree walk.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include "interp/interp.hpp"
#include "tests/interp/genome_builders.hpp"

using namespace evo;
using namespace evo::test;

namespace {

/// All primitives with `n` input slots.
OperatorSet all_ops(int n) {
  std::vector<std::string> names, inputs;
  for (const Primitive& p : primitives()) names.push_back(p.name);
  for (int i = 0; i < n; ++i) inputs.push_back("in" + std::to_string(i));
  return make_operator_set(names, inputs, -5.0, 5.0);
}

/// True if the two doubles have the same bit pattern.
bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

/// A random input value: ordinary, huge, tiny, zero, or non-finite.
double random_input(Rng& rng) {
  switch (rng.below(10)) {
    case 0: return rng.uniform(-1e15, 1e15);
    case 1: return std::numeric_limits<double>::quiet_NaN();
    case 2: return rng.chance(0.5) ? std::numeric_limits<double>::infinity() : -std::numeric_limits<double>::infinity();
    case 3: return rng.uniform(-1e-9, 1e-9);
    case 4: return rng.chance(0.5) ? 0.0 : -0.0;
    case 5: return rng.uniform(-1e300, 1e300) * 1e8;  // overflows to inf sometimes
    default: return rng.uniform(-10.0, 10.0);
  }
}


}  // namespace

TEST_CASE("evaluation of hand-written genomes", "[interp][program]") {
  const double in[3] = {2.0, -3.0, std::numeric_limits<double>::quiet_NaN()};
  struct Case {
    Genome g;
    double expect;
  };
  const Case cases[] = {
      {make({C(2.5)}), 2.5},
      {make({I(1)}), -3.0},
      {make({I(2)}), 0.0},                                          // NaN input counts as 0
      {make({I(0), I(1), A(Op::Sub)}), 5.0},                        // (- a b) = a - b
      {make({C(1.0), I(0), A(Op::Sub)}), -1.0},                     // fused left constant
      {make({I(1), I(0), A(Op::Div)}), -1.5},                       // fused left input
      {make({I(0), C(0.0), A(Op::Div)}), 1.0},                      // protected
      {make({I(1), C(1.0), C(2.0), A(Op::Iflz)}), 1.0},             // (iflz c a b): c < 0 -> a
      {make({I(0), C(1.0), C(2.0), A(Op::Iflz)}), 2.0},
      {make({I(0), I(1), A(Op::Gt), I(0), I(1), A(Op::Lt), A(Op::Sub)}), 1.0},
      {make({C(1e7), C(1e7), A(Op::Mul), C(-1.0), A(Op::Mul)}), -kValueLimit},  // clamped intermediate
      {make({I(1), A(Op::Abs), A(Op::Neg), I(0), A(Op::Max)}), 2.0},
      {make({I(1), I(0), A(Op::Min), C(3.0), A(Op::Add)}), 0.0},
      {make({C(1e300)}), kValueLimit},                              // out-of-range constant clamps
  };
  for (const Case& c : cases) {
    INFO("size " << c.g.size());
    CHECK(eval_reference(c.g, in) == c.expect);
    CHECK(Program(c.g).eval(in) == c.expect);
  }
  const double inf_in[1] = {std::numeric_limits<double>::infinity()};
  CHECK(eval_reference(make({I(0)}), inf_in) == 0.0);  // non-finite inputs count as 0
  CHECK(Program(make({I(0)})).eval(inf_in) == 0.0);
  const double big_in[1] = {-1e20};
  CHECK(Program(make({I(0)})).eval(big_in) == -kValueLimit);
  CHECK(Program().eval(in) == 0.0);
  CHECK(Program().size() == 0);
}

TEST_CASE("compiled and reference agree bit for bit on random genomes", "[interp][program]") {
  const OperatorSet ops = all_ops(12);
  Rng rng = Rng::stream(77, 0, 0, Purpose::Experiment);
  std::vector<double> in(12);
  size_t big = 0;
  for (size_t i = 0; i < 12000; ++i) {
    Genome g;
    switch (i % 3) {
      case 0: g = ramped(rng, ops, LimitType::Depth, 1, 8, i); break;
      case 1: g = ramped(rng, ops, LimitType::Size, 1, 260, i); break;
      default: g = full(rng, ops, LimitType::Size, 150 + static_cast<int>(rng.below(100))); break;
    }
    big += g.size() >= 200;
    const Program p(g);
    // Fusing removes instructions; only a lazy iflz adds two (its jumps).
    size_t iflz = 0;
    for (const Node& n : g.nodes) iflz += n.kind == NodeKind::Apply && n.op == Op::Iflz;
    REQUIRE(p.size() <= g.size() + 2 * iflz);
    for (int k = 0; k < 4; ++k) {
      for (double& x : in) x = random_input(rng);
      const double r = eval_reference(g, in.data());
      const double c = p.eval(in.data());
      INFO("genome " << i << " size " << g.size());
      REQUIRE(std::isfinite(r));
      REQUIRE(std::fabs(r) <= kValueLimit);
      REQUIRE(same_bits(r, c));
    }
  }
  CHECK(big > 1000);  // sizes up to and beyond 200 nodes were covered
}

TEST_CASE("eval_rows agrees with eval bit for bit on every row", "[interp][program]") {
  const OperatorSet ops = all_ops(3);
  Rng rng = Rng::stream(78, 0, 0, Purpose::Experiment);
  size_t lazy = 0, batched = 0;
  for (size_t i = 0; i < 3000; ++i) {
    Genome g;
    switch (i % 3) {
      case 0: g = ramped(rng, ops, LimitType::Depth, 1, 8, i); break;
      case 1: g = ramped(rng, ops, LimitType::Size, 1, 260, i); break;
      default: g = full(rng, ops, LimitType::Size, 150 + static_cast<int>(rng.below(100))); break;
    }
    const Program p(g);
    // Row counts below, at and above one block (32), odd and even (the packed path computes
    // rows in pairs), with a stride wider than the inputs.
    const size_t n = (i % 4 == 0) ? 1 : (i % 4 == 1) ? 32 : (i % 4 == 2) ? 20 : 71;
    const size_t stride = 4;
    std::vector<double> in(n * stride);
    for (double& x : in) x = random_input(rng);
    std::vector<double> out(n, 123.0);
    p.eval_rows(in.data(), stride, n, out.data());
    bool has_lazy = false;
    for (size_t r = 0; r < n; ++r) {
      INFO("genome " << i << " size " << g.size() << " row " << r);
      REQUIRE(same_bits(out[r], p.eval(in.data() + r * stride)));
      REQUIRE(same_bits(out[r], eval_reference(g, in.data() + r * stride)));
    }
    for (const Node& nd : g.nodes) has_lazy |= nd.kind == NodeKind::Apply && nd.op == Op::Iflz;
    (has_lazy ? lazy : batched) += 1;
  }
  CHECK(batched > 500);  // both the batched path and programs with iflz were covered
  CHECK(lazy > 500);
  std::vector<double> none(1, 5.0);
  Program().eval_rows(nullptr, 1, 1, none.data());
  CHECK(none[0] == 0.0);  // the empty program is 0 on every row, as eval()
  Program(make({I(0)})).eval_rows(nullptr, 1, 0, none.data());  // no rows: nothing read or written
  CHECK(none[0] == 0.0);
}

TEST_CASE("every form of every primitive gives apply()'s value bit for bit", "[interp][program]") {
  // Each argument of a primitive is given in each of three shapes: an input (a fused operand
  // of a binary primitive), a constant (fused too) and a non-terminal (min in_i in_i), which
  // equals in_i and makes the primitive use its stack form. So every handler of every row of
  // the primitive table (stack, RC, RI, LC, LI) and every eval_rows case is compared with
  // apply() on the same arguments, for a primitive added later as for the present ones.
  Rng rng = Rng::stream(79, 0, 0, Purpose::Experiment);
  const double special[] = {0.0, -0.0, 1.0, -1.0, 1e-9, -1e-9, 5e-10, kValueLimit, -kValueLimit, 1e300, -1e300,
                            std::numeric_limits<double>::denorm_min(), 0.5, 20.0, -20.0};
  auto value = [&] { return rng.chance(0.3) ? special[rng.below(std::size(special))] : random_input(rng); };
  size_t shapes = 0;
  for (const Primitive& prim : primitives()) {
    const int k = prim.arity;
    int shape_count = 1;
    for (int j = 0; j < k; ++j) shape_count *= 3;
    for (int trial = 0; trial < 300; ++trial) {
      double v[3] = {value(), value(), value()};
      double args[3];
      for (int j = 0; j < 3; ++j) args[j] = std::isfinite(v[j]) ? std::max(-kValueLimit, std::min(kValueLimit, v[j])) : 0.0;
      const double expect = apply(prim.op, args);
      for (int shape = 0; shape < shape_count; ++shape) {
        std::vector<Node> nodes;
        int code = shape;
        for (int j = 0; j < k; ++j, code /= 3) {
          const uint16_t slot = static_cast<uint16_t>(j);
          switch (code % 3) {
            case 0: nodes.push_back(I(slot)); break;
            case 1: nodes.push_back(C(args[j])); break;
            default:
              nodes.push_back(I(slot));
              nodes.push_back(I(slot));
              nodes.push_back(A(Op::Min));
              break;
          }
        }
        nodes.push_back(A(prim.op));
        const Genome g = make(nodes);
        const Program p(g);
        INFO(prim.name << " shape " << shape << " args " << v[0] << " " << v[1] << " " << v[2]);
        REQUIRE(same_bits(eval_reference(g, v), expect));
        REQUIRE(same_bits(p.eval(v), expect));
        // Three rows (odd: the packed path's padding row) of the same arguments.
        const double rows[9] = {v[0], v[1], v[2], v[0], v[1], v[2], v[0], v[1], v[2]};
        double out[3] = {7.0, 7.0, 7.0};
        p.eval_rows(rows, 3, 3, out);
        for (double o : out) REQUIRE(same_bits(o, expect));
        ++shapes;
      }
    }
  }
  CHECK(shapes >= 300 * primitives().size() * 3);
}

TEST_CASE("a Program can be evaluated repeatedly and copied", "[interp][program]") {
  const OperatorSet ops = all_ops(3);
  Rng rng(4);
  const Genome g = full(rng, ops, LimitType::Depth, 6);
  const Program p(g);
  const Program q = p;  // owns its own scratch
  const double in[3] = {0.5, -2.0, 7.0};
  const double first = p.eval(in);
  for (int i = 0; i < 10; ++i) {
    REQUIRE(same_bits(p.eval(in), first));
    REQUIRE(same_bits(q.eval(in), first));
  }
}

TEST_CASE("Program rejects inconsistent genomes", "[interp][program]") {
  Genome bad;
  bad.nodes = {C(1.0), A(Op::Add)};
  CHECK_THROWS_AS(Program(bad), UsageError);
}

TEST_CASE("one Program recompiled genome after genome agrees with a fresh Program each", "[interp][program]") {
  const OperatorSet ops = all_ops(3);
  Rng rng = Rng::stream(91, 0, 0, Purpose::Experiment);
  Program reused;
  size_t checked = 0;
  for (size_t i = 0; i < 2000; ++i) {
    // Sizes going up and down, with and without iflz's lazy jumps, so buffers grow and shrink.
    const Genome g = (i % 2 == 0) ? ramped(rng, ops, LimitType::Size, 1, 260, i)
                                  : ramped(rng, ops, LimitType::Depth, 1, 5, i);
    reused.compile(g);
    const Program fresh(g);
    REQUIRE(reused.size() == fresh.size());
    const size_t n = 1 + i % 40, stride = 3;
    std::vector<double> in(n * stride);
    for (double& x : in) x = random_input(rng);
    std::vector<double> a(n), b(n);
    reused.eval_rows(in.data(), stride, n, a.data());
    fresh.eval_rows(in.data(), stride, n, b.data());
    for (size_t r = 0; r < n; ++r) {
      INFO("genome " << i << " row " << r);
      REQUIRE(same_bits(a[r], b[r]));
      REQUIRE(same_bits(reused.eval(in.data() + r * stride), eval_reference(g, in.data() + r * stride)));
      ++checked;
    }
  }
  CHECK(checked > 30000);
  Genome bad;
  bad.nodes = {C(1.0), A(Op::Add)};
  CHECK_THROWS_AS(reused.compile(bad), UsageError);
  CHECK(reused.size() == 0);  // left empty after the throw
  const double in[3] = {1, 2, 3};
  CHECK(reused.eval(in) == 0.0);
}
