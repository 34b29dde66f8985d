// Creatures: queries and Karl Sims' five-box creature (validation: sim/creature_validate.cpp).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "sim/binding.hpp"
#include "sim/sim.hpp"

namespace evo::sim {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double deg(double d) { return d * kPi / 180.0; }

double dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
double norm(Vec3 a) { return std::sqrt(dot(a, a)); }

}  // namespace

Quat axis_angle(Vec3 axis, double radians) {
  const double n = norm(axis);
  if (!(n > 0.0) || !std::isfinite(n) || !std::isfinite(radians)) return Quat{};
  const double s = std::sin(radians / 2.0) / n;
  return Quat{std::cos(radians / 2.0), axis.x * s, axis.y * s, axis.z * s};
}

std::string_view joint_type_name(JointType t) {
  switch (t) {
    case JointType::Hinge: return "hinge";
    case JointType::Universal: return "universal";
    case JointType::Ball: return "ball";
    case JointType::Fixed: return "fixed";
  }
  return "?";
}

std::string_view shape_name(Shape s) { return s == Shape::Box ? "box" : s == Shape::Capsule ? "capsule" : "sphere"; }

bool find_shape(std::string_view name, Shape* out) {
  for (Shape s : {Shape::Box, Shape::Capsule, Shape::Sphere})
    if (shape_name(s) == name) {
      *out = s;
      return true;
    }
  return false;
}

std::string_view motor_name(Motor m) { return m == Motor::Velocity ? "velocity" : "pd"; }

double BodyDef::volume() const {
  switch (shape) {
    case Shape::Box: return size.x * size.y * size.z;
    case Shape::Capsule: {
      const double r = 0.5 * size.x, l = size.y - size.x;  // the cylinder between the caps
      return kPi * r * r * (l + 4.0 * r / 3.0);
    }
    case Shape::Sphere: {
      const double r = 0.5 * size.x;
      return 4.0 / 3.0 * kPi * r * r * r;
    }
  }
  return 0.0;
}

// A box's mass is computed as ODE's dMassSetBox does (density times the three extents, in that
// order), so that BuildReport and every sum of masses agree with the built world bit for bit.
double BodyDef::body_mass() const {
  if (mass > 0.0) return mass;
  if (shape == Shape::Box) return density * size.x * size.y * size.z;
  return density * volume();
}

std::vector<std::string> CreatureDef::dof_names() const {
  std::vector<std::string> out;
  out.reserve(dofs.size());
  for (const DofDef& d : dofs) out.push_back(d.name);
  return out;
}

namespace {

constexpr SensorGroup kSensorGroups[] = {
    {"balance", &CreatureDef::balance_sensors, true},
    {"gait", &CreatureDef::gait_sensors, false},
    {"ref-vel", &CreatureDef::reference_velocities, true},
};

/// The name parts legacy_figure_name strips, with their groups.
constexpr std::pair<std::string_view, std::string_view> kLegacySuffixes[] = {{"+balance", "balance"},
                                                                             {"+refvel", "ref-vel"}};

}  // namespace

std::span<const SensorGroup> sensor_groups() { return kSensorGroups; }

std::vector<std::string> sensor_group_names(const CreatureDef& c) {
  std::vector<std::string> out;
  for (const SensorGroup& g : kSensorGroups)
    if (c.*g.flag) out.emplace_back(g.name);
  return out;
}

void set_sensor_groups(CreatureDef& c, std::span<const std::string> names) {
  std::string known;
  for (const SensorGroup& g : kSensorGroups) known += (known.empty() ? "" : ", ") + std::string(g.name);
  std::set<std::string_view> seen;
  for (const std::string& n : names) {
    const auto it = std::find_if(std::begin(kSensorGroups), std::end(kSensorGroups),
                                 [&](const SensorGroup& g) { return g.name == n; });
    if (it == std::end(kSensorGroups))
      throw UsageError("unknown sensor group " + quoted_name(n) + "; the groups are " + known);
    if (!seen.insert(it->name).second) throw UsageError("sensor group " + n + " is given twice");
  }
  for (const SensorGroup& g : kSensorGroups) c.*g.flag = seen.count(g.name) > 0;
}

