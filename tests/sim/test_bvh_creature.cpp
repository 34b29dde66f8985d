// Creatures from BVH: the limits sidecar, boxes, joints and DOFs, and a short run.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <string>

#include "sim/binding.hpp"
#include "sim/sim.hpp"
#include "sim_test_support.hpp"

using namespace evo::sim;
using Catch::Matchers::Contains;

namespace {

const std::string kMocap = std::string(EVO_MOCAP_DATA) + "/mocapbank-walk.bvh";
const std::string kMocapLimits = std::string(EVO_MOCAP_DATA) + "/mocapbank-walk.limits";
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

// ---------------------------------------------------------------------------
// Scales, feet and motor strength of a BVH figure
// ---------------------------------------------------------------------------

TEST_CASE("a BVH figure's scales come from its whole rest pose, not the root box", "[sim][bvh][humanoid]") {
  const CreatureDef c = bvh_to_creature_file(kMocap, kMocapLimits);
  // The hips box is about 0.1 m tall; the figure about 1.7 m (head End Site to the soles).
  CHECK(c.body_height() < 0.25);
  CHECK(c.standing_height() > 1.6);
  CHECK(c.standing_height() < 1.8);
  CHECK(c.body_length() == Approx(c.standing_height()));  // arms down: the height is the longest extent
  // The Sims creature keeps its root box's height (appendix A's characterHeight).
  const CreatureDef sims = sims_creature();
  CHECK(sims.standing_height() == 2.0);
  CHECK(sims.standing_height() == sims.body_height());
  CHECK(sims.body_length() == Approx(5.2));  // arm span
  CHECK(sims.feet.empty());
}

TEST_CASE("the feet are found and stand flat on the ground", "[sim][bvh][humanoid]") {
  const CreatureDef c = bvh_to_creature_file(kMocap, kMocapLimits);
  REQUIRE(c.feet == std::vector<int>{c.body_index("leftankle"), c.body_index("rightankle")});
  for (int f : c.feet) {
    const BodyDef& b = c.bodies[static_cast<size_t>(f)];
    INFO(b.name);
    // Only a yaw: the box's Y axis is world Y, so its bottom face is horizontal, at y = 0.
    CHECK(b.orientation.x == Approx(0.0).margin(1e-12));
    CHECK(b.orientation.z == Approx(0.0).margin(1e-12));
    CHECK(b.position.y - b.size.y / 2 == Approx(0.0).margin(1e-12));
    // Top at the ankle joint, long (toe to heel) and wide enough to stand on.
    const JointDef& ankle = c.joints[static_cast<size_t>(f - 1)];
    REQUIRE(ankle.body2 == f);
    CHECK(b.position.y + b.size.y / 2 == Approx(ankle.anchor.y).epsilon(1e-12));
    CHECK(b.size.z > 0.2);
    CHECK(b.size.x == Approx(0.4 * b.size.z));
    // The heel reaches behind the ankle: the box's rear end is behind the joint in Z.
    CHECK(b.position.z - b.size.z / 2 < ankle.anchor.z - 0.03);
  }
  // The sidecar can name the feet itself, and (feet) with no joint means none.
  const BvhSkeleton s = read_bvh_file(kMocap);
  CHECK(bvh_to_creature(s, read_joint_limits("(limits (feet LeftAnkle))")).feet ==
        std::vector<int>{c.body_index("leftankle")});
  CHECK(bvh_to_creature(s, read_joint_limits("(limits (feet))")).feet.empty());
}

TEST_CASE("motor strength follows the load a joint carries, with sidecar overrides", "[sim][bvh][humanoid]") {
  const CreatureDef c = bvh_to_creature_file(kMocap, kMocapLimits);
  auto fmax = [&](const char* j) { return c.joints[static_cast<size_t>(c.joint_index(j))].fmax[0]; };
  // The ankle holds the whole figure balanced on its foot; the hip a leg or the upper body;
  // the wrist only a hand.
  const double g = 9.81, m = c.total_mass();
  CHECK(fmax("leftankle") > fmax("leftknee"));
  CHECK(fmax("leftknee") > fmax("leftelbow"));
  CHECK(fmax("lefthip") > fmax("leftshoulder"));
  CHECK(fmax("leftshoulder") > fmax("leftwrist"));
  CHECK(fmax("leftwrist") > 0);
  // Bounded by the whole weight at the figure's height.
  for (const JointDef& j : c.joints) CHECK(j.fmax[0] <= m * g * c.standing_height());
  // The same on both sides (the rig is nearly symmetric).
  CHECK(fmax("leftankle") == Approx(fmax("rightankle")).epsilon(0.05));
  // Built as given: ODE's dParamFMax.
  const BuildReport r = inspect_build(WorldDef{}, c, ground_scene());
  for (size_t i = 0; i < c.joints.size(); ++i) CHECK(r.joints[i].fmax[0] == c.joints[i].fmax[0]);
  // Sidecar override and the strength option.
  const BvhSkeleton s = read_bvh_file(kMocap);
  const CreatureDef o = bvh_to_creature(s, read_joint_limits("(limits (strength LeftKnee 123.5))"));
  CHECK(o.joints[static_cast<size_t>(o.joint_index("leftknee"))].fmax[0] == 123.5);
  BvhCreatureOptions twice;
  twice.strength = 2.0;
  const CreatureDef t = bvh_to_creature(s, read_joint_limits("(limits)"), twice);
  const CreatureDef one = bvh_to_creature(s, read_joint_limits("(limits)"));
  CHECK(t.joints[3].fmax[0] == Approx(2 * one.joints[3].fmax[0]));
}

TEST_CASE("strength and feet sidecar errors carry their positions", "[sim][bvh][humanoid]") {
  auto check = [](const std::string& text, int line, int column, const std::string& what) {
    const evo::ParseError e = limits_error(text);
    CHECK(e.line() == line);
    CHECK(e.column() == column);
    CHECK_THAT(std::string(e.what()), Catch::Contains(what));
  };
  check("(limits (strength LeftKnee))", 1, 9, "(strength NAME NEWTON-METRES)");
  check("(limits (strength LeftKnee -3))", 1, 28, "within [0, 1e6]");
  check("(limits (strength A 1)\n (strength A 2))", 2, 12, "given twice");
  check("(limits (feet A (B)))", 1, 17, "joint name");
  check("(limits (feet A A))", 1, 17, "listed twice");
  check("(limits (feet) (feet))", 1, 16, "second (feet");
  const evo::ParseError unknown = build_error("(limits (strength Tail 3))");
  CHECK(unknown.line() == 1);
  CHECK_THAT(std::string(unknown.what()), Catch::Contains("no joint 'Tail'"));
  const evo::ParseError root = build_error("(limits (feet Hips))");
  CHECK_THAT(std::string(root.what()), Catch::Contains("ROOT"));
}

// ---------------------------------------------------------------------------
// Other rigs
// ---------------------------------------------------------------------------

TEST_CASE("a rig in metres with XYZ channels, a chest root and toes stands on four foot boxes", "[sim][bvh][humanoid]") {
  // tests/data/toe-rig.bvh, made by hand: metres, Xrotation Yrotation Zrotation, ROOT Torso
  // at the chest, L_Foot and L_Toe (and the right side) below the shins.
  const CreatureDef c = bvh_to_creature_file(std::string(EVO_TEST_DATA) + "/toe-rig.bvh",
                                             std::string(EVO_TEST_DATA) + "/toe-rig.limits");
  CHECK(c.bodies[0].name == "torso");
  CHECK(c.standing_height() == Approx(1.76));  // metres kept: auto scale sees 1.76 units
  REQUIRE(c.feet == std::vector<int>{c.body_index("l_foot"), c.body_index("l_toe"), c.body_index("r_foot"),
                                     c.body_index("r_toe")});
  for (int f : c.feet) CHECK(c.bodies[static_cast<size_t>(f)].position.y - c.bodies[static_cast<size_t>(f)].size.y / 2 ==
                             Approx(0.0).margin(1e-12));
  // The foot's box has a heel, the toe's does not (its parent is a foot).
  const BodyDef& foot = c.bodies[static_cast<size_t>(c.body_index("l_foot"))];
  const BodyDef& toe = c.bodies[static_cast<size_t>(c.body_index("l_toe"))];
  CHECK(foot.size.z == Approx(1.25 * 0.13));
  CHECK(toe.size.z == Approx(0.06));
  CHECK(stance_problem(c).empty());
  // The X channel is the knee's hinge in this channel order too.
  const JointDef& knee = c.joints[static_cast<size_t>(c.joint_index("l_shin"))];
  CHECK(knee.type == JointType::Hinge);
  CHECK(knee.axis_label[0] == "x");
  // It stands with the all-zero controller (Auto: QuickStep with 60 iterations; friction 1).
  TaskDef t = walk_task();
  t.creature = c;
  t.world.solver = WorldDef::Solver::Auto;
  t.world.mu = 1.0;
  t.episode.max_steps = 1000;
  t.episode.inactivity_on = false;
  t.episode.fallen_on = t.episode.fallen_contact_on = true;
  const RunRecord r = run_episode(t, constant_controller(c, "0"));
  CHECK(r.exit == ExitReason::Completed);
  CHECK(std::fabs(r.final_pos.y - r.start_pos.y) < 0.02);
}

TEST_CASE("a rig that cannot stand is flagged, and runs without a crash", "[sim][bvh][humanoid]") {
  // tests/data/no-feet.bvh: a hanging arm whose wrist and stub are zero-length segments.
  const CreatureDef c = bvh_to_creature_file(std::string(EVO_TEST_DATA) + "/no-feet.bvh", "");
  CHECK(c.feet.empty());  // a zero-length segment is never a foot
  CHECK(stance_problem(c) == "no feet");
  CHECK(c.bodies[static_cast<size_t>(c.body_index("stub"))].size.x == Approx(0.02));
  TaskDef t = walk_task();
  t.creature = c;
  t.episode.max_steps = 300;
  t.episode.max_height_on = t.episode.inactivity_on = false;
  const RunRecord r = run_episode(t, constant_controller(c, "0.3"));
  CHECK(r.steps > 0);
  CHECK(std::isfinite(r.final_pos.y));
  t.episode.fallen_on = t.episode.fallen_contact_on = true;
  CHECK_THROWS_WITH(run_episode(t, constant_controller(c, "0")), Catch::Contains("needs a creature with feet"));
  // The mocap humanoid's centre of mass is over its feet; without its left foot it is not.
  const CreatureDef m = bvh_to_creature_file(kMocap, kMocapLimits);
  CHECK(stance_problem(m).empty());
  const CreatureDef one = bvh_to_creature(read_bvh_file(kMocap), read_joint_limits("(limits (feet LeftAnkle))"));
  CHECK_THAT(stance_problem(one), Catch::Contains("outside the support area"));
}

namespace {

Quat qmul(const Quat& a, const Quat& b) {
  return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
          a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}

// The mass of the bodies whose segment class is `k`, and the figure's.
double class_mass(const CreatureDef& c, const BvhSkeleton& s, SegmentClass k) {
  const std::vector<SegmentClass> cls = bvh_segment_classes(s);
  double m = 0;
  for (size_t b = 0; b < c.bodies.size(); ++b) m += cls[b] == k ? c.bodies[b].body_mass() : 0.0;
  return m;
}

// A Mixamo-style hierarchy (Spine chain, LeftShoulder as the clavicle above LeftArm, a finger,
// a toe, and a prop with a name no rule matches under the hand).
const char* kMixamoLike = R"(HIERARCHY
ROOT Hips
{
 OFFSET 0 100 0
 CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
 JOINT Spine
 {
  OFFSET 0 10 0
  CHANNELS 3 Zrotation Xrotation Yrotation
  JOINT Spine1
  {
   OFFSET 0 15 0
   CHANNELS 3 Zrotation Xrotation Yrotation
   JOINT Neck
   {
    OFFSET 0 25 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    JOINT Head
    {
     OFFSET 0 10 0
     CHANNELS 3 Zrotation Xrotation Yrotation
     End Site
     {
      OFFSET 0 20 0
     }
    }
   }
   JOINT LeftShoulder
   {
    OFFSET 5 22 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    JOINT LeftArm
    {
     OFFSET 12 0 0
     CHANNELS 3 Zrotation Xrotation Yrotation
     JOINT LeftForeArm
     {
      OFFSET 28 0 0
      CHANNELS 3 Zrotation Xrotation Yrotation
      JOINT LeftHand
      {
       OFFSET 25 0 0
       CHANNELS 3 Zrotation Xrotation Yrotation
       JOINT LeftHandIndex1
       {
        OFFSET 8 0 0
        CHANNELS 3 Zrotation Xrotation Yrotation
        End Site
        {
         OFFSET 4 0 0
        }
       }
       JOINT Prop
       {
        OFFSET 4 -3 0
        CHANNELS 3 Zrotation Xrotation Yrotation
        End Site
        {
         OFFSET 0 -5 0
        }
       }
      }
     }
    }
   }
  }
 }
 JOINT LeftUpLeg
 {
  OFFSET 9 -5 0
  CHANNELS 3 Zrotation Xrotation Yrotation
  JOINT LeftLeg
  {
   OFFSET 0 -45 0
   CHANNELS 3 Zrotation Xrotation Yrotation
   JOINT LeftFoot
   {
    OFFSET 0 -42 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    JOINT LeftToeBase
    {
     OFFSET 0 -6 12
     CHANNELS 3 Zrotation Xrotation Yrotation
     End Site
     {
      OFFSET 0 0 6
     }
    }
   }
  }
 }
}
MOTION
Frames: 1
Frame Time: 0.0333333
0 100 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0
)";

}  // namespace

