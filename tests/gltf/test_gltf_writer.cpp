// glTF export: layout, sampling and interpolation, read back with TinyGLTF's loader;
// the BVH rig's joint names and offsets; formats, refusals, determinism.
#include <catch2/catch.hpp>

#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <map>
#include <string>
#include <unistd.h>
#include <vector>

#include "gltf/gltf.hpp"
#include "sim/sim_test_support.hpp"

using namespace evo::sim;
using evo::gltf::GltfWriteOptions;
using evo::gltf::GltfWriter;
namespace fs = std::filesystem;

namespace {

std::string shared_data() { return EVO_MOCAP_DATA; }  // data/mocap

struct TempDir {
  fs::path path;
  TempDir() {
    static int n = 0;
    path = fs::temp_directory_path() / ("evo-gltf-test-" + std::to_string(::getpid()) + "-" + std::to_string(n++));
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  std::string file(const std::string& name) const { return (path / name).string(); }
};

// Records every frame a run sends.
struct Recorder : FrameSink {
  std::vector<std::vector<BodyTransform>> frames;
  std::vector<double> times;
  void begin(const CreatureDef&, const SceneDef&) override {}
  void frame(int, double time, std::span<const BodyTransform> b) override {
    frames.emplace_back(b.begin(), b.end());
    times.push_back(time);
  }
  void end(const RunRecord&) override {}
};

// Sends several sinks the same run.
struct Tee : FrameSink {
  std::vector<FrameSink*> sinks;
  void begin(const CreatureDef& c, const SceneDef& s) override {
    for (FrameSink* k : sinks) k->begin(c, s);
  }
  void frame(int step, double time, std::span<const BodyTransform> b) override {
    for (FrameSink* k : sinks) k->frame(step, time, b);
  }
  void end(const RunRecord& r) override {
    for (FrameSink* k : sinks) k->end(r);
  }
};

tinygltf::Model load(const std::string& bytes, bool binary) {
  tinygltf::TinyGLTF loader;
  tinygltf::Model m;
  std::string err, warn;
  const bool ok = binary ? loader.LoadBinaryFromMemory(&m, &err, &warn, reinterpret_cast<const unsigned char*>(bytes.data()),
                                                       static_cast<unsigned>(bytes.size()))
                         : loader.LoadASCIIFromString(&m, &err, &warn, bytes.data(), static_cast<unsigned>(bytes.size()), "");
  INFO(err << warn);
  REQUIRE(ok);
  CHECK(err.empty());
  return m;
}

// Accessor i's floats.
std::vector<float> floats(const tinygltf::Model& m, int i) {
  const tinygltf::Accessor& a = m.accessors.at(static_cast<size_t>(i));
  REQUIRE(a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT);
  const tinygltf::BufferView& v = m.bufferViews.at(static_cast<size_t>(a.bufferView));
  const int comps = tinygltf::GetNumComponentsInType(static_cast<uint32_t>(a.type));
  const auto* p = reinterpret_cast<const float*>(m.buffers.at(0).data.data() + v.byteOffset + a.byteOffset);
  return std::vector<float>(p, p + a.count * static_cast<size_t>(comps));
}

int node_named(const tinygltf::Model& m, const std::string& name) {
  for (size_t i = 0; i < m.nodes.size(); ++i)
    if (m.nodes[i].name == name) return static_cast<int>(i);
  return -1;
}

Quat qmul(const Quat& a, const Quat& b) {
  return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
          a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}
Vec3 rotate(const Quat& q, Vec3 v) {
  const Quat r = qmul(qmul(q, Quat{0, v.x, v.y, v.z}), Quat{q.w, -q.x, -q.y, -q.z});
  return {r.x, r.y, r.z};
}

// World transforms of every node at keyframe k: the static TRS, overridden by the animation.
std::vector<BodyTransform> node_worlds(const tinygltf::Model& m, size_t k) {
  const size_t n = m.nodes.size();
  std::vector<BodyTransform> local(n);
  for (size_t i = 0; i < n; ++i) {
    const tinygltf::Node& nd = m.nodes[i];
    if (nd.translation.size() == 3) local[i].position = {nd.translation[0], nd.translation[1], nd.translation[2]};
    if (nd.rotation.size() == 4) local[i].orientation = {nd.rotation[3], nd.rotation[0], nd.rotation[1], nd.rotation[2]};
  }
  for (const tinygltf::AnimationChannel& ch : m.animations.at(0).channels) {
    const std::vector<float> v = floats(m, m.animations[0].samplers[static_cast<size_t>(ch.sampler)].output);
    BodyTransform& t = local[static_cast<size_t>(ch.target_node)];
    if (ch.target_path == "translation") t.position = {v[3 * k], v[3 * k + 1], v[3 * k + 2]};
    else t.orientation = {v[4 * k + 3], v[4 * k], v[4 * k + 1], v[4 * k + 2]};
  }
  std::vector<int> parent(n, -1);
  for (size_t i = 0; i < n; ++i)
    for (int c : m.nodes[i].children) parent[static_cast<size_t>(c)] = static_cast<int>(i);
  std::vector<BodyTransform> world(n);
  std::vector<bool> done(n, false);
  for (size_t i = 0; i < n; ++i) {
    std::vector<size_t> chain;
    for (int j = static_cast<int>(i); j >= 0 && !done[static_cast<size_t>(j)]; j = parent[static_cast<size_t>(j)])
      chain.push_back(static_cast<size_t>(j));
    for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
      const int p = parent[*it];
      if (p < 0) {
        world[*it] = local[*it];
      } else {
        const BodyTransform& w = world[static_cast<size_t>(p)];
        const Vec3 d = rotate(w.orientation, local[*it].position);
        world[*it] = {{w.position.x + d.x, w.position.y + d.y, w.position.z + d.z}, qmul(w.orientation, local[*it].orientation)};
      }
      done[*it] = true;
    }
  }
  return world;
}

double pose_error(const BodyTransform& a, const BodyTransform& b) {
  const Quat& p = a.orientation;
  const Quat& q = b.orientation;
  const double same = std::max({std::abs(p.w - q.w), std::abs(p.x - q.x), std::abs(p.y - q.y), std::abs(p.z - q.z)});
  const double flip = std::max({std::abs(p.w + q.w), std::abs(p.x + q.x), std::abs(p.y + q.y), std::abs(p.z + q.z)});
  return std::max({std::abs(a.position.x - b.position.x), std::abs(a.position.y - b.position.y),
                   std::abs(a.position.z - b.position.z), std::min(same, flip)});
}

TaskDef short_walk(int steps) {
  TaskDef t = walk_task();
  t.episode.max_steps = steps;
  t.episode.inactivity_on = false;
  t.episode.forward_on = false;
  t.episode.horizontal_on = false;
  return t;
}

evo::Controller gait(const CreatureDef& c) { return sim_test::gait(c, 7, -0.5, 3.14159, true); }

}  // namespace

