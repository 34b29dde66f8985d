// DeepMimic character and controller files: the shipped humanoid as built, DOF angle semantics
// on posed figures, a hand-made file with every joint type and shape, and clear errors for bad
// files (never a crash).
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "sim/binding.hpp"
#include "sim/sim.hpp"

using namespace evo::sim;
using Catch::Matchers::Contains;

namespace {

const std::string kDir = std::string(EVO_DATA) + "/deepmimic";
const std::string kHumanoid = kDir + "/humanoid3d.txt";
const std::string kGains = kDir + "/humanoid3d_ctrl.txt";

CreatureDef humanoid() {
  DeepMimicOptions o;
  o.gains = read_deepmimic_gains_file(kGains);
  return read_deepmimic_character_file(kHumanoid, o);
}

// A small file: a root sphere, a spherical "hip" to a capsule, a revolute "knee" to a box
// foot, a fixed "toe" sphere. `patch` replaces the first occurrence of `from` by `to`.
std::string small_file(const std::string& from = "", const std::string& to = "") {
  std::string s = R"({
 "Skeleton": { "Joints": [
  {"ID": 0, "Name": "root", "Type": "none", "Parent": -1, "AttachX": 0, "AttachY": 0, "AttachZ": 0},
  {"ID": 1, "Name": "hip", "Type": "spherical", "Parent": 0, "AttachX": 0, "AttachY": -0.1, "AttachZ": 0.1,
   "LimLow0": -1, "LimHigh0": 1, "LimLow1": -2, "LimHigh1": 2, "LimLow2": -1.5, "LimHigh2": 2.5, "TorqueLim": 100},
  {"ID": 2, "Name": "knee", "Type": "revolute", "Parent": 1, "AttachX": 0, "AttachY": -0.4, "AttachZ": 0,
   "LimLow0": -3, "LimHigh0": 0, "TorqueLim": 80},
  {"ID": 3, "Name": "toe", "Type": "fixed", "Parent": 2, "AttachX": 0.1, "AttachY": -0.4, "AttachZ": 0}
 ]},
 "BodyDefs": [
  {"ID": 0, "Name": "root", "Shape": "sphere", "Mass": 5, "AttachX": 0, "AttachY": 0, "AttachZ": 0, "Param0": 0.2, "Param1": 0.2, "Param2": 0.2},
  {"ID": 1, "Name": "hip", "Shape": "capsule", "Mass": 3, "AttachX": 0, "AttachY": -0.2, "AttachZ": 0, "Param0": 0.1, "Param1": 0.3, "Param2": 0.1},
  {"ID": 2, "Name": "knee", "Shape": "box", "Mass": 1, "AttachX": 0.05, "AttachY": -0.38, "AttachZ": 0, "Param0": 0.2, "Param1": 0.04, "Param2": 0.1},
  {"ID": 3, "Name": "toe", "Shape": "sphere", "Mass": 0.2, "AttachX": 0, "AttachY": 0, "AttachZ": 0, "Param0": 0.04, "Param1": 0.04, "Param2": 0.04}
 ]
})";
  if (!from.empty()) {
    const size_t at = s.find(from);
    REQUIRE(at != std::string::npos);
    s.replace(at, from.size(), to);
  }
  return s;
}

// The ParseError of reading `text`, with its position.
evo::ParseError parse_error(const std::string& text, const DeepMimicOptions& o = {}) {
  try {
    read_deepmimic_character(text, "char.txt", o);
  } catch (const evo::ParseError& e) {
    CHECK(e.file() == "char.txt");
    return e;
  }
  FAIL("no ParseError");
  return evo::ParseError("", 0, 0, "");
}

int line_of(const std::string& text, const std::string& needle) {
  const size_t at = text.find(needle);
  REQUIRE(at != std::string::npos);
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
}

}  // namespace

