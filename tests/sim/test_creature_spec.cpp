// The creature form (sim/creature_spec.cpp): the Sims creature, BVH figures and DeepMimic's
// humanoid written and read back bit for bit (every field: the wire encoding of the whole
// task is byte for byte the same) and running the same run; rows left out take the defaults;
// bad forms are ParseErrors at the datum that is wrong.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "sim/creature_spec.hpp"
#include "sim/sim.hpp"

using namespace evo::sim;
using Catch::Matchers::Contains;

namespace {

const std::string kData = EVO_TEST_DATA;
const std::string kDeepMimic = std::string(EVO_DATA) + "/deepmimic";

/// The wire bytes of a task with creature `c` (every field of CreatureDef, sim/wire.cpp).
std::string bytes_of(const CreatureDef& c) {
  TaskDef t;
  t.creature = c;
  std::string out;
  encode(out, t);
  return out;
}

/// A controller over `c`'s DOFs whose targets differ from DOF to DOF.
evo::Controller mover(const CreatureDef& c) {
  evo::Controller ctl;
  ctl.dofs = c.dof_names();
  for (size_t i = 0; i < ctl.dofs.size(); ++i)
    ctl.genomes.push_back(evo::constant_genome(0.3 * static_cast<double>(i % 5) - 0.6));
  return ctl;
}

RunRecord run_of(const CreatureDef& c) {
  WorldDef w;
  w.step = c.motor == Motor::PD ? 0.002 : w.step;
  EpisodeDef e;
  e.max_steps = 150;
  SceneDef s = ground_scene();
  place_creature(s, c);
  return run_episode(w, c, s, e, mover(c));
}

void check_round_trip(const CreatureDef& c) {
  const std::string text = creature_text(c);
  const CreatureDef back = read_creature(text, "figure.creature");
  CHECK(back.name == c.name);
  CHECK(bytes_of(back) == bytes_of(c));
  CHECK(creature_text(back) == text);
  const RunRecord a = run_of(c), b = run_of(back);
  CHECK(a.steps > 0);
  CHECK(a.trajectory_hash == b.trajectory_hash);
  CHECK(a == b);
}

std::string message_of(const std::string& text) {
  try {
    read_creature(text, "f.creature");
  } catch (const evo::ParseError& e) {
    return std::to_string(e.line()) + ":" + std::to_string(e.column()) + ": " + e.message();
  }
  return "no error";
}

}  // namespace

TEST_CASE("creature form: the Sims creature round-trips bit for bit", "[sim][spec][creature]") {
  const CreatureDef c = sims_creature();
  check_round_trip(c);
  const std::string text = creature_text(c);
  CHECK_THAT(text, Contains("(creature sims\n  (body root (parent #f) (shape box"));
  CHECK_THAT(text, Contains("(dof left-elbow left-elbow"));
  CHECK_THAT(text, Contains("(motor velocity)"));
  // A change of the text is a change of the run.
  CreatureDef weaker = c;
  weaker.motor_fmax = 5.0;
  CHECK(run_of(weaker).trajectory_hash != run_of(c).trajectory_hash);
}

TEST_CASE("creature form: BVH figures round-trip, with their clip and skeleton", "[sim][spec][creature][bvh]") {
  const CreatureDef thesis = bvh_to_creature_file(kData + "/thesis-sims.bvh", kData + "/thesis-sims.limits");
  REQUIRE(!thesis.source_skeleton.joints.empty());
  check_round_trip(thesis);
  // The mocap walk (data/mocap)'s humanoid, with its clip as the reference (as track-task gives it)
  // and the balance sensors.
  const std::string mocap = std::string(EVO_MOCAP_DATA) + "/mocapbank-walk.bvh";
  CreatureDef walker = bvh_to_creature_file(mocap, std::string(EVO_MOCAP_DATA) + "/mocapbank-walk.limits");
  walker.reference = reference_clip(walker, read_bvh_file(mocap), "mocapbank-walk");
  walker.balance_sensors = true;
  REQUIRE(walker.reference.frames > 0);
  check_round_trip(walker);
  CHECK_THAT(creature_text(walker), Contains("\n  (reference\n    (name \"mocapbank-walk\")"));
  CHECK_THAT(creature_text(walker), Contains("(sensors balance)"));
  const CreatureDef toe = bvh_to_creature_file(kData + "/toe-rig.bvh", kData + "/toe-rig.limits");
  check_round_trip(toe);
  CHECK_THAT(creature_text(toe), Contains("(source-skeleton"));
}

