// bench-mujoco: would another physics engine meet issue 12's step target? The same BVH
// humanoid built in MuJoCo (Debian's libmujoco 2.2.2) beside evomotion's ODE step of it and of
// the five-box creature, in one run (docs/sim.md, "What else was tried for the 150 us target").
// Built where libmujoco-dev is installed (tools/install-deps installs it); no other part of
// evomotion uses MuJoCo.
//
//   bench-mujoco [BVH [LIMITS]] [--steps N] [--rounds N] [--armature A] [--kv K] [--write-xml PREFIX]
//                [--option ATTRS] [--geom ATTRS] [--joint ATTRS]
//
// --option, --geom and --joint add MJCF attributes to <option> and to every geom's and joint's
// defaults (e.g. --option 'cone="elliptic"' --geom 'solref="0.05 1"'); --write-xml writes each
// variant's model to PREFIX.VARIANT.xml.
// BVH defaults to data/mocap/mocapbank-walk.bvh and LIMITS to
// data/mocap/mocapbank-walk.limits (run it from the repository root). The MuJoCo figure is the
// CreatureDef that bvh_to_creature_file makes: the same boxes, densities, rest pose, joint
// anchors, axes and stops (one hinge per DOF; locked axes are rigid), a free root, the floor
// with friction 1, no contact between bodies (as evomotion's self_collision off), the same
// step, MuJoCo's default Newton solver and soft constraints. Each DOF's actuator is a servo
// like evomotion's ODE velocity motor: force K f (motor_gain (target - angle) - speed),
// bounded by f, the joint's torque limit (CreatureDef::joint_fmax); every joint gets armature
// A (kg m^2, MuJoCo's usual stabiliser for light links; ODE's figure has none). Three variants:
//   euler           semi-implicit Euler, the speed term in the actuator
//   euler_damping   semi-implicit Euler, the speed term as joint damping K f (which Euler
//                   integrates implicitly, but which the torque limit then does not bound)
//   implicit        MuJoCo's implicit integrator, the speed term in the actuator
// The controller holds the rest pose (every target 0), as bench-humanoid's. It prints, for
// ENGINE = ode (the humanoid as its tasks run it: Auto, QuickStep with 60 iterations, friction 1
// as ODE's force limit of 1 N per contact and direction), ode_coulomb (the same with Coulomb
// friction 1, WorldDef::Friction::Coulomb, as MuJoCo's) and mujoco_VARIANT:
//   cpu_us_per_step_ode_sims  the five-box creature in ODE (dWorldStep, walk-task): the baseline
//   cpu_us_per_step_ENGINE_humanoid (ode, ode_coulomb) and cpu_us_per_step_mujoco_VARIANT
//                             the humanoid standing; cpu_ratio_ENGINE_sims over the baseline,
//                             and cpu_ratio_mujoco_VARIANT_ode_humanoid over ODE's (force limit)
//   stand_completed_ENGINE    1 if, for all the steps, the root stayed above 0.4 of the standing
//                             height and no body other than a foot touched the floor;
//                             stand_steps_ENGINE the steps before a fall; stand_root_drop_ENGINE (m)
//   drop_settle_ENGINE        the root's height 300 steps after a 0.3 m drop (m)
//   push_steps_ENGINE_F       steps stood under pushes of F x the figure's weight on the root,
//                             0.2 s every 2 s, push seed 1 (EpisodeDef::push_at), F = 0.26, 0.33;
//                             push_slide_ode..._F the root's horizontal travel in that run (m)
//   stand_diverged_mujoco_VARIANT, drop_diverged_...  1 if MuJoCo found a bad acceleration
//                             (it then resets the state; the run counts as fallen there)
//   mujoco_repeat_identical_VARIANT  1 if every round ended in the same state, bit for bit
// CPU time is the stepping thread's (steadier on a busy machine), best of the rounds.
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <ctime>
#include <unistd.h>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "interp/interp.hpp"
#include "sim/sim.hpp"
#include "bench_support.hpp"