TEST_CASE("deepmimic: the humanoid as built", "[sim][deepmimic]") {
  const CreatureDef c = humanoid();
  CHECK(c.name == "humanoid3d");
  REQUIRE(c.bodies.size() == 15);
  REQUIRE(c.joints.size() == 14);
  CHECK(c.dofs.size() == 28);  // 8 spherical x 3 + 4 revolute
  CHECK(c.total_mass() == Approx(45.0).epsilon(1e-12));
  CHECK(c.motor == Motor::PD);
  // Shapes and sizes: spheres by diameter, capsules as (diameter, length with caps, diameter).
  const BodyDef& thigh = c.bodies[static_cast<size_t>(c.body_index("right_hip"))];
  CHECK(thigh.shape == Shape::Capsule);
  CHECK(thigh.size.x == Approx(0.11));
  CHECK(thigh.size.y == Approx(0.41));
  CHECK(c.bodies[0].shape == Shape::Sphere);
  const BodyDef& foot = c.bodies[static_cast<size_t>(c.body_index("right_ankle"))];
  CHECK(foot.shape == Shape::Box);
  CHECK(foot.size.z == Approx(0.177));  // the file's X extent, turned to face +Z
  // Turned to face +Z: the right side is -X, the toes are ahead of the ankle.
  CHECK(thigh.position.x < 0.0);
  const JointDef& ankle = c.joints[static_cast<size_t>(c.joint_index("right_ankle"))];
  CHECK(foot.position.z > ankle.anchor.z);
  // Resting on the floor, the two foot boxes are the feet.
  CHECK(foot.position.y - 0.5 * foot.size.y == Approx(0.0).margin(1e-12));
  REQUIRE(c.feet.size() == 2);
  CHECK(c.bodies[static_cast<size_t>(c.left_foot())].name == "left_ankle");
  CHECK(c.bodies[static_cast<size_t>(c.right_foot())].name == "right_ankle");
  CHECK(stance_problem(c).empty());
  // Joint types, limits as the file gives them, torque limits and gains.
  const JointDef& hip = c.joints[static_cast<size_t>(c.joint_index("right_hip"))];
  CHECK(hip.type == JointType::Ball);
  CHECK(hip.lo[0] == -1.57);  // the file's LimLow2 (its Z, evomotion's X)
  CHECK(hip.hi[0] == 2.57);
  CHECK(hip.lo[2] == -1.2);   // its X, evomotion's Z
  CHECK(hip.fmax[0] == 200.0);
  CHECK(hip.kp == 500.0);
  CHECK(hip.kd == 50.0);
  const JointDef& knee = c.joints[static_cast<size_t>(c.joint_index("right_knee"))];
  CHECK(knee.type == JointType::Hinge);
  CHECK(knee.lo[0] == -3.14);
  CHECK(knee.hi[0] == 0.0);
  CHECK(c.joints[static_cast<size_t>(c.joint_index("right_wrist"))].type == JointType::Fixed);
  CHECK(c.dof_index("right_hip-x") >= 0);
  CHECK(c.dof_index("right_knee-x") >= 0);
  CHECK(c.dof_index("right_wrist-x") < 0);
  // ODE holds what the definition says.
  const BuildReport r = inspect_build(WorldDef{}, c, ground_scene());
  CHECK(r.bodies[static_cast<size_t>(c.body_index("chest"))].mass == Approx(14.0).epsilon(1e-12));
  const BuildReport::Joint& rj = r.joints[static_cast<size_t>(c.joint_index("right_hip"))];
  CHECK(rj.type == JointType::Ball);
  CHECK(rj.lo[0] == -1.57);
  CHECK(rj.hi[1] == 1.0);
  CHECK(rj.fmax[2] == 200.0);
}

