// DeepMimic motion files as reference clips: the shipped walk and run read into the humanoid's
// DOF angles, the pose round trip (file quaternions -> angles -> posed figure -> the file's
// orientations, and back through the sensors to the same angles), the looping root path, and
// clear errors for bad files.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "sim/binding.hpp"
#include "sim/json.hpp"
#include "sim/sim.hpp"

using namespace evo::sim;
using Catch::Matchers::Contains;

namespace {

const std::string kDir = std::string(EVO_DATA) + "/deepmimic";

const CreatureDef& humanoid() {
  static const CreatureDef c = [] {
    DeepMimicOptions o;
    o.gains = read_deepmimic_gains_file(kDir + "/humanoid3d_ctrl.txt");
    return read_deepmimic_character_file(kDir + "/humanoid3d.txt", o);
  }();
  return c;
}

Quat mul(const Quat& a, const Quat& b) {
  return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
          a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}

// 1 - |<a, b>|: 0 for the same rotation.
double qdist(const Quat& a, const Quat& b) {
  const double na = std::sqrt(a.w * a.w + a.x * a.x + a.y * a.y + a.z * a.z);
  const double nb = std::sqrt(b.w * b.w + b.x * b.x + b.y * b.y + b.z * b.z);
  return 1.0 - std::fabs(a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z) / (na * nb);
}

// Every body's world orientation as the motion file poses it, composed here from the JSON
// independently of the reader: DeepMimic (x, y, z) is evomotion's (-z, y, x); a revolute
// joint turns about DeepMimic's Z.
std::vector<std::vector<Quat>> file_poses(const std::string& path, const CreatureDef& c) {
  const detail::Json doc = detail::parse_json(evo::read_file(path), path);
  std::vector<std::vector<Quat>> out;
  for (const detail::Json& row : doc.find("Frames")->items) {
    auto v = [&](size_t k) { return row.items[k].number; };
    size_t k = 4;
    auto quat = [&] {
      const Quat q{v(k), -v(k + 3), v(k + 2), v(k + 1)};
      k += 4;
      return q;
    };
    std::vector<Quat> world(c.bodies.size());
    world[0] = quat();
    for (size_t j = 0; j < c.joints.size(); ++j) {
      Quat local;
      if (c.joints[j].type == JointType::Ball) local = quat();
      else if (c.joints[j].type == JointType::Hinge) local = axis_angle({-1, 0, 0}, v(k++));
      world[j + 1] = mul(world[static_cast<size_t>(c.bodies[j + 1].parent)], local);
    }
    out.push_back(world);
  }
  return out;
}

const char* kSmallMotion = R"({
"Loop": "wrap",
"Frames":
[
[0.05, 0, 0.85, 0, 1, 0, 0, 0,  1, 0, 0, 0,  1, 0, 0, 0,  1, 0, 0, 0, -0.2,  1, 0, 0, 0,  1, 0, 0, 0, 0.1,  1, 0, 0, 0, -0.3,  1, 0, 0, 0,  1, 0, 0, 0, 0.2],
[0.05, 0.1, 0.85, 0, 1, 0, 0, 0,  1, 0, 0, 0,  1, 0, 0, 0,  1, 0, 0, 0, -0.4,  1, 0, 0, 0,  1, 0, 0, 0, 0.1,  1, 0, 0, 0, -0.3,  1, 0, 0, 0,  1, 0, 0, 0, 0.2],
[0, 0.2, 0.85, 0, 1, 0, 0, 0,  1, 0, 0, 0,  1, 0, 0, 0,  1, 0, 0, 0, -0.2,  1, 0, 0, 0,  1, 0, 0, 0, 0.1,  1, 0, 0, 0, -0.3,  1, 0, 0, 0,  1, 0, 0, 0, 0.2]
]
})";

std::string patched(const std::string& from, const std::string& to) {
  std::string s = kSmallMotion;
  const size_t at = s.find(from);
  REQUIRE(at != std::string::npos);
  s.replace(at, from.size(), to);
  return s;
}

