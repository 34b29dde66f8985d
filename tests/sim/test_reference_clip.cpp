// Reference clips (sim/reference_clip.cpp): a BVH clip of the creature's own skeleton as the
// creature's DOF angles per frame, the "phase" and "(ref L J)" sensors, the pose error of a
// run, and the error naming the joints of a clip whose skeleton differs.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "sim/sim.hpp"
#include "sim_test_support.hpp"

using namespace evo::sim;
using Catch::Matchers::Contains;

namespace {

const std::string kData = EVO_TEST_DATA;

BvhSkeleton toe_skeleton() { return read_bvh_file(kData + "/toe-rig.bvh"); }
CreatureDef toe_rig() { return bvh_to_creature_file(kData + "/toe-rig.bvh", kData + "/toe-rig.limits"); }

// The channel index of joint `name`'s rotation about `axis` (0 x, 1 y, 2 z).
int channel(const BvhSkeleton& s, const std::string& name, int axis) {
  int at = 0;
  for (const BvhJoint& j : s.joints) {
    for (BvhChannel c : j.channels) {
      if (j.name == name && bvh_is_rotation(c) && bvh_channel_axis(c) == axis) return at;
      ++at;
    }
  }
  FAIL("no channel");
  return -1;
}

}  // namespace

TEST_CASE("reference clip: a frame's joint rotation is the DOF's angle, others stay 0", "[sim][reference]") {
  const CreatureDef c = toe_rig();
  BvhSkeleton clip = toe_skeleton();
  REQUIRE(clip.frames == 2);
  const int nch = clip.channel_count();
  clip.motion[static_cast<size_t>(nch + channel(clip, "L_Shin", 0))] = 30.0;  // frame 1: left knee 30 degrees
  const ReferenceClip r = reference_clip(c, clip, "bent");
  REQUIRE(r.frames == 2);
  REQUIRE(r.angles.size() == 2 * c.dofs.size());
  const int knee = c.dof_index("l_shin-x");
  REQUIRE(knee >= 0);
  for (size_t d = 0; d < c.dofs.size(); ++d) {
    INFO("dof " << c.dofs[d].name);
    CHECK(std::fabs(r.angles[d]) < 1e-9);  // frame 0 is the rest pose
    if (static_cast<int>(d) == knee)
      CHECK(std::fabs(r.angles[c.dofs.size() + d]) == Approx(30.0 * 3.14159265358979323846 / 180).epsilon(1e-9));
    else
      CHECK(std::fabs(r.angles[c.dofs.size() + d]) < 1e-9);
  }
  // Between frames the angle is linear; after the last frame the clip starts again.
  const double a1 = r.angles[c.dofs.size() + static_cast<size_t>(knee)];
  CHECK(r.angle(knee, 0.02) == Approx(a1 / 2).epsilon(1e-12));
  CHECK(r.angle(knee, 0.04) == Approx(a1).epsilon(1e-12));
  CHECK(r.angle(knee, 0.08) == Approx(0.0).margin(1e-12));
  CHECK(r.phase(0.02) == Approx(0.25));
  CHECK(r.phase(0.1) == Approx(0.25));
  // The root path starts where the creature stands (no root motion in this clip).
  CHECK(r.root_at(0.0) == c.bodies[static_cast<size_t>(c.root)].position);
}

