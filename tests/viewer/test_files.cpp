// Files: PNG snapshots (decoded with stb_image) and clips (counted with ffprobe).
#include <catch2/catch.hpp>

#include <cstdio>
#include <fstream>
#include <memory>
#include <thread>
#include <utility>
#include <vector>

#include "stb_image.h"
#include "viewer_test_support.hpp"

using namespace evo::viewer;

namespace {

/// The standard output of a shell command.
std::string command_output(const std::string& cmd) {
  std::unique_ptr<FILE, int (*)(FILE*)> p(popen(cmd.c_str(), "r"), pclose);
  std::string out;
  char buf[256];
  while (p && std::fgets(buf, sizeof buf, p.get())) out += buf;
  return out;
}

/// The number of video frames ffprobe decodes from `path`.
int ffprobe_frames(const std::string& path) {
  const std::string out = command_output(
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames -of csv=p=0 '" + path +
      "'");
  return out.empty() ? -1 : std::stoi(out);
}

}  // namespace

TEST_CASE("a PNG snapshot decodes to the requested size with the creature at its centre", "[viewer]") {
  const std::string dir = viewer_test::scratch_dir("snapshot");
  const auto task = viewer_test::short_walk(200);
  const std::string path = dir + "/frame.png";
  const evo::sim::RunRecord r = snapshot(task, viewer_test::walker(task), path, 320, 200, 100);
  CHECK(r.steps == 200);
  int w = 0, h = 0, n = 0;
  std::unique_ptr<unsigned char, void (*)(void*)> px(stbi_load(path.c_str(), &w, &h, &n, 3), stbi_image_free);
  REQUIRE(px);
  CHECK(w == 320);
  CHECK(h == 200);
  CHECK(n == 3);
  // The framing camera looks at the root: the middle pixel (top-down rows) is the blue root box.
  const unsigned char* mid = px.get() + (100 * 320 + 160) * 3;
  CHECK(int(mid[2]) > int(mid[0]) + 30);
  // The last step is a frame; a step past the end is refused, as are a file name that is not
  // .png and a missing directory, before anything is written.
  CHECK_NOTHROW(snapshot(task, viewer_test::walker(task), dir + "/last.PNG", 64, 48, r.steps));
  CHECK_THROWS_WITH(snapshot(task, viewer_test::walker(task), dir + "/past.png", 64, 48, r.steps + 1),
                    Catch::Contains("step 201 is past the end of the run, which has steps 0..200"));
  CHECK_THROWS_WITH(snapshot(task, viewer_test::walker(task), dir + "/frame.jpg", 64, 48, 0),
                    Catch::Contains("must end in .png"));
  CHECK_THROWS_WITH(snapshot(task, viewer_test::walker(task), dir + "/missing/frame.png", 64, 48, 0),
                    Catch::Contains("the directory " + dir + "/missing does not exist"));
  CHECK_FALSE(std::ifstream(dir + "/past.png").good());
  CHECK_FALSE(std::ifstream(dir + "/frame.jpg").good());
  CHECK_THROWS_AS(snapshot(task, viewer_test::walker(task), dir + "/bad.png", 0, 48, 0), evo::UsageError);
}

TEST_CASE("record into a missing directory says so before simulating", "[viewer]") {
  const std::string dir = viewer_test::scratch_dir("clip-missing");
  const auto task = viewer_test::short_walk(50);
  CHECK_THROWS_WITH(record(task, viewer_test::walker(task), dir + "/no/such/walk.mp4", 64, 48, 25),
                    Catch::Contains("the directory " + dir + "/no/such does not exist"));
}

TEST_CASE("a recorded mp4 clip has one frame per 1/fps of simulated time", "[viewer]") {
  const std::string dir = viewer_test::scratch_dir("clip");
  const auto task = viewer_test::short_walk(200);  // 1.8 s
  const std::string path = dir + "/walk.mp4";
  record(task, viewer_test::walker(task), path, 160, 120, 25);
  CHECK(ffprobe_frames(path) == 46);  // floor(1.8 * 25) + 1
  const std::string size = command_output("ffprobe -v error -select_streams v:0 -show_entries stream=width,height "
                                          "-of csv=p=0 '" + path + "'");
  CHECK(size == "160,120\n");
}

TEST_CASE("record reports its progress on the calling thread, from 0 to every frame", "[viewer]") {
  const std::string dir = viewer_test::scratch_dir("clip-progress");
  const auto task = viewer_test::short_walk(200);  // 1.8 s: 46 frames at 25 fps
  std::vector<std::pair<int, int>> calls;
  const auto caller = std::this_thread::get_id();
  bool same_thread = true;
  record(task, viewer_test::walker(task), dir + "/walk.mp4", 160, 120, 25, {}, [&](int done, int total) {
    calls.emplace_back(done, total);
    same_thread = same_thread && std::this_thread::get_id() == caller;
  });
  REQUIRE(calls.size() >= 2);
  CHECK(same_thread);
  CHECK(calls.front() == std::make_pair(0, 46));
  CHECK(calls.back() == std::make_pair(46, 46));
  for (size_t i = 1; i < calls.size(); ++i) {
    CHECK(calls[i].first > calls[i - 1].first);
    CHECK(calls[i].second == 46);
  }
  CHECK(ffprobe_frames(dir + "/walk.mp4") == 46);
}

TEST_CASE("an exception from record's progress ends the clip and comes back to the caller", "[viewer]") {
  const std::string dir = viewer_test::scratch_dir("clip-progress-throws");
  const auto task = viewer_test::short_walk(200);
  int calls = 0;
  CHECK_THROWS_WITH(record(task, viewer_test::walker(task), dir + "/walk.mp4", 64, 48, 25, {},
                           [&](int done, int) {
                             ++calls;
                             if (done > 0) throw std::runtime_error("stop here");
                           }),
                    "stop here");
  CHECK(calls == 2);
  // The GL thread is still usable afterwards.
  record(task, viewer_test::walker(task), dir + "/again.mp4", 64, 48, 25);
  CHECK(ffprobe_frames(dir + "/again.mp4") == 46);
}

TEST_CASE("a recorded GIF clip has the same frame count rule", "[viewer]") {
  const std::string dir = viewer_test::scratch_dir("gif");
  const auto task = viewer_test::short_walk(100);  // 0.9 s
  const std::string path = dir + "/walk.gif";
  record(task, viewer_test::walker(task), path, 96, 64, 10);
  CHECK(ffprobe_frames(path) == 10);  // floor(0.9 * 10) + 1
}

TEST_CASE("record reports an ffmpeg failure as an exception", "[viewer]") {
  const auto task = viewer_test::short_walk(20);
  try {
    // An existing directory, but a format ffmpeg does not know (a missing directory is
    // refused before ffmpeg starts: see the next test).
    record(task, viewer_test::walker(task), viewer_test::scratch_dir("clip-bad-format") + "/clip.nosuchformat", 64,
           48, 10);
    FAIL("record did not throw");
  } catch (const std::runtime_error& e) {
    CHECK(std::string(e.what()).find("ffmpeg") != std::string::npos);
  }
}