int line_of(const std::string& text, const std::string& needle) {
  const size_t at = text.find(needle);
  REQUIRE(at != std::string::npos);
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
}

}  // namespace

TEST_CASE("deepmimic motion: the shipped walk and run as reference clips", "[sim][deepmimic]") {
  const CreatureDef& c = humanoid();
  CHECK(deepmimic_frame_width(c) == 44);
  const ReferenceClip walk = read_deepmimic_motion_file(kDir + "/humanoid3d_walk.txt", c);
  CHECK(walk.name == "humanoid3d_walk");
  CHECK(walk.frames == 39);
  CHECK(walk.wrap);
  CHECK(walk.frame_time == 0.033332);
  CHECK(walk.duration() == Approx(38 * 0.033332).epsilon(1e-12));
  REQUIRE(walk.angles.size() == 39 * c.dofs.size());
  REQUIRE(walk.root_turn.size() == 39);
  // A revolute joint's angle is the file's: frame 0's right knee is -0.249116.
  const size_t knee = static_cast<size_t>(c.dof_index("right_knee-x"));
  CHECK(walk.angles[knee] == Approx(-0.249116).epsilon(1e-9));
  // The walk goes forward, along evomotion's +Z (DeepMimic's +X): 1.23859 m in one cycle.
  // (the pelvis centre rides 0.07 m above the root joint, turned with it: 1.2396 m)
  CHECK(walk.root.back().z - walk.root.front().z == Approx(1.23859).margin(0.002));
  CHECK(std::fabs(walk.root.back().x - walk.root.front().x) < 0.05);
  // Frame 0 stands above the creature's rest root, at the file's height (the pelvis joint
  // 0.847532 m up, the pelvis sphere's centre 0.07 m above it, leaning a little).
  CHECK(walk.root[0].x == c.bodies[0].position.x);
  CHECK(walk.root[0].z == c.bodies[0].position.z);
  CHECK(walk.root[0].y == Approx(0.847532 + 0.07).margin(0.005));
  // Nothing but the feet on the floor; the start pose is the clip's frame 0, lowest point on y = 0.
  CHECK(walk.grounded.empty());
  REQUIRE(walk.start_position.size() == c.bodies.size());
  double lowest = INFINITY;
  for (size_t i = 0; i < c.bodies.size(); ++i)
    lowest = std::min(lowest, detail::lowest_corner(c.bodies[i], walk.start_position[i], walk.start_orientation[i]));
  CHECK(lowest == Approx(0.0).margin(1e-9));

  const ReferenceClip run = read_deepmimic_motion_file(kDir + "/humanoid3d_run.txt", c);
  CHECK(run.frames == 25);
  CHECK(run.wrap);
  CHECK(run.cycle_shift.z == Approx(2.84544).epsilon(1e-12));
  // The creature takes the clip and validates with it.
  CreatureDef with = c;
  with.reference = run;
  CHECK_NOTHROW(validate(with));
}

