// Tests of .gp controller files: reading, writing, errors and golden files.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <string>

#include "interp/interp.hpp"
#include "tests/interp/sims_inputs.hpp"

using namespace evo;
using evo::test::sims_inputs;

namespace {


/// The resolver the tests use: knows "sims" and "stick" (one input, "time").
std::vector<std::string> resolve(const std::string& creature) {
  if (creature == "sims") return sims_inputs();
  if (creature == "stick") return {"time"};
  throw UsageError("unknown creature '" + creature + "'; known creatures: sims stick");
}

/// The path of a file under tests/data.
std::string data_path(const std::string& name) { return std::string(EVO_TEST_DATA) + "/" + name; }

/// Reads a .gp text expecting a ParseError; returns it.
ParseError file_error(std::string_view text, const std::string& file = "bad.gp") {
  ReadOptions opt;
  opt.file = file;
  try {
    read_controller_file(text, resolve, opt);
  } catch (const ParseError& e) {
    return e;
  }
  FAIL("expected a ParseError for: " << std::string(text));
  throw;  // unreachable
}

/// Checks a ParseError's position and that its message contains `part`.
void check_error(const ParseError& e, int line, int column, const std::string& part) {
  INFO("error: " << e.what());
  CHECK(e.line() == line);
  CHECK(e.column() == column);
  CHECK_THAT(e.message(), Catch::Contains(part));
}

/// Field-by-field equality of two controller files.
void check_same(const ControllerFile& a, const ControllerFile& b) {
  CHECK(a.creature == b.creature);
  CHECK(a.operators == b.operators);
  CHECK(a.const_min == b.const_min);
  CHECK(a.const_max == b.const_max);
  CHECK(a.controller.dofs == b.controller.dofs);
  CHECK(a.controller == b.controller);
  CHECK(a.meta == b.meta);
}

/// The canonical text of a datum (numbers via format_number), for comparing meta values.
std::string canonical(const Datum& d) {
  if (d.kind == Datum::Kind::Number) return format_number(d.number);
  if (d.kind == Datum::Kind::Symbol) return d.text;
  std::string r = "(";
  for (size_t i = 0; i < d.items.size(); ++i) r += (i ? " " : "") + canonical(d.items[i]);
  return r + ")";
}

const char* const kSmall =
    "(controller\n"
    "  (creature stick)\n"
    "  (operators + abs)\n"
    "  (dof hip (+ time 1))\n"
    "  (dof knee (abs 2)))\n";

}  // namespace

TEST_CASE("read_controller_file reads every form", "[controller_file]") {
  ControllerFile f = read_controller_file(
      "; comments allowed\n"
      "(controller\n"
      "  (creature sims)\n"
      "  (operators + - * / abs iflz > <)\n"
      "  (constants -2 3.5)\n"
      "  (dof left-shoulder-z (* (abs (pos y root)) 2))\n"
      "  (dof left-shoulder-y 0.5)\n"
      "  (meta (fitness 3.21) (generation 42) (seed 7) (parents 12 40) (empty)))\n",
      resolve);
  CHECK(f.creature == "sims");
  CHECK(f.operators == std::vector<std::string>{"+", "-", "*", "/", "abs", "iflz", ">", "<"});
  CHECK(f.const_min == -2.0);
  CHECK(f.const_max == 3.5);
  REQUIRE(f.controller.dofs == std::vector<std::string>{"left-shoulder-z", "left-shoulder-y"});
  REQUIRE(f.controller.genomes.size() == 2);
  OperatorSet ops = file_operator_set(f, sims_inputs());
  CHECK(print_genome(f.controller.genomes[0], ops) == "(* (abs (pos y root)) 2)");
  CHECK(print_genome(f.controller.genomes[1], ops) == "0.5");
  using KV = std::pair<std::string, std::string>;
  CHECK(f.meta == std::vector<KV>{{"fitness", "3.21"}, {"generation", "42"}, {"seed", "7"}, {"parents", "12 40"},
                                  {"empty", ""}});
  CHECK(ops.has(Op::Iflz));
  CHECK_FALSE(ops.has(Op::Sin));
  CHECK(ops.const_min == -2.0);
  CHECK(ops.const_max == 3.5);
}

