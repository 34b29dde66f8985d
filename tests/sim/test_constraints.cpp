// The hard constraints of thesis 5.2, each triggered by a hand-written
// controller, each switchable, and a controller that completes the run.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "sim/sim.hpp"
#include "sim_test_support.hpp"

using namespace evo::sim;
using sim_test::constant_controller;
using sim_test::gait;

TEST_CASE("an alternating gait walks the whole run without an exit", "[sim][constraints]") {
  const TaskDef t = walk_task();
  const RunRecord r = run_episode(t, gait(t.creature, 7, -0.5, 3.14, false));
  CHECK(r.exit == ExitReason::Completed);
  CHECK_FALSE(r.failed);
  CHECK(r.steps == 2500);
  CHECK(r.final_pos.z > 5.0);  // it walks toward +Z
  CHECK(r.max_pos.z >= r.final_pos.z);
  CHECK(r.min_pos.y <= r.start_pos.y);
  CHECK(r.min_forward >= 0.2);
  CHECK(r.min_up >= 0.3);
  CHECK(r.energy > 0.0);
  CHECK(r.ground_contacts[2] > 0);  // the left forearm pushes on the ground
}

TEST_CASE("inactivity: a still creature ends at the first check", "[sim][constraints]") {
  TaskDef t = walk_task();
  const RunRecord r = run_episode(t, constant_controller(t.creature, 0.0));
  CHECK(r.exit == ExitReason::Inactive);
  CHECK(r.steps == 100);
  CHECK_FALSE(r.failed);
  CHECK(exit_reason_name(r.exit) == "inactive");

  t.episode.inactivity_period = 37;
  CHECK(run_episode(t, constant_controller(t.creature, 0.0)).steps == 37);

  t.episode.inactivity_on = false;
  t.episode.max_steps = 300;
  const RunRecord off = run_episode(t, constant_controller(t.creature, 0.0));
  CHECK(off.exit == ExitReason::Completed);
  CHECK(off.steps == 300);

  // The walker moves more than a metre in some periods: a 1 m threshold stops it.
  t = walk_task();
  t.episode.inactivity_min_move = 1.0;
  const RunRecord walker = run_episode(t, gait(t.creature, 7, -0.5, 3.14, false));
  CHECK(walker.exit == ExitReason::Inactive);
  CHECK(walker.steps % 100 == 0);
}

TEST_CASE("max height: root above the factor times the body height", "[sim][constraints]") {
  TaskDef t = walk_task();
  const evo::Controller walker = gait(t.creature, 7, -0.5, 3.14, false);
  const RunRecord normal = run_episode(t, walker);
  REQUIRE(normal.max_pos.y > 1.1);  // the walker lifts its body a little
  REQUIRE(normal.max_pos.y < 2.0 * t.creature.body_height());
  t.episode.max_height_factor = 0.55;  // 1.1 m above the floor
  const RunRecord r = run_episode(t, walker);
  CHECK(r.exit == ExitReason::MaxHeight);
  CHECK(r.steps < 2500);
  CHECK(r.final_pos.y > 1.1);
  CHECK_FALSE(r.failed);
  t.episode.max_height_on = false;
  CHECK(run_episode(t, walker).exit == ExitReason::Completed);

  // The height counts from the surface the creature starts on: on the beam
  // (top at 1 m) the same threshold is 1 m higher.
  TaskDef b = beam_task();
  b.episode.inactivity_on = false;
  b.episode.max_steps = 200;
  b.episode.max_height_factor = 0.55;
  CHECK(run_episode(b, constant_controller(b.creature, 0.0)).exit == ExitReason::Completed);
  b.episode.max_height_factor = 0.45;  // 0.9 m above the beam: the resting root is at 1 m
  const RunRecord high = run_episode(b, constant_controller(b.creature, 0.0));
  CHECK(high.exit == ExitReason::MaxHeight);
  CHECK(high.steps == 1);
}

