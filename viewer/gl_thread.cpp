// viewer/gl_thread.cpp: the one thread that owns GLFW, the offscreen context and the live
// window. Callers hand it jobs through a queue and wait on a future; it never calls back.
#include "viewer/live_window.hpp"
#include "viewer/viewer.hpp"

#include <GLFW/glfw3.h>

#include <atomic>
#include <condition_variable>
#include <csignal>
#include <cstdlib>
#include <deque>
#include <future>
#include <mutex>
#include <pthread.h>
#include <thread>

namespace evo::viewer {
namespace {

/// The last GLFW error message (written by the error callback, on the GL thread).
std::string g_glfw_error;

/// GLFW's error callback: keeps the message for the next DisplayError.
void on_glfw_error(int, const char* description) { g_glfw_error = description ? description : "unknown"; }

/// What the user can do about a missing display.
constexpr const char* kHeadlessHint =
    "; without a screen, run under a virtual X server: xvfb-run -a build/bin/evomotion ...";

/// The shared GL thread once GlThread::shared() has made it, else null.
std::atomic<GlThread*> g_shared{nullptr};

/// Stops the shared GL thread (closing its windows and terminating GLFW) and joins it; an
/// atexit handler, registered once the first GL context exists (see ensure_context).
void stop_shared_thread() { stop_gl_thread(); }

}  // namespace

void require_display() {
  const char* x = std::getenv("DISPLAY");
  const char* wl = std::getenv("WAYLAND_DISPLAY");
  if ((x && *x) || (wl && *wl)) return;
  throw DisplayError(std::string("no display: DISPLAY is not set, so no window or GL context can be opened") +
                     kHeadlessHint);
}

/// The queue and everything the GL thread owns.
struct GlThread::State {
  std::mutex mutex;                               ///< guards jobs, quit and status
  std::condition_variable wake;                   ///< signalled when a job arrives or on quit
  std::deque<std::function<void()>> jobs;         ///< waiting jobs (each sets its own promise)
  bool quit = false;                              ///< the thread should stop
  WindowStatus status;                            ///< the live window's state, copied each tick
  long shows = 0;                                 ///< shows received
  std::thread thread;                             ///< the GL thread
  // GL thread only:
  bool glfw_ready = false;                        ///< glfwInit succeeded
  GLFWwindow* offscreen = nullptr;                ///< hidden window whose context offscreen jobs use
  LiveWindow live;                                ///< the live window

  /// glfwInit and the hidden offscreen context, made current. Throws DisplayError.
  void ensure_context() {
    require_display();
    if (!glfw_ready) {
      glfwSetErrorCallback(on_glfw_error);
      g_glfw_error.clear();
      if (!glfwInit())
        throw DisplayError("cannot open the display " + std::string(std::getenv("DISPLAY") ? std::getenv("DISPLAY") : "") +
                           ": " + g_glfw_error + kHeadlessHint);
      glfw_ready = true;
    }
    if (!offscreen) {
      glfwDefaultWindowHints();
      glfwWindowHint(GLFW_VISIBLE, GLFW_FALSE);
      offscreen = glfwCreateWindow(16, 16, "evomotion offscreen", nullptr, nullptr);
      if (!offscreen) throw DisplayError("cannot create an OpenGL context: " + g_glfw_error + kHeadlessHint);
      // Exit runs atexit handlers in reverse order of registration. Mesa registers its own
      // (stopping its worker threads) while the first context is made, i.e. just now, after
      // the static GlThread was constructed: so its handler would run before ~GlThread and
      // pull Mesa from under a thread that is still drawing (a segfault or bus error at exit
      // after (view ...)). This handler, registered after Mesa's, stops the thread first.
      // It is only a backstop: LLVM (llvmpipe) registers destructors of statics it makes
      // lazily while compiling shaders, later than this, so the evomotion executable calls
      // stop_gl_thread() before exit() (scheme/main.cpp).
      static const bool registered = (std::atexit(stop_shared_thread), true);
      (void)registered;
    }
    glfwMakeContextCurrent(offscreen);
  }