TEST_CASE("(sensors GROUP ...) names the sensor groups for the resolver and writes back", "[controller_file]") {
  // A resolver in the host's manner: "stick" offers "time", and "(pitch root)" with balance.
  std::optional<std::vector<std::string>> seen;
  FigureInputResolver figure = [&](const std::string& creature, const std::optional<std::vector<std::string>>& sensors) {
    if (creature != "stick") throw UsageError("unknown creature '" + creature + "'");
    seen = sensors;
    std::vector<std::string> in{"time"};
    if (sensors) {
      for (const std::string& g : *sensors)
        if (g == "balance") in.push_back("(pitch root)");
        else throw UsageError("unknown sensor group " + g);
    }
    return in;
  };
  const std::string text =
      "(controller\n  (creature stick)\n  (sensors balance)\n  (operators + -)\n  (constants -5 5)\n"
      "  (dof a (pitch root)))\n";
  const ControllerFile f = read_controller_file(text, figure);
  REQUIRE(f.sensors.has_value());
  CHECK(*f.sensors == std::vector<std::string>{"balance"});
  CHECK(seen == f.sensors);
  const OperatorSet ops = file_operator_set(f, {"time", "(pitch root)"});
  CHECK(write_controller_file(f, ops) == text);
  // Without the form the resolver hears none, and the writer writes none.
  ControllerFile plain = read_controller_file("(controller (creature stick) (operators + -) (dof a time))", figure);
  CHECK_FALSE(plain.sensors.has_value());
  CHECK_FALSE(seen.has_value());
  CHECK(write_controller_file(plain, file_operator_set(plain, {"time"})).find("sensors") == std::string::npos);
  // Errors: at the form (the resolver's words), a repeated group, a second form.
  ReadOptions opt;
  opt.file = "s.gp";
  try {
    read_controller_file("(controller (creature stick)\n (sensors gait) (operators +) (dof a time))", figure, opt);
    FAIL("expected a ParseError");
  } catch (const ParseError& e) {
    CHECK(e.line() == 2);
    CHECK(e.column() == 2);
    CHECK_THAT(e.message(), Catch::Contains("unknown sensor group gait"));
  }
  check_error(file_error("(controller (creature sims) (sensors balance balance) (operators +) (dof a time))"), 1, 46,
              "sensor group balance is given twice");
  check_error(file_error("(controller (creature sims) (sensors) (sensors) (operators +) (dof a time))"), 1, 39,
              "sensors");
  ControllerFile twice = plain;
  twice.sensors = std::vector<std::string>{"balance", "balance"};
  CHECK_THROWS_AS(write_controller_file(twice, file_operator_set(plain, {"time"})), UsageError);
}

TEST_CASE("constants default to -5..5 and forms may come in any order", "[controller_file]") {
  ControllerFile f = read_controller_file("(controller (dof a (abs time)) (operators abs) (creature stick))", resolve);
  CHECK(f.const_min == -5.0);
  CHECK(f.const_max == 5.0);
  CHECK(f.meta.empty());
  REQUIRE(f.controller.genomes.size() == 1);
  CHECK(f.controller.genomes[0].size() == 2);
}

TEST_CASE("write then read gives the same controller file", "[controller_file]") {
  ControllerFile f = read_controller_file(kSmall, resolve);
  f.meta = {{"fitness", "-1.5"}, {"parents", "3 4"}, {"tag", "(a (b 2))"}};
  f.const_min = -0.25;
  OperatorSet ops = file_operator_set(f, resolve("stick"));
  std::string text = write_controller_file(f, ops);
  CHECK(text ==
        "(controller\n"
        "  (creature stick)\n"
        "  (operators + abs)\n"
        "  (constants -0.25 5)\n"
        "  (dof hip (+ time 1))\n"
        "  (dof knee (abs 2))\n"
        "  (meta\n"
        "    (fitness -1.5)\n"
        "    (parents 3 4)\n"
        "    (tag (a (b 2)))))\n");
  ControllerFile back = read_controller_file(text, resolve);
  check_same(back, f);
  CHECK(write_controller_file(back, ops) == text);
}

