// The appendix D configuration reader.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "xml/xml.hpp"
#include "tests/xml/xml_test_util.hpp"

using evo::xml::read_thesis_config;
using evo::xml::ThesisConfig;
using xml_test::line_of;
using xml_test::parse_error;
using xml_test::replaced;

namespace {

/// The cleaned thesis config, as shipped.
std::string example_text() { return evo::read_file(xml_test::example("thesis-config.xml")); }

/// True if some warning's message contains `part`; *line gets its line.
bool has_warning(const ThesisConfig& c, const std::string& part, int* line = nullptr) {
  for (const evo::xml::Warning& w : c.warnings)
    if (w.message.find(part) != std::string::npos) {
      if (line) *line = w.line;
      return true;
    }
  return false;
}

/// Checks the values of examples/thesis-config.xml.
void check_thesis_values(const ThesisConfig& c) {
  CHECK(c.generations == 5);
  CHECK(c.population == 10);
  CHECK(c.breed.limits.max == 200);
  CHECK(c.breed.limits.type == evo::LimitType::Size);
  CHECK(c.breed.tournament == 2);
  CHECK(c.breed.crossover_rate == 0.9);
  CHECK(c.breed.mutation_rate == 0.1);
  CHECK(c.operators == std::vector<std::string>{"+", "-", "*", "/", "abs", "iflz"});
  CHECK(c.gravity == -9.81);
  CHECK(c.max_steps == 2500);
}

}  // namespace

TEST_CASE("the shipped thesis config loads with the thesis's values and no warnings", "[config]") {
  const ThesisConfig c = evo::xml::read_thesis_config_file(xml_test::example("thesis-config.xml"));
  check_thesis_values(c);
  CHECK(c.warnings.empty());
  // The rest of BreedOptions keeps its defaults.
  CHECK(c.breed.elitism == evo::BreedOptions{}.elitism);
  CHECK(c.breed.limits.buffer == evo::Limits{}.buffer);

  const evo::sim::WorldDef w = c.world();
  CHECK(w.gravity.x == 0.0);
  CHECK(w.gravity.y == -9.81);
  CHECK(w.gravity.z == 0.0);
  CHECK(w.step == evo::sim::WorldDef{}.step);
  CHECK(c.episode().max_steps == 2500);

  const evo::OperatorSet ops = c.operator_set({"time"});
  CHECK(ops.ops == std::vector<evo::Op>{evo::Op::Add, evo::Op::Sub, evo::Op::Mul, evo::Op::Div, evo::Op::Abs,
                                        evo::Op::Iflz});
  CHECK(ops.inputs == std::vector<std::string>{"time"});
  CHECK(ops.const_min == -5.0);
  CHECK(ops.const_max == 5.0);
}

TEST_CASE("the final-experiment config has the values of thesis 5.3", "[config]") {
  const ThesisConfig c = evo::xml::read_thesis_config_file(xml_test::example("thesis-final-config.xml"));
  CHECK(c.generations == 50);
  CHECK(c.population == 500);
  CHECK(c.breed.tournament == 10);
  CHECK(c.breed.crossover_rate == 0.9);
  CHECK(c.breed.mutation_rate == 0.1);
  CHECK(c.breed.limits.max == 200);
  CHECK(c.breed.limits.type == evo::LimitType::Size);
  CHECK(c.warnings.empty());
}

TEST_CASE("the scan's garbled appendix D is malformed XML at the first stray end tag", "[config]") {
  const std::string path = xml_test::data("thesis-config-garbled.xml");
  const evo::ParseError e = parse_error([&] { evo::xml::read_thesis_config_file(path); });
  // Line 7 is "                        10 </PopulationSize>": the end tag comes before its start tag.
  CHECK(e.line() == 7);
  CHECK(e.column() == 28);
  CHECK(e.file() == path);
  CHECK(e.message() ==
        "malformed XML: end tag </PopulationSize> does not match <GeneticVariables> (opened at line 3)");
  CHECK(std::string(e.what()).find(path + ":7:28:") == 0);
}

