// Creatures from BVH: the limits sidecar, boxes, joints and DOFs, and a short run.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "sim/sim.hpp"

using namespace evo::sim;

namespace {

const std::string kMocap = std::string(EVO_SHARED_DATA) + "/mocapbank-walk.bvh";
const std::string kMocapLimits = std::string(EVO_TEST_DATA) + "/mocapbank-walk.limits";
const std::string kThesis = std::string(EVO_TEST_DATA) + "/thesis-sims.bvh";
const std::string kThesisLimits = std::string(EVO_TEST_DATA) + "/thesis-sims.limits";
constexpr double kRad = std::numbers::pi / 180.0;

evo::ParseError limits_error(const std::string& text) {
  try {
    read_joint_limits(text, "x.limits");
  } catch (const evo::ParseError& e) {
    return e;
  }
  FAIL("no ParseError for " << text);
  throw;
}

evo::ParseError build_error(const std::string& limits_text) {
  const BvhSkeleton s = read_bvh_file(kMocap);
  const JointLimits l = read_joint_limits(limits_text, "x.limits");
  try {
    bvh_to_creature(s, l);
  } catch (const evo::ParseError& e) {
    return e;
  }
  FAIL("no ParseError for " << limits_text);
  throw;
}

evo::Controller constant_controller(const CreatureDef& c, const char* genome) {
  const evo::OperatorSet ops = evo::thesis_operators(c.inputs());
  evo::Controller k;
  k.dofs = c.dof_names();
  for (size_t i = 0; i < k.dofs.size(); ++i) k.genomes.push_back(evo::read_genome(genome, ops));
  return k;
}

}  // namespace

TEST_CASE("the limits sidecar reads defaults, joints and axes", "[sim][bvh]") {
  const JointLimits l = read_joint_limits(
      "; comment\n(limits (joint LeftElbow (y 0 45))\n (joint LeftShoulder (z -45 45) (y 0 70)) (default -20 25) (joint Neck))",
      "a.limits");
  CHECK(l.default_lo == -20);
  CHECK(l.default_hi == 25);
  REQUIRE(l.joints.size() == 3);
  const JointLimits::Joint* s = l.find("LeftShoulder");
  REQUIRE(s);
  REQUIRE(s->ranges.size() == 2);
  CHECK(s->ranges[0].axis == 2);
  CHECK(s->ranges[0].lo == -45);
  CHECK(s->ranges[1].axis == 1);
  CHECK(s->ranges[1].hi == 70);
  CHECK(s->line == 3);
  CHECK(l.find("Neck")->ranges.empty());
  CHECK(l.find("Nope") == nullptr);
  const JointLimits d = read_joint_limits("(limits)");
  CHECK(d.default_lo == -30);
  CHECK(d.default_hi == 30);
  const JointLimits f = read_joint_limits_file(kMocapLimits);
  CHECK(f.joints.size() == 18);
  CHECK(f.file == kMocapLimits);
}

TEST_CASE("bad limits files give ParseErrors with line and column", "[sim][bvh]") {
  auto check = [](const std::string& text, int line, int column, const std::string& what) {
    const evo::ParseError e = limits_error(text);
    INFO(e.what());
    CHECK(e.file() == "x.limits");
    CHECK(e.line() == line);
    CHECK(e.column() == column);
    CHECK(e.message().find(what) != std::string::npos);
  };
  check("", 1, 1, "empty limits file");
  check("(limit)", 1, 1, "expected (limits");
  check("(limits)\n(limits)", 2, 1, "trailing data");
  check("(limits\n  (joint A (w 0 1)))", 2, 13, "unknown axis 'w'");
  check("(limits\n  (joint A (x 10 5)))", 2, 15, "above upper limit");
  check("(limits (joint A (x 0 200)))", 1, 23, "[-180, 180]");
  check("(limits (joint A (x 0 a)))", 1, 23, "expected a number");
  check("(limits (joint A (x 0)))", 1, 18, "exactly two numbers");
  check("(limits (joint A (x 0 1) (x 0 2)))", 1, 26, "axis x given twice");
  check("(limits (joint A) (joint A))", 1, 26, "listed twice");
  check("(limits (default 0 1) (default 0 2))", 1, 23, "second (default");
  check("(limits (range A))", 1, 10, "unknown form");
  check("(limits (joint (x 0 1)))", 1, 9, "expected (joint NAME");
  CHECK_THROWS_AS(read_joint_limits("(limits (joint A (x 0 1)"), evo::ParseError);  // unbalanced: read_data's error
}