TEST_CASE("round trip of random controllers", "[controller_file]") {
  OperatorSet ops = thesis_operators(sims_inputs());
  std::vector<std::string> dofs{"left-shoulder-z", "left-shoulder-y", "left-elbow",
                                "right-shoulder-z", "right-shoulder-y", "right-elbow"};
  Limits limits;
  for (uint64_t seed = 0; seed < 200; ++seed) {
    Rng rng(seed);
    ControllerFile f;
    f.creature = "sims";
    f.operators = {"+", "-", "*", "/", "abs", "iflz", ">", "<"};
    f.controller = random_controller(rng, dofs, ops, limits, seed);
    f.meta = {{"seed", format_number(static_cast<double>(seed))}};
    std::string text = write_controller_file(f, ops);
    ControllerFile back = read_controller_file(text, resolve);
    INFO(text);
    REQUIRE(back.controller == f.controller);
    REQUIRE(back.meta == f.meta);
    REQUIRE(write_controller_file(back, ops) == text);
  }
}

TEST_CASE("write_controller_file canonicalises meta values and rejects bad ones", "[controller_file]") {
  ControllerFile f = read_controller_file(kSmall, resolve);
  OperatorSet ops = file_operator_set(f, resolve("stick"));
  f.meta = {{"fitness", "  3.210 "}};
  ControllerFile back = read_controller_file(write_controller_file(f, ops), resolve);
  REQUIRE(back.meta.size() == 1);
  CHECK(back.meta[0].second == "3.21");
  f.meta = {{"broken", "(a"}};
  CHECK_THROWS_AS(write_controller_file(f, ops), UsageError);
  f.meta = {{"two words", "1"}};
  CHECK_THROWS_AS(write_controller_file(f, ops), UsageError);
  f.meta.clear();
  f.controller.dofs.push_back("extra");  // no genome for it
  CHECK_THROWS_AS(write_controller_file(f, ops), UsageError);
  f.controller.dofs.pop_back();
  f.controller.dofs[1] = "hip";  // duplicate
  CHECK_THROWS_AS(write_controller_file(f, ops), UsageError);
}

// Issue 35, item 12: the one name rule every layer applies to DOF, body and creature names.
TEST_CASE("is_name_text: the names a .gp file and Scheme's reader hold as one symbol", "[controller_file]") {
  for (const char* good : {"f", "left-shoulder-z", "Hips", "a/b", "*x*", "<y>", "mixamorig:Hips", "x.y", "+", "-", "...",
                           "caf\xc3\xa9"})
    CHECK(is_name_text(good));
  for (const std::string bad : {std::string(""), std::string("a(b"), std::string("a)"), std::string("a b"), std::string("a\tb"),
                                std::string("a\nb"), std::string("a;b"), std::string("a\"b"), std::string("a'b"),
                                std::string("a`b"), std::string("a,b"), std::string("#t"), std::string("a#b"),
                                std::string("a|b"), std::string("a\\b"), std::string("a\x01b"), std::string("a\x7f"),
                                std::string("1"), std::string("-1.5"), std::string(".5"), std::string("1e3"), std::string("."),
                                std::string("a\0b", 3)})
    CHECK_FALSE(is_name_text(bad));
  CHECK(quoted_name("a\x1b[31m\"\\\n") == "\"a\\x1b[31m\\\"\\\\\\n\"");
}

TEST_CASE("write_controller_file refuses a DOF or creature name outside the name rule", "[controller_file]") {
  ControllerFile f = read_controller_file(kSmall, resolve);
  OperatorSet ops = file_operator_set(f, resolve("stick"));
  for (const char* bad : {"a(b", "a'b", "x*\\\n/"}) {
    ControllerFile g = f;
    g.controller.dofs[0] = bad;
    CHECK_THROWS_AS(write_controller_file(g, ops), UsageError);
    g = f;
    g.creature = bad;
    CHECK_THROWS_AS(write_controller_file(g, ops), UsageError);
  }
}

TEST_CASE("hand-edited file with comments, tabs and CRLF", "[controller_file]") {
  std::string text =
      "; edited by hand\r\n"
      "(controller\t; the form\r\n"
      "\t(creature stick)\r\n"
      "\t(operators + abs) ; few\r\n"
      "\t(dof hip\r\n"
      "\t\t(+   time\t1.0))\r\n"
      "\t(dof knee (abs 2)))\r\n";
  ControllerFile f = read_controller_file(text, resolve);
  ControllerFile small = read_controller_file(kSmall, resolve);
  check_same(f, small);
  // Errors in such a file are positioned in characters on the right line.
  std::string bad = text;
  bad.replace(bad.find("(abs 2)"), 7, "(abs 2 3)");
  check_error(file_error(bad), 7, 12, "abs expects 1 argument, got 2");
}