TEST_CASE("segment classes: the mocap walk's and a Mixamo-style rig's segments by name and place", "[sim][bvh][humanoid]") {
  const BvhSkeleton s = read_bvh_file(kMocap);
  const std::vector<SegmentClass> cls = bvh_segment_classes(s);
  REQUIRE(cls.size() == 19);
  const std::map<std::string, std::string> want = {
      {"Hips", "trunk"},          {"Chest", "trunk"},           {"Chest2", "trunk"},       {"LeftCollar", "clavicle"},
      {"LeftShoulder", "upper-arm"}, {"LeftElbow", "forearm"},  {"LeftWrist", "hand"},     {"RightCollar", "clavicle"},
      {"RightShoulder", "upper-arm"}, {"RightElbow", "forearm"}, {"RightWrist", "hand"},   {"Neck", "head"},
      {"Head", "head"},           {"LeftHip", "thigh"},         {"LeftKnee", "shank"},     {"LeftAnkle", "foot"},
      {"RightHip", "thigh"},      {"RightKnee", "shank"},       {"RightAnkle", "foot"}};
  for (size_t i = 0; i < s.joints.size(); ++i) {
    INFO(s.joints[i].name);
    CHECK(std::string(segment_class_name(cls[i])) == want.at(s.joints[i].name));
  }
  const BvhSkeleton m = read_bvh(kMixamoLike, "mixamo-like.bvh");
  const std::vector<SegmentClass> mc = bvh_segment_classes(m);
  const std::map<std::string, std::string> mwant = {
      {"Hips", "trunk"},      {"Spine", "trunk"},          {"Spine1", "trunk"},    {"Neck", "head"},
      {"Head", "head"},       {"LeftShoulder", "clavicle"}, {"LeftArm", "upper-arm"}, {"LeftForeArm", "forearm"},
      {"LeftHand", "hand"},   {"LeftHandIndex1", "hand"},  {"Prop", "hand"},       {"LeftUpLeg", "thigh"},
      {"LeftLeg", "shank"},   {"LeftFoot", "foot"},        {"LeftToeBase", "foot"}};
  REQUIRE(mc.size() == mwant.size());
  for (size_t i = 0; i < m.joints.size(); ++i) {
    INFO(m.joints[i].name);
    CHECK(std::string(segment_class_name(mc[i])) == mwant.at(m.joints[i].name));
  }
  // The table: de Leva's percentages add up to 100 over a figure with two of each limb part.
  double sum = 0;
  for (const SegmentClassRow& r : kSegmentClassTable) {
    const bool paired = r.cls != SegmentClass::Trunk && r.cls != SegmentClass::Head;
    sum += (paired ? 2 : 1) * r.mass_percent;
  }
  CHECK(sum == Approx(100.0).epsilon(1e-12));
  for (int k = 0; k < kSegmentClasses; ++k) CHECK(static_cast<int>(kSegmentClassTable[k].cls) == k);
}

