// The definitions as data (sim/spec.hpp): every field of WorldDef, SceneDef and EpisodeDef has
// a row, the datums round-trip bit for bit through text and back, and the task settings check
// a value's shape while validate() alone checks its range.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <set>
#include <string>

#include "sim/sim.hpp"
#include "sim/spec.hpp"

using namespace evo::sim;
using evo::Datum;

namespace {

/// The datum of `text` (one datum).
Datum datum(const std::string& text) {
  const std::vector<Datum> d = evo::read_data(text);
  REQUIRE(d.size() == 1);
  return d[0];
}

/// The datum printed and read back.
Datum through_text(const Datum& d) { return datum(evo::print_datum(d)); }

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

/// Settings applied in order to walk_task() (apply_settings: validated once, at the end).
TaskDef with(const std::vector<std::pair<std::string, std::string>>& settings, TaskDef t = walk_task()) {
  std::vector<SettingValue> values;
  for (const auto& [key, text] : settings) values.push_back({key, datum(text), nullptr});
  apply_settings(t, values);
  return t;
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const evo::UsageError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("spec: each definition's rows have distinct keys and docs", "[sim][spec]") {
  auto check = [](auto rows) {
    std::set<std::string> keys;
    for (const auto& r : rows) {
      CHECK(keys.insert(r.key).second);
      CHECK(std::strlen(r.doc) > 0);
      CHECK(r.read != nullptr);
      CHECK(r.write != nullptr);
    }
    return keys.size();
  };
  CHECK(check(world_rows()) == 24);
  CHECK(check(scene_rows()) == 15);
  CHECK(check(episode_rows()) == 38);
}

TEST_CASE("spec: a definition's datum reads back bit for bit, through its text too", "[sim][spec]") {
  TaskDef t = beam_task();
  t.world.gravity = {0.1, -0.0, 1e-300};
  t.world.mu = 0.7;
  t.world.friction = WorldDef::Friction::Coulomb;
  t.world.solver = WorldDef::Solver::QuickStep;
  t.world.quickstep_iterations = 17;
  t.scene.name = "steps and \"quotes\"";
  t.scene.boxes.push_back({"a step", {1.0, 0.2, 1.0}, {0.5, 0.1, 3.0}, axis_angle({1, 0, 0}, 0.1)});
  t.scene.endings.push_back({SceneEnding::Kind::Pass, "", {1, 2, 3}, {0, -1, 0}, ExitReason::Crossed});
  t.scene.has_target = false;
  t.scene.target = {4, 5, 6};  // kept even while unused
  t.episode.trace = {"(pos y root)", "time"};
  t.episode.push_seed = 2147483647;
  t.episode.output_limit = 1e12;
  // main's gait and control fields (their rows carry them between MPI ranks)
  t.episode.gait_first_stance = -1;
  t.episode.gait_dwell = 0.31;
  t.episode.gait_timeout = 1.7;
  t.episode.control = EpisodeDef::Control::Simbicon;
  t.episode.simbicon_torso_kp = 1234.5;
  t.episode.simbicon_torso_kd = 0.1;
  for (bool text : {false, true}) {
    auto pass = [&](const Datum& d) { return text ? through_text(d) : d; };
    const WorldDef w = world_from_datum(pass(world_datum(t.world)));
    const SceneDef s = scene_from_datum(pass(scene_datum(t.scene)));
    const EpisodeDef e = episode_from_datum(pass(episode_datum(t.episode)));
    CHECK(evo::print_datum(world_datum(w)) == evo::print_datum(world_datum(t.world)));
    CHECK(evo::print_datum(scene_datum(s)) == evo::print_datum(scene_datum(t.scene)));
    CHECK(evo::print_datum(episode_datum(e)) == evo::print_datum(episode_datum(t.episode)));
    CHECK(same_bits(w.gravity.y, -0.0));
    CHECK(w.gravity.z == 1e-300);
    CHECK(s.boxes.back().orientation == t.scene.boxes.back().orientation);
    CHECK(s.endings.back().tag.empty());
    CHECK(s.target == Vec3{4, 5, 6});
    CHECK(s.name == t.scene.name);
    CHECK(e.trace == t.episode.trace);
    CHECK(e.push_seed == 2147483647u);
    CHECK(e.gait_first_stance == -1);
    CHECK(e.gait_dwell == 0.31);
    CHECK(e.gait_timeout == 1.7);
    CHECK(e.control == EpisodeDef::Control::Simbicon);
    CHECK(e.simbicon_torso_kp == 1234.5);
    CHECK(e.simbicon_torso_kd == 0.1);
  }
  // Missing keys keep their defaults; unknown keys and malformed values are refused.
  CHECK(world_from_datum(datum("(world (step 0.01))")).step == 0.01);
  CHECK(world_from_datum(datum("(world (step 0.01))")).cfm == WorldDef{}.cfm);
  CHECK_THROWS_WITH(world_from_datum(datum("(world (stepp 0.01))")), Catch::Contains("unknown key stepp"));
  CHECK_THROWS_WITH(world_from_datum(datum("(world (step fast))")), Catch::Contains("world step must be a real number"));
  CHECK_THROWS_WITH(episode_from_datum(datum("(episode (max-steps 2.5))")), Catch::Contains("must be an integer"));
  CHECK_THROWS_AS(scene_from_datum(datum("(world)")), evo::UsageError);
}

TEST_CASE("spec: settings read back as applied, in table order", "[sim][spec][settings]") {
  const TaskDef t = with({{"max-steps", "300"},
                          {"gravity", "-3"},
                          {"friction", "0.8"},
                          {"friction-model", "coulomb"},
                          {"solver", "(quickstep 20)"},
                          {"inactivity", "(50 1.5 body-lengths)"},
                          {"fallen", "0.5"},
                          {"pushes", "(40 2)"},
                          {"trace", "(\"(pos y root)\" time)"},
                          {"target", "#(1 2 3)"},
                          {"start-height", "2"}});
  CHECK(t.episode.max_steps == 300);
  CHECK(t.world.gravity == Vec3{0, -3, 0});
  CHECK(t.world.mu == 0.8);
  CHECK(t.world.friction == WorldDef::Friction::Coulomb);
  CHECK(t.world.solver == WorldDef::Solver::QuickStep);
  CHECK(t.world.quickstep_iterations == 20);
  CHECK(t.episode.inactivity_min_move_lengths == 1.5);
  CHECK(t.episode.fallen_fraction == 0.5);
  CHECK(t.episode.push_duration == 0.2);
  CHECK(t.episode.trace == std::vector<std::string>{"(pos y root)", "time"});
  CHECK(t.scene.has_target);
  CHECK(t.scene.start_height == 2.0);
  const auto settings = settings_of(t);
  size_t i = 0;
  for (const TaskSetting& row : task_settings()) {
    if (!row.write) continue;
    REQUIRE(i < settings.size());
    CHECK(settings[i].first == row.key);
    ++i;
  }
  CHECK(i == settings.size());
  // Each reported value applied again gives the same task (its settings print the same).
  TaskDef again = walk_task();
  for (const auto& [key, value] : settings) apply_setting(again, key, through_text(value));
  std::string a, b;
  encode(a, t);
  encode(b, again);
  CHECK(a == b);
}

TEST_CASE("spec: a setting checks the shape of its value, validate() its range", "[sim][spec][settings]") {
  // Shape: named by the setting, with what it must be.
  CHECK(message_of([] { with({{"max-steps", "many"}}); }) == "task setting max-steps must be an integer");
  CHECK(message_of([] { with({{"solver", "(quickstep)"}}); }).find("task setting solver must be step, auto or (quickstep ITERATIONS)") == 0);
  CHECK(message_of([] { with({{"friction-model", "sticky"}}); }) == "task setting friction-model must be force-limit or coulomb");
  CHECK(message_of([] { with({{"gravity", "#(0 1)"}}); }) == "task setting gravity must be #(X Y Z)");
  // Range: the definition's validate(), named by the setting and its value.
  CHECK(message_of([] { with({{"max-steps", "0"}}); }) ==
        "task setting max-steps 0: EpisodeDef: max_steps must be in [1, 1e8]");
  CHECK(message_of([] { with({{"step", "1"}}); }).find("task setting step 1: WorldDef: step must be in") == 0);
  CHECK(message_of([] { with({{"fallen", "2"}}); }).find("EpisodeDef: fallen_fraction must be in (0, 1]") != std::string::npos);
  CHECK(message_of([] { with({{"solver", "(quickstep 0)"}}); }).find("WorldDef: quickstep_iterations") != std::string::npos);
  CHECK(message_of([] { with({{"push-seed", "2147483648"}}); }).find("EpisodeDef: push_seed") != std::string::npos);
  CHECK(message_of([] { with({{"start-height", "-1"}}); }).find("SceneDef: start_height") != std::string::npos);
  // main's gait, control and simbicon-torso-gains settings, through the table.
  {
    const TaskDef g = with({{"gait", "(0.25 1.5 left)"}, {"control", "simbicon"}, {"simbicon-torso-gains", "(500 50)"}});
    CHECK(g.episode.gait_dwell == 0.25);
    CHECK(g.episode.gait_timeout == 1.5);
    CHECK(g.episode.gait_first_stance == -1);
    CHECK(g.episode.control == EpisodeDef::Control::Simbicon);
    CHECK(g.episode.simbicon_torso_kp == 500.0);
    CHECK(g.episode.simbicon_torso_kd == 50.0);
  }
  CHECK(message_of([] { with({{"gait", "(0.2 1)"}}); }) == "task setting gait must be (DWELL TIMEOUT FIRST), FIRST left or right");
  CHECK(message_of([] { with({{"gait", "(0.2 1 middle)"}}); }) ==
        "task setting gait must be (DWELL TIMEOUT FIRST), FIRST left or right, not middle");
  CHECK(message_of([] { with({{"control", "torque"}}); }) == "task setting control must be joint, simbicon or residual");
  CHECK(message_of([] { with({{"simbicon-torso-gains", "(1)"}}); }) == "task setting simbicon-torso-gains must be (KP KD)");
  CHECK(message_of([] { with({{"gait", "(2 1 left)"}}); }).find("EpisodeDef: gait_timeout must be longer than gait_dwell") !=
        std::string::npos);
  // Values whose zero or sign is how "off" is held are refused as values.
  CHECK(message_of([] { with({{"friction", "-1"}}); }).find("must be #f (infinite) or a number >= 0") != std::string::npos);
  CHECK(message_of([] { with({{"episode-seconds", "0"}}); }).find("seconds > 0") != std::string::npos);
  // A refused setting leaves the task as it was; an unknown key lists the table.
  TaskDef t = walk_task();
  CHECK_THROWS(apply_setting(t, "max-steps", datum("0")));
  CHECK(t.episode.max_steps == walk_task().episode.max_steps);
  const std::string unknown = message_of([] { with({{"no-such", "1"}}); });
  CHECK(unknown.find("unknown task setting no-such; known: max-steps gravity") == 0);
  CHECK(unknown == "unknown task setting no-such; known: " + task_setting_keys());
  CHECK(message_of([] { with({{"creature", "sims"}}); }) == "task setting creature takes a creature, not a datum");
  // A range that depends on another setting is checked once all are applied, and the error
  // names the setting after which the task fails so.
  CHECK(with({{"score-by", "target"}, {"target", "#(0 0 10)"}}).scene.score_by_target);
  CHECK(message_of([] { with({{"score-by", "target"}, {"max-steps", "10"}}); })
            .find("task setting score-by target: SceneDef: scoring by the distance to the target needs a target") == 0);
  CHECK(message_of([] { with({{"fallen", "(0.4 contact)"}}); }).find("task setting fallen (0.4 contact): TaskDef:") == 0);
}

TEST_CASE("spec: scenes by name or description", "[sim][spec][settings][scene]") {
  const TaskDef beam = with({{"scene", "beam"}});
  CHECK(evo::print_datum(settings_of(beam)[3].second) == "beam");
  const TaskDef steps = with({{"scene", "(steps (floor 0.5) (box step #(1 0.2 1) #(0 0.1 3) #(2 0 0 0)) (touch step fallen) "
                                        "(pass #(0 0 5) #(0 0 1) crossed))"}});
  CHECK(steps.scene.name == "steps");
  REQUIRE(steps.scene.boxes.size() == 1);
  CHECK(steps.scene.boxes[0].orientation == Quat{});  // normalized
  CHECK(evo::print_datum(settings_of(steps)[3].second) ==
        "(steps (floor 0.5) (box step #(1 0.2 1) #(0 0.1 3)) (touch step fallen) (pass #(0 0 5) #(0 0 1) crossed))");
  CHECK(message_of([] { with({{"scene", "(ground)"}}); }).find("built-in scenes") != std::string::npos);
  CHECK(message_of([] { with({{"scene", "(s (touch lava fallen))"}}); }).find("SceneDef: a touch ending names tag lava") !=
        std::string::npos);
  CHECK(message_of([] { with({{"scene", "(s (pass #(0 0 5) #(0 0 1) completed))"}}); }).find("other than completed") !=
        std::string::npos);
}