TEST_CASE("deepmimic: each DOF reads DeepMimic's angle about its axis on a posed figure", "[sim][deepmimic]") {
  const CreatureDef c = humanoid();
  const int thigh = c.body_index("right_hip"), shin = c.body_index("right_knee"), foot = c.body_index("right_ankle");
  auto read = [&](Vec3 axis, double angle, bool leg) {
    std::vector<Quat> q(c.bodies.size());
    const Quat t = axis_angle(axis, angle);
    q[static_cast<size_t>(shin)] = q[static_cast<size_t>(foot)] = t;
    if (leg) q[static_cast<size_t>(thigh)] = t;
    return detail::posed_dof_angles(c, q);
  };
  const size_t hx = static_cast<size_t>(c.dof_index("right_hip-x")), hy = static_cast<size_t>(c.dof_index("right_hip-y")),
               hz = static_cast<size_t>(c.dof_index("right_hip-z")), kx = static_cast<size_t>(c.dof_index("right_knee-x"));
  // The thigh swung forward (its foot toward +Z): a turn about -X, DeepMimic's hip flexion (+).
  std::vector<double> a = read({-1, 0, 0}, 0.4, true);
  CHECK(a[hx] == Approx(0.4).epsilon(1e-9));
  CHECK(a[hy] == Approx(0.0).margin(1e-9));
  CHECK(a[hz] == Approx(0.0).margin(1e-9));
  CHECK(a[kx] == Approx(0.0).margin(1e-9));
  a = read({0, 1, 0}, 0.3, true);  // twist
  CHECK(a[hy] == Approx(0.3).epsilon(1e-9));
  a = read({0, 0, 1}, 0.2, true);  // about the forward axis
  CHECK(a[hz] == Approx(0.2).epsilon(1e-9));
  // The shin bent back (the foot toward -Z): DeepMimic's knee angle is negative.
  a = read({1, 0, 0}, 0.7, false);
  CHECK(a[kx] == Approx(-0.7).epsilon(1e-9));
  CHECK(a[hx] == Approx(0.0).margin(1e-9));
}

TEST_CASE("deepmimic: a hand-made file with every joint type and shape", "[sim][deepmimic]") {
  const CreatureDef c = read_deepmimic_character(small_file(), "small.txt");
  REQUIRE(c.bodies.size() == 4);
  CHECK(c.joints[0].type == JointType::Ball);
  CHECK(c.joints[1].type == JointType::Hinge);
  CHECK(c.joints[2].type == JointType::Fixed);
  CHECK(c.dof_names() == std::vector<std::string>{"hip-x", "hip-y", "hip-z", "knee-x"});
  // A spherical joint's Y range is cut to the Euler angles' domain.
  CHECK(c.joints[0].lo[1] == -1.56);
  CHECK(c.joints[0].hi[1] == 1.56);
  // Without gains the creature's own PD gains serve.
  CHECK(c.joints[0].kd == 0.0);
  CHECK(c.joint_kd(0) == c.pd_kd);
  // The lowest point (the toe sphere or the foot box) rests on y = 0, the file's +X is +Z.
  double lowest = 1e9;
  for (const BodyDef& b : c.bodies) lowest = std::min(lowest, b.position.y - 0.5 * b.size.y);
  CHECK(lowest == Approx(0.0).margin(1e-12));
  CHECK(c.bodies[3].position.z == Approx(0.1));
  CHECK(c.bodies[1].position.x == Approx(-0.1));
  // It builds, and a run of it is deterministic.
  WorldDef w;
  w.step = 0.002;
  EpisodeDef e;
  e.max_steps = 200;
  evo::Controller ctl;
  ctl.dofs = c.dof_names();
  for (size_t i = 0; i < ctl.dofs.size(); ++i) ctl.genomes.push_back(evo::constant_genome(0.1));
  const RunRecord r1 = run_episode(w, c, ground_scene(), e, ctl), r2 = run_episode(w, c, ground_scene(), e, ctl);
  CHECK(r1.steps > 0);
  CHECK(r1 == r2);
}

