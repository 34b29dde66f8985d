// BVH export: hierarchy and motion conventions, round trips, stride, non-finite refusal, assimp.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <numbers>
#include <string>
#include <unistd.h>
#include <vector>

#include "sim/sim.hpp"
#include "sim_test_support.hpp"

using namespace evo::sim;
namespace fs = std::filesystem;

namespace {

const std::string kMocap = std::string(EVO_MOCAP_DATA) + "/mocapbank-walk.bvh";
const std::string kMocapLimits = std::string(EVO_MOCAP_DATA) + "/mocapbank-walk.limits";
const std::string kThesis = std::string(EVO_TEST_DATA) + "/thesis-sims.bvh";
constexpr double kPi = std::numbers::pi;

// A fresh directory under the system temp dir, removed at scope exit.
struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() / ("evo-bvh-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter()++));
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  std::string file(const std::string& name) const { return (path / name).string(); }
  static int& counter() {
    static int n = 0;
    return n;
  }
};

evo::Controller controller_for(const CreatureDef& c, const char* genome) {
  const evo::OperatorSet ops = evo::thesis_operators(c.inputs());
  evo::Controller k;
  k.dofs = c.dof_names();
  for (size_t i = 0; i < k.dofs.size(); ++i) k.genomes.push_back(evo::read_genome(genome, ops));
  return k;
}

// assimp's verdict on a file: true if `assimp info FILE -s` exits 0. Skips (WARN) without assimp.
bool assimp_accepts(const std::string& path, bool* have_assimp) {
  *have_assimp = std::system("command -v assimp > /dev/null 2>&1") == 0;
  if (!*have_assimp) {
    WARN("assimp not found: skipping assimp validation (tools/install-deps installs assimp-utils)");
    return true;
  }
  const std::string cmd = "assimp info '" + path + "' -s > /dev/null 2>&1";
  return std::system(cmd.c_str()) == 0;
}

Quat qmul(const Quat& a, const Quat& b) {
  return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
          a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}

// The rest pose of a creature as frame transforms.
std::vector<BodyTransform> rest_pose(const CreatureDef& c) {
  std::vector<BodyTransform> t;
  for (const BodyDef& b : c.bodies) t.push_back({b.position, b.orientation});
  return t;
}

}  // namespace

TEST_CASE("an exported run reads back with the creature's hierarchy and exact frame count", "[sim][bvh]") {
  TempDir dir;
  TaskDef t = walk_task();
  t.episode.max_steps = 120;
  t.episode.inactivity_on = false;
  const std::string path = dir.file("sims.bvh");
  const RunRecord r = export_bvh(t, controller_for(t.creature, "(* 0.5 (abs (pos y root)))"), path);
  REQUIRE(fs::exists(path));
  const BvhSkeleton s = read_bvh_file(path);
  const CreatureDef& c = t.creature;
  REQUIRE(s.joints.size() == c.bodies.size());
  CHECK(s.frames == r.steps + 1);
  CHECK(s.frame_time == t.world.step);
  // Depth-first from the root, children in body order: here the body order itself.
  for (size_t i = 0; i < s.joints.size(); ++i) {
    const BvhJoint& j = s.joints[i];
    CHECK(j.name == c.bodies[i].name);
    CHECK(j.parent == c.bodies[i].parent);
    CHECK(j.channels.size() == (i == 0 ? 6u : 3u));
    // Leaves have an End Site; so has the root, whose symmetric children (the shoulders)
    // would give it a zero-length bone in Blender.
    CHECK(j.has_end_site == (s.children(static_cast<int>(i)).empty() || i == 0));
  }
  CHECK(s.joints[0].end_site.x == Approx(0).margin(1e-12));
  CHECK(s.joints[0].end_site.y == Approx(c.bodies[0].size.y / 2).margin(1e-12));  // the top of the root box
  CHECK(s.joints[0].end_site.z == Approx(0).margin(1e-12));
  CHECK(s.joints[0].channels == std::vector<BvhChannel>{BvhChannel::Xposition, BvhChannel::Yposition,
                                                        BvhChannel::Zposition, BvhChannel::Zrotation,
                                                        BvhChannel::Xrotation, BvhChannel::Yrotation});
  // Offsets: joint anchors relative to the parent's anchor (the root's centre for the root).
  CHECK(s.joints[0].offset == Vec3{0, 0, 0});
  CHECK(s.joints[1].offset.x == Approx(0.6).margin(1e-9));   // shoulder: 0.6 from the body centre
  CHECK(s.joints[2].offset.x == Approx(1.0).margin(1e-9));   // elbow: 1 along the upper arm
  CHECK(s.joints[2].end_site.x == Approx(1.0).margin(1e-9)); // the forearm's far end
  CHECK(s.joints[4].offset.x == Approx(-1.0).margin(1e-9));
  // Frame 0 is the rest pose: the root's centre and no rotation anywhere.
  CHECK(s.motion[1] == Approx(c.bodies[0].position.y).margin(1e-9));
  for (int k = 3; k < s.channel_count(); ++k) CHECK(s.motion[static_cast<size_t>(k)] == Approx(0).margin(1e-9));
  // The last frame's root position is the record's final position.
  const size_t last = static_cast<size_t>(s.frames - 1) * static_cast<size_t>(s.channel_count());
  CHECK(s.motion[last] == r.final_pos.x);
  CHECK(s.motion[last + 1] == r.final_pos.y);
  CHECK(s.motion[last + 2] == r.final_pos.z);
  bool have = false;
  CHECK(assimp_accepts(path, &have));
}

