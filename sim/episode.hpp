// sim/episode.hpp: the Episode class, one ODE world built from the definitions and run with a
// controller (private to sim/: sim/episode.cpp runs it, sim/episode_build.cpp builds it).
#pragma once

#include <ode/ode.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "sim/binding.hpp"
#include "sim/ode_world.hpp"
#include "sim/recording.hpp"
#include "sim/sim.hpp"
#include "sim/timing.hpp"

namespace evo::sim::detail {

constexpr int kMaxContacts = 16;

// dWorldQuickStep reorders its constraint rows with dRandInt. Every episode keeps its own
// generator state (detail::quickstep, sim/quickstep_random.cpp), so that a run's reordering
// depends only on its own steps: the same record at any thread count.

// The generator state every episode starts from (ODE's own initial seed is 0).
constexpr uint32_t kQuickStepSeed = 0;

// How one DOF reaches ODE.
struct DofLink {
  dJointID joint;    // the joint carrying its motor: the hinge, the universal joint, a ball's AMotor
  JointType type;    // the JointDef's type (never Fixed)
  int axis;          // 0 .. 2
  int joint_index;   // index into the per-joint angle array
  double lo, hi;     // stops
  double kp, kd;     // Motor::PD gains (0 under Motor::Velocity)
};

// A ball joint's Euler frame, as its AMotor holds it (ODE's dxJointAMotor: axis 0 fixed to
// body1, axis 2 to body2, and the reference vectors set at rest), in the bodies' own frames:
// the episode computes the three angles from the bodies' current rotations itself, because
// ODE's dJointGetAMotorAngle answers the angles cached at the start of the last step.
struct EulerFrame {
  Vec3 axis0, axis2;  // axis 0 in body1's frame, axis 2 in body2's
  Vec3 ref1, ref2;    // axis 2 at rest in body1's frame, axis 0 at rest in body2's
};

// The SIMBICON control mode's figure (EpisodeDef::Control::Simbicon): the two hips and, for
// each, its DOFs about the lateral (pitch), vertical (twist) and forward (roll) axes.
struct SimbiconLegs {
  int hip[2] = {-1, -1};        // joint index: [0] left, [1] right
  int thigh[2] = {-1, -1};      // the hip's child body
  int pitch_dof[2] = {-1, -1};  // DOF about the lateral axis
  int roll_dof[2] = {-1, -1};   // DOF about the forward axis
  double torque[9] = {};        // the last step's torques: torso xyz, swing hip xyz, stance hip xyz (N m)
};

class Episode {
 public:
  Episode(const WorldDef& w, const CreatureDef& c, const SceneDef& s, const EpisodeDef& e, FrameSink* sink)
      : wd_(w), cd_(c), sd_(s), ed_(e), sink_(sink) {
    build_world();
    build_creature();
    build_scene();
    sensors_ = c.sensors();
    std::vector<std::string> names;
    names.reserve(sensors_.size());
    for (const Sensor& s : sensors_) {
      names.push_back(s.name);
      if ((s.kind >= SensorKind::FootContact && s.kind <= SensorKind::ComVelocity) || s.kind == SensorKind::ComStance ||
          s.kind == SensorKind::ComStanceVelocity)
        balance_ = true;
    }
    inputs_.assign(sensors_.size(), 0.0);
    outputs_.assign(c.dofs.size(), 0.0);
    targets_.assign(c.dofs.size(), 0.0);
    channels_ = resolve_trace(c, names, e.trace, e.control == EpisodeDef::Control::Simbicon);
    touched_.assign(c.bodies.size(), 0);
    env_touched_.assign(c.bodies.size(), 0);
    if (c.gait_sensors) {
      gait_ = true;
      stance_ = e.gait_first_stance;
      foot_[0] = c.left_foot();
      foot_[1] = c.right_foot();
      for (size_t j = 0; j < c.joints.size(); ++j)
        for (int f = 0; f < 2; ++f)
          if (c.joints[j].body2 == foot_[f]) ankle_[f] = static_cast<int>(j);
    }
    if (e.control == EpisodeDef::Control::Simbicon) find_simbicon_legs();
    residual_ = e.control == EpisodeDef::Control::Residual && c.reference.frames > 0;
    transforms_.resize(c.bodies.size());
  }

  /// Runs the episode with `ctl` (already checked against the creature).
  ~Episode() {
    // After an OdeFault the self-threaded implementation still lists the
    // interrupted job and asserts if freed: leak that one small object.
    if (faulted_) (void)threading_.release();
  }
  Episode(const Episode&) = delete;
  Episode& operator=(const Episode&) = delete;

  RunRecord run(const evo::Controller& ctl, StepTiming* timing);
  /// Reads back what ODE holds.
  BuildReport report() const;
  /// Poses every body at `q` (one orientation per body) and appends each DOF's angle to `out`.
  void pose_angles(const Quat* q, std::vector<double>& out) {
    for (size_t i = 0; i < bodies_.size(); ++i) {
      const dQuaternion d = {q[i].w, q[i].x, q[i].y, q[i].z};
      dBodySetQuaternion(bodies_[i].get(), d);
    }
    read_sensors(0);
    for (size_t d = 0; d < dofs_.size(); ++d) out.push_back(dof_angle(d));
  }

