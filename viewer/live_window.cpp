// viewer/live_window.cpp: the interactive window: playback, mouse orbit/zoom/pan, keys.
#include "viewer/live_window.hpp"

#include <GLFW/glfw3.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace evo::viewer {
namespace {

/// The LiveWindow of a GLFW window.
LiveWindow* owner(GLFWwindow* w) { return static_cast<LiveWindow*>(glfwGetWindowUserPointer(w)); }

/// Speed as text: "1x", "0.25x", "4x".
std::string speed_text(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%gx", s);
  return buf;
}

}  // namespace

LiveWindow::~LiveWindow() { close(); }

void LiveWindow::close() {
  if (window_) glfwDestroyWindow(window_);
  window_ = nullptr;
  recs_.clear();
  show_ = {};
}

void LiveWindow::play(Show show) {
  if (show.entries.empty()) throw UsageError("view: nothing to show (no controllers)");
  for (const Entry& e : show.entries) sim::check_controller(show.task.creature, e.controller);
  if (!window_) {
    glfwDefaultWindowHints();
    glfwWindowHint(GLFW_VISIBLE, GLFW_TRUE);
    glfwWindowHint(GLFW_SAMPLES, 4);
    window_ = glfwCreateWindow(1100, 680, "evomotion", nullptr, nullptr);
    if (!window_) throw DisplayError("view: GLFW could not create a window on DISPLAY");
    glfwSetWindowUserPointer(window_, this);
    glfwSetKeyCallback(window_, [](GLFWwindow* w, int key, int, int action, int mods) {
      if (action == GLFW_PRESS || action == GLFW_REPEAT) owner(w)->on_key(key, mods);
    });
    glfwSetMouseButtonCallback(window_, [](GLFWwindow* w, int b, int a, int m) { owner(w)->on_button(b, a, m); });
    glfwSetCursorPosCallback(window_, [](GLFWwindow* w, double x, double y) { owner(w)->on_cursor(x, y); });
    glfwSetScrollCallback(window_, [](GLFWwindow* w, double, double dy) { owner(w)->on_scroll(dy); });
    follow_ = true;
    paused_ = false;
    speed_ = 1.0;
  }
  show_ = std::move(show);
  recs_.assign(show_.entries.size(), std::nullopt);
  const int n = static_cast<int>(show_.entries.size());
  entry_ = std::clamp(show_.index, 0, n - 1);
  recording(entry_);  // replay now, so errors reach the caller
  camera_ = framing_camera(*recs_[entry_], 0);
  time_ = 0.0;
  hold_ = 0.0;
  last_clock_ = glfwGetTime();
}

const Recording& LiveWindow::recording(int i) {
  if (!recs_[i]) recs_[i] = replay(show_.task, show_.entries[i].controller);
  return *recs_[i];
}

void LiveWindow::select(int i) {
  const int n = static_cast<int>(show_.entries.size());
  entry_ = ((i % n) + n) % n;
  time_ = 0.0;
  hold_ = 0.0;
}

void LiveWindow::on_key(int key, int mods) {
  const Recording& rec = recording(entry_);
  const int frame = frame_at_time(rec, time_);
  switch (key) {
    case GLFW_KEY_SPACE: paused_ = !paused_; break;
    case GLFW_KEY_PERIOD:
    case GLFW_KEY_RIGHT:
      paused_ = true;
      time_ = std::min(frame + 1, rec.frame_count() - 1) * rec.step;
      break;
    case GLFW_KEY_COMMA:
    case GLFW_KEY_LEFT:
      paused_ = true;
      time_ = std::max(frame - 1, 0) * rec.step;
      break;
    case GLFW_KEY_R: time_ = 0.0, hold_ = 0.0; break;
    case GLFW_KEY_MINUS:
    case GLFW_KEY_KP_SUBTRACT:
    case GLFW_KEY_LEFT_BRACKET: speed_ = std::max(speed_ / 2, 1.0 / 16); break;
    case GLFW_KEY_EQUAL:
    case GLFW_KEY_KP_ADD:
    case GLFW_KEY_RIGHT_BRACKET: speed_ = std::min(speed_ * 2, 16.0); break;
    case GLFW_KEY_N:
    case GLFW_KEY_TAB: select(entry_ + ((mods & GLFW_MOD_SHIFT) ? -1 : 1)); break;
    case GLFW_KEY_P: select(entry_ - 1); break;
    case GLFW_KEY_F: follow_ = !follow_; break;
    case GLFW_KEY_C: camera_ = framing_camera(rec, frame), follow_ = true; break;
    case GLFW_KEY_H: help_ = !help_; break;
    case GLFW_KEY_ESCAPE:
    case GLFW_KEY_Q: glfwSetWindowShouldClose(window_, GLFW_TRUE); break;
    default: break;
  }
}

