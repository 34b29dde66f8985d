// Creatures from BVH skeletons: a box per segment, a hinge or universal joint per
// non-root joint on its rotation channels, limits from the sidecar. Rules: docs/sim.md.
// Folding joints and the glob patterns that name them: sim/bvh_fold.cpp; the segment classes
// (de Leva's table): sim/bvh_segments.cpp.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <numbers>
#include <set>
#include <string>

#include "sim/binding.hpp"
#include "sim/bvh_geometry.hpp"
#include "sim/sim.hpp"

namespace evo::sim {

namespace {

using namespace detail::bvh_geometry;

constexpr double kPi = std::numbers::pi;
/// A ball joint's middle stops lie within +-this (radians; 89.4 degrees), inside (-pi/2, pi/2).
constexpr double kBallMiddleLimit = 1.56;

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


/// Throws UsageError unless the skeleton has joints, in file order with parents first, and the
/// options are in range.
void check_input(const BvhSkeleton& skel, const BvhCreatureOptions& opt) {
  const int n = static_cast<int>(skel.joints.size());
  if (n == 0) throw evo::UsageError("bvh_to_creature: the skeleton has no joints");
  if (!(std::isfinite(opt.scale) && opt.scale >= 0.0) || !(std::isfinite(opt.thickness_ratio) && opt.thickness_ratio > 0) ||
      !(std::isfinite(opt.min_thickness) && opt.min_thickness > 0) || !(std::isfinite(opt.density) && opt.density > 0) ||
      !std::isfinite(opt.lift) || !(std::isfinite(opt.foot_tolerance) && opt.foot_tolerance >= 0) ||
      !(std::isfinite(opt.foot_width_ratio) && opt.foot_width_ratio > 0) ||
      !(std::isfinite(opt.heel_ratio) && opt.heel_ratio >= 0) || !(std::isfinite(opt.strength) && opt.strength >= 0))
    throw evo::UsageError(
        "bvh_to_creature: options must be finite, scale >= 0, thickness, density and foot width positive, "
        "foot tolerance, heel ratio and strength >= 0");
  if (opt.mass_rule != BvhMassRule::Volume && opt.mass_rule != BvhMassRule::DeLeva)
    throw evo::UsageError("bvh_to_creature: unknown mass rule");
  if (opt.torque_rule != BvhTorqueRule::Load && opt.torque_rule != BvhTorqueRule::PerKg)
    throw evo::UsageError("bvh_to_creature: unknown torque rule");
  if (!(std::isfinite(opt.body_mass) && opt.body_mass >= 0 && opt.body_mass <= 1e6))
    throw evo::UsageError("bvh_to_creature: body mass must be in [0, 1e6] kg (0: the volume rule's total)");
  if (opt.body_mass > 0 && opt.mass_rule == BvhMassRule::Volume)
    throw evo::UsageError("bvh_to_creature: a body mass is given only with the de Leva mass rule");
  for (int i = 1; i < n; ++i)
    if (skel.joints[static_cast<size_t>(i)].parent < 0 || skel.joints[static_cast<size_t>(i)].parent >= i)
      throw evo::UsageError("bvh_to_creature: joints must be in file order with parents first");
}

/// The rest pose in metres: every joint's position (the root at the origin), the scale from
/// file units, the lowest point's height and the figure's height.
struct RestPose {
  std::vector<Vec3> at;  ///< joint positions, by joint index
  double scale;          ///< metres per file unit
  double y_low;          ///< the height of the lowest joint or end site
  double height;         ///< from the lowest to the highest joint or end site
};

/// The rest pose of `skel`, scaled by opt.scale (0: 0.01 when the figure is taller than 10
/// file units, else 1).
RestPose rest_pose(const BvhSkeleton& skel, const BvhCreatureOptions& opt) {
  const int n = static_cast<int>(skel.joints.size());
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
  const double y_low = ymin * scale, figure_height = (ymax - ymin) * scale;
  return {std::move(P), scale, y_low, figure_height};
}

/// Throws ParseError unless every limits entry names a non-root joint and only axes it has
/// rotation channels for.
void check_limits(const BvhSkeleton& skel, const JointLimits& limits) {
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
}

/// The index of the non-root joint `name` the sidecar names at (line, column) as `what`;
/// throws ParseError otherwise.
int named_joint(const BvhSkeleton& skel, const JointLimits& limits, const std::string& name, int line, int column,
                const char* what) {
  const int idx = skel.joint_index(name);
  if (idx < 0) throw evo::ParseError(limits.file, line, column, "no joint '" + name + "' in the BVH");
  if (idx == 0)
    throw evo::ParseError(limits.file, line, column, "'" + name + "' is the ROOT, which cannot be " + what);
  return idx;
}

/// The sidecar's motor strength (FMax) of each joint, -1 where it gives none.
std::vector<double> strength_overrides(const BvhSkeleton& skel, const JointLimits& limits) {
  const int n = static_cast<int>(skel.joints.size());
  std::vector<double> strength_override(static_cast<size_t>(n), -1.0);
  for (const JointLimits::Strength& st : limits.strengths)
    strength_override[static_cast<size_t>(named_joint(skel, limits, st.name, st.line, st.column, "given a strength"))] =
        st.fmax;
  return strength_override;
}

/// The segment ends of every body, relative to its joint (metres): its children's offsets,
/// then its end site.
std::vector<std::vector<Vec3>> segment_ends(const BvhSkeleton& skel, double scale) {
  const int n = static_cast<int>(skel.joints.size());
  std::vector<std::vector<Vec3>> ends(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    const BvhJoint& j = skel.joints[static_cast<size_t>(i)];
    for (int k : skel.children(i)) ends[static_cast<size_t>(i)].push_back(mul(skel.joints[static_cast<size_t>(k)].offset, scale));
    if (j.has_end_site) ends[static_cast<size_t>(i)].push_back(mul(j.end_site, scale));
  }
  return ends;
}

/// Which bodies are feet (1) or not (0): named in the sidecar, else the segments whose joint
/// and lowest end are both near the rest pose's lowest point (docs/bvh.md, "Feet").
std::vector<unsigned char> find_feet(const BvhSkeleton& skel, const JointLimits& limits,
                                     const std::vector<std::vector<Vec3>>& ends, const RestPose& pose,
                                     const BvhCreatureOptions& opt) {
  const int n = static_cast<int>(skel.joints.size());
  const std::vector<Vec3>& P = pose.at;
  const double y_low = pose.y_low, figure_height = pose.height;
  std::vector<unsigned char> foot(static_cast<size_t>(n), 0);
  if (limits.has_feet) {
    for (const std::string& f : limits.feet)
      foot[static_cast<size_t>(named_joint(skel, limits, f, limits.feet_line, limits.feet_column, "a foot"))] = 1;
  } else {
    const double tol = opt.foot_tolerance * figure_height;
    for (int i = 1; i < n; ++i) {
      const std::vector<Vec3>& e = ends[static_cast<size_t>(i)];
      if (e.empty()) continue;
      // A zero-length segment (every end at its joint) has nothing to stand on.
      Vec3 mean{};
      for (Vec3 t : e) mean = add(mean, t);
      if (norm(mul(mean, 1.0 / static_cast<double>(e.size()))) < opt.min_thickness) continue;
      double lowest_end = INFINITY;
      for (Vec3 t : e) lowest_end = std::min(lowest_end, P[static_cast<size_t>(i)].y + t.y);
      if (P[static_cast<size_t>(i)].y - y_low <= tol && lowest_end - y_low <= tol) foot[static_cast<size_t>(i)] = 1;
    }
  }
  return foot;
}

/// The box of body i, the segment joint i moves (`targets`: its segment ends).
BodyDef segment_body(const BvhSkeleton& skel, int i, const RestPose& pose, const std::vector<Vec3>& targets,
                     const std::vector<unsigned char>& foot, const BvhCreatureOptions& opt) {
  const std::vector<Vec3>& P = pose.at;
  const double scale = pose.scale, y_low = pose.y_low;
  const double ratio = opt.thickness_ratio, tmin = opt.min_thickness;
  const BvhJoint& j = skel.joints[static_cast<size_t>(i)];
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
  // Several ends are spread (an axis-aligned box around them all) unless they agree: their
  // mean is at least half their mean length and every end lies within the box's
  // half-thickness of the line to the mean (Chest2's collars and neck, which share one offset).
  bool agree = targets.size() > 1 && norm(mean) >= 0.5 * mean_len;
  if (agree) {
    const Vec3 d = mul(mean, 1.0 / norm(mean));
    const double half = 0.5 * std::max(tmin, ratio * norm(mean));
    for (Vec3 t : targets) agree = agree && norm(sub(t, mul(d, dot(t, d)))) <= half;
  }
  const bool spread = i == 0 || (targets.size() > 1 && !agree);
  if (foot[static_cast<size_t>(i)]) {
    // A flat box on the ground: from the lowest point of the rest pose up to the joint,
    // along the horizontal direction of the (mean) segment, reaching heel_ratio of its
    // length behind the joint when the parent is not a foot itself (the heel).
    const Vec3 dh{mean.x, 0.0, mean.z};
    const double len = norm(dh);
    const double heel = foot[static_cast<size_t>(j.parent)] ? 0.0 : opt.heel_ratio * len;
    const double length = std::max(tmin, len + heel);
    const double height = std::max(tmin, at.y - y_low);
    const double width = std::max(tmin, opt.foot_width_ratio * length);
    const Vec3 dir = len > 1e-12 ? mul(dh, 1.0 / len) : Vec3{0, 0, 1};
    b.size = {width, height, length};
    const Vec3 mid = add(at, mul(dir, (len - heel) / 2));
    b.position = {mid.x, y_low + height / 2, mid.z};
    // Yaw about Y taking the box's Z axis to dir (X = Y x Z).
    b.orientation = matrix_quat(cross(Vec3{0, 1, 0}, dir), Vec3{0, 1, 0}, dir);
    if (j.has_end_site) {
      b.has_tip = true;
      b.tip = add(at, mul(j.end_site, scale));
    }
  } else if (targets.empty()) {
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
  return b;
}

/// Appends the joint of non-root joint i of `skel` and its DOFs (its free rotation channels,
/// at most two) to `c`.
void add_joint(CreatureDef& c, const BvhSkeleton& skel, const JointLimits& limits, int i, const RestPose& pose,
               bool ball_joints) {
  const std::vector<Vec3>& P = pose.at;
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
  JointDef jd;
  jd.name = creature_name(bj.name);
  jd.body1 = bj.parent;
  jd.body2 = i;
  jd.anchor = P[static_cast<size_t>(i)];
  if (ball_joints && free.size() == 3) {
    // A ball joint in Euler mode on the three channels in file order: axis 0 (on the parent)
    // against the first channel's axis, axis 2 (on the child) against the last, so that
    // their ODE angles are the BVH angles; the middle axis is ODE's axis 2 x axis 0, which is
    // against the middle channel's axis for the orders XZY, YXZ, ZYX and along it for XYZ,
    // YZX, ZXY: there the middle DOF reads minus the BVH angle and its stops are the range
    // negated. The middle stops are cut to (-kBallMiddleLimit, kBallMiddleLimit), inside
    // the Euler angles' domain (docs/bvh.md, "Ball joints").
    jd.type = JointType::Ball;
    jd.axis[0] = neg_axis(free[0].axis);
    jd.axis[2] = neg_axis(free[2].axis);
    jd.axis[1] = cross(jd.axis[2], jd.axis[0]);
    jd.axis[1] = {jd.axis[1].x + 0.0, jd.axis[1].y + 0.0, jd.axis[1].z + 0.0};  // no negative zeros
    const double sign = -dot(jd.axis[1], {free[1].axis == 0 ? 1.0 : 0.0, free[1].axis == 1 ? 1.0 : 0.0,
                                          free[1].axis == 2 ? 1.0 : 0.0});
    for (int k = 0; k < 3; ++k) {
      const Free& f = free[static_cast<size_t>(k)];
      jd.axis_label[k] = kAxisName[f.axis];
      double lo = f.lo * kPi / 180.0, hi = f.hi * kPi / 180.0;
      if (k == 1) {
        if (sign < 0) std::swap(lo, hi), lo = -lo, hi = -hi;
        lo = std::max(lo, -kBallMiddleLimit), hi = std::min(hi, kBallMiddleLimit);
        if (!(hi - lo > 2 * c.stop_margin))
          throw evo::UsageError("bvh_to_creature: joint '" + bj.name + "': the middle channel (" +
                                std::string(1, static_cast<char>('X' + f.axis)) +
                                "rotation) of a ball joint needs a range overlapping (-89.4, 89.4) degrees");
      }
      jd.lo[k] = lo;
      jd.hi[k] = hi;
    }
    const int ji = static_cast<int>(c.joints.size());
    c.joints.push_back(jd);
    for (int k = 0; k < 3; ++k) c.dofs.push_back({jd.name + "-" + kAxisName[free[static_cast<size_t>(k)].axis], ji, k});
    return;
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

/// Sets every joint's motor strength: strength x the largest gravity torque it can carry: the
/// subtree it moves at full reach (|its centre of mass - anchor|), or, when that subtree holds
/// a foot, also the rest of the figure balanced on that foot (docs/bvh.md, "Motor strength");
/// the sidecar's strength where it gives one.
void set_motor_strength(CreatureDef& c, const std::vector<unsigned char>& foot,
                        const std::vector<double>& strength_override, const std::vector<SegmentClass>& cls,
                        const BvhCreatureOptions& opt) {
  constexpr double kG = 9.81;  // WorldDef's default gravity
  const size_t nb = c.bodies.size();
  std::vector<double> mass(nb);
  double total = 0;
  Vec3 moment_all{};
  for (size_t b = 0; b < nb; ++b) {
    const BodyDef& bd = c.bodies[b];
    mass[b] = bd.mass > 0 ? bd.mass : bd.density * bd.size.x * bd.size.y * bd.size.z;
    total += mass[b];
    moment_all = add(moment_all, mul(bd.position, mass[b]));
  }
  for (JointDef& jd : c.joints) {
    const int child = jd.body2;
    double m_sub = 0;
    Vec3 moment{};
    bool has_foot = false;
    for (size_t b = 0; b < nb; ++b) {
      int a = static_cast<int>(b);
      while (a >= 0 && a != child) a = c.bodies[static_cast<size_t>(a)].parent;
      if (a != child) continue;
      m_sub += mass[b];
      moment = add(moment, mul(c.bodies[b].position, mass[b]));
      has_foot = has_foot || foot[b];
    }
    double load = m_sub > 0 ? m_sub * norm(sub(mul(moment, 1.0 / m_sub), jd.anchor)) : 0.0;
    const double m_rest = total - m_sub;
    if (has_foot && m_rest > 0)
      load = std::max(load, m_rest * norm(sub(mul(sub(moment_all, moment), 1.0 / m_rest), jd.anchor)));
    const double rule =
        opt.torque_rule == BvhTorqueRule::PerKg
            ? opt.strength * (kSegmentClassTable[static_cast<size_t>(cls[static_cast<size_t>(child)])].deepmimic_torque /
                              kDeepMimicBodyMass) * total
            : opt.strength * kG * load;
    const double override_fmax = strength_override[static_cast<size_t>(child)];
    const double f = override_fmax >= 0 ? override_fmax : std::min(1e6, rule);
    jd.fmax[0] = jd.fmax[1] = f;
    if (jd.type == JointType::Ball) jd.fmax[2] = f;
  }
}

/// Sets every body's mass by de Leva's fractions (BvhCreatureOptions::mass_rule): each
/// connected run of one mass class (the clavicles count as trunk) takes its class's
/// percentage, the percentages scaled to 100 over the runs present, of the body mass (the
/// volume rule's total when opt.body_mass is 0), shared among the run's boxes by volume.
void set_de_leva_masses(CreatureDef& c, const std::vector<SegmentClass>& cls, const BvhCreatureOptions& opt) {
  const size_t nb = c.bodies.size();
  const auto mass_class = [&](size_t b) { return cls[b] == SegmentClass::Clavicle ? SegmentClass::Trunk : cls[b]; };
  double volume_total = 0;
  for (const BodyDef& b : c.bodies) volume_total += b.density * b.size.x * b.size.y * b.size.z;
  const double body_mass = opt.body_mass > 0 ? opt.body_mass : volume_total;
  // Runs: a body starts one unless its parent is of its mass class (parents come first).
  std::vector<size_t> run(nb);
  std::vector<double> run_volume, run_percent;
  for (size_t b = 0; b < nb; ++b) {
    const int p = c.bodies[b].parent;
    if (p >= 0 && mass_class(static_cast<size_t>(p)) == mass_class(b)) {
      run[b] = run[static_cast<size_t>(p)];
    } else {
      run[b] = run_volume.size();
      run_volume.push_back(0.0);
      run_percent.push_back(kSegmentClassTable[static_cast<size_t>(mass_class(b))].mass_percent);
    }
    run_volume[run[b]] += c.bodies[b].size.x * c.bodies[b].size.y * c.bodies[b].size.z;
  }
  double percent_total = 0;
  for (double p : run_percent) percent_total += p;
  for (size_t b = 0; b < nb; ++b) {
    const BodyDef& bd = c.bodies[b];
    const double share = bd.size.x * bd.size.y * bd.size.z / run_volume[run[b]];
    c.bodies[b].mass = body_mass * run_percent[run[b]] / percent_total * share;
  }
}

/// Moves the figure so that its lowest box corner is at y = lift (the root joint stays above
/// the origin).
void place_on_ground(CreatureDef& c, double lift) {
  double lowest = INFINITY;
  for (const BodyDef& b : c.bodies) lowest = std::min(lowest, detail::lowest_corner(b, b.position, b.orientation));
  const Vec3 shift{0, lift - lowest, 0};
  for (BodyDef& b : c.bodies) {
    b.position = add(b.position, shift);
    b.source_origin = add(b.source_origin, shift);
    if (b.has_tip) b.tip = add(b.tip, shift);
  }
  for (JointDef& j : c.joints) j.anchor = add(j.anchor, shift);
}

}  // namespace

CreatureDef bvh_to_creature(const BvhSkeleton& skel, const JointLimits& limits, const BvhCreatureOptions& opt) {
  check_input(skel, opt);
  const int n = static_cast<int>(skel.joints.size());
  const std::vector<std::string> folded = opt.fold.empty() ? std::vector<std::string>{} : bvh_fold_matches(skel, opt.fold);
  const RestPose pose = rest_pose(skel, opt);
  check_limits(skel, limits);
  const std::vector<double> strength_override = strength_overrides(skel, limits);
  const std::vector<std::vector<Vec3>> ends = segment_ends(skel, pose.scale);
  const std::vector<unsigned char> foot = find_feet(skel, limits, ends, pose, opt);

  CreatureDef c;
  c.name = opt.name;
  c.root = 0;
  c.stop_fudge = 0.1;  // a rest pose at a stop (straight knees) must not jump (docs/bvh.md)
  c.motor_gain = 20.0; // evomotion's tuned gain (docs/tuning.md); at 10 a standing figure sways over
  for (int i = 0; i < n; ++i)
    c.bodies.push_back(segment_body(skel, i, pose, ends[static_cast<size_t>(i)], foot, opt));
  for (int i = 1; i < n; ++i) add_joint(c, skel, limits, i, pose, opt.ball_joints);
  const std::vector<SegmentClass> cls = bvh_segment_classes(skel);
  if (opt.mass_rule == BvhMassRule::DeLeva) set_de_leva_masses(c, cls, opt);
  set_motor_strength(c, foot, strength_override, cls, opt);
  std::vector<unsigned char> foot_kept = foot;
  if (!folded.empty()) {
    std::vector<unsigned char> mark(static_cast<size_t>(n), 0);
    for (const std::string& f : folded) mark[static_cast<size_t>(skel.joint_index(f))] = 1;
    detail::fold_bodies(c, mark, foot_kept);
  }
  for (size_t b = 0; b < c.bodies.size(); ++b)
    if (foot_kept[b]) c.feet.push_back(static_cast<int>(b));
  place_on_ground(c, opt.lift);
  // The hierarchy as read (without the folded joints), for BvhWriter to write the figure in
  // the file's own skeleton.
  if (folded.empty()) {
    c.source_skeleton.joints = skel.joints;
  } else {
    BvhSkeleton hierarchy;
    hierarchy.joints = skel.joints;
    c.source_skeleton.joints = fold_bvh_skeleton(hierarchy, folded, "bvh_to_creature").joints;
    c.folded_joints = folded;
  }
  c.source_scale = pose.scale;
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