TEST_CASE("controller file errors carry file, line and column", "[controller_file][errors]") {
  SECTION("empty file or not a controller form") {
    check_error(file_error("; nothing\n"), 1, 1, "expected a (controller ...) form");
    check_error(file_error("\n  (creature sims)"), 2, 3, "expected a (controller ...) form");
    check_error(file_error("controller"), 1, 1, "expected a (controller ...) form");
  }
  SECTION("trailing data after the controller form") {
    check_error(file_error(std::string(kSmall) + "\n(dof x 1)\n"), 7, 1, "trailing data after the controller form");
  }
  SECTION("unknown form") {
    auto e = file_error("(controller\n  (creature stick)\n  (operator + abs)\n  (dof hip 1))");
    check_error(e, 3, 4, "unknown form (operator ...)");
    CHECK_THAT(e.message(), Catch::Contains("creature, sensors, operators, constants, dof or meta"));
    CHECK(e.file() == "bad.gp");
    CHECK_THAT(std::string(e.what()), Catch::StartsWith("bad.gp:3:4: "));
    check_error(file_error("(controller (creature stick) (operators abs) 7 (dof a 1))"), 1, 46, "expected a form");
  }
  SECTION("repeated creature or operators") {
    check_error(file_error("(controller\n (creature stick)\n (creature sims)\n (operators abs)\n (dof a 1))"), 3, 2,
                "repeated (creature ...) form; the first is at line 2, column 2");
    check_error(file_error("(controller (creature stick) (operators abs)\n   (operators +) (dof a 1))"), 2, 4,
                "repeated (operators ...)");
    check_error(file_error("(controller (creature stick) (operators abs) (constants 0 1)\n (constants 0 1) (dof a 1))"),
                2, 2, "repeated (constants ...)");
  }
  SECTION("duplicate dof") {
    check_error(file_error("(controller (creature stick) (operators abs)\n  (dof hip 1)\n  (dof hip 2))"), 3, 8,
                "duplicate dof hip; first defined at line 2, column 8");
  }
  SECTION("missing forms") {
    check_error(file_error("\n(controller (operators abs) (dof a 1))"), 2, 1, "missing (creature NAME)");
    check_error(file_error("(controller (creature stick) (dof a 1))"), 1, 1, "missing (operators NAME...)");
    check_error(file_error("(controller (creature stick) (operators abs))"), 1, 1, "at least one (dof NAME GENOME)");
  }
  SECTION("unknown operator name in (operators ...)") {
    auto e = file_error("(controller (creature stick)\n  (operators + abz -) (dof a 1))");
    check_error(e, 2, 16, "unknown operator abz");
    CHECK_THAT(e.message(), Catch::Contains("abs iflz > < sin cos min max neg"));
    check_error(file_error("(controller (creature stick) (operators + +) (dof a 1))"), 1, 43, "operator + listed twice");
    check_error(file_error("(controller (creature stick) (operators) (dof a 1))"), 1, 30, "at least one operator");
    check_error(file_error("(controller (creature stick) (operators 1) (dof a 1))"), 1, 41, "expected an operator name");
  }
  SECTION("unknown creature") {
    auto e = file_error("(controller\n  (creature robot)\n  (operators abs)\n  (dof a 1))");
    check_error(e, 2, 13, "unknown creature robot");
    CHECK_THAT(e.message(), Catch::Contains("known creatures: sims stick"));
    check_error(file_error("(controller (creature 3) (operators abs) (dof a 1))"), 1, 23, "expected a creature name");
    check_error(file_error("(controller (creature a b) (operators abs) (dof a 1))"), 1, 13, "takes one name");
  }
  SECTION("bad genomes are positioned inside the file") {
    check_error(file_error("(controller (creature sims) (operators + abs)\n"
                           "  (dof a\n"
                           "     (+ time\n"
                           "        (abs (pos y rooot)))))"),
                4, 14, "unknown input (pos y rooot)");
    // The stick creature has no (pos ...) inputs at all, so "pos" reads as an operator.
    check_error(file_error("(controller (creature stick) (operators + abs)\n"
                           "  (dof a\n"
                           "     (+ time\n"
                           "        (abs (pos y root)))))"),
                4, 15, "unknown operator pos; operators: + abs");
    // An operator known to evo but not declared by the file.
    check_error(file_error("(controller (creature stick) (operators + abs)\n  (dof a (* time 2)))"), 2, 11,
                "unknown operator * (not in this operator set); operators: + abs");
    check_error(file_error("(controller (creature stick) (operators abs)\n  (dof a (abs 1e13)))"), 2, 15, "outside");
    check_error(file_error("(controller (creature stick) (operators abs)\n  (dof a))"), 2, 3, "takes a name and a genome");
    check_error(file_error("(controller (creature stick) (operators abs)\n  (dof (a) 1))"), 2, 8, "expected a DOF name");
  }
  SECTION("bad constants") {
    check_error(file_error("(controller (creature stick) (operators abs) (constants 1) (dof a 1))"), 1, 46,
                "(constants LO HI) takes two numbers");
    check_error(file_error("(controller (creature stick) (operators abs) (constants 1 x) (dof a 1))"), 1, 59,
                "expected a number");
    check_error(file_error("(controller (creature stick) (operators abs) (constants 2 1) (dof a 1))"), 1, 57,
                "LO <= HI");
    check_error(file_error("(controller (creature stick) (operators abs) (constants 0 2e12) (dof a 1))"), 1, 59,
                "outside");
  }
  SECTION("bad meta entries") {
    check_error(file_error("(controller (creature stick) (operators abs) (dof a 1)\n (meta fitness))"), 2, 8,
                "expected a meta entry (KEY VALUE...)");
  }
  SECTION("a missing \")\" is reported where the next section starts inside another form") {
    // The (dof hip ...) line lacks its ")": the (dof knee ...) after it opens inside it.
    auto e = file_error("(controller\n  (creature stick)\n  (operators + abs)\n  (dof hip (+ 1 (abs time))\n"
                        "  (dof knee 2)\n  (meta (note x)))\n");
    check_error(e, 4, 3, "still open where (dof starts at line 5, column 3");
    // A genome missing its ")" points at that genome, the innermost open form there.
    check_error(file_error("(controller\n  (creature stick)\n  (operators + abs)\n  (dof hip (+ 1 (abs time)\n"
                           "  (dof knee 2))\n"),
                4, 12, "still open where (dof starts at line 5, column 3");
    // Inside the form still open there, a list past its operator's arity is the closer place:
    // (abs time 1) should have been (abs time) 1.
    check_error(file_error("(controller\n  (creature stick)\n  (operators + abs)\n  (dof hip (+ (abs time 1))\n"
                           "  (dof knee 2))\n"),
                4, 24, "expected \")\" after the 1 argument of abs: abs takes 1, but the (abs opened at line 4, column "
                       "15 goes on to a 2nd argument at line 4, column 25; a form is still open where (dof starts at "
                       "line 5, column 3");
    // The last section missing its ")": nothing starts inside it; the innermost open form.
    check_error(file_error("(controller\n  (creature stick)\n  (operators + abs)\n  (dof hip 1)\n  (meta (note x)\n)"),
                1, 1, "unclosed");
  }
  SECTION("a whole controller on one line missing a \")\"") {
    // (dof hip (+ (abs time) 1)) with abs's ")" missing: (dof knee starts inside (dof hip; the
    // ")" belongs after abs's one argument.
    const std::string line = "(controller (creature stick) (operators + abs) (dof hip (+ (abs time 1)) (dof knee 2))";
    auto e = file_error(line, "walker.gp");
    check_error(e, 1, static_cast<int>(line.find(" 1))")) + 1,
                "after the 1 argument of abs: abs takes 1, but the (abs opened at line 1, column " +
                    std::to_string(line.find("(abs") + 1));
    CHECK_THAT(e.message(), Catch::Contains("a form is still open where (dof starts at line 1, column " +
                                            std::to_string(line.find("(dof knee") + 1)));
    CHECK(e.file() == "walker.gp");
    CHECK_THAT(std::string(e.what()), Catch::StartsWith("walker.gp:1:"));
    // Without a list past its arity, the form still open where (dof knee starts, as on several lines.
    const std::string end = "(controller (creature stick) (operators + abs) (dof hip (+ (abs time) 1) (dof knee 2))";
    check_error(file_error(end), 1, static_cast<int>(end.find("(dof hip") + 1), "still open where (dof starts");
  }
  SECTION("reader errors keep the file name") {
    auto e = file_error("(controller (creature stick)\n  (operators abs)", "walker.gp");
    check_error(e, 1, 1, "unclosed");
    CHECK(e.file() == "walker.gp");
  }
}