TEST_CASE("deepmimic motion: a figure posed from the clip's angles is the file's pose and reads them back",
          "[sim][deepmimic]") {
  const CreatureDef& c = humanoid();
  const size_t nb = c.bodies.size(), nd = c.dofs.size();
  for (const char* name : {"humanoid3d_walk.txt", "humanoid3d_run.txt"}) {
    const std::string path = kDir + "/" + name;
    const ReferenceClip clip = read_deepmimic_motion_file(path, c);
    const std::vector<std::vector<Quat>> file = file_poses(path, c);
    REQUIRE(file.size() == static_cast<size_t>(clip.frames));
    std::vector<Quat> posed;
    double worst_pose = 0.0;
    for (int f = 0; f < clip.frames; ++f) {
      std::vector<Vec3> centre;
      std::vector<Quat> orientation;
      detail::pose_bodies(c, clip.root[static_cast<size_t>(f)], clip.root_turn[static_cast<size_t>(f)],
                          &clip.angles[static_cast<size_t>(f) * nd], false, centre, orientation);
      CHECK(centre[0] == clip.root[static_cast<size_t>(f)]);
      for (size_t i = 0; i < nb; ++i) worst_pose = std::max(worst_pose, qdist(orientation[i], file[static_cast<size_t>(f)][i]));
      posed.insert(posed.end(), orientation.begin(), orientation.end());
    }
    INFO(name);
    // Every body of every frame turned as the file turns it (1 - |cos(half the angle)|).
    CHECK(worst_pose < 1e-12);
    // And the sensors read the posed figure's angles as the clip's.
    const std::vector<double> back = detail::posed_dof_angles(c, posed);
    REQUIRE(back.size() == clip.angles.size());
    double worst = 0.0;
    for (size_t k = 0; k < back.size(); ++k) worst = std::max(worst, std::fabs(back[k] - clip.angles[k]));
    CHECK(worst < 1e-9);
  }
}

TEST_CASE("deepmimic motion: a wrapping clip carries its root forward cycle after cycle", "[sim][deepmimic]") {
  const CreatureDef& c = humanoid();
  const ReferenceClip walk = read_deepmimic_motion_file(kDir + "/humanoid3d_walk.txt", c);
  const double d = walk.duration();
  // DeepMimic's cycle delta: the root joint's last position minus its first.
  CHECK(walk.cycle_shift.z == Approx(1.23859).epsilon(1e-12));
  CHECK(walk.cycle_shift.x == Approx(0.0).margin(1e-12));
  const Vec3 step = walk.cycle_shift;
  for (double t : {0.0, 0.01, 0.4, 1.0, d - 1e-6}) {
    for (int cycle : {1, 3, 15}) {
      const Vec3 a = walk.root_at(t), b = walk.root_at(t + cycle * d);
      CHECK(b.x == Approx(a.x + cycle * step.x).margin(1e-9));
      CHECK(b.y == Approx(a.y + cycle * step.y).margin(1e-9));
      CHECK(b.z == Approx(a.z + cycle * step.z).margin(1e-9));
      for (int dof : {0, 5, 12, 27}) CHECK(walk.angle(dof, t + cycle * d) == Approx(walk.angle(dof, t)).margin(1e-9));
      CHECK(walk.phase(t + cycle * d) == Approx(walk.phase(t)).margin(1e-9));
    }
  }
  // The last frame ends the cycle: just before it the clip is at the last frame, not the first.
  const size_t nd = c.dofs.size();
  for (size_t k = 0; k < nd; ++k)
    CHECK(walk.angle(static_cast<int>(k), d - 1e-9) == Approx(walk.angles[38 * nd + k]).margin(1e-6));
  CHECK(walk.root_at(d - 1e-9).z == Approx(walk.root.back().z).margin(1e-6));
  // and at the cycle's end the root is frame 0's carried one cycle on.
  CHECK(walk.root_at(d).z == Approx(walk.root.front().z + step.z).margin(1e-9));
  // 20 s of walking: 15.79 cycles, 19.56 m.
  CHECK(walk.root_at(20.0).z - walk.root_at(0.0).z == Approx(19.56).margin(0.05));

  // Without "wrap" the root stops at the last frame, as a BVH clip's does.
  const ReferenceClip none = read_deepmimic_motion(patched("\"wrap\"", "\"none\""), c, "small.txt");
  CHECK_FALSE(none.wrap);
  CHECK(none.duration() == Approx(0.15));
  CHECK(none.root_at(10.0) == none.root.back());
  const ReferenceClip wrap = read_deepmimic_motion(kSmallMotion, c, "small.txt");
  CHECK(wrap.duration() == Approx(0.1));
  CHECK(wrap.root_at(0.1 * 10 + 0.05).z == Approx(2.0 + 0.1).margin(1e-9));
  // The knee's -0.2, -0.4, -0.2: halfway through frame 0's interval it is -0.3.
  CHECK(wrap.angle(c.dof_index("right_knee-x"), 0.025) == Approx(-0.3).margin(1e-9));
}

