// The JSON reader behind the DeepMimic files: values, positions, and errors with line and column.
#include <catch2/catch.hpp>

#include <string>

#include "interp/interp.hpp"
#include "sim/json.hpp"

using evo::sim::detail::Json;
using evo::sim::detail::parse_json;

namespace {

// The (line, column) of the ParseError `text` raises, and its message.
std::string error_of(const std::string& text, int* line, int* column) {
  try {
    parse_json(text, "f.json");
  } catch (const evo::ParseError& e) {
    *line = e.line();
    *column = e.column();
    CHECK(e.file() == "f.json");
    return e.message();
  }
  FAIL("no ParseError for: " << text);
  return "";
}

}  // namespace

TEST_CASE("json: values, order of members and positions", "[sim][json]") {
  const Json v = parse_json("{\"a\": [1, -2.5e1, true, null],\n  \"b\": {\"c\": \"x\\u00e9\\n\"}}", "f");
  REQUIRE(v.type == Json::Type::Object);
  REQUIRE(v.members.size() == 2);
  CHECK(v.members[0].first == "a");
  CHECK(v.members[1].first == "b");
  const Json* a = v.find("a");
  REQUIRE(a);
  REQUIRE(a->items.size() == 4);
  CHECK(a->items[0].number == 1.0);
  CHECK(a->items[1].number == -25.0);
  CHECK(a->items[2].boolean);
  CHECK(a->items[3].type == Json::Type::Null);
  CHECK(a->line == 1);
  CHECK(a->column == 7);
  const Json* c = v.find("b")->find("c");
  REQUIRE(c);
  CHECK(c->string == "x\xC3\xA9\n");
  CHECK(c->line == 2);
  CHECK(c->column == 14);
  CHECK(v.find("z") == nullptr);
  CHECK(parse_json("\xEF\xBB\xBF [ ] ", "f").items.empty());
}

TEST_CASE("json: syntax errors name the line and column", "[sim][json]") {
  int line = 0, col = 0;
  CHECK_THAT(error_of("{\"a\": 1,\n \"a\": 2}", &line, &col), Catch::Matchers::Contains("duplicate key \"a\""));
  CHECK((line == 2 && col == 2));
  CHECK_THAT(error_of("[1, 2", &line, &col), Catch::Matchers::Contains("expected ',' or ']'"));
  CHECK_THAT(error_of("[NaN]", &line, &col), Catch::Matchers::Contains("expected a JSON value"));
  CHECK((line == 1 && col == 2));
  CHECK_THAT(error_of("[1e999]", &line, &col), Catch::Matchers::Contains("out of range"));
  CHECK_THAT(error_of("{\"a\" 1}", &line, &col), Catch::Matchers::Contains("expected ':'"));
  CHECK_THAT(error_of("\"abc", &line, &col), Catch::Matchers::Contains("unterminated string"));
  CHECK_THAT(error_of("[01]", &line, &col), Catch::Matchers::Contains("expected ',' or ']'"));
  CHECK_THAT(error_of("[1] x", &line, &col), Catch::Matchers::Contains("end of the file"));
  CHECK_THAT(error_of("", &line, &col), Catch::Matchers::Contains("found the end of the file"));
  CHECK_THAT(error_of("\"\\ud800\"", &line, &col), Catch::Matchers::Contains("surrogate"));
  CHECK_THAT(error_of(std::string(1001, '[') + std::string(1001, ']'), &line, &col),
             Catch::Matchers::Contains("deeper than 1000"));
  // Columns count characters, not bytes.
  CHECK_THAT(error_of("[\"\xC3\xA9\", x]", &line, &col), Catch::Matchers::Contains("expected a JSON value"));
  CHECK(col == 7);
}