TEST_CASE("wrong types and out-of-range values are errors at their line", "[config]") {
  struct Case {
    std::string from, to, message;
  };
  const std::vector<Case> cases = {
      {"<PopulationSize> 10 <", "<PopulationSize>ten<", "PopulationSize: expected a positive integer, got 'ten'"},
      {"<PopulationSize> 10 <", "<PopulationSize> 1 <", "PopulationSize: 1 is out of range [2, "},
      {"<PopulationSize> 10 <", "<PopulationSize> 10.5 <", "PopulationSize: expected a positive integer, got '10.5'"},
      {"<PopulationSize> 10 <", "<PopulationSize> 99999999999999999999 <", "expected a positive integer"},
      {"<Generations> 5 <", "<Generations> 0 <", "Generations: 0 is out of range [1, "},
      {"<Generations> 5 <", "<Generations> -3 <", "Generations: -3 is out of range"},
      {"<Generations> 5 </Generations>", "<Generations></Generations>", "Generations: expected a positive integer, got ''"},
      {"<MaxNodeGrowth> 200 <", "<MaxNodeGrowth> 0 <", "MaxNodeGrowth: 0 is out of range"},
      {"<GrowthLimitType> SIZE <", "<GrowthLimitType> WIDTH <", "GrowthLimitType: expected SIZE or DEPTH, got 'WIDTH'"},
      {"<TournamentSize> 2 <", "<TournamentSize> 0 <", "TournamentSize: 0 is out of range"},
      {"<CrossOverRate> 0.9 <", "<CrossOverRate> 1.5 <", "CrossOverRate: 1.5 is out of range [0, 1]"},
      {"<CrossOverRate> 0.9 <", "<CrossOverRate> -0.1 <", "CrossOverRate: -0.1 is out of range [0, 1]"},
      {"<CrossOverRate> 0.9 <", "<CrossOverRate> 90% <", "CrossOverRate: expected a number, got '90%'"},
      {"<CrossOverRate> 0.9 <", "<CrossOverRate> nan <", "CrossOverRate: expected a number, got 'nan'"},
      {"<MutationRate> 0.1 <", "<MutationRate> inf <", "MutationRate: expected a number, got 'inf'"},
      {"<MutationRate> 0.1 <", "<MutationRate> 2 <", "MutationRate: 2 is out of range [0, 1]"},
      {"<Gravity> -9.81 <", "<Gravity> down <", "Gravity: expected a number, got 'down'"},
      {"<Gravity> -9.81 <", "<Gravity> -1e6 <", "Gravity: -1e6 is out of range"},
      {"<MaxSimSteps> 2500 <", "<MaxSimSteps> 0 <", "MaxSimSteps: 0 is out of range"},
      {"<MaxSimSteps> 2500 <", "<MaxSimSteps> lots <", "MaxSimSteps: expected a positive integer, got 'lots'"},
      {"<Generations> 5 <", "<Generations><Value>5</Value><", "Generations: expected a value, got an element <Value>"},
  };
  for (const Case& c : cases) {
    INFO(c.to);
    const std::string text = replaced(example_text(), c.from, c.to);
    const evo::ParseError e = parse_error([&] { read_thesis_config(text, "cfg.xml"); });
    CHECK(e.message().find(c.message) != std::string::npos);
    CHECK(e.line() == line_of(text, c.to));
    CHECK(e.file() == "cfg.xml");
  }
}

TEST_CASE("a value's line is where its text starts, even across newlines", "[config]") {
  const std::string text = replaced(example_text(), "<PopulationSize> 10 <", "<PopulationSize>\n\n     ten\n  <");
  const evo::ParseError e = parse_error([&] { read_thesis_config(text); });
  CHECK(e.line() == line_of(text, "ten"));
  CHECK(e.line() == line_of(text, "<PopulationSize>") + 2);
}

TEST_CASE("structural errors: malformed XML, wrong root, repeats, no operators", "[config]") {
  SECTION("unclosed element") {
    const std::string text = replaced(example_text(), "<Gravity> -9.81 </Gravity>", "<Gravity> -9.81 </Gravty>");
    const evo::ParseError e = parse_error([&] { read_thesis_config(text); });
    CHECK(e.message() == "malformed XML: end tag </Gravty> does not match <Gravity> (opened at line " +
                             std::to_string(line_of(text, "<Gravity>")) + ")");
    CHECK(e.line() == line_of(text, "</Gravty>"));
  }
  SECTION("empty text") {
    const evo::ParseError e = parse_error([&] { read_thesis_config(""); });
    CHECK(e.message().find("empty document") != std::string::npos);
    CHECK(e.line() == 1);
  }
  SECTION("wrong root") {
    const std::string text = "<?xml version=\"1.0\"?>\n\n<CONTROLLER-FILE/>\n";
    const evo::ParseError e = parse_error([&] { read_thesis_config(text); });
    CHECK(e.message() == "expected the root element <GENETIC-CONFIG-FILE>, got <CONTROLLER-FILE>");
    CHECK(e.line() == 3);
  }
  SECTION("two root elements") {
    const std::string text = "<GENETIC-CONFIG-FILE/>\n<GENETIC-CONFIG-FILE/>\n";
    const evo::ParseError e = parse_error([&] { read_thesis_config(text); });
    CHECK(e.line() == 2);
  }
  SECTION("a repeated element") {
    const std::string text =
        replaced(example_text(), "<MutationRate> 0.1 </MutationRate>", "<MutationRate> 0.1 </MutationRate>\n<MutationRate>0.2</MutationRate>");
    const evo::ParseError e = parse_error([&] { read_thesis_config(text); });
    CHECK(e.message().find("<MutationRate> given twice (first at line " +
                           std::to_string(line_of(text, "<MutationRate> 0.1")) + ")") != std::string::npos);
    CHECK(e.line() == line_of(text, "<MutationRate>0.2"));
  }
  SECTION("no usable operators") {
    std::string text = example_text();
    const size_t a = text.find("<GeneticOperators>");
    const size_t b = text.find("</GeneticOperators>");
    text.replace(a, b - a,
                 "<GeneticOperators>\n<BinaryOperators><BinaryOperator>%</BinaryOperator></BinaryOperators>\n"
                 "<UnaryOperators/>\n<TernaryOperators/>\n");
    const evo::ParseError e = parse_error([&] { read_thesis_config(text); });
    CHECK(e.message() == "GeneticOperators: no usable operators");
    CHECK(e.line() == line_of(text, "<GeneticOperators>"));
  }
}