TEST_CASE("deepmimic motion: bad motion files are clear errors with their position", "[sim][deepmimic]") {
  const CreatureDef& c = humanoid();
  struct Case {
    std::string from, to, needle, message;
  };
  const std::vector<Case> cases = {
      {"[0.05, 0.1,", "[0.05, 0.1, 3,", "[0.05, 0.1, 3,", "frame 1 has 45 values; figure 'humanoid3d' needs 44"},
      {", -0.4,", ",", "[0.05, 0.1", "frame 1 has 43 values"},
      {"0.85, 0, 1, 0, 0, 0,  1, 0, 0, 0,  1, 0, 0, 0,  1, 0, 0, 0, -0.4", "NaN, 0, 1, 0, 0, 0,  1, 0, 0, 0,  1, 0, 0, 0,  1, 0, 0, 0, -0.4", "NaN", "expected a JSON value"},
      {"[0.05, 0.1,", "[0, 0.1,", "[0, 0.1,", "frame 1: the duration must be in [1e-4, 10] s"},
      {"[0.05, 0.1,", "[0.06, 0.1,", "0.06", "frame 1: the duration 0.060000 s differs from frame 0's 0.050000 s"},
      {"[0.05, 0.1, 0.85, 0, 1,", "[0.05, 0.1, 0.85, 0, 1.5,", "1.5", "frame 1: the root quaternion has norm 1.5"},
      {"[0.05, 0.1, 0.85, 0, 1, 0, 0, 0,  1,", "[0.05, 0.1, 0.85, 0, 1, 0, 0, 0,  0,",
       "0.1, 0.85, 0, 1, 0, 0, 0,  0", "frame 1: joint 'chest''s quaternion has norm 0"},
      {"[0.05, 0.1,", "[0.05, \"a\",", "\"a\"", "frame 1: expected a number, not a string"},
      {"\"wrap\"", "\"mirror\"", "\"mirror\"", "\"Loop\" must be \"wrap\" or \"none\""},
      {"\"Frames\"", "\"Frame\"", "{", "expected a \"Frames\" member"},
      {"[0.05, 0.1, 0.85", "{\"a\": 1}, [0.05, 0.1, 0.85", "{\"a\"", "frame 1 must be an array, not an object"},
      {"[0.05, 0.1, 0.85, 0, 1,", "[0.05, 0.1, 0.85, 1e5, 1,", "[0.05, 0.1, 0.85, 1e5", "the root position must be within 1e4 m"},
  };
  for (const Case& k : cases) {
    const std::string text = patched(k.from, k.to);
    INFO(k.to);
    try {
      read_deepmimic_motion(text, c, "walk.txt");
      FAIL("no error");
    } catch (const evo::ParseError& e) {
      CHECK(e.file() == "walk.txt");
      CHECK_THAT(e.what(), Contains(k.message));
      CHECK(e.line() == line_of(text, k.needle));
      CHECK(e.column() > 0);
    }
  }
  // No frames; a wrapping clip of one frame.
  CHECK_THROWS_WITH(read_deepmimic_motion("{\"Frames\": []}", c, "e.txt"), Contains("at least one frame"));
  CHECK_THROWS_WITH(read_deepmimic_motion(std::string("{\"Loop\": \"wrap\", \"Frames\": [") +
                                              "[0.05, 0, 0.85, 0, 1, 0, 0, 0,  1, 0, 0, 0,  1, 0, 0, 0,  1, 0, 0, 0, -0.2,  1, 0, 0, 0,  1, 0, 0, 0, 0.1,  1, 0, 0, 0, -0.3,  1, 0, 0, 0,  1, 0, 0, 0, 0.2]]}",
                                          c, "e.txt"),
                    Contains("needs at least two frames"));
  // A quaternion near unit norm is normalised: the same clip as the exact one.
  const ReferenceClip exact = read_deepmimic_motion(kSmallMotion, c, "s.txt");
  const ReferenceClip near = read_deepmimic_motion(patched("[0.05, 0.1, 0.85, 0, 1, 0, 0, 0,  1,", "[0.05, 0.1, 0.85, 0, 1, 0, 0, 0,  1.005,"), c, "s.txt");
  CHECK(near.angles == exact.angles);
  // The last frame's duration is DeepMimic's 0 (or anything): ignored.
  CHECK(exact.frame_time == 0.05);
  // A figure that is not DeepMimic's.
  CHECK_THROWS_AS(read_deepmimic_motion(kSmallMotion, sims_creature(), "s.txt"), evo::UsageError);
  CHECK_THROWS_WITH(read_deepmimic_motion(kSmallMotion, sims_creature(), "s.txt"), Contains("not a DeepMimic figure"));
}

