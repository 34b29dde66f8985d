// The breeding options table (interp/breed_spec.cpp): each option a row, read from a datum of
// the right shape, with one validation (validate(BreedOptions)) of the ranges.
#include <catch2/catch.hpp>

#include <set>
#include <string>

#include "interp/interp.hpp"

using namespace evo;

namespace {

Datum one(std::string_view text) { return read_data(text).at(0); }

/// The options with `key` set to `text` and validated.
BreedOptions with(const std::string& key, const std::string& text, BreedOptions o = {}) {
  apply_breed_option(o, key, one(text));
  validate(o);
  return o;
}

std::string message_of(const std::string& key, const std::string& text) {
  try {
    with(key, text);
  } catch (const UsageError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("breed options: one row per option, the defaults BreedOptions{}'s", "[breed][options]") {
  std::set<std::string> keys;
  const BreedOptions defaults;
  for (const BreedOption& r : breed_options()) {
    CHECK(keys.insert(r.key).second);
    CHECK(find_breed_option(r.key) == &r);
    // Each default written and read back is the default.
    BreedOptions o;
    o.tournament = 3;
    r.read(o, one(print_datum(r.write(defaults))));
    CHECK(print_datum(r.write(o)) == print_datum(r.write(defaults)));
  }
  CHECK(keys.size() == 25);
  CHECK(find_breed_option("no-such") == nullptr);
  validate(defaults);
}

TEST_CASE("breed options: values by shape, ranges by validate", "[breed][options][faults]") {
  CHECK(with("tournament", "3").tournament == 3);
  CHECK(with("limit", "depth").limits.type == LimitType::Depth);
  CHECK(with("oversize", "koza-child").oversize == OversizePolicy::KozaChild);
  CHECK(with("buffer-of", "current").limits.buffer_of == BufferOf::Current);
  CHECK(with("crossover", "1").crossover_rate == 1.0);
  CHECK(message_of("tournament", "3.5") == "breeding option tournament must be an integer, not 3.5");
  CHECK(message_of("selection", "best") == "breeding option selection must be tournament or roulette, not best");
  CHECK(with("islands", "4").islands == 4);
  CHECK(with("topology", "full").topology == Topology::Full);
  CHECK(message_of("topology", "star") == "breeding option topology must be ring, random or full, not star");
  CHECK(with("mirror", "#t").mirror);
  CHECK(message_of("mirror", "1") == "breeding option mirror must be #t or #f, not 1");
  CHECK(message_of("islands", "0") == "islands must be in [1, 1048576]");
  CHECK(with("steady-state", "#t").steady_state);
  CHECK(with("in-flight", "64").in_flight == 64);
  CHECK(with("arrival", "in-order").arrival == Arrival::InOrder);
  CHECK(message_of("steady-state", "1") == "breeding option steady-state must be #t or #f, not 1");
  CHECK(message_of("arrival", "late") == "breeding option arrival must be any or in-order, not late");
  CHECK(message_of("in-flight", "-1") == "in-flight must be in [0, 1048576] (0: the evaluator's slots)");
  CHECK(message_of("tournament", "0") == "tournament must be in [1, 1048576]");
  CHECK(message_of("mutation", "1.5") == "mutation (mutation_rate) must be in [0, 1]");
  CHECK(message_of("init-max", "101") == "init-max must be in [init-min, 100]");
  CHECK(message_of("buffer", "-0.1") == "buffer (limits.buffer) must be finite and >= 0");
  CHECK(message_of("no-such", "1").find("unknown breeding option no-such; known: tournament crossover") == 0);
  // One validation after all are applied: init-min above the default init-max is fine when
  // init-max follows.
  BreedOptions o;
  apply_breed_option(o, "init-min", one("8"));
  apply_breed_option(o, "init-max", one("10"));
  validate(o);
  // A depth limit holds only genomes a .gp file can hold.
  o = with("limit", "depth");
  apply_breed_option(o, "max-size", one("999"));
  CHECK_THROWS_WITH(validate(o), Catch::Contains("at most 998"));
}
