// bench-humanoid: the step cost of a BVH humanoid beside the five-box creature, and what each
// solver choice costs in accuracy (docs/sim.md, "Solver choice").
//
//   bench-humanoid [BVH [LIMITS]] [--steps N] [--rounds N] [--quick ITER:W:CFM:NONFOOT]...
//                  [--push-fractions F,F...] [--deepmimic CHARACTER [--gains CONTROLLER]]
//                  [--fold PATTERN,PATTERN...]
//
// --fold folds the BVH joints the glob patterns match into their parents (bvh->creature's
// #:fold, docs/bvh.md "Folding joints"); an empty LIMITS ("") means no sidecar.
//
// --deepmimic measures a DeepMimic character file's figure instead of the BVH one (its ball
// joints, PD motors and explicit masses; --gains its controller file's PD gains, as
// (deepmimic-humanoid) builds data/deepmimic/humanoid3d.txt with humanoid3d_ctrl.txt), in
// humanoid-walk-task's world: 2 ms steps and Coulomb friction 1.
//
// BVH defaults to data/mocap/mocapbank-walk.bvh and LIMITS to
// data/mocap/mocapbank-walk.limits (run it from the repository root). For each solver
// configuration (dWorldStep; dWorldQuickStep with 20, 50 and 100 iterations; with 4 contact
// points per pair for feet and 4, 2 or 1 for the other bodies; or, with one or more --quick,
// only the QuickStep configurations given: iterations, SOR w, world CFM and non-foot contact
// points, named quickITER_wW_cfmCFM_nfNONFOOT, and `--quick step` for dWorldStep) it prints, one `name: value unit`
// line each:
//   us_per_step_CONFIG      wall time per step of the all-zero controller standing (best of rounds)
//   cpu_us_per_step_CONFIG  the same in the thread's CPU time (steadier on a busy machine)
//   stand_root_drop_CONFIG  the root's start height minus its final height after the run (m)
//   stand_exit_CONFIG       1 if the stand ran all its steps without falling (fallen: root below 0.4 of the standing height or a non-foot body on the ground)
//   drop_settle_CONFIG      the root height after a 0.3 m drop, holding the rest pose (m)
//   push_steps_CONFIG_F     steps stood (of the run's) under pushes of F x the figure's weight on
//                           the root, 0.2 s every 2 s, seeded directions (push seed 1), for each
//                           F of --push-fractions (default 0.25,0.4), and whether it fell
//   cpu_us_per_step_fallen_CONFIG  CPU time per step of that passive fall (mostly lying down)
//   fall_energy_gain_CONFIG the largest rise of mechanical energy (potential + translational
//                           kinetic, from finite differences of the frames) over its start
//                           during a passive fall (motors off, up to 1000 steps), as a share of m g h
// and
//   us_per_step_sims        the five-box creature (walk-task, dWorldStep), same controller kind
//   ratio_humanoid_sims_CONFIG  us_per_step_CONFIG / us_per_step_sims (and cpu_ratio_..., CPU time)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <exception>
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
using Clock = std::chrono::steady_clock;

/// Records every body's position per frame.
struct Positions : FrameSink {
  std::vector<std::vector<Vec3>> frames;
  void begin(const CreatureDef&, const SceneDef&) override {}
  void frame(int, double, std::span<const BodyTransform> b) override {
    std::vector<Vec3> f;
    for (const BodyTransform& t : b) f.push_back(t.position);
    frames.push_back(std::move(f));
  }
  void end(const RunRecord&) override {}
};

struct Config {
  std::string name;
  WorldDef::Solver solver;
  int iterations;
  int nonfoot;
  double w = 1.3;
  double cfm = 1e-5;
};

