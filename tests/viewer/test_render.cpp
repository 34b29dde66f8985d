// Rendering a scripted run offscreen and reading the pixels back.
#include <catch2/catch.hpp>
#include <sstream>

#include "viewer_test_support.hpp"

using namespace evo::viewer;
using viewer_test::pixel_distance;

namespace {

/// Options without the overlay (so text never covers what a test looks at).
RenderOptions plain(bool bodies = true) {
  RenderOptions o;
  o.overlay = false;
  o.bodies = bodies;
  return o;
}

}  // namespace

TEST_CASE("a replay keeps one frame per step plus the initial pose", "[viewer]") {
  const auto task = viewer_test::short_walk(120);
  const Recording rec = replay(task, viewer_test::walker(task));
  CHECK(rec.frame_count() == rec.record.steps + 1);
  CHECK(rec.record.steps == 120);
  CHECK(rec.frames[0].size() == task.creature.bodies.size());
  CHECK(rec.root_position(rec.frame_count() - 1) == rec.record.final_pos);
  CHECK(rec.step == task.world.step);
}

TEST_CASE("clip frames are sampled by time", "[viewer]") {
  Recording rec;
  rec.step = 0.009;
  rec.frames.resize(201);  // 200 steps: 1.8 s
  CHECK(clip_frame_count(rec, 25) == 46);
  CHECK(clip_frame_count(rec, 10) == 19);
  CHECK(frame_at_time(rec, 0.0) == 0);
  CHECK(frame_at_time(rec, 1.0 / 25) == 4);   // 0.04 s / 0.009 s = 4.44
  CHECK(frame_at_time(rec, 0.1) == 11);       // 11.1
  CHECK(frame_at_time(rec, 99.0) == 200);     // clamped to the last frame
  CHECK_THROWS_AS(clip_frame_count(rec, 0), evo::UsageError);
}

TEST_CASE("the camera projects its target to the centre of the image", "[viewer]") {
  Camera cam;
  cam.target = {1.0, 0.5, 3.0};
  double x = 0, y = 0;
  REQUIRE(cam.project(cam.target, 640, 360, &x, &y));
  CHECK(x == Approx(320).margin(1e-6));
  CHECK(y == Approx(180).margin(1e-6));
  // A point above the target projects above the centre (y counts from the bottom).
  REQUIRE(cam.project({1.0, 1.0, 3.0}, 640, 360, &x, &y));
  CHECK(y > 180);
  // Behind the eye: not projected.
  const evo::sim::Vec3 e = cam.eye();
  CHECK_FALSE(cam.project({2 * e.x - cam.target.x, 2 * e.y - cam.target.y, 2 * e.z - cam.target.z}, 640, 360, &x, &y));
}

TEST_CASE("the creature is drawn where its simulated root position projects", "[viewer]") {
  const auto task = viewer_test::short_walk(300);
  const Recording rec = replay(task, viewer_test::walker(task));
  const int w = 320, h = 240;
  for (int frame : {0, 150, 300}) {
    // A camera off to the side, not centred on the root, so the projection itself is tested.
    Camera cam = framing_camera(rec, 0);
    cam.yaw = 0.3;
    cam.pitch = 0.5;
    cam.target = {0.3, 0.4, 1.0};
    const Image with = render_image(rec, frame, cam, w, h, plain(true));
    const Image without = render_image(rec, frame, cam, w, h, plain(false));
    const evo::sim::Vec3 root = rec.root_position(frame);
    double px = 0, py = 0;
    REQUIRE(cam.project(root, w, h, &px, &py));
    const auto at_root = with.at(int(px), int(py));
    INFO("frame " << frame << " root pixel " << px << " " << py);
    CHECK(pixel_distance(at_root, without.at(int(px), int(py))) > 60);
    CHECK(int(at_root[2]) > int(at_root[0]) + 30);  // the root box is blue
    // 1.5 m above the root there is no body: the two images agree there.
    REQUIRE(cam.project({root.x, root.y + 1.5, root.z}, w, h, &px, &py));
    CHECK(with.at(int(px), int(py)) == without.at(int(px), int(py)));
  }
}

TEST_CASE("pixels change between frames of a moving run and not between renders of one frame", "[viewer]") {
  const auto task = viewer_test::short_walk(300);
  const Recording rec = replay(task, viewer_test::walker(task));
  const Camera cam = framing_camera(rec, 0);
  const Image a = render_image(rec, 0, cam, 200, 150, plain());
  const Image a2 = render_image(rec, 0, cam, 200, 150, plain());
  const Image b = render_image(rec, 250, cam, 200, 150, plain());
  CHECK(a.rgb == a2.rgb);
  size_t changed = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) changed += pixel_distance(a.at(x, y), b.at(x, y)) > 30;
  CHECK(changed > size_t(a.width * a.height / 100));
  // The top row is sky: the background colour.
  CHECK(viewer_test::pixel_distance(a.at(100, 149), kBackground) <= 3);
}

