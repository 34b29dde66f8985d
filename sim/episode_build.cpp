// sim/episode_build.cpp: building an Episode's ODE world from the definitions (world, creature
// bodies and joints, scene geoms), and reading back what ODE holds (inspect_build).
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "sim/episode.hpp"
#include "sim/ode_world.hpp"
#include "sim/sim.hpp"

namespace evo::sim::detail {

void Episode::build_world() {
  threading_.reset(dThreadingAllocateSelfThreadedImplementation());
  world_.reset(dWorldCreate());
  dWorldID w = world_.get();
  dWorldSetStepThreadingImplementation(w, dThreadingImplementationGetFunctions(threading_.get()), threading_.get());
  dWorldSetGravity(w, wd_.gravity.x, wd_.gravity.y, wd_.gravity.z);
  dWorldSetLinearDamping(w, wd_.linear_damping);
  dWorldSetAngularDamping(w, wd_.angular_damping);
  dWorldSetMaxAngularSpeed(w, wd_.max_angular_speed);
  dWorldSetContactMaxCorrectingVel(w, wd_.contact_max_correcting_vel);
  dWorldSetContactSurfaceLayer(w, wd_.contact_surface_layer);
  dWorldSetCFM(w, wd_.cfm);
  dWorldSetERP(w, wd_.erp);
  dWorldSetAutoDisableFlag(w, 0);
  quick_ = wd_.uses_quickstep(cd_);
  if (quick_) {
    dWorldSetQuickStepNumIterations(w, wd_.quickstep_iterations);
    dWorldSetQuickStepW(w, wd_.quickstep_w);
  }
  contact_group_.reset(dJointGroupCreate(0));
  creature_space_.reset(dSimpleSpaceCreate(nullptr));
  env_space_.reset(dSimpleSpaceCreate(nullptr));
  dSpaceSetCleanup(creature_space_.get(), 0);
  dSpaceSetCleanup(env_space_.get(), 0);

  surface_.mode = dContactBounce;
  if (wd_.soft_cfm_on) surface_.mode |= dContactSoftCFM;
  if (wd_.soft_erp_on) surface_.mode |= dContactSoftERP;
  surface_.mu = wd_.mu < 0 ? dInfinity : wd_.mu;
  // Coulomb friction: each friction row's bound is mu times its contact's normal force (ODE's
  // friction pyramid); without the flag ODE bounds it by mu newtons. An infinite mu needs
  // neither (and its product with a zero normal force would be undefined).
  if (wd_.mu >= 0 && wd_.friction == WorldDef::Friction::Coulomb) surface_.mode |= dContactApprox1;
  surface_.mu2 = wd_.mu2;
  surface_.bounce = wd_.bounce;
  surface_.bounce_vel = wd_.bounce_vel;
  surface_.soft_cfm = wd_.soft_cfm;
  surface_.soft_erp = wd_.soft_erp;
  self_contacts_per_pair_ = wd_.max_contacts_per_pair;
  const int others = wd_.nonfoot_contacts_per_pair > 0 ? wd_.nonfoot_contacts_per_pair : wd_.max_contacts_per_pair;
  contacts_per_pair_.assign(cd_.bodies.size(), others);
  for (int f : cd_.feet) contacts_per_pair_[static_cast<size_t>(f)] = wd_.max_contacts_per_pair;
}

namespace {

Quat quat_mul(const Quat& a, const Quat& b) {
  return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
          a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}

/// `v` rotated by the unit quaternion `q` (q v q*).
Vec3 rotate(const Quat& q, const Vec3& v) {
  const Quat p = quat_mul(quat_mul(q, Quat{0.0, v.x, v.y, v.z}), Quat{q.w, -q.x, -q.y, -q.z});
  return {p.x, p.y, p.z};
}

// The mass of a body as its solid: a box's as before (dMassSetBox with the density, bit for bit
// what every earlier run built), or its BodyDef::mass spread over the solid.
void body_mass(const BodyDef& bd, dMass* m) {
  const double r = 0.5 * bd.size.x;
  switch (bd.shape) {
    case Shape::Box:
      if (bd.mass > 0.0)
        dMassSetBoxTotal(m, bd.mass, bd.size.x, bd.size.y, bd.size.z);
      else
        dMassSetBox(m, bd.density, bd.size.x, bd.size.y, bd.size.z);
      break;
    case Shape::Capsule:  // along the body's Y (ODE's direction 2)
      if (bd.mass > 0.0)
        dMassSetCapsuleTotal(m, bd.mass, 2, r, bd.size.y - bd.size.x);
      else
        dMassSetCapsule(m, bd.density, 2, r, bd.size.y - bd.size.x);
      break;
    case Shape::Sphere:
      if (bd.mass > 0.0)
        dMassSetSphereTotal(m, bd.mass, r);
      else
        dMassSetSphere(m, bd.density, r);
      break;
  }
}

// Sets parameter `p` (dParamLoStop, dParamVel, ...) of axis `axis` of a universal joint or an
// angular motor (ODE numbers the axes' parameter groups dParamGroup apart).
void set_axis_param(dJointID j, bool amotor, int axis, int p, double v) {
  const int q = p + dParamGroup * axis;
  if (amotor)
    dJointSetAMotorParam(j, q, v);
  else
    dJointSetUniversalParam(j, q, v);
}

// v expressed in the frame of a body with rotation matrix r (ODE's 3x4 row-major): r^T v.
Vec3 to_body(const dReal* r, Vec3 v) {
  return {r[0] * v.x + r[4] * v.y + r[8] * v.z, r[1] * v.x + r[5] * v.y + r[9] * v.z,
          r[2] * v.x + r[6] * v.y + r[10] * v.z};
}

}  // namespace

void Episode::build_creature() {
  dWorldID w = world_.get();
  Vec3 off = sd_.creature_offset;
  const Vec3 root_rest = cd_.bodies.at(static_cast<size_t>(cd_.root)).position;
  // A drop start (SceneDef::start_height) lifts every body so that the root starts that high;
  // a start Z (start_z) moves them along Z.
  if (sd_.has_start_height) off.y += sd_.start_height - root_rest.y;
  if (sd_.has_start_z) off.z += sd_.start_z - root_rest.z;
  // A start rotation turns the figure rigidly about the root's centre: each definition point p
  // becomes root + R (p - root), each orientation R q, each joint axis R a.
  const bool turn = sd_.has_start_rotation;
  const Quat turn_by = sd_.start_rotation;
  auto point = [&](const Vec3& p) {
    if (!turn) return p;
    const Vec3 r = rotate(turn_by, Vec3{p.x - root_rest.x, p.y - root_rest.y, p.z - root_rest.z});
    return Vec3{r.x + root_rest.x, r.y + root_rest.y, r.z + root_rest.z};
  };
  auto orientation = [&](const Quat& q) { return turn ? quat_mul(turn_by, q) : q; };
  auto axis = [&](const Vec3& a) { return turn ? rotate(turn_by, a) : a; };
  bodies_.reserve(cd_.bodies.size());
  geoms_.reserve(cd_.bodies.size());
  for (size_t i = 0; i < cd_.bodies.size(); ++i) {
    const BodyDef& bd = cd_.bodies[i];
    bodies_.emplace_back(dBodyCreate(w));
    dBodyID b = bodies_.back().get();
    dMass m;
    body_mass(bd, &m);
    dBodySetMass(b, &m);
    const Vec3 at = point(bd.position);
    dBodySetPosition(b, at.x + off.x, at.y + off.y, at.z + off.z);
    const Quat o = orientation(bd.orientation);
    const dQuaternion q = {o.w, o.x, o.y, o.z};
    dBodySetQuaternion(b, q);
    dSpaceID space = creature_space_.get();
    const double r = 0.5 * bd.size.x;
    geoms_.emplace_back(bd.shape == Shape::Box       ? dCreateBox(space, bd.size.x, bd.size.y, bd.size.z)
                        : bd.shape == Shape::Capsule ? dCreateCapsule(space, r, bd.size.y - bd.size.x)
                                                     : dCreateSphere(space, r));
    dGeomID g = geoms_.back().get();
    dGeomSetBody(g, b);
    if (bd.shape == Shape::Capsule) {
      // ODE's capsule lies along its own Z; the body's capsule along its Y: a quarter turn about X.
      const double h = std::sqrt(0.5);
      const dQuaternion turn = {h, -h, 0.0, 0.0};
      dGeomSetOffsetQuaternion(g, turn);
    }
    // Creature geoms carry 1 + body index; environment geoms carry null.
    dGeomSetData(g, reinterpret_cast<void*>(static_cast<uintptr_t>(i + 1)));
  }
  const size_t nj = cd_.joints.size();
  feedback_.assign(nj, dJointFeedback{});
  joint_angles_.assign(kMaxJointAxes * nj, 0.0);
  euler_.assign(nj, EulerFrame{});
  joints_.reserve(nj);
  amotors_.resize(nj);
  const bool pd = cd_.motor == Motor::PD;
  for (size_t i = 0; i < nj; ++i) {
    const JointDef& jd = cd_.joints[i];
    const int ji = static_cast<int>(i);
    dBodyID b1 = bodies_[static_cast<size_t>(jd.body1)].get(), b2 = bodies_[static_cast<size_t>(jd.body2)].get();
    dJointID j = nullptr;
    switch (jd.type) {
      case JointType::Hinge: j = dJointCreateHinge(w, nullptr); break;
      case JointType::Universal: j = dJointCreateUniversal(w, nullptr); break;
      case JointType::Ball: j = dJointCreateBall(w, nullptr); break;
      case JointType::Fixed: j = dJointCreateFixed(w, nullptr); break;
    }
    joints_.emplace_back(j);
    dJointAttach(j, b1, b2);
    const Vec3 anchor = point(jd.anchor);
    const Vec3 a{anchor.x + off.x, anchor.y + off.y, anchor.z + off.z};
    const Vec3 ax[kMaxJointAxes] = {axis(jd.axis[0]), axis(jd.axis[1]), axis(jd.axis[2])};
    // The PD servo's implicit damping: a motor row with constraint force mixing 1 / kd gives a
    // torque kd (velocity - rate at the end of the step) (sim/creature.hpp, Motor::PD).
    const double cfm = pd ? 1.0 / cd_.joint_kd(ji) : 0.0;
    if (jd.type == JointType::Hinge) {
      dJointSetHingeAnchor(j, a.x, a.y, a.z);
      dJointSetHingeAxis(j, ax[0].x, ax[0].y, ax[0].z);
      dJointSetHingeParam(j, dParamLoStop, jd.lo[0]);
      dJointSetHingeParam(j, dParamHiStop, jd.hi[0]);
      dJointSetHingeParam(j, dParamFMax, cd_.joint_fmax(ji, 0));
      dJointSetHingeParam(j, dParamVel, 0.0);
      if (pd) dJointSetHingeParam(j, dParamCFM, cfm);
      if (cd_.stop_fudge != 1.0) dJointSetHingeParam(j, dParamFudgeFactor, cd_.stop_fudge);
    } else if (jd.type == JointType::Universal || jd.type == JointType::Ball) {
      const bool ball = jd.type == JointType::Ball;
      dJointID pj = j;  // the joint that carries the stops and motors
      if (ball) {
        dJointSetBallAnchor(j, a.x, a.y, a.z);
        // Euler mode: set before the axes, which then fix the reference vectors at rest.
        amotors_[i].reset(dJointCreateAMotor(w, nullptr));
        pj = amotors_[i].get();
        dJointAttach(pj, b1, b2);
        dJointSetAMotorMode(pj, dAMotorEuler);
        dJointSetAMotorAxis(pj, 0, 1, ax[0].x, ax[0].y, ax[0].z);
        dJointSetAMotorAxis(pj, 2, 2, ax[2].x, ax[2].y, ax[2].z);
        // The same frame for the episode's own reading of the angles (read_sensors).
        EulerFrame& e = euler_[i];
        const dReal* r1 = dBodyGetRotation(b1);
        const dReal* r2 = dBodyGetRotation(b2);
        e.axis0 = to_body(r1, ax[0]);
        e.axis2 = to_body(r2, ax[2]);
        e.ref1 = to_body(r1, ax[2]);
        e.ref2 = to_body(r2, ax[0]);
      } else {
        dJointSetUniversalAnchor(j, a.x, a.y, a.z);
        dJointSetUniversalAxis1(j, ax[0].x, ax[0].y, ax[0].z);
        dJointSetUniversalAxis2(j, ax[1].x, ax[1].y, ax[1].z);
      }
      for (int ax = 0; ax < jd.axes(); ++ax) {
        set_axis_param(pj, ball, ax, dParamLoStop, jd.lo[ax]);
        set_axis_param(pj, ball, ax, dParamHiStop, jd.hi[ax]);
      }
      for (int ax = 0; ax < jd.axes(); ++ax) set_axis_param(pj, ball, ax, dParamFMax, cd_.joint_fmax(ji, ax));
      for (int ax = 0; ax < jd.axes(); ++ax) set_axis_param(pj, ball, ax, dParamVel, 0.0);
      if (pd)
        for (int ax = 0; ax < jd.axes(); ++ax) set_axis_param(pj, ball, ax, dParamCFM, cfm);
      if (cd_.stop_fudge != 1.0)
        for (int ax = 0; ax < jd.axes(); ++ax) set_axis_param(pj, ball, ax, dParamFudgeFactor, cd_.stop_fudge);
      j = pj;
    } else {
      dJointSetFixed(j);
    }
    dJointSetFeedback(j, &feedback_[i]);
  }
  // A reference clip's start pose: the joints were set in the initial pose, so from here their
  // angles read the start pose's (ReferenceClip::start_position).
  // A start elsewhere in the clip (EpisodeDef::clip_start, reference state initialisation) or
  // with the clip's velocities: the clip's state at that time (detail::start_state).
  const ReferenceClip& ref = cd_.reference;
  const bool moved = !ref.start_position.empty() && (ed_.clip_start != 0.0 || ed_.clip_velocities);
  std::vector<Vec3> start_position, linear, angular;
  std::vector<Quat> start_orientation;
  if (moved)
    start_state(cd_, ref, ed_.clip_start, start_position, start_orientation, ed_.clip_velocities ? &linear : nullptr,
                ed_.clip_velocities ? &angular : nullptr);
  const std::vector<Vec3>& sp = moved ? start_position : ref.start_position;
  const std::vector<Quat>& so = moved ? start_orientation : ref.start_orientation;
  for (size_t i = 0; i < sp.size(); ++i) {
    const Vec3 p = point(sp[i]);
    const Quat o = orientation(so[i]);
    dBodySetPosition(bodies_[i].get(), p.x + off.x, p.y + off.y, p.z + off.z);
    const dQuaternion q = {o.w, o.x, o.y, o.z};
    dBodySetQuaternion(bodies_[i].get(), q);
    if (!linear.empty()) {
      const Vec3 v = axis(linear[i]), w = axis(angular[i]);
      dBodySetLinearVel(bodies_[i].get(), v.x, v.y, v.z);
      dBodySetAngularVel(bodies_[i].get(), w.x, w.y, w.z);
    }
  }
  dofs_.reserve(cd_.dofs.size());
  driven_.assign(kMaxJointAxes * nj, 0);
  for (const DofDef& d : cd_.dofs) {
    driven_[kMaxJointAxes * static_cast<size_t>(d.joint) + static_cast<size_t>(d.axis)] = 1;
    const JointDef& jd = cd_.joints[static_cast<size_t>(d.joint)];
    const size_t ji = static_cast<size_t>(d.joint);
    DofLink l{};
    l.joint = jd.type == JointType::Ball ? amotors_[ji].get() : joints_[ji].get();
    l.type = jd.type;
    l.axis = d.axis;
    l.joint_index = d.joint;
    l.lo = jd.lo[d.axis];
    l.hi = jd.hi[d.axis];
    l.kp = pd ? cd_.joint_kp(d.joint) : 0.0;
    l.kd = pd ? cd_.joint_kd(d.joint) : 0.0;
    dofs_.push_back(l);
  }
}

void Episode::build_scene() {
  plane_.reset(dCreatePlane(env_space_.get(), 0, 1, 0, 0));
  dGeomSetData(plane_.get(), nullptr);
  boxes_.reserve(sd_.boxes.size());
  box_aabbs_.resize(sd_.boxes.size());
  box_touched_.assign(sd_.boxes.size(), 0);
  for (size_t i = 0; i < sd_.boxes.size(); ++i) {
    const SceneBox& b = sd_.boxes[i];
    boxes_.emplace_back(dCreateBox(env_space_.get(), b.size.x, b.size.y, b.size.z));
    dGeomID g = boxes_.back().get();
    dGeomSetPosition(g, b.position.x, b.position.y, b.position.z);
    const Quat& q = b.orientation;
    if (q != Quat{}) {
      const dQuaternion dq = {q.w, q.x, q.y, q.z};
      dGeomSetQuaternion(g, dq);
    }
    dGeomSetData(g, nullptr);
    dGeomGetAABB(g, box_aabbs_[i].data());
  }
  for (const SceneEnding& e : sd_.endings) {
    std::vector<size_t> tagged;
    if (e.kind == SceneEnding::Kind::Touch)
      for (size_t i = 0; i < sd_.boxes.size(); ++i)
        if (sd_.boxes[i].tag == e.tag) tagged.push_back(i);
    ending_boxes_.push_back(std::move(tagged));
  }
}

BuildReport Episode::report() const {
  BuildReport r;
  for (size_t i = 0; i < bodies_.size(); ++i) {
    dMass m;
    dBodyGetMass(bodies_[i].get(), &m);
    const dReal* p = dBodyGetPosition(bodies_[i].get());
    Vec3 size = cd_.bodies[i].size;
    if (cd_.bodies[i].shape == Shape::Box) {
      dVector3 len;
      dGeomBoxGetLengths(geoms_[i].get(), len);
      size = {len[0], len[1], len[2]};
    }
    r.bodies.push_back({cd_.bodies[i].name, m.mass, {p[0], p[1], p[2]}, size});
  }
  for (size_t i = 0; i < joints_.size(); ++i) {
    dJointID j = joints_[i].get();
    BuildReport::Joint o{};
    o.name = cd_.joints[i].name;
    dVector3 a = {0, 0, 0, 0}, x[kMaxJointAxes] = {{0, 0, 0, 0}, {0, 0, 0, 0}, {0, 0, 0, 0}};
    const int type = dJointGetType(j);
    if (type == dJointTypeHinge) {
      o.type = JointType::Hinge;
      dJointGetHingeAnchor(j, a);
      dJointGetHingeAxis(j, x[0]);
      o.lo[0] = dJointGetHingeParam(j, dParamLoStop);
      o.hi[0] = dJointGetHingeParam(j, dParamHiStop);
      o.fmax[0] = dJointGetHingeParam(j, dParamFMax);
      o.angle[0] = dJointGetHingeAngle(j);
    } else if (type == dJointTypeUniversal) {
      o.type = JointType::Universal;
      dJointGetUniversalAnchor(j, a);
      dJointGetUniversalAxis1(j, x[0]);
      dJointGetUniversalAxis2(j, x[1]);
      o.lo[0] = dJointGetUniversalParam(j, dParamLoStop);
      o.hi[0] = dJointGetUniversalParam(j, dParamHiStop);
      o.lo[1] = dJointGetUniversalParam(j, dParamLoStop2);
      o.hi[1] = dJointGetUniversalParam(j, dParamHiStop2);
      o.fmax[0] = dJointGetUniversalParam(j, dParamFMax);
      o.fmax[1] = dJointGetUniversalParam(j, dParamFMax2);
      dJointGetUniversalAngles(j, &o.angle[0], &o.angle[1]);
    } else if (type == dJointTypeBall) {
      o.type = JointType::Ball;
      dJointGetBallAnchor(j, a);
      dJointID m = amotors_[i].get();
      for (int ax = 0; ax < kMaxJointAxes; ++ax) {
        dJointGetAMotorAxis(m, ax, x[ax]);
        o.lo[ax] = dJointGetAMotorParam(m, dParamLoStop + dParamGroup * ax);
        o.hi[ax] = dJointGetAMotorParam(m, dParamHiStop + dParamGroup * ax);
        o.fmax[ax] = dJointGetAMotorParam(m, dParamFMax + dParamGroup * ax);
        o.angle[ax] = joint_angles_[kMaxJointAxes * i + static_cast<size_t>(ax)];
      }
    } else {
      o.type = JointType::Fixed;
      const JointDef& jd = cd_.joints[i];
      a[0] = jd.anchor.x, a[1] = jd.anchor.y, a[2] = jd.anchor.z;
    }
    o.anchor = {a[0], a[1], a[2]};
    for (int ax = 0; ax < kMaxJointAxes; ++ax) o.axis[ax] = {x[ax][0], x[ax][1], x[ax][2]};
    r.joints.push_back(o);
  }
  r.environment_geoms = dSpaceGetNumGeoms(env_space_.get());
  return r;
}

// The wall-clock budget and Ctrl-C (docs/reliability.md): Interrupted or OutOfTime once the
// run must stop, else Completed. Checked before every step.
}  // namespace evo::sim::detail