TEST_CASE("a run exports as joint and mesh nodes, a skin and one animation sampled at the frame rate", "[gltf]") {
  const TaskDef t = short_walk(400);  // 3.6 s at 0.009 s
  GltfWriter w("", {});
  Recorder rec;
  Tee tee;
  tee.sinks = {&w, &rec};
  run_episode(t, gait(t.creature), &tee);
  const tinygltf::Model m = load(w.bytes(), true);
  const size_t nb = t.creature.bodies.size();
  REQUIRE(m.nodes.size() == 2 * nb);
  REQUIRE(m.scenes.size() == 1);
  CHECK(m.scenes[0].nodes == std::vector<int>{0});
  CHECK(m.asset.version == "2.0");
  // Joint nodes: named after the creature (root) and the joints; mesh nodes after the bodies.
  CHECK(m.nodes[0].name == "sims");
  for (const char* j : {"left-shoulder", "left-elbow", "right-shoulder", "right-elbow"}) CHECK(node_named(m, j) >= 0);
  for (const BodyDef& b : t.creature.bodies) {
    const int i = node_named(m, b.name);
    REQUIRE(i >= 0);
    const tinygltf::Node& mn = m.nodes[static_cast<size_t>(i)];
    REQUIRE(mn.mesh >= 0);
    // The box: POSITION bounds are the body's half extents.
    const tinygltf::Accessor& pos = m.accessors[static_cast<size_t>(m.meshes[static_cast<size_t>(mn.mesh)].primitives[0].attributes.at("POSITION"))];
    CHECK(pos.maxValues[0] == Approx(b.size.x / 2));
    CHECK(pos.maxValues[1] == Approx(b.size.y / 2));
    CHECK(pos.maxValues[2] == Approx(b.size.z / 2));
    CHECK(pos.minValues[2] == Approx(-b.size.z / 2));
  }
  // The hierarchy: a body's joint node is the child of its parent body's joint node.
  for (size_t i = 0; i < nb; ++i) {
    const BodyDef& b = t.creature.bodies[i];
    if (b.parent < 0) continue;
    int joint = -1, parent_joint = -1;
    for (size_t k = 0; k < nb; ++k) {
      for (int c : m.nodes[k].children)
        if (m.nodes[static_cast<size_t>(c)].name == b.name) joint = static_cast<int>(k);
    }
    for (size_t k = 0; k < nb; ++k)
      for (int c : m.nodes[k].children)
        if (m.nodes[static_cast<size_t>(c)].name == t.creature.bodies[static_cast<size_t>(b.parent)].name)
          parent_joint = static_cast<int>(k);
    REQUIRE(joint >= 0);
    REQUIRE(parent_joint >= 0);
    const std::vector<int>& kids = m.nodes[static_cast<size_t>(parent_joint)].children;
    CHECK(std::find(kids.begin(), kids.end(), joint) != kids.end());
  }
  // The skin lists the joint nodes; its inverse bind matrices undo each pivot's rest position.
  REQUIRE(m.skins.size() == 1);
  CHECK(m.skins[0].joints.size() == nb);
  const std::vector<float> ibm = floats(m, m.skins[0].inverseBindMatrices);
  const int ls = node_named(m, "left-shoulder");
  const size_t slot = static_cast<size_t>(std::find(m.skins[0].joints.begin(), m.skins[0].joints.end(), ls) - m.skins[0].joints.begin());
  const JointDef& shoulder = t.creature.joints[static_cast<size_t>(t.creature.joint_index("left-shoulder"))];
  CHECK(ibm[16 * slot + 12] == Approx(-shoulder.anchor.x));
  CHECK(ibm[16 * slot + 13] == Approx(-shoulder.anchor.y));
  // One animation: translation and rotation per joint node, keys at k / 30 up to 3.6 s.
  REQUIRE(m.animations.size() == 1);
  const tinygltf::Animation& a = m.animations[0];
  CHECK(a.name == "motion");
  CHECK(a.channels.size() == 2 * nb);
  const std::vector<float> times = floats(m, a.samplers[0].input);
  REQUIRE(times.size() == 109);  // 0 .. 108 / 30 = 3.6 s: the last key falls on step 400
  for (size_t k = 0; k < times.size(); ++k) CHECK(times[k] == static_cast<float>(static_cast<double>(k) / 30));
  for (const tinygltf::AnimationSampler& s : a.samplers) CHECK(s.interpolation == "LINEAR");
  // Every mesh node's world transform is the body's: exact at keys that fall on a step
  // (k = 27 j: step 100 j), interpolated between the two steps around the others.
  REQUIRE(w.frames().size() == times.size());
  for (size_t k = 0; k < times.size(); ++k) {
    const std::vector<BodyTransform> world = node_worlds(m, k);
    const double s = static_cast<double>(k) / 30 / 0.009;
    const size_t s0 = static_cast<size_t>(std::floor(s + 1e-9));
    const double frac = s - static_cast<double>(s0);
    for (size_t b = 0; b < nb; ++b) {
      const BodyTransform& got = world[static_cast<size_t>(node_named(m, t.creature.bodies[b].name))];
      if (k % 27 == 0) {
        INFO("key " << k << " body " << b);
        CHECK(pose_error(got, rec.frames[static_cast<size_t>(std::lround(s))][b]) < 2e-6);
        CHECK(pose_error(w.frames()[k].bodies[b], rec.frames[static_cast<size_t>(std::lround(s))][b]) == 0);
      } else {
        const Vec3 p0 = rec.frames[s0][b].position, p1 = rec.frames[s0 + 1][b].position;
        const BodyTransform lerp{{p0.x + frac * (p1.x - p0.x), p0.y + frac * (p1.y - p0.y), p0.z + frac * (p1.z - p0.z)},
                                 got.orientation};
        INFO("key " << k << " body " << b);
        CHECK(pose_error(got, lerp) < 2e-6);
        // The orientation lies between the two steps' (within a step's turn of both).
        CHECK(pose_error({got.position, rec.frames[s0][b].orientation}, got) < 0.05);
      }
    }
  }
}