TEST_CASE("reference clip: the ref sensors read the clip; a genome (ref ...) plays it open loop", "[sim][reference]") {
  TaskDef t = walk_task();
  t.creature = toe_rig();
  BvhSkeleton clip = toe_skeleton();
  const int nch = clip.channel_count();
  clip.motion[static_cast<size_t>(nch + channel(clip, "L_Shin", 0))] = 30.0;
  clip.frame_time = 1.0;  // the knee bends over a second, slowly enough for the motors to follow
  t.creature.reference = reference_clip(t.creature, clip, "bent");
  const std::vector<std::string> in = t.creature.inputs();
  const size_t nbase = 1 + 3 * t.creature.bodies.size() + t.creature.dofs.size();
  REQUIRE(in.size() == nbase + 1 + t.creature.dofs.size() + 5);  // + (ref pos x|y|z ROOT), (ref pitch|roll ROOT)
  CHECK(in[nbase + 1 + t.creature.dofs.size()] == "(ref pos x torso)");
  CHECK(in.back() == "(ref roll torso)");
  CHECK(in[nbase] == "phase");
  CHECK(in[nbase + 1 + static_cast<size_t>(t.creature.dof_index("l_shin-x"))] == "(ref x l_shin)");
  t.world.solver = WorldDef::Solver::QuickStep;
  t.episode.max_steps = 100;
  t.episode.inactivity_on = false;
  t.episode.trace = {"phase", "(ref x l_shin)"};
  std::vector<std::string> follow;
  for (const DofDef& d : t.creature.dofs) {
    const JointDef& j = t.creature.joints[static_cast<size_t>(d.joint)];
    follow.push_back("(ref " + j.axis_label[d.axis] + " " + j.name + ")");
  }
  const RunRecord played = run_episode(t, sim_test::controller(t.creature, follow));
  const RunRecord held = run_episode(t, sim_test::constant_controller(t.creature, 0.0));
  const Trace& ref = played.traces[1];
  CHECK(ref.values[0] == 0.0);
  CHECK(ref.values[4] != 0.0);  // 0.036 s: on the way to frame 1
  CHECK(played.traces[0].values[1] == Approx(0.009 / 2.0));
  CHECK(played.pose_error > 0.0);
  CHECK(held.pose_error > 0.0);
  CHECK(played.pose_error < held.pose_error);  // following the clip is closer to it than holding still
  CHECK(played.reference_final_pos == t.creature.reference.root_at(played.steps * t.world.step));
  // Without a clip there is no pose error.
  TaskDef plain = t;
  plain.creature.reference = {};
  plain.episode.trace = {};
  CHECK(run_episode(plain, sim_test::constant_controller(plain.creature, 0.0)).pose_error == 0.0);
  // The clip travels on the wire.
  std::string bytes;
  encode(bytes, t);
  CHECK(run_episode(decode_task(bytes), sim_test::controller(t.creature, follow)) == played);
}

TEST_CASE("reference clip: a clip of another skeleton is refused naming the joints", "[sim][reference]") {
  const CreatureDef c = toe_rig();
  const BvhSkeleton other = read_bvh_file(kData + "/thesis-sims.bvh");
  CHECK_THROWS_WITH(reference_clip(c, other, "sims"), Contains("skeleton differs") && Contains("L_Shin"));
  BvhSkeleton renamed = toe_skeleton();
  renamed.joints[3].name = "LeftKnee";
  CHECK_THROWS_WITH(reference_clip(c, renamed, "x"),
                    Contains("missing from the clip: L_Shin") && Contains("the creature lacks: LeftKnee"));
  CHECK_THROWS_WITH(reference_clip(sims_creature(), toe_skeleton(), "x"), Contains("not built from a BVH"));
  // A malformed clip in a creature does not validate.
  CreatureDef bad = c;
  bad.reference = reference_clip(c, toe_skeleton(), "rest");
  bad.reference.angles.pop_back();
  CHECK_THROWS_AS(validate(bad), evo::UsageError);
}