TEST_CASE("de Leva's masses: the mocap walk's segments by their fractions, the volume rule untouched", "[sim][bvh][humanoid]") {
  const BvhSkeleton s = read_bvh_file(kMocap);
  const JointLimits limits = read_joint_limits_file(kMocapLimits);
  const CreatureDef vol = bvh_to_creature(s, limits);
  for (const BodyDef& b : vol.bodies) CHECK(b.mass == 0.0);  // the volume rule, as before the option
  const double legs_vol = class_mass(vol, s, SegmentClass::Thigh) + class_mass(vol, s, SegmentClass::Shank) +
                          class_mass(vol, s, SegmentClass::Foot);
  INFO("volume rule: " << vol.total_mass() << " kg, legs " << legs_vol << " kg");
  CHECK(legs_vol / vol.total_mass() > 0.7);  // the box rule's leg-heavy figure (docs/bvh.md)
  BvhCreatureOptions o;
  o.mass_rule = BvhMassRule::DeLeva;
  const CreatureDef dl = bvh_to_creature(s, limits, o);
  CHECK(dl.total_mass() == Approx(vol.total_mass()).epsilon(1e-12));  // body_mass 0: the same total
  o.body_mass = 70.0;
  const CreatureDef c = bvh_to_creature(s, limits, o);
  CHECK(c.total_mass() == Approx(70.0).epsilon(1e-12));
  const double M = 70.0;
  CHECK(class_mass(c, s, SegmentClass::Trunk) + class_mass(c, s, SegmentClass::Clavicle) == Approx(0.4346 * M));
  CHECK(class_mass(c, s, SegmentClass::Head) == Approx(0.0694 * M));
  CHECK(class_mass(c, s, SegmentClass::Thigh) == Approx(2 * 0.1416 * M));
  CHECK(class_mass(c, s, SegmentClass::Shank) == Approx(2 * 0.0433 * M));
  CHECK(class_mass(c, s, SegmentClass::Foot) == Approx(2 * 0.0137 * M));
  CHECK(class_mass(c, s, SegmentClass::UpperArm) == Approx(2 * 0.0271 * M));
  CHECK(class_mass(c, s, SegmentClass::Forearm) == Approx(2 * 0.0162 * M));
  CHECK(class_mass(c, s, SegmentClass::Hand) == Approx(2 * 0.0061 * M));
  CHECK(c.bodies[static_cast<size_t>(c.body_index("lefthip"))].mass == Approx(0.1416 * M));
  // The trunk's share goes by box volume among hips, chest, chest2 and the collars.
  const BodyDef& chest = c.bodies[static_cast<size_t>(c.body_index("chest"))];
  const BodyDef& hips = c.bodies[0];
  CHECK(chest.mass / hips.mass == Approx(chest.volume() / hips.volume()).epsilon(1e-12));
  // ODE builds them as given; the boxes, joints and DOFs are the volume rule's.
  const BuildReport r = inspect_build(WorldDef{}, c, ground_scene());
  for (size_t i = 0; i < c.bodies.size(); ++i) CHECK(r.bodies[i].mass == Approx(c.bodies[i].mass).epsilon(1e-12));
  CHECK(c.dof_names() == vol.dof_names());
  for (size_t i = 0; i < c.bodies.size(); ++i) CHECK(c.bodies[i].size == vol.bodies[i].size);
  // A one-sided rig (one arm, one leg): its runs' percentages are scaled up to fill 100.
  const CreatureDef m = bvh_to_creature(read_bvh(kMixamoLike), JointLimits{}, o);
  CHECK(m.total_mass() == Approx(70.0).epsilon(1e-12));
  // The hand run (LeftHand, its finger and the prop) is one: 0.61 of the scaled percentages.
  const BvhSkeleton ms = read_bvh(kMixamoLike);
  double pct = 43.46 + 6.94 + 2.71 + 1.62 + 0.61 + 14.16 + 4.33 + 1.37;  // one arm, one leg
  CHECK(class_mass(m, ms, SegmentClass::Hand) == Approx(0.61 / pct * 70.0).epsilon(1e-12));
  // Refusals.
  BvhCreatureOptions bad;
  bad.body_mass = 70.0;  // only with the de Leva rule
  CHECK_THROWS_WITH(bvh_to_creature(s, limits, bad), Contains("de Leva"));
  bad.mass_rule = BvhMassRule::DeLeva;
  for (double v : {-1.0, std::numeric_limits<double>::quiet_NaN(), 2e6}) {
    bad.body_mass = v;
    CHECK_THROWS_WITH(bvh_to_creature(s, limits, bad), Contains("body mass"));
  }
}

