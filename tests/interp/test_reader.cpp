// Tests of the S-expression reader: data, genomes, positions and every error.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <string>

#include "interp/interp.hpp"

using namespace evo;

namespace {

/// The operator set the reader tests use: the thesis's set with a few inputs.
OperatorSet test_ops() { return thesis_operators({"time", "(pos x root)", "(pos y root)", "(angle z left-shoulder)"}); }

/// Reads `text` as a genome expecting a ParseError; returns it.
ParseError genome_error(std::string_view text, const ReadOptions& opt = {}) {
  try {
    read_genome(text, test_ops(), opt);
  } catch (const ParseError& e) {
    return e;
  }
  FAIL("expected a ParseError for: " << std::string(text));
  throw;  // unreachable
}

/// Reads `text` as data expecting a ParseError; returns it.
ParseError data_error(std::string_view text, const ReadOptions& opt = {}) {
  try {
    read_data(text, opt);
  } catch (const ParseError& e) {
    return e;
  }
  FAIL("expected a ParseError for data: " << std::string(text).substr(0, 80));
  throw;  // unreachable
}

/// Checks a ParseError's position and that its message contains `part`.
void check_error(const ParseError& e, int line, int column, const std::string& part) {
  INFO("error: " << e.what());
  CHECK(e.line() == line);
  CHECK(e.column() == column);
  CHECK_THAT(e.message(), Catch::Contains(part));
}

/// The value of a single number datum.
double number_of(std::string_view text) {
  auto d = read_data(text);
  REQUIRE(d.size() == 1);
  REQUIRE(d[0].kind == Datum::Kind::Number);
  return d[0].number;
}

}  // namespace

TEST_CASE("read_data reads symbols, numbers and nested lists with positions", "[reader]") {
  auto d = read_data("(+ (abs x) -2.5)\n  foo");
  REQUIRE(d.size() == 2);
  REQUIRE(d[0].kind == Datum::Kind::List);
  CHECK(d[0].line == 1);
  CHECK(d[0].column == 1);
  REQUIRE(d[0].items.size() == 3);
  CHECK(d[0].items[0].kind == Datum::Kind::Symbol);
  CHECK(d[0].items[0].text == "+");
  CHECK(d[0].items[1].kind == Datum::Kind::List);
  CHECK(d[0].items[1].column == 4);
  CHECK(d[0].items[1].items[1].text == "x");
  CHECK(d[0].items[1].items[1].column == 9);
  CHECK(d[0].items[2].kind == Datum::Kind::Number);
  CHECK(d[0].items[2].number == -2.5);
  CHECK(d[0].items[2].text == "-2.5");
  CHECK(d[0].items[2].column == 12);
  CHECK(d[1].kind == Datum::Kind::Symbol);
  CHECK(d[1].text == "foo");
  CHECK(d[1].line == 2);
  CHECK(d[1].column == 3);
}

TEST_CASE("number forms", "[reader]") {
  CHECK(number_of("2") == 2.0);
  CHECK(number_of("-3.5") == -3.5);
  CHECK(number_of("+1e-3") == 1e-3);
  CHECK(number_of(".5") == 0.5);
  CHECK(number_of("5.") == 5.0);
  CHECK(number_of("-.25") == -0.25);
  CHECK(number_of("1E3") == 1000.0);
  CHECK(number_of("1e+20") == 1e20);
  CHECK(number_of("1e-07") == 1e-7);
  CHECK(number_of("007") == 7.0);
  CHECK(std::signbit(number_of("-0")));
  CHECK(number_of("5e-324") > 0.0);  // the smallest denormal reads
  // Symbols that merely contain signs or digits.
  for (const char* s : {"-", "+", "->", "x1", "e5", "left-shoulder-z", "nan", "inf", "-inf", "+nan"}) {
    auto d = read_data(s);
    REQUIRE(d.size() == 1);
    CHECK(d[0].kind == Datum::Kind::Symbol);
    CHECK(d[0].text == s);
  }
}

