// Tests of the simplifier.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "interp/interp.hpp"
#include "tests/interp/genome_builders.hpp"

using namespace evo;
using namespace evo::test;

namespace {
/// x = (sin in0), a non-trivial subtree that is never folded.
std::vector<Node> x() { return {I(0), A(Op::Sin)}; }
/// y = (- in1 in2), another one.
std::vector<Node> y() { return {I(1), I(2), A(Op::Sub)}; }
/// Concatenates node lists.
std::vector<Node> cat(std::initializer_list<std::vector<Node>> parts) {
  std::vector<Node> v;
  for (const auto& p : parts) v.insert(v.end(), p.begin(), p.end());
  return v;
}
/// simplify(g) must give `expect`, evaluate equally, and count removals.
void check_simplifies(const Genome& g, const Genome& expect) {
  const SimplifyResult r = simplify(g);
  CHECK(r.genome == expect);
  CHECK(r.removed == g.size() - expect.size());
  r.genome.validate(make_operator_set({}, {"a", "b", "c"}));
  Rng rng(1);
  for (int i = 0; i < 50; ++i) {
    double in[3];
    for (double& v : in) v = rng.uniform(-3, 3);
    REQUIRE(eval_reference(r.genome, in) == eval_reference(g, in));
  }
}
}  // namespace

TEST_CASE("constant folding uses the evaluation semantics", "[interp][simplify]") {
  check_simplifies(make({C(2.0), C(3.0), A(Op::Add)}), make({C(5.0)}));
  check_simplifies(make({C(2.0), C(0.0), A(Op::Div)}), make({C(1.0)}));
  check_simplifies(make({C(1e7), C(1e7), A(Op::Mul)}), make({C(kValueLimit)}));
  check_simplifies(make({C(-1.0), C(4.0), C(5.0), A(Op::Iflz), C(2.0), A(Op::Mul)}), make({C(8.0)}));
  check_simplifies(make({C(1.5), A(Op::Sin)}), make({C(std::sin(1.5))}));
  // Folding happens inside larger trees.
  check_simplifies(make(cat({x(), {C(1.0), C(2.0), A(Op::Add)}, {A(Op::Mul)}})),
                   make(cat({x(), {C(3.0), A(Op::Mul)}})));
}

TEST_CASE("arithmetic identities", "[interp][simplify]") {
  const Genome gx = make(x());
  check_simplifies(make(cat({x(), {C(1.0), A(Op::Mul)}})), gx);
  check_simplifies(make(cat({{C(1.0)}, x(), {A(Op::Mul)}})), gx);
  check_simplifies(make(cat({x(), {C(0.0), A(Op::Add)}})), gx);
  check_simplifies(make(cat({{C(-0.0)}, x(), {A(Op::Add)}})), gx);
  check_simplifies(make(cat({x(), {C(0.0), A(Op::Sub)}})), gx);
  check_simplifies(make(cat({x(), {C(1.0), A(Op::Div)}})), gx);
  check_simplifies(make(cat({x(), {C(0.0), A(Op::Mul)}})), make({C(0.0)}));
  check_simplifies(make(cat({y(), y(), {A(Op::Sub)}})), make({C(0.0)}));
  check_simplifies(make(cat({y(), y(), {A(Op::Div)}})), make({C(1.0)}));
  check_simplifies(make(cat({y(), {C(1e-10), A(Op::Div)}})), make({C(1.0)}));
  check_simplifies(make(cat({y(), y(), {A(Op::Gt)}})), make({C(0.0)}));
  check_simplifies(make(cat({y(), y(), {A(Op::Lt)}})), make({C(0.0)}));
  check_simplifies(make(cat({y(), y(), {A(Op::Min)}})), make(y()));
  check_simplifies(make(cat({y(), y(), {A(Op::Max)}})), make(y()));
  // 0 - x is not x and stays; so does x * 2.
  const Genome zero_minus = make(cat({{C(0.0)}, x(), {A(Op::Sub)}}));
  CHECK(simplify(zero_minus).genome == zero_minus);
  const Genome times_two = make(cat({x(), {C(2.0), A(Op::Mul)}}));
  CHECK(simplify(times_two).genome == times_two);
}

TEST_CASE("rewrites that clamping would break are not made", "[interp][simplify]") {
  // (* (* in0 1e6) 1e-6) is not in0 when in0 * 1e6 is clamped.
  const Genome g = make({I(0), C(1e6), A(Op::Mul), C(1e-6), A(Op::Mul)});
  const SimplifyResult r = simplify(g);
  CHECK(r.genome == g);
  const double in[1] = {1e9};
  CHECK(eval_reference(r.genome, in) == eval_reference(g, in));
  CHECK(eval_reference(g, in) != 1e9);
}