TEST_CASE("torque per kg: DeepMimic's TorqueLim over its 45 kg, by segment class", "[sim][bvh][humanoid]") {
  // The anchor: the table's torques are DeepMimic's humanoid's TorqueLim, its mass 45 kg.
  const CreatureDef dm = read_deepmimic_character_file(std::string(EVO_DATA) + "/deepmimic/humanoid3d.txt");
  CHECK(dm.total_mass() == Approx(kDeepMimicBodyMass).epsilon(1e-12));
  const std::map<std::string, SegmentClass> dm_class = {
      {"chest", SegmentClass::Trunk},          {"neck", SegmentClass::Head},
      {"right_hip", SegmentClass::Thigh},      {"right_knee", SegmentClass::Shank},
      {"right_ankle", SegmentClass::Foot},     {"right_shoulder", SegmentClass::UpperArm},
      {"right_elbow", SegmentClass::Forearm},  {"left_hip", SegmentClass::Thigh}};
  for (const auto& [name, k] : dm_class) {
    INFO(name);
    CHECK(dm.joints[static_cast<size_t>(dm.joint_index(name))].fmax[0] == kSegmentClassTable[static_cast<size_t>(k)].deepmimic_torque);
  }
  const BvhSkeleton s = read_bvh_file(kMocap);
  const JointLimits limits = read_joint_limits_file(kMocapLimits);
  BvhCreatureOptions o;
  o.torque_rule = BvhTorqueRule::PerKg;
  const CreatureDef c = bvh_to_creature(s, limits, o);
  const double M = c.total_mass();
  auto fmax = [&](const CreatureDef& k, const char* j) { return k.joints[static_cast<size_t>(k.joint_index(j))].fmax[0]; };
  CHECK(fmax(c, "lefthip") == Approx(200.0 / 45 * M));
  CHECK(fmax(c, "leftknee") == Approx(150.0 / 45 * M));
  CHECK(fmax(c, "leftankle") == Approx(90.0 / 45 * M));
  CHECK(fmax(c, "chest") == Approx(200.0 / 45 * M));
  CHECK(fmax(c, "neck") == Approx(50.0 / 45 * M));
  CHECK(fmax(c, "leftshoulder") == Approx(100.0 / 45 * M));
  CHECK(fmax(c, "leftelbow") == Approx(60.0 / 45 * M));
  CHECK(fmax(c, "leftwrist") == Approx(60.0 / 45 * M));
  // With de Leva's masses at 70 kg, twice the strength, and a sidecar override that wins.
  o.mass_rule = BvhMassRule::DeLeva;
  o.body_mass = 70.0;
  o.strength = 2.0;
  const CreatureDef d = bvh_to_creature(s, read_joint_limits("(limits (strength LeftKnee 123.5))"), o);
  CHECK(fmax(d, "lefthip") == Approx(2 * 200.0 / 45 * 70.0));
  CHECK(fmax(d, "leftknee") == 123.5);
  // The default is the load rule, unchanged.
  const CreatureDef load = bvh_to_creature(s, limits);
  CHECK(fmax(load, "lefthip") != Approx(fmax(c, "lefthip")));
}

