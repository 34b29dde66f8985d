// Tests of the canonical printer and of read/print round trips.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>

#include "interp/interp.hpp"

using namespace evo;

namespace {

/// The operator set the printer tests use.
OperatorSet print_ops() {
  return make_operator_set({"+", "-", "*", "/", "abs", "iflz", ">", "<", "sin", "cos", "min", "max", "neg"},
                           {"time", "(pos x root)", "(pos y root)", "(angle z left-shoulder)"});
}

/// True if two doubles have the same bit pattern.
bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

/// Reads back the text of format_number(v) as a datum number.
double read_back(double v) {
  auto d = read_data(format_number(v));
  REQUIRE(d.size() == 1);
  REQUIRE(d[0].kind == Datum::Kind::Number);
  return d[0].number;
}

}  // namespace

TEST_CASE("format_number: shortest round-trip text", "[printer]") {
  CHECK(format_number(2.0) == "2");
  CHECK(format_number(-3.5) == "-3.5");
  CHECK(format_number(0.1) == "0.1");
  CHECK(format_number(0.0) == "0");
  CHECK(format_number(-0.0) == "-0");
  CHECK(format_number(1e20) == "1e+20");
  CHECK(format_number(1e-7) == "1e-07");
  CHECK(format_number(123456789012.0) == "123456789012");
  CHECK(format_number(1.0 / 3.0) == "0.3333333333333333");
  for (double v : {2.0, -3.5, 0.1, 1.0 / 3.0, 1e20, -1e-7, 5e-324, 1e12, -1e12, 1.7976931348623157e308, -0.0,
                   std::nextafter(1.0, 2.0), 4.35, 2.5e-8}) {
    INFO(format_number(v));
    CHECK(same_bits(read_back(v), v));
  }
}

TEST_CASE("format_number refuses non-finite values", "[printer]") {
  CHECK_THROWS_AS(format_number(std::numeric_limits<double>::quiet_NaN()), UsageError);
  CHECK_THROWS_AS(format_number(std::numeric_limits<double>::infinity()), UsageError);
  CHECK_THROWS_AS(format_number(-std::numeric_limits<double>::infinity()), UsageError);
}

TEST_CASE("format_number round-trips random doubles", "[printer]") {
  Rng rng(99);
  for (int i = 0; i < 20000; ++i) {
    uint64_t bits = rng.next();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    if (!std::isfinite(v)) continue;
    INFO(format_number(v));
    REQUIRE(same_bits(read_back(v), v));
  }
}

TEST_CASE("print_genome canonical forms", "[printer]") {
  OperatorSet ops = print_ops();
  auto canon = [&](const char* text) { return print_genome(read_genome(text, ops), ops); };
  CHECK(canon("2") == "2");
  CHECK(canon("time") == "time");
  CHECK(canon("(pos y root)") == "(pos y root)");
  CHECK(canon("(+ (abs (pos y root)) 2.5)") == "(+ (abs (pos y root)) 2.5)");
  CHECK(canon("(iflz time 1 -1)") == "(iflz time 1 -1)");
  CHECK(canon("(neg (sin (cos (min 1 (max 2 3)))))") == "(neg (sin (cos (min 1 (max 2 3)))))");
  // Hand-built genome: (- time (* 0.5 (angle z left-shoulder))).
  Genome g;
  Node t;
  t.kind = NodeKind::Input;
  t.slot = 0;
  Node half;
  half.value = 0.5;
  Node ang;
  ang.kind = NodeKind::Input;
  ang.slot = 3;
  Node mul;
  mul.kind = NodeKind::Apply;
  mul.op = Op::Mul;
  Node sub;
  sub.kind = NodeKind::Apply;
  sub.op = Op::Sub;
  g.nodes = {t, half, ang, mul, sub};
  recompute_lengths(g);
  CHECK(print_genome(g, ops) == "(- time (* 0.5 (angle z left-shoulder)))");
}