namespace {

// The humanoid with the walk as its reference clip, on the ground, for `steps` steps.
TaskDef walk_task(int steps, EpisodeDef::Control control) {
  TaskDef t;
  t.creature = humanoid();
  t.creature.reference = read_deepmimic_motion_file(kDir + "/humanoid3d_walk.txt", t.creature);
  t.scene = ground_scene();
  t.episode.max_steps = steps;
  t.episode.control = control;
  t.world.mu = 1.0;
  return t;
}

// One genome per DOF: `genome(d)`'s text, read over the creature's inputs.
template <class F>
evo::Controller controller(const CreatureDef& c, F genome) {
  const evo::OperatorSet ops = evo::thesis_operators(c.inputs());
  evo::Controller k;
  k.dofs = c.dof_names();
  for (size_t d = 0; d < k.dofs.size(); ++d) k.genomes.push_back(evo::read_genome(genome(d), ops));
  return k;
}

// "(ref L J)" of DOF d: its joint's name and its axis label.
std::string ref_of(const CreatureDef& c, size_t d) {
  const DofDef& dof = c.dofs[d];
  const JointDef& j = c.joints[static_cast<size_t>(dof.joint)];
  return "(ref " + j.axis_label[dof.axis] + " " + j.name + ")";
}

}  // namespace

TEST_CASE("deepmimic motion: residual control adds the genome to the clip's angle", "[sim][deepmimic]") {
  const TaskDef joint = walk_task(60, EpisodeDef::Control::Joint);
  const TaskDef residual = walk_task(60, EpisodeDef::Control::Residual);
  const CreatureDef& c = joint.creature;
  // The all-zero genome under residual control is the open-loop player (ref L J) under joint control.
  const evo::Controller zero = controller(c, [](size_t) { return std::string("0"); });
  const evo::Controller play = controller(c, [&](size_t d) { return ref_of(c, d); });
  const RunRecord a = run_episode(residual, zero), b = run_episode(joint, play);
  CHECK(a.steps == 60);
  CHECK(a.trajectory_hash == b.trajectory_hash);
  CHECK(a.pose_error == b.pose_error);
  // A correction of -0.1 on every DOF is the player minus 0.1.
  const evo::Controller nudge = controller(c, [](size_t) { return std::string("-0.1"); });
  const evo::Controller play_nudged = controller(c, [&](size_t d) { return "(+ " + ref_of(c, d) + " -0.1)"; });
  CHECK(run_episode(residual, nudge).trajectory_hash == run_episode(joint, play_nudged).trajectory_hash);
  CHECK(run_episode(residual, nudge).trajectory_hash != a.trajectory_hash);
  // The targets traced: the clip's angle plus the output, inside the stops.
  TaskDef traced = residual;
  traced.episode.trace = {"(target right_knee-x)", "(output right_knee-x)", "(ref x right_knee)"};
  const RunRecord r = run_episode(traced, nudge);
  REQUIRE(r.traces.size() == 3);
  for (size_t k = 0; k < r.traces[0].values.size(); ++k) {
    CHECK(r.traces[1].values[k] == -0.1);
    CHECK(r.traces[0].values[k] == Approx(r.traces[2].values[k] - 0.1).margin(1e-12));
  }
  // Without a clip the mode is refused.
  TaskDef bare = residual;
  bare.creature.reference = ReferenceClip{};
  CHECK_THROWS_WITH(run_episode(bare, zero), Contains("residual control mode needs a creature with a reference clip"));
}