TEST_CASE("creature form: DeepMimic's humanoid round-trips (capsules, spheres, ball joints, PD)",
          "[sim][spec][creature][deepmimic]") {
  DeepMimicOptions opt;
  opt.gains = read_deepmimic_gains_file(kDeepMimic + "/humanoid3d_ctrl.txt");
  CreatureDef c = read_deepmimic_character_file(kDeepMimic + "/humanoid3d.txt", opt);
  c.gait_sensors = true;
  check_round_trip(c);
  const std::string text = creature_text(c);
  CHECK_THAT(text, Contains("(shape capsule "));
  CHECK_THAT(text, Contains("(shape sphere "));
  CHECK_THAT(text, Contains("(type ball)"));
  CHECK_THAT(text, Contains("(sensors gait)"));
  CHECK_THAT(text, Contains("(motor pd)"));
  // With DeepMimic's walk as its reference clip: a wrapped cycle with the root's turns.
  c.reference = read_deepmimic_motion_file(kDeepMimic + "/humanoid3d_walk.txt", c);
  REQUIRE(c.reference.wrap);
  REQUIRE(!c.reference.root_turn.empty());
  check_round_trip(c);
  CHECK_THAT(creature_text(c), Contains("(wrap #t)"));
}

TEST_CASE("creature form: rows left out are the defaults", "[sim][spec][creature]") {
  const CreatureDef c = read_creature(
      "(creature two (body a (shape box 1 1 1)) (body b (parent a) (shape sphere 0.5) (position 0 1 0))\n"
      " (joint j (type hinge) (bodies a b) (anchor 0 0.5 0) (axis z 0 0 1 -1 1 -1)) (dof j-z j z))");
  const CreatureDef d;
  CHECK(c.bodies.size() == 2);
  CHECK(c.bodies[1].parent == 0);
  CHECK(c.bodies[1].size == Vec3{0.5, 0.5, 0.5});
  CHECK(c.bodies[0].density == BodyDef{}.density);
  CHECK(c.motor_gain == d.motor_gain);
  CHECK(c.motor_fmax == d.motor_fmax);
  CHECK(c.dofs[0].joint == 0);
  CHECK(c.dofs[0].axis == 0);
  CHECK(c.joints[0].axis_label[0] == "z");
  // The defaults of unused axes are as JointDef's.
  CHECK(c.joints[0].axis_label[1] == JointDef{}.axis_label[1]);
}

TEST_CASE("creature form: errors name the line, column and what was expected", "[sim][spec][creature]") {
  CHECK(message_of("(creature x (body a (shape box 1 1 1)) (body b (parent c)))") ==
        "1:56: (parent BODY|#f): no body named c");
  CHECK(message_of("(creature x\n (body a (shape cone 1)))") ==
        "2:17: (shape box X Y Z | capsule DIAMETER LENGTH | sphere DIAMETER) must be box, capsule or sphere, not cone");
  CHECK(message_of("(creature x (body a (shape box 1 1 1) (shape box 1 1 1)))") == "1:39: (shape ...) given twice");
  CHECK(message_of("(creature x (body a (shape box 1 one 1)))") ==
        "1:34: (shape box X Y Z | capsule DIAMETER LENGTH | sphere DIAMETER) must be a real number, not one");
  CHECK(message_of("(creature x (body a (shape capsule 1)))") ==
        "1:21: expected (shape capsule DIAMETER LENGTH), found (shape capsule 1)");
  CHECK_THAT(message_of("(creature x (body a (shape box 1 1 1) (colour red)))"),
             Contains("1:39: expected a row of (body NAME ...): (parent ...), (shape ...)"));
  CHECK(message_of("(creature x (body a) (body a))") == "1:28: a second body named a");
  CHECK_THAT(message_of("(creature x (body a (shape box 1 1 1)) (joint j (bodies a a)))"),
             Contains("1:1: creature x: ") && Contains("joint 0 \"j\": body indices out of range or equal"));
  CHECK(message_of("(controller)") == "1:1: expected (creature NAME ROW ...), found (controller)");
  CHECK(message_of("") == "1:1: expected (creature NAME ROW ...), found nothing");
  CHECK(message_of("(creature x (body a)) (creature y (body a))") ==
        "1:23: expected one (creature NAME ROW ...) form, found more after it");
  CHECK(message_of("(creature x (body a) (sensors balance sight))") ==
        "1:39: expected (sensors GROUP ...), each GROUP balance, gait or ref-vel, found sight");
  // A reader error keeps the file and position.
  try {
    read_creature("(creature x (body a", "f.creature");
    FAIL("no error");
  } catch (const evo::ParseError& e) {
    CHECK(e.file() == "f.creature");
  }
}

TEST_CASE("creature form: files are written atomically and read back", "[sim][spec][creature]") {
  const std::string path = std::string(std::getenv("TMPDIR") ? std::getenv("TMPDIR") : "/tmp") + "/evo-creature-" +
                           std::to_string(::getpid()) + ".creature";
  const CreatureDef c = sims_creature();
  write_creature_file(c, path);
  CHECK(bytes_of(read_creature_file(path)) == bytes_of(c));
  std::remove(path.c_str());
  CHECK_THROWS_AS(read_creature_file(path), std::runtime_error);
}