TEST_CASE(".gltf text embeds its buffer and holds the same model as .glb", "[gltf]") {
  TempDir dir;
  const TaskDef t = short_walk(120);
  const RunRecord rg = evo::gltf::export_gltf(t, gait(t.creature), dir.file("w.glb"));
  const RunRecord rt = evo::gltf::export_gltf(t, gait(t.creature), dir.file("w.GLTF"));
  CHECK(rg == rt);
  CHECK(rg == run_episode(t, gait(t.creature)));
  const std::string glb = evo::read_file(dir.file("w.glb"));
  const std::string text = evo::read_file(dir.file("w.GLTF"));
  CHECK(glb.substr(0, 4) == "glTF");
  CHECK(text.find("\"uri\": \"data:application/octet-stream;base64,") != std::string::npos);
  const tinygltf::Model a = load(glb, true), b = load(text, false);
  CHECK(a.buffers[0].data == b.buffers[0].data);
  CHECK(a.nodes.size() == b.nodes.size());
  // Deterministic: the same run gives the same bytes.
  CHECK(evo::gltf::gltf_bytes(t, gait(t.creature)) == glb);
  // No temporary file is left next to the outputs.
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir.path)) files += e.is_regular_file() ? 1 : 0;
  CHECK(files == 2);
}