TEST_CASE("bad numbers are errors at the number", "[reader][errors]") {
  check_error(data_error("(+ 1.2.3 2)"), 1, 4, "bad number 1.2.3");
  check_error(data_error("(abs 1e)"), 1, 6, "bad number 1e");
  check_error(data_error("  --4"), 1, 3, "bad number --4");
  check_error(data_error("\n 1x"), 2, 2, "bad number 1x");
  check_error(data_error("1e+"), 1, 1, "bad number 1e+");
  check_error(data_error("-.5.5"), 1, 1, "bad number -.5.5");
  // Without a digit after the leading signs and dots an atom is a symbol.
  CHECK(read_data("..")[0].kind == Datum::Kind::Symbol);
}

TEST_CASE("non-finite and out-of-range constants are rejected", "[reader][errors]") {
  check_error(data_error("(abs 1e400)"), 1, 6, "out of range");
  check_error(data_error("-1e400"), 1, 1, "out of range");
  check_error(data_error("1e-400"), 1, 1, "out of range");
  // Finite doubles beyond kValueLimit are data but not genome constants.
  CHECK(number_of("1e13") == 1e13);
  check_error(genome_error("(+ time 1e13)"), 1, 9, "outside [-1e+12, 1e+12]");
  check_error(genome_error("-1000000000001"), 1, 1, "outside");
  CHECK(read_genome("1e12", test_ops()).nodes[0].value == kValueLimit);
  CHECK(read_genome("-1e12", test_ops()).nodes[0].value == -kValueLimit);
  // nan/inf are symbols, never numbers.
  check_error(genome_error("(+ time nan)"), 1, 9, "unknown input nan");
  check_error(genome_error("(+ time -inf)"), 1, 9, "non-finite numbers are not allowed");
  check_error(genome_error("inf"), 1, 1, "unknown input inf");
}

TEST_CASE("comments run to the end of the line", "[reader]") {
  auto d = read_data("; leading comment\n(a ; inside\n b) ; trailing\n; last line without newline");
  REQUIRE(d.size() == 1);
  REQUIRE(d[0].items.size() == 2);
  CHECK(d[0].line == 2);
  CHECK(d[0].items[1].text == "b");
  CHECK(d[0].items[1].line == 3);
  CHECK(d[0].items[1].column == 2);
  CHECK(read_data("; only a comment").empty());
  CHECK(read_data("a;b").size() == 1);  // ';' ends an atom
}

TEST_CASE("CRLF and tabs read with the right positions", "[reader]") {
  std::string text = "(+\r\n\ttime\r\n\t\t(abs 2))\r\n";
  auto d = read_data(text);
  REQUIRE(d.size() == 1);
  REQUIRE(d[0].items.size() == 3);
  CHECK(d[0].items[1].text == "time");  // no stray CR in symbols
  CHECK(d[0].items[1].line == 2);
  CHECK(d[0].items[1].column == 2);  // a tab counts as one column
  CHECK(d[0].items[2].line == 3);
  CHECK(d[0].items[2].column == 3);
  Genome g = read_genome(text, test_ops());
  CHECK(print_genome(g, test_ops()) == "(+ time (abs 2))");
  // Errors after CRLF lines are positioned correctly too.
  check_error(genome_error("(+ time\r\n\t(abs))"), 2, 2, "abs expects 1 argument, got 0");
  check_error(data_error("a\r\nb\r\n  1.2.3\r\n"), 3, 3, "bad number");
}

TEST_CASE("columns count code points, not bytes", "[reader]") {
  // "é" is two bytes, "€" three: the symbol after them is at column 4.
  auto d = read_data("é€ x");
  REQUIRE(d.size() == 2);
  CHECK(d[0].text == "é€");
  CHECK(d[1].column == 4);
  check_error(data_error("(λ 1.2.3)"), 1, 4, "bad number");
}

TEST_CASE("first_line and first_column offset positions", "[reader]") {
  ReadOptions opt;
  opt.first_line = 10;
  opt.first_column = 5;
  opt.file = "embedded.gp";
  auto e = data_error("(a 1.2.3)\n  2..", opt);
  check_error(e, 10, 8, "bad number 1.2.3");
  CHECK(e.file() == "embedded.gp");
  CHECK_THAT(std::string(e.what()), Catch::StartsWith("embedded.gp:10:8: "));
  check_error(data_error("a\n 2..", opt), 11, 2, "bad number 2..");  // later lines start at column 1
}