namespace {

// Frames of a run as the episode gave them, passed on to a BvhWriter.
struct Tee : FrameSink {
  explicit Tee(BvhWriter& writer) : w(writer) {}
  void begin(const CreatureDef& c, const SceneDef& scene) override { w.begin(c, scene); }
  void frame(int step, double time, std::span<const BodyTransform> bodies) override {
    frames.emplace_back(bodies.begin(), bodies.end());
    w.frame(step, time, bodies);
  }
  void end(const RunRecord& r) override { w.end(r); }
  BvhWriter& w;
  std::vector<std::vector<BodyTransform>> frames;
};

Vec3 rotated(const Quat& q, Vec3 v) {
  const Quat r = qmul(qmul(q, Quat{0, v.x, v.y, v.z}), Quat{q.w, -q.x, -q.y, -q.z});
  return {r.x, r.y, r.z};
}

// Each joint's position (file units) and rotation since the rest pose in frame f of a BVH
// file, by forward kinematics with the file's own channels: a position channel replaces that
// component of the OFFSET, rotations compose in channel order about the parent's axes.
std::vector<Vec3> joint_positions(const BvhSkeleton& s, int f, std::vector<Quat>* rotations = nullptr) {
  const size_t n = s.joints.size();
  std::vector<Vec3> at(n);
  std::vector<Quat> world(n);
  const double* v = &s.motion[static_cast<size_t>(f) * static_cast<size_t>(s.channel_count())];
  for (size_t i = 0; i < n; ++i) {
    const BvhJoint& j = s.joints[i];
    Vec3 offset = j.offset;
    Quat local;
    for (BvhChannel ch : j.channels) {
      const double x = *v++;
      const int a = bvh_channel_axis(ch);
      if (bvh_is_rotation(ch)) local = qmul(local, axis_angle({a == 0 ? 1.0 : 0, a == 1 ? 1.0 : 0, a == 2 ? 1.0 : 0}, x * kPi / 180));
      else (a == 0 ? offset.x : a == 1 ? offset.y : offset.z) = x;
    }
    if (j.parent < 0) {
      at[i] = offset;
      world[i] = local;
    } else {
      const size_t p = static_cast<size_t>(j.parent);
      const Vec3 o = rotated(world[p], offset);
      at[i] = {at[p].x + o.x, at[p].y + o.y, at[p].z + o.z};
      world[i] = qmul(world[p], local);
    }
  }
  if (rotations) *rotations = world;
  return at;
}

// The angle between two rotations (degrees).
double angle_between(const Quat& a, const Quat& b) {
  const double d = std::min(1.0, std::fabs(a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z));
  return 2 * std::acos(d) * 180 / kPi;
}

// Body i's rotation since the initial pose in frame f.
Quat simulated_turn(const CreatureDef& c, const std::vector<BodyTransform>& f, size_t i) {
  const Quat& r = c.bodies[i].orientation;
  return qmul(f[i].orientation, Quat{r.w, -r.x, -r.y, -r.z});
}

// Where body i carries the point p of the initial pose (m), in frame f.
Vec3 carried(const CreatureDef& c, const std::vector<BodyTransform>& f, size_t i, Vec3 p) {
  const BodyDef& b = c.bodies[i];
  const Vec3 o = rotated(simulated_turn(c, f, i), {p.x - b.position.x, p.y - b.position.y, p.z - b.position.z});
  return {f[i].position.x + o.x, f[i].position.y + o.y, f[i].position.z + o.z};
}

// Where the simulation has joint i of a BVH creature (m): its body's pivot, carried by the body.
Vec3 simulated_joint(const CreatureDef& c, const std::vector<BodyTransform>& f, size_t i) {
  return carried(c, f, i, c.bodies[i].source_origin);
}

Vec3 mul3(Vec3 a, double k) { return {a.x * k, a.y * k, a.z * k}; }
double distance(Vec3 a, Vec3 b) { return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) + (a.z - b.z) * (a.z - b.z)); }