void LiveWindow::on_button(int button, int action, int mods) {
  if (action == GLFW_PRESS) {
    button_ = button;
    shift_ = (mods & GLFW_MOD_SHIFT) != 0;
    glfwGetCursorPos(window_, &mouse_x_, &mouse_y_);
  } else if (button == button_) {
    button_ = -1;
  }
}

void LiveWindow::on_cursor(double x, double y) {
  const double dx = x - mouse_x_, dy = y - mouse_y_;
  mouse_x_ = x, mouse_y_ = y;
  if (button_ == GLFW_MOUSE_BUTTON_LEFT && !shift_) {
    camera_.orbit(-dx * 0.008, dy * 0.008);
  } else if (button_ == GLFW_MOUSE_BUTTON_RIGHT || (button_ == GLFW_MOUSE_BUTTON_LEFT && shift_)) {
    camera_.pan(-dx * 0.0015, dy * 0.0015);
    follow_ = false;
  } else if (button_ == GLFW_MOUSE_BUTTON_MIDDLE) {
    camera_.zoom(std::exp(dy * 0.005));
  }
}

void LiveWindow::on_scroll(double dy) { camera_.zoom(std::pow(0.9, dy)); }

void LiveWindow::tick() {
  if (!window_) return;
  glfwMakeContextCurrent(window_);
  glfwWaitEventsTimeout(1.0 / 60);
  if (!window_) return;
  if (glfwWindowShouldClose(window_)) {
    close();
    return;
  }
  const double now = glfwGetTime();
  const double dt = std::min(now - last_clock_, 0.25);
  last_clock_ = now;
  const Recording& rec = recording(entry_);
  const double end = (rec.frame_count() - 1) * rec.step;
  if (!paused_) {
    if (time_ >= end) {
      hold_ += dt;
      if (hold_ > 1.5) time_ = 0.0, hold_ = 0.0;  // loop after a short pause on the last frame
    } else {
      time_ = std::min(end, time_ + dt * speed_);
    }
  }
  const int frame = frame_at_time(rec, time_);
  if (follow_) {
    const sim::Vec3 root = rec.root_position(frame);
    // Ease towards the root so the view does not jitter with the figure's sway.
    const double a = std::min(1.0, dt * 4);
    camera_.target.x += (root.x - camera_.target.x) * a;
    camera_.target.y += (root.y - camera_.target.y) * a;
    camera_.target.z += (root.z - camera_.target.z) * a;
  }
  RenderOptions opt;
  opt.caption = show_.entries[entry_].caption;
  const int n = static_cast<int>(show_.entries.size());
  if (n > 1 && opt.caption.label.empty())
    opt.caption.label = "entry " + std::to_string(entry_ + 1) + " of " + std::to_string(n);
  opt.extra_lines.push_back("speed " + speed_text(speed_) + (paused_ ? "   PAUSED" : "") +
                            (follow_ ? "   follow" : ""));
  if (help_)
    opt.extra_lines.push_back("space pause  ./, step  r restart  -/+ speed  n/p next/prev  f follow  c camera  "
                              "h help  q close   mouse: drag orbit, right/shift-drag pan, wheel zoom");
  int w = 0, h = 0;
  glfwGetFramebufferSize(window_, &w, &h);
  if (w > 0 && h > 0) {
    draw_frame(rec, frame, camera_, w, h, opt);
    glfwSwapBuffers(window_);
  }
}

WindowStatus LiveWindow::status() const {
  WindowStatus s;
  s.open = window_ != nullptr;
  s.entry = entry_;
  s.entries = static_cast<int>(show_.entries.size());
  s.paused = paused_;
  s.speed = speed_;
  if (s.open && entry_ < static_cast<int>(recs_.size()) && recs_[entry_]) s.frame = frame_at_time(*recs_[entry_], time_);
  return s;
}

}  // namespace evo::viewer
