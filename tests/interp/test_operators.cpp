// Tests of the primitive registry, the protected semantics and operator sets.
#include <catch2/catch.hpp>

#include <cmath>
#include <iterator>
#include <limits>

#include "interp/interp.hpp"

using namespace evo;

namespace {
/// apply() on two arguments.
double ap2(Op op, double a, double b) {
  const double args[2] = {a, b};
  return apply(op, args);
}
/// apply() on one argument.
double ap1(Op op, double a) { return apply(op, &a); }
/// apply() on three arguments.
double ap3(Op op, double a, double b, double c) {
  const double args[3] = {a, b, c};
  return apply(op, args);
}
}  // namespace

TEST_CASE("registry lists every primitive once, indexed by opcode", "[interp][operators]") {
  const auto& reg = primitives();
  REQUIRE(reg.size() == static_cast<size_t>(Op::Count_));
  const char* names[] = {"+", "-", "*", "/", "abs", "iflz", ">", "<", "sin", "cos", "min", "max", "neg", "tanh"};
  const int arities[] = {2, 2, 2, 2, 1, 3, 2, 2, 1, 1, 2, 2, 1, 1};
  REQUIRE(reg.size() == std::size(names));
  for (size_t i = 0; i < reg.size(); ++i) {
    CHECK(static_cast<size_t>(reg[i].op) == i);
    CHECK(reg[i].name == names[i]);
    CHECK(reg[i].arity == arities[i]);
    CHECK(arity_of(reg[i].op) == reg[i].arity);  // the registry-free arity agrees
    CHECK(&primitive(reg[i].op) == &reg[i]);
    Op op = Op::Count_;
    CHECK(find_primitive(names[i], &op));
    CHECK(op == reg[i].op);
  }
  Op op = Op::Add;
  CHECK_FALSE(find_primitive("sqrt", &op));
  CHECK_FALSE(find_primitive("", &op));
  CHECK_FALSE(find_primitive("ABS", &op));
  CHECK_THROWS_AS(primitive(Op::Count_), UsageError);
  CHECK(arity_of(Op::Count_) == -1);
  Node bad;
  bad.kind = NodeKind::Apply;
  bad.op = Op::Count_;
  CHECK_THROWS_AS(bad.arity(), UsageError);  // an invalid opcode still throws, as before
}

TEST_CASE("arithmetic is clamped to the value limit", "[interp][operators]") {
  CHECK(ap2(Op::Add, 2.0, 3.5) == 5.5);
  CHECK(ap2(Op::Sub, 2.0, 3.5) == -1.5);
  CHECK(ap2(Op::Mul, -2.0, 3.5) == -7.0);
  CHECK(ap2(Op::Add, kValueLimit, kValueLimit) == kValueLimit);
  CHECK(ap2(Op::Sub, -kValueLimit, kValueLimit) == -kValueLimit);
  CHECK(ap2(Op::Mul, kValueLimit, kValueLimit) == kValueLimit);
  CHECK(ap2(Op::Mul, kValueLimit, -kValueLimit) == -kValueLimit);
  CHECK(ap2(Op::Mul, 1e6, 1e6) == kValueLimit);  // exactly at the limit
  CHECK(ap2(Op::Mul, 1e6, 2e6) == kValueLimit);
  CHECK(ap2(Op::Add, 1e12, -1.0) == 1e12 - 1.0);
}

TEST_CASE("protected division", "[interp][operators]") {
  CHECK(ap2(Op::Div, 7.0, 2.0) == 3.5);
  CHECK(ap2(Op::Div, 7.0, 0.0) == 1.0);
  CHECK(ap2(Op::Div, 7.0, -0.0) == 1.0);
  CHECK(ap2(Op::Div, 0.0, 0.0) == 1.0);
  CHECK(ap2(Op::Div, 7.0, 1e-10) == 1.0);   // tiny divisor
  CHECK(ap2(Op::Div, 7.0, -1e-10) == 1.0);
  const double just_below = std::nextafter(kDivEpsilon, 0.0);
  CHECK(ap2(Op::Div, 7.0, just_below) == 1.0);
  // At and just above epsilon the quotient is used, clamped.
  CHECK(ap2(Op::Div, 1e-3, kDivEpsilon) == 1e-3 / kDivEpsilon);
  const double just_above = std::nextafter(kDivEpsilon, 1.0);
  CHECK(ap2(Op::Div, 1.0, just_above) == 1.0 / just_above);
  CHECK(ap2(Op::Div, 1e6, just_above) == kValueLimit);
  CHECK(ap2(Op::Div, -1e6, -just_above) == kValueLimit);
  CHECK(ap2(Op::Div, -1e6, just_above) == -kValueLimit);
  CHECK(ap2(Op::Div, 0.0, 5.0) == 0.0);
}

