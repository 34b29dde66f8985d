// evomotion viewer: draws what the simulator emits (thesis 4.0.8).
//
// The contract of the viewer layer. The viewer is a consumer of frames, like the
// BVH writer: a Recorder (a sim::FrameSink) keeps a replayed run, a Renderer
// draws one frame of it with OpenGL (fixed-function GL 1.x/2.1 plus a
// framebuffer object, so Mesa's llvmpipe under Xvfb runs it), and three front
// ends use them:
//   - view(): a live GLFW window in the viewer's own thread, fed through a queue;
//   - snapshot(): one frame to a PNG;
//   - record(): a clip, raw RGB frames piped to ffmpeg.
// Every GLFW and GL call happens on one thread, the GL thread (GlThread), which
// replays controllers itself (runs are deterministic): callers hand it plain
// C++ values and never share state with it. viewer links evo_sim, GLFW and GL;
// it knows nothing of Guile. See docs/viewer.md.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "sim/sim.hpp"

namespace evo::viewer {

// ---------------------------------------------------------------------------
// Recorded runs
// ---------------------------------------------------------------------------

/// A run kept frame by frame: what a Renderer draws.
struct Recording {
  sim::CreatureDef creature;  ///< the figure (body sizes, names)
  sim::SceneDef scene;        ///< the ground plane, boxes, endings, target
  double step = 0.009;        ///< simulation step (s): frame i is at time i * step
  /// Body poses per frame: frames[i][b] is body b at step i (steps + 1 frames).
  std::vector<std::vector<sim::BodyTransform>> frames;
  sim::RunRecord record;      ///< the finished record (valid once the run ended)
  /// Number of frames (steps + 1 for a finished run).
  int frame_count() const { return static_cast<int>(frames.size()); }
  /// The root body's position in frame `i` (clamped into range).
  sim::Vec3 root_position(int i) const;
};

/// A sim::FrameSink that keeps every frame of a run in a Recording.
class Recorder : public sim::FrameSink {
 public:
  /// Records with `step` as the time between frames (WorldDef::step of the run).
  explicit Recorder(double step = 0.009) { rec_.step = step; }
  /// Keeps the creature and scene; clears earlier frames.
  void begin(const sim::CreatureDef& creature, const sim::SceneDef& scene) override;
  /// Appends the frame's body poses.
  void frame(int step, double time, std::span<const sim::BodyTransform> bodies) override;
  /// Keeps the finished record.
  void end(const sim::RunRecord& record) override;
  /// The recording so far.
  const Recording& recording() const { return rec_; }
  /// Moves the recording out (the recorder is empty afterwards).
  Recording take() { return std::move(rec_); }

 private:
  Recording rec_;  ///< what has been recorded
};

/// Replays `controller` on `task` (sim::run_episode with a Recorder) and returns every frame.
/// Throws evo::UsageError if the controller does not fit the task's creature.
Recording replay(const sim::TaskDef& task, const evo::Controller& controller);

/// The simulation frame shown at clip time `seconds`: round(seconds / step), clamped to
/// [0, frame_count - 1]. Clips sample the run by time, not by step.
int frame_at_time(const Recording& rec, double seconds);
/// Number of frames of a clip of `rec` at `fps`: floor(duration * fps) + 1, where the
/// duration is (frame_count - 1) * step; at least 1. Throws evo::UsageError unless fps > 0.
int clip_frame_count(const Recording& rec, double fps);

// ---------------------------------------------------------------------------
// Camera
// ---------------------------------------------------------------------------

/// A column-major 4x4 matrix (OpenGL's glLoadMatrixf layout).
using Mat4 = std::array<float, 16>;

/// An orbit camera around a target point: yaw about world Y, pitch above the horizon,
/// distance from the target, perspective projection. Y up.
struct Camera {
  sim::Vec3 target{0.0, 0.5, 0.0};  ///< the point looked at (m)
  double yaw = 0.6;                 ///< radians about +Y; 0 looks along -Z from +Z
  double pitch = 0.35;              ///< radians above the horizon (clamped to +-1.5)
  double distance = 5.0;            ///< metres from the target (clamped to [0.3, 500])
  double fov_y = 0.8;               ///< vertical field of view (radians)
  double near_plane = 0.05;         ///< near clip distance (m)
  double far_plane = 500.0;         ///< far clip distance (m)

