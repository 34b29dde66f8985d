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