/// What check_source_export measured.
struct ExportErrors {
  double rotation = 0;    ///< largest angle between a joint's rotation in the file and its body's (degrees)
  double position = 0;    ///< largest distance between a joint in the file and in the simulation (m)
  double separation = 0;  ///< largest gap the simulation leaves at a joint between parent and child (m)
};

// Exports `genome` on every DOF of the creature built from `bvh` and checks the file against
// the source: the same hierarchy exactly, frame 0 the rest pose at the simulated root joint
// (file units), and in every frame each joint's rotation within `degrees` of its body's and
// its position within `metres` of where the simulation has it, beyond the gap the simulation
// itself leaves at that joint (ODE's joints are soft: a rigid BVH skeleton cannot show it).
ExportErrors check_source_export(const std::string& bvh, const std::string& limits, const char* genome, int steps,
                                 double degrees, double metres) {
  TempDir dir;
  const BvhSkeleton src = read_bvh_file(bvh);
  TaskDef t = walk_task();
  t.creature = bvh_to_creature_file(bvh, limits);
  t.episode.max_steps = steps;
  t.episode.max_height_on = false;
  t.episode.inactivity_on = false;
  const CreatureDef& c = t.creature;
  REQUIRE(c.source_skeleton.joints.size() == src.joints.size());
  const std::string path = dir.file("export.bvh");
  BvhWriteOptions o;
  o.step = t.world.step;
  BvhWriter w(path, o);
  Tee tee(w);
  const RunRecord r = run_episode(t, controller_for(c, genome), &tee);
  const BvhSkeleton s = read_bvh_file(path);
  // The hierarchy as in the source, to the bit.
  REQUIRE(s.joints.size() == src.joints.size());
  for (size_t i = 0; i < s.joints.size(); ++i) {
    INFO(src.joints[i].name);
    CHECK(s.joints[i].name == src.joints[i].name);
    CHECK(s.joints[i].parent == src.joints[i].parent);
    CHECK(s.joints[i].offset == src.joints[i].offset);
    CHECK(s.joints[i].channels == src.joints[i].channels);
    CHECK(s.joints[i].has_end_site == src.joints[i].has_end_site);
    if (src.joints[i].has_end_site) CHECK(s.joints[i].end_site == src.joints[i].end_site);
  }
  CHECK(s.channel_count() == src.channel_count());
  CHECK(s.frames == r.steps + 1);
  REQUIRE(static_cast<int>(tee.frames.size()) == s.frames);
  // Frame 0: the root joint where the simulation has it, in file units; no rotation anywhere.
  const double scale = c.source_scale;
  const Vec3 root = simulated_joint(c, tee.frames[0], 0);
  CHECK(s.motion[0] * scale == Approx(root.x).margin(1e-9));
  CHECK(s.motion[1] * scale == Approx(root.y).margin(1e-9));
  CHECK(s.motion[2] * scale == Approx(root.z).margin(1e-9));
  size_t k = 0;
  for (const BvhJoint& j : s.joints)
    for (BvhChannel ch : j.channels) {
      if (bvh_is_rotation(ch)) CHECK(s.motion[k] == Approx(0).margin(1e-6));
      ++k;
    }
  // Every frame: the file's joints turned and placed as the simulated bodies are.
  ExportErrors e;
  for (int f = 0; f < s.frames; ++f) {
    const std::vector<BodyTransform>& sim = tee.frames[static_cast<size_t>(f)];
    std::vector<Quat> turn;
    const std::vector<Vec3> at = joint_positions(s, f, &turn);
    for (size_t i = 0; i < at.size(); ++i) {
      e.rotation = std::max(e.rotation, angle_between(turn[i], simulated_turn(c, sim, i)));
      const Vec3 here = simulated_joint(c, sim, i);
      double gap = 0;
      if (i > 0) {
        gap = distance(here, carried(c, sim, static_cast<size_t>(c.bodies[i].parent), c.bodies[i].source_origin));
        e.separation = std::max(e.separation, gap);
      }
      e.position = std::max(e.position, distance(mul3(at[i], scale), here));
    }
  }
  CHECK(e.rotation <= degrees);
  CHECK(e.position <= metres + 4 * e.separation);
  bool have = false;
  CHECK(assimp_accepts(path, &have));
  return e;
}

}  // namespace