TEST_CASE("ball joints: three free channels become three DOFs reading the BVH angles", "[sim][bvh][humanoid]") {
  const BvhSkeleton s = read_bvh_file(kMocap);
  const JointLimits limits = read_joint_limits(
      "(limits (joint LeftHip (z -10 30) (x -90 30) (y -45 45)) (joint LeftKnee (x 0 120)) (joint LeftAnkle (x -30 30) (z -20 20)))");
  // Without the option: the two widest, as before.
  const CreatureDef two = bvh_to_creature(s, limits);
  CHECK(two.joints[static_cast<size_t>(two.joint_index("lefthip"))].type == JointType::Universal);
  BvhCreatureOptions o;
  o.ball_joints = true;
  const CreatureDef c = bvh_to_creature(s, limits, o);
  REQUIRE_NOTHROW(validate(c));
  const JointDef& hip = c.joints[static_cast<size_t>(c.joint_index("lefthip"))];
  REQUIRE(hip.type == JointType::Ball);
  CHECK(c.dof_index("lefthip-z") >= 0);
  CHECK(c.dof_index("lefthip-x") >= 0);
  CHECK(c.dof_index("lefthip-y") >= 0);  // hip yaw
  CHECK(hip.axis[0] == Vec3{0, 0, -1});  // against Zrotation
  CHECK(hip.axis[2] == Vec3{0, -1, 0});  // against Yrotation
  CHECK(hip.axis[1] == Vec3{1, 0, 0});   // ODE's axis 2 x axis 0: along Xrotation (ZXY is cyclic)
  // The middle DOF reads minus the BVH angle: its stops are the range negated.
  CHECK(hip.lo[1] == Approx(-30 * kRad));
  CHECK(hip.hi[1] == 1.56);  // 90 degrees, cut to 89.4 inside the Euler angles' domain
  CHECK(hip.lo[2] == Approx(-45 * kRad));
  CHECK(hip.hi[2] == Approx(45 * kRad));
  CHECK(hip.fmax[2] == hip.fmax[0]);
  CHECK(c.joints[static_cast<size_t>(c.joint_index("leftknee"))].type == JointType::Hinge);
  CHECK(c.joints[static_cast<size_t>(c.joint_index("leftankle"))].type == JointType::Universal);
  // Every joint with three free channels (the 15 unlisted ones at the default range, and the
  // left hip) is a ball joint, one DOF more than its universal joint.
  int balls = 0;
  for (const JointDef& j : c.joints) balls += j.type == JointType::Ball;
  CHECK(balls == 16);
  CHECK(c.dofs.size() == two.dofs.size() + 16);
  // Posed: the left leg turned by BVH angles Z 10, X -20, Y 15 (R = Rz Rx Ry) at the hip.
  const Quat R = qmul(qmul(axis_angle({0, 0, 1}, 10 * kRad), axis_angle({1, 0, 0}, -20 * kRad)), axis_angle({0, 1, 0}, 15 * kRad));
  std::vector<Quat> q;
  for (const BodyDef& b : c.bodies) q.push_back(b.orientation);
  for (const char* leg : {"lefthip", "leftknee", "leftankle"}) {
    const size_t b = static_cast<size_t>(c.body_index(leg));
    q[b] = qmul(R, c.bodies[b].orientation);
  }
  const std::vector<double> a = detail::posed_dof_angles(c, q);
  CHECK(a[static_cast<size_t>(c.dof_index("lefthip-z"))] == Approx(10 * kRad).epsilon(1e-9));
  CHECK(a[static_cast<size_t>(c.dof_index("lefthip-x"))] == Approx(20 * kRad).epsilon(1e-9));  // minus -20
  CHECK(a[static_cast<size_t>(c.dof_index("lefthip-y"))] == Approx(15 * kRad).epsilon(1e-9));
  CHECK(a[static_cast<size_t>(c.dof_index("leftknee-x"))] == Approx(0).margin(1e-9));
  // An acyclic order (XZY) keeps the middle angle's sign: the ball joint on a hand-made rig.
  const char* xzy = R"(HIERARCHY
ROOT Hips
{
 OFFSET 0 0 0
 CHANNELS 6 Xposition Yposition Zposition Xrotation Zrotation Yrotation
 JOINT LeftHip
 {
  OFFSET 10 -5 0
  CHANNELS 3 Xrotation Zrotation Yrotation
  End Site
  {
   OFFSET 0 -40 0
  }
 }
}
MOTION
Frames: 1
Frame Time: 0.1
0 0 0 0 0 0 0 0 0
)";
  const CreatureDef x = bvh_to_creature(read_bvh(xzy), read_joint_limits("(limits (default -40 40))"), o);
  const JointDef& xh = x.joints[0];
  REQUIRE(xh.type == JointType::Ball);
  CHECK(xh.axis[1] == Vec3{0, 0, -1});  // against Zrotation
  const Quat Rx = qmul(qmul(axis_angle({1, 0, 0}, 12 * kRad), axis_angle({0, 0, 1}, -25 * kRad)), axis_angle({0, 1, 0}, 30 * kRad));
  const std::vector<double> xa = detail::posed_dof_angles(x, std::vector<Quat>{x.bodies[0].orientation, qmul(Rx, x.bodies[1].orientation)});
  CHECK(xa[0] == Approx(12 * kRad).epsilon(1e-9));
  CHECK(xa[1] == Approx(-25 * kRad).epsilon(1e-9));
  CHECK(xa[2] == Approx(30 * kRad).epsilon(1e-9));
  // A middle range outside the Euler angles' domain is refused; one across it is cut to 89.4.
  CHECK_THROWS_WITH(bvh_to_creature(read_bvh(xzy), read_joint_limits("(limits (joint LeftHip (x -10 10) (z 95 120) (y -5 5)))"), o),
                    Contains("LeftHip") && Contains("middle"));
  const CreatureDef wide = bvh_to_creature(read_bvh(xzy), read_joint_limits("(limits (default -170 170))"), o);
  CHECK(wide.joints[0].hi[1] == 1.56);
  CHECK(wide.joints[0].lo[1] == -1.56);
}