std::string legacy_figure_name(std::string_view name, std::vector<std::string>* groups) {
  std::string out(name);
  for (const auto& [suffix, group] : kLegacySuffixes)
    for (size_t p = out.find(suffix); p != std::string::npos; p = out.find(suffix, p + 1))
      if (p > 0 && (p + suffix.size() == out.size() || out[p + suffix.size()] == '+')) {
        out.erase(p, suffix.size());
        if (groups) groups->emplace_back(group);
        break;
      }
  return out;
}

std::vector<Sensor> CreatureDef::sensors() const {
  std::vector<Sensor> out;
  out.reserve(1 + 3 * bodies.size() + dofs.size() * (reference.frames > 0 ? 2 : 1) + feet.size() + 17);
  static constexpr const char* kAxis[3] = {"x", "y", "z"};
  out.push_back({SensorKind::Time, 0, 0, "time"});
  for (size_t b = 0; b < bodies.size(); ++b)
    for (int a = 0; a < 3; ++a)
      out.push_back({SensorKind::Position, static_cast<int>(b), a,
                     std::string("(pos ") + kAxis[a] + " " + bodies[b].name + ")"});
  auto dof_label = [&](size_t d) {
    const JointDef& j = joints.at(static_cast<size_t>(dofs[d].joint));
    return j.axis_label[dofs[d].axis] + " " + j.name + ")";
  };
  for (size_t d = 0; d < dofs.size(); ++d)
    out.push_back({SensorKind::Angle, static_cast<int>(d), 0, "(angle " + dof_label(d)});
  if (balance_sensors) {
    const std::string& r = bodies.at(static_cast<size_t>(root)).name;
    for (int f : feet) out.push_back({SensorKind::FootContact, f, 0, "(contact " + bodies.at(static_cast<size_t>(f)).name + ")"});
    out.push_back({SensorKind::Pitch, root, 0, "(pitch " + r + ")"});
    out.push_back({SensorKind::Roll, root, 0, "(roll " + r + ")"});
    for (int a = 0; a < 3; ++a) out.push_back({SensorKind::Velocity, 0, a, std::string("(vel ") + kAxis[a] + " " + r + ")"});
    for (int a = 0; a < 3; ++a) out.push_back({SensorKind::ComOffset, 0, a, std::string("(com ") + kAxis[a] + ")"});
    for (int a = 0; a < 3; ++a) out.push_back({SensorKind::ComVelocity, 0, a, std::string("(com-vel ") + kAxis[a] + ")"});
  }
  if (gait_sensors) {
    out.push_back({SensorKind::Stance, 0, 0, "(stance)"});
    out.push_back({SensorKind::StateTime, 0, 0, "(state-time)"});
    for (size_t b = 0; b < bodies.size(); ++b) {
      const std::string& n = bodies[b].name;
      const int i = static_cast<int>(b);
      if (!(balance_sensors && i == root)) {  // the balance sensors already give the root's
        out.push_back({SensorKind::Pitch, i, 0, "(pitch " + n + ")"});
        out.push_back({SensorKind::Roll, i, 0, "(roll " + n + ")"});
      }
      out.push_back({SensorKind::Yaw, i, 0, "(yaw " + n + ")"});
    }
    for (int a : {0, 2}) out.push_back({SensorKind::ComStance, 0, a, std::string("(com-stance ") + kAxis[a] + ")"});
    for (int a : {0, 2})
      out.push_back({SensorKind::ComStanceVelocity, 0, a, std::string("(com-stance-vel ") + kAxis[a] + ")"});
  }
  if (reference.frames > 0) {
    out.push_back({SensorKind::Phase, 0, 0, "phase"});
    for (size_t d = 0; d < dofs.size(); ++d)
      out.push_back({SensorKind::Reference, static_cast<int>(d), 0, "(ref " + dof_label(d)});
    const std::string& r = bodies.at(static_cast<size_t>(root)).name;
    for (int a = 0; a < 3; ++a) out.push_back({SensorKind::RefPosition, 0, a, std::string("(ref pos ") + kAxis[a] + " " + r + ")"});
    out.push_back({SensorKind::RefPitch, 0, 0, "(ref pitch " + r + ")"});
    out.push_back({SensorKind::RefRoll, 0, 0, "(ref roll " + r + ")"});
    if (reference_velocities)
      for (size_t d = 0; d < dofs.size(); ++d)
        out.push_back({SensorKind::RefVelocity, static_cast<int>(d), 0, std::string("(ref-vel ").append(dof_label(d))});
  }
  return out;
}