TaskDef stand_task(const CreatureDef& c, const Config& k) {
  TaskDef t = walk_task();
  t.creature = c;
  t.world.mu = 1.0;
  if (c.motor == Motor::PD) {  // a DeepMimic figure: humanoid-walk-task's world (2 ms, Coulomb friction)
    t.world.step = 0.002;
    t.world.friction = WorldDef::Friction::Coulomb;
  }
  t.world.solver = k.solver;
  t.world.quickstep_iterations = k.iterations;
  t.world.nonfoot_contacts_per_pair = k.nonfoot;
  t.world.quickstep_w = k.w;
  t.world.cfm = k.cfm;
  t.episode.max_height_on = false;
  t.episode.inactivity_on = false;
  t.episode.forward_on = false;
  t.episode.horizontal_on = false;
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  std::string bvh = "data/mocap/mocapbank-walk.bvh", limits = "data/mocap/mocapbank-walk.limits";
  const char* deepmimic = nullptr;  // --deepmimic CHARACTER
  const char* gains = nullptr;      // --gains CONTROLLER
  std::vector<std::string> fold;    // --fold PATTERN,...
  int steps = 2500, rounds = 3, positional = 0;
  std::vector<Config> quick;
  std::vector<double> push_fractions = {0.25, 0.4};
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--steps") && i + 1 < argc) steps = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--push-fractions") && i + 1 < argc) {
      push_fractions.clear();
      std::string list = argv[++i];
      size_t at = 0;
      while (at <= list.size()) {
        const size_t comma = std::min(list.find(',', at), list.size());
        char* end = nullptr;
        const std::string item = list.substr(at, comma - at);
        const double f = std::strtod(item.c_str(), &end);
        if (item.empty() || *end != 0 || !(f > 0 && f <= 10)) {
          std::fprintf(stderr, "bench-humanoid: --push-fractions expects numbers in (0, 10] separated by commas, got '%s'\n",
                       list.c_str());
          return 2;
        }
        push_fractions.push_back(f);
        at = comma + 1;
      }
    } else if (!std::strcmp(argv[i], "--quick") && i + 1 < argc) {
      Config k{"", WorldDef::Solver::QuickStep, 0, 0};
      char tail = 0;
      if (!std::strcmp(argv[i + 1], "step")) {  // dWorldStep, the exact solver, beside them
        ++i;
        quick.push_back({"step", WorldDef::Solver::Step, 100, 0});
        continue;
      }
      if (std::sscanf(argv[++i], "%d:%lf:%lf:%d%c", &k.iterations, &k.w, &k.cfm, &k.nonfoot, &tail) != 4 ||
          k.iterations < 1 || k.iterations > 1000 || !(k.w > 0 && k.w < 2) || !(k.cfm > 0 && k.cfm <= 1) ||
          k.nonfoot < 0 || k.nonfoot > 4) {
        std::fprintf(stderr, "bench-humanoid: --quick expects ITER:W:CFM:NONFOOT (1..1000, (0,2), (0,1], 0..4), got '%s'\n",
                     argv[i]);
        return 2;
      }
      k.name = "quick" + std::to_string(k.iterations) + "_w" + number_name(k.w) + "_cfm" + number_name(k.cfm) + "_nf" +
               std::to_string(k.nonfoot);
      quick.push_back(k);
    }
    else if (!std::strcmp(argv[i], "--rounds") && i + 1 < argc) rounds = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--deepmimic") && i + 1 < argc) deepmimic = argv[++i];
    else if (!std::strcmp(argv[i], "--gains") && i + 1 < argc) gains = argv[++i];
    else if (!std::strcmp(argv[i], "--fold") && i + 1 < argc) {
      const std::string list = argv[++i];
      for (size_t a = 0; a <= list.size();) {
        const size_t b = std::min(list.find(',', a), list.size());
        fold.push_back(list.substr(a, b - a));
        a = b + 1;
      }
    }
    else if (argv[i][0] != '-' && positional == 0) bvh = argv[i], ++positional;
    else if (argv[i][0] != '-' && positional == 1) limits = argv[i], ++positional;
    else {
      std::fprintf(stderr, "bench-humanoid: unexpected argument (an unknown option, one missing its value, or a third file): %s\n", argv[i]);
      std::fprintf(stderr, "usage: bench-humanoid [BVH [LIMITS]] [--steps N] [--rounds N] [--quick ITER:W:CFM:NONFOOT | --quick step]... [--push-fractions F,F...]\n");
      return 2;
    }
  }
  if (steps < 1 || rounds < 1) {
    std::fprintf(stderr, "bench-humanoid: --steps and --rounds must be positive\n");
    return 2;
  }
  CreatureDef human;
  try {
    if (deepmimic && !fold.empty()) {
      std::fprintf(stderr, "bench-humanoid: --fold is for a BVH figure, not --deepmimic\n");
      return 2;
    }
    if (deepmimic) {
      DeepMimicOptions o;
      if (gains) o.gains = read_deepmimic_gains_file(gains);
      human = read_deepmimic_character_file(deepmimic, o);
    } else {
      if (gains) {
        std::fprintf(stderr, "bench-humanoid: --gains needs --deepmimic\n");
        return 2;
      }
      BvhCreatureOptions o;
      o.fold = fold;
      human = bvh_to_creature_file(bvh, limits, o);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench-humanoid: %s\n", e.what());
    return 2;
  }
  const evo::Controller zero = zero_controller(human);

  // The five-box creature with the same controller kind, constraints off.
  double sims_us = 1e300, sims_cpu = 1e300;
  {
    TaskDef t = walk_task();
    t.episode.max_steps = steps;
    t.episode.inactivity_on = false;
    const evo::Controller z = zero_controller(t.creature);
    for (int r = 0; r < rounds; ++r) {
      const Clock::time_point t0 = Clock::now();
      const double c0 = thread_seconds();
      const RunRecord rec = run_episode(t, z);
      sims_cpu = std::min(sims_cpu, (thread_seconds() - c0) * 1e6 / rec.steps);
      sims_us = std::min(sims_us, std::chrono::duration<double>(Clock::now() - t0).count() * 1e6 / rec.steps);
    }
  }
  std::printf("us_per_step_sims: %.2f us\n", sims_us);
  std::printf("cpu_us_per_step_sims: %.2f us\n", sims_cpu);

  const std::vector<Config> defaults = {
      {"step", WorldDef::Solver::Step, 100, 0},
      {"quick20", WorldDef::Solver::QuickStep, 20, 0},
      {"quick50", WorldDef::Solver::QuickStep, 50, 0},
      {"quick100", WorldDef::Solver::QuickStep, 100, 0},
      {"quick100_nonfoot2", WorldDef::Solver::QuickStep, 100, 2},
      {"quick100_nonfoot1", WorldDef::Solver::QuickStep, 100, 1},
  };
  const std::vector<Config>& configs = quick.empty() ? defaults : quick;
  double mass = 0;
  for (const BodyDef& b : human.bodies) mass += b.mass > 0 ? b.mass : b.density * b.size.x * b.size.y * b.size.z;
  for (const Config& k : configs) {
    TaskDef t = stand_task(human, k);
    t.episode.max_steps = steps;
    t.episode.fallen_on = true;
    t.episode.fallen_fraction = 0.4;
    t.episode.fallen_contact_on = true;
    // dWorldStep on the humanoid costs milliseconds a step: one round of a shorter run does.
    const int my_rounds = k.solver == WorldDef::Solver::Step ? 1 : rounds;
    double us = 1e300, cpu = 1e300;
    RunRecord rec;
    for (int r = 0; r < my_rounds; ++r) {
      const Clock::time_point t0 = Clock::now();
      const double c0 = thread_seconds();
      rec = run_episode(t, zero);
      cpu = std::min(cpu, (thread_seconds() - c0) * 1e6 / rec.steps);
      us = std::min(us, std::chrono::duration<double>(Clock::now() - t0).count() * 1e6 / rec.steps);
    }
    std::printf("us_per_step_%s: %.2f us\n", k.name.c_str(), us);
    std::printf("cpu_us_per_step_%s: %.2f us\n", k.name.c_str(), cpu);
    std::printf("ratio_humanoid_sims_%s: %.1f x\n", k.name.c_str(), us / sims_us);
    std::printf("cpu_ratio_humanoid_sims_%s: %.1f x\n", k.name.c_str(), cpu / sims_cpu);
    std::printf("stand_root_drop_%s: %.4f m\n", k.name.c_str(), rec.start_pos.y - rec.final_pos.y);
    std::printf("stand_completed_%s: %d flag\n", k.name.c_str(), rec.exit == ExitReason::Completed ? 1 : 0);
    std::printf("stand_steps_%s: %d steps\n", k.name.c_str(), rec.steps);

    // Drop: 0.3 m above the ground, holding the rest pose, 300 steps.
    TaskDef d = stand_task(human, k);
    d.episode.max_steps = 300;
    d.scene.creature_offset.y = 0.3;
    const RunRecord dr = run_episode(d, zero);
    std::printf("drop_settle_%s: %.4f m\n", k.name.c_str(), dr.final_pos.y);
    std::printf("rest_root_height_%s: %.4f m\n", k.name.c_str(), rec.start_pos.y);

    // Pushes: fractions of the figure's weight, as stand-task gives them.
    for (double f : push_fractions) {
      TaskDef u = t;  // the stand above, pushed
      u.episode.push_force = f * mass * 9.81;
      u.episode.push_interval = 2.0;
      u.episode.push_duration = 0.2;
      u.episode.push_seed = 1;
      const RunRecord ur = run_episode(u, zero);
      std::printf("push_steps_%s_%s: %d steps\n", k.name.c_str(), number_name(f).c_str(), ur.steps);
      std::printf("push_completed_%s_%s: %d flag\n", k.name.c_str(), number_name(f).c_str(),
                  ur.exit == ExitReason::Completed ? 1 : 0);
      std::printf("push_force_%s_%s: %.0f N\n", k.name.c_str(), number_name(f).c_str(), u.episode.push_force);
    }

    // Passive fall: motors off, 300 steps; mechanical energy from the frames.
    TaskDef p = stand_task(human, k);
    p.episode.max_steps = std::min(steps, 1000);
    p.creature.motor_fmax = 0;
    for (JointDef& j : p.creature.joints) j.fmax[0] = j.fmax[1] = 0;
    Positions sink;
    {
      const double c0 = thread_seconds();
      const RunRecord pr = run_episode(p, zero, &sink);
      // Lying on the ground after a passive fall.
      std::printf("cpu_us_per_step_fallen_%s: %.2f us\n", k.name.c_str(), (thread_seconds() - c0) * 1e6 / pr.steps);
      std::printf("fallen_steps_%s: %d steps\n", k.name.c_str(), pr.steps);
    }
    const double dt = p.world.step;
    auto energy = [&](size_t f) {
      double e = 0;
      for (size_t b = 0; b < human.bodies.size(); ++b) {
        const BodyDef& bd = human.bodies[b];
        const double m = bd.density * bd.size.x * bd.size.y * bd.size.z;
        const Vec3 a = sink.frames[f - 1][b], c = sink.frames[f + 1][b];
        const double vx = (c.x - a.x) / (2 * dt), vy = (c.y - a.y) / (2 * dt), vz = (c.z - a.z) / (2 * dt);
        e += m * 9.81 * sink.frames[f][b].y + 0.5 * m * (vx * vx + vy * vy + vz * vz);
      }
      return e;
    };
    const double e0 = energy(1);
    double gain = 0;
    for (size_t f = 2; f + 1 < sink.frames.size(); ++f) gain = std::max(gain, energy(f) - e0);
    const double scale = mass * 9.81 * human.standing_height();
    std::printf("fall_energy_gain_%s: %.4f mgh\n", k.name.c_str(), gain / scale);
    std::printf("fall_energy_final_%s: %.3f mgh\n", k.name.c_str(), (energy(sink.frames.size() - 2) - e0) / scale);
    std::fflush(stdout);
  }
  return 0;
}
