// DeepMimic character and controller files (sim/deepmimic.hpp): JSON in, a CreatureDef out.
#include "sim/deepmimic.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "sim/binding.hpp"
#include "sim/json.hpp"
#include "sim/sim.hpp"

namespace evo::sim {

namespace {

using detail::Json;

constexpr double kHalfPi = 1.5707963267948966;
// A spherical joint's middle Euler angle (its Y) must stay inside (-pi/2, pi/2).
constexpr double kTwistLimit = 1.56;

[[noreturn]] void fail_at(const std::string& file, const Json& v, const std::string& what) {
  throw evo::ParseError(file, v.line, v.column, what);
}

const Json& member(const std::string& file, const Json& obj, const char* key, const std::string& where) {
  const Json* m = obj.find(key);
  if (!m) fail_at(file, obj, where + ": expected a \"" + key + "\" member");
  return *m;
}

double number(const std::string& file, const Json& obj, const char* key, const std::string& where) {
  const Json& v = member(file, obj, key, where);
  if (v.type != Json::Type::Number)
    fail_at(file, v, where + ": \"" + key + "\" must be a number, not " + Json::type_name(v.type));
  return v.number;
}

// An optional number (DeepMimic leaves some limits out of revolute and fixed joints).
double number_or(const std::string& file, const Json& obj, const char* key, double fallback, const std::string& where) {
  return obj.find(key) ? number(file, obj, key, where) : fallback;
}

int integer(const std::string& file, const Json& obj, const char* key, const std::string& where) {
  const Json& v = member(file, obj, key, where);
  if (v.type != Json::Type::Number || v.number != std::floor(v.number) || std::fabs(v.number) > 1e6)
    fail_at(file, v, where + ": \"" + key + "\" must be an integer");
  return static_cast<int>(v.number);
}

std::string text(const std::string& file, const Json& obj, const char* key, const std::string& where) {
  const Json& v = member(file, obj, key, where);
  if (v.type != Json::Type::String)
    fail_at(file, v, where + ": \"" + key + "\" must be a string, not " + Json::type_name(v.type));
  return v.string;
}

const Json& array(const std::string& file, const Json& obj, const char* key, const std::string& where) {
  const Json& v = member(file, obj, key, where);
  if (v.type != Json::Type::Array)
    fail_at(file, v, where + ": \"" + key + "\" must be an array, not " + Json::type_name(v.type));
  return v;
}

void require_object(const std::string& file, const Json& v, const std::string& where) {
  if (v.type != Json::Type::Object) fail_at(file, v, where + " must be an object, not " + Json::type_name(v.type));
}

// DeepMimic's frame to evomotion's: the file's figure faces +X, evomotion's +Z (X -> Z, Z -> -X).
Vec3 turn(Vec3 v) { return {-v.z, v.y, v.x}; }

struct FileJoint {
  std::string name, type;
  int parent = -1;
  Vec3 attach;       // DeepMimic frame, relative to the parent joint
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  double torque = 0.0;
  const Json* at = nullptr;
};

}  // namespace

std::vector<DeepMimicGain> read_deepmimic_gains(std::string_view source, const std::string& file) {
  const Json doc = detail::parse_json(source, file);
  require_object(file, doc, "a DeepMimic controller file");
  const Json& list = array(file, doc, "PDControllers", "the controller file");
  std::vector<DeepMimicGain> out;
  for (size_t i = 0; i < list.items.size(); ++i) {
    const Json& e = list.items[i];
    const std::string where = "PDControllers[" + std::to_string(i) + "]";
    require_object(file, e, where);
    DeepMimicGain g;
    g.name = text(file, e, "Name", where);
    g.kp = number(file, e, "Kp", where);
    g.kd = number(file, e, "Kd", where);
    g.line = e.line;
    g.column = e.column;
    if (g.kp < 0 || g.kd < 0 || g.kp > 1e6 || g.kd > 1e6)
      fail_at(file, e, where + ": Kp and Kd must be in [0, 1e6]");
    for (const DeepMimicGain& o : out)
      if (o.name == g.name) fail_at(file, e, where + ": the joint '" + g.name + "' is given twice");
    out.push_back(std::move(g));
  }
  return out;
}

std::vector<DeepMimicGain> read_deepmimic_gains_file(const std::string& path) {
  return read_deepmimic_gains(evo::read_file(path), path);
}

CreatureDef read_deepmimic_character(std::string_view source, const std::string& file, const DeepMimicOptions& opt) {
  const Json doc = detail::parse_json(source, file);
  require_object(file, doc, "a DeepMimic character file");
  const Json& skeleton = member(file, doc, "Skeleton", "the character file");
  require_object(file, skeleton, "\"Skeleton\"");
  const Json& joints = array(file, skeleton, "Joints", "\"Skeleton\"");
  const Json& bodies = array(file, doc, "BodyDefs", "the character file");
  if (joints.items.empty()) fail_at(file, joints, "\"Joints\" must list at least the root");
  if (bodies.items.size() != joints.items.size())
    fail_at(file, bodies, "\"BodyDefs\" must give one body per joint (" + std::to_string(joints.items.size()) +
                              "), gives " + std::to_string(bodies.items.size()));

  std::vector<FileJoint> fj;
  for (size_t i = 0; i < joints.items.size(); ++i) {
    const Json& e = joints.items[i];
    const std::string where = "Joints[" + std::to_string(i) + "]";
    require_object(file, e, where);
    FileJoint j;
    j.at = &e;
    if (integer(file, e, "ID", where) != static_cast<int>(i))
      fail_at(file, member(file, e, "ID", where), where + ": \"ID\" must be " + std::to_string(i) + " (joints in order)");
    j.name = text(file, e, "Name", where);
    j.type = text(file, e, "Type", where);
    j.parent = integer(file, e, "Parent", where);
    if (i == 0 ? j.parent != -1 : (j.parent < 0 || j.parent >= static_cast<int>(i)))
      fail_at(file, member(file, e, "Parent", where),
              where + ": \"Parent\" must be " +
                  (i == 0 ? std::string("-1 for the root") : "a joint listed before it (0 to " + std::to_string(i - 1) + ")"));
    for (const FileJoint& o : fj)
      if (o.name == j.name) fail_at(file, member(file, e, "Name", where), where + ": the name '" + j.name + "' is used twice");
    j.attach = {number(file, e, "AttachX", where), number(file, e, "AttachY", where), number(file, e, "AttachZ", where)};
    for (const char* k : {"AttachThetaX", "AttachThetaY", "AttachThetaZ"})
      if (number_or(file, e, k, 0.0, where) != 0.0)
        fail_at(file, member(file, e, k, where), where + ": a non-zero \"" + std::string(k) +
                                                     "\" (a turned joint frame) is not supported");
    if (i == 0 && j.type != "none") fail_at(file, member(file, e, "Type", where), where + ": the root's \"Type\" must be \"none\"");
    if (i > 0 && j.type != "spherical" && j.type != "revolute" && j.type != "fixed")
      fail_at(file, member(file, e, "Type", where),
              where + ": unknown joint type \"" + j.type + "\" (expected spherical, revolute or fixed" +
                  (j.type == "planar" || j.type == "prismatic" ? std::string("; ") + j.type + " joints are not supported" : "") +
                  ")");
    const int axes = j.type == "spherical" ? 3 : j.type == "revolute" ? 1 : 0;
    for (int a = 0; a < axes; ++a) {
      const std::string lo = "LimLow" + std::to_string(a), hi = "LimHigh" + std::to_string(a);
      j.lo[a] = number(file, e, lo.c_str(), where);
      j.hi[a] = number(file, e, hi.c_str(), where);
      if (!(j.lo[a] < j.hi[a]) || j.lo[a] < -3.1416 || j.hi[a] > 3.1416)
        fail_at(file, member(file, e, lo.c_str(), where),
                where + ": \"" + lo + "\" must be below \"" + hi + "\", both within [-pi, pi]");
    }
    if (axes > 0) {
      j.torque = number(file, e, "TorqueLim", where);
      if (!(j.torque > 0) || j.torque > 1e6)
        fail_at(file, member(file, e, "TorqueLim", where), where + ": \"TorqueLim\" must be in (0, 1e6] N m");
    }
    fj.push_back(std::move(j));
  }
  for (const DeepMimicGain& g : opt.gains)
    if (std::none_of(fj.begin(), fj.end(), [&](const FileJoint& j) { return j.name == g.name; }))
      throw evo::ParseError(file, g.line, g.column, "the gains name a joint '" + g.name + "' that the character does not have");

  CreatureDef c;
  c.name = opt.name;
  c.root = 0;
  c.motor = Motor::PD;
  c.stop_margin = 0.01;
  // Joint positions at rest (DeepMimic frame): every frame unturned, so attach points add up.
  std::vector<Vec3> joint_pos(fj.size());
  for (size_t i = 0; i < fj.size(); ++i) {
    const Vec3 p = fj[i].parent >= 0 ? joint_pos[static_cast<size_t>(fj[i].parent)] : Vec3{};
    joint_pos[i] = {p.x + fj[i].attach.x, p.y + fj[i].attach.y, p.z + fj[i].attach.z};
  }
  for (size_t i = 0; i < bodies.items.size(); ++i) {
    const Json& e = bodies.items[i];
    const std::string where = "BodyDefs[" + std::to_string(i) + "]";
    require_object(file, e, where);
    if (integer(file, e, "ID", where) != static_cast<int>(i))
      fail_at(file, member(file, e, "ID", where), where + ": \"ID\" must be " + std::to_string(i) + " (the joint it moves)");
    for (const char* k : {"AttachThetaX", "AttachThetaY", "AttachThetaZ"})
      if (number_or(file, e, k, 0.0, where) != 0.0)
        fail_at(file, member(file, e, k, where), where + ": a non-zero \"" + std::string(k) +
                                                     "\" (a turned body frame) is not supported");
    BodyDef b;
    b.name = fj[i].name;
    b.parent = fj[i].parent;
    b.source_name = fj[i].name;
    const std::string shape = text(file, e, "Shape", where);
    const double p0 = number(file, e, "Param0", where), p1 = number(file, e, "Param1", where),
                 p2 = number(file, e, "Param2", where);
    auto positive = [&](const char* k, double v) {
      if (!(v > 0) || v > 1000) fail_at(file, member(file, e, k, where), where + ": \"" + k + "\" must be in (0, 1000] m");
    };
    if (shape == "sphere") {
      positive("Param0", p0);
      b.shape = Shape::Sphere;
      b.size = {p0, p0, p0};
    } else if (shape == "capsule") {
      positive("Param0", p0);
      if (!(p1 >= 0) || p1 > 1000)
        fail_at(file, member(file, e, "Param1", where), where + ": \"Param1\" (the length between the caps) must be in [0, 1000] m");
      b.shape = Shape::Capsule;
      b.size = {p0, p1 + p0, p0};
    } else if (shape == "box") {
      positive("Param0", p0), positive("Param1", p1), positive("Param2", p2);
      b.shape = Shape::Box;
      b.size = {p2, p1, p0};  // turned: the file's X extent lies along Z
    } else {
      fail_at(file, member(file, e, "Shape", where),
              where + ": unknown shape \"" + shape + "\" (expected sphere, capsule or box)");
    }
    b.mass = number(file, e, "Mass", where);
    if (!(b.mass > 0) || b.mass > 1e9) fail_at(file, member(file, e, "Mass", where), where + ": \"Mass\" must be in (0, 1e9] kg");
    const Vec3 attach{number(file, e, "AttachX", where), number(file, e, "AttachY", where), number(file, e, "AttachZ", where)};
    const Vec3 centre{joint_pos[i].x + attach.x, joint_pos[i].y + attach.y, joint_pos[i].z + attach.z};
    b.position = turn(centre);
    b.source_origin = turn(joint_pos[i]);
    c.bodies.push_back(std::move(b));
  }
  for (size_t i = 1; i < fj.size(); ++i) {
    const FileJoint& f = fj[i];
    JointDef j;
    j.name = f.name;
    j.body1 = f.parent;
    j.body2 = static_cast<int>(i);
    j.anchor = turn(joint_pos[i]);
    // Axes whose ODE angle is DeepMimic's rotation about the same axis (ODE's angle is the
    // parent's right-handed turn relative to the child): the file's Z (evomotion's -X) as +X,
    // its Y as -Y, its X (evomotion's +Z) as -Z; a ball's middle axis is axis 2 x axis 0 = -Y.
    if (f.type == "spherical") {
      j.type = JointType::Ball;
      j.axis[0] = {1, 0, 0}, j.axis[1] = {0, -1, 0}, j.axis[2] = {0, 0, -1};
      j.axis_label[0] = "x", j.axis_label[1] = "y", j.axis_label[2] = "z";
      j.lo[0] = f.lo[2], j.hi[0] = f.hi[2];
      j.lo[1] = std::max(f.lo[1], -kTwistLimit), j.hi[1] = std::min(f.hi[1], kTwistLimit);
      j.lo[2] = f.lo[0], j.hi[2] = f.hi[0];
      for (int a = 0; a < 3; ++a) j.fmax[a] = f.torque;
    } else if (f.type == "revolute") {
      j.type = JointType::Hinge;
      j.axis[0] = {1, 0, 0};
      j.axis_label[0] = "x";
      j.lo[0] = f.lo[0], j.hi[0] = f.hi[0];
      j.fmax[0] = f.torque;
    } else {
      j.type = JointType::Fixed;
    }
    for (const DeepMimicGain& g : opt.gains)
      if (g.name == f.name && g.kd > 0) j.kp = g.kp, j.kd = g.kd;
    const int ji = static_cast<int>(c.joints.size());
    for (int a = 0; a < j.axes(); ++a) c.dofs.push_back({f.name + "-" + j.axis_label[a], ji, a});
    c.joints.push_back(std::move(j));
  }
  static_assert(kTwistLimit < kHalfPi);
  // Rest on the floor: lift the lowest point of any solid to y = lift.
  double lowest = INFINITY;
  for (const BodyDef& b : c.bodies) lowest = std::min(lowest, b.position.y - 0.5 * b.size.y);
  const double dy = opt.lift - lowest;
  for (BodyDef& b : c.bodies) b.position.y += dy, b.source_origin.y += dy;
  for (JointDef& j : c.joints) j.anchor.y += dy;
  for (size_t i = 0; i < c.bodies.size(); ++i)
    if (c.bodies[i].position.y - 0.5 * c.bodies[i].size.y <= opt.lift + opt.foot_tolerance) c.feet.push_back(static_cast<int>(i));
  validate(c);
  return c;
}

CreatureDef read_deepmimic_character_file(const std::string& path, DeepMimicOptions options) {
  if (options.name == "deepmimic") options.name = std::filesystem::path(path).stem().string();
  return read_deepmimic_character(evo::read_file(path), path, options);
}

namespace {

Quat qmul(const Quat& a, const Quat& b) {
  return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
          a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}
Vec3 add(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
Vec3 sub(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Vec3 rotate(const Quat& q, Vec3 v) {
  const Vec3 u{q.x, q.y, q.z};
  auto cross = [](Vec3 a, Vec3 b) { return Vec3{a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; };
  const Vec3 c = cross(u, v);
  const Vec3 t{2 * c.x, 2 * c.y, 2 * c.z};
  const Vec3 d = cross(u, t);
  return {v.x + q.w * t.x + d.x, v.y + q.w * t.y + d.y, v.z + q.w * t.z + d.z};
}

// Checks that `c` has the shape read_deepmimic_character gives: body 0 the root, joint k
// between body k + 1 and its parent.
void require_deepmimic_figure(const CreatureDef& c, const std::string& subr) {
  auto fail = [&](const std::string& why) {
    throw evo::UsageError(subr + ": creature '" + c.name + "' is not a DeepMimic figure (" + why + ")");
  };
  if (c.bodies.empty() || c.root != 0 || c.bodies[0].parent != -1) fail("body 0 must be the root");
  if (c.joints.size() + 1 != c.bodies.size()) fail("it needs one joint per body but the root");
  for (size_t k = 0; k < c.joints.size(); ++k) {
    const JointDef& j = c.joints[k];
    if (j.body2 != static_cast<int>(k) + 1 || j.body1 != c.bodies[k + 1].parent)
      fail("joint '" + j.name + "' must join body " + std::to_string(k + 1) + " to its parent");
    if (j.type == JointType::Universal) fail("joint '" + j.name + "' is universal");
  }
  for (const BodyDef& b : c.bodies)
    if (b.orientation != Quat{}) fail("body '" + b.name + "' rests turned");
}

}  // namespace

int deepmimic_frame_width(const CreatureDef& c) {
  int w = 1 + 3 + 4;
  for (const JointDef& j : c.joints) w += j.type == JointType::Ball ? 4 : j.type == JointType::Hinge ? 1 : 0;
  return w;
}

ReferenceClip read_deepmimic_motion(std::string_view source, const CreatureDef& c, const std::string& file,
                                    const std::string& name) {
  require_deepmimic_figure(c, "read_deepmimic_motion");
  validate(c);
  const Json doc = detail::parse_json(source, file);
  require_object(file, doc, "a DeepMimic motion file");
  bool wrap = false;
  if (const Json* loop = doc.find("Loop")) {
    if (loop->type != Json::Type::String || (loop->string != "wrap" && loop->string != "none"))
      fail_at(file, *loop, "\"Loop\" must be \"wrap\" or \"none\"");
    wrap = loop->string == "wrap";
  }
  const Json& frames = array(file, doc, "Frames", "the motion file");
  const size_t nf = frames.items.size();
  if (nf == 0) fail_at(file, frames, "\"Frames\" must list at least one frame");
  if (wrap && nf < 2) fail_at(file, frames, "a \"wrap\" clip needs at least two frames (its last ends the cycle)");
  const int width = deepmimic_frame_width(c);
  const size_t nb = c.bodies.size();
  std::vector<Quat> poses(nf * nb);
  std::vector<Vec3> root_joint(nf);
  double frame_time = 0.0;
  for (size_t f = 0; f < nf; ++f) {
    const Json& row = frames.items[f];
    const std::string where = "frame " + std::to_string(f);
    if (row.type != Json::Type::Array) fail_at(file, row, where + " must be an array, not " + Json::type_name(row.type));
    if (row.items.size() != static_cast<size_t>(width))
      fail_at(file, row, where + " has " + std::to_string(row.items.size()) + " values; figure '" + c.name + "' needs " +
                             std::to_string(width) +
                             " (duration, root position x y z, root quaternion w x y z, then per joint a spherical "
                             "joint's quaternion w x y z or a revolute joint's angle)");
    for (const Json& v : row.items)
      if (v.type != Json::Type::Number) fail_at(file, v, where + ": expected a number, not " + Json::type_name(v.type));
    const double duration = row.items[0].number;
    if (f + 1 < nf || nf == 1) {
      if (!(duration >= 1e-4 && duration <= 10.0))
        fail_at(file, row.items[0], where + ": the duration must be in [1e-4, 10] s, not " + std::to_string(duration));
      if (f == 0) frame_time = duration;
      else if (std::fabs(duration - frame_time) > 1e-6)
        fail_at(file, row.items[0], where + ": the duration " + std::to_string(duration) +
                                        " s differs from frame 0's " + std::to_string(frame_time) +
                                        " s (evomotion's clips have one frame time)");
    }
    size_t k = 1;
    const Vec3 p{row.items[1].number, row.items[2].number, row.items[3].number};
    if (std::fabs(p.x) > 1e4 || std::fabs(p.y) > 1e4 || std::fabs(p.z) > 1e4)
      fail_at(file, row.items[1], where + ": the root position must be within 1e4 m");
    root_joint[f] = turn(p);
    k = 4;
    auto quat = [&](const std::string& what) {
      const Json& at = row.items[k];
      const double w = row.items[k].number, x = row.items[k + 1].number, y = row.items[k + 2].number,
                   z = row.items[k + 3].number;
      k += 4;
      const double n = std::sqrt(w * w + x * x + y * y + z * z);
      if (!(std::fabs(n - 1.0) <= 0.01))
        fail_at(file, at, where + ": " + what + " has norm " + std::to_string(n) +
                              "; expected a unit quaternion w x y z (norms within 0.01 of 1 are normalised)");
      const Vec3 v = turn({x / n, y / n, z / n});
      return Quat{w / n, v.x, v.y, v.z};
    };
    Quat* world = &poses[f * nb];
    world[0] = quat("the root quaternion");
    for (size_t j = 0; j < c.joints.size(); ++j) {
      const JointDef& jd = c.joints[j];
      Quat local;
      if (jd.type == JointType::Ball) {
        local = quat("joint '" + jd.name + "''s quaternion");
      } else if (jd.type == JointType::Hinge) {
        // DeepMimic turns a revolute joint about its Z, evomotion's -X.
        local = axis_angle(turn({0.0, 0.0, 1.0}), row.items[k].number);
        ++k;
      }
      world[j + 1] = qmul(world[static_cast<size_t>(c.bodies[j + 1].parent)], local);
    }
  }
  // Each body's orientation is its rotation from the rest pose: DeepMimic's bodies rest unturned.

  ReferenceClip out;
  out.name = name;
  out.frame_time = frame_time;
  out.frames = static_cast<int>(nf);
  out.wrap = wrap;
  if (wrap) out.cycle_shift = sub(root_joint.back(), root_joint.front());
  out.angles = detail::posed_dof_angles(c, poses);
  for (double a : out.angles)
    if (!std::isfinite(a)) throw evo::UsageError("read_deepmimic_motion: '" + file + "': a pose gives a non-finite joint angle");
  // The bodies where the frames put them: each joint rides on its parent, each body on its joint.
  const BodyDef& r = c.bodies[0];
  std::vector<double> lowest(nb, INFINITY);
  std::vector<Vec3> joint_at(nb), centres(nf);
  for (size_t f = 0; f < nf; ++f) {
    const Quat* world = &poses[f * nb];
    for (size_t i = 0; i < nb; ++i) {
      const BodyDef& b = c.bodies[i];
      joint_at[i] = b.parent < 0 ? root_joint[f]
                                 : add(joint_at[static_cast<size_t>(b.parent)],
                                       rotate(world[b.parent], sub(b.source_origin, c.bodies[static_cast<size_t>(b.parent)].source_origin)));
      const Vec3 centre = add(joint_at[i], rotate(world[i], sub(b.position, b.source_origin)));
      if (i == 0) centres[f] = centre;
      lowest[i] = std::min(lowest[i], detail::lowest_corner(b, centre, world[i]));
    }
    out.root_up.push_back(rotate(world[0], Vec3{0.0, 1.0, 0.0}));
    out.root_turn.push_back(world[0]);
  }
  const Vec3 shift{r.position.x - centres[0].x, 0.0, r.position.z - centres[0].z};
  for (const Vec3& p : centres) out.root.push_back(add(p, shift));
  if (!c.feet.empty()) {
    double floor = INFINITY;
    for (int ft : c.feet) floor = std::min(floor, lowest[static_cast<size_t>(ft)]);
    for (size_t i = 0; i < nb; ++i)
      if (!c.is_foot(static_cast<int>(i)) && lowest[i] < floor + 0.03) out.grounded.push_back(static_cast<int>(i));
  }
  detail::start_at(c, out, 0.0);
  return out;
}

ReferenceClip read_deepmimic_motion_file(const std::string& path, const CreatureDef& c) {
  return read_deepmimic_motion(evo::read_file(path), c, path, std::filesystem::path(path).stem().string());
}

}  // namespace evo::sim