std::vector<std::string> CreatureDef::inputs() const {
  std::vector<std::string> out;
  for (Sensor& s : sensors()) out.push_back(std::move(s.name));
  return out;
}

namespace {

// The frame pair and weight of time t in a clip of n frames (looping: after the last frame
// comes the first again).
void clip_position(const ReferenceClip& c, double t, int* f0, int* f1, double* w) {
  const double d = c.duration();
  double u = std::fmod(t, d);
  if (!(u >= 0)) u = u < 0 ? u + d : 0.0;
  const double x = u / c.frame_time;
  int f = static_cast<int>(x);
  // A wrapping cycle's last frame ends it (time d is frame frames - 1, the next cycle's 0).
  const int last = c.wrap && c.frames > 1 ? c.frames - 2 : c.frames - 1;
  if (f > last) f = last;
  *f0 = f;
  *f1 = f + 1 < c.frames ? f + 1 : 0;
  *w = std::min(1.0, x - f);
}

}  // namespace

double ReferenceClip::phase(double t) const {
  if (frames <= 0) return 0.0;
  const double d = duration();
  double u = std::fmod(t, d) / d;
  if (u < 0) u += 1.0;
  return u >= 1.0 ? 0.0 : u;
}

/// DOF's angles at the two frames around time T of clip C (*a, *b) and the weight of the second.
static double clip_angles(const ReferenceClip& c, int dof, double t, double* a, double* b) {
  const size_t n = c.angles.size() / static_cast<size_t>(c.frames);
  int f0, f1;
  double w;
  clip_position(c, t, &f0, &f1, &w);
  *a = c.angles[static_cast<size_t>(f0) * n + static_cast<size_t>(dof)];
  *b = c.angles[static_cast<size_t>(f1) * n + static_cast<size_t>(dof)];
  return w;
}

double ReferenceClip::angle(int dof, double t) const {
  if (frames <= 0) return 0.0;
  double a, b;
  const double w = clip_angles(*this, dof, t, &a, &b);
  return a + w * (b - a);
}

double ReferenceClip::angle_rate(int dof, double t) const {
  if (frames <= 0) return 0.0;
  double a, b;
  clip_angles(*this, dof, t, &a, &b);
  return (b - a) / frame_time;
}

Vec3 ReferenceClip::root_at(double t) const {
  if (frames <= 0) return {};
  if (wrap && frames > 1) {
    const double d = duration();
    double u = std::fmod(t, d);  // as clip_position takes it, so that the cycle count agrees
    if (!(u >= 0)) u = u < 0 ? u + d : 0.0;
    const double cycles = std::round((t - u) / d);
    int f0, f1;
    double w;
    clip_position(*this, t, &f0, &f1, &w);
    const Vec3 a = root[static_cast<size_t>(f0)], b = root[static_cast<size_t>(f1)];
    const Vec3& step = cycle_shift;
    return {a.x + w * (b.x - a.x) + cycles * step.x, a.y + w * (b.y - a.y) + cycles * step.y,
            a.z + w * (b.z - a.z) + cycles * step.z};
  }
  const double x = std::max(0.0, t / frame_time);
  if (x >= frames - 1) return root.back();
  const int f = static_cast<int>(x);
  const double w = x - f;
  const Vec3 a = root[static_cast<size_t>(f)], b = root[static_cast<size_t>(f) + 1];
  return {a.x + w * (b.x - a.x), a.y + w * (b.y - a.y), a.z + w * (b.z - a.z)};
}