TEST_CASE("a BVH creature exports in its source's hierarchy: centimetres, ZXY channels", "[sim][bvh]") {
  // The mocap walk: centimetres, Zrotation Xrotation Yrotation on every joint, the ROOT at the hips.
  // At rest the file is the simulation to 0.01 degrees; moving, a joint the creature does not
  // actuate (LeftCollar, locked) sags against its soft stops by up to 0.5 degrees, which the
  // file leaves at rest (docs/bvh.md, "Export in the source's skeleton").
  check_source_export(kMocap, kMocapLimits, "0", 60, 0.01, 1e-3);
  check_source_export(kMocap, kMocapLimits, "(* 0.5 time)", 60, 1, 2e-3);
}

TEST_CASE("a BVH creature exports in its source's hierarchy: metres, XYZ channels, toes", "[sim][bvh]") {
  // The toe rig: metres, Xrotation Yrotation Zrotation, the ROOT at the chest with an OFFSET.
  const std::string rig = std::string(EVO_TEST_DATA) + "/toe-rig.bvh";
  const std::string limits = std::string(EVO_TEST_DATA) + "/toe-rig.limits";
  check_source_export(rig, limits, "0", 60, 0.01, 1e-3);
  check_source_export(rig, limits, "(* 0.5 time)", 60, 1, 2e-3);
}

TEST_CASE("a BVH creature's export: axes without a DOF stay at their rest value", "[sim][bvh]") {
  // The toe rig's L_Shin has only (x 0 120): its Yrotation and Zrotation are written 0 exactly,
  // as are every channel of a joint the creature does not actuate.
  const std::string rig = std::string(EVO_TEST_DATA) + "/toe-rig.bvh";
  TaskDef t = walk_task();
  t.creature = bvh_to_creature_file(rig, std::string(EVO_TEST_DATA) + "/toe-rig.limits");
  t.episode.max_steps = 40;
  t.episode.max_height_on = false;
  BvhWriter w("");
  run_episode(t, controller_for(t.creature, "(iflz (- time 0.1) 0.5 -0.5)"), &w);
  const BvhSkeleton& s = w.skeleton();
  const int shin = s.joint_index("L_Shin");
  REQUIRE(shin > 0);
  int first = 0;
  for (int i = 0; i < shin; ++i) first += static_cast<int>(s.joints[static_cast<size_t>(i)].channels.size());
  const size_t width = static_cast<size_t>(s.channel_count());
  double x_moved = 0;
  for (int f = 0; f < s.frames; ++f) {
    const double* row = &s.motion[static_cast<size_t>(f) * width + static_cast<size_t>(first)];
    x_moved = std::max(x_moved, std::fabs(row[0]));  // Xrotation, the DOF
    CHECK(row[1] == 0.0);                             // Yrotation
    CHECK(row[2] == 0.0);                             // Zrotation
  }
  CHECK(x_moved > 1.0);  // the knee did move (degrees)
  // The five-box creature has no source skeleton: its own hierarchy, as before.
  CHECK(sims_creature().source_skeleton.joints.empty());
}