  /// The eye position in world coordinates.
  sim::Vec3 eye() const;
  /// The view matrix (world to eye), as gluLookAt would build it.
  Mat4 view() const;
  /// The projection matrix for a viewport of the given aspect ratio (width / height).
  Mat4 projection(double aspect) const;
  /// Projects a world point into a width x height viewport: pixel coordinates with the
  /// origin at the bottom-left (glReadPixels' order). Returns false if the point is behind
  /// the eye or outside the view volume.
  bool project(const sim::Vec3& world, int width, int height, double* px, double* py) const;
  /// Rotates by mouse motion (radians); pitch is clamped.
  void orbit(double dyaw, double dpitch);
  /// Multiplies the distance by `factor` (clamped).
  void zoom(double factor);
  /// Moves the target in the view plane by a fraction of the distance (right, up).
  void pan(double right, double up);
};

/// The default camera for a recording: looking at the root of frame `frame` from the front
/// left, far enough to see the whole figure (scaled by the creature's size).
Camera framing_camera(const Recording& rec, int frame);

// ---------------------------------------------------------------------------
// Drawing
// ---------------------------------------------------------------------------

/// What the overlay shows besides the step and exit reason (which come from the run).
struct Caption {
  std::string task;                                   ///< task name ("" hides it)
  int generation = -1;                                ///< generation, -1 hides it
  bool has_fitness = false;                           ///< whether `fitness` is shown
  double fitness = 0.0;                               ///< the fitness
  std::vector<std::pair<std::string, double>> terms;  ///< style-point terms (name, raw penalty)
  std::string fitness_note;                           ///< shown after the fitness in brackets ("" hides it),
                                                      ///< e.g. "phase 0.707": the phase it was scored at
  std::string label;                                  ///< free text, e.g. "best 2 of 5"
};

/// The overlay text lines for frame `frame` of `rec` under `caption` (what the Renderer
/// draws in the top-left corner): task/generation/label, fitness with terms, step and time,
/// exit reason. Lines that would be empty are left out.
std::vector<std::string> overlay_lines(const Caption& caption, const Recording& rec, int frame);

/// The width in pixels of `line` in the overlay's font (stb_easy_font) at scale 1.
int overlay_text_width(const std::string& line);

/// `lines` word-wrapped so that each fits in `max_width` pixels at `scale` (a word longer
/// than that stays on a line of its own); continuation lines are indented by two spaces.
/// What the Renderer draws, so the overlay fits small frames (320 x 180 and up).
std::vector<std::string> wrap_overlay_lines(const std::vector<std::string>& lines, int max_width, float scale);

/// What a Renderer draws.
struct RenderOptions {
  bool bodies = true;    ///< the creature's boxes
  bool scene = true;     ///< ground grid, the scene's boxes and the target
  bool trail = true;     ///< the root's path up to the frame
  bool overlay = true;   ///< the text overlay
  Caption caption;       ///< the overlay's data
  std::vector<std::string> extra_lines;  ///< more overlay lines (e.g. the live window's speed)
};

/// The background colour (RGB, 0..255) every frame is cleared to.
constexpr std::array<uint8_t, 3> kBackground{204, 217, 230};

/// Draws one frame into the current GL context's bound framebuffer of size width x height.
/// Needs a current OpenGL (compatibility) context; call only on the GL thread.
void draw_frame(const Recording& rec, int frame, const Camera& camera, int width, int height,
                const RenderOptions& options);

/// An RGB image, rows bottom-up (as glReadPixels returns them).
struct Image {
  int width = 0, height = 0;  ///< size in pixels
  std::vector<uint8_t> rgb;   ///< width * height * 3 bytes, row 0 at the bottom
  /// The pixel at (x, y), y counted from the bottom.
  std::array<uint8_t, 3> at(int x, int y) const;
};

/// Renders frame `frame` of `rec` offscreen (on the GL thread, into a framebuffer object)
/// and reads it back. Throws DisplayError without a usable display or GL context.
Image render_image(const Recording& rec, int frame, const Camera& camera, int width, int height,
                   const RenderOptions& options = {});

/// Writes `image` to `path` as a PNG (top row first). Throws std::runtime_error on failure.
void write_png(const Image& image, const std::string& path);

// ---------------------------------------------------------------------------
// Files
// ---------------------------------------------------------------------------

/// Replays `controller` on `task` and writes simulation frame `step` (0 .. the run's steps)
/// as a width x height PNG, the camera framing the root. Returns the run's record.
/// Throws DisplayError without a display (run under xvfb-run -a), evo::UsageError for a
/// controller that does not fit, a size outside 1..8192, a path not ending in .png (any
/// case), a directory that does not exist, or a step past the run's end.
sim::RunRecord snapshot(const sim::TaskDef& task, const evo::Controller& controller, const std::string& path,
                        int width, int height, int step, const Caption& caption = {});

/// Reports a clip's progress: (frames written so far, frames in all).
using RecordProgress = std::function<void(int done, int total)>;

/// Replays `controller` on `task` and writes a clip to `path` by piping raw RGB frames to
/// ffmpeg (`-f rawvideo -pix_fmt rgb24 -s WxH -r FPS -i -`): clip_frame_count() frames, frame
/// k showing the run at time k / fps. The format follows the file name (.mp4 as H.264
/// yuv420p, .gif with a generated palette, anything else by ffmpeg's choice). Returns the
/// run's record. Throws DisplayError without a display, std::runtime_error if ffmpeg is
/// missing or fails, evo::UsageError for bad sizes or fps or a directory that does not exist.
/// `progress`, if set, is called on the calling thread with (frames written, frames in all):
/// once with 0 before the first frame, then after each slice of about 100 ms of drawing,
/// last with the total. What it throws ends the clip (ffmpeg is closed) and is rethrown.
sim::RunRecord record(const sim::TaskDef& task, const evo::Controller& controller, const std::string& path,
                      int width, int height, double fps, const Caption& caption = {},
                      const RecordProgress& progress = {});

// ---------------------------------------------------------------------------
// The live window and the GL thread
// ---------------------------------------------------------------------------

/// Raised when no window or GL context can be made: no DISPLAY, an X server that refuses,
/// GLFW failing to initialise. The message says what is missing and what to do.
class DisplayError : public std::runtime_error {
 public:
  /// An error with the given message.
  explicit DisplayError(const std::string& what) : std::runtime_error(what) {}
};

/// Throws DisplayError unless the environment names a display (DISPLAY or WAYLAND_DISPLAY).
void require_display();

/// One controller the live window can show, with its overlay data.
struct Entry {
  evo::Controller controller;  ///< what to replay
  Caption caption;             ///< what the overlay says about it
};

/// What the live window shows: a task and one or more controllers (e.g. the best N of a
/// population, best first), cycled with the N key.
struct Show {
  sim::TaskDef task;           ///< the task every entry is replayed on
  std::vector<Entry> entries;  ///< at least one
  int index = 0;               ///< the entry shown first
};

/// The live window's state, as a snapshot for tests and for the REPL.
struct WindowStatus {
  bool open = false;     ///< a window is open
  int entry = 0;         ///< the entry shown
  int entries = 0;       ///< how many entries the show has
  int frame = 0;         ///< the frame shown
  bool paused = false;   ///< playback paused
  double speed = 1.0;    ///< playback speed (1 = real time)
  long shows = 0;        ///< shows received since the thread started
};

/// The one thread that owns GLFW and every GL context: a hidden window for offscreen work
/// and, when asked, the live window. Other threads talk to it only through its queue (jobs
/// and shows); it never calls back into its callers. Closing the live window only closes
/// that window: the thread, and the process, go on.
class GlThread {
 public:
  /// The process-wide GL thread, started on first use and joined at exit.
  static GlThread& shared();
  /// Starts the thread (GLFW is initialised lazily by the first job or show).
  GlThread();
  /// Asks the thread to close its windows and stop, and joins it (stop()).
  ~GlThread();
  /// Closes the windows, terminates GLFW and joins the thread; later jobs and shows throw
  /// DisplayError. Idempotent. Called at exit before Mesa's own exit handlers run.
  void stop();
  GlThread(const GlThread&) = delete;
  GlThread& operator=(const GlThread&) = delete;