TEST_CASE("abs, neg, comparisons, min and max", "[interp][operators]") {
  CHECK(ap1(Op::Abs, -3.0) == 3.0);
  CHECK(ap1(Op::Abs, 3.0) == 3.0);
  CHECK_FALSE(std::signbit(ap1(Op::Abs, -0.0)));
  CHECK(ap1(Op::Neg, 3.0) == -3.0);
  CHECK(ap1(Op::Neg, -kValueLimit) == kValueLimit);
  CHECK(std::signbit(ap1(Op::Neg, 0.0)));

  CHECK(ap2(Op::Gt, 2.0, 1.0) == 1.0);
  CHECK(ap2(Op::Gt, 1.0, 2.0) == 0.0);
  CHECK(ap2(Op::Gt, 1.0, 1.0) == 0.0);  // equal values: 0
  CHECK(ap2(Op::Lt, 1.0, 2.0) == 1.0);
  CHECK(ap2(Op::Lt, 2.0, 1.0) == 0.0);
  CHECK(ap2(Op::Lt, 1.0, 1.0) == 0.0);
  CHECK(ap2(Op::Lt, -0.0, 0.0) == 0.0);  // -0 and +0 are equal
  CHECK(ap2(Op::Gt, 0.0, -0.0) == 0.0);

  CHECK(ap2(Op::Min, 1.0, 2.0) == 1.0);
  CHECK(ap2(Op::Min, 2.0, -1.0) == -1.0);
  CHECK(ap2(Op::Max, 1.0, 2.0) == 2.0);
  CHECK(ap2(Op::Max, 2.0, -1.0) == 2.0);
  // On equal values the first argument is returned (visible only for signed zeros).
  CHECK(std::signbit(ap2(Op::Min, -0.0, 0.0)));
  CHECK_FALSE(std::signbit(ap2(Op::Min, 0.0, -0.0)));
  CHECK(std::signbit(ap2(Op::Max, -0.0, 0.0)));
}

TEST_CASE("iflz chooses its second argument when the first is negative", "[interp][operators]") {
  CHECK(ap3(Op::Iflz, -1.0, 10.0, 20.0) == 10.0);
  CHECK(ap3(Op::Iflz, 1.0, 10.0, 20.0) == 20.0);
  CHECK(ap3(Op::Iflz, 0.0, 10.0, 20.0) == 20.0);
  CHECK(ap3(Op::Iflz, -0.0, 10.0, 20.0) == 20.0);  // -0 is not < 0
  CHECK(ap3(Op::Iflz, -kValueLimit, 10.0, 20.0) == 10.0);
  CHECK(ap3(Op::Iflz, -std::numeric_limits<double>::denorm_min(), 10.0, 20.0) == 10.0);
}

TEST_CASE("sin and cos stay within -1..1 for big arguments", "[interp][operators]") {
  CHECK(ap1(Op::Sin, 0.0) == 0.0);
  CHECK(ap1(Op::Cos, 0.0) == 1.0);
  CHECK(ap1(Op::Sin, 1.0) == std::sin(1.0));
  for (double x : {1e6, -1e6, 123456789.0, 1e11, kValueLimit, -kValueLimit}) {
    const double s = ap1(Op::Sin, x), c = ap1(Op::Cos, x);
    CHECK(std::isfinite(s));
    CHECK(std::fabs(s) <= 1.0);
    CHECK(std::fabs(c) <= 1.0);
    CHECK(std::fabs(s * s + c * c - 1.0) < 1e-12);
  }
}

