// Creatures from BVH skeletons: a box per segment, a hinge or universal joint per
// non-root joint on its rotation channels, limits from the sidecar. Rules: docs/sim.md.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <set>
#include <string>

#include "sim/sim.hpp"

namespace evo::sim {

namespace {

constexpr double kPi = std::numbers::pi;

Vec3 add(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
Vec3 sub(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Vec3 mul(Vec3 a, double s) { return {a.x * s, a.y * s, a.z * s}; }
double dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
double norm(Vec3 a) { return std::sqrt(dot(a, a)); }
Vec3 cross(Vec3 a, Vec3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
// Minus the unit vector of axis a (0 x, 1 y, 2 z), without negative zeros.
Vec3 neg_axis(int a) { return {a == 0 ? -1.0 : 0.0, a == 1 ? -1.0 : 0.0, a == 2 ? -1.0 : 0.0}; }

// Rotation matrix with columns (X, Y, Z) to a unit quaternion (Shepperd's method).
Quat matrix_quat(Vec3 X, Vec3 Y, Vec3 Z) {
  const double m00 = X.x, m10 = X.y, m20 = X.z, m01 = Y.x, m11 = Y.y, m21 = Y.z, m02 = Z.x, m12 = Z.y, m22 = Z.z;
  const double tr = m00 + m11 + m22;
  Quat q;
  if (tr > 0) {
    const double s = std::sqrt(tr + 1.0) * 2;
    q = {0.25 * s, (m21 - m12) / s, (m02 - m20) / s, (m10 - m01) / s};
  } else if (m00 > m11 && m00 > m22) {
    const double s = std::sqrt(1.0 + m00 - m11 - m22) * 2;
    q = {(m21 - m12) / s, 0.25 * s, (m01 + m10) / s, (m02 + m20) / s};
  } else if (m11 > m22) {
    const double s = std::sqrt(1.0 + m11 - m00 - m22) * 2;
    q = {(m02 - m20) / s, (m01 + m10) / s, 0.25 * s, (m12 + m21) / s};
  } else {
    const double s = std::sqrt(1.0 + m22 - m00 - m11) * 2;
    q = {(m10 - m01) / s, (m02 + m20) / s, (m12 + m21) / s, 0.25 * s};
  }
  const double n = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  if (q.w < 0) return {-q.w / n, -q.x / n, -q.y / n, -q.z / n};
  return {q.w / n, q.x / n, q.y / n, q.z / n};
}

// The orientation whose Y axis is `d` (unit) and whose X axis is world X made
// perpendicular to d (world Z if d is nearly along X).
Quat along(Vec3 d) {
  Vec3 ref = std::fabs(d.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 0, 1};
  Vec3 X = sub(ref, mul(d, dot(ref, d)));
  X = mul(X, 1.0 / norm(X));
  Vec3 Z = cross(X, d);
  return matrix_quat(X, d, Z);
}

Vec3 rotate(const Quat& q, Vec3 v) {
  const Vec3 u{q.x, q.y, q.z};
  const Vec3 t = mul(cross(u, v), 2.0);
  return add(add(v, mul(t, q.w)), cross(u, t));
}

// Creature names: lower case; whitespace, parentheses, ';' and '"' become '_'.
std::string creature_name(const std::string& bvh) {
  std::string s;
  for (char c : bvh) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (std::isspace(u) || c == '(' || c == ')' || c == ';' || c == '"') s += '_';
    else s += static_cast<char>(std::tolower(u));
  }
  return s;
}

const char* kAxisName[3] = {"x", "y", "z"};

}  // namespace

CreatureDef bvh_to_creature(const BvhSkeleton& skel, const JointLimits& limits, const BvhCreatureOptions& opt) {
  const int n = static_cast<int>(skel.joints.size());
  if (n == 0) throw evo::UsageError("bvh_to_creature: the skeleton has no joints");
  if (!(std::isfinite(opt.scale) && opt.scale >= 0.0) || !(std::isfinite(opt.thickness_ratio) && opt.thickness_ratio > 0) ||
      !(std::isfinite(opt.min_thickness) && opt.min_thickness > 0) || !(std::isfinite(opt.density) && opt.density > 0) ||
      !std::isfinite(opt.lift))
    throw evo::UsageError("bvh_to_creature: options must be finite, scale >= 0 and thickness and density positive");
  for (int i = 1; i < n; ++i)
    if (skel.joints[static_cast<size_t>(i)].parent < 0 || skel.joints[static_cast<size_t>(i)].parent >= i)
      throw evo::UsageError("bvh_to_creature: joints must be in file order with parents first");

  // Rest positions in file units, root at the origin.
  std::vector<Vec3> P(static_cast<size_t>(n));
  for (int i = 1; i < n; ++i) {
    const BvhJoint& j = skel.joints[static_cast<size_t>(i)];
    P[static_cast<size_t>(i)] = add(P[static_cast<size_t>(j.parent)], j.offset);
  }
  double ymin = 0, ymax = 0;
  for (int i = 0; i < n; ++i) {
    const BvhJoint& j = skel.joints[static_cast<size_t>(i)];
    ymin = std::min(ymin, P[static_cast<size_t>(i)].y);
    ymax = std::max(ymax, P[static_cast<size_t>(i)].y);
    if (j.has_end_site) {
      const double y = P[static_cast<size_t>(i)].y + j.end_site.y;
      ymin = std::min(ymin, y);
      ymax = std::max(ymax, y);
    }
  }
  const double scale = opt.scale > 0 ? opt.scale : (ymax - ymin > 10.0 ? 0.01 : 1.0);
  for (Vec3& p : P) p = mul(p, scale);

  // Every limits entry must name a non-root joint and only axes it has rotation channels for.
  for (const JointLimits::Joint& lj : limits.joints) {
    const int idx = skel.joint_index(lj.name);
    if (idx < 0) throw evo::ParseError(limits.file, lj.line, lj.column, "no joint '" + lj.name + "' in the BVH");
    if (idx == 0)
      throw evo::ParseError(limits.file, lj.line, lj.column, "'" + lj.name + "' is the ROOT, which has no joint to limit");
    for (const JointLimits::Range& r : lj.ranges) {
      bool has = false;
      for (BvhChannel c : skel.joints[static_cast<size_t>(idx)].channels)
        has = has || (bvh_is_rotation(c) && bvh_channel_axis(c) == r.axis);
      if (!has)
        throw evo::ParseError(limits.file, r.line, r.column,
                              "joint '" + lj.name + "' has no " + std::string(1, static_cast<char>('X' + r.axis)) + "rotation channel");
    }
  }

  CreatureDef c;
  c.name = opt.name;
  c.root = 0;
  const double ratio = opt.thickness_ratio, tmin = opt.min_thickness;
  // Boxes: body i is the segment joint i moves.
  for (int i = 0; i < n; ++i) {
    const BvhJoint& j = skel.joints[static_cast<size_t>(i)];
    std::vector<Vec3> targets;  // segment ends relative to the joint (metres)
    for (int k : skel.children(i)) targets.push_back(mul(skel.joints[static_cast<size_t>(k)].offset, scale));
    if (j.has_end_site) targets.push_back(mul(j.end_site, scale));
    BodyDef b;
    b.name = creature_name(j.name);
    b.source_name = j.name;
    b.source_origin = P[static_cast<size_t>(i)];
    b.density = opt.density;
    b.parent = j.parent;
    const Vec3 at = P[static_cast<size_t>(i)];
    Vec3 mean{};
    double mean_len = 0;
    for (Vec3 t : targets) {
      mean = add(mean, t);
      mean_len += norm(t);
    }
    if (!targets.empty()) {
      mean = mul(mean, 1.0 / static_cast<double>(targets.size()));
      mean_len /= static_cast<double>(targets.size());
    }
    const bool spread = i == 0 || (targets.size() > 1 && norm(mean) < 0.5 * mean_len);
    if (targets.empty()) {
      b.size = {tmin, tmin, tmin};
      b.position = at;
    } else if (spread) {
      // An axis-aligned box around the joint and every segment end.
      Vec3 lo{}, hi{};
      for (Vec3 t : targets) {
        lo = {std::min(lo.x, t.x), std::min(lo.y, t.y), std::min(lo.z, t.z)};
        hi = {std::max(hi.x, t.x), std::max(hi.y, t.y), std::max(hi.z, t.z)};
      }
      const Vec3 ext = sub(hi, lo);
      const double floor = std::max(tmin, ratio * std::max({ext.x, ext.y, ext.z}));
      b.size = {std::max(ext.x, floor), std::max(ext.y, floor), std::max(ext.z, floor)};
      b.position = add(at, mul(add(lo, hi), 0.5));
    } else {
      // A box from the joint toward the (mean) segment end, its Y axis along the segment.
      const double len = norm(mean);
      if (len < tmin) {
        b.size = {tmin, tmin, tmin};
        b.position = add(at, mul(mean, 0.5));
      } else {
        const Vec3 d = mul(mean, 1.0 / len);
        const double t = std::max(tmin, ratio * len);
        b.size = {t, len, t};
        b.position = add(at, mul(mean, 0.5));
        b.orientation = along(d);
      }
    }
    c.bodies.push_back(b);
  }

  // Joints and DOFs.
  for (int i = 1; i < n; ++i) {
    const BvhJoint& bj = skel.joints[static_cast<size_t>(i)];
    const JointLimits::Joint* lj = limits.find(bj.name);
    struct Free {
      int axis;
      double lo, hi;  // degrees
      int order;      // position among the rotation channels
    };
    std::vector<Free> free;
    int first_axis = -1, order = 0;
    for (BvhChannel ch : bj.channels) {
      if (!bvh_is_rotation(ch)) continue;
      const int a = bvh_channel_axis(ch);
      if (first_axis < 0) first_axis = a;
      double lo = limits.default_lo, hi = limits.default_hi;
      if (lj) {
        lo = hi = 0;
        for (const JointLimits::Range& r : lj->ranges)
          if (r.axis == a) {
            lo = r.lo;
            hi = r.hi;
            if (hi > lo && (hi - lo) * kPi / 180.0 < 2 * c.stop_margin)
              throw evo::ParseError(limits.file, r.line, r.column,
                                    "range narrower than twice the stop margin; use (" + std::string(kAxisName[a]) +
                                        " 0 0) to lock the axis");
          }
      }
      if (hi > lo) free.push_back({a, lo, hi, order});
      ++order;
    }
    // Three free channels: keep the two widest (ties: the earlier channel), in channel order.
    if (free.size() > 2) {
      std::vector<Free> by_width = free;
      std::stable_sort(by_width.begin(), by_width.end(),
                       [](const Free& a, const Free& b) { return a.hi - a.lo > b.hi - b.lo; });
      by_width.resize(2);
      std::sort(by_width.begin(), by_width.end(), [](const Free& a, const Free& b) { return a.order < b.order; });
      free = by_width;
    }
    JointDef jd;
    jd.name = creature_name(bj.name);
    jd.body1 = bj.parent;
    jd.body2 = i;
    jd.anchor = P[static_cast<size_t>(i)];
    // ODE's angle is body1's rotation relative to body2 about the axis: the axis
    // points against the BVH channel axis so that ODE's angle is the BVH angle.
    if (free.empty()) {
      // Every channel locked: a hinge with stops +-stop_margin and no DOF (nearly rigid).
      const int a = first_axis < 0 ? 0 : first_axis;
      jd.type = JointType::Hinge;
      jd.axis[0] = neg_axis(a);
      jd.axis[1] = {0, 0, 0};
      jd.axis_label[0] = kAxisName[a];
      jd.axis_label[1] = "";
      jd.lo[0] = -c.stop_margin;
      jd.hi[0] = c.stop_margin;
      jd.lo[1] = jd.hi[1] = 0;
    } else {
      jd.type = free.size() == 1 ? JointType::Hinge : JointType::Universal;
      for (int k = 0; k < 2; ++k) {
        if (k < static_cast<int>(free.size())) {
          const Free& f = free[static_cast<size_t>(k)];
          jd.axis[k] = neg_axis(f.axis);
          jd.axis_label[k] = kAxisName[f.axis];
          jd.lo[k] = f.lo * kPi / 180.0;
          jd.hi[k] = f.hi * kPi / 180.0;
        } else {
          jd.axis[k] = {0, 0, 0};
          jd.axis_label[k] = "";
          jd.lo[k] = jd.hi[k] = 0;
        }
      }
    }
    const int ji = static_cast<int>(c.joints.size());
    c.joints.push_back(jd);
    for (size_t k = 0; k < free.size(); ++k)
      c.dofs.push_back({jd.name + "-" + kAxisName[free[k].axis], ji, static_cast<int>(k)});
  }

  // Placement: root joint above the origin, lowest box corner at y = lift.
  double lowest = INFINITY;
  for (const BodyDef& b : c.bodies)
    for (int corner = 0; corner < 8; ++corner) {
      const Vec3 h{(corner & 1 ? 0.5 : -0.5) * b.size.x, (corner & 2 ? 0.5 : -0.5) * b.size.y,
                   (corner & 4 ? 0.5 : -0.5) * b.size.z};
      lowest = std::min(lowest, add(b.position, rotate(b.orientation, h)).y);
    }
  const Vec3 shift{0, opt.lift - lowest, 0};
  for (BodyDef& b : c.bodies) {
    b.position = add(b.position, shift);
    b.source_origin = add(b.source_origin, shift);
  }
  for (JointDef& j : c.joints) j.anchor = add(j.anchor, shift);
  validate(c);
  return c;
}

CreatureDef bvh_to_creature_file(const std::string& bvh_path, const std::string& limits_path,
                                 BvhCreatureOptions options) {
  const BvhSkeleton skel = read_bvh_file(bvh_path);
  const JointLimits limits = limits_path.empty() ? JointLimits{} : read_joint_limits_file(limits_path);
  if (options.name == BvhCreatureOptions{}.name) options.name = creature_name(std::filesystem::path(bvh_path).stem().string());
  return bvh_to_creature(skel, limits, options);
}

}  // namespace evo::sim
