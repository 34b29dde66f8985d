// The episode's senses and its gait control: what the step loop reads for the controller
// (Episode::read_sensors, one case per sensor kind), joint angles, the gait state machine,
// SIMBICON's leg choice and torques, and the power of a step (Episode::joint_energy). The
// step loop itself is sim/episode.cpp.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "sim/binding.hpp"
#include "sim/constraints.hpp"
#include "sim/episode.hpp"
#include "sim/ode_world.hpp"
#include "sim/recording.hpp"
#include "sim/sim.hpp"

namespace evo::sim::detail {

namespace {

Vec3 rotate_by(const dReal* r, Vec3 v) {
  return {r[0] * v.x + r[1] * v.y + r[2] * v.z, r[4] * v.x + r[5] * v.y + r[6] * v.z,
          r[8] * v.x + r[9] * v.y + r[10] * v.z};
}
Vec3 cross3(Vec3 a, Vec3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
double dot3(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

// The anchor of joint j (world).
void joint_anchor(dJointID j, JointType type, double out[3]) {
  dVector3 a = {0, 0, 0, 0};
  switch (type) {
    case JointType::Hinge: dJointGetHingeAnchor(j, a); break;
    case JointType::Universal: dJointGetUniversalAnchor(j, a); break;
    case JointType::Ball: dJointGetBallAnchor(j, a); break;
    case JointType::Fixed: break;
  }
  out[0] = a[0], out[1] = a[1], out[2] = a[2];
}

}  // namespace

// ODE's Euler angles (dxJointAMotor::computeEulerAngles, ODE 0.16) from the bodies' rotations now.
void Episode::euler_angles(size_t j, double out[3]) const {
  const EulerFrame& e = euler_[j];
  const dReal* r1 = dBodyGetRotation(bodies_[static_cast<size_t>(cd_.joints[j].body1)].get());
  const dReal* r2 = dBodyGetRotation(bodies_[static_cast<size_t>(cd_.joints[j].body2)].get());
  const Vec3 ax0 = rotate_by(r1, e.axis0), ax2 = rotate_by(r2, e.axis2);
  Vec3 ax1 = cross3(ax2, ax0);
  const double n = std::sqrt(dot3(ax1, ax1));
  ax1 = {ax1.x / n, ax1.y / n, ax1.z / n};
  const Vec3 ref1 = rotate_by(r1, e.ref1), ref2 = rotate_by(r2, e.ref2);
  out[0] = -std::atan2(dot3(ax2, cross3(ax0, ref1)), dot3(ax2, ref1));
  out[1] = -std::atan2(dot3(ax2, ax0), dot3(ax2, cross3(ax0, ax1)));
  out[2] = -std::atan2(dot3(ref2, ax1), dot3(ref2, cross3(ax1, ax2)));
}

void Episode::stance_ankle(double out[3]) const {
  const int f = stance_ < 0 ? 0 : 1;
  if (ankle_[f] >= 0) {
    joint_anchor(joints_[static_cast<size_t>(ankle_[f])].get(), cd_.joints[static_cast<size_t>(ankle_[f])].type, out);
    return;
  }
  const dReal* p = dBodyGetPosition(bodies_[static_cast<size_t>(foot_[f])].get());
  out[0] = p[0], out[1] = p[1], out[2] = p[2];
}

// SIMBICON's switch (Yin et al. 2007), with the dwell as its dT: the swing foot's touchdown
// (in the step just taken, on the plane or a scene box) after the dwell, or the timeout.
void Episode::update_gait(int k, Recorder& rec) {
  if (!gait_) return;
  const double t = (k - stance_since_) * wd_.step;
  const int swing = foot_[stance_ < 0 ? 1 : 0];
  const bool touchdown = t >= ed_.gait_dwell && env_touched_[static_cast<size_t>(swing)];
  if (touchdown || t >= ed_.gait_timeout) {
    stance_ = -stance_;
    stance_since_ = k;
    if (touchdown) rec.touchdown();
  }
}

void Episode::find_simbicon_legs() {
  const std::string what = "EpisodeDef: the SIMBICON control mode needs ";
  if (!gait_) throw evo::UsageError(what + "the gait sensors (CreatureDef::gait_sensors) for its stance foot");
  for (int f = 0; f < 2; ++f) {
    // Up from the foot to the body whose parent is the root: the thigh.
    int b = foot_[f];
    while (b >= 0 && cd_.bodies[static_cast<size_t>(b)].parent != cd_.root) b = cd_.bodies[static_cast<size_t>(b)].parent;
    int hip = -1;
    for (size_t j = 0; j < cd_.joints.size() && b >= 0; ++j)
      if (cd_.joints[j].body1 == cd_.root && cd_.joints[j].body2 == b) hip = static_cast<int>(j);
    const std::string side = f == 0 ? "left" : "right";
    if (hip < 0)
      throw evo::UsageError(what + "a hip joint between the root and the " + side + " foot's leg; '" + cd_.name +
                            "' has none");
    legs_.hip[f] = hip;
    legs_.thigh[f] = b;
    for (size_t d = 0; d < cd_.dofs.size(); ++d) {
      if (cd_.dofs[d].joint != hip) continue;
      const Vec3 a = cd_.joints[static_cast<size_t>(hip)].axis[cd_.dofs[d].axis];
      const double x = std::fabs(a.x), y = std::fabs(a.y), z = std::fabs(a.z);
      if (x > y && x > z) legs_.pitch_dof[f] = static_cast<int>(d);
      if (z > x && z > y) legs_.roll_dof[f] = static_cast<int>(d);
    }
    if (legs_.pitch_dof[f] < 0 || legs_.roll_dof[f] < 0)
      throw evo::UsageError(what + "DOFs about the lateral (X) and forward (Z) axes at the " + side + " hip '" +
                            cd_.joints[static_cast<size_t>(hip)].name + "'");
    // Those two axes are driven by torques of the mode's own: their motors stay off.
    for (int dof : {legs_.pitch_dof[f], legs_.roll_dof[f]}) set_dof_fmax(dof, 0.0);
  }
  simbicon_ = true;
}

void Episode::set_dof_fmax(int dof, double fmax) {
  const DofLink& l = dofs_[static_cast<size_t>(dof)];
  const int p = dParamFMax + dParamGroup * l.axis;
  if (l.type == JointType::Ball)
    dJointSetAMotorParam(l.joint, p, fmax);
  else if (l.type == JointType::Universal)
    dJointSetUniversalParam(l.joint, p, fmax);
  else
    dJointSetHingeParam(l.joint, dParamFMax, fmax);
}

namespace {

// A world-frame PD torque that turns a body toward a target pitch and roll (the sensors'
// definitions: pitch is the lean of its up axis toward +Z, a rotation about +X; roll toward +X,
// a rotation about -Z), damping its angular velocity about X and Z.
Vec3 lean_torque(const dReal* r, const dReal* w, double pitch_target, double roll_target, double kp, double kd) {
  const double pitch = std::atan2(r[9], r[5]), roll = std::atan2(r[1], r[5]);
  return {kp * (pitch_target - pitch) - kd * w[0], 0.0, -kp * (roll_target - roll) - kd * w[2]};
}

Vec3 clamp_norm(Vec3 t, double limit) {
  const double n = std::sqrt(dot3(t, t));
  if (!(n > limit)) return t;
  const double k = limit / n;
  return {t.x * k, t.y * k, t.z * k};
}

double world_target(double v) { return std::isfinite(v) ? std::clamp(v, -3.14159, 3.14159) : 0.0; }

}  // namespace

// SIMBICON's torques (Yin et al. 2007, section 3): the torso (the root) and the swing thigh
// each turned toward a world-frame lean by a PD torque; the stance hip takes the rest,
// tau_stance = -tau_torso - tau_swing, so that the hips' torques on the root add to tau_torso.
void Episode::simbicon_torques() {
  const int st = stance_ < 0 ? 0 : 1, sw = 1 - st;
  dBodyID root = bodies_[static_cast<size_t>(cd_.root)].get();
  dBodyID thigh_sw = bodies_[static_cast<size_t>(legs_.thigh[sw])].get();
  const Vec3 torso = lean_torque(dBodyGetRotation(root), dBodyGetAngularVel(root),
                                 world_target(outputs_[static_cast<size_t>(legs_.pitch_dof[st])]),
                                 world_target(outputs_[static_cast<size_t>(legs_.roll_dof[st])]), ed_.simbicon_torso_kp,
                                 ed_.simbicon_torso_kd);
  const int hsw = legs_.hip[sw], hst = legs_.hip[st];
  const Vec3 swing = clamp_norm(
      lean_torque(dBodyGetRotation(thigh_sw), dBodyGetAngularVel(thigh_sw),
                  world_target(outputs_[static_cast<size_t>(legs_.pitch_dof[sw])]),
                  world_target(outputs_[static_cast<size_t>(legs_.roll_dof[sw])]), cd_.joint_kp(hsw), cd_.joint_kd(hsw)),
      cd_.joint_fmax(hsw, 0));
  const Vec3 stance = clamp_norm({-torso.x - swing.x, -torso.y - swing.y, -torso.z - swing.z}, cd_.joint_fmax(hst, 0));
  const double t[9] = {torso.x, torso.y, torso.z, swing.x, swing.y, swing.z, stance.x, stance.y, stance.z};
  std::copy(t, t + 9, legs_.torque);
}

// The torques simbicon_torques() computed for this step, on the thighs and (their sum, reversed) the root.
void Episode::apply_simbicon_torques() {
  const int st = stance_ < 0 ? 0 : 1, sw = 1 - st;
  const double* t = legs_.torque;
  dBodyAddTorque(bodies_[static_cast<size_t>(legs_.thigh[sw])].get(), t[3], t[4], t[5]);
  dBodyAddTorque(bodies_[static_cast<size_t>(legs_.thigh[st])].get(), t[6], t[7], t[8]);
  dBodyAddTorque(bodies_[static_cast<size_t>(cd_.root)].get(), -t[3] - t[6], -t[4] - t[7], -t[5] - t[8]);
}

// One pass over the sensor list (CreatureDef::sensors()), one case per kind.
void Episode::read_sensors(int step) {
  for (size_t j = 0; j < joints_.size(); ++j) {
    dJointID jt = joints_[j].get();
    double* angles = &joint_angles_[kMaxJointAxes * j];
    switch (cd_.joints[j].type) {
      case JointType::Hinge: angles[0] = dJointGetHingeAngle(jt); break;
      case JointType::Universal: dJointGetUniversalAngles(jt, &angles[0], &angles[1]); break;
      case JointType::Ball: euler_angles(j, angles); break;
      case JointType::Fixed: break;
    }
  }
  const double t = step * wd_.step;
  double com[3], com_vel[3], sup[3], sup_vel[3];
  if (balance_) balance_state(com, com_vel, sup, sup_vel);
  dBodyID root = bodies_[static_cast<size_t>(cd_.root)].get();
  const dReal* rr = dBodyGetRotation(root);
  // The heading frame of the gait sensors: the root's yaw (its forward axis about world Y).
  const double heading = std::atan2(rr[2], rr[10]);
  const double hs = std::sin(heading), hc = std::cos(heading);
  double ankle[3] = {0, 0, 0};
  if (gait_) stance_ankle(ankle);
  double* in = inputs_.data();
  for (size_t i = 0; i < sensors_.size(); ++i) {
    const Sensor& s = sensors_[i];
    switch (s.kind) {
      case SensorKind::Time: in[i] = t; break;
      case SensorKind::Position: in[i] = dBodyGetPosition(bodies_[static_cast<size_t>(s.index)].get())[s.axis]; break;
      case SensorKind::Angle: in[i] = dof_angle(static_cast<size_t>(s.index)); break;
      case SensorKind::FootContact: in[i] = touched_[static_cast<size_t>(s.index)] ? 1.0 : 0.0; break;
      case SensorKind::Pitch: {  // up axis (r[1], r[5], r[9])
        const dReal* r = dBodyGetRotation(bodies_[static_cast<size_t>(s.index)].get());
        in[i] = std::atan2(r[9], r[5]);
        break;
      }
      case SensorKind::Roll: {
        const dReal* r = dBodyGetRotation(bodies_[static_cast<size_t>(s.index)].get());
        in[i] = std::atan2(r[1], r[5]);
        break;
      }
      case SensorKind::Yaw: {  // forward axis (r[2], r[6], r[10])
        const dReal* r = dBodyGetRotation(bodies_[static_cast<size_t>(s.index)].get());
        in[i] = std::atan2(r[2], r[10]);
        break;
      }
      case SensorKind::Stance: in[i] = stance_; break;
      case SensorKind::StateTime: in[i] = (step - stance_since_) * wd_.step; break;
      case SensorKind::ComStance: {  // heading frame: x left, z forward
        const double dx = com[0] - ankle[0], dz = com[2] - ankle[2];
        in[i] = s.axis == 0 ? dx * hc - dz * hs : dx * hs + dz * hc;
        break;
      }
      case SensorKind::ComStanceVelocity:
        in[i] = s.axis == 0 ? com_vel[0] * hc - com_vel[2] * hs : com_vel[0] * hs + com_vel[2] * hc;
        break;
      case SensorKind::Velocity: in[i] = dBodyGetLinearVel(root)[s.axis]; break;
      case SensorKind::ComOffset: in[i] = com[s.axis] - sup[s.axis]; break;
      case SensorKind::ComVelocity: in[i] = com_vel[s.axis] - sup_vel[s.axis]; break;
      case SensorKind::Phase: in[i] = cd_.reference.phase(t + ed_.clip_start); break;
      case SensorKind::Reference: in[i] = cd_.reference.angle(s.index, t + ed_.clip_start); break;
      case SensorKind::RefVelocity: in[i] = cd_.reference.angle_rate(s.index, t + ed_.clip_start); break;
      case SensorKind::RefPosition: {
        const Vec3 p = cd_.reference.root_at(t + ed_.clip_start);
        const Vec3& o = sd_.creature_offset;  // the clip's path is in the creature's own placement
        in[i] = s.axis == 0 ? p.x + o.x : s.axis == 1 ? p.y + o.y : p.z + o.z;
        break;
      }
      case SensorKind::RefPitch: {
        const Vec3 u = cd_.reference.root_up_at(t + ed_.clip_start);
        in[i] = std::atan2(u.z, u.y);
        break;
      }
      case SensorKind::RefRoll: {
        const Vec3 u = cd_.reference.root_up_at(t + ed_.clip_start);
        in[i] = std::atan2(u.x, u.y);
        break;
      }
    }
  }
}

// |joint torque x joint rate| summed over DOFs (the power of this step).
// The torque a joint applies to its child about the joint's anchor is
// t2 - (anchor - com2) x f2 from ODE's joint feedback; its component along a
// DOF's world axis is that DOF's motor (and stop) torque. The rate about an
// axis is axis . (w1 - w2), as in dJointGetHingeAngleRate.
double Episode::joint_energy() const {
  double power = 0.0;
  for (size_t j = 0; j < joints_.size(); ++j) {
    dJointID jt = joints_[j].get();
    const JointType type = cd_.joints[j].type;
    if (type == JointType::Fixed) continue;
    dVector3 anchor, axis[kMaxJointAxes];
    if (type == JointType::Hinge) {
      dJointGetHingeAnchor2(jt, anchor);
      dJointGetHingeAxis(jt, axis[0]);
    } else if (type == JointType::Universal) {
      dJointGetUniversalAnchor2(jt, anchor);
      dJointGetUniversalAxis1(jt, axis[0]);
      dJointGetUniversalAxis2(jt, axis[1]);
    } else {
      // A ball joint's motor and stop torques act through its AMotor (pure torques, so the
      // force term below is zero): the feedback is the AMotor's.
      dJointGetBallAnchor2(jt, anchor);
      for (int a = 0; a < kMaxJointAxes; ++a) dJointGetAMotorAxis(amotors_[j].get(), a, axis[a]);
    }
    dBodyID b1 = dJointGetBody(jt, 0), b2 = dJointGetBody(jt, 1);
    const dReal* c = dBodyGetPosition(b2);
    const dReal* w1 = dBodyGetAngularVel(b1);
    const dReal* w2 = dBodyGetAngularVel(b2);
    const dJointFeedback& fb = feedback_[j];
    const double r[3] = {anchor[0] - c[0], anchor[1] - c[1], anchor[2] - c[2]};
    const double* f = fb.f2;
    const double t[3] = {fb.t2[0] - (r[1] * f[2] - r[2] * f[1]), fb.t2[1] - (r[2] * f[0] - r[0] * f[2]),
                         fb.t2[2] - (r[0] * f[1] - r[1] * f[0])};
    const double dw[3] = {w1[0] - w2[0], w1[1] - w2[1], w1[2] - w2[2]};
    const int axes = cd_.joints[j].axes();
    for (int a = 0; a < axes; ++a) {
      if (!driven_[kMaxJointAxes * j + static_cast<size_t>(a)]) continue;
      const double* x = axis[a];
      const double torque = t[0] * x[0] + t[1] * x[1] + t[2] * x[2];
      const double rate = dw[0] * x[0] + dw[1] * x[1] + dw[2] * x[2];
      power += std::fabs(torque * rate);
    }
  }
  if (simbicon_) {  // the mode's own hip torques, against the thighs' rates relative to the root
    const dReal* wr = dBodyGetAngularVel(bodies_[static_cast<size_t>(cd_.root)].get());
    const int st = stance_ < 0 ? 0 : 1;
    for (int side = 0; side < 2; ++side) {
      const double* t = legs_.torque + (side == st ? 6 : 3);
      const dReal* w = dBodyGetAngularVel(bodies_[static_cast<size_t>(legs_.thigh[side])].get());
      power += std::fabs(t[0] * (w[0] - wr[0]) + t[1] * (w[1] - wr[1]) + t[2] * (w[2] - wr[2]));
    }
  }
  return power;
}

}  // namespace evo::sim::detail