TEST_CASE("unknown operator symbols are discarded with a warning, as the thesis did", "[config]") {
  const std::string text = replaced(example_text(), "<UnaryOperator> ABS </UnaryOperator>",
                                    "<UnaryOperator> SQRT </UnaryOperator>");
  const ThesisConfig c = read_thesis_config(text, "cfg.xml");
  CHECK(c.operators == std::vector<std::string>{"+", "-", "*", "/", "iflz"});
  REQUIRE(c.warnings.size() == 1);
  CHECK(c.warnings[0].message == "unknown operator 'SQRT' discarded");
  CHECK(c.warnings[0].line == line_of(text, "SQRT"));
  CHECK(c.warnings[0].text() == "cfg.xml:" + std::to_string(line_of(text, "SQRT")) + ": unknown operator 'SQRT' discarded");
}

TEST_CASE("an operator under the wrong arity group is discarded with a warning", "[config]") {
  const std::string text = replaced(example_text(), "<BinaryOperator> / </BinaryOperator>",
                                    "<BinaryOperator> ABS </BinaryOperator>");
  const ThesisConfig c = read_thesis_config(text);
  // ABS is still listed (once) under UnaryOperators.
  CHECK(c.operators == std::vector<std::string>{"+", "-", "*", "abs", "iflz"});
  int line = 0;
  CHECK(has_warning(c, "operator 'ABS' is unary, not binary: discarded", &line));
  CHECK(line == line_of(text, "> ABS <"));
}

TEST_CASE("operator symbols are case-insensitive, GT LT > < map to the comparisons, repeats warn", "[config]") {
  std::string text = replaced(example_text(), "<BinaryOperator> / </BinaryOperator>",
                              "<BinaryOperator>gt</BinaryOperator><BinaryOperator>&lt;</BinaryOperator>"
                              "<BinaryOperator> > </BinaryOperator>");
  text = replaced(text, "<UnaryOperator> ABS </UnaryOperator>", "<UnaryOperator>\tAbs\t</UnaryOperator>");
  text = replaced(text, "<TernaryOperator> IFLZ </TernaryOperator>", "<TernaryOperator>iflz</TernaryOperator>");
  const ThesisConfig c = read_thesis_config(text);
  CHECK(c.operators == std::vector<std::string>{"+", "-", "*", ">", "<", "abs", "iflz"});
  CHECK(has_warning(c, "operator '>' listed twice: the repeat is ignored"));
  CHECK(c.warnings.size() == 1);
}