TEST_CASE("the overlay draws text in the top-left corner", "[viewer]") {
  const auto task = viewer_test::short_walk(50);
  const Recording rec = replay(task, viewer_test::walker(task));
  const Camera cam = framing_camera(rec, 50);
  RenderOptions with;
  with.caption.task = "walk";
  with.caption.generation = 7;
  with.caption.has_fitness = true;
  with.caption.fitness = 1.25;
  with.caption.terms = {{"height", -0.5}};
  const Image text = render_image(rec, 50, cam, 320, 240, with);
  const Image none = render_image(rec, 50, cam, 320, 240, plain());
  int bright = 0, differ = 0;
  for (int y = 240 - 60; y < 240; ++y)
    for (int x = 0; x < 160; ++x) {
      differ += pixel_distance(text.at(x, y), none.at(x, y)) > 30;
      bright += text.at(x, y)[0] > 240 && text.at(x, y)[1] > 240 && text.at(x, y)[2] > 240;
    }
  CHECK(differ > 200);
  CHECK(bright > 20);  // white glyph pixels
  const auto lines = overlay_lines(with.caption, rec, 50);
  REQUIRE(lines.size() == 4);
  CHECK(lines[0] == "task walk   generation 7");
  CHECK(lines[1] == "fitness 1.2500   style points: height -0.500");
  CHECK(lines[2] == "step 50 / 50   t 0.45 s");
  CHECK(lines[3] == "exit completed");
  with.caption.terms = {{"early-exit", -0.0}, {"direction", -0.0001}};
  CHECK(overlay_lines(with.caption, rec, 50)[1] == "fitness 1.2500   style points: early-exit 0.000 direction 0.000");
  with.caption.terms = {{"height", -0.5}};
  with.caption.fitness_note = "phase 0.707";
  CHECK(overlay_lines(with.caption, rec, 50)[1] == "fitness 1.2500 (phase 0.707)   style points: height -0.500");
}

TEST_CASE("overlay lines are wrapped to fit a 320 x 180 frame, keeping every word", "[viewer]") {
  const std::vector<std::string> lines = {
      "task walk-task   generation 49",
      "fitness 4.0937   style points: failed 0.000 height 0.000 axis -0.012 direction -0.004 early-exit 0.000",
      "step 1200 / 2500   t 10.80 s"};
  REQUIRE(overlay_text_width(lines[1]) > 300);  // the case the gallery GIFs clipped
  const auto wrapped = wrap_overlay_lines(lines, 320 - 20, 1.0f);
  CHECK(wrapped.size() > lines.size());
  std::string before, after;
  for (const auto& l : lines) before += l + " ";
  for (const auto& l : wrapped) {
    CHECK(overlay_text_width(l) <= 300);
    after += l + " ";
  }
  const auto words = [](const std::string& s) {
    std::vector<std::string> w;
    std::istringstream in(s);
    for (std::string x; in >> x;) w.push_back(x);
    return w;
  };
  CHECK(words(before) == words(after));
  CHECK(wrapped.front() == lines.front());  // a line that fits is kept as it is
  // At scale 2 (720-line frames) the same width holds half as many characters.
  CHECK(wrap_overlay_lines(lines, 300, 2.0f).size() > wrapped.size());
}

TEST_CASE("the beam scene and a target are drawn", "[viewer]") {
  evo::sim::TaskDef task = evo::sim::beam_task();
  task.episode.max_steps = 20;
  task.scene.has_target = true;
  task.scene.target = {0.0, 1.5, 4.0};
  const Recording rec = replay(task, sim_test::constant_controller(task.creature, 0.0));
  Camera cam = framing_camera(rec, 0);
  cam.distance = 9;
  RenderOptions scene_only = plain(false);
  scene_only.trail = false;
  RenderOptions nothing = scene_only;
  nothing.scene = false;
  const Image with = render_image(rec, 0, cam, 320, 240, scene_only);
  const Image without = render_image(rec, 0, cam, 320, 240, nothing);
  double px = 0, py = 0;
  // The beam's top face in front of the creature, and the target's diamond.
  REQUIRE(cam.project({0.0, evo::sim::kBeamHeight - 0.05, 2.0}, 320, 240, &px, &py));
  CHECK(pixel_distance(with.at(int(px), int(py)), without.at(int(px), int(py))) > 60);
  REQUIRE(cam.project(task.scene.target, 320, 240, &px, &py));
  const auto t = with.at(int(px), int(py));
  CHECK(int(t[0]) > int(t[1]) + 60);  // red
}