  /// The thread's loop: run jobs; while the live window is open, draw it between jobs.
  void loop() {
    // Ctrl-C belongs to the REPL's thread; a dead ffmpeg pipe must give EPIPE, not kill us.
    sigset_t block;
    sigemptyset(&block);
    sigaddset(&block, SIGINT);
    sigaddset(&block, SIGPIPE);
    sigaddset(&block, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &block, nullptr);
    for (;;) {
      std::function<void()> job;
      {
        std::unique_lock<std::mutex> lock(mutex);
        if (!live.is_open()) wake.wait(lock, [&] { return quit || !jobs.empty(); });
        if (quit) break;
        if (!jobs.empty()) {
          job = std::move(jobs.front());
          jobs.pop_front();
        }
      }
      if (job) {
        job();
      } else {
        try {
          live.tick();
        } catch (...) {
          live.close();  // a failure while drawing closes the window, never the process
        }
      }
      WindowStatus s = live.status();
      std::lock_guard<std::mutex> lock(mutex);
      s.shows = shows;
      status = s;
    }
    live.close();
    if (offscreen) glfwDestroyWindow(offscreen);
    if (glfw_ready) glfwTerminate();
  }

  /// Queues `job` and waits for it; rethrows its exception.
  void call(std::function<void()> job) {
    if (std::this_thread::get_id() == thread.get_id()) {
      job();
      return;
    }
    std::promise<void> done;
    std::future<void> result = done.get_future();
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (quit) throw DisplayError("the viewer thread has stopped");
      jobs.push_back([&done, job = std::move(job)] {
        try {
          job();
          done.set_value();
        } catch (...) {
          done.set_exception(std::current_exception());
        }
      });
    }
    wake.notify_one();
    result.get();
  }
};

GlThread& GlThread::shared() {
  static GlThread thread;
  g_shared.store(&thread);
  return thread;
}

void stop_gl_thread() {
  if (GlThread* t = g_shared.load()) t->stop();
}

GlThread::GlThread() : state_(std::make_unique<State>()) {
  state_->thread = std::thread([s = state_.get()] { s->loop(); });
}

GlThread::~GlThread() { stop(); }

void GlThread::stop() {
  {
    std::lock_guard<std::mutex> lock(state_->mutex);
    state_->quit = true;
  }
  state_->wake.notify_one();
  if (state_->thread.joinable()) state_->thread.join();
}

void GlThread::run(std::function<void()> job) {
  State* s = state_.get();
  s->call([s, &job] {
    s->ensure_context();
    job();
  });
}

void GlThread::show(Show show) {
  State* s = state_.get();
  s->call([s, &show] {
    s->ensure_context();
    s->live.play(std::move(show));
    std::lock_guard<std::mutex> lock(s->mutex);
    ++s->shows;
    s->status = s->live.status();
    s->status.shows = s->shows;
  });
}

void GlThread::close_window() {
  State* s = state_.get();
  s->call([s] {
    s->live.close();
    std::lock_guard<std::mutex> lock(s->mutex);
    s->status = s->live.status();
    s->status.shows = s->shows;
  });
}

WindowStatus GlThread::status() {
  std::lock_guard<std::mutex> lock(state_->mutex);
  return state_->status;
}

void view(Show show) {
  require_display();  // before the thread is involved: a clear error, at once
  if (show.entries.empty()) throw UsageError("view: nothing to show (no controllers)");
  for (const Entry& e : show.entries) sim::check_controller(show.task.creature, e.controller);
  GlThread::shared().show(std::move(show));
}

void view(const sim::TaskDef& task, const evo::Controller& controller, const Caption& caption) {
  Show show;
  show.task = task;
  show.entries.push_back({controller, caption});
  view(std::move(show));
}

}  // namespace evo::viewer
