// gltf-fixture OUTDIR: writes the files the outside-reader tests of docs/gltf.md check.
//
// For each case NAME (sims: the Sims creature walking with an arm gait; beam: the same gait on
// the balance beam; mocap: the mocap walk's BVH figure, data/mocap):
//   OUTDIR/NAME.glb and OUTDIR/NAME.gltf  export_gltf of the run at 30 fps;
//   OUTDIR/NAME.tsv  the simulation's own body poses, recorded by a separate replay, at every
//                    keyframe that falls on a simulation step (frame k = step * 0.009 * 30):
//                    frame, time, body name, x y z (position), w x y z (quaternion);
//   OUTDIR/NAME.joints  the joint node names expected, one a line (mocap: the BVH file's own
//                       joint names, read here from the file).
//   OUTDIR/NAME.meshes  per body: its name, shape and the vertex count of its mesh
//                       (sim::shape_mesh), one a line, tab-separated.
//   OUTDIR/broken/sims-truncated.glb  sims.glb cut in half, which the validator must reject.
// Exits 1 with a message if data/mocap is missing: the tests must not skip silently.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "gltf/gltf.hpp"
#include "sim/sim_test_support.hpp"

using namespace evo::sim;

namespace {

// Records every frame a run sends.
struct Recorder : FrameSink {
  std::vector<std::vector<BodyTransform>> frames;
  std::vector<double> times;
  void begin(const CreatureDef&, const SceneDef&) override {}
  void frame(int, double time, std::span<const BodyTransform> b) override {
    frames.emplace_back(b.begin(), b.end());
    times.push_back(time);
  }
  void end(const RunRecord&) override {}
};

void write_case(const std::string& dir, const std::string& name, const TaskDef& t, const evo::Controller& k,
                const std::vector<std::string>& joints) {
  std::ofstream j(dir + "/" + name + ".joints");
  for (const std::string& n : joints) j << n << '\n';
  std::ofstream ms(dir + "/" + name + ".meshes");
  for (const BodyDef& b : t.creature.bodies)
    ms << b.name << '\t' << shape_name(b.shape) << '\t' << shape_mesh(b.shape, b.size).vertices() << '\n';
  evo::gltf::export_gltf(t, k, dir + "/" + name + ".glb");
  evo::gltf::export_gltf(t, k, dir + "/" + name + ".gltf");
  Recorder rec;
  run_episode(t, k, &rec);
  std::ofstream out(dir + "/" + name + ".tsv");
  out.precision(17);
  const double fps = 30.0;
  // Step s is keyframe k when s * step * fps is a whole number k (step 0.009: every 100 steps).
  for (size_t s = 0; s < rec.frames.size(); ++s) {
    const double kf = static_cast<double>(s) * t.world.step * fps;
    const double k = std::round(kf);
    if (std::abs(kf - k) > 1e-9) continue;
    for (size_t b = 0; b < rec.frames[s].size(); ++b) {
      const BodyTransform& p = rec.frames[s][b];
      out << static_cast<long>(k) << '\t' << rec.times[s] << '\t' << t.creature.bodies[b].name << '\t' << p.position.x << '\t'
          << p.position.y << '\t' << p.position.z << '\t' << p.orientation.w << '\t' << p.orientation.x << '\t'
          << p.orientation.y << '\t' << p.orientation.z << '\n';
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: gltf-fixture OUTDIR\n";
    return 2;
  }
  const std::string dir = argv[1];
  std::filesystem::create_directories(dir);
  try {
    TaskDef walk = walk_task();
    walk.episode.max_steps = 400;
    walk.episode.inactivity_on = false;
    walk.episode.forward_on = false;
    walk.episode.horizontal_on = false;
    const std::vector<std::string> sims_joints{"sims", "left-shoulder", "left-elbow", "right-shoulder", "right-elbow"};
    write_case(dir, "sims", walk, sim_test::gait(walk.creature, 7, -0.5, 3.14159, true), sims_joints);
    // A broken copy for the check that the validator does reject files: the GLB cut short.
    std::filesystem::create_directories(dir + "/broken");
    const std::string glb = evo::read_file(dir + "/sims.glb");
    evo::write_file_atomic(dir + "/broken/sims-truncated.glb", glb.substr(0, glb.size() / 2));

    TaskDef beam = beam_task();
    beam.episode.max_steps = 300;
    beam.episode.inactivity_on = false;
    write_case(dir, "beam", beam, sim_test::gait(beam.creature, 7, -0.5, 3.14159, true), sims_joints);

    const std::string bvh = std::string(EVO_MOCAP_DATA) + "/mocapbank-walk.bvh";
    if (!std::filesystem::exists(bvh)) {
      std::cerr << "gltf-fixture: " << bvh << " is missing (data/mocap); cannot test the BVH rig\n";
      return 1;
    }
    TaskDef mocap = walk_task();
    mocap.creature = bvh_to_creature_file(bvh, std::string(EVO_MOCAP_DATA) + "/mocapbank-walk.limits");
    mocap.episode.max_steps = 300;
    mocap.episode.max_height_on = false;
    mocap.episode.inactivity_on = false;
    mocap.episode.forward_on = false;
    mocap.episode.horizontal_on = false;
    std::vector<std::string> genomes;
    for (size_t i = 0; i < mocap.creature.dofs.size(); ++i)
      genomes.push_back(i % 2 ? "(* 0.4 (sin (* 5 time)))" : "(* 0.3 (cos (* 4 time)))");
    std::vector<std::string> bvh_joints;
    for (const BvhJoint& j : read_bvh_file(bvh).joints) bvh_joints.push_back(j.name);
    write_case(dir, "mocap", mocap, sim_test::controller(mocap.creature, genomes), bvh_joints);

    // DeepMimic's humanoid: capsules, spheres and box feet on ball joints, a sine on every DOF.
    DeepMimicOptions dm;
    dm.gains = read_deepmimic_gains_file(std::string(EVO_DATA) + "/deepmimic/humanoid3d_ctrl.txt");
    TaskDef humanoid = walk_task();
    humanoid.creature = read_deepmimic_character_file(std::string(EVO_DATA) + "/deepmimic/humanoid3d.txt", dm);
    humanoid.episode.max_steps = 300;
    humanoid.episode.max_height_on = false;
    humanoid.episode.inactivity_on = false;
    humanoid.episode.forward_on = false;
    humanoid.episode.horizontal_on = false;
    genomes.clear();
    for (size_t i = 0; i < humanoid.creature.dofs.size(); ++i)
      genomes.push_back(i % 2 ? "(* 0.4 (sin (* 5 time)))" : "(* 0.3 (cos (* 4 time)))");
    std::vector<std::string> humanoid_joints;  // the file's joint names (the bodies' sources)
    for (const BodyDef& b : humanoid.creature.bodies) humanoid_joints.push_back(b.source_name);
    write_case(dir, "humanoid", humanoid, sim_test::controller(humanoid.creature, genomes), humanoid_joints);
  } catch (const std::exception& e) {
    std::cerr << "gltf-fixture: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