TEST_CASE("deepmimic: bad character files are clear errors with their position", "[sim][deepmimic]") {
  struct Case {
    std::string from, to, needle, message;
  };
  const std::vector<Case> cases = {
      {"\"Type\": \"revolute\"", "\"Type\": \"hinged\"", "\"hinged\"", "unknown joint type \"hinged\""},
      {"\"Type\": \"revolute\"", "\"Type\": \"planar\"", "\"planar\"", "planar joints are not supported"},
      {"\"Parent\": 1,", "\"Parent\": 5,", "\"Parent\": 5", "\"Parent\" must be a joint listed before it"},
      {"\"Mass\": 3,", "\"Mass\": -3,", "\"Mass\": -3", "\"Mass\" must be in (0, 1e9] kg"},
      {"\"Mass\": 3,", "\"Mass\": NaN,", "NaN", "expected a JSON value"},
      {"\"Mass\": 3,", "\"Mass\": \"3\",", "\"3\"", "\"Mass\" must be a number, not a string"},
      {"\"Shape\": \"box\"", "\"Shape\": \"cone\"", "\"cone\"", "unknown shape \"cone\""},
      {"\"LimLow0\": -3,", "\"LimLow0\": 3,", "\"LimLow0\": 3", "must be below \"LimHigh0\""},
      {"\"TorqueLim\": 80", "\"TorqueLim\": 0", "\"TorqueLim\": 0", "\"TorqueLim\" must be in (0, 1e6]"},
      {"\"AttachZ\": 0.1,", "\"AttachZ\": 0.1, \"AttachThetaY\": 0.5,", "0.5,", "(a turned joint frame) is not supported"},
      {"\"Param0\": 0.1, \"Param1\": 0.3", "\"Param0\": 0, \"Param1\": 0.3", "\"Param0\": 0, \"Param1\": 0.3",
       "\"Param0\" must be in (0, 1000]"},
  };
  for (const Case& k : cases) {
    INFO(k.to);
    const std::string text = small_file(k.from, k.to);
    const evo::ParseError e = parse_error(text);
    CHECK_THAT(e.message(), Contains(k.message));
    CHECK(e.line() == line_of(text, k.needle));
    CHECK(e.column() > 0);
  }
  // One BodyDef missing; the root not first; truncated JSON.
  std::string text = small_file();
  const size_t toe = text.find(",\n  {\"ID\": 3, \"Name\": \"toe\", \"Shape\"");
  REQUIRE(toe != std::string::npos);
  text.erase(toe, text.find('}', toe + 5) + 1 - toe);
  CHECK_THAT(parse_error(text).message(), Contains("one body per joint (4), gives 3"));
  CHECK_THAT(parse_error(small_file("\"Type\": \"none\"", "\"Type\": \"spherical\"")).message(),
             Contains("the root's \"Type\" must be \"none\""));
  CHECK_THAT(parse_error(small_file().substr(0, 300)).message(), Contains("expected"));
  CHECK_THAT(parse_error("[]").message(), Contains("must be an object"));
  // Gains naming a joint the figure lacks.
  DeepMimicOptions o;
  o.gains = read_deepmimic_gains("{\"PDControllers\": [\n {\"Name\": \"elbow\", \"Kp\": 1, \"Kd\": 1}]}", "g.txt");
  try {
    read_deepmimic_character(small_file(), "char.txt", o);
    FAIL("gains for an unknown joint accepted");
  } catch (const evo::ParseError& e) {
    CHECK(e.file() == "char.txt");
    CHECK(e.line() == 2);
    CHECK_THAT(e.message(), Contains("'elbow'"));
  }
  CHECK_THROWS_AS(read_deepmimic_gains("{\"PDControllers\": [{\"Name\": \"a\", \"Kp\": -1, \"Kd\": 1}]}"), evo::ParseError);
  CHECK_THROWS_AS(read_deepmimic_gains("{\"PDControllers\": [{\"Name\": \"a\", \"Kp\": 1}]}"), evo::ParseError);
}