TEST_CASE("unbalanced parentheses", "[reader][errors]") {
  // Unclosed: reported at the "(" that is still open.
  check_error(data_error("(+ 1\n  (abs 2)"), 1, 1, "unclosed \"(\" opened at line 1, column 1");
  check_error(data_error("(a (b (c)\n"), 1, 4, "unclosed");
  check_error(data_error("(a (b (c)\n"), 1, 4, "expected \")\"");
  // A "(" beginning a line no further right than a list still open from an earlier line: that
  // list is the likely one missing its ")" (not the outermost, which stays open to the end).
  check_error(data_error("(a (b\n     (c 1)\n   (d 2))"), 1, 4,
              "still open at line 3, column 4, where a form starts indented no further than this one");
  check_error(data_error("(define (f x)\n  (let ((y 2))\n    (+ x y)\n(display 1)\n"), 2, 3, "line 4, column 1");
  check_error(genome_error("(+ (* time\n      (abs time)\n   (- time 1))"), 1, 4, "still open at line 3, column 4");
  // Deeper lines and the same line are no contradiction; then the outermost open list.
  check_error(data_error("(a (b (c)\n        (d))"), 1, 1, "opened at line 1, column 1");
  // Unexpected ")".
  check_error(data_error("(a b))"), 1, 6, "unexpected \")\"");
  check_error(data_error("\n  )"), 2, 3, "unexpected \")\"");
  check_error(genome_error("(+ time 1))"), 1, 11, "unexpected \")\"");
}

/// The 1-based column of the first `needle` in the one-line `text`, plus `plus`.
int column_of(std::string_view text, std::string_view needle, int plus = 0) {
  const size_t at = text.find(needle);
  REQUIRE(at != std::string_view::npos);
  return static_cast<int>(at) + 1 + plus;
}

TEST_CASE("a missing \")\" on one line: the list that goes past its operator's arity", "[reader][errors]") {
  // (sin (pos x root)) 0.5 written without the first ")": sin swallows the 0.5 and + stays open.
  const std::string one = "(+ (sin (pos x root) 0.5)";
  auto e = data_error(one);
  check_error(e, 1, column_of(one, " 0.5"), "expected \")\" after the 1 argument of sin: sin takes 1, but the (sin "
                                           "opened at line 1, column 4 goes on to a 2nd argument at line 1, column 22");
  CHECK_THAT(e.message(), Catch::Contains("a list is still open at the end of the input"));
  // Through read_genome (the operator set plays no part: the text does not balance).
  check_error(genome_error(one), 1, 21, "after the 1 argument of sin");
  // Arity 2 and 3; of several lists past their arity, the one whose argument too many comes first.
  const std::string two = "(iflz time (- time 1 2) 3 4";
  check_error(data_error(two), 1, column_of(two, " 2)"), "after the 2 arguments of -: - takes 2, but the (- opened at "
                                                          "line 1, column 12 goes on to a 3rd argument");
  const std::string three = "(* (iflz time 1 2 3) (abs time 4)";
  check_error(data_error(three), 1, column_of(three, " 3)"), "after the 3 arguments of iflz: iflz takes 3, but the "
                                                              "(iflz opened at line 1, column 4 goes on to a 4th");
  // Embedded text keeps its first line and column.
  ReadOptions at_5_10;
  at_5_10.first_line = 5;
  at_5_10.first_column = 10;
  check_error(data_error(one, at_5_10), 5, 30, "the (sin opened at line 5, column 13");
  // After a byte order mark (skipped: the "(" is at column 1).
  check_error(data_error("\xEF\xBB\xBF(+ (sin time 1)"), 1, 13, "after the 1 argument of sin");
  // A list that does not go past its arity: the innermost list open at the end, as before (here
  // the ")" really is missing at the end).
  check_error(data_error("(dof x body (+ (sin (pos x root)) 0.5)"), 1, 1,
              "unclosed \"(\" opened at line 1, column 1: expected \")\" before end of input");
  // Heads that are not primitives have no arity.
  check_error(data_error("(a (b 1 2 3) (c"), 1, 14, "unclosed \"(\" opened at line 1, column 14");
  // A balanced text with a wrong arity is the genome reader's error, at the list.
  check_error(genome_error("(+ (abs time 1) 2)"), 1, 4, "abs expects 1 argument, got 2");
}

