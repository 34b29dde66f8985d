// The live window and the GL thread: opening, closing and reopening; the no-display errors.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "viewer_test_support.hpp"

using namespace evo::viewer;

namespace {

/// Sets an environment variable for one scope and restores it after.
class ScopedEnv {
 public:
  /// Sets `name` to `value`, or unsets it if `value` is null.
  ScopedEnv(const char* name, const char* value) : name_(name) {
    const char* old = std::getenv(name);
    had_ = old != nullptr;
    if (had_) old_ = old;
    if (value) setenv(name, value, 1);
    else unsetenv(name);
  }
  /// Restores the old value.
  ~ScopedEnv() {
    if (had_) setenv(name_.c_str(), old_.c_str(), 1);
    else unsetenv(name_.c_str());
  }

 private:
  std::string name_, old_;  ///< the variable and its old value
  bool had_ = false;        ///< whether it was set
};

}  // namespace

TEST_CASE("view opens a window that can be closed and reopened without ending the process", "[viewer]") {
  const auto task = viewer_test::short_walk(100);
  Show show;
  show.task = task;
  show.entries.push_back({viewer_test::walker(task), {}});
  show.entries.push_back({sim_test::constant_controller(task.creature, 0.2), {}});
  show.index = 1;
  view(show);
  WindowStatus s = GlThread::shared().status();
  CHECK(s.open);
  CHECK(s.entries == 2);
  CHECK(s.entry == 1);
  const long shows = s.shows;
  GlThread::shared().close_window();
  CHECK_FALSE(GlThread::shared().status().open);
  view(task, viewer_test::walker(task));
  s = GlThread::shared().status();
  CHECK(s.open);
  CHECK(s.entries == 1);
  CHECK(s.shows == shows + 1);
  // Offscreen work still runs on the GL thread while the window is open.
  const Recording rec = replay(task, viewer_test::walker(task));
  CHECK(render_image(rec, 10, framing_camera(rec, 10), 64, 48).width == 64);
  GlThread::shared().close_window();
}

TEST_CASE("view rejects a controller that does not fit before opening anything", "[viewer]") {
  const auto task = viewer_test::short_walk(10);
  evo::Controller bad = viewer_test::walker(task);
  bad.dofs.pop_back();
  bad.genomes.pop_back();
  CHECK_THROWS_AS(view(task, bad), evo::UsageError);
  CHECK_THROWS_AS(view(Show{task, {}, 0}), evo::UsageError);
}

TEST_CASE("without DISPLAY view, snapshot and record raise a DisplayError naming the problem", "[viewer]") {
  ScopedEnv no_x("DISPLAY", nullptr);
  ScopedEnv no_wayland("WAYLAND_DISPLAY", nullptr);
  const auto task = viewer_test::short_walk(10);
  try {
    view(task, viewer_test::walker(task));
    FAIL("view did not throw");
  } catch (const DisplayError& e) {
    const std::string what = e.what();
    CHECK(what.find("DISPLAY is not set") != std::string::npos);
    CHECK(what.find("xvfb-run") != std::string::npos);
  }
  CHECK_THROWS_AS(snapshot(task, viewer_test::walker(task), "never.png", 32, 32, 0), DisplayError);
  CHECK_THROWS_AS(record(task, viewer_test::walker(task), "never.mp4", 32, 32, 10), DisplayError);
}

// Run in a child process by the next test (hidden from discovery): the first GLFW use in a
// fresh process, with DISPLAY naming a server that does not exist.
TEST_CASE("unreachable display probe", "[.]") {
  const char* out = std::getenv("EVO_VIEWER_PROBE_OUT");
  REQUIRE(out);
  std::ofstream f(out);
  const auto task = viewer_test::short_walk(10);
  try {
    view(task, viewer_test::walker(task));
    f << "no error";
  } catch (const DisplayError& e) {
    f << "DisplayError: " << e.what();
  }
}

TEST_CASE("a display that cannot be opened gives a DisplayError, not a crash", "[viewer]") {
  const std::string dir = viewer_test::scratch_dir("probe");
  const std::string out = dir + "/message.txt";
  const std::string cmd = "DISPLAY=:987 WAYLAND_DISPLAY= EVO_VIEWER_PROBE_OUT='" + out +
                          "' /proc/" + std::to_string(getpid()) + "/exe 'unreachable display probe' >/dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  CHECK(status == 0);
  std::ifstream f(out);
  std::stringstream text;
  text << f.rdbuf();
  INFO(text.str());
  CHECK(text.str().rfind("DisplayError: cannot open the display :987", 0) == 0);
  CHECK(text.str().find("xvfb-run") != std::string::npos);
}