Vec3 ReferenceClip::root_up_at(double t) const {
  if (frames <= 0) return {0.0, 1.0, 0.0};
  int f0, f1;
  double w;
  clip_position(*this, t, &f0, &f1, &w);
  const Vec3 a = root_up[static_cast<size_t>(f0)], b = root_up[static_cast<size_t>(f1)];
  return {a.x + w * (b.x - a.x), a.y + w * (b.y - a.y), a.z + w * (b.z - a.z)};
}

Quat ReferenceClip::root_turn_at(double t) const {
  if (frames <= 0 || root_turn.size() != static_cast<size_t>(frames)) return {};
  int f0, f1;
  double w;
  clip_position(*this, t, &f0, &f1, &w);
  const Quat a = root_turn[static_cast<size_t>(f0)];
  if (w == 0.0) return a;
  Quat b = root_turn[static_cast<size_t>(f1)];
  if (a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z < 0) b = {-b.w, -b.x, -b.y, -b.z};  // the short way
  const Quat q{a.w + w * (b.w - a.w), a.x + w * (b.x - a.x), a.y + w * (b.y - a.y), a.z + w * (b.z - a.z)};
  const double n = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  return {q.w / n, q.x / n, q.y / n, q.z / n};
}

double CreatureDef::body_height() const { return bodies.at(static_cast<size_t>(root)).size.y; }

namespace {

Vec3 cross(Vec3 a, Vec3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }

// v rotated by the unit quaternion q (exact for the identity: no rounding enters).
Vec3 rotate(const Quat& q, Vec3 v) {
  const Vec3 u{q.x, q.y, q.z};
  const Vec3 c = cross(u, v);
  const Vec3 t{2 * c.x, 2 * c.y, 2 * c.z};
  const Vec3 ut = cross(u, t);
  return {v.x + q.w * t.x + ut.x, v.y + q.w * t.y + ut.y, v.z + q.w * t.z + ut.z};
}

// The bounding box of every box corner of the rest pose.
void rest_bounds(const CreatureDef& c, Vec3* lo, Vec3* hi) {
  *lo = {INFINITY, INFINITY, INFINITY};
  *hi = {-INFINITY, -INFINITY, -INFINITY};
  for (const BodyDef& b : c.bodies)
    for (int corner = 0; corner < 8; ++corner) {
      const Vec3 h{(corner & 1 ? 0.5 : -0.5) * b.size.x, (corner & 2 ? 0.5 : -0.5) * b.size.y,
                   (corner & 4 ? 0.5 : -0.5) * b.size.z};
      const Vec3 r = rotate(b.orientation, h);
      const Vec3 p{b.position.x + r.x, b.position.y + r.y, b.position.z + r.z};
      *lo = {std::min(lo->x, p.x), std::min(lo->y, p.y), std::min(lo->z, p.z)};
      *hi = {std::max(hi->x, p.x), std::max(hi->y, p.y), std::max(hi->z, p.z)};
    }
}

}  // namespace

namespace detail {

double lowest_corner(const BodyDef& b, Vec3 centre, const Quat& orientation) {
  double low = INFINITY;
  for (int corner = 0; corner < 8; ++corner) {
    const Vec3 h{(corner & 1 ? 0.5 : -0.5) * b.size.x, (corner & 2 ? 0.5 : -0.5) * b.size.y,
                 (corner & 4 ? 0.5 : -0.5) * b.size.z};
    low = std::min(low, centre.y + rotate(orientation, h).y);
  }
  return low;
}

}  // namespace detail

double CreatureDef::standing_height() const {
  Vec3 lo, hi;
  rest_bounds(*this, &lo, &hi);
  return hi.y - lo.y;
}

