// The interp tests' stand-in for the Sims creature's inputs matches the simulator's list.
#include <catch2/catch.hpp>

#include "sim/sim.hpp"
#include "tests/interp/sims_inputs.hpp"

TEST_CASE("the interp tests' Sims input stand-in is the creature's own input list", "[sim][creature]") {
  CHECK(evo::sim::sims_creature().inputs() == evo::test::sims_inputs());
}