TEST_CASE("write_bvh and read_bvh round-trip exactly", "[sim][bvh]") {
  const BvhSkeleton a = read_bvh_file(kThesis);
  const std::string text = write_bvh(a);
  const BvhSkeleton b = read_bvh(text);
  REQUIRE(b.joints.size() == a.joints.size());
  for (size_t i = 0; i < a.joints.size(); ++i) {
    CHECK(b.joints[i].name == a.joints[i].name);
    CHECK(b.joints[i].parent == a.joints[i].parent);
    CHECK(b.joints[i].offset == a.joints[i].offset);
    CHECK(b.joints[i].channels == a.joints[i].channels);
    CHECK(b.joints[i].end_site == a.joints[i].end_site);
  }
  CHECK(b.frames == a.frames);
  CHECK(b.frame_time == a.frame_time);
  CHECK(b.motion == a.motion);
  CHECK(text.find("Frame Time: 0.00900000000000\n") != std::string::npos);  // 12 significant digits
  const BvhSkeleton m = read_bvh_file(kMocap);
  const BvhSkeleton m2 = read_bvh(write_bvh(m));
  CHECK(m2.motion == m.motion);
  CHECK(m2.frame_time == m.frame_time);
  BvhSkeleton bad = a;
  bad.motion[5] = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(write_bvh(bad), evo::UsageError);
  bad = a;
  bad.motion.pop_back();
  CHECK_THROWS_AS(write_bvh(bad), evo::UsageError);
}

TEST_CASE("rotations are each body's rotation relative to its parent, in ZXY order", "[sim][bvh]") {
  const CreatureDef c = sims_creature();
  BvhWriter w("");
  w.begin(c, ground_scene());
  std::vector<BodyTransform> f = rest_pose(c);
  w.frame(0, 0.0, f);
  // Frame 1: the whole creature turned 30 degrees about Y and moved; the left
  // upper arm turned a further 20 degrees about Z, its forearm moving with it.
  const Quat yaw = axis_angle({0, 1, 0}, 30 * kPi / 180);
  const Quat arm = qmul(yaw, axis_angle({0, 0, 1}, 20 * kPi / 180));
  for (BodyTransform& b : f) b.orientation = yaw;
  f[1].orientation = arm;
  f[2].orientation = arm;
  f[0].position = {0.25, 1.5, -2.0};
  w.frame(1, 0.009, f);
  w.end(RunRecord{});
  const BvhSkeleton& s = w.skeleton();
  REQUIRE(s.frames == 2);
  const double* row = &s.motion[static_cast<size_t>(s.channel_count())];
  CHECK(row[0] == 0.25);
  CHECK(row[1] == 1.5);
  CHECK(row[2] == -2.0);
  // Root: Zrotation Xrotation Yrotation = 0 0 30.
  CHECK(row[3] == Approx(0).margin(1e-12));
  CHECK(row[4] == Approx(0).margin(1e-12));
  CHECK(row[5] == Approx(30).margin(1e-12));
  // Left upper arm relative to the root: Z 20.
  CHECK(row[6] == Approx(20).margin(1e-12));
  CHECK(row[7] == Approx(0).margin(1e-12));
  CHECK(row[8] == Approx(0).margin(1e-12));
  // Forearm relative to the upper arm: nothing.
  for (int k = 9; k < 12; ++k) CHECK(row[k] == Approx(0).margin(1e-12));
  // Right arm relative to the root: nothing.
  for (int k = 12; k < 18; ++k) CHECK(row[k] == Approx(0).margin(1e-12));
  // Reading the angles back through the channel order gives the same relative rotation.
  const Quat back = bvh_euler_to_quat("ZXY", row + 6);
  const Quat rel = axis_angle({0, 0, 1}, 20 * kPi / 180);
  CHECK(std::fabs(back.w * rel.w + back.x * rel.x + back.y * rel.y + back.z * rel.z) == Approx(1.0).margin(1e-14));
  // Another order is honoured in the channel names and values.
  BvhWriteOptions o;
  o.rotation_order = "YXZ";
  BvhWriter w2("", o);
  w2.begin(c, ground_scene());
  w2.frame(0, 0.0, f);
  w2.end(RunRecord{});
  CHECK(w2.skeleton().joints[1].channels ==
        std::vector<BvhChannel>{BvhChannel::Yrotation, BvhChannel::Xrotation, BvhChannel::Zrotation});
  CHECK(w2.skeleton().motion[3] == Approx(30).margin(1e-12));  // the root's Yrotation, first of three
  CHECK(w2.skeleton().motion[8] == Approx(20).margin(1e-12));  // the left upper arm's Zrotation, last of three
  CHECK_THROWS_AS(BvhWriter("", BvhWriteOptions{1, "XYQ"}), evo::UsageError);
}

