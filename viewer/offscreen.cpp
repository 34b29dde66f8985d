// viewer/offscreen.cpp: rendering into a framebuffer object on the GL thread, PNG files
// (stb_image_write) and clips (raw RGB frames piped to ffmpeg).
#include "viewer/viewer.hpp"

#include <GL/gl.h>
#include <GL/glext.h>
#include <GLFW/glfw3.h>

#include <algorithm>
#include <chrono>
#include <cctype>
#include <string>
#include <sys/stat.h>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <sys/wait.h>

#include "stb_image_write.h"

namespace evo::viewer {
namespace {

/// The framebuffer-object entry points (GL 3.0 / ARB_framebuffer_object), loaded once.
struct FboApi {
  PFNGLGENFRAMEBUFFERSPROC gen_framebuffers = nullptr;           ///< glGenFramebuffers
  PFNGLDELETEFRAMEBUFFERSPROC delete_framebuffers = nullptr;     ///< glDeleteFramebuffers
  PFNGLBINDFRAMEBUFFERPROC bind_framebuffer = nullptr;           ///< glBindFramebuffer
  PFNGLGENRENDERBUFFERSPROC gen_renderbuffers = nullptr;         ///< glGenRenderbuffers
  PFNGLDELETERENDERBUFFERSPROC delete_renderbuffers = nullptr;   ///< glDeleteRenderbuffers
  PFNGLBINDRENDERBUFFERPROC bind_renderbuffer = nullptr;         ///< glBindRenderbuffer
  PFNGLRENDERBUFFERSTORAGEMULTISAMPLEPROC storage = nullptr;     ///< glRenderbufferStorageMultisample
  PFNGLFRAMEBUFFERRENDERBUFFERPROC attach = nullptr;             ///< glFramebufferRenderbuffer
  PFNGLCHECKFRAMEBUFFERSTATUSPROC status = nullptr;              ///< glCheckFramebufferStatus
  PFNGLBLITFRAMEBUFFERPROC blit = nullptr;                       ///< glBlitFramebuffer

  /// Loads the entry points with glfwGetProcAddress; throws DisplayError if one is missing.
  void load() {
    if (gen_framebuffers) return;
    auto get = [](const char* name) {
      GLFWglproc p = glfwGetProcAddress(name);
      if (!p) throw DisplayError(std::string("the OpenGL driver lacks ") + name + " (framebuffer objects)");
      return p;
    };
    gen_framebuffers = reinterpret_cast<PFNGLGENFRAMEBUFFERSPROC>(get("glGenFramebuffers"));
    delete_framebuffers = reinterpret_cast<PFNGLDELETEFRAMEBUFFERSPROC>(get("glDeleteFramebuffers"));
    bind_framebuffer = reinterpret_cast<PFNGLBINDFRAMEBUFFERPROC>(get("glBindFramebuffer"));
    gen_renderbuffers = reinterpret_cast<PFNGLGENRENDERBUFFERSPROC>(get("glGenRenderbuffers"));
    delete_renderbuffers = reinterpret_cast<PFNGLDELETERENDERBUFFERSPROC>(get("glDeleteRenderbuffers"));
    bind_renderbuffer = reinterpret_cast<PFNGLBINDRENDERBUFFERPROC>(get("glBindRenderbuffer"));
    storage = reinterpret_cast<PFNGLRENDERBUFFERSTORAGEMULTISAMPLEPROC>(get("glRenderbufferStorageMultisample"));
    attach = reinterpret_cast<PFNGLFRAMEBUFFERRENDERBUFFERPROC>(get("glFramebufferRenderbuffer"));
    status = reinterpret_cast<PFNGLCHECKFRAMEBUFFERSTATUSPROC>(get("glCheckFramebufferStatus"));
    blit = reinterpret_cast<PFNGLBLITFRAMEBUFFERPROC>(get("glBlitFramebuffer"));
  }
};

/// Samples per pixel of the drawing framebuffer (resolved into a plain one for reading).
constexpr int kSamples = 4;

/// A multisampled framebuffer to draw into and a single-sampled one to read from, of one
/// size. GL thread only; lives while the offscreen context does (one per process).
class Target {
 public:
  /// Binds a target of width x height for drawing, (re)creating it if the size changed.
  void bind(int width, int height) {
    api_.load();
    if (width != width_ || height != height_) create(width, height);
    api_.bind_framebuffer(GL_FRAMEBUFFER, draw_fb_);
  }
  /// Resolves the drawing into the read framebuffer and returns its pixels.
  Image read() {
    api_.bind_framebuffer(GL_READ_FRAMEBUFFER, draw_fb_);
    api_.bind_framebuffer(GL_DRAW_FRAMEBUFFER, read_fb_);
    api_.blit(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    api_.bind_framebuffer(GL_FRAMEBUFFER, read_fb_);
    Image img;
    img.width = width_;
    img.height = height_;
    img.rgb.resize(static_cast<size_t>(width_) * height_ * 3);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, width_, height_, GL_RGB, GL_UNSIGNED_BYTE, img.rgb.data());
    api_.bind_framebuffer(GL_FRAMEBUFFER, 0);
    return img;
  }

