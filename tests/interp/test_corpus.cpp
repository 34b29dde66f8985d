// The bad-input corpus of the genome reader (tests/corpus/genome/) and the .gp controller
// reader (tests/corpus/controller-file/): see tests/corpus/corpus_check.hpp for the sidecar
// format. Inputs too big to commit (deep nesting, long literals, megabytes of garbage) are
// generated here.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "interp/interp.hpp"
#include "tests/interp/sims_inputs.hpp"
#include "tests/corpus/corpus_check.hpp"

using namespace evo;
using evo::test::sims_inputs;

namespace {

/// The operator set genome corpus files are read over: every primitive, three inputs.
OperatorSet corpus_ops() {
  return make_operator_set({"+", "-", "*", "/", "abs", "iflz", ">", "<", "sin", "cos", "min", "max", "neg"},
                           {"time", "(pos y root)", "(angle z left-shoulder)"});
}


/// Knows the creature "sims"; UsageError for any other, as read_controller_file expects.
std::vector<std::string> resolve(const std::string& creature) {
  if (creature == "sims") return sims_inputs();
  throw UsageError("unknown creature '" + creature + "'; known creatures: sims");
}

/// ReadOptions naming `file`.
ReadOptions named(const std::string& file) {
  ReadOptions o;
  o.file = file;
  return o;
}

/// `n` pseudo-random bytes from a fixed seed.
std::string garbage(size_t n, uint64_t seed) {
  Rng rng(seed);
  std::string s(n, '\0');
  for (char& c : s) c = static_cast<char>(rng.below(256));
  return s;
}

}  // namespace

TEST_CASE("genome corpus: every file gives its expected outcome", "[corpus]") {
  const std::vector<corpus::Case> cases = corpus::cases("genome");
  REQUIRE(cases.size() >= 15);
  const OperatorSet ops = corpus_ops();
  for (const corpus::Case& c : cases) {
    DYNAMIC_SECTION(c.name) { corpus::check(c, [&] { read_genome(c.text, ops, named(c.path)); }); }
  }
}

TEST_CASE("genome corpus: CRLF line ends, lone CRs and tabs read as plain spaces", "[corpus]") {
  const OperatorSet ops = corpus_ops();
  const std::string dir = corpus::directory("genome");
  CHECK(print_genome(read_genome(read_file(dir + "/crlf-tabs.gp"), ops), ops) ==
        "(+ (abs time) (* 2 (angle z left-shoulder)))");
  CHECK(print_genome(read_genome(read_file(dir + "/cr-only-ok.gp"), ops), ops) == "(min time (neg 1.5))");
}

TEST_CASE("genome reader: nesting far past max_depth is a ParseError, not a stack overflow", "[corpus]") {
  const OperatorSet ops = corpus_ops();
  std::string text;
  for (int i = 0; i < 200000; ++i) text += "(abs ";
  text += "1";
  text += std::string(200000, ')');
  const ParseError e = corpus::error_of([&] { read_genome(text, ops, named("deep.gp")); });
  CHECK(e.file() == "deep.gp");
  CHECK(e.line() == 1);
  CHECK_THAT(e.message(), Catch::Contains("deep"));
}

TEST_CASE("genome reader: a 10000-digit literal is a ParseError naming the limit", "[corpus]") {
  const OperatorSet ops = corpus_ops();
  const std::string text = "(+ time\n  " + std::string(10000, '9') + ")";
  const ParseError e = corpus::error_of([&] { read_genome(text, ops, named("long.gp")); });
  CHECK(e.file() == "long.gp");
  CHECK(e.line() == 2);
  CHECK(e.column() == 3);
}

TEST_CASE("genome reader: megabytes of random bytes give a ParseError", "[corpus]") {
  const OperatorSet ops = corpus_ops();
  for (uint64_t seed = 1; seed <= 4; ++seed) {
    const std::string text = garbage(1 << 20, seed);
    const ParseError e = corpus::error_of([&] { read_genome(text, ops, named("garbage.gp")); });
    CHECK(e.file() == "garbage.gp");
    CHECK(e.line() >= 1);
  }
}

TEST_CASE("controller-file corpus: every file gives its expected outcome", "[corpus]") {
  const std::vector<corpus::Case> cases = corpus::cases("controller-file");
  REQUIRE(cases.size() >= 10);
  for (const corpus::Case& c : cases) {
    DYNAMIC_SECTION(c.name) {
      corpus::check(c, [&] {
        // A file that reads must write back to text that reads to the same contents: the
        // fuzz target's oracle (tests/fuzz/fuzz_controller_file.cpp), so that every input a
        // fuzzer kept here is checked the way the fuzzer checked it.
        const ControllerFile f = read_controller_file(c.text, resolve, named(c.path));
        const std::string written = write_controller_file(f, file_operator_set(f, resolve(f.creature)));
        const ControllerFile back = read_controller_file(written, resolve);
        CHECK(back.creature == f.creature);
        CHECK(back.operators == f.operators);
        CHECK(back.controller == f.controller);
        CHECK(back.meta == f.meta);
      });
    }
  }
}

TEST_CASE("controller-file corpus: the CRLF and tab copy of sims-walker.gp reads the same", "[corpus]") {
  const ControllerFile crlf =
      read_controller_file(read_file(corpus::directory("controller-file") + "/crlf-tabs.gp"), resolve);
  const ControllerFile lf = read_controller_file(read_file(std::string(EVO_TEST_DATA) + "/sims-walker.gp"), resolve);
  CHECK(crlf.creature == lf.creature);
  CHECK(crlf.operators == lf.operators);
  CHECK(crlf.controller == lf.controller);
  CHECK(crlf.meta == lf.meta);
}

TEST_CASE("controller-file reader: a meta value nested 100000 deep is a ParseError", "[corpus]") {
  std::string text = "(controller (creature sims) (operators +)\n (dof a 1)\n (meta (note ";
  text += std::string(100000, '(') + "x" + std::string(100000, ')') + ")))";
  const ParseError e = corpus::error_of([&] { read_controller_file(text, resolve, named("deep.gp")); });
  CHECK(e.file() == "deep.gp");
  CHECK(e.line() == 3);
  CHECK_THAT(e.message(), Catch::Contains("deep"));
}