namespace {

// Records every frame a run sends.
struct Recorder : FrameSink {
  std::vector<std::vector<BodyTransform>> frames;
  void begin(const CreatureDef&, const SceneDef&) override {}
  void frame(int, double, std::span<const BodyTransform> b) override { frames.emplace_back(b.begin(), b.end()); }
  void end(const RunRecord&) override {}
};

}  // namespace

TEST_CASE("DeepMimic's humanoid exports each joint, ball joints too, as 3 rotation channels that give back its poses", "[sim][bvh]") {
  TempDir dir;
  const std::string dm = std::string(EVO_DATA) + "/deepmimic";
  DeepMimicOptions o;
  o.gains = read_deepmimic_gains_file(dm + "/humanoid3d_ctrl.txt");
  TaskDef t = walk_task();
  t.creature = read_deepmimic_character_file(dm + "/humanoid3d.txt", o);
  t.episode.max_steps = 200;
  t.episode.inactivity_on = false;
  t.episode.max_height_on = false;
  t.episode.forward_on = false;
  t.episode.horizontal_on = false;
  const CreatureDef& c = t.creature;
  // A sine on every DOF, each axis of each ball joint its own phase.
  std::vector<std::string> genomes;
  for (size_t i = 0; i < c.dofs.size(); ++i)
    genomes.push_back("(* 0.35 (sin (+ (* 6 time) " + std::to_string(0.7 * double(i)) + ")))");
  const evo::Controller k = sim_test::controller(c, genomes);
  const std::string path = dir.file("humanoid.bvh");
  const RunRecord r = export_bvh(t, k, path);
  REQUIRE(r.steps == 200);
  Recorder rec;
  CHECK(run_episode(t, k, &rec) == r);
  const BvhSkeleton s = read_bvh_file(path);
  REQUIRE(s.joints.size() == c.bodies.size());
  REQUIRE(s.frames == 201);
  REQUIRE(rec.frames.size() == 201);
  std::vector<int> body_of(s.joints.size());
  for (size_t j = 0; j < s.joints.size(); ++j) {
    body_of[j] = c.body_index(s.joints[j].name);
    REQUIRE(body_of[j] >= 0);
    CHECK(s.joints[j].channels.size() == (s.joints[j].parent < 0 ? 6u : 3u));
  }
  // Forward kinematics of the file's Euler angles gives every body's turn from its rest
  // orientation (12 significant digits written).
  const size_t width = static_cast<size_t>(s.channel_count());
  double worst = 0;
  for (size_t f = 0; f < 201; f += 10) {
    std::vector<Quat> world(s.joints.size());
    size_t col = 0;
    for (size_t j = 0; j < s.joints.size(); ++j) {
      const BvhJoint& bj = s.joints[j];
      if (bj.parent < 0) col += 3;
      const Quat local = bvh_euler_to_quat("ZXY", &s.motion[f * width + col]);
      col += 3;
      world[j] = bj.parent < 0 ? local : qmul(world[static_cast<size_t>(bj.parent)], local);
      const BodyDef& b = c.bodies[static_cast<size_t>(body_of[j])];
      const Quat& q = rec.frames[f][static_cast<size_t>(body_of[j])].orientation;
      const Quat want = qmul(q, Quat{b.orientation.w, -b.orientation.x, -b.orientation.y, -b.orientation.z});
      const Quat& g = world[j];
      const double same = std::max({std::fabs(g.w - want.w), std::fabs(g.x - want.x), std::fabs(g.y - want.y), std::fabs(g.z - want.z)});
      const double flip = std::max({std::fabs(g.w + want.w), std::fabs(g.x + want.x), std::fabs(g.y + want.y), std::fabs(g.z + want.z)});
      worst = std::max(worst, std::min(same, flip));  // the largest quaternion component difference
    }
  }
  INFO("worst quaternion component difference " << worst);
  CHECK(worst < 1e-9);
  // Ball joints turn about all three of their channels' axes; a hinge (the knees, elbows)
  // about the lateral X only: its Z and Y channels stay within the joint's error of 0.
  int balls = 0, hinges = 0;
  size_t col = 3;
  for (size_t j = 0; j < s.joints.size(); ++j, col += 3) {
    if (s.joints[j].parent < 0) continue;
    const int b = body_of[j];
    const JointDef* jd = nullptr;
    for (const JointDef& x : c.joints)
      if (x.body2 == b) jd = &x;
    REQUIRE(jd != nullptr);
    double lo[3] = {1e9, 1e9, 1e9}, hi[3] = {-1e9, -1e9, -1e9};
    for (size_t f = 0; f < 201; ++f)
      for (int a = 0; a < 3; ++a) {
        lo[a] = std::min(lo[a], s.motion[f * width + col + a]);
        hi[a] = std::max(hi[a], s.motion[f * width + col + a]);
      }
    INFO(s.joints[j].name << " Z " << lo[0] << ".." << hi[0] << " X " << lo[1] << ".." << hi[1] << " Y " << lo[2] << ".." << hi[2]);
    if (jd->type == JointType::Ball) {
      ++balls;
      for (int a = 0; a < 3; ++a) CHECK(hi[a] - lo[a] > 2.0);  // degrees
    } else if (jd->type == JointType::Hinge) {
      ++hinges;
      CHECK(hi[1] - lo[1] > 2.0);
      for (int a : {0, 2}) CHECK(std::max(std::fabs(lo[a]), std::fabs(hi[a])) < 0.5);
    }
  }
  CHECK(balls == 8);   // chest, neck, shoulders, hips, ankles
  CHECK(hinges == 4);  // elbows, knees
}