TEST_CASE("ball joints: the mocap figure stands, replays, tracks from its clip's start and exports its yaw", "[sim][bvh][humanoid]") {
  const BvhSkeleton s = read_bvh_file(kMocap);
  BvhCreatureOptions o;
  o.ball_joints = true;
  const CreatureDef c = bvh_to_creature(s, read_joint_limits(
      "(limits (default -30 30) (joint LeftHip (z -10 30) (x -90 30) (y -30 30)) (joint RightHip (z -30 10) (x -90 30) (y -30 30)))"), o);
  CHECK(c.joints[static_cast<size_t>(c.joint_index("righthip"))].type == JointType::Ball);
  // The clip's start pose: every DOF at its clamped first-frame angle, read back the same.
  const ReferenceClip clip = reference_clip(c, s, "walk");
  REQUIRE(clip.start_orientation.size() == c.bodies.size());
  const std::vector<double> back = detail::posed_dof_angles(c, clip.start_orientation);
  for (size_t d = 0; d < c.dofs.size(); ++d) {
    const JointDef& j = c.joints[static_cast<size_t>(c.dofs[d].joint)];
    const int ax = c.dofs[d].axis;
    INFO(c.dofs[d].name);
    CHECK(back[d] == Approx(detail::target_angle(clip.angles[d], j.lo[ax], j.hi[ax], c.stop_margin)).margin(1e-9));
  }
  // A run: a yaw sine on the right hip, exported in the source skeleton: its Yrotation moves
  // (without gravity: a planted foot's friction would hold the leg's yaw).
  TaskDef t = walk_task();
  t.creature = c;
  t.world.gravity = {0, 0, 0};
  t.episode.max_steps = 150;
  t.episode.inactivity_on = false;
  t.episode.forward_on = false;
  t.episode.horizontal_on = false;
  t.episode.max_height_on = false;
  std::vector<std::string> g(c.dofs.size(), "0");
  g[static_cast<size_t>(c.dof_index("righthip-y"))] = "(* 0.4 (sin (* 8 time)))";
  const evo::Controller k = sim_test::controller(c, g);
  const RunRecord r1 = run_episode(t, k);
  CHECK(r1.steps == 150);
  CHECK(run_episode(t, k) == r1);
  BvhWriter w("");
  run_episode(t, k, &w);
  const BvhSkeleton& out = w.skeleton();
  const int rh = out.joint_index("RightHip");
  REQUIRE(rh > 0);
  size_t col = 0;
  for (int j = 0; j < rh; ++j) col += out.joints[static_cast<size_t>(j)].channels.size();
  size_t ych = 0;
  for (size_t k2 = 0; k2 < out.joints[static_cast<size_t>(rh)].channels.size(); ++k2)
    if (out.joints[static_cast<size_t>(rh)].channels[k2] == BvhChannel::Yrotation) ych = k2;
  double lo = 1e9, hi = -1e9;
  const size_t width = static_cast<size_t>(out.channel_count());
  for (int f = 0; f < out.frames; ++f) {
    const double v = out.motion[static_cast<size_t>(f) * width + col + ych];
    lo = std::min(lo, v), hi = std::max(hi, v);
  }
  CHECK(hi - lo > 10.0);  // degrees of hip yaw
}