TEST_CASE("forward direction: a creature that turns away ends as backwards", "[sim][constraints]") {
  TaskDef t = walk_task();
  // Out-of-phase by a quarter period with oscillating elbows: it turns.
  const evo::Controller turner = gait(t.creature, 12, -0.7, 1.57, true);
  const RunRecord r = run_episode(t, turner);
  CHECK(r.exit == ExitReason::Backwards);
  CHECK(r.min_forward < 0.2);
  CHECK(r.min_forward > 0.1);  // it ends at the first step below the threshold
  CHECK_FALSE(r.failed);
  t.episode.forward_min = -1.0;  // never
  const RunRecord on = run_episode(t, turner);
  CHECK(on.exit != ExitReason::Backwards);
  CHECK(on.steps > r.steps);
  CHECK(on.min_forward < r.min_forward);
  t.episode.forward_min = 0.2;
  t.episode.forward_on = false;
  CHECK(run_episode(t, turner).exit != ExitReason::Backwards);
}

TEST_CASE("horizontal: a creature that tips over ends as horizontal", "[sim][constraints]") {
  TaskDef t = walk_task();
  // A quarter period out of phase, slow and without elbows: it tips over.
  const evo::Controller tipper = gait(t.creature, 3, -0.5, 1.57, false);
  const RunRecord r = run_episode(t, tipper);
  CHECK(r.exit == ExitReason::Horizontal);
  CHECK(r.min_up < 0.3);
  CHECK_FALSE(r.failed);
  t.episode.horizontal_on = false;
  const RunRecord off = run_episode(t, tipper);
  CHECK(off.exit != ExitReason::Horizontal);
  CHECK(off.min_up < r.min_up);

  // A rolled start (80 degrees about Z) is horizontal at once; 60 degrees is not.
  auto rolled = [](double deg) {
    TaskDef u = walk_task();
    const Quat q = axis_angle({0, 0, 1}, deg * M_PI / 180.0);
    u.creature = sims_creature();
    for (BodyDef& b : u.creature.bodies) b.orientation = q;
    u.creature.joints.clear();  // a single free box per body is enough for the check
    u.creature.dofs.clear();
    u.creature.bodies.resize(1);
    u.scene.creature_offset = {0, 2, 0};
    u.episode.max_steps = 5;
    evo::Controller none;
    return run_episode(u, none);
  };
  const RunRecord r80 = rolled(80);
  CHECK(r80.exit == ExitReason::Horizontal);
  CHECK(r80.steps == 1);
  CHECK(rolled(60).exit == ExitReason::Completed);
}

TEST_CASE("constraints_fail turns a constraint exit into a failure", "[sim][constraints]") {
  TaskDef t = walk_task();
  t.episode.constraints_fail = true;
  const RunRecord r = run_episode(t, constant_controller(t.creature, 0.0));
  CHECK(r.exit == ExitReason::Inactive);
  CHECK(r.failed);
}

TEST_CASE("balance beam: resting on the beam is fine, falling off is ground contact", "[sim][constraints][beam]") {
  TaskDef t = beam_task();
  const RunRecord still = run_episode(t, constant_controller(t.creature, 0.0));
  CHECK(still.exit == ExitReason::Inactive);
  for (int n : still.ground_contacts) CHECK(n == 0);
  CHECK(still.final_pos.y == Approx(2.0).margin(0.01));  // on the 1 m beam

  // Started with its centre beyond the beam's edge, the creature tips off and touches the ground.
  t.scene.creature_offset.x = find_box(t.scene, "beam")->size.x / 2 + 0.3;
  const RunRecord fall = run_episode(t, constant_controller(t.creature, 0.0));
  CHECK(fall.exit == ExitReason::GroundContact);
  CHECK_FALSE(fall.failed);
  CHECK(exit_reason_name(fall.exit) == "ground-contact");
  int touching = 0;
  for (int n : fall.ground_contacts) touching += n;
  CHECK(touching >= 1);
  CHECK(fall.steps < 100);

  // Switched off, the run goes on with the contacts counted.
  t.episode.ground_contact_on = false;
  t.episode.inactivity_on = false;
  t.episode.max_steps = 300;
  const RunRecord on = run_episode(t, constant_controller(t.creature, 0.0));
  CHECK(on.exit != ExitReason::GroundContact);
  CHECK(on.steps > fall.steps);
  int later = 0;
  for (int n : on.ground_contacts) later += n;
  CHECK(later > touching);

  // On the ground scene, ground contact is normal.
  TaskDef g = walk_task();
  const RunRecord walk = run_episode(g, gait(g.creature, 7, -0.5, 3.14, false));
  CHECK(walk.exit == ExitReason::Completed);
  CHECK(walk.ground_contacts[0] + walk.ground_contacts[2] > 0);
}

