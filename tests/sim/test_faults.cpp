// Physics faults: controllers that output extremes, that oscillate at the step rate, that
// hold every joint against its stops for the whole run, and 10,000 random controllers. Each
// run must end with a recorded exit reason (or complete) and finite positions; none may abort
// the process.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <string>
#include <vector>

#include <ode/ode.h>

#include "sim/sim.hpp"
#include "sim_test_support.hpp"

using namespace evo::sim;
using sim_test::constant_controller;

namespace {

/// True if every coordinate of `v` is finite.
bool finite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

/// Checks what every run must satisfy: a known exit reason consistent with its step count and
/// failure flag, and finite positions and energy.
void check_sound(const RunRecord& r, const EpisodeDef& e) {
  INFO("exit " << exit_reason_name(r.exit) << " after " << r.steps << " steps");
  const auto reasons = exit_reasons();
  REQUIRE(std::find(reasons.begin(), reasons.end(), r.exit) != reasons.end());
  ExitReason back;
  REQUIRE(find_exit_reason(exit_reason_name(r.exit), &back));
  CHECK(back == r.exit);
  CHECK(r.steps >= 0);
  CHECK(r.steps <= e.max_steps);
  if (r.exit == ExitReason::Completed) CHECK(r.steps == e.max_steps);
  const bool health = r.exit == ExitReason::BadOutput || r.exit == ExitReason::NonFinite ||
                      r.exit == ExitReason::OutOfBounds || r.exit == ExitReason::TooFast;
  if (health) CHECK(r.failed);
  CHECK(finite(r.start_pos));
  CHECK(finite(r.final_pos));
  CHECK(finite(r.min_pos));
  CHECK(finite(r.max_pos));
  CHECK(std::isfinite(r.energy));
}

/// The values of the trace named `name` in `r`; fails the test if it is absent.
const std::vector<double>& trace(const RunRecord& r, const std::string& name) {
  for (const Trace& t : r.traces)
    if (t.name == name) return t.values;
  FAIL("no trace " << name);
  throw std::logic_error("unreachable");
}

/// The walk task with every constraint off, so that only the health guard or the step limit
/// ends a run.
TaskDef unconstrained_walk(int max_steps) {
  TaskDef t = walk_task();
  t.episode.max_steps = max_steps;
  t.episode.max_height_on = false;
  t.episode.inactivity_on = false;
  t.episode.forward_on = false;
  t.episode.horizontal_on = false;
  return t;
}

}  // namespace

TEST_CASE("faults: outputs at plus and minus the value limit end as bad-output at step 0", "[sim][faults]") {
  const TaskDef t = walk_task();
  for (double v : {evo::kValueLimit, -evo::kValueLimit}) {
    const RunRecord r = run_episode(t, constant_controller(t.creature, v));
    check_sound(r, t.episode);
    CHECK(r.failed);
    CHECK(r.exit == ExitReason::BadOutput);
    CHECK(r.steps == 0);
  }
}

TEST_CASE("faults: huge products saturate at the clamp and fail as bad-output", "[sim][faults]") {
  const TaskDef t = walk_task();
  const evo::OperatorSet ops = sim_test::test_operators(t.creature);
  for (const char* text : {"(* (* 1e6 1e6) (* 1e6 1e6))", "(- 0 (* (* 4e11 4e11) (* 3e11 5e11)))",
                           "(/ 1e12 1e-3)", "(* (+ time 1) 1e12)"}) {
    INFO(text);
    evo::Controller c = constant_controller(t.creature, 0.0);
    c.genomes[2] = evo::read_genome(text, ops);
    const RunRecord r = run_episode(t, c);
    check_sound(r, t.episode);
    CHECK(r.exit == ExitReason::BadOutput);
    CHECK(r.failed);
  }
}

TEST_CASE("faults: with the saturation check off, extreme outputs pin the joints and the run goes on",
          "[sim][faults]") {
  TaskDef t = unconstrained_walk(400);
  t.episode.fail_on_saturated_output = false;
  for (double v : {evo::kValueLimit, -evo::kValueLimit}) {
    const RunRecord r = run_episode(t, constant_controller(t.creature, v));
    check_sound(r, t.episode);
    CHECK_FALSE(r.failed);
    CHECK(r.exit == ExitReason::Completed);
  }
}

