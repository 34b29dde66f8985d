// glTF writing: the GltfWriter frame sink, export_gltf and gltf_bytes (docs/gltf.md).
//
// The model is built with TinyGLTF's data structures and serialised by TinyGLTF (its JSON
// writer and GLB container); this file only lays out nodes, meshes, accessors and the
// animation. Joint node i stands at body i's pivot with the identity rotation in the initial
// pose; its child mesh node carries the body's solid (a box, capsule or sphere mesh from
// sim::shape_mesh) with the body's initial orientation, so
// mesh node world = joint node world * constant = the body's world transform.
#include <tiny_gltf.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>

#include "gltf/gltf.hpp"

namespace evo::gltf {

using sim::BodyTransform;
using sim::Quat;
using sim::Vec3;

namespace {

Quat qmul(const Quat& a, const Quat& b) {
  return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
          a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}
Quat conj(const Quat& q) { return {q.w, -q.x, -q.y, -q.z}; }
Quat normalised(const Quat& q) {
  const double n = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  return {q.w / n, q.x / n, q.y / n, q.z / n};
}
Vec3 rotate(const Quat& q, Vec3 v) {
  const Quat r = qmul(qmul(q, Quat{0, v.x, v.y, v.z}), conj(q));
  return {r.x, r.y, r.z};
}
Vec3 add(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
Vec3 sub(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
double qdot(const Quat& a, const Quat& b) { return a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z; }

bool finite(const BodyTransform& t) {
  const Quat& q = t.orientation;
  return std::isfinite(t.position.x) && std::isfinite(t.position.y) && std::isfinite(t.position.z) &&
         std::isfinite(q.w) && std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z) &&
         q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z > 0;
}

// The shorter spherical interpolation from a to b at w in [0, 1].
Quat slerp(Quat a, Quat b, double w) {
  a = normalised(a);
  b = normalised(b);
  double d = qdot(a, b);
  if (d < 0) {
    b = {-b.w, -b.x, -b.y, -b.z};
    d = -d;
  }
  double ka = 1 - w, kb = w;
  if (d < 0.9999995) {
    const double th = std::acos(d), s = std::sin(th);
    ka = std::sin((1 - w) * th) / s;
    kb = std::sin(w * th) / s;
  }
  return normalised({ka * a.w + kb * b.w, ka * a.x + kb * b.x, ka * a.y + kb * b.y, ka * a.z + kb * b.z});
}

// sRGB (how the viewer's glColor values look) to the linear factors glTF materials take.
double linear(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }

// The growing binary buffer and the views and accessors into it.
struct Builder {
  tinygltf::Model& m;
  std::vector<unsigned char> data;

  int view(const void* bytes, size_t n, int target) {
    while (data.size() % 4) data.push_back(0);
    tinygltf::BufferView v;
    v.buffer = 0;
    v.byteOffset = data.size();
    v.byteLength = n;
    v.target = target;
    const auto* p = static_cast<const unsigned char*>(bytes);
    data.insert(data.end(), p, p + n);
    m.bufferViews.push_back(v);
    return static_cast<int>(m.bufferViews.size() - 1);
  }

  // A float accessor of `count` elements of `type` (1, 3, 4 or 16 components).
  int floats(const std::vector<float>& v, int type, int target, bool bounds) {
    const int comps = type == TINYGLTF_TYPE_SCALAR ? 1 : type == TINYGLTF_TYPE_VEC3 ? 3 : type == TINYGLTF_TYPE_VEC4 ? 4 : 16;
    tinygltf::Accessor a;
    a.bufferView = view(v.data(), v.size() * sizeof(float), target);
    a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    a.type = type;
    a.count = v.size() / static_cast<size_t>(comps);
    if (bounds) {
      a.minValues.assign(static_cast<size_t>(comps), INFINITY);
      a.maxValues.assign(static_cast<size_t>(comps), -INFINITY);
      for (size_t i = 0; i < v.size(); ++i) {
        const size_t c = i % static_cast<size_t>(comps);
        a.minValues[c] = std::min(a.minValues[c], static_cast<double>(v[i]));
        a.maxValues[c] = std::max(a.maxValues[c], static_cast<double>(v[i]));
      }
    }
    m.accessors.push_back(a);
    return static_cast<int>(m.accessors.size() - 1);
  }

  int indices(const std::vector<uint16_t>& v) {
    tinygltf::Accessor a;
    a.bufferView = view(v.data(), v.size() * sizeof(uint16_t), TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
    a.type = TINYGLTF_TYPE_SCALAR;
    a.count = v.size();
    m.accessors.push_back(a);
    return static_cast<int>(m.accessors.size() - 1);
  }

  int material(const std::string& name, double r, double g, double b) {
    tinygltf::Material mat;
    mat.name = name;
    mat.pbrMetallicRoughness.baseColorFactor = {linear(r), linear(g), linear(b), 1.0};
    mat.pbrMetallicRoughness.metallicFactor = 0.0;
    mat.pbrMetallicRoughness.roughnessFactor = 0.8;
    m.materials.push_back(mat);
    return static_cast<int>(m.materials.size() - 1);
  }

  // A mesh of the solid `shape` of bounding extents `size` (sim::shape_mesh), centred on its
  // node's origin.
  int mesh(const std::string& name, sim::Shape shape, Vec3 size, int material) {
    const sim::ShapeMesh sm = sim::shape_mesh(shape, size);
    const std::vector<float>& pos = sm.position;
    const std::vector<float>& nrm = sm.normal;
    const std::vector<uint16_t>& idx = sm.index;
    tinygltf::Primitive prim;
    prim.attributes["POSITION"] = floats(pos, TINYGLTF_TYPE_VEC3, TINYGLTF_TARGET_ARRAY_BUFFER, true);
    prim.attributes["NORMAL"] = floats(nrm, TINYGLTF_TYPE_VEC3, TINYGLTF_TARGET_ARRAY_BUFFER, false);
    prim.indices = indices(idx);
    prim.material = material;
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    tinygltf::Mesh mesh;
    mesh.name = name;
    mesh.primitives.push_back(prim);
    m.meshes.push_back(mesh);
    return static_cast<int>(m.meshes.size() - 1);
  }
};

std::vector<double> vec(Vec3 v) { return {v.x, v.y, v.z}; }
std::vector<double> rot(const Quat& q) { return {q.x, q.y, q.z, q.w}; }  // glTF order: x y z w

bool ends_with_ci(const std::string& s, const std::string& tail) {
  if (s.size() < tail.size()) return false;
  for (size_t i = 0; i < tail.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(s[s.size() - tail.size() + i])) != tail[i]) return false;
  return true;
}

}  // namespace

bool gltf_binary_for_path(const std::string& path, const std::string& who) {
  if (ends_with_ci(path, ".glb")) return true;
  if (ends_with_ci(path, ".gltf")) return false;
  throw evo::UsageError(who + ": the file name must end in .glb (binary) or .gltf (text), not '" + path + "'");
}

GltfWriter::GltfWriter(std::string path, GltfWriteOptions options) : path_(std::move(path)), opt_(std::move(options)) {
  if (!(std::isfinite(opt_.fps) && opt_.fps >= kMinGltfFps && opt_.fps <= 1000))
    throw evo::UsageError("GltfWriter: fps must be in [0.001, 1000]");
}

void GltfWriter::begin(const sim::CreatureDef& c, const sim::SceneDef& scene) {
  const int nb = static_cast<int>(c.bodies.size());
  if (nb == 0 || c.root < 0 || c.root >= nb || c.bodies[static_cast<size_t>(c.root)].parent != -1)
    throw evo::UsageError("GltfWriter: the creature's root body must exist and have no parent");
  // A tree: every body but the root has a parent, and following parents reaches the root.
  for (int i = 0; i < nb; ++i) {
    int b = i, hops = 0;
    while (b != c.root) {
      const int p = c.bodies[static_cast<size_t>(b)].parent;
      if (p < 0 || p >= nb || ++hops > nb)
        throw evo::UsageError("GltfWriter: body '" + c.bodies[static_cast<size_t>(i)].name +
                              "' is not connected to the root by its parents");
      b = p;
    }
  }
  creature_ = c;
  scene_ = scene;
  frames_.clear();
  last_.clear();
  last_step_ = -1;
  last_time_ = 0;
  bytes_.clear();
  begun_ = true;
}

void GltfWriter::frame(int step, double time, std::span<const BodyTransform> bodies) {
  if (!begun_) throw evo::UsageError("GltfWriter: frame() before begin()");
  if (bodies.size() != creature_.bodies.size()) throw evo::UsageError("GltfWriter: frame has the wrong number of bodies");
  if (step <= last_step_) throw evo::UsageError("GltfWriter: frame steps must increase");
  if (!std::isfinite(time) || (last_step_ >= 0 && !(time > last_time_)))
    throw evo::UsageError("GltfWriter: frame times must be finite and increase");
  for (size_t i = 0; i < bodies.size(); ++i)
    if (!finite(bodies[i]))
      throw std::runtime_error("glTF export: non-finite pose of body " + std::to_string(i) + " at step " +
                               std::to_string(step) + "; no file written");
  // Every keyframe k / fps up to this frame's time: this frame's pose where the times agree
  // (to 1e-9 s), else interpolated from the previous frame.
  for (;;) {
    const double tk = static_cast<double>(frames_.size()) / opt_.fps;
    const double eps = 1e-9 * std::max(1.0, std::abs(time));
    if (tk > time + eps) break;
    GltfFrame f;
    f.time = tk;
    if (std::abs(tk - time) <= eps || last_step_ < 0) {
      f.bodies.assign(bodies.begin(), bodies.end());
    } else {
      const double w = (tk - last_time_) / (time - last_time_);
      for (size_t i = 0; i < bodies.size(); ++i) {
        const BodyTransform& a = last_[i];
        const BodyTransform& b = bodies[i];
        f.bodies.push_back({{a.position.x + w * (b.position.x - a.position.x), a.position.y + w * (b.position.y - a.position.y),
                             a.position.z + w * (b.position.z - a.position.z)},
                            slerp(a.orientation, b.orientation, w)});
      }
    }
    frames_.push_back(std::move(f));
  }
  last_.assign(bodies.begin(), bodies.end());
  last_time_ = time;
  last_step_ = step;
}

void GltfWriter::end(const sim::RunRecord& /*record*/) {
  if (!begun_) throw evo::UsageError("GltfWriter: end() before begin()");
  if (frames_.empty()) throw std::runtime_error("glTF export: the run sent no frame; no file written");
  const sim::CreatureDef& c = creature_;
  const size_t nb = c.bodies.size();
  const std::vector<BodyTransform>& rest = frames_.front().bodies;

  // Pivots, as offsets from the body's centre in the initial pose: the source joint of a body
  // built from a file (BVH), else the anchor of the joint attaching it to its parent, else
  // (the root) its centre. Names likewise: the source joint's, the attaching joint's, the
  // creature's for the root, else BODY-joint.
  std::vector<Vec3> pivot_offset(nb);
  std::vector<std::string> joint_name(nb);
  for (size_t i = 0; i < nb; ++i) {
    const sim::BodyDef& b = c.bodies[i];
    joint_name[i] = !b.source_name.empty() ? b.source_name : static_cast<int>(i) == c.root ? c.name : b.name + "-joint";
    if (!b.source_name.empty()) {
      pivot_offset[i] = sub(b.source_origin, b.position);
      continue;
    }
    for (const sim::JointDef& j : c.joints)
      if (j.body2 == static_cast<int>(i) && j.body1 == b.parent) {
        pivot_offset[i] = sub(j.anchor, b.position);
        joint_name[i] = j.name;
        break;
      }
  }
  // Depth-first order from the root, children in body order: joint node k is body order[k].
  std::vector<std::vector<int>> kids(nb);
  for (size_t i = 0; i < nb; ++i)
    if (static_cast<int>(i) != c.root) kids[static_cast<size_t>(c.bodies[i].parent)].push_back(static_cast<int>(i));
  std::vector<int> order, node_of(nb, -1);
  std::vector<int> stack{c.root};
  while (!stack.empty()) {
    const int b = stack.back();
    stack.pop_back();
    node_of[static_cast<size_t>(b)] = static_cast<int>(order.size());
    order.push_back(b);
    for (auto it = kids[static_cast<size_t>(b)].rbegin(); it != kids[static_cast<size_t>(b)].rend(); ++it) stack.push_back(*it);
  }

  // Joint node world poses per keyframe: W = q(t) q(0)^-1, at the point that was the pivot.
  const size_t nk = frames_.size();
  auto world = [&](size_t k, size_t i, Quat* w, Vec3* n) {
    const BodyTransform& t = frames_[k].bodies[i];
    *w = normalised(qmul(normalised(t.orientation), conj(normalised(rest[i].orientation))));
    *n = add(t.position, rotate(*w, pivot_offset[i]));
  };

  tinygltf::Model m;
  m.asset.version = "2.0";
  m.asset.generator = "evomotion";
  Builder bld{m, {}};
  const int mat_root = bld.material("root", 0.20, 0.35, 0.80);
  const int mat_body = bld.material("body", 0.85, 0.80, 0.35);

  // Joint nodes 0..nb-1 (depth-first), then mesh nodes nb..2nb-1 in the same order.
  m.nodes.resize(2 * nb);
  for (size_t k = 0; k < nb; ++k) {
    const size_t i = static_cast<size_t>(order[k]);
    const sim::BodyDef& b = c.bodies[i];
    tinygltf::Node& jn = m.nodes[k];
    jn.name = joint_name[i];
    const Vec3 p = add(rest[i].position, pivot_offset[i]);
    const Vec3 pp = b.parent < 0 ? Vec3{} : add(rest[static_cast<size_t>(b.parent)].position, pivot_offset[static_cast<size_t>(b.parent)]);
    jn.translation = vec(sub(p, pp));
    for (int kid : kids[i]) jn.children.push_back(node_of[static_cast<size_t>(kid)]);
    jn.children.push_back(static_cast<int>(nb + k));
    tinygltf::Value::Object extras;
    extras["body"] = tinygltf::Value(b.name);
    jn.extras = tinygltf::Value(extras);

    tinygltf::Node& mn = m.nodes[nb + k];
    mn.name = b.name;
    mn.translation = vec(sub(Vec3{}, pivot_offset[i]));
    mn.rotation = rot(normalised(rest[i].orientation));
    mn.mesh = bld.mesh(b.name, b.shape, b.size, static_cast<int>(i) == c.root ? mat_root : mat_body);
  }

  // The skin: every joint node, bound in the initial pose (world = translation to the pivot).
  {
    tinygltf::Skin skin;
    skin.name = c.name;
    skin.skeleton = 0;
    std::vector<float> ibm;
    for (size_t k = 0; k < nb; ++k) {
      const size_t i = static_cast<size_t>(order[k]);
      const Vec3 p = add(rest[i].position, pivot_offset[i]);
      const float mat[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, static_cast<float>(-p.x), static_cast<float>(-p.y),
                             static_cast<float>(-p.z), 1};
      ibm.insert(ibm.end(), mat, mat + 16);
      skin.joints.push_back(static_cast<int>(k));
    }
    skin.inverseBindMatrices = bld.floats(ibm, TINYGLTF_TYPE_MAT4, 0, false);
    m.skins.push_back(skin);
  }

  // The animation: one shared time accessor, a translation and a rotation channel per joint.
  tinygltf::Animation anim;
  anim.name = opt_.animation.empty() ? "motion" : opt_.animation;
  std::vector<float> times;
  for (const GltfFrame& f : frames_) times.push_back(static_cast<float>(f.time));
  const int input = bld.floats(times, TINYGLTF_TYPE_SCALAR, 0, true);
  for (size_t k = 0; k < nb; ++k) {
    const size_t i = static_cast<size_t>(order[k]);
    const int parent = c.bodies[i].parent;
    std::vector<float> tr, rq;
    Quat prev{1, 0, 0, 0};
    for (size_t f = 0; f < nk; ++f) {
      Quat w;
      Vec3 n;
      world(f, i, &w, &n);
      Quat lq = w;
      Vec3 lt = n;
      if (parent >= 0) {
        Quat wp;
        Vec3 np;
        world(f, static_cast<size_t>(parent), &wp, &np);
        lq = normalised(qmul(conj(wp), w));
        lt = rotate(conj(wp), sub(n, np));
      }
      if (f > 0 && qdot(prev, lq) < 0) lq = {-lq.w, -lq.x, -lq.y, -lq.z};  // keep the shorter path
      prev = lq;
      const float v3[3] = {static_cast<float>(lt.x), static_cast<float>(lt.y), static_cast<float>(lt.z)};
      tr.insert(tr.end(), v3, v3 + 3);
      float q4[4] = {static_cast<float>(lq.x), static_cast<float>(lq.y), static_cast<float>(lq.z), static_cast<float>(lq.w)};
      const float len = std::sqrt(q4[0] * q4[0] + q4[1] * q4[1] + q4[2] * q4[2] + q4[3] * q4[3]);
      for (float& x : q4) x /= len;
      rq.insert(rq.end(), q4, q4 + 4);
    }
    for (const auto& [path, data, type] :
         {std::tuple{"translation", &tr, TINYGLTF_TYPE_VEC3}, std::tuple{"rotation", &rq, TINYGLTF_TYPE_VEC4}}) {
      tinygltf::AnimationSampler s;
      s.input = input;
      s.output = bld.floats(*data, type, 0, false);
      s.interpolation = "LINEAR";
      anim.samplers.push_back(s);
      tinygltf::AnimationChannel ch;
      ch.sampler = static_cast<int>(anim.samplers.size() - 1);
      ch.target_node = static_cast<int>(k);
      ch.target_path = path;
      anim.channels.push_back(ch);
    }
  }
  m.animations.push_back(anim);

  tinygltf::Scene sc;
  sc.name = c.name;
  sc.nodes.push_back(0);
  // The scene's static boxes, each a node named by its tag (the beam scene's: "beam").
  if (opt_.scene_geometry && !scene_.boxes.empty()) {
    std::vector<std::pair<std::string, int>> materials;  // one wood material per tag, named by it
    for (const sim::SceneBox& b : scene_.boxes) {
      auto it = std::find_if(materials.begin(), materials.end(), [&](const auto& e) { return e.first == b.tag; });
      if (it == materials.end()) it = materials.insert(materials.end(), {b.tag, bld.material(b.tag, 0.72, 0.52, 0.32)});
      const int wood = it->second;
      tinygltf::Node node;
      node.name = b.tag;
      node.translation = vec(b.position);
      if (b.orientation != sim::Quat{}) node.rotation = rot(normalised(b.orientation));
      node.mesh = bld.mesh(b.tag, sim::Shape::Box, b.size, wood);
      m.nodes.push_back(node);
      sc.nodes.push_back(static_cast<int>(m.nodes.size() - 1));
    }
  }
  if (opt_.scene_geometry && scene_.has_target) {
    tinygltf::Node target;
    target.name = "target";
    target.translation = vec(scene_.target);
    target.mesh = bld.mesh("target", sim::Shape::Box, {0.18, 0.18, 0.18}, bld.material("target", 0.85, 0.15, 0.12));
    m.nodes.push_back(target);
    sc.nodes.push_back(static_cast<int>(m.nodes.size() - 1));
  }
  tinygltf::Value::Object extras;
  extras["creature"] = tinygltf::Value(c.name);
  extras["fps"] = tinygltf::Value(opt_.fps);
  extras["frames"] = tinygltf::Value(static_cast<int>(nk));
  sc.extras = tinygltf::Value(extras);
  m.scenes.push_back(sc);
  m.defaultScene = 0;

  while (bld.data.size() % 4) bld.data.push_back(0);
  tinygltf::Buffer buf;
  buf.data = std::move(bld.data);
  m.buffers.push_back(std::move(buf));

  for (const tinygltf::Accessor& a : m.accessors)
    for (double v : a.minValues)
      if (!std::isfinite(v)) throw std::runtime_error("glTF export: non-finite value; no file written");

  tinygltf::TinyGLTF writer;
  std::ostringstream out;
  if (!writer.WriteGltfSceneToStream(&m, out, !opt_.binary, opt_.binary))
    throw std::runtime_error("glTF export: TinyGLTF could not serialise the model; no file written");
  bytes_ = out.str();
  if (!path_.empty()) evo::write_file_atomic(path_, bytes_);
}

sim::RunRecord export_gltf(const sim::TaskDef& task, const evo::Controller& controller, const std::string& path,
                           const GltfWriteOptions& options) {
  GltfWriteOptions o = options;
  o.binary = gltf_binary_for_path(path);
  GltfWriter w(path, o);
  return sim::run_episode(task, controller, &w);
}

std::string gltf_bytes(const sim::TaskDef& task, const evo::Controller& controller, const GltfWriteOptions& options,
                       sim::RunRecord* record) {
  GltfWriter w("", options);
  sim::RunRecord r = sim::run_episode(task, controller, &w);
  if (record) *record = std::move(r);
  return w.bytes();
}

std::string base64(std::string_view bytes) {
  static const char* const abc = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const uint32_t v = static_cast<uint32_t>(static_cast<unsigned char>(bytes[i])) << 16 |
                       static_cast<uint32_t>(static_cast<unsigned char>(bytes[i + 1])) << 8 |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += abc[v >> 18];
    out += abc[(v >> 12) & 63];
    out += abc[(v >> 6) & 63];
    out += abc[v & 63];
  }
  if (i < bytes.size()) {
    uint32_t v = static_cast<uint32_t>(static_cast<unsigned char>(bytes[i])) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<uint32_t>(static_cast<unsigned char>(bytes[i + 1])) << 8;
    out += abc[v >> 18];
    out += abc[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? abc[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

}  // namespace evo::gltf
