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
  t.world.gravity = {0.0, -0.0, 0.0};  // the sign of zero survives
  t.episode.trace = {"(pos z root)", "(target right-elbow)"};
  t.episode.max_steps = 200;
  const std::string b = bytes_of(t);
  const TaskDef back = decode_task(b);
  CHECK(bytes_of(back) == b);
  CHECK(same_bits(back.world.gravity.y, -0.0));
  CHECK(back.creature.dof_names() == t.creature.dof_names());
  CHECK(back.episode.trace == t.episode.trace);
  const evo::Controller c = sim_test::gait(t.creature, 7, -0.5, 3.14, false);
  CHECK(run_episode(back, c) == run_episode(t, c));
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
