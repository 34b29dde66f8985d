// The episode runner: drives the creature with the controller, checks constraints and the
// health guard, and fills the run record. All mutable physics state lives in an Episode object
// (sim/episode.hpp) on the stack of run_episode; building its world is sim/episode_build.cpp,
// its senses (the sensor read, gait state, SIMBICON's torques, joint energy) sim/episode_sense.cpp.
#include <algorithm>
#include <atomic>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <mutex>
#include <string>
#include <vector>

#include "sim/binding.hpp"
#include "sim/constraints.hpp"
#include "sim/episode.hpp"
#include "sim/ode_world.hpp"
#include "sim/recording.hpp"
#include "sim/sim.hpp"
#include "sim/timing.hpp"

namespace evo::sim::detail {

namespace {

// A cheap, deterministic 64-bit mix of one word into a hash.
inline uint64_t mix(uint64_t h, uint64_t bits) {
  h ^= bits;
  h *= 0x9E3779B97F4A7C15ull;
  return h ^ (h >> 29);
}

}  // namespace

void Episode::step_world(double dt) {
  if (!quick_) {
    dWorldStep(world_.get(), dt);
    return;
  }
  quickstep(world_.get(), dt, quickstep_rng_);
}

bool Episode::add_contacts(dGeomID a, dGeomID b) {
  const uintptr_t ta = reinterpret_cast<uintptr_t>(dGeomGetData(a));
  const uintptr_t tb = reinterpret_cast<uintptr_t>(dGeomGetData(b));
  // Creature geoms carry 1 + body index, environment geoms 0; the environment is always b.
  const bool env = tb == 0;
  const int max = env && ta > 0 ? contacts_per_pair_[ta - 1] : self_contacts_per_pair_;
  const int n = dCollide(a, b, max, &contacts_[0].geom, sizeof(dContact));
  if (n <= 0) return false;
  dWorldID w = world_.get();
  dBodyID ba = dGeomGetBody(a), bb = dGeomGetBody(b);
  for (int i = 0; i < n; ++i) {
    contacts_[static_cast<size_t>(i)].surface = surface_;
    dJointID c = dJointCreateContact(w, contact_group_.get(), &contacts_[static_cast<size_t>(i)]);
    dJointAttach(c, ba, bb);
  }
  if (env && ta > 0) env_touched_[ta - 1] = 1;
  const bool plane = a == plane_.get() || b == plane_.get();
  if (plane) {
    const uintptr_t tag = reinterpret_cast<uintptr_t>(dGeomGetData(a == plane_.get() ? b : a));
    if (tag > 0) touched_[tag - 1] = 1;
  }
  if (env && ta > 0 && !cd_.is_foot(static_cast<int>(ta - 1)) && !cd_.reference.is_grounded(static_cast<int>(ta - 1)))
    nonfoot_touched_ = true;
  return true;
}

// Creature against environment. The environment is one plane and a list of
// static boxes, so a direct loop does what dSpaceCollide2 would (same pairs) without
// its bookkeeping: every creature box is tested against the plane (the box-plane test
// is cheaper than an AABB test), then each scene box in order against every creature
// box whose AABB overlaps it.
void Episode::collide_environment() {
  for (const Geom& g : geoms_) add_contacts(g.get(), plane_.get());
  if (boxes_.empty()) return;
  std::fill(box_touched_.begin(), box_touched_.end(), 0);
  for (size_t i = 0; i < boxes_.size(); ++i) {
    const std::array<dReal, 6>& a = box_aabbs_[i];
    for (const Geom& g : geoms_) {
      dReal box[6];
      dGeomGetAABB(g.get(), box);
      if (box[0] > a[1] || box[1] < a[0] || box[2] > a[3] || box[3] < a[2] || box[4] > a[5] || box[5] < a[4])
        continue;
      if (add_contacts(g.get(), boxes_[i].get())) box_touched_[i] = 1;
    }
  }
}

// The scene's endings after a step, in order: the first that fires, or Completed.
ExitReason Episode::check_endings(const dReal* root, bool ground_touched) const {
  for (size_t k = 0; k < sd_.endings.size(); ++k) {
    const SceneEnding& e = sd_.endings[k];
    if (e.kind == SceneEnding::Kind::Touch) {
      if (!ed_.ground_contact_on) continue;
      bool touched = e.tag == "ground" && ground_touched;
      for (size_t i : ending_boxes_[k]) touched = touched || box_touched_[i];
      if (touched) return e.exit;
    } else {
      const double d = (root[0] - e.point.x) * e.normal.x + (root[1] - e.point.y) * e.normal.y +
                       (root[2] - e.point.z) * e.normal.z;
      if (d >= 0) return e.exit;
    }
  }
  return ExitReason::Completed;
}

void Episode::near_self(void* data, dGeomID a, dGeomID b) {
  dBodyID ba = dGeomGetBody(a), bb = dGeomGetBody(b);
  if (ba && bb && dAreConnected(ba, bb)) return;
  static_cast<Episode*>(data)->add_contacts(a, b);
}

// The centre of mass and the support point (docs/sim.md, "Sensors"): the mean centre of the
// feet that touched the ground in the last step, else of every foot, else the root's centre;
// velocities likewise.
void Episode::balance_state(double com[3], double com_vel[3], double sup[3], double sup_vel[3]) const {
  double m = 0.0;
  for (int a = 0; a < 3; ++a) com[a] = com_vel[a] = sup[a] = sup_vel[a] = 0.0;
  for (size_t i = 0; i < bodies_.size(); ++i) {
    dMass dm;
    dBodyGetMass(bodies_[i].get(), &dm);
    const dReal* p = dBodyGetPosition(bodies_[i].get());
    const dReal* v = dBodyGetLinearVel(bodies_[i].get());
    m += dm.mass;
    for (int a = 0; a < 3; ++a) com[a] += dm.mass * p[a], com_vel[a] += dm.mass * v[a];
  }
  for (int a = 0; a < 3; ++a) com[a] /= m, com_vel[a] /= m;
  int n = 0;
  for (int pass = 0; pass < 2 && n == 0; ++pass)
    for (int f : cd_.feet) {
      if (pass == 0 && !touched_[static_cast<size_t>(f)]) continue;
      const dReal* p = dBodyGetPosition(bodies_[static_cast<size_t>(f)].get());
      const dReal* v = dBodyGetLinearVel(bodies_[static_cast<size_t>(f)].get());
      for (int a = 0; a < 3; ++a) sup[a] += p[a], sup_vel[a] += v[a];
      ++n;
    }
  if (n == 0) {
    const dReal* p = dBodyGetPosition(bodies_[static_cast<size_t>(cd_.root)].get());
    const dReal* v = dBodyGetLinearVel(bodies_[static_cast<size_t>(cd_.root)].get());
    for (int a = 0; a < 3; ++a) sup[a] = p[a], sup_vel[a] = v[a];
    n = 1;
  }
  for (int a = 0; a < 3; ++a) sup[a] /= n, sup_vel[a] /= n;
}


// Per body, the 7 words (position, quaternion) are folded by independent odd
// multipliers (each a bijection, so any bit change shows) and then mixed into
// the running hash: one dependent mix per body keeps this cheap.
uint64_t Episode::hash_state(uint64_t h) const {
  static constexpr uint64_t kOdd[7] = {0x9E3779B97F4A7C15ull, 0xC2B2AE3D27D4EB4Full, 0x165667B19E3779F9ull,
                                       0xD6E8FEB86659FD93ull, 0xFF51AFD7ED558CCDull, 0xC4CEB9FE1A85EC53ull,
                                       0x94D049BB133111EBull};
  for (const Body& b : bodies_) {
    const dReal* p = dBodyGetPosition(b.get());
    const dReal* q = dBodyGetQuaternion(b.get());
    const double v[7] = {p[0], p[1], p[2], q[0], q[1], q[2], q[3]};
    uint64_t fold = 0;
    for (int i = 0; i < 7; ++i) {
      uint64_t bits;
      std::memcpy(&bits, &v[i], sizeof bits);
      fold += (bits ^ (bits >> 31)) * kOdd[i];
    }
    h = mix(h, fold);
  }
  return h;
}

ExitReason Episode::health() const {
  for (const Body& b : bodies_) {
    dBodyID id = b.get();
    const ExitReason r = body_health(dBodyGetPosition(id), dBodyGetQuaternion(id), dBodyGetLinearVel(id),
                                     dBodyGetAngularVel(id), ed_);
    if (r != ExitReason::Completed) return r;
  }
  return ExitReason::Completed;
}

void Episode::emit_frame(int step) {
  for (size_t i = 0; i < bodies_.size(); ++i) {
    const dReal* p = dBodyGetPosition(bodies_[i].get());
    const dReal* q = dBodyGetQuaternion(bodies_[i].get());
    transforms_[i] = {{p[0], p[1], p[2]}, {q[0], q[1], q[2], q[3]}};
  }
  sink_->frame(step, step * wd_.step, transforms_);
}

ExitReason Episode::stop_requested(const RunLimits& lim) const {
  if (episode_interrupt_requested()) return ExitReason::Interrupted;
  if (lim.budget && Clock::now() > lim.deadline) return ExitReason::OutOfTime;
  return ExitReason::Completed;
}

// The root at `root` against the reference clip's root after `steps` steps (the clip's path
// is in the creature's own placement: the scene's offset is added).
double Episode::clip_root_distance(const dReal* root, int steps) const {
  const Vec3 q = cd_.reference.root_at(steps * wd_.step + ed_.clip_start);
  const Vec3& o = sd_.creature_offset;
  const double dx = root[0] - (q.x + o.x), dy = root[1] - (q.y + o.y), dz = root[2] - (q.z + o.z);
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

// Sense: the sensors before step k, and with a reference clip the step's pose error.
void Episode::sense(int k, Recorder& rec) {
  now_ = k * wd_.step + ed_.clip_start;
  update_gait(k, rec);
  read_sensors(k);
  if (!clip_) return;
  const size_t ndof = dofs_.size();
  double e = 0.0;
  for (size_t d = 0; d < ndof; ++d) e += std::fabs(dof_angle(d) - cd_.reference.angle(static_cast<int>(d), k * wd_.step + ed_.clip_start));
  rec.pose_error(e / static_cast<double>(ndof),
                 clip_root_distance(dBodyGetPosition(bodies_[static_cast<size_t>(cd_.root)].get()), k));
}

// Think: one compiled genome per DOF, its value read as radians, gives the DOF's output and
// target angle. False if an output is bad (EpisodeDef::fail_on_saturated_output).
bool Episode::think(StepTiming* timing) {
  const Clock::time_point genome_start = timing ? Clock::now() : Clock::time_point{};
  bool bad = false;
  for (size_t d = 0; d < dofs_.size(); ++d) {
    double v = programs_[d].eval(inputs_.data());
    if (!std::isfinite(v)) {
      if (ed_.fail_on_saturated_output) bad = true;
      v = 0.0;
    } else if (ed_.fail_on_saturated_output && std::fabs(v) >= ed_.output_limit) {
      bad = true;
    }
    outputs_[d] = v;
    // Residual control: the clip's angle at this step's time, plus the genome's correction.
    if (residual_) v += cd_.reference.angle(static_cast<int>(d), now_);
    targets_[d] = target_angle(v, dofs_[d].lo, dofs_[d].hi, cd_.stop_margin);
  }
  if (simbicon_) simbicon_torques();
  if (timing) timing->genome_seconds += std::chrono::duration<double>(Clock::now() - genome_start).count();
  return !bad;
}

// The traced channels' values of this step (EpisodeDef::trace), read after think.
void Episode::record_traces(Recorder& rec) const {
  const dReal* rr = dBodyGetRotation(bodies_[static_cast<size_t>(cd_.root)].get());
  for (size_t c = 0; c < channels_.size(); ++c) {
    const Channel& ch = channels_[c];
    double v = 0.0;
    switch (ch.kind) {
      case ChannelKind::Input: v = inputs_[static_cast<size_t>(ch.index)]; break;
      case ChannelKind::Output: v = outputs_[static_cast<size_t>(ch.index)]; break;
      case ChannelKind::Target: v = targets_[static_cast<size_t>(ch.index)]; break;
      case ChannelKind::Up: v = rr[5]; break;
      case ChannelKind::Forward: v = rr[10]; break;
      case ChannelKind::Torque: v = legs_.torque[ch.index]; break;
    }
    rec.trace(c, v);
  }
}

// Act: each motor's velocity toward its target, bounded by FMax (set at build), and the
// push of step k, if any (EpisodeDef::push_at).
void Episode::act(int k) {
  const double gain = cd_.motor_gain;
  const bool pd = cd_.motor == Motor::PD;
  for (size_t d = 0; d < dofs_.size(); ++d) {
    const DofLink& l = dofs_[d];
    const double err = targets_[d] - dof_angle(d);
    const double vel = pd ? l.kp / l.kd * err : gain * err;
    switch (l.type) {
      case JointType::Hinge: dJointSetHingeParam(l.joint, dParamVel, vel); break;
      case JointType::Universal: dJointSetUniversalParam(l.joint, l.axis == 0 ? dParamVel : dParamVel2, vel); break;
      case JointType::Ball: dJointSetAMotorParam(l.joint, dParamVel + dParamGroup * l.axis, vel); break;
      case JointType::Fixed: break;
    }
  }
  if (simbicon_) apply_simbicon_torques();
  if (ed_.push_force > 0) {
    const Vec3 f = ed_.push_at(k, wd_.step);
    if (f.x != 0.0 || f.z != 0.0) dBodyAddForce(bodies_[static_cast<size_t>(cd_.root)].get(), f.x, f.y, f.z);
  }
}

// Collide (the creature against the environment, and itself if asked), then step the world.
// False if an ODE internal error (OdeFault) interrupted the step: that ends the run like a
// non-finite state, and this world is discarded afterwards and never stepped again.
bool Episode::advance(StepTiming* timing) {
  try {
    dJointGroupEmpty(contact_group_.get());
    std::fill(touched_.begin(), touched_.end(), 0);
    std::fill(env_touched_.begin(), env_touched_.end(), 0);
    nonfoot_touched_ = false;
    collide_environment();
    if (wd_.self_collision) dSpaceCollide(creature_space_.get(), this, &Episode::near_self);
    if (timing) {
      const Clock::time_point t0 = Clock::now();
      step_world(wd_.step);
      timing->world_step_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
      ++timing->steps;
    } else {
      step_world(wd_.step);
    }
  } catch (const OdeFault&) {
    faulted_ = true;
    return false;
  }
  return true;
}

// After a healthy step (`steps` taken, `ground`: some body touched the ground plane): the
// scene's endings, then the hard constraints. Completed if the run goes on.
ExitReason Episode::check_rules(int steps, bool ground, RunLimits& lim) const {
  const ExitReason e = check_endings(lim.root, ground);
  if (e != ExitReason::Completed) return e;
  const dReal* rr = dBodyGetRotation(bodies_[static_cast<size_t>(cd_.root)].get());
  const double clip_distance = ed_.off_clip_on ? clip_root_distance(lim.root, steps) : 0.0;
  const ConstraintView view{steps, lim.root, lim.floor_y, lim.standing_height, lim.inactivity_min_move,
                            nonfoot_touched_, rr[10], rr[5], clip_distance};
  return check_constraints(ed_, view, lim.last_check);
}

Episode::RunLimits Episode::run_limits() const {
  RunLimits lim;
  lim.root = dBodyGetPosition(bodies_[static_cast<size_t>(cd_.root)].get());
  for (int a = 0; a < 3; ++a) lim.last_check[a] = lim.root[a];
  lim.floor_y = sd_.creature_offset.y;
  lim.standing_height = cd_.standing_height();
  lim.inactivity_min_move = ed_.inactivity_min_move_lengths > 0 ? ed_.inactivity_min_move_lengths * cd_.body_length()
                                                                : ed_.inactivity_min_move;
  lim.budget = ed_.wall_seconds > 0;
  if (lim.budget)
    lim.deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(ed_.wall_seconds));
  return lim;
}

// One episode: before each step the budget, then sense, think, record the traces, act and
// advance; after it the health guard, the record and the frame, then the endings and the
// constraints. The first of these that ends the run sets its exit reason.
RunRecord Episode::run(const evo::Controller& ctl, StepTiming* timing) {
  const Clock::time_point loop_start = timing ? Clock::now() : Clock::time_point{};
  programs_.reserve(ctl.genomes.size());
  for (const evo::Genome& g : ctl.genomes) programs_.emplace_back(g);
  dBodyID root = bodies_[static_cast<size_t>(cd_.root)].get();
  const dReal* rp = dBodyGetPosition(root);
  const dReal* rr = dBodyGetRotation(root);
  Recorder rec(cd_, sd_, ed_, wd_.step, rp, rr);
  clip_ = cd_.reference.frames > 0 && !dofs_.empty();
  uint64_t h = hash_state(0xcbf29ce484222325ull);
  if (sink_) {
    sink_->begin(cd_, sd_);
    emit_frame(0);
  }
  RunLimits lim = run_limits();
  ExitReason exit = ExitReason::Completed;
  bool failed = false;
  for (int k = 0; k < ed_.max_steps; ++k) {
    exit = stop_requested(lim);
    if (exit != ExitReason::Completed) {
      failed = true;
      break;
    }
    sense(k, rec);
    if (!think(timing)) {
      exit = ExitReason::BadOutput;
      failed = true;
      break;
    }
    record_traces(rec);
    act(k);
    const bool stepped = advance(timing);
    rec.stepped(k + 1);
    exit = stepped ? health() : ExitReason::NonFinite;
    if (exit != ExitReason::Completed) {
      failed = true;
      break;
    }
    h = hash_state(h);
    const bool ground = rec.after_step(rp, rr, touched_, joint_energy() * wd_.step);
    rec.contact(ground || std::find(box_touched_.begin(), box_touched_.end(), 1) != box_touched_.end(), rp);
    if (sink_) emit_frame(k + 1);
    exit = check_rules(k + 1, ground, lim);
    if (exit != ExitReason::Completed) {
      failed = ed_.constraints_fail;
      break;
    }
  }
  if (timing) timing->total_seconds += std::chrono::duration<double>(Clock::now() - loop_start).count();
  RunRecord out = rec.finish(exit, failed, h);
  if (sink_) sink_->end(out);
  return out;
}

}  // namespace evo::sim::detail

