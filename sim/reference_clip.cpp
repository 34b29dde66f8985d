// Reference clips: a BVH clip of a creature's own skeleton, turned into the creature's DOF
// angles frame by frame (what its sensors would read posed as in the clip) and its root path.
// Rules: docs/sim.md, "Reference clips".
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "sim/binding.hpp"
#include "sim/sim.hpp"

namespace evo::sim {

namespace {

Vec3 add(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
Vec3 sub(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Vec3 mul(Vec3 a, double s) { return {a.x * s, a.y * s, a.z * s}; }
double norm(Vec3 a) { return std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z); }
Vec3 cross(Vec3 a, Vec3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
Vec3 rotate(const Quat& q, Vec3 v) {
  const Vec3 u{q.x, q.y, q.z};
  const Vec3 t = mul(cross(u, v), 2.0);
  return add(add(v, mul(t, q.w)), cross(u, t));
}
Quat qmul(const Quat& a, const Quat& b) {
  return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
          a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}

// The start pose of ReferenceClip: the first frame as the creature's joints can take it.
// `turn` is the root body's rotation in the frame (from its initial orientation), `angles`
// the frame's DOF angles. Each joint turns its child about its axes (world, initial pose) by
// minus the angle (ODE's sign: a positive angle turns body1 right-handed relative to body2),
// axis 1 (on the parent) outside axis 2 (on the child); the anchor rides on the parent.
void start_pose(const CreatureDef& c, const Quat& turn, const double* angles, ReferenceClip& out) {
  const size_t nb = c.bodies.size();
  std::vector<int> joint_of(nb, -1);
  for (size_t j = 0; j < c.joints.size(); ++j) joint_of[static_cast<size_t>(c.joints[j].body2)] = static_cast<int>(j);
  std::vector<double> theta(2 * c.joints.size(), 0.0);
  for (size_t d = 0; d < c.dofs.size(); ++d) {
    const DofDef& dof = c.dofs[d];
    const JointDef& j = c.joints[static_cast<size_t>(dof.joint)];
    // The motors' own clamp: inside the stops by stop_margin.
    theta[2 * static_cast<size_t>(dof.joint) + static_cast<size_t>(dof.axis)] =
        detail::target_angle(angles[d], j.lo[dof.axis], j.hi[dof.axis], c.stop_margin);
  }
  std::vector<Quat> turned(nb);  // each body's rotation from its initial orientation
  std::vector<Vec3> centre(nb);
  out.start_position.assign(nb, Vec3{});
  out.start_orientation.assign(nb, Quat{});
  std::vector<char> done(nb, 0);
  // Bodies in an order where a parent comes before its children (validate() holds a tree).
  std::vector<size_t> order;
  order.push_back(static_cast<size_t>(c.root));
  for (size_t k = 0; k < order.size(); ++k)
    for (size_t i = 0; i < nb; ++i)
      if (c.bodies[i].parent == static_cast<int>(order[k]) && static_cast<int>(i) != c.root) order.push_back(i);
  for (size_t i : order) {
    const BodyDef& b = c.bodies[i];
    if (static_cast<int>(i) == c.root) {
      turned[i] = turn;
      centre[i] = b.position;
    } else {
      const size_t p = static_cast<size_t>(b.parent);
      const BodyDef& pb = c.bodies[p];
      const int ji = joint_of[i];
      Quat local;
      Vec3 pivot = b.position;  // a body without a joint rides on its parent
      if (ji >= 0) {
        const JointDef& j = c.joints[static_cast<size_t>(ji)];
        pivot = j.anchor;
        local = axis_angle(j.axis[0], -theta[2 * static_cast<size_t>(ji)]);
        if (j.type == JointType::Universal) local = qmul(local, axis_angle(j.axis[1], -theta[2 * static_cast<size_t>(ji) + 1]));
      }
      turned[i] = qmul(turned[p], local);
      const Vec3 at = add(centre[p], rotate(turned[p], sub(pivot, pb.position)));
      centre[i] = add(at, rotate(turned[i], sub(b.position, pivot)));
    }
    done[i] = 1;
  }
  // Lift (or lower) the figure so that its lowest box corner is where the initial pose's is.
  auto lowest = [&](bool posed) {
    double low = INFINITY;
    for (size_t i = 0; i < nb; ++i) {
      const BodyDef& b = c.bodies[i];
      low = std::min(low, posed ? detail::lowest_corner(b, centre[i], qmul(turned[i], b.orientation))
                                : detail::lowest_corner(b, b.position, b.orientation));
    }
    return low;
  };
  const double lift = lowest(false) - lowest(true);
  for (size_t i = 0; i < nb; ++i) {
    if (!done[i]) throw evo::UsageError("reference clip '" + out.name + "': body '" + c.bodies[i].name + "' is not in the root's tree");
    out.start_position[i] = add(centre[i], Vec3{0.0, lift, 0.0});
    Quat q = qmul(turned[i], c.bodies[i].orientation);
    const double n = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
    out.start_orientation[i] = {q.w / n, q.x / n, q.y / n, q.z / n};
  }
}

// How near the floor (metres) a body's lowest box corner must come for the clip to count as
// putting it on the ground (ReferenceClip::grounded): a kneeling shin's corner is at or below
// the floor, a hand held 10 cm above it is not.
constexpr double kGroundedMargin = 0.03;

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

}  // namespace

ReferenceClip reference_clip(const CreatureDef& c, const BvhSkeleton& clip, const std::string& name) {
  const std::string at = "reference clip '" + name + "' for creature '" + c.name + "': ";
  validate(c);
  for (const BodyDef& b : c.bodies)
    if (b.source_name.empty())
      throw evo::UsageError(at + "the creature was not built from a BVH skeleton (body '" + b.name + "' has no source joint)");
  // The same skeleton: the same joints, in the same order, with the same parents.
  std::vector<std::string> missing, extra, moved;
  for (const BodyDef& b : c.bodies)
    if (clip.joint_index(b.source_name) < 0) missing.push_back(b.source_name);
  for (const BvhJoint& j : clip.joints) {
    bool found = false;
    for (const BodyDef& b : c.bodies) found = found || b.source_name == j.name;
    if (!found) extra.push_back(j.name);
  }
  if (missing.empty() && extra.empty())
    for (size_t i = 0; i < c.bodies.size(); ++i) {
      const BodyDef& b = c.bodies[i];
      const int k = clip.joint_index(b.source_name);
      const int cp = clip.joints[static_cast<size_t>(k)].parent;
      const std::string want = b.parent < 0 ? "" : c.bodies[static_cast<size_t>(b.parent)].source_name;
      const std::string have = cp < 0 ? "" : clip.joints[static_cast<size_t>(cp)].name;
      if (static_cast<size_t>(k) != i || want != have) moved.push_back(b.source_name);
    }
  if (!missing.empty() || !extra.empty() || !moved.empty()) {
    std::string why;
    if (!missing.empty()) why += "joints missing from the clip: " + join(missing);
    if (!extra.empty()) why += std::string(why.empty() ? "" : "; ") + "joints the creature lacks: " + join(extra);
    if (!moved.empty()) why += std::string(why.empty() ? "" : "; ") + "joints with another parent or place: " + join(moved);
    throw evo::UsageError(at + "the clip's skeleton differs from the creature's (" + why + ")");
  }
  if (clip.frames < 1) throw evo::UsageError(at + "the clip has no frames");
  // File units to metres, from the creature's own rest pose.
  double scale = 0.0;
  for (size_t i = 1; i < c.bodies.size() && scale == 0.0; ++i) {
    const double len = norm(clip.joints[i].offset);
    const BodyDef& b = c.bodies[i];
    if (len > 0) scale = norm(sub(b.source_origin, c.bodies[static_cast<size_t>(b.parent)].source_origin)) / len;
  }
  if (!(scale > 0) || !std::isfinite(scale)) scale = 1.0;

  const size_t nb = c.bodies.size();
  const int nch = clip.channel_count();
  std::vector<int> first(nb, 0);
  for (size_t i = 1; i < nb; ++i) first[i] = first[i - 1] + static_cast<int>(clip.joints[i - 1].channels.size());
  std::vector<Quat> poses(static_cast<size_t>(clip.frames) * nb);
  std::vector<Vec3> root_joint(static_cast<size_t>(clip.frames));
  // Per body, the lowest box corner over the clip (the clip's own coordinates), for grounded.
  std::vector<double> lowest(nb, INFINITY);
  std::vector<Vec3> joint_at(nb);
  std::vector<Vec3> root_up(static_cast<size_t>(clip.frames));
  Quat first_turn;  // the root's rotation in frame 0
  for (int f = 0; f < clip.frames; ++f) {
    const double* row = &clip.motion[static_cast<size_t>(f) * static_cast<size_t>(nch)];
    std::vector<Quat> world(nb);
    for (size_t i = 0; i < nb; ++i) {
      const BvhJoint& j = clip.joints[i];
      std::string order;
      double deg[3] = {0, 0, 0};
      Vec3 pos = j.offset;
      for (size_t k = 0; k < j.channels.size(); ++k) {
        const BvhChannel ch = j.channels[k];
        const double v = row[first[i] + static_cast<int>(k)];
        if (bvh_is_rotation(ch)) {
          if (order.size() < 3) deg[order.size()] = v;
          order += static_cast<char>('X' + bvh_channel_axis(ch));
        } else if (i == 0) {
          (bvh_channel_axis(ch) == 0 ? pos.x : bvh_channel_axis(ch) == 1 ? pos.y : pos.z) = v;
        }
      }
      Quat local;
      if (order.size() == 3) {
        local = bvh_euler_to_quat(order, deg);
      } else {
        for (size_t k = 0; k < order.size(); ++k) {
          const Vec3 axis{order[k] == 'X' ? 1.0 : 0.0, order[k] == 'Y' ? 1.0 : 0.0, order[k] == 'Z' ? 1.0 : 0.0};
          local = qmul(local, axis_angle(axis, deg[k] * 3.14159265358979323846 / 180.0));
        }
      }
      world[i] = j.parent < 0 ? local : qmul(world[static_cast<size_t>(j.parent)], local);
      if (i == 0) root_joint[static_cast<size_t>(f)] = mul(pos, scale);
      if (f == 0 && static_cast<int>(i) == c.root) first_turn = world[i];
      poses[static_cast<size_t>(f) * nb + i] = qmul(world[i], c.bodies[i].orientation);
    }
    // The bodies where the clip puts them: each joint rides on its parent's, each box on its
    // joint, turned as in the frame (body i is the clip's joint i, checked above).
    for (size_t i = 0; i < nb; ++i) {
      const BodyDef& b = c.bodies[i];
      const int p = clip.joints[i].parent;
      joint_at[i] = p < 0 ? root_joint[static_cast<size_t>(f)]
                          : add(joint_at[static_cast<size_t>(p)],
                                rotate(world[static_cast<size_t>(p)],
                                       sub(b.source_origin, c.bodies[static_cast<size_t>(p)].source_origin)));
      const Vec3 centre = add(joint_at[i], rotate(world[i], sub(b.position, b.source_origin)));
      lowest[i] = std::min(lowest[i], detail::lowest_corner(b, centre, poses[static_cast<size_t>(f) * nb + i]));
    }
    root_up[static_cast<size_t>(f)] = rotate(poses[static_cast<size_t>(f) * nb + static_cast<size_t>(c.root)], Vec3{0.0, 1.0, 0.0});
    // The root body's centre: its joint's path plus its rest offset from the joint, turned.
    const BodyDef& r = c.bodies[static_cast<size_t>(c.root)];
    root_joint[static_cast<size_t>(f)] = add(root_joint[static_cast<size_t>(f)],
                                             rotate(world[static_cast<size_t>(c.root)], sub(r.position, r.source_origin)));
  }
  ReferenceClip out;
  out.name = name;
  out.frame_time = clip.frame_time;
  out.frames = clip.frames;
  out.angles = detail::posed_dof_angles(c, poses);
  // The path starts where the creature stands; the clip's own start is subtracted.
  const BodyDef& r = c.bodies[static_cast<size_t>(c.root)];
  const Vec3 start = root_joint[0];
  out.root.reserve(root_joint.size());
  for (const Vec3& p : root_joint) out.root.push_back(add(r.position, sub(p, start)));
  out.root_up = root_up;
  for (double& a : out.angles)
    if (!std::isfinite(a)) throw evo::UsageError(at + "a pose gives a non-finite joint angle");
  start_pose(c, first_turn, out.angles.data(), out);
  // Grounded: a body other than a foot whose lowest corner comes within kGroundedMargin of the
  // floor, the lowest any foot's corner reaches in the clip (mocap floors are level).
  if (!c.feet.empty()) {
    double floor = INFINITY;
    for (int ft : c.feet) floor = std::min(floor, lowest[static_cast<size_t>(ft)]);
    for (size_t i = 0; i < nb; ++i)
      if (!c.is_foot(static_cast<int>(i)) && lowest[i] < floor + kGroundedMargin) out.grounded.push_back(static_cast<int>(i));
  }
  return out;
}

}  // namespace evo::sim
