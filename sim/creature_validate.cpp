// Creatures: validate(CreatureDef), the one check of a creature's definition (docs/sim.md).
#include <cmath>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include "sim/binding.hpp"
#include "sim/checks.hpp"
#include "sim/sim.hpp"

namespace evo::sim {

namespace {

constexpr double kPi = std::numbers::pi;

bool finite(Vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
bool within(Vec3 v, double lim) { return finite(v) && std::fabs(v.x) <= lim && std::fabs(v.y) <= lim && std::fabs(v.z) <= lim; }
bool in(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }
double dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
double norm(Vec3 a) { return std::sqrt(dot(a, a)); }

constexpr detail::DefinitionCheck require{"CreatureDef"};

}  // namespace

namespace {

// Names appear in .gp files, checkpoints and inside S-expression sensor names: interp's one
// name rule (is_name_text).
bool good_name(const std::string& s) { return evo::is_name_text(s); }

}  // namespace

void validate(const CreatureDef& c) {
  const int nb = static_cast<int>(c.bodies.size());
  require(nb >= 1, "needs at least one body");
  require(c.joints.size() <= kMaxCreatureJoints,
          "has " + std::to_string(c.joints.size()) + " joints; evomotion simulates figures of at most " +
              std::to_string(kMaxCreatureJoints) +
              " (dWorldStep costs O(rows^3): a 400-joint chain takes seconds per step)");
  require(c.root >= 0 && c.root < nb, "root index " + std::to_string(c.root) + " out of range");
  require(in(c.motor_gain, 0.0, 1e4), "motor_gain must be in [0, 1e4]");
  require(in(c.motor_fmax, 0.0, 1e6), "motor_fmax must be in [0, 1e6]");
  require(std::isfinite(c.stop_margin) && c.stop_margin >= 0.0 && c.stop_margin < 0.5, "stop_margin must be in [0, 0.5)");
  require(in(c.stop_fudge, 0.0, 1.0), "stop_fudge must be in [0, 1]");
  require(c.motor == Motor::Velocity || c.motor == Motor::PD, "unknown motor model");
  require(in(c.pd_kp, 0.0, 1e6), "pd_kp must be in [0, 1e6]");
  require(in(c.pd_kd, 1e-6, 1e6), "pd_kd must be in [1e-6, 1e6] (the PD servo's damping is implicit: 1 / kd is its CFM)");
  std::set<std::string> names;
  for (int i = 0; i < nb; ++i) {
    const BodyDef& b = c.bodies[static_cast<size_t>(i)];
    const std::string at = "body " + std::to_string(i) + " " + evo::quoted_name(b.name) + ": ";
    require(good_name(b.name), at + "a name must be " + evo::kNameRule);
    require(names.insert(b.name).second, at + "duplicate body name");
    require(in(b.size.x, 0.01, 1000) && in(b.size.y, 0.01, 1000) && in(b.size.z, 0.01, 1000),
            at + "size must be within [0.01, 1000] on each axis");
    require(b.shape == Shape::Box || b.shape == Shape::Capsule || b.shape == Shape::Sphere, at + "unknown shape");
    if (b.shape == Shape::Capsule)
      require(b.size.x == b.size.z && b.size.y >= b.size.x,
              at + "a capsule's size must be (diameter, total length >= diameter, diameter)");
    if (b.shape == Shape::Sphere)
      require(b.size.x == b.size.y && b.size.y == b.size.z, at + "a sphere's size must be its diameter three times");
    require(in(b.density, 1e-3, 1e3), at + "density must be within [1e-3, 1e3]");
    require(b.mass == 0.0 || in(b.mass, 1e-6, 1e9), at + "mass must be 0 (density x volume) or within [1e-6, 1e9] kg");
    require(in(b.body_mass(), 1e-6, 1e9), at + "mass must be within [1e-6, 1e9]");
    require(within(b.position, 1e4), at + "position must be finite and within 1e4 of the origin");
    require(!b.has_tip || within(b.tip, 1e4), at + "tip must be finite and within 1e4 of the origin");
    const Quat& q = b.orientation;
    const double qn = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
    require(std::isfinite(qn) && std::fabs(qn - 1.0) < 1e-6, at + "orientation must be a unit quaternion");
    require(b.parent >= -1 && b.parent < nb && b.parent != i, at + "parent index out of range");
  }
  names.clear();
  const int nj = static_cast<int>(c.joints.size());
  for (int i = 0; i < nj; ++i) {
    const JointDef& j = c.joints[static_cast<size_t>(i)];
    const std::string at = "joint " + std::to_string(i) + " " + evo::quoted_name(j.name) + ": ";
    require(good_name(j.name), at + "a name must be " + evo::kNameRule);
    require(names.insert(j.name).second, at + "duplicate joint name");
    require(j.body1 >= 0 && j.body1 < nb && j.body2 >= 0 && j.body2 < nb && j.body1 != j.body2,
            at + "body indices out of range or equal");
    require(within(j.anchor, 1e4), at + "anchor must be finite and within 1e4 of the origin");
    for (int a = 0; a < j.axes(); ++a) {
      const std::string ax = at + "axis " + std::to_string(a + 1) + ": ";
      require(finite(j.axis[a]) && norm(j.axis[a]) > 1e-9, ax + "must be finite and non-zero");
      require(good_name(j.axis_label[a]), ax + "label must be a plain name");
      require(std::isfinite(j.lo[a]) && std::isfinite(j.hi[a]) && j.lo[a] >= -kPi && j.hi[a] <= kPi,
              ax + "stops must lie in [-pi, pi]");
      require(j.hi[a] - j.lo[a] >= 2.0 * c.stop_margin, ax + "stops crossed or narrower than twice stop_margin");
      require(std::isnan(j.fmax[a]) ? false : (j.fmax[a] < 0.0 || in(j.fmax[a], 0.0, 1e6)),
              ax + "fmax must be negative (the creature's motor_fmax) or in [0, 1e6]");
    }
    require(j.type == JointType::Hinge || j.type == JointType::Universal || j.type == JointType::Ball ||
                j.type == JointType::Fixed,
            at + "unknown joint type");
    if (j.type == JointType::Universal)
      require(std::fabs(dot(j.axis[0], j.axis[1])) <= 1e-9 * norm(j.axis[0]) * norm(j.axis[1]),
              at + "universal axes must be perpendicular");
    if (j.type == JointType::Ball) {
      // Euler mode: axis 0 on body1 and axis 2 on body2 perpendicular at rest; the middle angle
      // (axis 1) must stay inside (-pi/2, pi/2), where the Euler angles are defined.
      require(std::fabs(dot(j.axis[0], j.axis[2])) <= 1e-9 * norm(j.axis[0]) * norm(j.axis[2]),
              at + "a ball joint's axes 1 and 3 must be perpendicular");
      require(j.lo[1] > -kPi / 2 && j.hi[1] < kPi / 2, at + "a ball joint's axis 2 stops must lie inside (-pi/2, pi/2)");
    }
    require(std::isfinite(j.kp) && j.kp >= 0.0 && j.kp <= 1e6, at + "kp must be in [0, 1e6] (0: the creature's pd_kp)");
    require(std::isfinite(j.kd) && j.kd >= 0.0 && j.kd <= 1e6, at + "kd must be in [0, 1e6] (0: the creature's pd_kd)");
  }
  names.clear();
  std::set<std::pair<int, int>> used;
  for (size_t i = 0; i < c.dofs.size(); ++i) {
    const DofDef& d = c.dofs[i];
    const std::string at = "dof " + std::to_string(i) + " " + evo::quoted_name(d.name) + ": ";
    require(good_name(d.name), at + "a name must be " + evo::kNameRule);
    require(names.insert(d.name).second, at + "duplicate DOF name");
    require(d.joint >= 0 && d.joint < nj, at + "joint index out of range");
    require(d.axis >= 0 && d.axis < c.joints[static_cast<size_t>(d.joint)].axes(), at + "axis index out of range");
    require(used.insert({d.joint, d.axis}).second, at + "joint axis already driven by another DOF");
  }
  for (size_t i = 0; i < c.feet.size(); ++i) {
    const int f = c.feet[i];
    require(f >= 0 && f < nb, "foot " + std::to_string(i) + ": body index " + std::to_string(f) + " out of range");
    require(i == 0 || c.feet[i - 1] < f, "feet must be distinct body indices in ascending order");
  }
  if (c.gait_sensors)
    require(c.feet.size() == 2, "the gait sensors need exactly two feet, has " + std::to_string(c.feet.size()));
  const ReferenceClip& r = c.reference;
  if (r.frames != 0 || !r.angles.empty() || !r.root.empty()) {
    const std::string at = "reference clip '" + r.name + "': ";
    require(r.frames > 0 && r.frames <= 10000000, at + "frames must be in [1, 1e7]");
    require(in(r.frame_time, 1e-4, 10.0), at + "frame_time must be in [1e-4, 10] s");
    require(r.angles.size() == static_cast<size_t>(r.frames) * c.dofs.size(),
            at + "needs frames x DOFs angles (" + std::to_string(r.frames) + " x " + std::to_string(c.dofs.size()) +
                "), has " + std::to_string(r.angles.size()));
    require(r.root.size() == static_cast<size_t>(r.frames), at + "needs one root position per frame");
    for (double a : r.angles) require(in(a, -2 * kPi, 2 * kPi), at + "angles must be finite radians in [-2 pi, 2 pi]");
    for (const Vec3& p : r.root) require(within(p, 1e4), at + "root positions must be finite and within 1e4");
    require(r.root_up.size() == static_cast<size_t>(r.frames), at + "needs one root up axis per frame");
    for (const Vec3& u : r.root_up)
      require(within(u, 1.0 + 1e-6) && std::fabs(u.x * u.x + u.y * u.y + u.z * u.z - 1.0) < 1e-6,
              at + "root up axes must be unit vectors");
    require(r.root_turn.empty() || r.root_turn.size() == static_cast<size_t>(r.frames),
            at + "needs no root turns or one per frame");
    for (const Quat& q : r.root_turn)
      require(std::isfinite(q.w) && std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z) &&
                  std::fabs(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z - 1.0) < 1e-6,
              at + "root turns must be unit quaternions");
    require(!r.wrap || r.frames >= 2, at + "a wrapping clip needs at least two frames");
    require(within(r.cycle_shift, 1e4), at + "the cycle shift must be finite and within 1e4");
  }
  if (!r.start_position.empty() || !r.start_orientation.empty()) {
    const std::string at = "reference clip '" + r.name + "': ";
    require(r.frames > 0, at + "a start pose needs a clip");
    require(r.start_position.size() == c.bodies.size() && r.start_orientation.size() == c.bodies.size(),
            at + "the start pose needs one position and one orientation per body");
    for (const Vec3& p : r.start_position) require(within(p, 1e4), at + "start positions must be finite and within 1e4");
    for (const Quat& q : r.start_orientation)
      require(std::isfinite(q.w) && std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z) &&
                  std::fabs(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z - 1.0) < 1e-6,
              at + "start orientations must be unit quaternions");
  }
  for (size_t i = 0; i < r.grounded.size(); ++i) {
    const int b = r.grounded[i];
    const std::string at = "reference clip '" + r.name + "': grounded body " + std::to_string(i) + ": ";
    require(r.frames > 0, at + "needs a clip");
    require(b >= 0 && b < nb, at + "body index " + std::to_string(b) + " out of range");
    require(i == 0 || r.grounded[i - 1] < b, at + "grounded bodies must be distinct indices in ascending order");
    require(!c.is_foot(b), at + "body '" + c.bodies[static_cast<size_t>(b)].name + "' is a foot");
  }
  const BvhSkeleton& src = c.source_skeleton;
  if (src.joints.empty()) {
    require(c.source_scale == 0.0, "source_scale must be 0 without a source skeleton");
  } else {
    // The BVH hierarchy the creature was built from: joint i is body i (BvhWriter relies on it).
    require(src.joints.size() == c.bodies.size(), "source skeleton: needs one joint per body (" +
                                                      std::to_string(nb) + "), has " + std::to_string(src.joints.size()));
    require(c.root == 0, "source skeleton: the root body must be body 0, the BVH ROOT");
    require(in(c.source_scale, 1e-9, 1e9), "source skeleton: source_scale must be in [1e-9, 1e9] metres per unit");
    require(src.frames == 0 && src.motion.empty(), "source skeleton: holds the hierarchy only, no motion");
    for (int i = 0; i < nb; ++i) {
      const BvhJoint& j = src.joints[static_cast<size_t>(i)];
      const std::string at = "source skeleton joint " + std::to_string(i) + " '" + j.name + "': ";
      require(j.name == c.bodies[static_cast<size_t>(i)].source_name, at + "must be body " + std::to_string(i) +
                                                                          "'s source_name '" +
                                                                          c.bodies[static_cast<size_t>(i)].source_name + "'");
      require(j.parent == c.bodies[static_cast<size_t>(i)].parent && j.parent < i, at + "parent must be the body's parent");
      require(within(j.offset, 1e12) && (!j.has_end_site || within(j.end_site, 1e12)), at + "offsets must be finite");
      require(j.channels.size() <= 6, at + "at most 6 channels");
      for (BvhChannel ch : j.channels) require(ch <= BvhChannel::Zrotation, at + "unknown channel");
      for (size_t a = 0; a < j.channels.size(); ++a)
        for (size_t b = 0; b < a; ++b) require(j.channels[a] != j.channels[b], at + "a channel is repeated");
    }
  }
  require(c.folded_joints.empty() || !src.joints.empty(), "folded joints need a source skeleton");
  for (size_t i = 0; i < c.folded_joints.size(); ++i) {
    const std::string& f = c.folded_joints[i];
    require(!f.empty() && src.joint_index(f) < 0, "folded joint '" + f + "' must be a name not in the source skeleton");
    for (size_t k = 0; k < i; ++k) require(c.folded_joints[k] != f, "folded joint '" + f + "' is listed twice");
  }
}

}  // namespace evo::sim