  /// Runs `job` on the GL thread with the offscreen context current and waits for it;
  /// rethrows what the job threw (DisplayError if GLFW or the context cannot be made).
  void run(std::function<void()> job);
  /// Queues `show` for the live window (opening it if it is closed) and returns once the
  /// window is open and showing it; throws DisplayError if it cannot be opened.
  void show(Show show);
  /// Closes the live window if open (the thread stays). Returns once it is closed.
  void close_window();
  /// The live window's state.
  WindowStatus status();

 private:
  struct State;
  std::unique_ptr<State> state_;  ///< queue, window and playback state, shared with the thread
};

/// Stops the shared GL thread if it was ever started (closes its windows, terminates GLFW,
/// joins it); a no-op otherwise. Call it before exit(): Mesa's and LLVM's exit-time
/// destructors must not run while the thread may still draw. Also registered with atexit
/// once the first GL context exists, as a backstop for hosts that call exit() directly.
void stop_gl_thread();

/// Shows `show` in the live window on the shared GL thread and returns at once the window is
/// up (the REPL stays usable). Throws DisplayError, with a message, without a display.
void view(Show show);
/// view() of one controller.
void view(const sim::TaskDef& task, const evo::Controller& controller, const Caption& caption = {});

}  // namespace evo::viewer
