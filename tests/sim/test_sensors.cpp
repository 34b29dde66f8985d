// The sensor list (CreatureDef::sensors(), read by run_episode) and the balance sensors:
// one list gives the names and the reads; the balance entries are opt-in, so the thesis's
// creature keeps exactly the thesis's terminals; pushes (EpisodeDef::push_at).
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "sim/sim.hpp"
#include "sim_test_support.hpp"

using namespace evo::sim;

namespace {

CreatureDef toe_rig() {
  return bvh_to_creature_file(std::string(EVO_TEST_DATA) + "/toe-rig.bvh", std::string(EVO_TEST_DATA) + "/toe-rig.limits");
}

// The walk task on the toe rig with its balance sensors, on QuickStep, for `steps` steps and
// without the inactivity constraint.
TaskDef balance_sensing_task(int steps) {
  TaskDef t = walk_task();
  t.creature = toe_rig();
  t.creature.balance_sensors = true;
  t.world.solver = WorldDef::Solver::QuickStep;
  t.episode.max_steps = steps;
  t.episode.inactivity_on = false;
  return t;
}

const Trace& trace(const RunRecord& r, const std::string& name) {
  for (const Trace& t : r.traces)
    if (t.name == name) return t;
  FAIL("no trace " << name);
  return r.traces.front();
}

}  // namespace

TEST_CASE("sensors: the one list gives the input names, in slot order", "[sim][sensors]") {
  const CreatureDef c = sims_creature();
  const std::vector<Sensor> s = c.sensors();
  const std::vector<std::string> in = c.inputs();
  REQUIRE(s.size() == in.size());
  for (size_t i = 0; i < s.size(); ++i) CHECK(s[i].name == in[i]);
  CHECK(s[0].kind == SensorKind::Time);
  CHECK(s[5].kind == SensorKind::Position);
  CHECK(s[5].index == 1);  // (pos y left-upper-arm)
  CHECK(s[5].axis == 1);
  CHECK(s[16].kind == SensorKind::Angle);
  CHECK(s[16].index == 0);
  // The thesis's creature offers exactly the thesis's 22 terminals.
  CHECK(in.size() == 22);
  for (const Sensor& x : s) CHECK(x.kind <= SensorKind::Angle);
}

TEST_CASE("sensors: balance entries follow the thesis's, one per foot and axis", "[sim][sensors]") {
  CreatureDef c = toe_rig();
  const std::vector<std::string> base = c.inputs();
  REQUIRE(c.feet.size() >= 2);
  c.balance_sensors = true;
  const std::vector<std::string> in = c.inputs();
  REQUIRE(in.size() == base.size() + c.feet.size() + 2 + 3 + 3 + 3);
  for (size_t i = 0; i < base.size(); ++i) CHECK(in[i] == base[i]);  // old slots keep their index
  size_t k = base.size();
  for (int f : c.feet) CHECK(in[k++] == "(contact " + c.bodies[static_cast<size_t>(f)].name + ")");
  const std::string root = c.bodies[static_cast<size_t>(c.root)].name;
  CHECK(in[k++] == "(pitch " + root + ")");
  CHECK(in[k++] == "(roll " + root + ")");
  CHECK(in[k++] == "(vel x " + root + ")");
  k += 2;
  CHECK(in[k++] == "(com x)");
  k += 2;
  CHECK(in[k++] == "(com-vel x)");
  k += 2;
  CHECK(k == in.size());
  // Every name reads as a genome input.
  const evo::OperatorSet ops = sim_test::test_operators(c);
  for (size_t i = 0; i < in.size(); ++i) CHECK(ops.input_index(in[i]) == static_cast<int>(i));
}

