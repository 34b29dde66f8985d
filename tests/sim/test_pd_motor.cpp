// The PD motor model (implicit damping through the motor row's CFM) against the analytic step
// response of a damped oscillator, and ball joints' Euler angles against posed bodies.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "sim/binding.hpp"
#include "sim/sim.hpp"

using namespace evo::sim;

namespace {

// A 2 kg rod hanging from a 1000 kg block on a hinge about X, under Motor::PD.
CreatureDef pendulum(JointType type) {
  CreatureDef c;
  c.name = "pendulum";
  c.motor = Motor::PD;
  BodyDef a;
  a.name = "block";
  a.size = {0.2, 0.2, 0.2};
  a.position = {0, 1, 0};
  a.mass = 1000;
  BodyDef b;
  b.name = "rod";
  b.size = {0.1, 0.4, 0.1};
  b.position = {0, 0.7, 0};
  b.parent = 0;
  b.mass = 2.0;
  c.bodies = {a, b};
  JointDef j;
  j.name = "j";
  j.type = type;
  j.body1 = 0;
  j.body2 = 1;
  j.anchor = {0, 0.9, 0};
  j.axis[0] = {1, 0, 0}, j.axis[1] = {0, 1, 0}, j.axis[2] = {0, 0, 1};
  j.axis_label[0] = "x", j.axis_label[1] = "y", j.axis_label[2] = "z";
  for (int k = 0; k < 3; ++k) j.lo[k] = -1.5, j.hi[k] = 1.5, j.fmax[k] = 1e5;
  j.kp = 50;
  j.kd = 2;
  c.joints = {j};
  c.dofs.push_back({"jx", 0, 0});
  if (type == JointType::Ball) c.dofs.push_back({"jy", 0, 1}), c.dofs.push_back({"jz", 0, 2});
  return c;
}

}  // namespace

TEST_CASE("pd motor: a step response follows the damped oscillator of kp, kd and the inertia", "[sim][motor]") {
  for (JointType type : {JointType::Hinge, JointType::Ball}) {
    const CreatureDef c = pendulum(type);
    WorldDef w;
    w.gravity = {0, 0, 0};
    w.step = 0.001;
    w.angular_damping = w.linear_damping = 0;
    EpisodeDef e;
    e.max_steps = 600;
    e.max_height_on = e.inactivity_on = e.forward_on = e.horizontal_on = false;
    e.trace = {"(angle x j)"};
    SceneDef s = ground_scene();
    s.creature_offset = {0, 5, 0};
    evo::Controller ctl;
    ctl.dofs = c.dof_names();
    ctl.genomes.push_back(evo::constant_genome(0.5));
    while (ctl.genomes.size() < ctl.dofs.size()) ctl.genomes.push_back(evo::constant_genome(0.0));
    const RunRecord r = run_episode(w, c, s, e, ctl);
    REQUIRE(r.steps == 600);
    // The rod about its end: m (ly^2 + lz^2) / 12 + m (ly / 2)^2. ODE's angle is the parent's
    // turn relative to the child, so the response is the target's: it starts at 0 and settles at 0.5.
    const double inertia = 2.0 * (0.16 + 0.01) / 12 + 2.0 * 0.04;
    const double wn = std::sqrt(50 / inertia), zeta = 2 / (2 * std::sqrt(50 * inertia)), wd = wn * std::sqrt(1 - zeta * zeta);
    double worst = 0;
    for (int k = 20; k < 600; ++k) {
      const double t = (k + 1) * w.step;
      const double x = 0.5 * (1 - std::exp(-zeta * wn * t) * (std::cos(wd * t) + zeta / std::sqrt(1 - zeta * zeta) * std::sin(wd * t)));
      worst = std::max(worst, std::fabs(r.traces[0].values[static_cast<size_t>(k)] - x));
    }
    INFO("joint type " << joint_type_name(type));
    // Within 1% of the step height all along (the overshoot is 11%): a CFM scaled otherwise
    // would change the damping by the step's factor of a thousand.
    CHECK(worst < 0.005);
  }
}

TEST_CASE("ball joint: the three Euler angles of a posed child, and their signs", "[sim][motor]") {
  CreatureDef c = pendulum(JointType::Ball);
  const Vec3 axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (int a = 0; a < 3; ++a) {
    const Quat q[2] = {Quat{}, axis_angle(axes[a], 0.3)};
    const std::vector<double> got = detail::posed_dof_angles(c, q);
    REQUIRE(got.size() == 3);
    // ODE's convention, as for hinges: the parent's right-handed turn relative to the child.
    for (int k = 0; k < 3; ++k) CHECK(got[static_cast<size_t>(k)] == Approx(k == a ? -0.3 : 0.0).margin(1e-12));
  }
  // A turn about axis 0 then about the middle axis reads as those two angles.
  const Quat x = axis_angle({1, 0, 0}, 0.3), y = axis_angle({0, 1, 0}, 0.2);
  const Quat xy{x.w * y.w - x.x * y.x, x.w * y.x + x.x * y.w, x.w * y.y + x.y * y.w, x.x * y.y};
  const Quat q[2] = {Quat{}, xy};
  const std::vector<double> got = detail::posed_dof_angles(c, q);
  CHECK(got[0] == Approx(-0.3).margin(1e-12));
  CHECK(got[1] == Approx(-0.2).margin(1e-12));
  CHECK(got[2] == Approx(0.0).margin(1e-12));
  // The middle axis's stops must stay inside the Euler angles' domain.
  c.joints[0].hi[1] = 1.6;
  CHECK_THROWS_WITH(validate(c), Catch::Matchers::Contains("inside (-pi/2, pi/2)"));
}