TEST_CASE("target distance is tracked when the scene has a target", "[sim][constraints]") {
  TaskDef t = walk_task();
  t.scene.has_target = true;
  t.scene.target = {0, 1, 20};
  const RunRecord r = run_episode(t, gait(t.creature, 7, -0.5, 3.14, false));
  CHECK(r.min_target_distance <= r.final_target_distance);
  CHECK(r.final_target_distance < 20.0 - 5.0);
  const double dx = r.final_pos.x, dy = r.final_pos.y - 1, dz = r.final_pos.z - 20;
  CHECK(r.final_target_distance == Approx(std::sqrt(dx * dx + dy * dy + dz * dz)));
  const RunRecord none = run_episode(walk_task(), gait(t.creature, 7, -0.5, 3.14, false));
  CHECK(none.final_target_distance == 0.0);
}

TEST_CASE("balance beam: passing the far end ends the run as crossed, not failed", "[sim][constraints][beam]") {
  TaskDef t = beam_task();
  const double end = kBeamStartZ + kBeamLength;
  CHECK(end == Approx(10.0));
  t.scene.creature_offset.z = end + 0.01;  // the root starts just past the end
  const RunRecord past = run_episode(t, constant_controller(t.creature, 0.0));
  CHECK(past.exit == ExitReason::Crossed);
  CHECK(exit_reason_name(past.exit) == "crossed");
  CHECK_FALSE(past.failed);
  CHECK(past.steps == 1);

  t.scene.creature_offset.z = end - 1.0;  // a metre short of it: resting there never crosses
  const RunRecord short_of = run_episode(t, constant_controller(t.creature, 0.0));
  CHECK(short_of.exit == ExitReason::Inactive);

  // The ground scene has no beam end: far along +Z is just far.
  TaskDef g = walk_task();
  g.scene.creature_offset.z = end + 5.0;
  CHECK(run_episode(g, constant_controller(g.creature, 0.0)).exit == ExitReason::Inactive);
}

// ---------------------------------------------------------------------------
// Figure scales in the constraints, and the fallen exit
// ---------------------------------------------------------------------------

namespace {

const std::string kMocap = std::string(EVO_MOCAP_DATA) + "/mocapbank-walk.bvh";
const std::string kMocapLimits = std::string(EVO_MOCAP_DATA) + "/mocapbank-walk.limits";

/// The mocap humanoid on the ground: Auto (QuickStep, 60 iterations), friction 1 (the Scheme
/// tasks' default).
TaskDef humanoid_task() {
  TaskDef t = walk_task();
  t.creature = bvh_to_creature_file(kMocap, kMocapLimits);
  t.world.solver = WorldDef::Solver::Auto;
  t.world.mu = 1.0;
  return t;
}

}  // namespace

TEST_CASE("a BVH figure is not ended by max-height: it counts in the figure's standing height", "[sim][constraints][humanoid]") {
  TaskDef t = humanoid_task();
  t.episode.max_steps = 50;
  t.episode.inactivity_on = false;
  const RunRecord r = run_episode(t, constant_controller(t.creature, 0.0));
  CHECK(r.exit == ExitReason::Completed);
  CHECK(r.steps == 50);
  // And it does fire on the figure's scale: the hips (1.0 m) are above 0.5 standing heights.
  t.episode.max_height_factor = 0.5;
  const RunRecord low = run_episode(t, constant_controller(t.creature, 0.0));
  CHECK(low.exit == ExitReason::MaxHeight);
  CHECK(low.steps == 1);
}

