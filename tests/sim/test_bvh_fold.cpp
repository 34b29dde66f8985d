// Folding BVH joints into their parents (BvhCreatureOptions::fold, docs/bvh.md "Folding
// joints") on tests/data/mixamo-rig.bvh, a synthetic Mixamo-style rig (65 joints).
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "sim/creature_spec.hpp"
#include "sim/sim.hpp"

using namespace evo::sim;
using Catch::Matchers::Contains;

namespace {

const std::string kRig = std::string(EVO_TEST_DATA) + "/mixamo-rig.bvh";
const std::vector<std::string> kFold = {"*Hand?*", "*_End", "*ToeBase"};

CreatureDef build(const BvhSkeleton& s, std::vector<std::string> fold, BvhCreatureOptions opt = {}) {
  opt.fold = std::move(fold);
  return bvh_to_creature(s, {}, opt);
}

Vec3 qrot(const Quat& q, Vec3 v) {
  const Vec3 u{q.x, q.y, q.z};
  const Vec3 t{2 * (u.y * v.z - u.z * v.y), 2 * (u.z * v.x - u.x * v.z), 2 * (u.x * v.y - u.y * v.x)};
  return {v.x + q.w * t.x + (u.y * t.z - u.z * t.y), v.y + q.w * t.y + (u.z * t.x - u.x * t.z),
          v.z + q.w * t.z + (u.x * t.y - u.y * t.x)};
}

// Whether every corner of body b lies inside box `in` (within 1e-9 m).
bool inside(const BodyDef& b, const BodyDef& in) {
  const Quat inv{in.orientation.w, -in.orientation.x, -in.orientation.y, -in.orientation.z};
  for (int k = 0; k < 8; ++k) {
    const Vec3 c{(k & 1 ? 0.5 : -0.5) * b.size.x, (k & 2 ? 0.5 : -0.5) * b.size.y, (k & 4 ? 0.5 : -0.5) * b.size.z};
    const Vec3 w = qrot(b.orientation, c);
    const Vec3 p = qrot(inv, {b.position.x + w.x - in.position.x, b.position.y + w.y - in.position.y,
                              b.position.z + w.z - in.position.z});
    if (std::fabs(p.x) > in.size.x / 2 + 1e-9 || std::fabs(p.y) > in.size.y / 2 + 1e-9 ||
        std::fabs(p.z) > in.size.z / 2 + 1e-9)
      return false;
  }
  return true;
}

// The clip of `folded` equals the clip of `whole` on every DOF and the root path.
void check_same_clip(const CreatureDef& whole, const CreatureDef& folded, const BvhSkeleton& clip) {
  const ReferenceClip a = reference_clip(whole, clip, "rig");
  const ReferenceClip b = reference_clip(folded, clip, "rig");
  REQUIRE(a.frames == clip.frames);
  REQUIRE(b.frames == a.frames);
  CHECK(b.frame_time == a.frame_time);
  const size_t na = whole.dofs.size(), nb = folded.dofs.size();
  double worst = 0;
  for (size_t d = 0; d < nb; ++d) {
    const int k = whole.dof_index(folded.dofs[d].name);
    REQUIRE(k >= 0);
    for (int f = 0; f < a.frames; ++f)
      worst = std::max(worst, std::fabs(b.angles[static_cast<size_t>(f) * nb + d] -
                                        a.angles[static_cast<size_t>(f) * na + static_cast<size_t>(k)]));
  }
  CHECK(worst < 1e-9);
  for (int f = 0; f < a.frames; ++f) {
    CHECK(b.root[static_cast<size_t>(f)].x == Approx(a.root[static_cast<size_t>(f)].x).margin(1e-9));
    CHECK(b.root[static_cast<size_t>(f)].y == Approx(a.root[static_cast<size_t>(f)].y).margin(1e-9));
    CHECK(b.root[static_cast<size_t>(f)].z == Approx(a.root[static_cast<size_t>(f)].z).margin(1e-9));
  }
}

}  // namespace

TEST_CASE("fold: glob patterns on joint names", "[sim][bvh][fold]") {
  CHECK(bvh_glob_match("*Hand?*", "LeftHandThumb1"));
  CHECK_FALSE(bvh_glob_match("*Hand?*", "LeftHand"));
  CHECK(bvh_glob_match("*_End", "HeadTop_End"));
  CHECK_FALSE(bvh_glob_match("*_End", "HeadTop_End2"));
  CHECK(bvh_glob_match("Left*[0-9]", "LeftHandIndex4"));
  CHECK_FALSE(bvh_glob_match("Left*[0-9]", "RightHandIndex4"));
  CHECK(bvh_glob_match("[!L]*Toe*", "RightToeBase"));
  CHECK_FALSE(bvh_glob_match("[!L]*Toe*", "LeftToeBase"));
  CHECK(bvh_glob_match("a\\*b", "a*b"));
  CHECK_FALSE(bvh_glob_match("a\\*b", "axb"));
  CHECK_FALSE(bvh_glob_match("hips", "Hips"));  // case-sensitive
  CHECK(bvh_glob_match("*", "x"));
  for (const char* bad : {"", "Left[Hand", "[]", "a\\", "[z-a]"})
    CHECK_THROWS_WITH(bvh_glob_match(bad, "x"), Contains("bvh_to_creature: bad joint name pattern"));
}

