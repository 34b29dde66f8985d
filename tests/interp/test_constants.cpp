// A controller's constants (interp/constants.cpp): the constant order, replacement, errors.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

#include "interp/interp.hpp"

using namespace evo;

namespace {

OperatorSet ops() { return thesis_operators({"x", "y"}); }

Controller two_dofs() {
  Controller c;
  c.dofs = {"a", "b"};
  c.genomes = {read_genome("(+ 1.5 (* x (- -2 y)))", ops()), read_genome("(iflz 3 x (abs 0.25))", ops())};
  return c;
}

}  // namespace

TEST_CASE("constants are read DOF by DOF, left to right as printed", "[interp][constants]") {
  const Controller c = two_dofs();
  CHECK(constant_count(c) == 4);
  CHECK(controller_constants(c) == std::vector<double>{1.5, -2, 3, 0.25});
  Controller none;
  none.dofs = {"a"};
  none.genomes = {read_genome("(+ x y)", ops())};
  CHECK(constant_count(none) == 0);
  CHECK(controller_constants(none).empty());
}

TEST_CASE("with_constants replaces the values only", "[interp][constants]") {
  const Controller c = two_dofs();
  const std::vector<double> v = {0.1, 0.2, -0.3, 7};
  const Controller d = with_constants(c, v);
  CHECK(controller_constants(d) == v);
  CHECK(print_genome(d.genomes[0], ops()) == "(+ 0.1 (* x (- 0.2 y)))");
  CHECK(print_genome(d.genomes[1], ops()) == "(iflz -0.3 x (abs 7))");
  CHECK(controller_constants(with_constants(c, {1, 2, 3, 1e12}))[3] == 1e12);  // the limit itself
  for (size_t g = 0; g < 2; ++g)
    for (size_t i = 0; i < c.genomes[g].size(); ++i) {
      const Node& a = c.genomes[g].nodes[i];
      const Node& b = d.genomes[g].nodes[i];
      CHECK(a.kind == b.kind);
      CHECK(a.length == b.length);
      CHECK(a.slot == b.slot);
      if (a.kind == NodeKind::Apply) CHECK(a.op == b.op);
    }
  CHECK(with_constants(c, controller_constants(c)) == c);
  // Round trip through the text a .gp file holds: every value bit for bit.
  const std::vector<double> odd = {0.1 + 0.2, -1.0 / 3.0, 5e-324, 123456.789};
  const Controller e = with_constants(c, odd);
  Controller back;
  back.dofs = e.dofs;
  for (const Genome& g : e.genomes) back.genomes.push_back(read_genome(print_genome(g, ops()), ops()));
  CHECK(controller_constants(back) == odd);
}

TEST_CASE("with_constants refuses a wrong count and values a .gp file cannot hold", "[interp][constants]") {
  const Controller c = two_dofs();
  CHECK_THROWS_AS(with_constants(c, {1, 2, 3}), UsageError);
  CHECK_THROWS_AS(with_constants(c, {1, 2, 3, 4, 5}), UsageError);
  CHECK_THROWS_AS(with_constants(c, {1, 2, 3, std::numeric_limits<double>::quiet_NaN()}), UsageError);
  CHECK_THROWS_AS(with_constants(c, {1, 2, 3, INFINITY}), UsageError);
  CHECK_THROWS_AS(with_constants(c, {1, 2, 3, 1.5e12}), UsageError);
  Controller bad = c;
  bad.dofs.push_back("c");
  CHECK_THROWS_AS(with_constants(bad, {1, 2, 3, 4}), UsageError);
}