TEST_CASE("unary and conditional identities", "[interp][simplify]") {
  check_simplifies(make(cat({x(), {A(Op::Abs), A(Op::Abs)}})), make(cat({x(), {A(Op::Abs)}})));
  check_simplifies(make(cat({x(), {A(Op::Neg), A(Op::Abs)}})), make(cat({x(), {A(Op::Abs)}})));
  check_simplifies(make(cat({x(), {A(Op::Neg), A(Op::Neg)}})), make(x()));
  check_simplifies(make(cat({y(), y(), {A(Op::Gt), A(Op::Abs)}})), make({C(0.0)}));
  check_simplifies(make(cat({x(), y(), {A(Op::Lt), A(Op::Abs)}})), make(cat({x(), y(), {A(Op::Lt)}})));
  // iflz with a constant condition.
  check_simplifies(make(cat({{C(-1.0)}, x(), y(), {A(Op::Iflz)}})), make(x()));
  check_simplifies(make(cat({{C(0.0)}, x(), y(), {A(Op::Iflz)}})), make(y()));
  check_simplifies(make(cat({{C(-0.0)}, x(), y(), {A(Op::Iflz)}})), make(y()));
  // iflz with identical branches, or a condition that is never negative.
  check_simplifies(make(cat({{I(2)}, y(), y(), {A(Op::Iflz)}})), make(y()));
  check_simplifies(make(cat({x(), {A(Op::Abs)}, x(), y(), {A(Op::Iflz)}})), make(y()));
  check_simplifies(make(cat({{I(0), I(1), A(Op::Gt)}, x(), y(), {A(Op::Iflz)}})), make(y()));
  // tanh keeps its argument's sign: (abs (tanh (abs x))) -> (tanh (abs x)); a tanh of a
  // constant folds; a tanh of a possibly negative argument stays under abs.
  check_simplifies(make(cat({x(), {A(Op::Abs), A(Op::Tanh), A(Op::Abs)}})), make(cat({x(), {A(Op::Abs), A(Op::Tanh)}})));
  check_simplifies(make({C(0.5), A(Op::Tanh)}), make({C(std::tanh(0.5))}));
  const Genome signed_tanh = make(cat({x(), {A(Op::Tanh), A(Op::Abs)}}));
  CHECK(simplify(signed_tanh).genome == signed_tanh);
  // An iflz on a genuine condition stays.
  const Genome real = make(cat({{I(2)}, x(), y(), {A(Op::Iflz)}}));
  CHECK(simplify(real).genome == real);
  CHECK(simplify(real).removed == 0);
}

TEST_CASE("intron share on a hand example", "[interp][simplify]") {
  // (+ (* in0 1) (iflz -2 in1 (sin in2))): 9 nodes -> (+ in0 in1): 3 nodes.
  const Genome g = make({I(0), C(1.0), A(Op::Mul), C(-2.0), I(1), I(2), A(Op::Sin), A(Op::Iflz), A(Op::Add)});
  REQUIRE(g.size() == 9);
  const SimplifyResult r = simplify(g);
  CHECK(r.genome == make({I(0), I(1), A(Op::Add)}));
  CHECK(r.removed == 6);
  CHECK(r.intron_share == Approx(6.0 / 9.0));
  // Nothing to remove: share 0.
  const SimplifyResult none = simplify(make({I(0), I(1), A(Op::Add)}));
  CHECK(none.removed == 0);
  CHECK(none.intron_share == 0.0);
}

TEST_CASE("simplified random genomes are never larger and evaluate identically", "[interp][simplify]") {
  std::vector<std::string> names;
  for (const Primitive& p : primitives()) names.push_back(p.name);
  OperatorSet ops = make_operator_set(names, {"a", "b", "c"}, -2.0, 2.0);
  Rng rng = Rng::stream(3, 0, 0, Purpose::Experiment);
  size_t removed = 0, total = 0;
  for (size_t i = 0; i < 3000; ++i) {
    // Small constant ranges and few inputs make foldable and identical subtrees common.
    ops.const_share = i % 2 ? 0.8 : 0.3;
    const Genome g = i % 3 ? ramped(rng, ops, LimitType::Depth, 2, 7, i) : ramped(rng, ops, LimitType::Size, 1, 120, i);
    // Also plant exact 0, 1 and tiny constants.
    Genome h = g;
    for (Node& n : h.nodes)
      if (n.kind == NodeKind::Const && rng.chance(0.3)) n.value = std::vector<double>{0.0, 1.0, -0.0, 1e-12}[rng.below(4)];
    for (const Genome* src : std::vector<const Genome*>{&g, &h}) {
      const SimplifyResult r = simplify(*src);
      INFO("genome " << i);
      REQUIRE(r.genome.size() <= src->size());
      REQUIRE(r.removed == src->size() - r.genome.size());
      r.genome.validate(ops);
      removed += r.removed;
      total += src->size();
      for (int k = 0; k < 5; ++k) {
        double in[3];
        for (double& v : in) {
          const uint64_t kind = rng.below(6);
          v = kind == 0 ? std::numeric_limits<double>::quiet_NaN()
              : kind == 1 ? rng.uniform(-1e14, 1e14)
              : kind == 2 ? 0.0
                          : rng.uniform(-3.0, 3.0);
        }
        const double a = eval_reference(*src, in), b = eval_reference(r.genome, in);
        REQUIRE(a == b);
        REQUIRE(Program(r.genome).eval(in) == a);
      }
      // Simplifying again changes nothing more.
      REQUIRE(simplify(r.genome).genome == r.genome);
    }
  }
  CHECK(removed > total / 20);  // the simplifier did real work on these genomes
}