TEST_CASE("faults: a bang-bang controller flipping its target every step", "[sim][faults]") {
  TaskDef t = unconstrained_walk(1000);
  const evo::OperatorSet ops = sim_test::test_operators(t.creature);
  // cos(pi * time / step) is +1 and -1 on alternate steps: each DOF is told to go from one
  // stop to the other at the step rate.
  char flip[120];
  std::snprintf(flip, sizeof flip, "(* 5 (cos (* time %.17g)))", M_PI / t.world.step);
  std::vector<std::string> texts(t.creature.dofs.size(), flip);
  // And one DOF switched on the sign of its own angle, the classic chattering controller.
  texts[0] = "(iflz (angle z left-shoulder) 5 -5)";
  t.episode.trace = {"(output left-shoulder-y)", "(target left-shoulder-y)", "(output left-shoulder-z)"};
  const RunRecord r = run_episode(t, sim_test::controller(t.creature, texts));
  check_sound(r, t.episode);
  REQUIRE(r.steps > 100);

  const std::vector<double>& out = trace(r, "(output left-shoulder-y)");
  const std::vector<double>& target = trace(r, "(target left-shoulder-y)");
  int flips = 0;
  for (size_t i = 1; i < out.size(); ++i)
    if ((out[i] > 0) != (out[i - 1] > 0)) ++flips;
  CHECK(flips == static_cast<int>(out.size()) - 1);  // really alternates every step
  const JointDef& j = t.creature.joints[t.creature.dofs[1].joint];
  for (size_t i = 0; i < target.size(); ++i) {
    const double want = out[i] > 0 ? j.hi[t.creature.dofs[1].axis] - t.creature.stop_margin
                                   : j.lo[t.creature.dofs[1].axis] + t.creature.stop_margin;
    CHECK(std::abs(target[i] - want) < 1e-12);
  }

  const std::vector<double>& chatter = trace(r, "(output left-shoulder-z)");
  int switches = 0;
  for (size_t i = 1; i < chatter.size(); ++i)
    if (chatter[i] != chatter[i - 1]) ++switches;
  CHECK(switches > 50);  // the angle-switched DOF chatters around zero
}

TEST_CASE("faults: every joint held against a stop for the whole run", "[sim][faults]") {
  for (double v : {5.0, -5.0, 1e11, -1e11}) {
    INFO("every DOF driven to " << v);
    TaskDef t = unconstrained_walk(1500);
    t.episode.trace = {"(target left-elbow)", "(target right-shoulder-z)"};
    const RunRecord r = run_episode(t, constant_controller(t.creature, v));
    check_sound(r, t.episode);
    CHECK(r.exit == ExitReason::Completed);
    const JointDef& elbow = t.creature.joints[t.creature.joint_index("left-elbow")];
    const double stop = v > 0 ? elbow.hi[0] - t.creature.stop_margin : elbow.lo[0] + t.creature.stop_margin;
    for (double target : trace(r, "(target left-elbow)")) CHECK(target == stop);
  }
  // The same with the thesis's constraints on: it ends early with a recorded reason, or completes.
  const TaskDef t = walk_task();
  for (double v : {5.0, -5.0}) {
    const RunRecord r = run_episode(t, constant_controller(t.creature, v));
    check_sound(r, t.episode);
    CHECK_FALSE(r.failed);
  }
}