TEST_CASE("fps writes frame k as the step nearest to time k / fps, with Frame Time 1 / fps", "[sim][bvh]") {
  TempDir dir;
  TaskDef t = walk_task();
  t.episode.max_steps = 250;
  t.episode.inactivity_on = false;
  const evo::Controller k = controller_for(t.creature, "(* 0.3 (abs (pos y root)))");
  BvhWriteOptions o;
  o.fps = 30;
  const std::string p30 = dir.file("f30.bvh"), p1 = dir.file("s1.bvh");
  const RunRecord r30 = export_bvh(t, k, p30, o);
  const RunRecord r1 = export_bvh(t, k, p1);
  REQUIRE(r1 == r30);
  REQUIRE(r1.steps == 250);
  const BvhSkeleton s30 = read_bvh_file(p30), s1 = read_bvh_file(p1);
  CHECK(s30.frame_time == Approx(1.0 / 30).epsilon(1e-10));
  CHECK(s30.frames == 68);  // 250 steps of 9 ms = 2.25 s: frames at 0, 1/30, ..., 67/30 s
  const size_t n = static_cast<size_t>(s1.channel_count());
  for (size_t i = 0; i < static_cast<size_t>(s30.frames); ++i) {
    const size_t f = static_cast<size_t>(std::lround(i / 30.0 / t.world.step));
    for (size_t c = 0; c < n; ++c) REQUIRE(s30.motion[i * n + c] == s1.motion[f * n + c]);
  }
  BvhWriteOptions both;
  both.fps = 30;
  both.stride = 2;
  CHECK_THROWS_AS(BvhWriter("", both), evo::UsageError);
  BvhWriteOptions negative;
  negative.fps = -1;
  CHECK_THROWS_AS(BvhWriter("", negative), evo::UsageError);
}