TEST_CASE("reference clip: an episode starts in the clip's first frame as the joints can take it", "[sim][reference]") {
  TaskDef t = walk_task();
  t.creature = toe_rig();
  BvhSkeleton clip = toe_skeleton();
  double* f0 = clip.motion.data();  // frame 0
  f0[channel(clip, "L_Shin", 0)] = 30.0;
  f0[channel(clip, "L_Thigh", 0)] = -40.0;  // a universal joint: both axes
  f0[channel(clip, "L_Thigh", 2)] = 10.0;
  f0[channel(clip, "L_Arm", 2)] = 60.0;
  f0[channel(clip, "R_Shin", 0)] = 170.0;  // past the knee's stop: the start is clamped inside it
  f0[channel(clip, "Torso", 1)] = 20.0;    // the root turns
  t.creature.reference = reference_clip(t.creature, clip, "start");
  const ReferenceClip& r = t.creature.reference;
  REQUIRE(r.start_position.size() == t.creature.bodies.size());
  REQUIRE(r.start_orientation.size() == t.creature.bodies.size());
  validate(t.creature);
  t.world.solver = WorldDef::Solver::QuickStep;
  t.episode.max_steps = 2;
  t.episode.inactivity_on = false;
  for (const DofDef& d : t.creature.dofs) {
    const JointDef& j = t.creature.joints[static_cast<size_t>(d.joint)];
    t.episode.trace.push_back("(angle " + j.axis_label[d.axis] + " " + j.name + ")");
  }
  const RunRecord run = run_episode(t, sim_test::constant_controller(t.creature, 0.0));
  const CreatureDef& c = t.creature;
  int clamped = 0;
  for (size_t d = 0; d < c.dofs.size(); ++d) {
    const JointDef& j = c.joints[static_cast<size_t>(c.dofs[d].joint)];
    const int ax = c.dofs[d].axis;
    const double want = std::min(j.hi[ax] - c.stop_margin, std::max(j.lo[ax] + c.stop_margin, r.angles[d]));
    INFO("dof " << c.dofs[d].name << ": clip " << r.angles[d]);
    CHECK(run.traces[d].values[0] == Approx(want).margin(1e-6));  // what the sensor reads at the start
    if (std::fabs(want - r.angles[d]) > 0.1) ++clamped;  // more than the stop margin (a rest angle at a stop)
  }
  CHECK(clamped == 1);  // the right knee, 170 degrees
  CHECK(std::fabs(r.angles[static_cast<size_t>(c.dof_index("l_shin-x"))]) == Approx(30.0 * 3.14159265358979323846 / 180));
  // The figure is lifted so that its lowest box corner is where the initial pose's is.
  auto lowest = [&](bool start) {
    double low = 1e300;
    for (size_t i = 0; i < c.bodies.size(); ++i) {
      const BodyDef& b = c.bodies[i];
      const Quat q = start ? r.start_orientation[i] : b.orientation;
      const Vec3 o = start ? r.start_position[i] : b.position;
      for (int k = 0; k < 8; ++k) {
        const double h[3] = {(k & 1 ? 0.5 : -0.5) * b.size.x, (k & 2 ? 0.5 : -0.5) * b.size.y,
                             (k & 4 ? 0.5 : -0.5) * b.size.z};
        // y of q * h * q^-1
        const double vx = h[0], vy = h[1], vz = h[2];
        const double tx = 2 * (q.y * vz - q.z * vy), ty = 2 * (q.z * vx - q.x * vz), tz = 2 * (q.x * vy - q.y * vx);
        low = std::min(low, o.y + vy + q.w * ty + (q.z * tx - q.x * tz));
      }
    }
    return low;
  };
  CHECK(lowest(true) == Approx(lowest(false)).margin(1e-9));
  CHECK(r.start_position[static_cast<size_t>(c.root)].y != c.bodies[static_cast<size_t>(c.root)].position.y);
  // Cleared, the episode starts in the initial pose again: every angle reads 0.
  TaskDef rest = t;
  rest.creature.reference.start_position.clear();
  rest.creature.reference.start_orientation.clear();
  const RunRecord held = run_episode(rest, sim_test::constant_controller(rest.creature, 0.0));
  for (const Trace& tr : held.traces) CHECK(tr.values[0] == Approx(0.0).margin(1e-9));
  // The start travels on the wire; a start pose of the wrong size does not validate.
  std::string bytes;
  encode(bytes, t);
  CHECK(run_episode(decode_task(bytes), sim_test::constant_controller(t.creature, 0.0)) == run);
  CreatureDef bad = t.creature;
  bad.reference.start_orientation.pop_back();
  CHECK_THROWS_WITH(validate(bad), Contains("one position and one orientation per body"));
}

namespace {

// The channel index of the root's translation along `axis`.
int root_channel(const BvhSkeleton& s, int axis) {
  const std::vector<BvhChannel>& ch = s.joints[0].channels;
  for (size_t k = 0; k < ch.size(); ++k)
    if (!bvh_is_rotation(ch[k]) && bvh_channel_axis(ch[k]) == axis) return static_cast<int>(k);
  FAIL("no root translation channel");
  return -1;
}

}  // namespace