TEST_CASE("a BVH figure's joint nodes carry the BVH names at the BVH joints", "[gltf][bvh]") {
  const std::string bvh = shared_data() + "/mocapbank-walk.bvh";
  REQUIRE(fs::exists(bvh));
  const BvhSkeleton skel = read_bvh_file(bvh);
  TaskDef t = walk_task();
  t.creature = bvh_to_creature_file(bvh, std::string(EVO_MOCAP_DATA) + "/mocapbank-walk.limits");
  t.episode.max_steps = 20;
  t.episode.max_height_on = false;
  const evo::Controller k = sim_test::constant_controller(t.creature, 0.0);
  const tinygltf::Model m = load(evo::gltf::gltf_bytes(t, k), true);
  REQUIRE(m.skins.size() == 1);
  REQUIRE(m.skins[0].joints.size() == skel.joints.size());
  for (size_t j = 0; j < skel.joints.size(); ++j) {
    const BvhJoint& bj = skel.joints[j];
    const int n = node_named(m, bj.name);
    INFO(bj.name);
    REQUIRE(n >= 0);
    CHECK(std::find(m.skins[0].joints.begin(), m.skins[0].joints.end(), n) != m.skins[0].joints.end());
    if (bj.parent < 0) continue;
    // The joint node's rest offset from its parent's is the BVH OFFSET in metres (0.01 m per unit).
    const tinygltf::Node& nd = m.nodes[static_cast<size_t>(n)];
    CHECK(nd.translation[0] == Approx(bj.offset.x * 0.01).margin(1e-9));
    CHECK(nd.translation[1] == Approx(bj.offset.y * 0.01).margin(1e-9));
    CHECK(nd.translation[2] == Approx(bj.offset.z * 0.01).margin(1e-9));
    CHECK(nd.rotation.empty());  // the rest pose has no rotation, as in BVH
    // ...and it is the child of its BVH parent's joint node.
    const int p = node_named(m, skel.joints[static_cast<size_t>(bj.parent)].name);
    const std::vector<int>& kids = m.nodes[static_cast<size_t>(p)].children;
    CHECK(std::find(kids.begin(), kids.end(), n) != kids.end());
  }
}

