// The wire format (sim/wire.cpp): tasks, controllers and run records survive encoding bit for
// bit, and malformed bytes are refused with a UsageError instead of being trusted.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "sim/sim.hpp"
#include "sim_test_support.hpp"

using namespace evo::sim;

namespace {

template <class T>
std::string bytes_of(const T& v) {
  std::string out;
  encode(out, v);
  return out;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

TEST_CASE("wire: a task round-trips to the same bytes and the same runs", "[sim][wire]") {
  TaskDef t = beam_task();
  t.world.mu = 0.7;
  t.world.friction = WorldDef::Friction::Coulomb;
  t.world.gravity = {0.0, -0.0, 0.0};  // the sign of zero survives
  t.episode.trace = {"(pos z root)", "(target right-elbow)"};
  t.episode.max_steps = 200;
  const std::string b = bytes_of(t);
  const TaskDef back = decode_task(b);
  CHECK(bytes_of(back) == b);
  CHECK(same_bits(back.world.gravity.y, -0.0));
  CHECK(back.world.friction == WorldDef::Friction::Coulomb);
  CHECK(back.creature.dof_names() == t.creature.dof_names());
  CHECK(back.episode.trace == t.episode.trace);
  const evo::Controller c = sim_test::gait(t.creature, 7, -0.5, 3.14, false);
  CHECK(run_episode(back, c) == run_episode(t, c));
}

TEST_CASE("wire: a scene's boxes, tags, orientations and endings round-trip", "[sim][wire][scene]") {
  TaskDef t = beam_task();
  t.scene.name = "steps";
  t.scene.boxes.push_back({"step", {1.0, 0.2, 1.0}, {0.5, 0.1, 3.0}, axis_angle({1, 0, 0}, 0.1)});
  t.scene.endings.push_back({SceneEnding::Kind::Touch, "step", {}, {0, 0, 1}, ExitReason::Fallen});
  t.scene.endings.push_back({SceneEnding::Kind::Pass, "", {1, 2, 3}, {0, -1, 0}, ExitReason::Crossed});
  t.episode.max_steps = 50;
  const std::string b = bytes_of(t);
  const TaskDef back = decode_task(b);
  CHECK(bytes_of(back) == b);
  CHECK(back.scene.name == "steps");
  REQUIRE(back.scene.boxes.size() == 2);
  CHECK(back.scene.boxes[1].tag == "step");
  CHECK(back.scene.boxes[1].orientation == t.scene.boxes[1].orientation);
  REQUIRE(back.scene.endings.size() == 4);
  CHECK(back.scene.endings[2].tag == "step");
  CHECK(back.scene.endings[2].exit == ExitReason::Fallen);
  CHECK(back.scene.endings[3].normal == Vec3{0, -1, 0});
  const evo::Controller c = sim_test::gait(t.creature, 7, -0.5, 3.14, false);
  CHECK(run_episode(back, c) == run_episode(t, c));
  // A decoded scene is validated: a touch ending of a tag no box carries is refused.
  t.scene.endings[2].tag = "lava";
  CHECK_THROWS_AS(decode_task(bytes_of(t)), evo::UsageError);
}

TEST_CASE("wire: controllers and run records round-trip bit for bit", "[sim][wire]") {
  TaskDef t = walk_task();
  t.episode.max_steps = 150;
  t.episode.trace = {"(output right-elbow)"};
  const evo::Controller c = sim_test::gait(t.creature, 12, -0.7, 1.57, true);
  const std::string cb = bytes_of(c);
  CHECK(decode_controller(cb) == c);
  RunRecord r = run_episode(t, c);
  REQUIRE(!r.traces.empty());
  r.traces[0].values.push_back(std::numeric_limits<double>::quiet_NaN());
  const RunRecord back = decode_run_record(bytes_of(r));
  CHECK(back == r);  // bitwise, NaN included
  CHECK(back.trajectory_hash == r.trajectory_hash);
}

TEST_CASE("wire: truncated, padded or corrupt bytes are refused", "[sim][wire]") {
  const TaskDef t = walk_task();
  const std::string b = bytes_of(t);
  for (size_t cut : {size_t(0), size_t(7), b.size() / 2, b.size() - 1}) {
    INFO("cut at " << cut);
    CHECK_THROWS_AS(decode_task(b.substr(0, cut)), evo::UsageError);
  }
  CHECK_THROWS_AS(decode_task(b + "x"), evo::UsageError);  // trailing bytes
  // A count that claims more elements than the message holds fails before allocating them.
  std::string huge;
  const uint64_t n = uint64_t(1) << 60;
  huge.append(reinterpret_cast<const char*>(&n), 8);
  CHECK_THROWS_AS(decode_controller(huge), evo::UsageError);
  // A decoded task is validated like any other.
  TaskDef bad = t;
  bad.world.step = 5.0;
  CHECK_THROWS_AS(decode_task(bytes_of(bad)), evo::UsageError);
}

TEST_CASE("wire: a BVH humanoid task on QuickStep round-trips and replays the same run", "[sim][wire][humanoid]") {
  // Everything a worker rank needs of a humanoid: feet, per-joint FMax, stop fudge, tips, the
  // solver settings and the fallen constraint must arrive, or its records would differ.
  TaskDef t = walk_task();
  t.creature = bvh_to_creature_file(std::string(EVO_MOCAP_DATA) + "/mocapbank-walk.bvh",
                                    std::string(EVO_MOCAP_DATA) + "/mocapbank-walk.limits");
  t.world.solver = WorldDef::Solver::QuickStep;
  t.world.mu = 1.0;
  t.episode.max_steps = 60;
  t.episode.fallen_on = true;
  t.episode.inactivity_on = false;
  REQUIRE(!t.creature.feet.empty());
  const std::string b = bytes_of(t);
  const TaskDef back = decode_task(b);
  CHECK(bytes_of(back) == b);
  CHECK(back.creature.feet == t.creature.feet);
  CHECK(back.world.solver == WorldDef::Solver::QuickStep);
  CHECK(back.creature.joints[1].fmax[0] == t.creature.joints[1].fmax[0]);
  const evo::Controller zero = sim_test::constant_controller(t.creature, 0.0);
  CHECK(run_episode(back, zero) == run_episode(t, zero));
}