double CreatureDef::body_length() const {
  Vec3 lo, hi;
  rest_bounds(*this, &lo, &hi);
  return std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
}

double CreatureDef::joint_fmax(int joint, int axis) const {
  const double f = joints.at(static_cast<size_t>(joint)).fmax[axis];
  return f < 0.0 ? motor_fmax : f;
}

std::string stance_problem(const CreatureDef& c) {
  if (c.feet.empty()) return "no feet";
  // The centre of mass, and every foot box corner seen from above (x, z).
  double m = 0, cx = 0, cz = 0;
  for (const BodyDef& b : c.bodies) {
    const double mb = b.body_mass();
    m += mb;
    cx += mb * b.position.x;
    cz += mb * b.position.z;
  }
  cx /= m;
  cz /= m;
  std::vector<std::pair<double, double>> pts;
  for (int f : c.feet) {
    const BodyDef& b = c.bodies.at(static_cast<size_t>(f));
    for (int corner = 0; corner < 8; ++corner) {
      const Vec3 h{(corner & 1 ? 0.5 : -0.5) * b.size.x, (corner & 2 ? 0.5 : -0.5) * b.size.y,
                   (corner & 4 ? 0.5 : -0.5) * b.size.z};
      const Vec3 r = rotate(b.orientation, h);
      pts.push_back({b.position.x + r.x, b.position.z + r.z});
    }
  }
  // Convex hull (Andrew's monotone chain), counter-clockwise.
  std::sort(pts.begin(), pts.end());
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  auto turn = [](std::pair<double, double> o, std::pair<double, double> a, std::pair<double, double> b) {
    return (a.first - o.first) * (b.second - o.second) - (a.second - o.second) * (b.first - o.first);
  };
  std::vector<std::pair<double, double>> hull(2 * pts.size());
  size_t k = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && turn(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  for (size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && turn(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  hull.resize(k > 1 ? k - 1 : k);
  bool inside = hull.size() >= 3;
  for (size_t i = 0; inside && i < hull.size(); ++i)
    inside = turn(hull[i], hull[(i + 1) % hull.size()], {cx, cz}) >= 0;
  if (inside) return "";
  char buf[160];
  std::snprintf(buf, sizeof buf, "the centre of mass (x %.3f, z %.3f) is outside the support area of the feet", cx, cz);
  return buf;
}

bool CreatureDef::is_foot(int b) const { return std::find(feet.begin(), feet.end(), b) != feet.end(); }

bool ReferenceClip::is_grounded(int b) const { return std::find(grounded.begin(), grounded.end(), b) != grounded.end(); }

double CreatureDef::total_mass() const {
  double m = 0.0;
  for (const BodyDef& b : bodies) m += b.body_mass();
  return m;
}

double CreatureDef::joint_kp(int joint) const {
  const double k = joints.at(static_cast<size_t>(joint)).kp;
  return k > 0.0 ? k : pd_kp;
}

double CreatureDef::joint_kd(int joint) const {
  const double k = joints.at(static_cast<size_t>(joint)).kd;
  return k > 0.0 ? k : pd_kd;
}

int CreatureDef::left_foot() const {
  if (feet.size() != 2) return -1;
  const int a = feet[0], b = feet[1];
  return bodies.at(static_cast<size_t>(a)).position.x >= bodies.at(static_cast<size_t>(b)).position.x ? a : b;
}

int CreatureDef::right_foot() const {
  if (feet.size() != 2) return -1;
  const int l = left_foot();
  return l == feet[0] ? feet[1] : feet[0];
}

int CreatureDef::body_index(std::string_view n) const {
  for (size_t i = 0; i < bodies.size(); ++i)
    if (bodies[i].name == n) return static_cast<int>(i);
  return -1;
}

int CreatureDef::joint_index(std::string_view n) const {
  for (size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == n) return static_cast<int>(i);
  return -1;
}

int CreatureDef::dof_index(std::string_view n) const {
  for (size_t i = 0; i < dofs.size(); ++i)
    if (dofs[i].name == n) return static_cast<int>(i);
  return -1;
}

// The derivation of every number below is in docs/sim.md ("The Sims creature").
CreatureDef sims_creature() {
  constexpr double kShoulder = 0.6;   // appendix C: shoulder OFFSET 0 -+0.6 0 from the body centre
  constexpr double kSegment = 1.0;    // appendix C: elbow and End Site OFFSETs of length 1
  constexpr double kBodyHeight = 2.0; // appendix C root starts at Y = 2 = appendix A's characterHeight
  constexpr double kBodyDepth = 1.2;  // not in the thesis: a square footprint, as wide as deep
  constexpr double kArmThick = 0.4;   // not in the thesis: arm cross-section 0.4 x 0.4
  constexpr double kCentreY = kBodyHeight / 2.0;  // resting on the plane y = 0

  CreatureDef c;
  c.name = "sims";
  c.root = 0;
  c.motor_gain = 10.0;
  c.motor_fmax = 20.0;
  c.stop_margin = 0.01;
  c.bodies.push_back({"root", {2 * kShoulder, kBodyHeight, kBodyDepth}, 0.5, {0, kCentreY, 0}, {}, -1, {}, {}, false, {}});
  // Facing +Z with Y up, the creature's left is +X.
  for (int side = 0; side < 2; ++side) {
    const double s = side == 0 ? 1.0 : -1.0;  // +1 left, -1 right
    const std::string n = side == 0 ? "left" : "right";
    const int upper = static_cast<int>(c.bodies.size());
    c.bodies.push_back({n + "-upper-arm", {kSegment, kArmThick, kArmThick}, 0.25,
                        {s * (kShoulder + kSegment / 2), kCentreY, 0}, {}, 0, {}, {}, false, {}});
    c.bodies.push_back({n + "-forearm", {kSegment, kArmThick, kArmThick}, 0.25,
                        {s * (kShoulder + 1.5 * kSegment), kCentreY, 0}, {}, upper, {}, {}, false, {}});
    JointDef shoulder;
    shoulder.name = n + "-shoulder";
    shoulder.type = JointType::Universal;
    shoulder.body1 = 0;
    shoulder.body2 = upper;
    shoulder.anchor = {s * kShoulder, kCentreY, 0};
    // Mirrored axes: a positive z angle raises the arm, a positive y angle swings
    // it forward (+Z). ODE's angle is body1's rotation relative to body2, so the
    // axes point opposite to the child's rotation (docs/sim.md).
    shoulder.axis[0] = {0, 0, -s};
    shoulder.axis[1] = {0, s, 0};
    shoulder.axis_label[0] = "z";
    shoulder.axis_label[1] = "y";
    shoulder.lo[0] = deg(-45);
    shoulder.hi[0] = deg(45);
    shoulder.lo[1] = deg(0);
    shoulder.hi[1] = deg(70);
    JointDef elbow;
    elbow.name = n + "-elbow";
    elbow.type = JointType::Hinge;
    elbow.body1 = upper;
    elbow.body2 = upper + 1;
    elbow.anchor = {s * (kShoulder + kSegment), kCentreY, 0};
    elbow.axis[0] = {0, s, 0};  // a positive angle bends the forearm forward, never backwards
    elbow.axis[1] = {0, 0, 0};
    elbow.axis_label[0] = "y";
    elbow.axis_label[1] = "";
    elbow.lo[0] = deg(0);
    elbow.hi[0] = deg(45);
    elbow.lo[1] = elbow.hi[1] = 0;
    const int js = static_cast<int>(c.joints.size());
    c.joints.push_back(shoulder);
    c.joints.push_back(elbow);
    c.dofs.push_back({n + "-shoulder-z", js, 0});
    c.dofs.push_back({n + "-shoulder-y", js, 1});
    c.dofs.push_back({n + "-elbow", js + 1, 0});
  }
  return c;
}

}  // namespace evo::sim