namespace {

using namespace evo::sim;
using bench::number_name;
using bench::thread_seconds;
using bench::zero_controller;

// --option, --geom, --joint: MJCF attributes added to <option>, and to the defaults of every
// geom and joint, to try MuJoCo's settings (e.g. --option 'cone="elliptic"').
std::string extra_option, extra_geom, extra_joint;

// MJCF names take the creature's names as they are; an index keeps them unique.
std::string body_name(size_t i) {
  char b[32];
  std::snprintf(b, sizeof b, "b%zu", i);
  return b;
}

void vec(std::ostringstream& o, Vec3 v) { o << v.x << ' ' << v.y << ' ' << v.z; }

void write_body(std::ostringstream& o, const CreatureDef& c, size_t i, double armature, double damping_kv, int depth) {
  const BodyDef& b = c.bodies[i];
  const std::string pad(static_cast<size_t>(2 * depth), ' ');
  o << pad << "<body name=\"" << body_name(i) << "\" pos=\"";
  vec(o, b.position);
  o << "\" quat=\"" << b.orientation.w << ' ' << b.orientation.x << ' ' << b.orientation.y << ' '
    << b.orientation.z << "\">\n";
  if (static_cast<int>(i) == c.root) {
    o << pad << "  <freejoint name=\"root\"/>\n";
  } else {
    for (const DofDef& d : c.dofs) {
      const JointDef& j = c.joints[static_cast<size_t>(d.joint)];
      if (j.body2 != static_cast<int>(i)) continue;
      o << pad << "  <joint name=\"" << d.name << "\" type=\"hinge\" pos=\"";
      vec(o, j.anchor);
      o << "\" axis=\"";
      vec(o, j.axis[d.axis]);
      // ODE's hinge angle grows as body1 (the parent) turns about the axis against body2, so a
      // DOF's angle is minus MuJoCo's (the child's turn): the stops are mirrored.
      o << "\" limited=\"true\" range=\"" << -j.hi[d.axis] << ' ' << -j.lo[d.axis] << "\" armature=\"" << armature
        << "\" damping=\"" << damping_kv * c.joint_fmax(d.joint, d.axis) << "\"/>\n";
    }
  }
  o << pad << "  <geom type=\"box\" size=\"" << 0.5 * b.size.x << ' ' << 0.5 * b.size.y << ' ' << 0.5 * b.size.z
    << "\" pos=\"";
  vec(o, b.position);
  o << "\" quat=\"" << b.orientation.w << ' ' << b.orientation.x << ' ' << b.orientation.y << ' '
    << b.orientation.z << "\" density=\"" << b.density << "\" contype=\"1\" conaffinity=\"2\"/>\n";
  for (size_t k = 0; k < c.bodies.size(); ++k)
    if (c.bodies[k].parent == static_cast<int>(i)) write_body(o, c, k, armature, damping_kv, depth + 1);
  o << pad << "</body>\n";
}

/// The creature as MJCF, in global coordinates (MuJoCo 2.2's compiler option).
// damping: the servo's speed term as joint damping (which MuJoCo's Euler integrates implicitly)
// instead of in the actuator, so that it is not bounded by the torque limit.
std::string mjcf(const CreatureDef& c, const WorldDef& w, double armature, double kv, const char* integrator,
                 bool damping) {
  std::ostringstream o;
  o.precision(17);
  o << "<mujoco model=\"evomotion\">\n"
    << "  <compiler coordinate=\"global\" angle=\"radian\" inertiafromgeom=\"true\"/>\n"
    << "  <option timestep=\"" << w.step << "\" gravity=\"";
  vec(o, w.gravity);
  o << "\" integrator=\"" << integrator << "\" " << extra_option << "/>\n"
    << "  <default><geom friction=\"1 0.005 0.0001\" " << extra_geom << "/><joint " << extra_joint << "/></default>\n"
    << "  <worldbody>\n"
    << "    <geom name=\"floor\" type=\"plane\" size=\"0 0 1\" pos=\"0 0 0\" zaxis=\"0 1 0\" contype=\"2\" conaffinity=\"1\"/>\n";
  write_body(o, c, static_cast<size_t>(c.root), armature, damping ? kv : 0.0, 2);
  o << "  </worldbody>\n  <actuator>\n";
  // Velocity servo toward motor_gain x (ctrl - q): force = K f (g ctrl - g q - qdot), |force| <= f.
  for (const DofDef& d : c.dofs) {
    const double f = c.joint_fmax(d.joint, d.axis);
    const double k = kv * f;
    o << "    <general joint=\"" << d.name << "\" gainprm=\"" << k * c.motor_gain << "\" biastype=\"affine\" biasprm=\"0 "
      << -k * c.motor_gain << ' ' << (damping ? 0.0 : -k) << "\" forcelimited=\"true\" forcerange=\"" << -f << ' ' << f << "\"/>\n";
  }
  o << "  </actuator>\n</mujoco>\n";
  return o.str();
}

struct MjResult {
  double cpu_us = 0;
  double root_drop = 0;      ///< start height minus final height of the root
  double final_height = 0;   ///< the root's final height
  int steps_stood = 0;       ///< steps before the first fall or divergence (all of them if none)
  bool diverged = false;     ///< MuJoCo found a non-finite or huge acceleration (and reset the state)
  std::vector<double> qpos;
};

/// One run holding the rest pose: `lift` raises the figure first (the drop test), `push` (if
/// its push_force > 0) pushes the root as EpisodeDef::push_at does in evomotion's episodes.
MjResult run_mujoco(const mjModel* m, const CreatureDef& c, int steps, double lift, const EpisodeDef& push,
                    double dt) {
  mjData* d = mj_makeData(m);
  d->qpos[1] += lift;  // the free root's position is qpos[0..2], world coordinates (Y up)
  mj_forward(m, d);
  const int root = mj_name2id(m, mjOBJ_BODY, body_name(static_cast<size_t>(c.root)).c_str());
  const int floor = mj_name2id(m, mjOBJ_GEOM, "floor");
  std::vector<char> foot(static_cast<size_t>(m->nbody), 0);
  for (int f : c.feet) foot[static_cast<size_t>(mj_name2id(m, mjOBJ_BODY, body_name(static_cast<size_t>(f)).c_str()))] = 1;
  const double start = d->xpos[3 * root + 1];
  const double low = 0.4 * c.standing_height();
  MjResult r;
  r.steps_stood = -1;
  for (int i = 0; i < m->nu; ++i) d->ctrl[i] = 0.0;
  const double c0 = thread_seconds();
  for (int s = 0; s < steps; ++s) {
    if (push.push_force > 0) {
      const Vec3 f = push.push_at(s, dt);
      d->xfrc_applied[6 * root + 0] = f.x;
      d->xfrc_applied[6 * root + 1] = f.y;
      d->xfrc_applied[6 * root + 2] = f.z;
    }
    mj_step(m, d);
    // MuJoCo resets a diverged state to the start (mjWARN_BADQACC): a failure, not a stand.
    if (!r.diverged && d->warning[mjWARN_BADQACC].number > 0) {
      r.diverged = true;
      if (r.steps_stood < 0) r.steps_stood = s + 1;
    }
    if (r.steps_stood >= 0 || lift > 0) continue;
    bool fell = d->xpos[3 * root + 1] < low;
    for (int k = 0; k < d->ncon && !fell; ++k) {
      const mjContact& con = d->contact[k];
      const int other = con.geom1 == floor ? con.geom2 : (con.geom2 == floor ? con.geom1 : -1);
      fell = other >= 0 && !foot[static_cast<size_t>(m->geom_bodyid[other])];
    }
    if (fell) r.steps_stood = s + 1;
  }
  r.cpu_us = (thread_seconds() - c0) * 1e6 / steps;
  if (r.steps_stood < 0) r.steps_stood = steps;
  r.root_drop = start - d->xpos[3 * root + 1];
  r.final_height = d->xpos[3 * root + 1];
  r.qpos.assign(d->qpos, d->qpos + m->nq);
  mj_deleteData(d);
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  mju_user_warning = [](const char*) {};  // divergence is reported by the flags above
  std::string bvh = "data/mocap/mocapbank-walk.bvh", limits = "data/mocap/mocapbank-walk.limits", xml_out;
  int steps = 2250, rounds = 3, positional = 0;
  double armature = 0.01, kv = 2.0;
  const std::vector<double> push_fractions = {0.26, 0.33};
  for (int i = 1; i < argc; ++i) {
    const bool has = i + 1 < argc;
    if (!std::strcmp(argv[i], "--steps") && has) steps = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--rounds") && has) rounds = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--armature") && has) armature = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--kv") && has) kv = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--write-xml") && has) xml_out = argv[++i];
    else if (!std::strcmp(argv[i], "--option") && has) extra_option = argv[++i];
    else if (!std::strcmp(argv[i], "--geom") && has) extra_geom = argv[++i];
    else if (!std::strcmp(argv[i], "--joint") && has) extra_joint = argv[++i];
    else if (argv[i][0] != '-' && positional == 0) bvh = argv[i], ++positional;
    else if (argv[i][0] != '-' && positional == 1) limits = argv[i], ++positional;
    else {
      std::fprintf(stderr, "bench-mujoco: unexpected argument (an unknown option, one missing its value, or a third file): %s\n", argv[i]);
      std::fprintf(stderr, "usage: bench-mujoco [BVH [LIMITS]] [--steps N] [--rounds N] [--armature A] [--kv K] [--write-xml PREFIX] [--option ATTRS] [--geom ATTRS] [--joint ATTRS]\n");
      return 2;
    }
  }
  if (steps < 1 || rounds < 1 || !(armature >= 0) || !(kv > 0)) {
    std::fprintf(stderr, "bench-mujoco: --steps and --rounds must be positive, --armature >= 0, --kv > 0\n");
    return 2;
  }
  CreatureDef human;
  try {
    human = bvh_to_creature_file(bvh, limits);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench-mujoco: %s\n", e.what());
    return 2;
  }

  // ODE: the five-box creature and the humanoid, as bench-humanoid runs them.
  double mass = 0;
  for (const BodyDef& b : human.bodies) mass += b.density * b.size.x * b.size.y * b.size.z;
  double sims_cpu = 1e300, ode_cpu = 1e300;
  {
    TaskDef t = walk_task();
    t.episode.max_steps = steps;
    t.episode.inactivity_on = false;
    const evo::Controller z = zero_controller(t.creature);
    for (int r = 0; r < rounds; ++r) {
      const double c0 = thread_seconds();
      const RunRecord rec = run_episode(t, z);
      sims_cpu = std::min(sims_cpu, (thread_seconds() - c0) * 1e6 / rec.steps);
    }
  }
  std::printf("cpu_us_per_step_ode_sims: %.2f us\n", sims_cpu);
  // The humanoid in ODE, under each friction model (WorldDef::Friction; friction 1): ENGINE is
  // ode (the force limit every task uses) and ode_coulomb.
  for (const WorldDef::Friction model : {WorldDef::Friction::ForceLimit, WorldDef::Friction::Coulomb}) {
    const std::string tag = model == WorldDef::Friction::Coulomb ? "ode_coulomb" : "ode";
    TaskDef t = walk_task();
    t.creature = human;
    t.world.mu = 1.0;
    t.world.friction = model;
    t.world.solver = WorldDef::Solver::Auto;
    t.episode.max_steps = steps;
    t.episode.max_height_on = t.episode.inactivity_on = t.episode.forward_on = t.episode.horizontal_on = false;
    t.episode.fallen_on = true;
    t.episode.fallen_fraction = 0.4;
    t.episode.fallen_contact_on = true;
    const evo::Controller z = zero_controller(human);
    double cpu = 1e300, drop = 0;
    bool completed = false;
    for (int r = 0; r < rounds; ++r) {
      const double c0 = thread_seconds();
      const RunRecord rec = run_episode(t, z);
      cpu = std::min(cpu, (thread_seconds() - c0) * 1e6 / rec.steps);
      completed = rec.exit == ExitReason::Completed;
      drop = human.bodies[static_cast<size_t>(human.root)].position.y - rec.final_pos.y;
    }
    if (model == WorldDef::Friction::ForceLimit) ode_cpu = cpu;
    TaskDef d = t;
    d.episode.max_steps = 300;
    d.episode.fallen_on = false;
    d.scene.creature_offset.y = 0.3;
    const double settle = run_episode(d, z).final_pos.y;
    std::printf("cpu_us_per_step_%s_humanoid: %.2f us\n", tag.c_str(), cpu);
    std::printf("cpu_ratio_%s_sims: %.1f x\n", tag.c_str(), cpu / sims_cpu);
    std::printf("stand_root_drop_%s: %.4f m\n", tag.c_str(), drop);
    std::printf("stand_completed_%s: %d flag\n", tag.c_str(), completed ? 1 : 0);
    std::printf("drop_settle_%s: %.4f m\n", tag.c_str(), settle);
    for (double f : push_fractions) {
      TaskDef u = t;
      u.episode.push_force = f * mass * 9.81;
      const RunRecord pr = run_episode(u, z);
      std::printf("push_steps_%s_%s: %d steps\n", tag.c_str(), number_name(f).c_str(), pr.steps);
      // How far the feet let the figure slide: the root's horizontal travel in that run.
      std::printf("push_slide_%s_%s: %.3f m\n", tag.c_str(), number_name(f).c_str(),
                  std::hypot(pr.final_pos.x - pr.start_pos.x, pr.final_pos.z - pr.start_pos.z));
    }
  }

  // MuJoCo, with each of its integrators that suits a servo: semi-implicit Euler and implicit.
  WorldDef w;
  std::printf("mujoco_version: %d.%d.%d release\n", mj_version() / 100, mj_version() / 10 % 10, mj_version() % 10);
  struct Variant {
    const char* tag;
    const char* integrator;
    bool damping;
  };
  for (const Variant& v : {Variant{"euler", "Euler", false}, Variant{"euler_damping", "Euler", true},
                           Variant{"implicit", "implicit", false}}) {
    const std::string tag = v.tag;
    const std::string xml = mjcf(human, w, armature, kv, v.integrator, v.damping);
    if (!xml_out.empty()) std::ofstream(xml_out + "." + tag + ".xml") << xml;
    char path[] = "/tmp/bench-mujoco-XXXXXX";
    const int fd = mkstemp(path);
    if (fd < 0) {
      std::perror("bench-mujoco: mkstemp");
      return 1;
    }
    close(fd);
    std::ofstream(path) << xml;
    char err[1000] = "";
    mjModel* m = mj_loadXML(path, nullptr, err, sizeof err);
    std::remove(path);
    if (!m) {
      std::fprintf(stderr, "bench-mujoco: MuJoCo refused the figure: %s\n", err);
      return 1;
    }
    MjResult best;
    best.cpu_us = 1e300;
    std::vector<double> first;
    bool identical = true;
    const EpisodeDef still;
    for (int r = 0; r < rounds; ++r) {
      MjResult res = run_mujoco(m, human, steps, 0.0, still, w.step);
      if (r == 0) first = res.qpos;
      else identical = identical && res.qpos.size() == first.size() &&
                       std::memcmp(res.qpos.data(), first.data(), first.size() * sizeof(double)) == 0;
      if (res.cpu_us < best.cpu_us) best = res;
    }
    const char* t = tag.c_str();
    std::printf("mujoco_dofs_%s: %d dofs\n", t, static_cast<int>(m->nv));
    std::printf("cpu_us_per_step_mujoco_%s: %.2f us\n", t, best.cpu_us);
    std::printf("cpu_ratio_mujoco_%s_sims: %.1f x\n", t, best.cpu_us / sims_cpu);
    std::printf("cpu_ratio_mujoco_%s_ode_humanoid: %.2f x\n", t, best.cpu_us / ode_cpu);
    std::printf("stand_root_drop_mujoco_%s: %.4f m\n", t, best.root_drop);
    std::printf("stand_completed_mujoco_%s: %d flag\n", t, best.steps_stood == steps ? 1 : 0);
    std::printf("stand_steps_mujoco_%s: %d steps\n", t, best.steps_stood);
    std::printf("stand_diverged_mujoco_%s: %d flag\n", t, best.diverged ? 1 : 0);
    const MjResult drop = run_mujoco(m, human, 300, 0.3, still, w.step);
    std::printf("drop_settle_mujoco_%s: %.4f m\n", t, drop.final_height);
    std::printf("drop_diverged_mujoco_%s: %d flag\n", t, drop.diverged ? 1 : 0);
    for (double f : push_fractions) {
      EpisodeDef e;
      e.push_force = f * mass * 9.81;
      std::printf("push_steps_mujoco_%s_%s: %d steps\n", t, number_name(f).c_str(),
                  run_mujoco(m, human, steps, 0.0, e, w.step).steps_stood);
    }
    std::printf("mujoco_repeat_identical_%s: %d flag\n", t, rounds > 1 && identical ? 1 : 0);
    mj_deleteModel(m);
  }
  return 0;
}