namespace {

// DeepMimic's humanoid (capsules, spheres and box feet, ball joints) walking on the ground
// with a sine on every DOF.
TaskDef humanoid_run(int steps) {
  const std::string dir = std::string(EVO_DATA) + "/deepmimic";
  DeepMimicOptions o;
  o.gains = read_deepmimic_gains_file(dir + "/humanoid3d_ctrl.txt");
  TaskDef t = short_walk(steps);
  t.creature = read_deepmimic_character_file(dir + "/humanoid3d.txt", o);
  t.episode.max_height_on = false;
  return t;
}

evo::Controller sines(const CreatureDef& c) {
  std::vector<std::string> g;
  for (size_t i = 0; i < c.dofs.size(); ++i) g.push_back(i % 2 ? "(* 0.4 (sin (* 5 time)))" : "(* 0.3 (cos (* 4 time)))");
  return sim_test::controller(c, g);
}

// The node named `name` that holds a mesh (DeepMimic's joint and body share their names).
int mesh_node_named(const tinygltf::Model& m, const std::string& name) {
  for (size_t i = 0; i < m.nodes.size(); ++i)
    if (m.nodes[i].name == name && m.nodes[i].mesh >= 0) return static_cast<int>(i);
  return -1;
}

}  // namespace

TEST_CASE("DeepMimic's humanoid exports its capsules, spheres and boxes as their meshes, posed as simulated", "[gltf]") {
  const TaskDef t = humanoid_run(300);
  GltfWriter w("", {});
  Recorder rec;
  Tee tee;
  tee.sinks = {&w, &rec};
  const RunRecord r = run_episode(t, sines(t.creature), &tee);
  REQUIRE(r.steps == 300);
  const tinygltf::Model m = load(w.bytes(), true);
  const size_t nb = t.creature.bodies.size();
  REQUIRE(nb == 15);
  REQUIRE(m.nodes.size() == 2 * nb);
  int capsules = 0, spheres = 0, boxes = 0;
  for (const BodyDef& b : t.creature.bodies) {
    const int i = mesh_node_named(m, b.name);
    INFO(b.name << " " << shape_name(b.shape));
    REQUIRE(i >= 0);
    const tinygltf::Primitive& prim = m.meshes[static_cast<size_t>(m.nodes[static_cast<size_t>(i)].mesh)].primitives.at(0);
    const ShapeMesh expect = shape_mesh(b.shape, b.size);
    const std::vector<float> pos = floats(m, prim.attributes.at("POSITION"));
    const std::vector<float> nrm = floats(m, prim.attributes.at("NORMAL"));
    CHECK(pos == expect.position);
    CHECK(nrm == expect.normal);
    REQUIRE(prim.indices >= 0);
    CHECK(m.accessors[static_cast<size_t>(prim.indices)].count == expect.index.size());
    // Bounds: the solid's bounding extents (a capsule's and a sphere's diameter across).
    const tinygltf::Accessor& pa = m.accessors[static_cast<size_t>(prim.attributes.at("POSITION"))];
    CHECK(pa.maxValues[0] == Approx(b.size.x / 2));
    CHECK(pa.maxValues[1] == Approx(b.size.y / 2));
    CHECK(pa.minValues[1] == Approx(-b.size.y / 2));
    CHECK(pa.maxValues[2] == Approx(b.size.z / 2));
    capsules += b.shape == Shape::Capsule, spheres += b.shape == Shape::Sphere, boxes += b.shape == Shape::Box;
    if (b.shape != Shape::Box) CHECK(expect.vertices() > 24);
  }
  CHECK(capsules >= 8);
  CHECK(spheres >= 3);
  CHECK(boxes == 2);  // the feet
  // Every mesh node's world transform is the body's at the keys that fall on a step.
  const std::vector<float> times = floats(m, m.animations.at(0).samplers.at(0).input);
  REQUIRE(times.size() == 82);  // 0 .. 81 / 30 s = 2.7 s, step 300
  for (size_t k = 0; k < times.size(); k += 27) {
    const std::vector<BodyTransform> world = node_worlds(m, k);
    const size_t step = static_cast<size_t>(std::lround(static_cast<double>(k) / 30 / 0.009));
    for (size_t b = 0; b < nb; ++b) {
      INFO("key " << k << " body " << t.creature.bodies[b].name);
      CHECK(pose_error(world[static_cast<size_t>(mesh_node_named(m, t.creature.bodies[b].name))], rec.frames[step][b]) < 2e-6);
    }
  }
}

