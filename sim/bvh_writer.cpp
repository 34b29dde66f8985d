// BVH writing: skeleton text, the BvhWriter frame sink and export_bvh.
//
// Conventions (docs/sim.md): ROOT = the creature's root body at its centre, with
// Xposition Yposition Zposition and three rotations; every other body a JOINT at
// the anchor of the joint that attaches it, with three rotations; an End Site on
// every leaf at the far end of its box; Y up, metres, angles in degrees. A creature built
// from BVH is written in its source file's hierarchy instead (docs/bvh.md, "Export in the
// source's skeleton").
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/sim.hpp"

namespace evo::sim {

namespace {

void append_number(std::string& out, double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest text that reads back to v
  out.append(buf, r.ptr);
}

// At least 12 significant digits, and the same double when read back.
std::string frame_time_text(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%#.12g", v);
  double back = 0;
  const std::string_view s(buf);
  std::from_chars(s.data(), s.data() + s.size(), back);
  if (back != v) std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

bool finite(Vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

void check_name(const std::string& n) {
  bool ok = !n.empty() && n.front() != ' ' && n.back() != ' ' && n.find("  ") == std::string::npos;
  for (char c : n) ok = ok && c != '\n' && c != '\r' && c != '\t' && c != '{' && c != '}';
  if (!ok) throw evo::UsageError("write_bvh: joint name '" + n + "' cannot be written as BVH");
}

Quat qmul(const Quat& a, const Quat& b) {
  return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
          a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}
Quat conj(const Quat& q) { return {q.w, -q.x, -q.y, -q.z}; }
Vec3 rotate(const Quat& q, Vec3 v) {
  const Quat r = qmul(qmul(q, Quat{0, v.x, v.y, v.z}), conj(q));
  return {r.x, r.y, r.z};
}

std::string indent(size_t depth) { return std::string(depth, '\t'); }

}  // namespace

std::string write_bvh(const BvhSkeleton& s) {
  const size_t n = s.joints.size();
  if (n == 0 || s.joints[0].parent != -1) throw evo::UsageError("write_bvh: joint 0 must be the root");
  if (s.frames < 0 || s.motion.size() != static_cast<size_t>(s.frames) * static_cast<size_t>(s.channel_count()))
    throw evo::UsageError("write_bvh: motion must hold frames * channel_count() values");
  if (!(std::isfinite(s.frame_time) && s.frame_time > 0)) throw evo::UsageError("write_bvh: Frame Time must be positive and finite");
  for (double v : s.motion)
    if (!std::isfinite(v)) throw evo::UsageError("write_bvh: non-finite motion value");
  std::string out = "HIERARCHY\n";
  std::vector<int> stack;  // open joints, innermost last
  auto close = [&]() {
    const BvhJoint& j = s.joints[static_cast<size_t>(stack.back())];
    const size_t d = stack.size();
    if (j.has_end_site) {
      out += indent(d) + "End Site\n" + indent(d) + "{\n" + indent(d + 1) + "OFFSET ";
      append_number(out, j.end_site.x);
      out += ' ';
      append_number(out, j.end_site.y);
      out += ' ';
      append_number(out, j.end_site.z);
      out += '\n' + indent(d) + "}\n";
    }
    stack.pop_back();
    out += indent(stack.size()) + "}\n";
  };
  for (size_t i = 0; i < n; ++i) {
    const BvhJoint& j = s.joints[i];
    if (i > 0) {
      while (!stack.empty() && stack.back() != j.parent) close();
      if (stack.empty()) throw evo::UsageError("write_bvh: joints are not in depth-first order with parents first");
    }
    check_name(j.name);
    if (!finite(j.offset) || (j.has_end_site && !finite(j.end_site)))
      throw evo::UsageError("write_bvh: non-finite offset in joint '" + j.name + "'");
    const size_t d = stack.size();
    out += indent(d) + (i == 0 ? "ROOT " : "JOINT ") + j.name + "\n" + indent(d) + "{\n";
    out += indent(d + 1) + "OFFSET ";
    append_number(out, j.offset.x);
    out += ' ';
    append_number(out, j.offset.y);
    out += ' ';
    append_number(out, j.offset.z);
    out += '\n' + indent(d + 1) + "CHANNELS " + std::to_string(j.channels.size());
    for (BvhChannel c : j.channels) {
      out += ' ';
      out += bvh_channel_name(c);
    }
    out += '\n';
    stack.push_back(static_cast<int>(i));
  }
  while (!stack.empty()) close();
  out += "MOTION\nFrames: " + std::to_string(s.frames) + "\nFrame Time: " + frame_time_text(s.frame_time) + "\n";
  const size_t nch = static_cast<size_t>(s.channel_count());
  for (size_t f = 0; f < static_cast<size_t>(s.frames); ++f) {
    for (size_t k = 0; k < nch; ++k) {
      if (k) out += ' ';
      append_number(out, s.motion[f * nch + k]);
    }
    out += '\n';
  }
  return out;
}

BvhWriter::BvhWriter(std::string path, BvhWriteOptions options) : path_(std::move(path)), opt_(std::move(options)) {
  if (opt_.stride < 1) throw evo::UsageError("BvhWriter: stride must be at least 1");
  if (!(std::isfinite(opt_.fps) && opt_.fps >= 0 && opt_.fps <= 10000))
    throw evo::UsageError("BvhWriter: fps must be 0 (use the stride) or a frame rate in (0, 10000]");
  if (opt_.fps > 0 && opt_.stride != 1) throw evo::UsageError("BvhWriter: give either a stride or fps, not both");
  if (!(std::isfinite(opt_.step) && opt_.step >= 0)) throw evo::UsageError("BvhWriter: step must be finite and >= 0");
  const double zero[3] = {0, 0, 0};
  (void)bvh_euler_to_quat(opt_.rotation_order, zero);  // UsageError for a bad order
}

void BvhWriter::begin_source(const CreatureDef& c) {
  // The creature was built from this hierarchy (validate(CreatureDef): joint i is body i,
  // parents first), so it is written as it was read; frame() fills its channels.
  const BvhSkeleton& src = c.source_skeleton;
  const size_t n = src.joints.size();
  if (n != c.bodies.size() || c.root != 0)
    throw evo::UsageError("BvhWriter: the creature's source skeleton must have one joint per body, the root first");
  skel_.joints = src.joints;
  scale_ = c.source_scale;
  const BodyDef& root = c.bodies[0];
  root_pivot_ = {root.source_origin.x - root.position.x, root.source_origin.y - root.position.y,
                 root.source_origin.z - root.position.z};
  for (size_t i = 0; i < n; ++i) {
    const BvhJoint& j = src.joints[i];
    const BodyDef& b = c.bodies[i];
    if (j.name != b.source_name || j.parent != b.parent || (i > 0 && (j.parent < 0 || j.parent >= static_cast<int>(i))))
      throw evo::UsageError("BvhWriter: the creature's source skeleton does not match its bodies at joint '" + j.name + "'");
    order_.push_back(static_cast<int>(i));
    parent_body_.push_back(j.parent);
    rest_.push_back(b.orientation);
    // The Euler order: the joint's rotation channels in file order, then the axes it has no
    // channel for (which stay 0).
    std::string order;
    for (BvhChannel ch : j.channels)
      if (bvh_is_rotation(ch)) order += static_cast<char>('X' + bvh_channel_axis(ch));
    for (char a : std::string("XYZ"))
      if (order.find(a) == std::string::npos) order += a;
    source_order_.push_back(order);
    // The axes written from the simulation: every rotation channel of the root (a free body);
    // a joint's actuated axes (its DOFs). The others keep their rest value, 0.
    unsigned char moved = 0;
    if (i == 0) {
      for (BvhChannel ch : j.channels)
        if (bvh_is_rotation(ch)) moved |= static_cast<unsigned char>(1u << bvh_channel_axis(ch));
    } else {
      for (const DofDef& d : c.dofs) {
        const JointDef& jd = c.joints[static_cast<size_t>(d.joint)];
        if (jd.body2 != static_cast<int>(i)) continue;
        const std::string& label = jd.axis_label[d.axis];
        if (label == "x" || label == "y" || label == "z") moved |= static_cast<unsigned char>(1u << (label[0] - 'x'));
      }
    }
    source_moved_.push_back(moved);
  }
}

void BvhWriter::frame_source(std::span<const BodyTransform> bodies) {
  const size_t n = order_.size();
  std::vector<Quat> posed(n);  // each joint's rotation since the rest pose, as the file poses it
  for (size_t i = 0; i < n; ++i) {
    const BvhJoint& j = skel_.joints[i];
    const Quat w = qmul(bodies[i].orientation, conj(rest_[i]));
    const int p = parent_body_[i];
    const Quat local = p < 0 ? w : qmul(conj(posed[static_cast<size_t>(p)]), w);
    const std::string& order = source_order_[i];
    double deg[3];
    bvh_quat_to_euler(local, order, deg);
    for (int k = 0; k < 3; ++k)
      if (!(source_moved_[i] & (1u << (order[static_cast<size_t>(k)] - 'X')))) deg[k] = 0.0;
    const Quat kept = bvh_euler_to_quat(order, deg);
    posed[i] = p < 0 ? kept : qmul(posed[static_cast<size_t>(p)], kept);
    // The root joint's position: the root body's centre plus its rest offset to the joint, turned.
    Vec3 root_at{};
    if (p < 0) {
      const Vec3 r = rotate(w, root_pivot_);
      root_at = {(bodies[i].position.x + r.x) / scale_, (bodies[i].position.y + r.y) / scale_,
                 (bodies[i].position.z + r.z) / scale_};
    }
    for (BvhChannel ch : j.channels) {
      const int a = bvh_channel_axis(ch);
      if (bvh_is_rotation(ch)) {
        skel_.motion.push_back(deg[order.find(static_cast<char>('X' + a))] + 0.0);  // + 0.0: no "-0"
      } else {
        // The root's position in file units; another joint's position channel keeps its
        // OFFSET (its rest value).
        const Vec3& v = p < 0 ? root_at : j.offset;
        skel_.motion.push_back((a == 0 ? v.x : a == 1 ? v.y : v.z) + 0.0);
      }
    }
  }
}

void BvhWriter::begin(const CreatureDef& c, const SceneDef& /*scene*/) {
  const int nb = static_cast<int>(c.bodies.size());
  if (nb == 0 || c.root < 0 || c.root >= nb || c.bodies[static_cast<size_t>(c.root)].parent != -1)
    throw evo::UsageError("BvhWriter: the creature's root body must exist and have no parent");
  skel_ = BvhSkeleton{};
  text_.clear();
  order_.clear();
  parent_body_.clear();
  rest_.clear();
  source_order_.clear();
  source_moved_.clear();
  step_length_ = opt_.step;
  last_step_ = -1;
  source_ = !c.source_skeleton.joints.empty();
  if (source_) {
    begin_source(c);
    begun_ = true;
    return;
  }
  std::vector<BvhChannel> rot;
  for (char a : opt_.rotation_order)
    rot.push_back(a == 'X' || a == 'x' ? BvhChannel::Xrotation : a == 'Y' || a == 'y' ? BvhChannel::Yrotation : BvhChannel::Zrotation);
  // Anchors: the root's centre, else the joint that attaches the body to its parent.
  std::vector<Vec3> anchor(static_cast<size_t>(nb));
  std::vector<std::vector<int>> kids(static_cast<size_t>(nb));
  for (int i = 0; i < nb; ++i) {
    const BodyDef& b = c.bodies[static_cast<size_t>(i)];
    anchor[static_cast<size_t>(i)] = b.position;
    rest_.push_back(b.orientation);
    if (i == c.root) continue;
    if (b.parent < 0 || b.parent >= nb)
      throw evo::UsageError("BvhWriter: body '" + b.name + "' has no parent but is not the root");
    kids[static_cast<size_t>(b.parent)].push_back(i);
    for (const JointDef& j : c.joints)
      if (j.body2 == i && j.body1 == b.parent) {
        anchor[static_cast<size_t>(i)] = j.anchor;
        break;
      }
  }
  // Depth-first from the root, children in body order (explicit stack).
  std::vector<std::pair<int, int>> stack{{c.root, -1}};  // (body, parent BVH joint)
  std::vector<int> joint_of(static_cast<size_t>(nb), -1);
  while (!stack.empty()) {
    const auto [b, pj] = stack.back();
    stack.pop_back();
    const BodyDef& bd = c.bodies[static_cast<size_t>(b)];
    BvhJoint j;
    j.name = bd.name;
    j.parent = pj;
    if (pj < 0) {
      j.offset = {0, 0, 0};
      j.channels = {BvhChannel::Xposition, BvhChannel::Yposition, BvhChannel::Zposition};
    } else {
      const Vec3 a = anchor[static_cast<size_t>(b)], p = anchor[static_cast<size_t>(order_[static_cast<size_t>(pj)])];
      j.offset = {a.x - p.x, a.y - p.y, a.z - p.z};
    }
    j.channels.insert(j.channels.end(), rot.begin(), rot.end());
    const std::vector<int>& ch = kids[static_cast<size_t>(b)];
    if (pj < 0 && ch.size() > 1) {
      // A root whose children's anchors average to its own centre (the Sims creature's
      // shoulders at +-0.6 m) gets an End Site at the top of its box: importers that draw a
      // joint's bone towards the mean of its children (Blender) would otherwise make it
      // zero-length and warn.
      Vec3 mean{0, 0, 0};
      for (int k : ch) {
        const Vec3 a = anchor[static_cast<size_t>(k)], r = anchor[static_cast<size_t>(b)];
        mean = {mean.x + (a.x - r.x) / ch.size(), mean.y + (a.y - r.y) / ch.size(), mean.z + (a.z - r.z) / ch.size()};
      }
      if (std::sqrt(mean.x * mean.x + mean.y * mean.y + mean.z * mean.z) < 1e-3) {
        j.has_end_site = true;
        j.end_site = rotate(bd.orientation, {0, bd.size.y / 2, 0});
      }
    }
    if (ch.empty()) {
      // End Site at the box's far end: the anchor mirrored through the centre.
      const Vec3 a = anchor[static_cast<size_t>(b)];
      Vec3 e{2 * (bd.position.x - a.x), 2 * (bd.position.y - a.y), 2 * (bd.position.z - a.z)};
      if (bd.has_tip) e = {bd.tip.x - a.x, bd.tip.y - a.y, bd.tip.z - a.z};  // a flat foot's End Site
      else if (std::sqrt(e.x * e.x + e.y * e.y + e.z * e.z) < 1e-12) e = rotate(bd.orientation, {0, bd.size.y / 2, 0});
      j.has_end_site = true;
      j.end_site = e;
    }
    const int idx = static_cast<int>(skel_.joints.size());
    skel_.joints.push_back(std::move(j));
    order_.push_back(b);
    parent_body_.push_back(pj < 0 ? -1 : order_[static_cast<size_t>(pj)]);
    joint_of[static_cast<size_t>(b)] = idx;
    for (auto it = ch.rbegin(); it != ch.rend(); ++it) {
      if (joint_of[static_cast<size_t>(*it)] >= 0 || static_cast<int>(skel_.joints.size()) > nb)
        throw evo::UsageError("BvhWriter: the creature's bodies do not form a tree");
      stack.push_back({*it, idx});
    }
  }
  if (static_cast<int>(skel_.joints.size()) != nb)
    throw evo::UsageError("BvhWriter: some bodies are not connected to the root");
  begun_ = true;
}

void BvhWriter::frame(int step, double time, std::span<const BodyTransform> bodies) {
  if (!begun_) throw evo::UsageError("BvhWriter: frame() before begin()");
  if (bodies.size() != rest_.size()) throw evo::UsageError("BvhWriter: frame has the wrong number of bodies");
  if (step <= last_step_) throw evo::UsageError("BvhWriter: frame steps must increase");
  last_step_ = step;
  if (step > 0 && step_length_ == 0.0 && std::isfinite(time) && time > 0) step_length_ = time / step;
  for (size_t i = 0; i < bodies.size(); ++i) {
    const Quat& q = bodies[i].orientation;
    if (!finite(bodies[i].position) || !std::isfinite(q.w) || !std::isfinite(q.x) || !std::isfinite(q.y) ||
        !std::isfinite(q.z) || !(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z > 0))
      throw std::runtime_error("BVH export: non-finite pose of body " + std::to_string(i) + " at step " +
                               std::to_string(step) + "; no file written");
  }
  if (step % opt_.stride != 0) return;
  const size_t row = skel_.motion.size();
  if (source_) frame_source(bodies);
  for (size_t k = 0; k < (source_ ? 0 : order_.size()); ++k) {
    const int b = order_[k];
    const BodyTransform& t = bodies[static_cast<size_t>(b)];
    const Quat w = qmul(t.orientation, conj(rest_[static_cast<size_t>(b)]));
    Quat local = w;
    if (parent_body_[k] >= 0) {
      const int p = parent_body_[k];
      local = qmul(conj(qmul(bodies[static_cast<size_t>(p)].orientation, conj(rest_[static_cast<size_t>(p)]))), w);
    } else {
      skel_.motion.push_back(t.position.x);
      skel_.motion.push_back(t.position.y);
      skel_.motion.push_back(t.position.z);
    }
    double deg[3];
    bvh_quat_to_euler(local, opt_.rotation_order, deg);
    skel_.motion.insert(skel_.motion.end(), deg, deg + 3);
  }
  for (size_t i = row; i < skel_.motion.size(); ++i)
    if (!std::isfinite(skel_.motion[i])) {
      skel_.motion.resize(row);
      throw std::runtime_error("BVH export: non-finite pose at step " + std::to_string(step) + "; no file written");
    }
  ++skel_.frames;
}

void BvhWriter::end(const RunRecord& /*record*/) {
  if (!begun_) throw evo::UsageError("BvhWriter: end() before begin()");
  const double step = step_length_ > 0 ? step_length_ : WorldDef{}.step;
  skel_.frame_time = step * opt_.stride;
  if (opt_.fps > 0 && skel_.frames > 0) {
    // Every step was recorded (stride 1): keep, for frame k, the step nearest to k / fps.
    const size_t width = skel_.motion.size() / static_cast<size_t>(skel_.frames);
    const int last = skel_.frames - 1;
    const int frames = static_cast<int>(std::floor(last * step * opt_.fps + 1e-9)) + 1;
    std::vector<double> motion;
    motion.reserve(static_cast<size_t>(frames) * width);
    for (int k = 0; k < frames; ++k) {
      const int f = std::min(last, static_cast<int>(std::lround(k / opt_.fps / step)));
      const auto row = skel_.motion.begin() + static_cast<std::ptrdiff_t>(static_cast<size_t>(f) * width);
      motion.insert(motion.end(), row, row + static_cast<std::ptrdiff_t>(width));
    }
    skel_.motion = std::move(motion);
    skel_.frames = frames;
    skel_.frame_time = 1.0 / opt_.fps;
  }
  if (!std::isfinite(skel_.frame_time) || !(skel_.frame_time > 0))
    throw std::runtime_error("BVH export: non-finite frame time; no file written");
  text_ = write_bvh(skel_);
  if (!path_.empty()) evo::write_file_atomic(path_, text_);
}

RunRecord export_bvh(const TaskDef& task, const evo::Controller& controller, const std::string& path,
                     const BvhWriteOptions& options) {
  BvhWriteOptions o = options;
  if (o.step == 0.0) o.step = task.world.step;
  BvhWriter w(path, o);
  return run_episode(task, controller, &w);
}

}  // namespace evo::sim