TEST_CASE("missing elements take documented defaults and each is named in a warning", "[config]") {
  SECTION("an empty root: every default") {
    const ThesisConfig c = read_thesis_config("<GENETIC-CONFIG-FILE/>");
    const ThesisConfig d;
    CHECK(c.generations == 50);
    CHECK(c.population == 500);
    CHECK(c.breed.tournament == 10);
    CHECK(c.breed.crossover_rate == 0.9);
    CHECK(c.breed.mutation_rate == 0.1);
    CHECK(c.breed.limits.max == 200);
    CHECK(c.breed.limits.type == evo::LimitType::Size);
    CHECK(c.operators == d.operators);
    CHECK(c.operators == std::vector<std::string>{"+", "-", "*", "/", "abs", "iflz"});
    CHECK(c.gravity == -9.81);
    CHECK(c.max_steps == 2500);
    for (const char* name : {"<GeneticVariables> missing", "<Generations> missing: using the default 50",
                             "<PopulationSize> missing: using the default 500", "<MaxNodeGrowth> missing",
                             "<GrowthLimitType> missing: using the default SIZE", "<TournamentSize> missing",
                             "<CrossOverRate> missing: using the default 0.9",
                             "<MutationRate> missing: using the default 0.1",
                             "<GeneticOperators> missing: using the default operators + - * / ABS IFLZ",
                             "<Gravity> missing: using the default -9.81", "<MaxSimSteps> missing"}) {
      INFO(name);
      CHECK(has_warning(c, name));
    }
  }
  SECTION("one missing variable") {
    const std::string text = replaced(example_text(), "<MutationRate> 0.1 </MutationRate>", "");
    const ThesisConfig c = read_thesis_config(text);
    CHECK(c.breed.mutation_rate == 0.1);
    CHECK(c.generations == 5);
    REQUIRE(c.warnings.size() == 1);
    CHECK(c.warnings[0].message == "<MutationRate> missing: using the default 0.1");
    CHECK(c.warnings[0].line == line_of(text, "<GeneticVariables>"));
  }
  SECTION("a missing operator group takes that group's thesis operators") {
    std::string text = example_text();
    const size_t a = text.find("<TernaryOperators>");
    const size_t b = text.find("</TernaryOperators>") + std::string("</TernaryOperators>").size();
    text.erase(a, b - a);
    text = replaced(text, "<UnaryOperator> ABS </UnaryOperator>", "");
    const ThesisConfig c = read_thesis_config(text);
    // An empty group means none of that arity; a missing one means its default.
    CHECK(c.operators == std::vector<std::string>{"+", "-", "*", "/", "iflz"});
    REQUIRE(c.warnings.size() == 1);
    CHECK(c.warnings[0].message == "<TernaryOperators> missing: using the default ternary operators IFLZ");
  }
}

TEST_CASE("unknown elements are ignored with a warning, DEPTH is read in any case", "[config]") {
  std::string text = replaced(example_text(), "<GrowthLimitType> SIZE <", "<GrowthLimitType> depth <");
  text = replaced(text, "<Other>", "<Other>\n<Seed>7</Seed>");
  const ThesisConfig c = read_thesis_config(text);
  CHECK(c.breed.limits.type == evo::LimitType::Depth);
  REQUIRE(c.warnings.size() == 1);
  CHECK(c.warnings[0].message == "unknown element <Seed> in <Other> ignored");
  CHECK(c.warnings[0].line == line_of(text, "<Seed>"));
}

TEST_CASE("a tournament larger than the population is a warning", "[config]") {
  const std::string text = replaced(example_text(), "<TournamentSize> 2 <", "<TournamentSize> 11 <");
  const ThesisConfig c = read_thesis_config(text);
  CHECK(c.breed.tournament == 11);
  REQUIRE(c.warnings.size() == 1);
  CHECK(c.warnings[0].message.find("TournamentSize 11 exceeds PopulationSize 10") == 0);
}

TEST_CASE("CRLF line ends and tabs read the same, with the same error lines", "[config]") {
  const std::string text = xml_test::crlf_tabs(example_text());
  REQUIRE(text.find('\r') != std::string::npos);
  REQUIRE(text.find('\t') != std::string::npos);
  const ThesisConfig c = read_thesis_config(text);
  check_thesis_values(c);
  CHECK(c.warnings.empty());

  const std::string bad = replaced(text, "<CrossOverRate> 0.9 <", "<CrossOverRate>\r\n\t0.9x\r\n<");
  const evo::ParseError e = parse_error([&] { read_thesis_config(bad); });
  CHECK(e.line() == line_of(bad, "0.9x"));
  CHECK(e.message() == "CrossOverRate: expected a number, got '0.9x'");
}

TEST_CASE("a missing file is a runtime_error naming it", "[config]") {
  const std::string path = xml_test::data("no-such-config.xml");
  try {
    evo::xml::read_thesis_config_file(path);
    FAIL("expected an error");
  } catch (const evo::ParseError&) {
    FAIL("expected a runtime_error, not a ParseError");
  } catch (const std::runtime_error& e) {
    CHECK(std::string(e.what()).find("no-such-config.xml") != std::string::npos);
  }
}

TEST_CASE("mutated configs either load or raise ParseError, never anything else", "[config][fuzz]") {
  const std::string base = example_text();
  evo::Rng rng(2024);
  int loaded = 0, rejected = 0;
  const std::string alphabet = "<>/!-?= \t\r\n\"'&;0123456789.eE+-abcXYZ";
  for (int i = 0; i < 3000; ++i) {
    const std::string t = xml_test::mutated(rng, base, alphabet, 4);
    try {
      read_thesis_config(t);
      ++loaded;
    } catch (const evo::ParseError& e) {
      ++rejected;
      CHECK(e.line() >= 1);
    }
  }
  // Both outcomes occur, so the loop exercises the readers' error paths and their success path.
  CHECK(loaded > 0);
  CHECK(rejected > 0);
}