TEST_CASE("reference clip: the root's pose in the clip, the ref root inputs and the root error", "[sim][reference]") {
  TaskDef t = walk_task();
  t.creature = toe_rig();
  t.creature.balance_sensors = true;
  BvhSkeleton clip = toe_skeleton();
  const int nch = clip.channel_count();
  clip.motion[static_cast<size_t>(channel(clip, "Torso", 0))] = 20.0;        // frame 0: the root leans 20 degrees
  clip.motion[static_cast<size_t>(nch + channel(clip, "Torso", 2))] = -30.0;  // frame 1: it rolls instead
  clip.motion[static_cast<size_t>(nch + root_channel(clip, 1))] = -0.2;      // and drops 0.2 m
  clip.frame_time = 1.0;
  t.creature.reference = reference_clip(t.creature, clip, "lean");
  const ReferenceClip& r = t.creature.reference;
  REQUIRE(r.root_up.size() == 2);
  const double deg = 3.14159265358979323846 / 180;
  // The root's up axis as posed: X rotation 20 degrees tips +Y toward +Z, Z rotation -30 toward +X.
  CHECK(r.root_up[0].x == Approx(0.0).margin(1e-12));
  CHECK(r.root_up[0].y == Approx(std::cos(20 * deg)).epsilon(1e-12));
  CHECK(r.root_up[0].z == Approx(std::sin(20 * deg)).epsilon(1e-12));
  CHECK(r.root_up[1].x == Approx(std::sin(30 * deg)).epsilon(1e-12));
  CHECK(r.root_up[1].y == Approx(std::cos(30 * deg)).epsilon(1e-12));
  CHECK(r.root_up_at(0.5).x == Approx(0.5 * std::sin(30 * deg)).epsilon(1e-12));  // linear between frames
  t.world.solver = WorldDef::Solver::QuickStep;
  t.episode.max_steps = 3;
  t.episode.inactivity_on = false;
  t.episode.horizontal_on = false;
  t.episode.trace = {"(pitch torso)", "(ref pitch torso)", "(roll torso)", "(ref roll torso)", "(ref pos y torso)",
                     "(pos y torso)"};
  const RunRecord run = run_episode(t, sim_test::constant_controller(t.creature, 0.0));
  // The episode starts in the clip's first frame, so the root's own sensors read the clip's.
  CHECK(run.traces[0].values[0] == Approx(20 * deg).epsilon(1e-9));
  CHECK(run.traces[1].values[0] == Approx(20 * deg).epsilon(1e-12));
  CHECK(run.traces[2].values[0] == Approx(0.0).margin(1e-9));
  CHECK(run.traces[3].values[0] == Approx(0.0).margin(1e-12));
  // (ref pos y ROOT): the clip's root path, placed where the creature stands in the scene.
  const double start_y = r.root[0].y;
  CHECK(r.root[1].y < start_y - 0.15);  // the root joint drops 0.2 m; the body's centre also rolls about it
  for (int k = 0; k < 3; ++k) {
    INFO("step " << k);
    const double at = r.root_at(k * t.world.step).y;
    CHECK(run.traces[4].values[static_cast<size_t>(k)] - at == Approx(run.traces[4].values[0] - start_y).margin(1e-12));
    CHECK(at < start_y + 1e-12);
  }
  // The root error: the mean over the steps of the root's distance from the clip's root; here
  // the start pose is lifted from the rest pose's root height, so it is not 0, and it is the
  // distance the traces give.
  double sum = 0.0;
  for (int k = 0; k < 3; ++k) sum += std::fabs(run.traces[5].values[static_cast<size_t>(k)] - run.traces[4].values[static_cast<size_t>(k)]);
  CHECK(run.root_error > 0.0);
  CHECK(run.root_error >= sum / 3 - 1e-12);  // height alone is part of the distance
  TaskDef plain = t;
  plain.creature.reference = {};
  plain.episode.trace = {};
  CHECK(run_episode(plain, sim_test::constant_controller(plain.creature, 0.0)).root_error == 0.0);
  // A root up axis that is not a unit vector, or missing, does not validate.
  CreatureDef bad = t.creature;
  bad.reference.root_up[1] = {0.0, 2.0, 0.0};
  CHECK_THROWS_WITH(validate(bad), Contains("root up axes must be unit vectors"));
  bad.reference.root_up.pop_back();
  CHECK_THROWS_WITH(validate(bad), Contains("one root up axis per frame"));
}