namespace {

struct Frames : FrameSink {
  std::vector<std::vector<BodyTransform>> frames;
  int ends = 0;
  void begin(const CreatureDef&, const SceneDef&) override {}
  void frame(int, double, std::span<const BodyTransform> b) override { frames.emplace_back(b.begin(), b.end()); }
  void end(const RunRecord&) override { ++ends; }
};

}  // namespace

TEST_CASE("deepmimic motion: play_clip poses the figure as the clip does, cycle after cycle", "[sim][deepmimic]") {
  TaskDef t = walk_task(300, EpisodeDef::Control::Joint);
  const ReferenceClip& clip = t.creature.reference;
  Frames sink;
  const RunRecord r = play_clip(t, &sink);
  REQUIRE(sink.frames.size() == 301);
  CHECK(sink.ends == 1);
  CHECK(r.steps == 300);
  // Frame k: the root where the clip's is at k x step, every DOF read back as the clip's angle.
  for (int k : {0, 100, 141, 300}) {
    const double time = k * t.world.step;
    const std::vector<BodyTransform>& f = sink.frames[static_cast<size_t>(k)];
    CHECK(f[0].position.z == Approx(clip.root_at(time).z).margin(1e-12));
    std::vector<Quat> q;
    for (const BodyTransform& b : f) q.push_back(b.orientation);
    const std::vector<double> back = detail::posed_dof_angles(t.creature, q);
    for (size_t d = 0; d < back.size(); ++d) CHECK(back[d] == Approx(clip.angle(static_cast<int>(d), time)).margin(1e-9));
  }
  // 2.7 s is two cycles and more: the root has gone on past the clip's 1.24 m.
  CHECK(r.final_pos.z - r.start_pos.z == Approx(clip.root_at(2.7).z - clip.root_at(0).z).margin(1e-9));
  CHECK(r.final_pos.z - r.start_pos.z > 2.5);
  // Without a clip, an error.
  t.creature.reference = ReferenceClip{};
  CHECK_THROWS_AS(play_clip(t, &sink), evo::UsageError);
}

namespace {

struct RootPath : FrameSink {
  std::vector<Vec3> root;
  void begin(const CreatureDef&, const SceneDef&) override {}
  void frame(int, double, std::span<const BodyTransform> b) override { root.push_back(b[0].position); }
  void end(const RunRecord&) override {}
};

}  // namespace