TEST_CASE("golden file: sims-walker.gp", "[controller_file][golden]") {
  std::string path = data_path("sims-walker.gp");
  ReadOptions opt;
  opt.file = path;
  ControllerFile f = read_controller_file(read_file(path), resolve, opt);
  CHECK(f.creature == "sims");
  REQUIRE(f.controller.dofs == std::vector<std::string>{"left-shoulder-z", "left-shoulder-y", "left-elbow",
                                                        "right-shoulder-z", "right-shoulder-y", "right-elbow"});
  std::vector<std::string> inputs = sims_inputs();
  OperatorSet ops = file_operator_set(f, inputs);

  // The meta values survive as canonical text.
  std::map<std::string, std::string> first;
  for (const auto& [k, v] : f.meta) first.emplace(k, v);
  CHECK(first["fitness"] == "3.21");
  CHECK(first["generation"] == "42");
  CHECK(first["parents"] == "12 40");
  CHECK(first["note"] == "hand-written walker");

  // Every (expect (inputs (NAME VALUE)...) (outputs (DOF VALUE)...)) entry holds.
  int expectations = 0;
  for (const auto& [key, value] : f.meta) {
    if (key != "expect") continue;
    ++expectations;
    INFO("expect " << value);
    auto parts = read_data(value);
    REQUIRE(parts.size() == 2);
    REQUIRE(parts[0].items.at(0).text == "inputs");
    REQUIRE(parts[1].items.at(0).text == "outputs");
    std::vector<double> in(inputs.size(), 0.0);
    for (size_t i = 1; i < parts[0].items.size(); ++i) {
      const Datum& pair = parts[0].items[i];
      REQUIRE(pair.items.size() == 2);
      int slot = ops.input_index(canonical(pair.items[0]));
      REQUIRE(slot >= 0);
      in[static_cast<size_t>(slot)] = pair.items[1].number;
    }
    REQUIRE(parts[1].items.size() == f.controller.dofs.size() + 1);
    for (size_t i = 1; i < parts[1].items.size(); ++i) {
      const Datum& pair = parts[1].items[i];
      REQUIRE(pair.items.at(0).text == f.controller.dofs[i - 1]);
      double got = eval_reference(f.controller.genomes[i - 1], in.data());
      INFO("dof " << f.controller.dofs[i - 1]);
      CHECK(got == Approx(pair.items.at(1).number).margin(1e-12));
      CHECK(Program(f.controller.genomes[i - 1]).eval(in.data()) == got);
    }
  }
  CHECK(expectations == 2);

  // The canonical rewrite matches the checked-in golden text, and reads back the same.
  std::string canonical_text = write_controller_file(f, ops);
  CHECK(canonical_text == read_file(data_path("sims-walker.canonical.gp")));
  check_same(read_controller_file(canonical_text, resolve), f);

  // The same file with CRLF line ends reads identically.
  std::string crlf;
  for (char c : read_file(path)) {
    if (c == '\n') crlf += '\r';
    crlf += c;
  }
  check_same(read_controller_file(crlf, resolve), f);
}