TEST_CASE("the all-zero controller keeps the mocap humanoid standing in its rest pose for 22.5 s", "[sim][constraints][humanoid]") {
  TaskDef t = humanoid_task();
  // Under either friction model: ODE's force limit (walk-task's) and Coulomb friction, which
  // stand-task and track-task use.
  const WorldDef::Friction model = GENERATE(WorldDef::Friction::ForceLimit, WorldDef::Friction::Coulomb);
  t.world.friction = model;
  INFO("friction model " << static_cast<int>(model));
  t.episode.inactivity_on = false;  // standing still is the point here
  t.episode.fallen_on = true;
  t.episode.fallen_contact_on = true;  // only the feet may touch the ground
  t.episode.trace = {"(pos y hips)"};
  REQUIRE(t.episode.max_steps == 2500);
  const RunRecord r = run_episode(t, constant_controller(t.creature, 0.0));
  CHECK(r.exit == ExitReason::Completed);
  CHECK(r.steps == 2500);
  CHECK_FALSE(r.failed);
  CHECK(r.steps * t.world.step == Approx(22.5));
  // It stays in its rest pose: the hips move less than 2 cm in any direction.
  CHECK(std::fabs(r.final_pos.y - r.start_pos.y) < 0.01);
  CHECK(std::fabs(r.final_pos.x - r.start_pos.x) < 0.02);
  CHECK(std::fabs(r.final_pos.z - r.start_pos.z) < 0.02);
  CHECK(r.min_pos.y > r.start_pos.y - 0.01);
  CHECK(r.min_up > 0.99);
  // On its feet (all but the first few steps, while it settles), and only its feet.
  for (size_t b = 0; b < r.ground_contacts.size(); ++b) {
    INFO(t.creature.bodies[b].name);
    if (t.creature.is_foot(static_cast<int>(b))) CHECK(r.ground_contacts[b] >= 2490);
    else CHECK(r.ground_contacts[b] == 0);
  }
}

TEST_CASE("fallen: the root below a fraction of the standing height, or a non-foot body down", "[sim][constraints][humanoid]") {
  TaskDef t = humanoid_task();
  t.episode.max_steps = 600;
  t.episode.inactivity_on = false;
  t.episode.forward_on = false;
  t.episode.horizontal_on = false;
  // Motors off: the figure collapses.
  for (JointDef& j : t.creature.joints) j.fmax[0] = j.fmax[1] = 0.0;
  const evo::Controller zero = constant_controller(t.creature, 0.0);
  const RunRecord limp = run_episode(t, zero);
  REQUIRE(limp.exit == ExitReason::Completed);
  REQUIRE(limp.min_pos.y < 0.6);
  t.episode.fallen_on = true;
  const RunRecord fell = run_episode(t, zero);
  CHECK(fell.exit == ExitReason::Fallen);
  CHECK(exit_reason_name(fell.exit) == "fallen");
  CHECK_FALSE(fell.failed);
  CHECK(fell.final_pos.y < t.episode.fallen_fraction * t.creature.standing_height());
  CHECK(fell.steps < limp.steps);
  // The contact clause: a knee reaches the ground while the hips are still high.
  t.episode.fallen_fraction = 0.1;
  const RunRecord kneeling = run_episode(t, zero);
  CHECK(kneeling.exit == ExitReason::Completed);  // the hips never sink below 0.1 of the height
  t.episode.fallen_contact_on = true;
  const RunRecord touched = run_episode(t, zero);
  CHECK(touched.exit == ExitReason::Fallen);
  CHECK(touched.steps < 600);
  CHECK(touched.final_pos.y > 0.3);
  // A fraction is a fraction; a figure without feet cannot have the contact clause.
  t.episode.fallen_fraction = 1.5;
  CHECK_THROWS_WITH(run_episode(t, zero), Catch::Contains("fallen_fraction"));
  TaskDef s = walk_task();
  s.episode.fallen_on = s.episode.fallen_contact_on = true;
  CHECK_THROWS_WITH(run_episode(s, constant_controller(s.creature, 0.0)), Catch::Contains("has none"));
  // Off by default: the thesis's tasks are unchanged.
  CHECK_FALSE(EpisodeDef{}.fallen_on);
}

TEST_CASE("inactivity can be stated in body lengths", "[sim][constraints]") {
  TaskDef t = walk_task();
  const evo::Controller walker = gait(t.creature, 7, -0.5, 3.14, false);
  REQUIRE(run_episode(t, walker).exit == ExitReason::Completed);
  // A quarter of the Sims creature's 5.2 m: 1.3 m per 100 steps is more than the walker makes.
  t.episode.inactivity_min_move_lengths = 0.25;
  const RunRecord r = run_episode(t, walker);
  CHECK(r.exit == ExitReason::Inactive);
  CHECK(r.steps % 100 == 0);
  t.episode.inactivity_min_move_lengths = -1;
  CHECK_THROWS_WITH(run_episode(t, walker), Catch::Contains("inactivity_min_move_lengths"));
}