TEST_CASE("the frame stride writes every k-th frame and scales Frame Time", "[sim][bvh]") {
  TempDir dir;
  TaskDef t = walk_task();
  t.episode.max_steps = 100;
  t.episode.inactivity_on = false;
  const evo::Controller k = controller_for(t.creature, "(* 0.3 (abs (pos y root)))");
  BvhWriteOptions o;
  o.stride = 7;
  const std::string p7 = dir.file("s7.bvh"), p1 = dir.file("s1.bvh");
  const RunRecord r7 = export_bvh(t, k, p7, o);
  const RunRecord r1 = export_bvh(t, k, p1);
  REQUIRE(r1 == r7);  // the writer does not change the run
  const BvhSkeleton s7 = read_bvh_file(p7), s1 = read_bvh_file(p1);
  CHECK(s1.frames == r1.steps + 1);
  CHECK(s7.frames == r7.steps / 7 + 1);
  CHECK(s7.frame_time == 7 * t.world.step);
  // Frame i of the strided file is frame 7i of the full one.
  const size_t n = static_cast<size_t>(s1.channel_count());
  for (size_t i = 0; i < static_cast<size_t>(s7.frames); ++i)
    for (size_t c = 0; c < n; ++c) REQUIRE(s7.motion[i * n + c] == s1.motion[7 * i * n + c]);
  // Frame Time has at least 12 significant digits in the text.
  const std::string text = evo::read_file(p7);
  const size_t at = text.find("Frame Time: ");
  REQUIRE(at != std::string::npos);
  const std::string ft = text.substr(at + 12, text.find('\n', at) - at - 12);
  int digits = 0;
  bool leading = true;
  for (char ch : ft) {
    if (ch == 'e' || ch == 'E') break;
    if (ch < '0' || ch > '9') continue;
    if (ch != '0') leading = false;
    if (!leading) ++digits;
  }
  CHECK(digits >= 12);
  CHECK_THROWS_AS(BvhWriter("", BvhWriteOptions{0}), evo::UsageError);
  bool have = false;
  CHECK(assimp_accepts(p7, &have));
}

TEST_CASE("non-finite poses are refused and no file is written", "[sim][bvh]") {
  TempDir dir;
  const CreatureDef c = sims_creature();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int which = 0; which < 3; ++which) {
    const std::string path = dir.file("nan" + std::to_string(which) + ".bvh");
    BvhWriter w(path);
    w.begin(c, ground_scene());
    std::vector<BodyTransform> f = rest_pose(c);
    w.frame(0, 0.0, f);
    if (which == 0) f[2].position.y = nan;
    if (which == 1) f[3].orientation.x = std::numeric_limits<double>::infinity();
    if (which == 2) f[0].orientation = {0, 0, 0, 0};
    CHECK_THROWS_AS(w.frame(1, 0.009, f), std::runtime_error);
    CHECK_FALSE(fs::exists(path));
  }
  // A finite run through the same writer writes its file.
  const std::string ok = dir.file("ok.bvh");
  BvhWriter w(ok);
  w.begin(c, ground_scene());
  w.frame(0, 0.0, rest_pose(c));
  w.end(RunRecord{});
  CHECK(fs::exists(ok));
  CHECK(read_bvh_file(ok).frames == 1);
  CHECK(read_bvh_file(ok).frame_time == WorldDef{}.step);
}

TEST_CASE("assimp rejects a broken file (so its verdict means something)", "[sim][bvh]") {
  TempDir dir;
  const std::string good = dir.file("good.bvh"), bad = dir.file("bad.bvh");
  evo::write_file_atomic(good, evo::read_file(kThesis));
  evo::write_file_atomic(bad, "HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\n");
  bool have = false;
  CHECK(assimp_accepts(good, &have));
  if (have) CHECK_FALSE(assimp_accepts(bad, &have));
  CHECK(assimp_accepts(kMocap, &have));
}
