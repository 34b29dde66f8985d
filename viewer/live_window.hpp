// viewer/live_window.hpp: the live window, internal to the viewer (not part of the contract).
// A LiveWindow lives on the GL thread and is only ever touched there.
#pragma once

#include "viewer/viewer.hpp"

#include <optional>

struct GLFWwindow;

namespace evo::viewer {

/// The interactive GLFW window: playback of a Show with mouse and key controls
/// (docs/viewer.md, "Controls"). GL thread only.
class LiveWindow {
 public:
  /// An empty, closed window.
  LiveWindow() = default;
  /// Destroys the window if open.
  ~LiveWindow();
  LiveWindow(const LiveWindow&) = delete;
  LiveWindow& operator=(const LiveWindow&) = delete;

  /// Opens the window if needed and starts playing `show` from its first frame. Throws
  /// DisplayError if the window cannot be created, evo::UsageError if an entry does not fit.
  void play(Show show);
  /// True while the window is open (the user has not closed it).
  bool is_open() const { return window_ != nullptr; }
  /// Handles events, advances playback and draws one frame; closes the window when the
  /// user asked to (close button, Esc or Q). Call repeatedly while open.
  void tick();
  /// Destroys the window (the show is dropped).
  void close();
  /// The playback state.
  WindowStatus status() const;

  /// GLFW callbacks (static trampolines find the LiveWindow through the window's user pointer).
  void on_key(int key, int mods);
  /// Mouse button press or release.
  void on_button(int button, int action, int mods);
  /// Cursor motion: orbit, pan or zoom while a button is held.
  void on_cursor(double x, double y);
  /// Scroll wheel: zoom.
  void on_scroll(double dy);

 private:
  /// The recording of entry `i`, replayed on first use.
  const Recording& recording(int i);
  /// Jumps to entry `i` (wrapping) and restarts playback there.
  void select(int i);

  GLFWwindow* window_ = nullptr;            ///< the window, or null when closed
  Show show_;                               ///< what is shown
  std::vector<std::optional<Recording>> recs_;  ///< replayed entries (lazily)
  int entry_ = 0;                           ///< the entry shown
  Camera camera_;                           ///< the user's camera
  bool follow_ = true;                      ///< the camera target follows the root
  bool paused_ = false;                     ///< playback paused
  bool help_ = true;                        ///< the key help line is shown
  double speed_ = 1.0;                      ///< playback speed
  double time_ = 0.0;                       ///< playback position (simulation seconds)
  double hold_ = 0.0;                       ///< wall seconds spent on the last frame before looping
  double last_clock_ = 0.0;                 ///< glfwGetTime() of the previous tick
  int button_ = -1;                         ///< mouse button held, or -1
  bool shift_ = false;                      ///< shift held with the button
  double mouse_x_ = 0.0, mouse_y_ = 0.0;    ///< cursor at the previous motion event
};

}  // namespace evo::viewer
