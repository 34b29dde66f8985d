// Datum: strings, vectors and booleans read and print back (the written form Scheme's), every
// number bit for bit; a genome refuses them.
#include <catch2/catch.hpp>

#include <cstring>
#include <string>

#include "interp/interp.hpp"

using namespace evo;

namespace {

Datum one(std::string_view text) {
  const std::vector<Datum> d = read_data(text);
  REQUIRE(d.size() == 1);
  return d[0];
}

ParseError read_error(std::string_view text) {
  try {
    read_data(text);
  } catch (const ParseError& e) {
    return e;
  }
  FAIL("no ParseError for " << text);
  return ParseError("", 0, 0, "");
}

}  // namespace

TEST_CASE("datum: strings with escapes, vectors and booleans read and print back", "[reader][datum]") {
  const Datum d = one("(a \"b c; (d)\" #(1 2.50 x) #t #f \"q\\\"\\\\\\n\\t\\r\")");
  REQUIRE(d.kind == Datum::Kind::List);
  REQUIRE(d.items.size() == 6);
  CHECK(d.items[1].kind == Datum::Kind::String);
  CHECK(d.items[1].text == "b c; (d)");
  CHECK(d.items[2].kind == Datum::Kind::Vector);
  CHECK(d.items[2].items.size() == 3);
  CHECK(d.items[3].is_boolean());
  CHECK(d.items[3].is_symbol("#t"));
  CHECK(d.items[4].is_symbol("#f"));
  CHECK(d.items[5].text == "q\"\\\n\t\r");
  CHECK(d.items[2].line == 1);
  CHECK(d.items[2].column == 15);
  const std::string printed = print_datum(d);
  CHECK(printed == "(a \"b c; (d)\" #(1 2.5 x) #t #f \"q\\\"\\\\\\n\\t\\r\")");
  CHECK(print_datum(one(printed)) == printed);
  CHECK(describe_datum(d.items[1]) == "the string \"b c; (d)\"");
  CHECK(describe_datum(d.items[2]) == "a vector");
  // A '"' ends an atom; "#" alone, or before anything but "(", is a symbol's character.
  CHECK(read_data("a\"b\"").size() == 2);
  CHECK(one("#x").is_symbol("#x"));
}

TEST_CASE("datum: unclosed strings, unknown escapes and unclosed vectors are errors", "[reader][datum][faults]") {
  ParseError e = read_error("(a\n  \"open)");
  CHECK(e.line() == 2);
  CHECK(e.column() == 3);
  CHECK(std::string(e.what()).find("unclosed string") != std::string::npos);
  e = read_error("\"a\\qb\"");
  CHECK(e.column() == 3);
  CHECK(std::string(e.what()).find("unknown escape") != std::string::npos);
  e = read_error("#(1 2");
  CHECK(std::string(e.what()).find("unclosed") != std::string::npos);
  CHECK_THROWS_AS(read_data("\"\x01\""), ParseError);  // control characters stay refused
}

TEST_CASE("datum: the builders, and reals that stay reals", "[datum]") {
  CHECK(print_datum(Datum::real(20.0)) == "20");
  CHECK(Datum::real(20.0).text == "20.0");  // a host keeps it apart from the integer 20
  CHECK(!Datum::real(20.0).is_integer_literal());
  CHECK(Datum::real(-0.0).text == "-0.0");
  CHECK(std::signbit(one(print_datum(Datum::real(-0.0))).number));
  CHECK(Datum::integer(-7).is_integer_literal());
  CHECK(print_datum(Datum::list({Datum::symbol("a"), Datum::string("b"), Datum::vector({Datum::boolean(true)})})) ==
        "(a \"b\" #(#t))");
  CHECK_THROWS_AS(Datum::real(1.0 / 0.0), UsageError);
  for (double v : {0.1, 1e-300, 5e-324, 123456789.125, -2.5e300}) {
    const Datum back = one(print_datum(Datum::real(v)));
    CHECK(std::memcmp(&back.number, &v, sizeof v) == 0);
  }
}

TEST_CASE("datum: a genome refuses strings and vectors, naming them", "[reader][datum][faults]") {
  const OperatorSet ops = thesis_operators({"time"});
  CHECK_THROWS_WITH(read_genome("(+ time \"1\")", ops), Catch::Contains("found the string \"1\""));
  CHECK_THROWS_WITH(read_genome("#(1 2)", ops), Catch::Contains("found a vector"));
}