namespace evo::sim {

using namespace detail;

namespace {

// The checks between definitions that no single validate() can make.
void check_fit(const CreatureDef& c, const EpisodeDef& e) {
  if (e.fallen_on && e.fallen_contact_on && c.feet.empty())
    throw evo::UsageError("EpisodeDef: the fallen constraint's contact clause needs a creature with feet; '" +
                          c.name + "' has none (CreatureDef::feet is empty)");
  if (e.control == EpisodeDef::Control::Simbicon && !c.gait_sensors)
    throw evo::UsageError("EpisodeDef: the SIMBICON control mode needs the gait sensors (CreatureDef::gait_sensors) of '" +
                          c.name + "' for its stance foot");
  if ((e.clip_start != 0.0 || e.clip_velocities) && c.reference.frames == 0)
    throw evo::UsageError("EpisodeDef: a start in the clip (clip_start, clip_velocities) needs a creature with a "
                          "reference clip; '" + c.name + "' has none (CreatureDef::reference is empty)");
  if (e.control == EpisodeDef::Control::Residual && (c.reference.frames == 0 || c.dofs.empty()))
    throw evo::UsageError("EpisodeDef: the residual control mode needs a creature with a reference clip; '" + c.name +
                          "' has none (CreatureDef::reference is empty)");
  if (e.off_clip_on && c.reference.frames == 0)
    throw evo::UsageError("EpisodeDef: the off-clip constraint needs a creature with a reference clip; '" + c.name +
                          "' has none (CreatureDef::reference is empty)");
  if (e.starts > 1 && c.reference.frames == 0)
    throw evo::UsageError("EpisodeDef: several starts (starts > 1) need a creature with a reference clip; '" + c.name +
                          "' has none (CreatureDef::reference is empty)");
}

// EpisodeDef::starts: the episode once per start k, its clip time at step 0 clip_start + k x
// the clip's length / starts; the sink (if any) sees the first start only. With one start,
// the episode itself.
template <class Run>
RunRecord run_starts(const CreatureDef& c, const EpisodeDef& e, Run&& run) {
  if (e.starts <= 1) return run(e, true);
  std::vector<RunRecord> all;
  all.reserve(static_cast<size_t>(e.starts));
  const double length = c.reference.duration();
  for (int k = 0; k < e.starts; ++k) {
    EpisodeDef at = e;
    at.starts = 1;
    at.clip_start = e.clip_start + length * static_cast<double>(k) / static_cast<double>(e.starts);
    all.push_back(run(at, k == 0));
  }
  RunRecord r = all.front();
  r.starts = std::move(all);
  return r;
}

}  // namespace

namespace {
/// set_episode_interrupt's flag: one lock-free atomic, so a signal handler may set it.
std::atomic<bool> g_episode_interrupt{false};
static_assert(std::atomic<bool>::is_always_lock_free);
}  // namespace

void set_episode_interrupt(bool on) { g_episode_interrupt.store(on, std::memory_order_release); }

bool episode_interrupt_requested() { return g_episode_interrupt.load(std::memory_order_acquire); }

RunRecord run_episode(const WorldDef& world, const CreatureDef& creature, const SceneDef& scene,
                      const EpisodeDef& episode, const evo::Controller& controller, FrameSink* sink) {
  validate(world);
  validate(creature);
  validate(scene);
  validate(episode);
  check_fit(creature, episode);
  check_controller(creature, controller);
  ensure_ode_thread();
  return run_starts(creature, episode, [&](const EpisodeDef& e, bool first) {
    Episode ep(world, creature, scene, e, first ? sink : nullptr);
    return ep.run(controller, nullptr);
  });
}

void validate(const TaskDef& t) {
  validate(t.world);
  validate(t.creature);
  validate(t.scene);
  validate(t.episode);
  if (t.episode.fallen_on && t.episode.fallen_contact_on && t.creature.feet.empty())
    throw UsageError("TaskDef: the fallen constraint's contact clause needs a creature with feet; " + t.creature.name +
                     " has none (use a FRACTION alone)");
  if (t.episode.off_clip_on && t.creature.reference.frames == 0)
    throw UsageError("TaskDef: the off-clip constraint needs a creature with a reference clip (a track-task's); " +
                     t.creature.name + " has none");
  if ((t.episode.clip_start != 0.0 || t.episode.clip_velocities) && t.creature.reference.frames == 0)
    throw UsageError("TaskDef: the clip-start and clip-velocities settings need a creature with a reference clip (a "
                     "track-task's); " + t.creature.name + " has none");
  if (t.episode.control == EpisodeDef::Control::Residual && t.creature.reference.frames == 0)
    throw UsageError("TaskDef: the residual control mode needs a creature with a reference clip (a track-task's); " +
                     t.creature.name + " has none");
  if (t.creature.reference_velocities && t.creature.reference.frames == 0)
    throw UsageError("TaskDef: the ref-velocities setting needs a creature with a reference clip (a track-task's); " +
                     t.creature.name + " has none");
  if (t.episode.starts > 1 && t.creature.reference.frames == 0)
    throw UsageError("TaskDef: the starts setting (> 1) needs a creature with a reference clip (a track-task's); " +
                     t.creature.name + " has none");
}

RunRecord run_episode_timed(const TaskDef& t, const evo::Controller& controller, StepTiming* timing,
                            FrameSink* sink) {
  validate(t);
  check_fit(t.creature, t.episode);
  check_controller(t.creature, controller);
  ensure_ode_thread();
  return run_starts(t.creature, t.episode, [&](const EpisodeDef& e, bool first) {
    Episode ep(t.world, t.creature, t.scene, e, first ? sink : nullptr);
    return ep.run(controller, timing);
  });
}

BuildReport inspect_build(const WorldDef& world, const CreatureDef& creature, const SceneDef& scene) {
  validate(world);
  validate(creature);
  validate(scene);
  ensure_ode_thread();
  const EpisodeDef episode;
  Episode ep(world, creature, scene, episode, nullptr);
  return ep.report();
}

namespace detail {

std::vector<double> posed_dof_angles(const CreatureDef& c, std::span<const Quat> orientations) {
  validate(c);
  ensure_ode_thread();
  const WorldDef world;
  const SceneDef scene = ground_scene();
  const EpisodeDef episode;
  Episode ep(world, c, scene, episode, nullptr);
  const size_t nb = c.bodies.size();
  std::vector<double> out;
  out.reserve(orientations.size() / nb * c.dofs.size());
  for (size_t f = 0; f + nb <= orientations.size(); f += nb) ep.pose_angles(&orientations[f], out);
  return out;
}

}  // namespace detail

RunRecord run_episode(const TaskDef& task, const evo::Controller& controller, FrameSink* sink) {
  return run_episode(task.world, task.creature, task.scene, task.episode, controller, sink);
}

}  // namespace evo::sim
