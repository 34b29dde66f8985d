// Controller binding: DOF matching, input slots, traces of sensors, outputs
// and targets, the motor mapping, energy, and the frame sink.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "sim/sim.hpp"
#include "sim_test_support.hpp"

using namespace evo::sim;
using Catch::Matchers::Contains;
using sim_test::constant_controller;
using sim_test::gait;

TEST_CASE("a controller whose DOFs do not match the creature is refused clearly", "[sim][binding]") {
  const TaskDef t = walk_task();
  evo::Controller c = constant_controller(t.creature, 0.0);
  std::swap(c.dofs[0], c.dofs[1]);
  CHECK_THROWS_AS(run_episode(t, c), evo::UsageError);
  // The first wrong DOF is named: out of order, missing, unknown (for any creature: the check
  // uses only the CreatureDef, so BVH figures get it as well).
  CHECK_THROWS_WITH(run_episode(t, c), Contains("does not fit creature 'sims'") &&
                                           Contains("DOF left-shoulder-y is out of order (expected left-shoulder-z there)") &&
                                           Contains("left-shoulder-y left-shoulder-z"));
  c = constant_controller(t.creature, 0.0);
  c.dofs.pop_back();
  c.genomes.pop_back();
  CHECK_THROWS_WITH(run_episode(t, c), Contains("missing DOF right-elbow;"));
  c = constant_controller(t.creature, 0.0);
  c.dofs.erase(c.dofs.begin(), c.dofs.begin() + 3);
  c.genomes.erase(c.genomes.begin(), c.genomes.begin() + 3);
  CHECK_THROWS_WITH(run_episode(t, c), Contains("missing DOF left-shoulder-z and 2 more;"));
  c = constant_controller(t.creature, 0.0);
  c.dofs[4] = "right-shoulder-yy";
  CHECK_THROWS_WITH(check_controller(t.creature, c), Contains("unknown DOF right-shoulder-yy;"));
  c = constant_controller(t.creature, 0.0);
  c.genomes.pop_back();
  CHECK_THROWS_WITH(run_episode(t, c), Contains("5 genomes for 6 DOFs"));
  c = constant_controller(t.creature, 0.0);
  evo::Node in;
  in.kind = evo::NodeKind::Input;
  in.slot = 22;  // one past the last input
  c.genomes[2].nodes = {in};
  CHECK_THROWS_WITH(run_episode(t, c), Contains("left-elbow") && Contains("input slot 22"));
  CHECK_THROWS_WITH(check_controller(t.creature, c), Contains("left-elbow"));
  in.slot = 21;
  c.genomes[2].nodes = {in};
  CHECK_NOTHROW(check_controller(t.creature, c));
  ThreadBackend ev(2);
  c.dofs[5] = "right-knee";
  const std::vector<evo::Controller> pop = {constant_controller(t.creature, 0.0), c};
  CHECK_THROWS_WITH(ev.evaluate(t, pop), Contains("controller 1") && Contains("right-knee"));
}

TEST_CASE("traces record sensors, genome outputs and clamped targets", "[sim][binding]") {
  TaskDef t = walk_task();
  t.episode.max_steps = 200;
  t.episode.inactivity_on = false;
  t.episode.trace = {"time", "(pos y root)", "(angle z left-shoulder)", "(output left-shoulder-z)",
                     "(target left-shoulder-z)", "(target left-elbow)", "(up root)", "(forward root)"};
  const evo::Controller c = gait(t.creature, 7, -0.5, 3.14, false);
  const RunRecord r = run_episode(t, c);
  REQUIRE(r.traces.size() == 8);
  for (const Trace& tr : r.traces) CHECK(tr.values.size() == static_cast<size_t>(r.steps));
  CHECK(r.traces[0].name == "time");
  for (int k = 0; k < r.steps; ++k) CHECK(r.traces[0].values[static_cast<size_t>(k)] == k * t.world.step);
  CHECK(r.traces[1].values[0] == r.start_pos.y);
  CHECK(r.traces[2].values[0] == 0.0);  // angles start at 0
  const double lo = -45 * std::numbers::pi / 180 + t.creature.stop_margin;
  const double hi = 45 * std::numbers::pi / 180 - t.creature.stop_margin;
  bool clamped = false;
  for (int k = 0; k < r.steps; ++k) {
    const double out = r.traces[3].values[static_cast<size_t>(k)];
    const double target = r.traces[4].values[static_cast<size_t>(k)];
    CHECK(out == Approx(-0.5 - std::sin(7 * k * t.world.step)).margin(1e-12));
    CHECK(target == std::clamp(out, lo, hi));  // the value in radians, clamped inside the stops
    clamped = clamped || target != out;
    // The elbow asks for 0.3 rad, inside [0 + margin, 45 deg - margin].
    CHECK(r.traces[5].values[static_cast<size_t>(k)] == 0.3);
    CHECK(r.traces[6].values[static_cast<size_t>(k)] <= 1.0);
    CHECK(r.traces[7].values[static_cast<size_t>(k)] >= r.min_forward);
  }
  CHECK(clamped);
  // The joint follows its target.
  double worst = 0;
  for (int k = 150; k < r.steps; ++k)
    worst = std::max(worst, std::fabs(r.traces[2].values[static_cast<size_t>(k)] - r.traces[4].values[static_cast<size_t>(k)]));
  CHECK(worst < 0.6);

  t.episode.trace = {"(pos w root)"};
  CHECK_THROWS_WITH(run_episode(t, c), Contains("unknown channel '(pos w root)'"));
}