TEST_CASE("limits naming unknown joints, the root or missing axes are errors at their line", "[sim][bvh]") {
  evo::ParseError e = build_error("(limits\n (joint LeftKnee (x 0 90))\n (joint LeftToe (x 0 1)))");
  CHECK(e.line() == 3);
  CHECK(e.message().find("no joint 'LeftToe'") != std::string::npos);
  e = build_error("(limits (joint Hips (x 0 1)))");
  CHECK(e.message().find("is the ROOT") != std::string::npos);
  // thesis-sims's elbows have rotation channels for all axes; the mocap's have no position ones to limit.
  e = build_error("(limits\n\n (joint LeftKnee (x 0 0.1)))");
  CHECK(e.line() == 3);
  CHECK(e.message().find("narrower than twice the stop margin") != std::string::npos);
  const BvhSkeleton one = read_bvh(
      "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 0\nJOINT a\n{\nOFFSET 0 1 0\nCHANNELS 1 Zrotation\n}\n}\nMOTION\nFrames: 0\nFrame Time: 1\n");
  try {
    bvh_to_creature(one, read_joint_limits("(limits\n (joint a (z 0 10)\n  (x 0 10)))", "y.limits"));
    FAIL("no error");
  } catch (const evo::ParseError& err) {
    CHECK(err.file() == "y.limits");
    CHECK(err.line() == 3);
    CHECK(err.message().find("no Xrotation channel") != std::string::npos);
  }
}

TEST_CASE("the mocap walk becomes a 19-box creature with the sidecar's joints", "[sim][bvh]") {
  const CreatureDef c = bvh_to_creature_file(kMocap, kMocapLimits);
  REQUIRE_NOTHROW(validate(c));
  CHECK(c.name == "mocapbank-walk");
  REQUIRE(c.bodies.size() == 19);
  CHECK(c.joints.size() == 18);
  CHECK(c.bodies[0].name == "hips");
  CHECK(c.bodies[0].parent == -1);
  CHECK(c.root == 0);
  CHECK(c.body_index("leftknee") == 14);
  CHECK(c.bodies[14].parent == c.body_index("lefthip"));
  // DOFs: 2 per universal, 1 per hinge, none for the locked collars.
  const std::vector<std::string> dofs = {
      "chest-z",      "chest-x",      "chest2-z",      "chest2-x",      "leftshoulder-z", "leftshoulder-x",
      "leftelbow-x",  "leftwrist-x",  "rightshoulder-z", "rightshoulder-x", "rightelbow-x", "rightwrist-x",
      "neck-x",       "head-z",       "head-x",        "lefthip-z",     "lefthip-x",      "leftknee-x",
      "leftankle-x",  "righthip-z",   "righthip-x",    "rightknee-x",   "rightankle-x"};
  CHECK(c.dof_names() == dofs);
  const JointDef& knee = c.joints[static_cast<size_t>(c.joint_index("leftknee"))];
  CHECK(knee.type == JointType::Hinge);
  CHECK(knee.body1 == c.body_index("lefthip"));
  CHECK(knee.body2 == c.body_index("leftknee"));
  CHECK(knee.axis[0] == Vec3{-1, 0, 0});  // against the channel axis: ODE's angle is the BVH angle
  CHECK(knee.axis_label[0] == "x");
  CHECK(knee.lo[0] == Approx(0.0).margin(1e-15));
  CHECK(knee.hi[0] == Approx(120 * kRad));
  const JointDef& hip = c.joints[static_cast<size_t>(c.joint_index("righthip"))];
  CHECK(hip.type == JointType::Universal);
  CHECK(hip.axis_label[0] == "z");  // channel order Zrotation Xrotation Yrotation
  CHECK(hip.axis_label[1] == "x");
  CHECK(hip.lo[0] == Approx(-30 * kRad));
  CHECK(hip.hi[0] == Approx(10 * kRad));
  CHECK(hip.lo[1] == Approx(-90 * kRad));
  CHECK(hip.hi[1] == Approx(30 * kRad));
  const JointDef& collar = c.joints[static_cast<size_t>(c.joint_index("leftcollar"))];
  CHECK(collar.type == JointType::Hinge);  // locked: a near-rigid hinge with no DOF
  CHECK(collar.hi[0] - collar.lo[0] == Approx(2 * c.stop_margin));
  for (const DofDef& d : c.dofs) CHECK(d.joint != c.joint_index("leftcollar"));
  // Anchors: the knee sits at hip + LeftKnee's OFFSET, in metres (auto scale: centimetres).
  const JointDef& lhip = c.joints[static_cast<size_t>(c.joint_index("lefthip"))];
  CHECK(knee.anchor.x - lhip.anchor.x == Approx(-0.005435).margin(1e-12));
  CHECK(knee.anchor.y - lhip.anchor.y == Approx(-0.488357).margin(1e-12));
  CHECK(knee.anchor.z - lhip.anchor.z == Approx(0.003144).margin(1e-12));
  // Boxes: the shin runs from the knee to the ankle, 0.25 of its length thick.
  const BodyDef& shin = c.bodies[14];
  const double len = std::sqrt(0.002027 * 0.002027 + 0.384920 * 0.384920 + 0.042946 * 0.042946);
  CHECK(shin.size.y == Approx(len).epsilon(1e-12));
  CHECK(shin.size.x == Approx(0.25 * len).epsilon(1e-12));
  CHECK(shin.position.y == Approx(knee.anchor.y - 0.384920 / 2).epsilon(1e-12));
  // Masses positive and as ODE builds them; the figure stands on y = 0 and is about 1.7 m tall.
  const BuildReport r = inspect_build(WorldDef{}, c, ground_scene());
  REQUIRE(r.bodies.size() == 19);
  for (size_t i = 0; i < 19; ++i) {
    const BodyDef& b = c.bodies[i];
    CHECK(r.bodies[i].mass > 0);
    CHECK(r.bodies[i].mass == Approx(b.density * b.size.x * b.size.y * b.size.z));
  }
  CHECK(c.total_mass() > 10.0);
  double top = -1e9, bottom = 1e9;
  for (const BodyDef& b : c.bodies) {
    top = std::max(top, b.position.y + b.size.y / 2);
    bottom = std::min(bottom, b.position.y - b.size.y / 2);
  }
  CHECK(top > 1.5);
  CHECK(top < 2.0);
  CHECK(bottom > -0.05);  // the lowest box corner is exactly at 0 (feet are tilted boxes)
}