 private:
  void build_world();
  void build_creature();
  void build_scene();
  void collide_environment();
  static void near_self(void* data, dGeomID a, dGeomID b);
  /// Adds the contact joints of geoms a and b; true if they touch.
  bool add_contacts(dGeomID a, dGeomID b);
  ExitReason check_endings(const dReal* root, bool ground_touched) const;
  void step_world(double dt);
  void read_sensors(int step);
  void balance_state(double com[3], double com_vel[3], double sup[3], double sup_vel[3]) const;
  /// The current angle of DOF d (read by read_sensors).
  double dof_angle(size_t d) const {
    return joint_angles_[kMaxJointAxes * static_cast<size_t>(dofs_[d].joint_index) + static_cast<size_t>(dofs_[d].axis)];
  }
  double joint_energy() const;
  /// A ball joint's three Euler angles from the bodies' current rotations (EulerFrame).
  void euler_angles(size_t j, double out[3]) const;
  /// The gait latch before step k (EpisodeDef::gait_*): flips the stance on a touchdown of
  /// the swing foot after the dwell, or at the timeout.
  void update_gait(int k, Recorder& rec);
  /// The stance foot's ankle (the anchor of its joint to its parent; the foot's centre if it
  /// has none), world coordinates.
  void stance_ankle(double out[3]) const;
  /// SIMBICON's torques for this step (EpisodeDef::Control::Simbicon), from the outputs (think).
  void simbicon_torques();
  /// Adds them to the bodies (act).
  void apply_simbicon_torques();
  /// Sets the motor torque limit of DOF `dof`'s axis.
  void set_dof_fmax(int dof, double fmax);
  /// Finds the hips for the SIMBICON mode; UsageError if the figure has none.
  void find_simbicon_legs();
  uint64_t hash_state(uint64_t h) const;
  ExitReason health() const;
  void emit_frame(int step);

  // The run, one concern a function (Episode::run calls them in this order each step).
  using Clock = std::chrono::steady_clock;
  /// What the endings and constraints compare against, fixed for the run, and the budget.
  struct RunLimits {
    const dReal* root = nullptr;       ///< the root's position (ODE's, live)
    double last_check[3] = {0, 0, 0};  ///< the root at the last inactivity check
    double floor_y = 0, standing_height = 0, inactivity_min_move = 0;
    bool budget = false;               ///< EpisodeDef::wall_seconds applies
    Clock::time_point deadline{};
  };
  RunLimits run_limits() const;
  ExitReason stop_requested(const RunLimits& lim) const;
  void sense(int k, Recorder& rec);
  /// The distance (m) of `root` from the reference clip's root after `steps` steps.
  double clip_root_distance(const dReal* root, int steps) const;
  bool think(StepTiming* timing);
  void record_traces(Recorder& rec) const;
  void act(int k);
  bool advance(StepTiming* timing);
  ExitReason check_rules(int steps, bool ground, RunLimits& lim) const;

  const WorldDef& wd_;
  const CreatureDef& cd_;
  const SceneDef& sd_;
  const EpisodeDef& ed_;
  FrameSink* sink_;

  // Owned ODE handles; destroyed in reverse order: geoms, spaces, joints,
  // bodies, contact group, world, threading implementation.
  Threading threading_;
  World world_;
  JointGroup contact_group_;
  std::vector<Body> bodies_;
  std::vector<Joint> joints_;
  std::vector<Joint> amotors_;            // per joint: a ball joint's angular motor, else null
  std::vector<EulerFrame> euler_;         // per joint: a ball joint's Euler frame
  Space creature_space_;
  Space env_space_;
  std::vector<Geom> geoms_;
  Geom plane_;
  std::vector<Geom> boxes_;               // SceneDef::boxes, in order

  std::vector<dJointFeedback> feedback_;  // one per joint, stable addresses
  std::vector<DofLink> dofs_;
  std::vector<evo::Program> programs_;
  std::vector<Sensor> sensors_;           // CreatureDef::sensors(): what each input slot reads
  bool balance_ = false;                  // some sensor needs the centre of mass and support
  std::vector<double> inputs_, outputs_, targets_;
  std::vector<double> joint_angles_;      // kMaxJointAxes per joint
  std::vector<unsigned char> driven_;     // kMaxJointAxes per joint: the axis is a DOF
  std::vector<Channel> channels_;
  std::vector<unsigned char> touched_;    // per body: touched the plane this step
  std::vector<unsigned char> env_touched_;  // per body: touched the plane or a scene box this step
  std::vector<BodyTransform> transforms_;
  std::array<dContact, kMaxContacts> contacts_{};
  dSurfaceParameters surface_{};
  std::vector<std::array<dReal, 6>> box_aabbs_;  // per scene box (static)
  std::vector<unsigned char> box_touched_;       // per scene box: touched by the creature this step
  std::vector<std::vector<size_t>> ending_boxes_;  // per Touch ending: the boxes carrying its tag
  bool faulted_ = false;  // an OdeFault interrupted a step
  std::vector<int> contacts_per_pair_;    // per body: contact points against the environment
  int self_contacts_per_pair_ = 4;        // creature against creature (self_collision)
  bool nonfoot_touched_ = false;          // a non-foot body touched the environment this step
  uint32_t quickstep_rng_ = kQuickStepSeed;  // this episode's dRand state (QuickStep)
  bool quick_ = false;                    // step with dWorldQuickStep
  bool clip_ = false;                     // a reference clip: each step's pose error is recorded
  // Gait state (CreatureDef::gait_sensors): the latched stance foot and when it last flipped.
  bool gait_ = false;
  int stance_ = 1;                        // -1 left, +1 right
  int stance_since_ = 0;                  // the step at which the stance last flipped
  int foot_[2] = {-1, -1};                // body index: [0] left, [1] right
  int ankle_[2] = {-1, -1};               // joint index of each foot's joint to its parent
  bool simbicon_ = false;                 // EpisodeDef::Control::Simbicon
  bool residual_ = false;                 // EpisodeDef::Control::Residual
  double now_ = 0.0;                      // the clip's time at the step being taken (set by sense)
  SimbiconLegs legs_;
};

}  // namespace evo::sim::detail
