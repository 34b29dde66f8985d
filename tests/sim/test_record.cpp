// Run records: exit-reason names and bitwise equality.
#include <catch2/catch.hpp>

#include <cmath>
#include <set>
#include <string>

#include "sim/sim.hpp"

using namespace evo::sim;

TEST_CASE("exit reason names are unique and round-trip", "[sim][record]") {
  std::set<std::string> names;
  for (ExitReason r : exit_reasons()) {
    std::string n(exit_reason_name(r));
    CHECK(names.insert(n).second);
    ExitReason back{};
    REQUIRE(find_exit_reason(n, &back));
    CHECK(back == r);
  }
  CHECK(names.size() == 15);
  CHECK(exit_reason_name(ExitReason::Fallen) == "fallen");
  CHECK(exit_reason_name(ExitReason::OffClip) == "off-clip");
  CHECK(exit_reason_name(ExitReason::GroundContact) == "ground-contact");
  CHECK(exit_reason_name(ExitReason::OutOfTime) == "out-of-time");
  CHECK(exit_reason_name(ExitReason::Interrupted) == "interrupted");
  CHECK(exit_reason_name(ExitReason::MaxHeight) == "max-height");
  ExitReason dummy{};
  CHECK_FALSE(find_exit_reason("sideways", &dummy));
}

TEST_CASE("run records compare bit patterns", "[sim][record]") {
  RunRecord a, b;
  a.ground_contacts = b.ground_contacts = {1, 2};
  CHECK(a == b);
  b.energy = -0.0;  // same value, different bits
  CHECK(a != b);
  a.energy = b.energy = std::nan("");
  CHECK(a == b);
  b.traces.push_back({"time", {0.0}});
  CHECK(a != b);
  a.traces.push_back({"time", {0.0}});
  CHECK(a == b);
  a.final_pos.z = 1e-300;
  CHECK(a != b);
}