TEST_CASE("faults: 10000 random controllers run without a crash, each with a valid exit", "[sim][faults]") {
  // Ten batches of 1000 ramped random controllers, 200 steps each: odd seeds with the thesis's
  // constraints, even seeds without (so runs last); seeds above 5 with constants in
  // [-1e6, 1e6], whose products saturate the interpreter's clamp.
  const TaskDef walk = walk_task();
  const std::vector<std::string> dofs = walk.creature.dof_names();
  evo::Limits limits;
  limits.max = 60;
  ThreadBackend evaluator(2);
  std::set<ExitReason> seen;
  size_t total = 0, failed = 0;
  for (uint64_t seed = 1; seed <= 10; ++seed) {
    TaskDef t = seed % 2 ? walk : unconstrained_walk(200);
    t.episode.max_steps = 200;
    const double range = seed > 5 ? 1e6 : 5.0;
    const evo::OperatorSet ops =
        evo::make_operator_set({"+", "-", "*", "/", "abs", "iflz", ">", "<", "sin", "cos", "min", "max", "neg"},
                               t.creature.inputs(), -range, range);
    std::vector<evo::Controller> batch;
    for (size_t i = 0; i < 1000; ++i) {
      evo::Rng rng = evo::Rng::stream(seed, 0, i, evo::Purpose::Experiment);
      batch.push_back(evo::random_controller(rng, dofs, ops, limits, i, 1, 7));
    }
    const std::vector<RunRecord> records = evaluator.evaluate(t, batch);
    REQUIRE(records.size() == batch.size());
    for (const RunRecord& r : records) {
      check_sound(r, t.episode);
      seen.insert(r.exit);
      failed += r.failed;
    }
    total += records.size();
  }
  CHECK(total == 10000);
  std::string names;
  for (ExitReason e : seen) names += std::string(exit_reason_name(e)) + " ";
  INFO(failed << " of " << total << " failed; exits seen: " << names);
  CHECK(seen.count(ExitReason::BadOutput) == 1);  // the wide constants really saturate
  CHECK(seen.size() >= 3);                        // and the runs end in several different ways
  CHECK(failed > 0);
}

TEST_CASE("faults: ODE's non-fatal messages are counted per thread and process, not fatal", "[sim][faults]") {
  const OdeMessageCounts before = ode_message_counts();
  dMessage(3, "test message %d", 1);
  dMessage(3, "test message %d", 2);
  const OdeMessageCounts after = ode_message_counts();
  CHECK(after.thread == before.thread + 2);
  CHECK(after.process >= before.process + 2);
  // A run after a message is unaffected: the same controller gives the same record.
  const TaskDef t = walk_task();
  const RunRecord a = run_episode(t, constant_controller(t.creature, 0.3));
  dMessage(3, "test message %d", 3);
  const RunRecord b = run_episode(t, constant_controller(t.creature, 0.3));
  CHECK(a == b);
}

TEST_CASE("faults: set_episode_interrupt stops an episode at its next step, flagged", "[sim][faults]") {
  const TaskDef t = walk_task();
  set_episode_interrupt(true);
  const RunRecord r = run_episode(t, constant_controller(t.creature, 0.0));
  set_episode_interrupt(false);
  check_sound(r, t.episode);
  CHECK(r.exit == ExitReason::Interrupted);
  CHECK(r.failed);
  CHECK(r.steps == 0);
  CHECK_FALSE(episode_interrupt_requested());
  CHECK(run_episode(t, constant_controller(t.creature, 0.0)).exit != ExitReason::Interrupted);
}

TEST_CASE("faults: a wall-clock budget per episode ends a long run as out-of-time", "[sim][faults]") {
  TaskDef t = walk_task();
  t.episode.max_steps = 100000000;  // hours of simulation: the budget must end it
  t.episode.inactivity_on = t.episode.forward_on = t.episode.horizontal_on = t.episode.max_height_on = false;
  t.episode.wall_seconds = 0.05;
  const RunRecord r = run_episode(t, constant_controller(t.creature, 0.0));
  CHECK(r.exit == ExitReason::OutOfTime);
  CHECK(r.failed);
  CHECK(r.steps > 0);
  CHECK(r.steps < t.episode.max_steps);
  t.episode.wall_seconds = -1;
  CHECK_THROWS_AS(validate(t.episode), evo::UsageError);
}

TEST_CASE("faults: a creature past kMaxCreatureJoints is refused, stating the limit", "[sim][faults]") {
  CreatureDef c = sims_creature();
  while (c.joints.size() <= kMaxCreatureJoints) c.joints.push_back(c.joints.back());
  CHECK_THROWS_WITH(validate(c), Catch::Contains("at most " + std::to_string(kMaxCreatureJoints)));
}