 private:
  /// Makes both framebuffers at the new size.
  void create(int width, int height) {
    if (draw_fb_) {
      api_.delete_framebuffers(1, &draw_fb_);
      api_.delete_framebuffers(1, &read_fb_);
      api_.delete_renderbuffers(3, buffers_);
    }
    api_.gen_framebuffers(1, &draw_fb_);
    api_.gen_framebuffers(1, &read_fb_);
    api_.gen_renderbuffers(3, buffers_);
    int samples = kSamples;
    for (;;) {
      api_.bind_renderbuffer(GL_RENDERBUFFER, buffers_[0]);
      api_.storage(GL_RENDERBUFFER, samples, GL_RGBA8, width, height);
      api_.bind_renderbuffer(GL_RENDERBUFFER, buffers_[1]);
      api_.storage(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, width, height);
      api_.bind_framebuffer(GL_FRAMEBUFFER, draw_fb_);
      api_.attach(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, buffers_[0]);
      api_.attach(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, buffers_[1]);
      if (api_.status(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE) break;
      if (samples == 0) throw DisplayError("cannot make an offscreen framebuffer of that size");
      samples = 0;  // no multisampling on this driver: draw single-sampled
    }
    api_.bind_renderbuffer(GL_RENDERBUFFER, buffers_[2]);
    api_.storage(GL_RENDERBUFFER, 0, GL_RGBA8, width, height);
    api_.bind_framebuffer(GL_FRAMEBUFFER, read_fb_);
    api_.attach(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, buffers_[2]);
    if (api_.status(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw DisplayError("cannot make an offscreen framebuffer of that size");
    width_ = width;
    height_ = height;
  }

  FboApi api_;                       ///< the entry points
  GLuint draw_fb_ = 0, read_fb_ = 0; ///< framebuffers
  GLuint buffers_[3] = {0, 0, 0};    ///< colour and depth (multisampled), resolved colour
  int width_ = 0, height_ = 0;       ///< current size
};

/// The GL thread's offscreen target.
Target& target() {
  static Target t;
  return t;
}

/// Throws UsageError unless 1 <= width, height <= 8192.
void check_size(const char* what, int width, int height) {
  if (width < 1 || height < 1 || width > 8192 || height > 8192)
    throw UsageError(std::string(what) + ": width and height must be in 1..8192");
}

/// Throws UsageError naming `what` unless the directory `path` would be written into exists.
void check_directory(const char* what, const std::string& path) {
  const size_t slash = path.rfind('/');
  if (slash == std::string::npos) return;
  const std::string dir = slash == 0 ? "/" : path.substr(0, slash);
  struct stat st {};
  if (stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
    throw UsageError(std::string(what) + ": the directory " + dir + " does not exist (cannot write " + path +
                     "); create it first, e.g. with ensure-directory");
}

/// True if `path` ends with `suffix`, ignoring ASCII case.
bool ends_with_ci(const std::string& path, const std::string& suffix) {
  if (path.size() < suffix.size()) return false;
  for (size_t i = 0; i < suffix.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(path[path.size() - suffix.size() + i])) != suffix[i]) return false;
  return true;
}

/// Draws and reads one frame; GL thread only, offscreen context current.
Image draw_and_read(const Recording& rec, int frame, const Camera& camera, int width, int height,
                    const RenderOptions& options) {
  target().bind(width, height);
  draw_frame(rec, frame, camera, width, height, options);
  return target().read();
}

/// `text` quoted for /bin/sh.
std::string shell_quote(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

/// True if `path` ends in `suffix` (case-sensitive).
bool ends_with(const std::string& path, const std::string& suffix) {
  return path.size() >= suffix.size() && path.compare(path.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

std::array<uint8_t, 3> Image::at(int x, int y) const {
  x = std::clamp(x, 0, width - 1);
  y = std::clamp(y, 0, height - 1);
  const size_t i = (static_cast<size_t>(y) * width + x) * 3;
  return {rgb[i], rgb[i + 1], rgb[i + 2]};
}

Image render_image(const Recording& rec, int frame, const Camera& camera, int width, int height,
                   const RenderOptions& options) {
  check_size("render", width, height);
  Image img;
  GlThread::shared().run([&] { img = draw_and_read(rec, frame, camera, width, height, options); });
  return img;
}

void write_png(const Image& image, const std::string& path) {
  const int stride = image.width * 3;
  // Rows are bottom-up: hand stb the last row and a negative stride.
  const uint8_t* last = image.rgb.data() + static_cast<size_t>(image.height - 1) * stride;
  if (image.width < 1 || image.height < 1 || !stbi_write_png(path.c_str(), image.width, image.height, 3, last, -stride))
    throw std::runtime_error("cannot write the PNG file " + path);
}

sim::RunRecord snapshot(const sim::TaskDef& task, const evo::Controller& controller, const std::string& path,
                        int width, int height, int step, const Caption& caption) {
  check_size("snapshot", width, height);
  if (!ends_with_ci(path, ".png"))
    throw UsageError("snapshot writes PNG images: the file name must end in .png, not " + path);
  check_directory("snapshot", path);
  require_display();
  const Recording rec = replay(task, controller);
  if (step < 0 || step > rec.frame_count() - 1)
    throw UsageError("snapshot: step " + std::to_string(step) + " is past the end of the run, which has steps 0.." +
                     std::to_string(rec.frame_count() - 1) + " (it ended after " + std::to_string(rec.record.steps) +
                     " steps: " + std::string(sim::exit_reason_name(rec.record.exit)) + ")");
  const int frame = step;
  RenderOptions opt;
  opt.caption = caption;
  write_png(render_image(rec, frame, framing_camera(rec, frame), width, height, opt), path);
  return rec.record;
}

sim::RunRecord record(const sim::TaskDef& task, const evo::Controller& controller, const std::string& path,
                      int width, int height, double fps, const Caption& caption, const RecordProgress& progress) {
  check_size("record", width, height);
  check_directory("record", path);
  require_display();
  const Recording rec = replay(task, controller);
  const int frames = clip_frame_count(rec, fps);
  char head[160];
  std::snprintf(head, sizeof head, "ffmpeg -y -loglevel error -f rawvideo -pix_fmt rgb24 -s %dx%d -r %g -i - ", width,
                height, fps);
  std::string cmd = head;
  if (ends_with(path, ".gif"))
    cmd += "-vf 'vflip,split[a][b];[a]palettegen=max_colors=96:stats_mode=diff[p];[b][p]paletteuse=dither=bayer' ";
  else if (ends_with(path, ".mp4") || ends_with(path, ".mkv") || ends_with(path, ".mov"))
    cmd += "-vf 'vflip,pad=ceil(iw/2)*2:ceil(ih/2)*2' -c:v libx264 -pix_fmt yuv420p -preset veryfast -crf 23 "
           "-movflags +faststart ";
  else
    cmd += "-vf vflip ";
  cmd += shell_quote(path);

  // The frames are drawn on the GL thread in slices of about 100 ms, so that `progress` runs
  // on this thread between them. The pipe is closed on every way out, also when `progress`
  // throws (the clip is then incomplete, as after any ffmpeg failure).
  struct Pipe {
    FILE* f = nullptr;
    int close() {
      const int status = f ? pclose(f) : 0;
      f = nullptr;
      return status;
    }
    ~Pipe() { close(); }
  } pipe;
  // Started from the GL thread, ffmpeg inherits its mask: SIGINT, SIGPIPE and SIGTERM blocked.
  GlThread::shared().run([&] { pipe.f = popen(cmd.c_str(), "w"); });
  if (!pipe.f) throw std::runtime_error(std::string("record: cannot start ffmpeg: ") + std::strerror(errno));
  RenderOptions opt;
  opt.caption = caption;
  Camera cam = framing_camera(rec, 0);
  std::string failure;
  int k = 0;
  if (progress) progress(0, frames);
  while (k < frames && failure.empty()) {
    GlThread::shared().run([&] {
      const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(100);
      do {
        const int f = frame_at_time(rec, k / fps);
        const sim::Vec3 root = rec.root_position(f);
        cam.target = {root.x, cam.target.y + (root.y - cam.target.y) * 0.1, root.z};  // follow, damped height
        const Image img = draw_and_read(rec, f, cam, width, height, opt);
        if (std::fwrite(img.rgb.data(), 1, img.rgb.size(), pipe.f) != img.rgb.size()) {
          failure = "ffmpeg stopped reading frames";
          break;
        }
        ++k;
      } while (k < frames && std::chrono::steady_clock::now() < until);
    });
    if (progress && failure.empty()) progress(k, frames);
  }
  const int status = pipe.close();
  if (failure.empty() && status != 0) {
    if (WIFEXITED(status) && WEXITSTATUS(status) == 127)
      failure = "ffmpeg was not found (tools/install-deps installs it)";
    else
      failure = "ffmpeg failed writing " + path + " (exit status " +
                std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")";
  }
  if (!failure.empty()) throw std::runtime_error("record: " + failure);
  return rec.record;
}

}  // namespace evo::viewer