TEST_CASE("reference clip: bodies the clip puts on the floor may touch it under the fallen contact clause", "[sim][reference]") {
  const CreatureDef c = toe_rig();
  // A standing clip grounds nothing.
  CHECK(reference_clip(c, toe_skeleton(), "rest").grounded.empty());
  // A clip whose first frame stands on its head (the root turned upside down and lowered until
  // the neck's end, 0.46 m above the root joint, is 1.31 m below where it stands, at the floor
  // the standing frame's feet give) grounds the neck, and not the feet or the arms in the air.
  BvhSkeleton clip = toe_skeleton();
  clip.motion[static_cast<size_t>(channel(clip, "Torso", 0))] = 180.0;
  clip.motion[static_cast<size_t>(root_channel(clip, 1))] = -0.85;
  const ReferenceClip r = reference_clip(c, clip, "headstand");
  std::vector<std::string> grounded;
  for (int b : r.grounded) grounded.push_back(c.bodies[static_cast<size_t>(b)].name);
  CHECK(grounded == std::vector<std::string>{"neck"});
  // An episode that starts there: with every non-foot body grounded, the headstand is not a
  // fall; with none, the contact clause ends the run at once.
  TaskDef t = walk_task();
  t.creature = c;
  t.creature.reference = r;
  t.creature.reference.grounded.clear();
  for (int b = 0; b < static_cast<int>(c.bodies.size()); ++b)
    if (!c.is_foot(b)) t.creature.reference.grounded.push_back(b);
  validate(t.creature);
  t.world.solver = WorldDef::Solver::QuickStep;
  t.episode.max_steps = 30;
  t.episode.inactivity_on = t.episode.horizontal_on = t.episode.forward_on = false;
  t.episode.fallen_on = t.episode.fallen_contact_on = true;
  t.episode.fallen_fraction = 0.01;  // the root clause stays out of the way: only contact counts
  const RunRecord lying = run_episode(t, sim_test::constant_controller(t.creature, 0.0));
  CHECK(lying.exit == ExitReason::Completed);
  CHECK(lying.steps == 30);
  TaskDef strict = t;
  strict.creature.reference.grounded.clear();
  const RunRecord fell = run_episode(strict, sim_test::constant_controller(strict.creature, 0.0));
  CHECK(fell.exit == ExitReason::Fallen);
  CHECK(fell.steps < 5);
  // Grounded travels on the wire; a foot, an index out of range or a repeat does not validate.
  std::string bytes;
  encode(bytes, t);
  CHECK(run_episode(decode_task(bytes), sim_test::constant_controller(t.creature, 0.0)) == lying);
  CreatureDef bad = t.creature;
  bad.reference.grounded = {c.feet[0]};
  CHECK_THROWS_WITH(validate(bad), Contains("is a foot"));
  bad.reference.grounded = {static_cast<int>(c.bodies.size())};
  CHECK_THROWS_WITH(validate(bad), Contains("out of range"));
  bad.reference.grounded = {c.root, c.root};
  CHECK_THROWS_WITH(validate(bad), Contains("ascending"));
}

TEST_CASE("reference clip: the off-clip constraint ends a run whose root strays from the clip's", "[sim][reference]") {
  TaskDef t = walk_task();
  t.creature = toe_rig();
  BvhSkeleton clip = toe_skeleton();
  const int nch = clip.channel_count();
  clip.motion[static_cast<size_t>(nch + root_channel(clip, 0))] = 1.0;  // frame 1: the root 1 m along +X
  clip.frame_time = 0.5;                                                // at 2 m/s
  t.creature.reference = reference_clip(t.creature, clip, "away");
  t.world.solver = WorldDef::Solver::QuickStep;
  t.episode.max_steps = 200;
  t.episode.inactivity_on = false;
  t.episode.off_clip_on = true;
  t.episode.off_clip_distance = 0.3;
  // Holding still, the figure stays where it started while the clip's root leaves.
  const RunRecord run = run_episode(t, sim_test::constant_controller(t.creature, 0.0));
  CHECK(run.exit == ExitReason::OffClip);
  CHECK(exit_reason_name(run.exit) == std::string("off-clip"));
  const ReferenceClip& r = t.creature.reference;
  const double dt = t.world.step;
  const double gone = r.root_at(run.steps * dt).x - r.root_at(0.0).x;
  const double before = r.root_at((run.steps - 1) * dt).x - r.root_at(0.0).x;
  CHECK(gone > 0.29);   // the distance (3-D) passed 0.3 m as the clip's root went 0.3 m or a little less
  CHECK(before < 0.31);
  CHECK(run.steps < 40);  // 0.3 m at 2 m/s is 0.15 s, 17 steps
  // Off, the same run completes; without a clip, the constraint is refused.
  TaskDef off = t;
  off.episode.off_clip_on = false;
  CHECK(run_episode(off, sim_test::constant_controller(off.creature, 0.0)).exit == ExitReason::Completed);
  TaskDef none = t;
  none.creature.reference = {};
  CHECK_THROWS_WITH(run_episode(none, sim_test::constant_controller(none.creature, 0.0)),
                    Contains("off-clip constraint needs a creature with a reference clip"));
  TaskDef bad = t;
  bad.episode.off_clip_distance = 0.0;
  CHECK_THROWS_WITH(validate(bad), Contains("off_clip_distance must be in (0, 1e4]"));
  // It travels on the wire.
  std::string bytes;
  encode(bytes, t);
  CHECK(run_episode(decode_task(bytes), sim_test::constant_controller(t.creature, 0.0)) == run);
}