TEST_CASE("a missing \")\" over several lines: the layout first, then the arity inside it", "[reader][errors]") {
  // The cases the layout rule placed keep their place and message: the argument too many is
  // on the line that contradicts the layout, so no list went past its arity before it.
  check_error(genome_error("(+ (* time\n      (abs time)\n   (- time 1))"), 1, 4,
              "unclosed \"(\": the form opened here is still open at line 3, column 4, where a form starts indented "
              "no further than this one");
  check_error(data_error("(a (b\n     (c 1)\n   (d 2))"), 1, 4, "still open at line 3, column 4");
  // Inside the form the layout points at, a list past its arity earlier on is the closer place.
  auto e = genome_error("(+ (* (abs time 2)\n      time\n   (- time 1))");
  check_error(e, 1, 16, "after the 1 argument of abs");
  CHECK_THAT(e.message(), Catch::Contains("a form is still open at line 3, column 4, where a form starts indented"));
}

TEST_CASE("unknown operators list the set", "[reader][errors]") {
  auto e = genome_error("(+ time (foo 1 2))");
  check_error(e, 1, 10, "unknown operator foo");
  CHECK_THAT(e.message(), Catch::Contains("+ - * / abs iflz > <"));
  // A known primitive that is not in the set.
  check_error(genome_error("(sin time)"), 1, 2, "unknown operator sin (not in this operator set)");
  check_error(genome_error("(1 2)"), 1, 2, "expected an operator");
  check_error(genome_error("((abs 1) 2)"), 1, 2, "expected an operator");
  check_error(genome_error("()"), 1, 1, "empty list");
}

TEST_CASE("unknown inputs list known inputs", "[reader][errors]") {
  auto e = genome_error("(+ 1\n   (pos y rooot))");
  check_error(e, 2, 4, "unknown input (pos y rooot)");
  CHECK_THAT(e.message(), Catch::Contains("(pos x root)"));
  CHECK_THAT(e.message(), Catch::Contains("(pos y root)"));
  auto e2 = genome_error("(abs tme)");
  check_error(e2, 1, 6, "unknown input tme");
  CHECK_THAT(e2.message(), Catch::Contains("time"));
  check_error(genome_error("(pos (y) root)"), 1, 1, "unknown input (pos ...)");
}

TEST_CASE("wrong arity", "[reader][errors]") {
  check_error(genome_error("(iflz time 1)"), 1, 1, "iflz expects 3 arguments, got 2");
  check_error(genome_error("  (abs 1 2)"), 1, 3, "abs expects 1 argument, got 2");
  check_error(genome_error("(+ 1 (* 2))"), 1, 6, "* expects 2 arguments, got 1");
}

TEST_CASE("an operator used as a terminal is an error", "[reader][errors]") {
  check_error(genome_error("(+ abs 1)"), 1, 4, "operator abs used as a terminal");
  check_error(genome_error("+"), 1, 1, "operator + used as a terminal");
  check_error(genome_error("(abs sin)"), 1, 6, "operator sin used as a terminal");
}

TEST_CASE("trailing data and empty input", "[reader][errors]") {
  check_error(genome_error("(+ time 1) 2"), 1, 12, "trailing data after the genome");
  check_error(genome_error("1\n(abs 2)"), 2, 1, "trailing data");
  check_error(genome_error(""), 1, 1, "expected a genome");
  check_error(genome_error("  ; nothing here\n  "), 2, 3, "expected a genome");
}