TEST_CASE("golden file errors point into the file", "[controller_file][golden]") {
  std::string path = data_path("sims-walker.gp");
  std::string text = read_file(path);
  // Misspell an input deep inside the file: the error names the file, line and column.
  size_t at = text.find("(pos z root)");
  REQUIRE(at != std::string::npos);
  text.replace(at, 12, "(pos z rooot)");
  int line = 1, column = 1;
  for (size_t i = 0; i < at; ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  ReadOptions opt;
  opt.file = path;
  try {
    read_controller_file(text, resolve, opt);
    FAIL("no error");
  } catch (const ParseError& e) {
    CHECK(e.file() == path);
    check_error(e, line, column, "unknown input (pos z rooot)");
  }
}

TEST_CASE("write_controller_file refuses what the reader would refuse", "[controller_file][faults]") {
  ControllerFile f = read_controller_file(kSmall, resolve);
  OperatorSet ops = file_operator_set(f, resolve("stick"));
  // A genome at kMaxGenomeDepth writes and reads back; one level more is refused on writing.
  Genome g = constant_genome(1.0);
  for (int d = 1; d < kMaxGenomeDepth; ++d) {
    Node n;
    n.kind = NodeKind::Apply;
    n.op = Op::Abs;
    g.nodes.push_back(n);
  }
  recompute_lengths(g);
  REQUIRE(g.depth() == kMaxGenomeDepth);
  f.controller.genomes[1] = g;
  CHECK(read_controller_file(write_controller_file(f, ops), resolve).controller == f.controller);
  f.controller.genomes[1].nodes.push_back(g.nodes.back());
  recompute_lengths(f.controller.genomes[1]);
  CHECK_THROWS_WITH(write_controller_file(f, ops), Catch::Contains("DOF knee") && Catch::Contains("999 levels deep"));
  // A ';' in a meta value would start a comment: refused, never truncated.
  f = read_controller_file(kSmall, resolve);
  f.meta = {{"task", "walk;v2"}};
  CHECK_THROWS_WITH(write_controller_file(f, ops), Catch::Contains("';'"));
  // Integers keep every digit (2^64 - 1 is not a double); other numbers are canonical.
  f.meta = {{"seed", "18446744073709551615"}, {"g", "+007"}, {"x", "-0"}, {"f", "2.50"}};
  const ControllerFile back = read_controller_file(write_controller_file(f, ops), resolve);
  REQUIRE(back.meta.size() == 4);
  CHECK(back.meta[0].second == "18446744073709551615");
  CHECK(back.meta[1].second == "7");
  CHECK(back.meta[2].second == "-0");  // -0.0 keeps its sign (so "-0." reads back the same)
  CHECK(back.meta[3].second == "2.5");
}

TEST_CASE("a .gp file with 40,000 DOFs reads and writes (linear duplicate checks)", "[controller_file][faults]") {
  std::string text = "(controller (creature stick) (operators +)";
  for (int i = 0; i < 40000; ++i) text += " (dof d" + std::to_string(i) + " 1)";
  const ControllerFile f = read_controller_file(text + ")", resolve);
  REQUIRE(f.controller.dofs.size() == 40000);
  const OperatorSet ops = file_operator_set(f, resolve("stick"));
  CHECK(read_controller_file(write_controller_file(f, ops), resolve).controller == f.controller);
  const ParseError e = file_error(text + " (dof d39999 2))");
  CHECK_THAT(e.message(), Catch::Contains("duplicate dof d39999; first defined at line 1"));
}

TEST_CASE("metadata zeros keep their sign through a write and a read", "[controller_file][faults]") {
  // The fuzzer's find (tests/corpus/controller-file/fuzz-2aa25d8a18cf): "-0." read as -0.0,
  // was written "-0" and then read back as the integer text "0", so the round trip changed it.
  for (const char* zero : {"-0.", "-0", "0", "-00", "0.0", "-0e5"}) {
    INFO("metadata value " << zero);
    const std::string text = std::string("(controller (creature stick) (operators + -)\n  (meta (note ") + zero +
                             "))\n  (dof a time))\n";
    const ControllerFile f = read_controller_file(text, resolve);
    const OperatorSet ops = file_operator_set(f, resolve(f.creature));
    const std::string written = write_controller_file(f, ops);
    const ControllerFile back = read_controller_file(written, resolve);
    CHECK(back.meta == f.meta);
    CHECK(write_controller_file(back, ops) == written);
  }
}

TEST_CASE("a meta value holding a string reads and writes back; an unclosed one is refused",
          "[controller_file][faults]") {
  // The fuzzer's find (tests/corpus/controller-file/fuzz-045463c89e3c): the reader accepted a
  // '"' token in a meta value that write_controller_file then refused. A '"' now starts a
  // string, so that one is an unclosed string, refused where it starts.
  const ParseError e = file_error("(controller (creature stick) (operators + -)\n  (meta (note a \" b))\n  (dof a time))\n");
  CHECK(e.line() == 2);
  CHECK(e.column() == 17);
  CHECK(std::string(e.what()).find("unclosed string") != std::string::npos);
  // Strings, with ';', parentheses and escapes, and vectors read and write back.
  ControllerFile f = read_controller_file(
      "(controller (creature stick) (operators + -) (dof a time)\n"
      "  (meta (note \"a; (b) \\\"c\\\"\\n\" #(1 2.50 x) #t)))\n",
      resolve);
  REQUIRE(f.meta.size() == 1);
  CHECK(f.meta[0].second == "\"a; (b) \\\"c\\\"\\n\" #(1 2.5 x) #t");
  const OperatorSet ops = file_operator_set(f, resolve("stick"));
  CHECK(read_controller_file(write_controller_file(f, ops), resolve).meta == f.meta);
}