TEST_CASE("three channels keep the two widest ranges and no sidecar means the default everywhere", "[sim][bvh]") {
  const BvhSkeleton s = read_bvh_file(kMocap);
  const CreatureDef all = bvh_to_creature(s, JointLimits{});
  CHECK(all.dofs.size() == 36);  // 18 joints x 2 (ties go to the first two channels: z, x)
  CHECK(all.dofs[0].name == "chest-z");
  CHECK(all.dofs[1].name == "chest-x");
  const CreatureDef w = bvh_to_creature(s, read_joint_limits("(limits (joint LeftHip (z -10 10) (x -90 30) (y -45 45)))"));
  const JointDef& hip = w.joints[static_cast<size_t>(w.joint_index("lefthip"))];
  CHECK(hip.type == JointType::Universal);
  CHECK(hip.axis_label[0] == "x");
  CHECK(hip.axis_label[1] == "y");
  CHECK(w.dof_index("lefthip-x") >= 0);
  CHECK(w.dof_index("lefthip-y") >= 0);
  CHECK(w.dof_index("lefthip-z") < 0);
  CHECK(w.dofs.size() == 36);
  // (0 0) locks an axis: the hip becomes a hinge.
  const CreatureDef h = bvh_to_creature(s, read_joint_limits("(limits (joint LeftHip (z 0 0) (x -90 30)))"));
  CHECK(h.joints[static_cast<size_t>(h.joint_index("lefthip"))].type == JointType::Hinge);
  CHECK(h.dofs.size() == 35);
  // Explicit scale: metres as written gives a 100 times taller figure.
  BvhCreatureOptions o;
  o.scale = 1.0;
  const CreatureDef big = bvh_to_creature(s, JointLimits{}, o);
  CHECK(big.bodies[14].size.y == Approx(100 * all.bodies[14].size.y));
}

TEST_CASE("the thesis's appendix C skeleton becomes the five-box creature", "[sim][bvh]") {
  const CreatureDef c = bvh_to_creature_file(kThesis, kThesisLimits);
  CHECK(c.name == "thesis-sims");
  REQUIRE(c.bodies.size() == 5);
  CHECK(c.joints.size() == 4);
  CHECK(c.dof_names() == std::vector<std::string>{"leftshoulder-y", "leftshoulder-z", "leftelbow-y", "rightshoulder-y",
                                                  "rightshoulder-z", "rightelbow-y"});
  const JointDef& elbow = c.joints[1];
  CHECK(elbow.type == JointType::Hinge);
  CHECK(elbow.hi[0] == Approx(45 * kRad));
  // Auto scale keeps metres (the figure is 3.2 units tall); segments are 1 long.
  CHECK(c.bodies[1].size.y == Approx(1.0));
  CHECK(c.bodies[0].size.y == Approx(1.2));  // the root spans its children's spread
}

TEST_CASE("a BVH creature runs an episode with a constant controller", "[sim][bvh]") {
  TaskDef t = walk_task();
  t.creature = bvh_to_creature_file(kMocap, kMocapLimits);
  t.episode.max_steps = 200;
  // The root is the hips, far above twice its own box height: the max-height
  // constraint (meant for the Sims creature) would end the run at step 1.
  t.episode.max_height_on = false;
  t.episode.inactivity_on = false;
  const RunRecord r = run_episode(t, constant_controller(t.creature, "0.1"));
  CHECK_FALSE(r.failed);
  CHECK(r.steps > 10);
  CHECK(r.ground_contacts.size() == 19);
  CHECK(std::isfinite(r.final_pos.y));
  CHECK(r.final_pos.y < r.start_pos.y + 0.05);  // it falls or stands, never flies
}