TEST_CASE("fold: the Mixamo-style rig folds to 20 bodies with the unfolded joints' DOFs and clip", "[sim][bvh][fold]") {
  const BvhSkeleton s = read_bvh_file(kRig);
  REQUIRE(s.joints.size() == 65);
  const CreatureDef whole = bvh_to_creature(s, {});
  CHECK(whole.bodies.size() == 65);
  CHECK(whole.dofs.size() == 128);  // 64 three-channel joints, two DOFs each
  CHECK(whole.feet.size() == 6);    // feet, toe bases and toe ends
  CHECK(whole.folded_joints.empty());

  const CreatureDef c = build(s, kFold);
  std::vector<std::string> names;
  for (const BodyDef& b : c.bodies) names.push_back(b.name);
  CHECK(names == std::vector<std::string>{"hips", "spine", "spine1", "spine2", "neck", "head", "leftshoulder",
                                          "leftarm", "leftforearm", "lefthand", "rightshoulder", "rightarm",
                                          "rightforearm", "righthand", "leftupleg", "leftleg", "leftfoot",
                                          "rightupleg", "rightleg", "rightfoot"});
  CHECK(c.joints.size() == 19);
  CHECK(c.folded_joints.size() == 45);  // 40 finger joints, the head top, two toe bases, two toe ends
  // The DOFs are the unfolded figure's on the joints that stay, in the same order.
  std::vector<std::string> want;
  for (const DofDef& d : whole.dofs) {
    const std::string& src = whole.bodies[static_cast<size_t>(whole.joints[static_cast<size_t>(d.joint)].body2)].source_name;
    bool gone = false;
    for (const std::string& f : c.folded_joints) gone = gone || f == src;
    if (!gone) want.push_back(d.name);
  }
  CHECK(want.size() == 38);
  CHECK(c.dof_names() == want);
  // Each remaining joint keeps its axes and stops; its children hang from the folded body.
  for (const JointDef& j : c.joints) {
    const JointDef& w = whole.joints[static_cast<size_t>(whole.joint_index(j.name))];
    CHECK(j.type == w.type);
    CHECK(j.lo[0] == w.lo[0]);
    CHECK(j.hi[1] == w.hi[1]);
    CHECK(c.bodies[static_cast<size_t>(j.body1)].name ==
          whole.bodies[static_cast<size_t>(w.body1)].name);
  }
  // The geometry and mass are kept: the hand's box holds every finger's box, the foot's the
  // toes', and the total mass is the unfolded figure's.
  CHECK(c.total_mass() == Approx(whole.total_mass()).epsilon(1e-12));
  const BodyDef& hand = c.bodies[static_cast<size_t>(c.body_index("lefthand"))];
  const BodyDef& foot = c.bodies[static_cast<size_t>(c.body_index("leftfoot"))];
  double fingers = 0;
  for (const BodyDef& b : whole.bodies)
    if (b.name.rfind("lefthand", 0) == 0) {
      CHECK(inside(b, hand));
      fingers += b.body_mass();
    }
  CHECK(hand.body_mass() == Approx(fingers).epsilon(1e-12));  // the hand and its 20 finger joints
  for (const char* part : {"leftfoot", "lefttoebase", "lefttoe_end"})
    CHECK(inside(whole.bodies[static_cast<size_t>(whole.body_index(part))], foot));
  CHECK(inside(whole.bodies[static_cast<size_t>(whole.body_index("headtop_end"))],
               c.bodies[static_cast<size_t>(c.body_index("head"))]));
  // The root and the bodies that took nothing are as they were.
  for (const char* same : {"hips", "spine", "leftarm", "leftleg"}) {
    const BodyDef& a = whole.bodies[static_cast<size_t>(whole.body_index(same))];
    const BodyDef& b = c.bodies[static_cast<size_t>(c.body_index(same))];
    CHECK(a.position == b.position);
    CHECK(a.size == b.size);
  }
  // Two feet, flat on the ground: the gait sensors' figure.
  CHECK(c.feet == std::vector<int>{c.body_index("leftfoot"), c.body_index("rightfoot")});
  CHECK(stance_problem(c).empty());
  CreatureDef g = c;
  g.gait_sensors = true;
  CHECK_NOTHROW(validate(g));

  check_same_clip(whole, c, s);
  // A twist-bone fold in the middle of a chain: the hand hangs from the upper arm.
  const CreatureDef t = build(s, {"LeftForeArm"});
  CHECK(t.bodies.size() == 64);
  const JointDef& wrist = t.joints[static_cast<size_t>(t.joint_index("lefthand"))];
  CHECK(t.bodies[static_cast<size_t>(wrist.body1)].name == "leftarm");
  CHECK(wrist.anchor.x == Approx(whole.joints[static_cast<size_t>(whole.joint_index("lefthand"))].anchor.x));
  CHECK(t.dof_index("leftforearm-z") < 0);
  check_same_clip(whole, t, s);
}