TEST_CASE("sensors: balance readings of a standing figure", "[sim][sensors]") {
  TaskDef t = balance_sensing_task(40);
  t.world.mu = 1.0;
  const std::string lfoot = t.creature.bodies[static_cast<size_t>(t.creature.feet[0])].name;
  const std::string root = t.creature.bodies[static_cast<size_t>(t.creature.root)].name;
  t.episode.trace = {"(contact " + lfoot + ")", "(pitch " + root + ")", "(roll " + root + ")", "(com y)",
                     "(com x)", "(vel y " + root + ")", "(com-vel y)"};
  const evo::Controller zero = sim_test::constant_controller(t.creature, 0.0);
  const RunRecord r = run_episode(t, zero);
  REQUIRE(r.steps == 40);
  const Trace& contact = trace(r, t.episode.trace[0]);
  CHECK(contact.values[0] == 0.0);     // nothing has touched before the first step
  CHECK(contact.values.back() == 1.0); // standing on it
  for (double v : contact.values) CHECK((v == 0.0 || v == 1.0));
  CHECK(std::fabs(trace(r, t.episode.trace[1]).values[0]) < 1e-9);  // upright at rest
  CHECK(std::fabs(trace(r, t.episode.trace[2]).values[0]) < 1e-9);
  // The centre of mass stands above the feet, near their middle.
  const double h = t.creature.standing_height();
  CHECK(trace(r, "(com y)").values.back() > 0.3 * h);
  CHECK(trace(r, "(com y)").values.back() < 0.9 * h);
  CHECK(std::fabs(trace(r, "(com x)").values.back()) < 0.1 * h);
  CHECK(trace(r, "(vel y " + root + ")").values[0] == 0.0);
  CHECK(trace(r, "(com-vel y)").values[0] == 0.0);
  // Sensors read, never act: the same run without them has the same trajectory.
  TaskDef off = t;
  off.creature.balance_sensors = false;
  off.episode.trace = {};
  CHECK(run_episode(off, zero).trajectory_hash == r.trajectory_hash);
}

TEST_CASE("sensors: a genome reading a balance input changes the run", "[sim][sensors]") {
  TaskDef t = balance_sensing_task(60);
  std::vector<std::string> texts(t.creature.dofs.size(), "0");
  const std::vector<std::string> zeros = texts;
  texts[0] = "(* 20 (com-vel z))";
  const RunRecord fed = run_episode(t, sim_test::controller(t.creature, texts));
  const RunRecord open = run_episode(t, sim_test::controller(t.creature, zeros));
  CHECK(fed.trajectory_hash != open.trajectory_hash);
}

TEST_CASE("pushes: seeded horizontal forces at each interval", "[sim][sensors][pushes]") {
  EpisodeDef e;
  const double dt = 0.009;
  CHECK(e.push_at(300, dt) == Vec3{});  // off by default
  e.push_force = 50.0;
  e.push_interval = 1.0;
  e.push_duration = 0.1;
  CHECK(e.push_at(0, dt) == Vec3{});
  CHECK(e.push_at(110, dt) == Vec3{});   // 0.99 s: before the first push
  const Vec3 p = e.push_at(112, dt);     // 1.008 s
  CHECK(std::hypot(p.x, p.z) == Approx(50.0).epsilon(1e-12));
  CHECK(p.y == 0.0);
  CHECK(e.push_at(120, dt) == p);        // the same push for its whole duration
  CHECK(e.push_at(125, dt) == Vec3{});   // 1.125 s: over
  const Vec3 q = e.push_at(225, dt);     // 2.025 s: the next one, another direction
  CHECK(std::hypot(q.x, q.z) == Approx(50.0).epsilon(1e-12));
  CHECK(q != p);
  EpisodeDef other = e;
  other.push_seed = 2;
  CHECK(other.push_at(112, dt) != p);
  e.push_duration = 1.0;
  CHECK_THROWS_AS(validate(e), evo::UsageError);  // must be shorter than the interval
  e.push_duration = 0.1;
  e.push_force = -1;
  CHECK_THROWS_AS(validate(e), evo::UsageError);
}

TEST_CASE("pushes: they move the figure, the same way every time", "[sim][sensors][pushes]") {
  TaskDef t = walk_task();
  t.episode.max_steps = 300;
  t.episode.inactivity_on = false;
  const evo::Controller zero = sim_test::constant_controller(t.creature, 0.0);
  const RunRecord still = run_episode(t, zero);
  t.episode.push_force = 30.0;
  t.episode.push_interval = 1.0;
  const RunRecord pushed = run_episode(t, zero);
  CHECK(pushed.trajectory_hash != still.trajectory_hash);
  CHECK(run_episode(t, zero) == pushed);
  const double moved = std::hypot(pushed.final_pos.x - still.final_pos.x, pushed.final_pos.z - still.final_pos.z);
  CHECK(moved > 0.01);
}