TEST_CASE("targets stay inside the stops even for a value at a stop", "[sim][binding]") {
  TaskDef t = walk_task();
  t.episode.max_steps = 50;
  t.episode.inactivity_on = false;
  t.episode.trace = {"(target left-elbow)", "(target right-shoulder-y)"};
  const RunRecord r = run_episode(t, constant_controller(t.creature, -5.0));
  CHECK(r.traces[0].values[0] == t.creature.stop_margin);  // elbow stops [0, 45 deg]
  CHECK(r.traces[1].values[0] == t.creature.stop_margin);  // shoulder y stops [0, 70 deg]
}

TEST_CASE("energy: moving costs more than standing still, and no motor costs nothing", "[sim][binding]") {
  TaskDef t = walk_task();
  t.episode.max_steps = 300;
  t.episode.inactivity_on = false;
  const RunRecord still = run_episode(t, constant_controller(t.creature, 0.0));
  const RunRecord walk = run_episode(t, gait(t.creature, 7, -0.5, 3.14, false));
  CHECK(still.energy >= 0.0);
  CHECK(walk.energy > 5.0 * still.energy);
  CHECK(std::isfinite(walk.energy));
  // Weaker motors spend less on the same gait.
  TaskDef weak = t;
  weak.creature.motor_fmax = t.creature.motor_fmax / 4;
  CHECK(run_episode(weak, gait(t.creature, 7, -0.5, 3.14, false)).energy < walk.energy);
  // Motors off and the arms held at rest in zero gravity: nothing moves, nothing is spent.
  TaskDef off = t;
  off.creature.motor_fmax = 0;
  off.world.gravity = {0, 0, 0};
  off.scene.creature_offset = {0, 1, 0};
  const RunRecord none = run_episode(off, gait(t.creature, 7, -0.5, 3.14, false));
  CHECK(none.energy == 0.0);
}

namespace {

struct Recorder : FrameSink {
  int begins = 0, ends = 0;
  std::vector<int> steps;
  std::vector<double> times;
  std::vector<BodyTransform> last;
  size_t bodies = 0;
  RunRecord record;
  void begin(const CreatureDef& c, const SceneDef&) override {
    ++begins;
    bodies = c.bodies.size();
  }
  void frame(int step, double time, std::span<const BodyTransform> b) override {
    steps.push_back(step);
    times.push_back(time);
    last.assign(b.begin(), b.end());
  }
  void end(const RunRecord& r) override {
    ++ends;
    record = r;
  }
};

}  // namespace

TEST_CASE("the frame sink sees every state and the same record", "[sim][binding]") {
  TaskDef t = walk_task();
  t.episode.max_steps = 120;
  Recorder rec;
  const evo::Controller c = gait(t.creature, 7, -0.5, 3.14, false);
  const RunRecord r = run_episode(t, c, &rec);
  CHECK(rec.begins == 1);
  CHECK(rec.ends == 1);
  CHECK(rec.bodies == 5);
  REQUIRE(rec.steps.size() == static_cast<size_t>(r.steps) + 1);
  for (size_t i = 0; i < rec.steps.size(); ++i) {
    CHECK(rec.steps[i] == static_cast<int>(i));
    CHECK(rec.times[i] == static_cast<double>(i) * t.world.step);
  }
  REQUIRE(rec.last.size() == 5);
  CHECK(rec.last[0].position == r.final_pos);
  CHECK(rec.record == r);
  // Watching does not change the run.
  CHECK(run_episode(t, c) == r);
}

TEST_CASE("self-collision skips jointed pairs and stops a folded arm at the body", "[sim][binding]") {
  TaskDef t = walk_task();
  t.episode.max_steps = 200;
  t.episode.inactivity_on = false;
  TaskDef s = t;
  s.world.self_collision = true;
  // At rest only jointed pairs touch (the upper arms' ends lie on the body's
  // side faces): skipping them leaves the run bit-identical.
  const evo::Controller still = constant_controller(t.creature, 0.0);
  CHECK(run_episode(s, still) == run_episode(t, still));
  // Table 4.1's stops keep the Sims arms clear of the body and of each other.
  // Widened (shoulder y to 109 degrees, elbow to 86), folded arms cross in
  // front of the body: with self-collision they are stopped, without they pass.
  for (TaskDef* u : {&t, &s}) {
    for (int j : {0, 2}) u->creature.joints[static_cast<size_t>(j)].hi[1] = 1.9;
    for (int j : {1, 3}) u->creature.joints[static_cast<size_t>(j)].hi[0] = 1.5;
    u->episode.trace = {"(angle y left-elbow)", "(pos x left-forearm)", "(pos z left-forearm)", "(angle y left-shoulder)"};
  }
  const evo::Controller fold = sim_test::controller(t.creature, {"0", "1.9", "1.5", "0", "1.9", "1.5"});
  const RunRecord free = run_episode(t, fold);
  const RunRecord hit = run_episode(s, fold);
  CHECK(free.trajectory_hash != hit.trajectory_hash);
  CHECK_FALSE(hit.failed);
  // Free, the left shoulder reaches its target and the left forearm crosses the
  // body's mid-plane; blocked, the shoulder stops short and the forearm stays on its side.
  CHECK(free.traces[3].values.back() > 1.8);
  CHECK(hit.traces[3].values.back() < 1.6);
  CHECK(free.traces[1].values.back() < 0.0);
  CHECK(hit.traces[1].values.back() > 0.2);
}