TEST_CASE("the beam scene adds the beam as a static box, and an option turns it off", "[gltf]") {
  TaskDef t = beam_task();
  t.episode.max_steps = 30;
  const evo::Controller k = sim_test::constant_controller(t.creature, 0.0);
  const tinygltf::Model with = load(evo::gltf::gltf_bytes(t, k), true);
  const int beam = node_named(with, "beam");
  REQUIRE(beam >= 0);
  CHECK(with.scenes[0].nodes == std::vector<int>{0, beam});
  CHECK(with.nodes[static_cast<size_t>(beam)].translation[1] == Approx(evo::sim::kBeamHeight / 2));
  GltfWriteOptions o;
  o.scene_geometry = false;
  CHECK(node_named(load(evo::gltf::gltf_bytes(t, k, o), true), "beam") < 0);
}

TEST_CASE("glTF export refuses bad names, frame rates and poses and writes nothing then", "[gltf]") {
  TempDir dir;
  const TaskDef t = short_walk(30);
  const evo::Controller k = gait(t.creature);
  CHECK_THROWS_WITH(evo::gltf::export_gltf(t, k, dir.file("w.bvh")),
                    Catch::Contains("export-gltf") && Catch::Contains(".glb") && Catch::Contains("w.bvh"));
  CHECK(evo::gltf::gltf_binary_for_path("a/B.GLB"));
  CHECK_FALSE(evo::gltf::gltf_binary_for_path("x.gltf"));
  for (double fps : {0.0, 0.0005, 1001.0, std::numeric_limits<double>::quiet_NaN()}) {
    GltfWriteOptions o;
    o.fps = fps;
    CHECK_THROWS_AS(GltfWriter("", o), evo::UsageError);
  }
  {
    // Below 1 fps down to kMinGltfFps: the run report samples a very long run this sparsely
    // (export-gltf itself still takes [1, 1000], checked in Scheme).
    GltfWriteOptions o;
    o.fps = evo::gltf::kMinGltfFps;
    CHECK_NOTHROW(GltfWriter("", o));
  }
  // A non-finite pose: runtime_error at frame(), and end() is never reached, so no file.
  GltfWriter w(dir.file("bad.glb"));
  w.begin(t.creature, t.scene);
  std::vector<BodyTransform> pose(t.creature.bodies.size());
  w.frame(0, 0.0, pose);
  pose[2].position.x = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(w.frame(1, 0.009, pose), Catch::Contains("non-finite") && Catch::Contains("no file written"));
  CHECK_FALSE(fs::exists(dir.file("bad.glb")));
  // Steps must increase; frame() before begin() is misuse.
  pose[2].position.x = 0;
  CHECK_THROWS_AS(w.frame(0, 0.0, pose), evo::UsageError);
  GltfWriter fresh("");
  CHECK_THROWS_AS(fresh.frame(0, 0.0, pose), evo::UsageError);
}

TEST_CASE("another frame rate keys the same motion at k / fps", "[gltf]") {
  const TaskDef t = short_walk(100);  // 0.9 s
  GltfWriteOptions o;
  o.fps = 10;
  const tinygltf::Model m = load(evo::gltf::gltf_bytes(t, gait(t.creature), o), true);
  const std::vector<float> times = floats(m, m.animations[0].samplers[0].input);
  REQUIRE(times.size() == 10);  // 0, 0.1, ..., 0.9
  CHECK(times.back() == Approx(0.9f));
}

TEST_CASE("base64 follows RFC 4648", "[gltf]") {
  CHECK(evo::gltf::base64("") == "");
  CHECK(evo::gltf::base64("f") == "Zg==");
  CHECK(evo::gltf::base64("fo") == "Zm8=");
  CHECK(evo::gltf::base64("foo") == "Zm9v");
  CHECK(evo::gltf::base64("foobar") == "Zm9vYmFy");
  CHECK(evo::gltf::base64(std::string("\xff\x00\x80", 3)) == "/wCA");
}
