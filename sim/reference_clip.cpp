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

}  // namespace

namespace detail {

void pose_bodies(const CreatureDef& c, Vec3 root_centre, const Quat& turn, const double* angles, bool clamp,
                 std::vector<Vec3>& centre, std::vector<Quat>& orientation) {
  const size_t nb = c.bodies.size();
  std::vector<int> joint_of(nb, -1);
  for (size_t j = 0; j < c.joints.size(); ++j) joint_of[static_cast<size_t>(c.joints[j].body2)] = static_cast<int>(j);
  std::vector<double> theta(kMaxJointAxes * c.joints.size(), 0.0);
  for (size_t d = 0; d < c.dofs.size(); ++d) {
    const DofDef& dof = c.dofs[d];
    const JointDef& j = c.joints[static_cast<size_t>(dof.joint)];
    // The motors' own clamp: inside the stops by stop_margin.
    theta[kMaxJointAxes * static_cast<size_t>(dof.joint) + static_cast<size_t>(dof.axis)] =
        clamp ? target_angle(angles[d], j.lo[dof.axis], j.hi[dof.axis], c.stop_margin) : angles[d];
  }
  std::vector<Quat> turned(nb);  // each body's rotation from its initial orientation
  centre.assign(nb, Vec3{});
  orientation.assign(nb, Quat{});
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
      centre[i] = root_centre;
    } else {
      const size_t p = static_cast<size_t>(b.parent);
      const BodyDef& pb = c.bodies[p];
      const int ji = joint_of[i];
      Quat local;
      Vec3 pivot = b.position;  // a body without a joint rides on its parent
      if (ji >= 0) {
        const JointDef& j = c.joints[static_cast<size_t>(ji)];
        const double* t = &theta[kMaxJointAxes * static_cast<size_t>(ji)];
        pivot = j.anchor;
        if (j.axes() > 0) local = axis_angle(j.axis[0], -t[0]);
        if (j.axes() > 1) local = qmul(local, axis_angle(j.axis[1], -t[1]));
        if (j.axes() > 2) local = qmul(local, axis_angle(j.axis[2], -t[2]));
      }
      turned[i] = qmul(turned[p], local);
      const Vec3 at = add(centre[p], rotate(turned[p], sub(pivot, pb.position)));
      centre[i] = add(at, rotate(turned[i], sub(b.position, pivot)));
    }
    done[i] = 1;
  }
  for (size_t i = 0; i < nb; ++i) {
    if (!done[i]) throw evo::UsageError("creature '" + c.name + "': body '" + c.bodies[i].name + "' is not in the root's tree");
    orientation[i] = qmul(turned[i], c.bodies[i].orientation);
  }
}

namespace {

// The clip's pose at time t: every DOF at the clip's angle (clamped inside the stops or not).
void clip_pose(const CreatureDef& c, const ReferenceClip& clip, double t, bool clamp, std::vector<Vec3>& centre,
               std::vector<Quat>& orientation) {
  const size_t n = c.dofs.size();
  std::vector<double> angles(n);
  for (size_t d = 0; d < n; ++d) angles[d] = clip.angle(static_cast<int>(d), t);
  pose_bodies(c, clip.root_at(t), clip.root_turn_at(t), angles.data(), clamp, centre, orientation);
}

// The clip's time step for velocities (s): central differences over +-kVelocityStep.
constexpr double kVelocityStep = 1e-3;

}  // namespace

void start_state(const CreatureDef& c, const ReferenceClip& clip, double t, std::vector<Vec3>& position,
                 std::vector<Quat>& orientation, std::vector<Vec3>* linear, std::vector<Vec3>* angular) {
  if (clip.frames <= 0) throw evo::UsageError("creature '" + c.name + "': a start in the clip needs a reference clip");
  std::vector<Vec3> centre;
  clip_pose(c, clip, t, true, centre, orientation);
  // Lift (or lower) the figure so that its lowest box corner is where the initial pose's is.
  double posed = INFINITY, rest = INFINITY;
  for (size_t i = 0; i < c.bodies.size(); ++i) {
    const BodyDef& b = c.bodies[i];
    posed = std::min(posed, lowest_corner(b, centre[i], orientation[i]));
    rest = std::min(rest, lowest_corner(b, b.position, b.orientation));
  }
  const double lift = rest - posed;
  for (Vec3& p : centre) p = add(p, Vec3{0.0, lift, 0.0});
  for (Quat& q : orientation) {
    const double m = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
    q = {q.w / m, q.x / m, q.y / m, q.z / m};
  }
  position = std::move(centre);
  if (!linear && !angular) return;
  // Velocities: the clip as it is (not clamped), by central differences (one-sided at t < h).
  const double h = kVelocityStep;
  const double t0 = t >= h ? t - h : t, t1 = t + h;
  std::vector<Vec3> c0, c1;
  std::vector<Quat> q0, q1;
  clip_pose(c, clip, t0, false, c0, q0);
  clip_pose(c, clip, t1, false, c1, q1);
  const double dt = t1 - t0;
  const size_t nb = c.bodies.size();
  if (linear) {
    linear->assign(nb, Vec3{});
    for (size_t i = 0; i < nb; ++i) (*linear)[i] = mul(sub(c1[i], c0[i]), 1.0 / dt);
  }
  if (angular) {
    angular->assign(nb, Vec3{});
    for (size_t i = 0; i < nb; ++i) {
      // The world-frame turn from q0 to q1: q1 = d q0, d = q1 conj(q0).
      Quat d = qmul(q1[i], Quat{q0[i].w, -q0[i].x, -q0[i].y, -q0[i].z});
      if (d.w < 0) d = {-d.w, -d.x, -d.y, -d.z};
      const double s = std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
      const double angle = 2.0 * std::atan2(s, d.w);
      (*angular)[i] = s > 0 ? mul(Vec3{d.x, d.y, d.z}, angle / (s * dt)) : Vec3{};
    }
  }
}

