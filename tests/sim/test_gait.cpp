// Gait sensors and the SIMBICON control mode: the stance latch's switching rules, the sensors'
// readings on posed figures, and the torque identity tau_stance = -tau_torso - tau_swing.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "sim/sim.hpp"

using namespace evo::sim;
using Catch::Matchers::Contains;

namespace {

CreatureDef humanoid() {
  DeepMimicOptions o;
  o.gains = read_deepmimic_gains_file(std::string(EVO_DATA) + "/deepmimic/humanoid3d_ctrl.txt");
  CreatureDef c = read_deepmimic_character_file(std::string(EVO_DATA) + "/deepmimic/humanoid3d.txt", o);
  c.gait_sensors = true;
  return c;
}

Vec3 turned(double a, Vec3 v) { return {v.x * std::cos(a) + v.z * std::sin(a), v.y, -v.x * std::sin(a) + v.z * std::cos(a)}; }

// `c` turned by `a` radians about the vertical axis through the origin (its heading becomes a).
CreatureDef turned(double a, CreatureDef c) {
  const Quat q = axis_angle({0, 1, 0}, a);
  for (BodyDef& b : c.bodies) b.position = turned(a, b.position), b.orientation = q;
  for (JointDef& j : c.joints) {
    j.anchor = turned(a, j.anchor);
    for (Vec3& x : j.axis) x = turned(a, x);
  }
  return c;
}

EpisodeDef standing(int steps) {
  EpisodeDef e;
  e.max_steps = steps;
  e.max_height_on = e.inactivity_on = e.forward_on = e.horizontal_on = false;
  return e;
}

WorldDef world() {
  WorldDef w;
  w.mu = 1;
  w.friction = WorldDef::Friction::Coulomb;
  w.step = 0.002;
  return w;
}

evo::Controller zeros(const CreatureDef& c) {
  evo::Controller ctl;
  ctl.dofs = c.dof_names();
  for (size_t i = 0; i < ctl.dofs.size(); ++i) ctl.genomes.push_back(evo::constant_genome(0.0));
  return ctl;
}

// The steps at which channel 0 of `r` changes value.
std::vector<int> changes(const RunRecord& r) {
  std::vector<int> out;
  const std::vector<double>& v = r.traces[0].values;
  for (size_t k = 1; k < v.size(); ++k)
    if (v[k] != v[k - 1]) out.push_back(static_cast<int>(k));
  return out;
}

}  // namespace

TEST_CASE("gait: the stance flips on the swing foot's touchdown after the dwell", "[sim][gait]") {
  const CreatureDef c = humanoid();
  EpisodeDef e = standing(140);
  e.gait_dwell = 0.051;  // 26 steps of 0.002 s: standing, the swing foot always touches
  e.gait_timeout = 10.0;
  e.trace = {"(stance)", "(state-time)"};
  const RunRecord r = run_episode(world(), c, ground_scene(), e, zeros(c));
  REQUIRE(r.steps == 140);
  CHECK(r.traces[0].values[0] == 1.0);  // gait_first_stance: right
  CHECK(changes(r) == std::vector<int>{26, 52, 78, 104, 130});
  CHECK(r.touchdowns == 5);
  CHECK(r.traces[0].values[26] == -1.0);
  CHECK(r.traces[1].values[25] == Approx(0.05));
  CHECK(r.traces[1].values[26] == 0.0);
  CHECK(r.traces[1].values[27] == Approx(0.002));
  e.gait_first_stance = -1;
  CHECK(run_episode(world(), c, ground_scene(), e, zeros(c)).traces[0].values[0] == -1.0);
}

TEST_CASE("gait: with the feet in the air the stance flips at the timeout", "[sim][gait]") {
  const CreatureDef c = humanoid();
  WorldDef w = world();
  w.gravity = {0, 0, 0};
  SceneDef s = ground_scene();
  s.creature_offset = {0, 3, 0};
  EpisodeDef e = standing(130);
  e.gait_dwell = 0.01;
  e.gait_timeout = 0.101;  // 51 steps
  e.trace = {"(stance)"};
  const RunRecord r = run_episode(w, c, s, e, zeros(c));
  CHECK(changes(r) == std::vector<int>{51, 102});
  CHECK(r.touchdowns == 0);  // timeouts are not touchdowns
}