TEST_CASE("print(read(text)) is a fixed point on non-canonical text", "[printer]") {
  OperatorSet ops = print_ops();
  struct Case {
    const char* text;
    const char* canonical;
  };
  const Case cases[] = {
      {"  ( +\n\t time\t\t  2.50 )  ", "(+ time 2.5)"},
      {"(abs ; comment\r\n (  pos   y root ) )", "(abs (pos y root))"},
      {"(* +1e-3 .5)", "(* 0.001 0.5)"},
      {"(- 5. 1E2)", "(- 5 100)"},
      {"(iflz\n  (> time 0002)\n  -0.0\n  (angle   z   left-shoulder))", "(iflz (> time 2) -0 (angle z left-shoulder))"},
      {"(/ 100000000000 1e-7)", "(/ 1e+11 1e-07)"},
  };
  for (const auto& c : cases) {
    INFO(c.text);
    std::string once = print_genome(read_genome(c.text, ops), ops);
    CHECK(once == c.canonical);
    CHECK(print_genome(read_genome(once, ops), ops) == once);
  }
}

TEST_CASE("read(print(g)) == g over 10,000 random genomes", "[printer][property]") {
  OperatorSet ops = print_ops();
  ops.const_min = -1e6;  // wide constants exercise exponents and long mantissas
  ops.const_max = 1e6;
  Rng rng(2024);
  size_t total_nodes = 0;
  for (size_t i = 0; i < 10000; ++i) {
    LimitType type = i % 3 == 0 ? LimitType::Size : LimitType::Depth;
    Genome g = type == LimitType::Size ? ramped(rng, ops, type, 1, 60, i) : ramped(rng, ops, type, 1, 7, i);
    total_nodes += g.size();
    std::string text = print_genome(g, ops);
    Genome back = read_genome(text, ops);
    INFO("genome " << i << ": " << text);
    REQUIRE(back == g);
    REQUIRE(print_genome(back, ops) == text);
  }
  CHECK(total_nodes > 10000 * 3);  // the sample is not just terminals
}

TEST_CASE("printing a genome nested 100,000 deep does not crash", "[printer]") {
  OperatorSet ops = print_ops();
  const size_t depth = 100000;
  Genome g;
  Node leaf;
  leaf.kind = NodeKind::Input;
  leaf.slot = 0;
  g.nodes.push_back(leaf);
  for (size_t i = 0; i < depth; ++i) {
    Node n;
    n.kind = NodeKind::Apply;
    n.op = Op::Abs;
    n.length = static_cast<uint32_t>(i + 2);
    g.nodes.push_back(n);
  }
  std::string text = print_genome(g, ops);
  REQUIRE(text.size() == depth * 6 + 4);  // "(abs " and ")" per level, "time"
  CHECK(text.compare(0, 10, "(abs (abs ") == 0);
  CHECK(text.compare(depth * 5, 4, "time") == 0);
  CHECK(text.back() == ')');
  // Reading back is bounded by max_depth; check it on a shallower chain.
  Genome shallow;
  shallow.nodes.assign(g.nodes.begin(), g.nodes.begin() + 2001);
  ReadOptions opt;
  opt.max_depth = 2000;
  CHECK(read_genome(print_genome(shallow, ops), ops, opt) == shallow);
}

TEST_CASE("print_genome rejects broken genomes", "[printer]") {
  OperatorSet ops = print_ops();
  CHECK_THROWS_AS(print_genome(Genome{}, ops), UsageError);
  Genome bad_slot;
  Node in;
  in.kind = NodeKind::Input;
  in.slot = 9;
  bad_slot.nodes = {in};
  CHECK_THROWS_AS(print_genome(bad_slot, ops), UsageError);
  Genome short_apply;  // (+ ?) with one node missing
  Node one;
  one.value = 1;
  Node add;
  add.kind = NodeKind::Apply;
  add.op = Op::Add;
  add.length = 2;
  short_apply.nodes = {one, add};
  CHECK_THROWS_AS(print_genome(short_apply, ops), UsageError);
}