TEST_CASE("invalid UTF-8 is reported at the offending byte", "[reader][errors]") {
  check_error(data_error("(a \xC0\xAF)"), 1, 4, "invalid UTF-8 (overlong");
  check_error(data_error("ab\n x\xE0\x80\x80"), 2, 3, "overlong");
  check_error(data_error("(a\n  \xED\xA0\x80)"), 2, 3, "surrogate");
  check_error(data_error("é \xE2\x82"), 1, 3, "truncated");
  check_error(data_error("x \xE2\x82 y"), 1, 3, "truncated");
  check_error(data_error("\x80"), 1, 1, "continuation byte");
  check_error(data_error("; comment \xFF\n"), 1, 11, "invalid UTF-8");
  check_error(data_error("\xF4\x90\x80\x80"), 1, 1, "above U+10FFFF");
  CHECK_THAT(data_error("ab\xC3").message(), Catch::Contains("byte offset 2"));
  // Valid 4-byte sequences are fine.
  CHECK(read_data("\xF0\x9F\x98\x80").size() == 1);
}

TEST_CASE("control characters are rejected", "[reader][errors]") {
  check_error(data_error(std::string("(a \x01)")), 1, 4, "control character U+0001");
  check_error(data_error(std::string("a\0b", 3)), 1, 2, "control character U+0000");
}

TEST_CASE("nesting limit", "[reader][errors]") {
  SECTION("1,000,000 nested parens give the depth error, not a crash") {
    std::string deep(1000000, '(');
    check_error(data_error(deep), 1, 1001, "nesting deeper than the limit of 1000");
    check_error(genome_error(deep), 1, 1001, "nesting deeper");
  }
  SECTION("a genome nested exactly to the limit reads; one more level fails") {
    auto nest = [](int levels) {
      std::string s;
      for (int i = 0; i < levels; ++i) s += "(abs ";
      s += "time";
      s += std::string(static_cast<size_t>(levels), ')');
      return s;
    };
    Genome g = read_genome(nest(1000), test_ops());
    CHECK(g.size() == 1001);
    CHECK(g.nodes.back().length == 1001);
    CHECK(g.nodes.front().kind == NodeKind::Input);
    check_error(genome_error(nest(1001)), 1, 5001, "nesting deeper");
  }
  SECTION("max_depth is configurable") {
    ReadOptions opt;
    opt.max_depth = 2;
    CHECK_NOTHROW(read_data("((a))", opt));
    check_error(data_error("(((a)))", opt), 1, 3, "limit of 2");
  }
}

TEST_CASE("datum_to_genome builds postfix genomes", "[reader]") {
  OperatorSet ops = test_ops();
  Genome g = read_genome("(iflz (pos y root) (* time 2) (abs -1))", ops);
  REQUIRE(g.size() == 7);
  CHECK(g.nodes[0].kind == NodeKind::Input);
  CHECK(g.nodes[0].slot == 2);
  CHECK(g.nodes[1].kind == NodeKind::Input);
  CHECK(g.nodes[1].slot == 0);
  CHECK(g.nodes[2].kind == NodeKind::Const);
  CHECK(g.nodes[2].value == 2.0);
  CHECK(g.nodes[3].kind == NodeKind::Apply);
  CHECK(g.nodes[3].op == Op::Mul);
  CHECK(g.nodes[3].length == 3);
  CHECK(g.nodes[5].op == Op::Abs);
  CHECK(g.nodes[5].length == 2);
  CHECK(g.nodes[4].value == -1.0);
  CHECK(g.nodes[6].op == Op::Iflz);
  CHECK(g.nodes[6].length == 7);
  CHECK_NOTHROW(g.validate(ops));
  double in[4] = {1.0, 0.0, -3.0, 0.0};
  CHECK(eval_reference(g, in) == 2.0);
  in[2] = 3.0;
  CHECK(eval_reference(g, in) == 1.0);
  // Input names written with extra spaces or numbers in other spellings are the same input.
  OperatorSet ops2 = thesis_operators({"(sensor 2)"});
  Genome h = read_genome("( sensor   2.0 )", ops2);
  REQUIRE(h.size() == 1);
  CHECK(h.nodes[0].kind == NodeKind::Input);
  // A file name reaches errors from datum_to_genome.
  auto d = read_data("\n (abs q)");
  try {
    datum_to_genome(d[0], ops, "g.gp");
    FAIL("no error");
  } catch (const ParseError& e) {
    CHECK(e.file() == "g.gp");
    check_error(e, 2, 7, "unknown input q");
  }
}
