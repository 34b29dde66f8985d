// The Sims creature: build (masses, joint types, stops read back from ODE),
// DOF order, input names, axis conventions, validation.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "sim/sim.hpp"
#include "sim_test_support.hpp"

using namespace evo::sim;
using Catch::Matchers::Contains;

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
}

TEST_CASE("sims creature: names, DOF order and input names", "[sim][creature]") {
  const CreatureDef c = sims_creature();
  CHECK(c.name == "sims");
  REQUIRE(c.bodies.size() == 5);
  CHECK(c.bodies[0].name == "root");
  CHECK(c.bodies[1].name == "left-upper-arm");
  CHECK(c.bodies[2].name == "left-forearm");
  CHECK(c.bodies[3].name == "right-upper-arm");
  CHECK(c.bodies[4].name == "right-forearm");
  CHECK(c.bodies[0].parent == -1);
  CHECK(c.bodies[2].parent == 1);
  CHECK(c.bodies[4].parent == 3);
  CHECK(c.dof_names() == std::vector<std::string>{"left-shoulder-z", "left-shoulder-y", "left-elbow",
                                                  "right-shoulder-z", "right-shoulder-y", "right-elbow"});
  const std::vector<std::string> in = c.inputs();
  REQUIRE(in.size() == 1 + 15 + 6);
  CHECK(in[0] == "time");
  CHECK(in[1] == "(pos x root)");
  CHECK(in[2] == "(pos y root)");
  CHECK(in[3] == "(pos z root)");
  CHECK(in[8] == "(pos y left-forearm)");
  CHECK(in[16] == "(angle z left-shoulder)");
  CHECK(in[17] == "(angle y left-shoulder)");
  CHECK(in[18] == "(angle y left-elbow)");
  CHECK(in[21] == "(angle y right-elbow)");
  CHECK(c.body_height() == 2.0);
  // Every input name reads as a genome input.
  const evo::OperatorSet ops = sim_test::test_operators(c);
  for (size_t i = 0; i < in.size(); ++i) CHECK(ops.input_index(in[i]) == static_cast<int>(i));
  CHECK_NOTHROW(validate(c));
}

TEST_CASE("sims creature: ODE masses, geometry, joint types and stops", "[sim][creature]") {
  const CreatureDef c = sims_creature();
  const BuildReport r = inspect_build(WorldDef{}, c, ground_scene());
  REQUIRE(r.bodies.size() == 5);
  // Masses are density x box volume: 0.5 x 1.2 x 2 x 1.2 and 0.25 x 1 x 0.4 x 0.4.
  CHECK(r.bodies[0].mass == Approx(0.5 * 1.2 * 2.0 * 1.2).epsilon(1e-12));
  for (int i = 1; i < 5; ++i) CHECK(r.bodies[static_cast<size_t>(i)].mass == Approx(0.25 * 1.0 * 0.4 * 0.4).epsilon(1e-12));
  CHECK(r.bodies[0].size == Vec3{1.2, 2.0, 1.2});
  CHECK(r.bodies[0].position == Vec3{0.0, 1.0, 0.0});      // resting on y = 0
  CHECK(r.bodies[2].position == Vec3{2.1, 1.0, 0.0});      // left is +X when facing +Z
  CHECK(r.bodies[4].position == Vec3{-2.1, 1.0, 0.0});
  double total = 0;
  for (const auto& b : r.bodies) total += b.mass;
  CHECK(total == Approx(c.total_mass()).epsilon(1e-12));
  CHECK(r.environment_geoms == 1);

  REQUIRE(r.joints.size() == 4);
  const auto& ls = r.joints[0];
  const auto& le = r.joints[1];
  CHECK(ls.name == "left-shoulder");
  CHECK(ls.type == JointType::Universal);
  CHECK(le.type == JointType::Hinge);
  CHECK(r.joints[2].type == JointType::Universal);
  CHECK(r.joints[3].type == JointType::Hinge);
  for (int side = 0; side < 2; ++side) {
    const auto& s = r.joints[static_cast<size_t>(2 * side)];
    const auto& e = r.joints[static_cast<size_t>(2 * side + 1)];
    CHECK(s.lo[0] == Approx(-45 * kDeg));
    CHECK(s.hi[0] == Approx(45 * kDeg));
    CHECK(s.lo[1] == Approx(0.0));
    CHECK(s.hi[1] == Approx(70 * kDeg));
    CHECK(e.lo[0] == Approx(0.0));
    CHECK(e.hi[0] == Approx(45 * kDeg));
    CHECK(s.fmax[0] == c.motor_fmax);
    CHECK(s.fmax[1] == c.motor_fmax);
    CHECK(e.fmax[0] == c.motor_fmax);
    CHECK(std::fabs(s.angle[0]) < 1e-12);
    CHECK(std::fabs(s.angle[1]) < 1e-12);
    CHECK(std::fabs(e.angle[0]) < 1e-12);
    // Shoulder axis 1 is world Z, axis 2 world Y; the elbow's is Y.
    CHECK(std::fabs(s.axis[0].z) == Approx(1.0));
    CHECK(std::fabs(s.axis[1].y) == Approx(1.0));
    CHECK(std::fabs(e.axis[0].y) == Approx(1.0));
  }
  CHECK(ls.anchor.x == Approx(0.6));
  CHECK(le.anchor.x == Approx(1.6));
  CHECK(r.joints[2].anchor.x == Approx(-0.6));
  CHECK(r.joints[3].anchor.x == Approx(-1.6));

  const BuildReport beam = inspect_build(WorldDef{}, c, beam_scene(c));
  CHECK(beam.environment_geoms == 2);
  CHECK(beam.bodies[0].position.y == Approx(1.0 + kBeamHeight));

  // The beam scene puts the creature's lowest corner on the beam, wherever it was defined.
  CreatureDef high = c;
  for (BodyDef& b : high.bodies) b.position.y += 0.5;
  CHECK(beam_scene(high).creature_offset.y == Approx(kBeamHeight - 0.5));
  CreatureDef turned = c;
  turned.bodies.resize(1);
  turned.joints.clear();
  turned.dofs.clear();
  turned.bodies[0].orientation = axis_angle({0, 0, 1}, std::numbers::pi / 2);  // lying on its side
  CHECK(beam_scene(turned).creature_offset.y == Approx(kBeamHeight - (1.0 - 0.6)));
}