TEST_CASE("deepmimic motion: starts drawn from the clip, with its pose and velocities", "[sim][deepmimic]") {
  TaskDef t = walk_task(20, EpisodeDef::Control::Residual);
  const ReferenceClip& clip = t.creature.reference;
  const CreatureDef& c = t.creature;
  const evo::Controller zero = controller(c, [](size_t) { return std::string("0"); });
  const double t0 = 0.61;  // mid-stride, between frames 18 and 19
  t.episode.clip_start = t0;
  t.episode.trace = {"(ref x right_knee)", "(angle x right_knee)", "phase"};
  const size_t knee = static_cast<size_t>(c.dof_index("right_knee-x"));
  // The clip's inputs are read at clip_start + the run's time; the figure starts in that pose.
  const RunRecord r = run_episode(t, zero);
  REQUIRE(r.steps == 20);
  CHECK(r.traces[0].values[0] == clip.angle(static_cast<int>(knee), t0));
  CHECK(r.traces[2].values[0] == Approx(clip.phase(t0)).margin(1e-12));
  CHECK(r.traces[1].values[0] == Approx(clip.angle(static_cast<int>(knee), t0)).margin(1e-6));
  CHECK(r.reference_final_pos.z == Approx(clip.root_at(t0 + 20 * t.world.step).z).margin(1e-12));
  // The start pose is the clip's there (as its joints take it), on the floor.
  std::vector<Vec3> p, lin, ang;
  std::vector<Quat> q;
  detail::start_state(c, clip, t0, p, q, &lin, &ang);
  const std::vector<double> read = detail::posed_dof_angles(c, q);
  for (size_t d = 0; d < read.size(); ++d) {
    const JointDef& j = c.joints[static_cast<size_t>(c.dofs[d].joint)];
    const double want = detail::target_angle(clip.angle(static_cast<int>(d), t0), j.lo[c.dofs[d].axis], j.hi[c.dofs[d].axis], c.stop_margin);
    CHECK(read[d] == Approx(want).margin(1e-9));
  }
  CHECK(p[0].z == Approx(clip.root_at(t0).z).margin(1e-12));
  // The velocities are the clip's: the root's over the next 10 ms of the clip.
  const Vec3 a = clip.root_at(t0 - 0.005), b = clip.root_at(t0 + 0.005);
  CHECK(lin[0].z == Approx((b.z - a.z) / 0.01).margin(0.01));
  CHECK(lin[0].z > 0.8);  // the walk's pelvis goes forward at about 1 m/s
  // With the clip's velocities the figure moves on in its first step as the clip does; at rest it does not.
  RootPath still, moving;
  TaskDef one = t;
  one.episode.max_steps = 1;
  one.episode.trace.clear();
  run_episode(one, zero, &still);
  one.episode.clip_velocities = true;
  run_episode(one, zero, &moving);
  const double step = clip.root_at(t0 + t.world.step).z - clip.root_at(t0).z;
  CHECK(step > 0.007);
  CHECK(std::fabs(moving.root[1].z - moving.root[0].z - step) < 0.002);
  CHECK(std::fabs(still.root[1].z - still.root[0].z) < 0.002);
  // Deterministic: the same start, the same run; another start, another run.
  t.episode.clip_velocities = true;
  t.episode.trace.clear();
  const RunRecord x = run_episode(t, zero), y = run_episode(t, zero);
  CHECK(x == y);
  t.episode.clip_start = 0.2;
  CHECK(run_episode(t, zero).trajectory_hash != x.trajectory_hash);
  // A start in the clip needs a clip.
  TaskDef bare = one;
  bare.creature.reference = ReferenceClip{};
  bare.episode.control = EpisodeDef::Control::Joint;
  CHECK_THROWS_WITH(run_episode(bare, zero), Contains("needs a creature with a reference clip"));
}