TEST_CASE("gait: world-frame angles and the centre of mass in the heading frame on posed figures", "[sim][gait]") {
  const CreatureDef c = humanoid();
  EpisodeDef e = standing(1);
  e.trace = {"(yaw root)", "(pitch root)", "(roll root)", "(yaw right_ankle)", "(com-stance x)", "(com-stance z)",
             "(com-stance-vel x)", "(com-stance-vel z)"};
  const RunRecord r0 = run_episode(world(), c, ground_scene(), e, zeros(c));
  // At rest: the centre of mass against the right (stance) ankle, as the bodies give it.
  double m = 0, cx = 0, cz = 0;
  for (const BodyDef& b : c.bodies) m += b.body_mass(), cx += b.body_mass() * b.position.x, cz += b.body_mass() * b.position.z;
  const Vec3 ankle = c.joints[static_cast<size_t>(c.joint_index("right_ankle"))].anchor;
  CHECK(r0.traces[0].values[0] == Approx(0.0).margin(1e-12));
  CHECK(r0.traces[4].values[0] == Approx(cx / m - ankle.x).epsilon(1e-9));
  CHECK(r0.traces[5].values[0] == Approx(cz / m - ankle.z).margin(1e-9));
  CHECK(r0.traces[4].values[0] > 0.08);  // the centre of mass lies left (+X) of the right ankle
  // Turned by 0.6 rad: the yaws read 0.6 and the heading-frame offsets stay what they were.
  const CreatureDef t = turned(0.6, c);
  const RunRecord r1 = run_episode(world(), t, ground_scene(), e, zeros(t));
  CHECK(r1.traces[0].values[0] == Approx(0.6).epsilon(1e-12));
  CHECK(r1.max_heading >= 0.6 - 1e-12);
  CHECK(r1.traces[3].values[0] == Approx(0.6).epsilon(1e-12));
  CHECK(r1.traces[1].values[0] == Approx(0.0).margin(1e-12));
  CHECK(r1.traces[2].values[0] == Approx(0.0).margin(1e-12));
  CHECK(r1.traces[4].values[0] == Approx(r0.traces[4].values[0]).epsilon(1e-9));
  CHECK(r1.traces[5].values[0] == Approx(r0.traces[5].values[0]).margin(1e-9));
  // Pitched forward by 0.2 rad about +X (its up axis toward +Z) and rolled about -Z.
  CreatureDef p = c;
  for (BodyDef& b : p.bodies) b.orientation = axis_angle({1, 0, 0}, 0.2);
  const RunRecord r2 = run_episode(world(), p, ground_scene(), e, zeros(p));
  CHECK(r2.traces[1].values[0] == Approx(0.2).epsilon(1e-12));
  for (BodyDef& b : p.bodies) b.orientation = axis_angle({0, 0, -1}, 0.15);
  const RunRecord r3 = run_episode(world(), p, ground_scene(), e, zeros(p));
  CHECK(r3.traces[2].values[0] == Approx(0.15).epsilon(1e-12));
  CHECK(r3.traces[1].values[0] == Approx(0.0).margin(1e-12));
}

TEST_CASE("simbicon: the stance hip takes -tau_torso - tau_swing, and the torso's torque leans it to its target",
          "[sim][gait]") {
  const CreatureDef c = humanoid();
  EpisodeDef e = standing(300);
  e.control = EpisodeDef::Control::Simbicon;
  e.fallen_on = true;
  const char* parts[3] = {"torso", "swing-hip", "stance-hip"};
  for (const char* p : parts)
    for (const char* a : {"x", "y", "z"}) e.trace.push_back(std::string("(torque ") + p + " " + a + ")");
  e.trace.push_back("(pitch root)");
  // The stance hip's genomes give the torso's targets: pitch 0.1 on the X DOFs.
  evo::Controller ctl = zeros(c);
  ctl.genomes[static_cast<size_t>(c.dof_index("right_hip-x"))] = evo::constant_genome(0.1);
  ctl.genomes[static_cast<size_t>(c.dof_index("left_hip-x"))] = evo::constant_genome(0.1);
  const RunRecord r = run_episode(world(), c, ground_scene(), e, ctl);
  REQUIRE(r.steps > 20);
  const double limit = c.joints[static_cast<size_t>(c.joint_index("right_hip"))].fmax[0];
  int unclamped = 0;
  for (int k = 0; k < r.steps; ++k) {
    double v[9];
    for (int i = 0; i < 9; ++i) v[i] = r.traces[static_cast<size_t>(i)].values[static_cast<size_t>(k)];
    const double n = std::sqrt(v[6] * v[6] + v[7] * v[7] + v[8] * v[8]);
    CHECK(n <= limit * (1 + 1e-12));
    if (n < limit * 0.999) {
      ++unclamped;
      for (int i = 0; i < 3; ++i) CHECK(v[6 + i] == Approx(-v[i] - v[3 + i]).margin(1e-9));
    }
  }
  CHECK(unclamped > 20);
  // At the start the torso stands upright with no spin: its torque is kp x (0.1 - 0) about +X.
  CHECK(r.traces[0].values[0] == Approx(e.simbicon_torso_kp * 0.1).epsilon(1e-9));
  // And the root pitches forward toward its target.
  CHECK(r.traces[9].values[60] > 0.02);
}

TEST_CASE("gait: bad settings and figures are clear errors", "[sim][gait]") {
  CreatureDef c = humanoid();
  EpisodeDef e = standing(10);
  e.gait_timeout = 0.1;
  e.gait_dwell = 0.2;
  CHECK_THROWS_WITH(run_episode(world(), c, ground_scene(), e, zeros(c)), Contains("gait_timeout must be longer than gait_dwell"));
  e = standing(10);
  e.gait_first_stance = 0;
  CHECK_THROWS_WITH(run_episode(world(), c, ground_scene(), e, zeros(c)), Contains("gait_first_stance"));
  e = standing(10);
  e.control = EpisodeDef::Control::Simbicon;
  c.gait_sensors = false;
  CHECK_THROWS_WITH(run_episode(world(), c, ground_scene(), e, zeros(c)), Contains("needs the gait sensors"));
  CreatureDef one = humanoid();
  one.feet.pop_back();
  CHECK_THROWS_WITH(validate(one), Contains("exactly two feet"));
  // A figure whose left hip has no DOF about the forward axis cannot take the mode.
  CreatureDef hinged = humanoid();
  c.gait_sensors = true;
  std::vector<DofDef> dofs;
  for (const DofDef& d : hinged.dofs)
    if (d.name != "left_hip-z") dofs.push_back(d);
  hinged.dofs = dofs;
  CHECK_THROWS_WITH(run_episode(world(), hinged, ground_scene(), e, zeros(hinged)), Contains("at the left hip"));
}