TEST_CASE("sims creature: positive angles raise, swing forward and bend forward", "[sim][creature]") {
  const CreatureDef c = sims_creature();
  EpisodeDef e;
  e.max_steps = 100;
  e.inactivity_on = false;
  e.trace = {"(pos x left-forearm)", "(pos y left-forearm)", "(pos z left-forearm)",
             "(pos x right-forearm)", "(pos y right-forearm)", "(pos z right-forearm)"};
  auto run_one = [&](int dof, double value) {
    evo::Controller k = sim_test::constant_controller(c, 0.0);
    k.genomes[static_cast<size_t>(dof)] = evo::constant_genome(value);
    return run_episode(WorldDef{}, c, ground_scene(), e, k);
  };
  auto last = [](const RunRecord& r, int ch) { return r.traces[static_cast<size_t>(ch)].values.back(); };
  for (int side = 0; side < 2; ++side) {
    const int base = 3 * side;  // DOF and trace offsets of this side
    INFO("side " << (side == 0 ? "left" : "right"));
    const RunRecord up = run_one(base + 0, 0.7);
    CHECK(last(up, base + 1) > 1.6);          // forearm raised above the shoulder (y = 1)
    const RunRecord fwd = run_one(base + 1, 0.7);
    CHECK(last(fwd, base + 2) > 0.7);         // forearm swung toward +Z
    const RunRecord bend = run_one(base + 2, 0.7);
    CHECK(last(bend, base + 2) > 0.25);       // forearm bent toward +Z
    const RunRecord none = run_one(base + 2, 0.0);
    CHECK(std::fabs(last(none, base + 2)) < 0.1);
  }
}

TEST_CASE("creature validation names the problem", "[sim][creature]") {
  CreatureDef c = sims_creature();
  c.bodies[2].name = "left-upper-arm";
  CHECK_THROWS_WITH(validate(c), Contains("duplicate body name"));
  c = sims_creature();
  c.joints[0].lo[1] = 1.0;
  c.joints[0].hi[1] = 0.5;
  CHECK_THROWS_WITH(validate(c), Contains("stops crossed"));
  c = sims_creature();
  c.joints[1].hi[0] = 4.0;
  CHECK_THROWS_WITH(validate(c), Contains("[-pi, pi]"));
  c = sims_creature();
  c.joints[0].axis[1] = {0, 1, 1};
  CHECK_THROWS_WITH(validate(c), Contains("perpendicular"));
  c = sims_creature();
  c.bodies[1].density = 0;
  CHECK_THROWS_WITH(validate(c), Contains("density"));
  c = sims_creature();
  c.bodies[1].size.y = NAN;
  CHECK_THROWS_WITH(validate(c), Contains("size"));
  c = sims_creature();
  c.dofs[1].axis = 0;
  CHECK_THROWS_WITH(validate(c), Contains("already driven"));
  c = sims_creature();
  c.dofs[2].axis = 1;  // the elbow is a hinge: one axis
  CHECK_THROWS_WITH(validate(c), Contains("axis index"));
  c = sims_creature();
  c.bodies[0].name = "my root";
  CHECK_THROWS_WITH(validate(c), Contains("name"));
  c = sims_creature();
  c.motor_fmax = INFINITY;
  CHECK_THROWS_WITH(validate(c), Contains("motor_fmax"));
  c = sims_creature();
  c.joints[0].body2 = 7;
  CHECK_THROWS_AS(run_episode(WorldDef{}, c, ground_scene(), EpisodeDef{}, sim_test::constant_controller(c, 0)),
                  evo::UsageError);
}