TEST_CASE("tanh saturates smoothly at -1 and 1", "[interp][operators]") {
  CHECK(ap1(Op::Tanh, 0.0) == 0.0);
  CHECK(std::signbit(ap1(Op::Tanh, -0.0)));  // odd: -0 stays -0, which is not negative
  CHECK(ap1(Op::Tanh, 0.5) == std::tanh(0.5));
  CHECK(ap1(Op::Tanh, -0.5) == -ap1(Op::Tanh, 0.5));
  CHECK(ap1(Op::Tanh, 1e-12) == 1e-12);  // linear near 0
  CHECK(ap1(Op::Tanh, 20.0) == 1.0);     // saturated, never beyond
  CHECK(ap1(Op::Tanh, kValueLimit) == 1.0);
  CHECK(ap1(Op::Tanh, -kValueLimit) == -1.0);
  double last = -1.0;
  for (double x = -5.0; x <= 5.0; x += 0.125) {  // monotonic and within [-1, 1]
    const double y = ap1(Op::Tanh, x);
    CHECK(y >= last);
    CHECK(std::fabs(y) <= 1.0);
    last = y;
  }
  Op op = Op::Add;
  CHECK(find_primitive("tanh", &op));
  CHECK(op == Op::Tanh);
  CHECK(arity_of(Op::Tanh) == 1);
  // Appended at the end of the table: the opcodes of the older primitives (hashed, sent over
  // the wire) did not move.
  CHECK(static_cast<int>(Op::Neg) == 12);
  CHECK(static_cast<int>(Op::Tanh) == 13);
}

TEST_CASE("apply never returns a non-finite value on finite clamped arguments", "[interp][operators]") {
  const double vals[] = {0.0, -0.0, 1e-300, -1e-300, 1e-9, -1e-9, 1.0, -1.0, 3.7, kValueLimit, -kValueLimit};
  for (const Primitive& p : primitives())
    for (double a : vals)
      for (double b : vals)
        for (double c : vals) {
          const double args[3] = {a, b, c};
          const double r = apply(p.op, args);
          INFO(p.name << " " << a << " " << b << " " << c);
          REQUIRE(std::isfinite(r));
          REQUIRE(std::fabs(r) <= kValueLimit);
        }
}

TEST_CASE("operator sets", "[interp][operators]") {
  const OperatorSet t = thesis_operators({"time", "(pos y root)"});
  REQUIRE(t.ops.size() == 8);
  for (Op op : {Op::Add, Op::Sub, Op::Mul, Op::Div, Op::Abs, Op::Iflz, Op::Gt, Op::Lt}) CHECK(t.has(op));
  for (Op op : {Op::Sin, Op::Cos, Op::Min, Op::Max, Op::Neg}) CHECK_FALSE(t.has(op));
  CHECK(t.const_min == -5.0);
  CHECK(t.const_max == 5.0);
  CHECK(t.input_index("time") == 0);
  CHECK(t.input_index("(pos y root)") == 1);
  CHECK(t.input_index("pos") == -1);

  const OperatorSet s = make_operator_set({"sin", "neg", "sin"}, {}, -1.0, 2.0);
  CHECK(s.ops == std::vector<Op>{Op::Sin, Op::Neg});  // repeated names count once, order kept
  CHECK(s.const_min == -1.0);
  CHECK(s.const_max == 2.0);
  CHECK(s.inputs.empty());
  CHECK_THROWS_AS(make_operator_set({"+"}, {}, 3.0, -3.0), UsageError);
  CHECK_THROWS_AS(make_operator_set({"+"}, {}, 0.0, std::numeric_limits<double>::infinity()), UsageError);
}

TEST_CASE("an unknown primitive name lists every known one", "[interp][operators]") {
  try {
    make_operator_set({"+", "sqrt"});
    FAIL("no exception");
  } catch (const UsageError& e) {
    const std::string msg = e.what();
    CHECK(msg.find("sqrt") != std::string::npos);
    for (const Primitive& p : primitives()) {
      INFO(p.name);
      CHECK(msg.find(" " + p.name) != std::string::npos);
    }
  }
}