TEST_CASE("deepmimic motion: the (ref-vel ...) inputs read the clip's joint velocities", "[sim][deepmimic][sensors]") {
  TaskDef t = walk_task(30, EpisodeDef::Control::Residual);
  const CreatureDef plain = t.creature;
  CreatureDef& c = t.creature;
  const ReferenceClip& clip = c.reference;
  const std::vector<std::string> before = c.inputs();
  CHECK(std::find(before.begin(), before.end(), "(ref-vel x right_knee)") == before.end());
  c.reference_velocities = true;
  const std::vector<std::string> with = c.inputs();
  REQUIRE(with.size() == before.size() + c.dofs.size());
  CHECK(std::equal(before.begin(), before.end(), with.begin()));  // after every other input
  CHECK(with[before.size()] == "(ref-vel " + c.joints[static_cast<size_t>(c.dofs[0].joint)].axis_label[c.dofs[0].axis] +
                                   " " + c.joints[static_cast<size_t>(c.dofs[0].joint)].name + ")");
  // Against central differences of the clip's angles, inside frame intervals (the rate is the
  // slope of the clip's interpolation, constant within an interval).
  const int knee = c.dof_index("right_knee-x"), hip = c.dof_index("left_hip-z");
  for (double time : {0.01, 0.25, 0.61, 1.2, 1.3, 2.0}) {
    for (int d : {knee, hip}) {
      INFO("t " << time << " dof " << d);
      const double h = 1e-6;
      CHECK(clip.angle_rate(d, time) == Approx((clip.angle(d, time + h) - clip.angle(d, time - h)) / (2 * h)).margin(1e-5));
    }
  }
  CHECK(std::fabs(clip.angle_rate(knee, 0.61)) > 0.1);  // mid-stride the knee moves
  // Read by the episode at clip_start + the run's time, as (ref ...) is.
  const evo::Controller zero = controller(c, [](size_t) { return std::string("0"); });
  t.episode.clip_start = 0.3;
  t.episode.trace = {"(ref-vel x right_knee)", "time"};
  const RunRecord r = run_episode(t, zero);
  REQUIRE(r.traces[0].values.size() == r.traces[1].values.size());
  for (size_t k = 0; k < r.traces[0].values.size(); ++k)
    CHECK(r.traces[0].values[k] == clip.angle_rate(knee, r.traces[1].values[k] + 0.3));
  // A controller reading them runs; without the flag the name is unknown.
  const evo::Controller reader = controller(c, [](size_t) { return std::string("(* 0.01 (ref-vel x right_knee))"); });
  CHECK(run_episode(t, reader).steps == 30);
  // Off by default; the flag needs a clip.
  CHECK(!plain.reference_velocities);
  TaskDef bare = t;
  bare.creature.reference = ReferenceClip{};
  bare.episode = EpisodeDef{};
  CHECK_THROWS_WITH(validate(bare), Contains("ref-velocities setting needs a creature with a reference clip"));
}

TEST_CASE("deepmimic motion: several starts per evaluation (EpisodeDef::starts)", "[sim][deepmimic]") {
  TaskDef t = walk_task(15, EpisodeDef::Control::Residual);
  const CreatureDef& c = t.creature;
  const evo::Controller zero = controller(c, [](size_t) { return std::string("0"); });
  t.episode.clip_velocities = true;
  t.episode.clip_start = 0.1;
  TaskDef one = t;
  t.episode.starts = 4;
  RootPath seen;
  const RunRecord r = run_episode(t, zero, &seen);
  REQUIRE(r.starts.size() == 4);
  // Start k is the run of one start at clip_start + k x the clip's length / 4, the first the record itself.
  for (int k = 0; k < 4; ++k) {
    INFO("start " << k);
    one.episode.clip_start = 0.1 + c.reference.duration() * k / 4.0;
    CHECK(r.starts[static_cast<size_t>(k)] == run_episode(one, zero));
  }
  CHECK(r.trajectory_hash == r.starts[0].trajectory_hash);
  CHECK(r.pose_error == r.starts[0].pose_error);
  CHECK(r.starts[1].trajectory_hash != r.starts[0].trajectory_hash);
  // A sink sees the first start only.
  CHECK(seen.root.size() == static_cast<size_t>(r.steps) + 1);
  // The run and its task cross the wire whole.
  CHECK(decode_run_record([&] { std::string b; encode(b, r); return b; }()) == r);
  CHECK(decode_task([&] { std::string b; encode(b, t); return b; }()).episode.starts == 4);
  // Ranges and the clip are checked.
  t.episode.starts = 0;
  CHECK_THROWS_WITH(run_episode(t, zero), Contains("starts must be in [1, 1000]"));
  t.episode.starts = 2;
  t.creature.reference = ReferenceClip{};
  t.episode.control = EpisodeDef::Control::Joint;
  t.episode.clip_velocities = false;
  t.episode.clip_start = 0;
  CHECK_THROWS_WITH(run_episode(t, zero), Contains("need a creature with a reference clip"));
}