void start_at(const CreatureDef& c, ReferenceClip& clip, double t) {
  std::vector<Vec3> position;
  std::vector<Quat> orientation;
  start_state(c, clip, t, position, orientation, nullptr, nullptr);
  clip.start_position = std::move(position);
  clip.start_orientation = std::move(orientation);
}

}  // namespace detail

namespace {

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

ReferenceClip reference_clip(const CreatureDef& c, const BvhSkeleton& source_clip, const std::string& name) {
  const std::string at = "reference clip '" + name + "' for creature '" + c.name + "': ";
  validate(c);
  // A figure with folded joints (bvh_to_creature's fold): the clip without them, as the
  // figure's source skeleton is the file's hierarchy without them (docs/bvh.md, "Folding joints").
  BvhSkeleton folded_clip;
  if (!c.folded_joints.empty()) {
    std::vector<std::string> present;
    for (const std::string& f : c.folded_joints)
      if (source_clip.joint_index(f) > 0) present.push_back(f);
    folded_clip = fold_bvh_skeleton(source_clip, present, "reference_clip");
  }
  const BvhSkeleton& clip = c.folded_joints.empty() ? source_clip : folded_clip;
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
  std::vector<Quat> root_turn(static_cast<size_t>(clip.frames));  // the root's rotation per frame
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
      if (static_cast<int>(i) == c.root) root_turn[static_cast<size_t>(f)] = world[i];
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
  out.root_turn = root_turn;
  detail::start_at(c, out, 0.0);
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

RunRecord play_clip(const TaskDef& task, FrameSink* sink) {
  const CreatureDef& c = task.creature;
  const ReferenceClip& clip = c.reference;
  const std::string at = "play_clip: creature '" + c.name + "': ";
  if (clip.frames <= 0) throw evo::UsageError(at + "has no reference clip");
  if (clip.root_turn.size() != static_cast<size_t>(clip.frames))
    throw evo::UsageError(at + "its reference clip '" + clip.name + "' has no root turns");
  const SceneDef& scene = task.scene;
  if (scene.has_start_height || scene.has_start_z || scene.has_start_rotation)
    throw evo::UsageError(at + "scene '" + scene.name + "' moves the creature at its start; a clip plays where it is");
  validate(c);
  const size_t nd = c.dofs.size(), nb = c.bodies.size();
  const Vec3 o = scene.creature_offset;
  std::vector<double> angles(nd);
  std::vector<Vec3> centre;
  std::vector<Quat> orientation;
  std::vector<BodyTransform> frame(nb);
  RunRecord rec;
  rec.steps = task.episode.max_steps;
  if (sink) sink->begin(c, scene);
  for (int k = 0; k <= task.episode.max_steps; ++k) {
    const double t = k * task.world.step;
    for (size_t d = 0; d < nd; ++d) angles[d] = clip.angle(static_cast<int>(d), t);
    detail::pose_bodies(c, clip.root_at(t), clip.root_turn_at(t), angles.data(), false, centre, orientation);
    for (size_t i = 0; i < nb; ++i) {
      const Quat& q = orientation[i];
      const double m = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
      frame[i] = {add(centre[i], o), Quat{q.w / m, q.x / m, q.y / m, q.z / m}};
    }
    const Vec3 root = frame[static_cast<size_t>(c.root)].position;
    if (k == 0) rec.start_pos = rec.min_pos = rec.max_pos = root;
    rec.final_pos = root;
    rec.min_pos = {std::min(rec.min_pos.x, root.x), std::min(rec.min_pos.y, root.y), std::min(rec.min_pos.z, root.z)};
    rec.max_pos = {std::max(rec.max_pos.x, root.x), std::max(rec.max_pos.y, root.y), std::max(rec.max_pos.z, root.z)};
    if (sink) sink->frame(k, t, frame);
  }
  rec.reference_final_pos = clip.root_at(rec.steps * task.world.step);
  if (sink) sink->end(rec);
  return rec;
}

}  // namespace evo::sim