TEST_CASE("fold: the folded skeleton, its export and its creature file", "[sim][bvh][fold]") {
  const BvhSkeleton s = read_bvh_file(kRig);
  const CreatureDef c = build(s, kFold);
  const BvhSkeleton& h = c.source_skeleton;
  REQUIRE(h.joints.size() == 20);
  const BvhJoint& head = h.joints[static_cast<size_t>(h.joint_index("Head"))];
  // Head's one child (HeadTop_End) was folded: its End Site is there.
  CHECK(head.has_end_site);
  CHECK(head.end_site == s.joints[static_cast<size_t>(s.joint_index("HeadTop_End"))].offset);
  // The written hierarchy reads back the same.
  BvhSkeleton written = h;
  written.frame_time = 1.0 / 30;
  const BvhSkeleton back = read_bvh(write_bvh(written), "folded.bvh");
  REQUIRE(back.joints.size() == 20);
  for (size_t i = 0; i < 20; ++i) CHECK(back.joints[i].name == c.bodies[i].source_name);
  // The clip without the folded joints: the remaining joints' channels, frame by frame.
  const BvhSkeleton clip = fold_bvh_skeleton(s, c.folded_joints);
  CHECK(clip.frames == s.frames);
  CHECK(clip.channel_count() == 6 + 19 * 3);
  const int spine = s.joint_index("Spine2"), row = s.channel_count();
  int at = 0;
  for (int i = 0; i < spine; ++i) at += static_cast<int>(s.joints[static_cast<size_t>(i)].channels.size());
  CHECK(clip.motion[static_cast<size_t>(clip.channel_count()) * 5 + 6 + 2 * 3 + 1] ==
        s.motion[static_cast<size_t>(row) * 5 + static_cast<size_t>(at) + 1]);
  // The creature file carries the folded joints, and its clip is the same.
  const CreatureDef r = read_creature(creature_text(c));
  CHECK(r.folded_joints == c.folded_joints);
  const ReferenceClip a = reference_clip(c, s, "rig"), b = reference_clip(r, s, "rig");
  CHECK(a.angles == b.angles);
  // A clip already folded gives the same clip.
  CHECK(reference_clip(c, clip, "rig").angles == a.angles);
  // An episode runs: the folded figure stands 300 steps (Coulomb friction, the all-zero controller).
  TaskDef task = walk_task();
  task.creature = c;
  task.world.friction = WorldDef::Friction::Coulomb;
  task.world.mu = 1.0;
  task.episode.max_steps = 300;
  task.episode.max_height_on = task.episode.inactivity_on = false;
  task.episode.fallen_on = task.episode.fallen_contact_on = true;
  evo::Controller zero;
  zero.dofs = c.dof_names();
  const evo::OperatorSet ops = evo::thesis_operators(c.inputs());
  for (size_t i = 0; i < zero.dofs.size(); ++i) zero.genomes.push_back(evo::read_genome("0", ops));
  const RunRecord rec = run_episode(task, zero);
  CHECK(rec.steps == 300);
  CHECK(rec.exit == ExitReason::Completed);
  CHECK(std::fabs(rec.final_pos.y - rec.start_pos.y) < 0.02);
}

TEST_CASE("fold: bad folds are errors naming bvh_to_creature", "[sim][bvh][fold]") {
  const BvhSkeleton s = read_bvh_file(kRig);
  CHECK_THROWS_WITH(build(s, {"Hips"}), Contains("bvh_to_creature: fold pattern \"Hips\" matches the ROOT 'Hips'"));
  CHECK_THROWS_WITH(build(s, {"H*"}), Contains("matches the ROOT"));
  CHECK_THROWS_WITH(build(s, {"*Hand?*", "LeftToe"}),
                    Contains("bvh_to_creature: fold pattern \"LeftToe\" matches no joint of the BVH (65 joints"));
  CHECK_THROWS_WITH(build(s, {"*Hand[*"}), Contains("bvh_to_creature: bad joint name pattern \"*Hand[*\""));
  CHECK_THROWS_WITH(fold_bvh_skeleton(s, {"Nope"}), Contains("fold_bvh_skeleton: no joint 'Nope'"));
  CHECK_THROWS_WITH(fold_bvh_skeleton(s, {"Hips"}), Contains("is the ROOT"));
  // A creature whose folded joints are still in its skeleton does not validate.
  CreatureDef c = build(s, {"*_End"});
  c.folded_joints.push_back("Head");
  CHECK_THROWS_WITH(validate(c), Contains("folded joint 'Head' must be a name not in the source skeleton"));
}