TEST_CASE("DeepMimic's humanoid is drawn as its capsules and spheres, inside the boxes that bound them", "[viewer]") {
  const std::string dir = std::string(EVO_DATA) + "/deepmimic";
  evo::sim::DeepMimicOptions o;
  o.gains = evo::sim::read_deepmimic_gains_file(dir + "/humanoid3d_ctrl.txt");
  evo::sim::TaskDef task = viewer_test::short_walk(10);
  task.creature = evo::sim::read_deepmimic_character_file(dir + "/humanoid3d.txt", o);
  int round = 0;
  for (const auto& b : task.creature.bodies) round += b.shape != evo::sim::Shape::Box;
  REQUIRE(round >= 10);  // the humanoid's capsules and spheres (its feet are boxes)
  const Recording rec = replay(task, sim_test::constant_controller(task.creature, 0.0));
  // The same frame with every solid drawn as its bounding box (how the viewer drew it before
  // capsules and spheres).
  Recording boxes = rec;
  for (auto& b : boxes.creature.bodies) b.shape = evo::sim::Shape::Box;
  Camera cam = framing_camera(rec, 10);
  cam.yaw = 0.6;  // three-quarter view: the capsules' rounded ends show against the box corners
  const int w = 320, h = 480;
  RenderOptions no_trail = plain(true);
  no_trail.trail = false;
  RenderOptions empty = plain(false);
  empty.trail = false;
  const Image solid = render_image(rec, 10, cam, w, h, no_trail);
  const Image box = render_image(boxes, 10, cam, w, h, no_trail);
  const Image none = render_image(rec, 10, cam, w, h, empty);
  // Coverage: the pixels a body changes from the empty scene.
  size_t in_solid = 0, in_box = 0, solid_outside_box = 0, differ = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const bool s = pixel_distance(solid.at(x, y), none.at(x, y)) > 0;
      const bool b = pixel_distance(box.at(x, y), none.at(x, y)) > 0;
      in_solid += s, in_box += b, solid_outside_box += s && !b;
      differ += pixel_distance(solid.at(x, y), box.at(x, y)) > 30;
    }
  INFO("capsule coverage " << in_solid << " box coverage " << in_box << " outside " << solid_outside_box);
  REQUIRE(in_solid > size_t(w * h / 50));  // the figure is in view
  // A rounded solid covers clearly less than its bounding box, and (up to rasterised edges)
  // nothing outside it: the figure is not drawn as boxes, nor anywhere else.
  CHECK(double(in_solid) < 0.9 * double(in_box));
  CHECK(double(solid_outside_box) < 0.01 * double(in_solid));
  CHECK(differ > size_t(in_box / 10));
  // The head, a sphere, is drawn at its centre but not at its bounding box's top corners.
  const int head = task.creature.body_index("neck");
  REQUIRE(head >= 0);
  const evo::sim::BodyTransform& p = rec.frames[10][static_cast<size_t>(head)];
  double px = 0, py = 0;
  REQUIRE(cam.project(p.position, w, h, &px, &py));
  CHECK(pixel_distance(solid.at(int(px), int(py)), none.at(int(px), int(py))) > 60);
  const evo::sim::Quat& q = p.orientation;
  const auto rotate = [&q](evo::sim::Vec3 v) {  // q v q*
    const double tx = 2 * (q.y * v.z - q.z * v.y), ty = 2 * (q.z * v.x - q.x * v.z), tz = 2 * (q.x * v.y - q.y * v.x);
    return evo::sim::Vec3{v.x + q.w * tx + (q.y * tz - q.z * ty), v.y + q.w * ty + (q.z * tx - q.x * tz),
                          v.z + q.w * tz + (q.x * ty - q.y * tx)};
  };
  const double r = task.creature.bodies[static_cast<size_t>(head)].size.x / 2;
  int corners_box_only = 0;
  for (double sx : {-1.0, 1.0})
    for (double sz : {-1.0, 1.0}) {
      const evo::sim::Vec3 d = rotate({sx * r * 0.95, r * 0.95, sz * r * 0.95});
      REQUIRE(cam.project({p.position.x + d.x, p.position.y + d.y, p.position.z + d.z}, w, h, &px, &py));
      const bool in_b = pixel_distance(box.at(int(px), int(py)), none.at(int(px), int(py))) > 0;
      const bool in_s = pixel_distance(solid.at(int(px), int(py)), none.at(int(px), int(py))) > 0;
      corners_box_only += in_b && !in_s;
    }
  CHECK(corners_box_only >= 2);
}
