// viewer/renderer.cpp: draws one frame of a Recording with fixed-function OpenGL: the bodies'
// lit solids (boxes, and capsules and spheres as smooth meshes from sim::shape_mesh), the
// ground grid and the scene's boxes, the target, the root's trail and the text overlay
// (stb_easy_font quads). GL 1.x/2.1 only, so Mesa's llvmpipe runs it anywhere.
#include "viewer/viewer.hpp"

#include <GL/gl.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "stb_easy_font.h"

namespace evo::viewer {
namespace {

/// The column-major rotation-translation matrix of a pose.
Mat4 pose_matrix(const sim::BodyTransform& t) {
  const sim::Quat& q = t.orientation;
  const double w = q.w, x = q.x, y = q.y, z = q.z;
  Mat4 m{};
  m[0] = 1 - 2 * (y * y + z * z), m[1] = 2 * (x * y + w * z), m[2] = 2 * (x * z - w * y);
  m[4] = 2 * (x * y - w * z), m[5] = 1 - 2 * (x * x + z * z), m[6] = 2 * (y * z + w * x);
  m[8] = 2 * (x * z + w * y), m[9] = 2 * (y * z - w * x), m[10] = 1 - 2 * (x * x + y * y);
  m[12] = t.position.x, m[13] = t.position.y, m[14] = t.position.z, m[15] = 1;
  return m;
}

/// A box of full extents (sx, sy, sz) centred at the origin, with face normals.
void box(double sx, double sy, double sz) {
  const float x = sx / 2, y = sy / 2, z = sz / 2;
  glBegin(GL_QUADS);
  glNormal3f(1, 0, 0), glVertex3f(x, -y, -z), glVertex3f(x, y, -z), glVertex3f(x, y, z), glVertex3f(x, -y, z);
  glNormal3f(-1, 0, 0), glVertex3f(-x, -y, z), glVertex3f(-x, y, z), glVertex3f(-x, y, -z), glVertex3f(-x, -y, -z);
  glNormal3f(0, 1, 0), glVertex3f(-x, y, -z), glVertex3f(-x, y, z), glVertex3f(x, y, z), glVertex3f(x, y, -z);
  glNormal3f(0, -1, 0), glVertex3f(-x, -y, -z), glVertex3f(x, -y, -z), glVertex3f(x, -y, z), glVertex3f(-x, -y, z);
  glNormal3f(0, 0, 1), glVertex3f(-x, -y, z), glVertex3f(x, -y, z), glVertex3f(x, y, z), glVertex3f(-x, y, z);
  glNormal3f(0, 0, -1), glVertex3f(-x, -y, -z), glVertex3f(-x, y, -z), glVertex3f(x, y, -z), glVertex3f(x, -y, -z);
  glEnd();
}

/// A triangle mesh (sim::shape_mesh) with its per-vertex normals: smooth shading of a capsule
/// or sphere.
void mesh(const sim::ShapeMesh& m) {
  glBegin(GL_TRIANGLES);
  for (uint16_t i : m.index) {
    glNormal3fv(&m.normal[3 * static_cast<size_t>(i)]);
    glVertex3fv(&m.position[3 * static_cast<size_t>(i)]);
  }
  glEnd();
}

/// A body's solid: a box as box() draws it, a capsule or sphere as its mesh.
void solid(const sim::BodyDef& b) {
  if (b.shape == sim::Shape::Box) box(b.size.x, b.size.y, b.size.z);
  else mesh(sim::shape_mesh(b.shape, b.size, 32));
}

/// Sets up one directional light plus ambient, with glColor as the material.
void lights() {
  glEnable(GL_LIGHTING);
  glEnable(GL_LIGHT0);
  glEnable(GL_NORMALIZE);
  glEnable(GL_COLOR_MATERIAL);
  glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
  const float dir[] = {0.4f, 1.0f, 0.7f, 0.0f};  // towards the light, in world space
  const float diffuse[] = {0.75f, 0.75f, 0.72f, 1.0f};
  const float ambient[] = {0.35f, 0.35f, 0.38f, 1.0f};
  glLightfv(GL_LIGHT0, GL_POSITION, dir);
  glLightfv(GL_LIGHT0, GL_DIFFUSE, diffuse);
  glLightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient);
}

/// The ground: a filled plane and a 1 m grid around `centre` (x, z).
void ground(const sim::Vec3& centre) {
  const int half = 30;
  const double cx = std::floor(centre.x), cz = std::floor(centre.z);
  glDisable(GL_LIGHTING);
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(1, 1);
  glColor3f(0.62f, 0.66f, 0.60f);
  glBegin(GL_QUADS);
  glVertex3d(cx - half, 0, cz - half), glVertex3d(cx - half, 0, cz + half);
  glVertex3d(cx + half, 0, cz + half), glVertex3d(cx + half, 0, cz - half);
  glEnd();
  glDisable(GL_POLYGON_OFFSET_FILL);
  glBegin(GL_LINES);
  for (int i = -half; i <= half; ++i) {
    const bool major = (static_cast<long>(cx + i) % 5) == 0;
    glColor3f(major ? 0.38f : 0.50f, major ? 0.42f : 0.54f, major ? 0.38f : 0.50f);
    glVertex3d(cx + i, 0.001, cz - half), glVertex3d(cx + i, 0.001, cz + half);
    const bool zmajor = (static_cast<long>(cz + i) % 5) == 0;
    glColor3f(zmajor ? 0.38f : 0.50f, zmajor ? 0.42f : 0.54f, zmajor ? 0.38f : 0.50f);
    glVertex3d(cx - half, 0.001, cz + i), glVertex3d(cx + half, 0.001, cz + i);
  }
  glEnd();
}

/// The scene's static boxes (SceneDef::boxes), lit, in one wood colour.
void scene_boxes(const sim::SceneDef& s) {
  glEnable(GL_LIGHTING);
  glColor3f(0.72f, 0.52f, 0.32f);
  for (const sim::SceneBox& b : s.boxes) {
    glPushMatrix();
    const Mat4 m = pose_matrix({b.position, b.orientation});
    glMultMatrixf(m.data());
    box(b.size.x, b.size.y, b.size.z);
    glPopMatrix();
  }
}

/// The target: a red pole with a diamond on top.
void target(const sim::Vec3& t) {
  glEnable(GL_LIGHTING);
  glColor3f(0.85f, 0.15f, 0.12f);
  glPushMatrix();
  glTranslated(t.x, t.y / 2, t.z);
  box(0.04, std::max(t.y, 0.02), 0.04);
  glPopMatrix();
  glPushMatrix();
  glTranslated(t.x, t.y, t.z);
  glRotated(45, 1, 0, 1);
  box(0.18, 0.18, 0.18);
  glPopMatrix();
}

/// The root's path from frame 0 to `frame`, drawn on the floor and at root height.
void trail(const Recording& rec, int frame) {
  glDisable(GL_LIGHTING);
  glLineWidth(2.0f);
  glColor3f(0.90f, 0.55f, 0.10f);
  glBegin(GL_LINE_STRIP);
  for (int i = 0; i <= frame; ++i) {
    const sim::Vec3 p = rec.root_position(i);
    glVertex3d(p.x, p.y, p.z);
  }
  glEnd();
  glColor3f(0.45f, 0.35f, 0.25f);
  const double floor_y = rec.scene.floor_height + 0.003;
  glBegin(GL_LINE_STRIP);
  for (int i = 0; i <= frame; ++i) {
    const sim::Vec3 p = rec.root_position(i);
    glVertex3d(p.x, floor_y, p.z);
  }
  glEnd();
  glLineWidth(1.0f);
}

/// The creature's bodies, each its solid (box, capsule or sphere): the root blue, other bodies
/// a lighter tone.
void bodies(const Recording& rec, int frame) {
  glEnable(GL_LIGHTING);
  const auto& poses = rec.frames[frame];
  for (size_t b = 0; b < poses.size() && b < rec.creature.bodies.size(); ++b) {
    if (static_cast<int>(b) == rec.creature.root) glColor3f(0.20f, 0.35f, 0.80f);
    else glColor3f(0.85f, 0.80f, 0.35f);
    glPushMatrix();
    const Mat4 m = pose_matrix(poses[b]);
    glMultMatrixf(m.data());
    solid(rec.creature.bodies[b]);
    glPopMatrix();
  }
}

/// Text lines in the top-left corner over a translucent panel, scaled by `scale`.
void overlay(const std::vector<std::string>& lines, int width, int height, float scale) {
  if (lines.empty()) return;
  glDisable(GL_LIGHTING);
  glDisable(GL_DEPTH_TEST);
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  glOrtho(0, width, height, 0, -1, 1);  // y down, as stb_easy_font lays text out
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  int panel_w = 0;
  for (const std::string& l : lines) panel_w = std::max(panel_w, stb_easy_font_width(const_cast<char*>(l.c_str())));
  const float line_h = 12.0f;
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glColor4f(0.05f, 0.07f, 0.10f, 0.55f);
  glBegin(GL_QUADS);
  const float pw = (panel_w + 12) * scale, ph = (lines.size() * line_h + 8) * scale;
  glVertex2f(4, 4), glVertex2f(4 + pw, 4), glVertex2f(4 + pw, 4 + ph), glVertex2f(4, 4 + ph);
  glEnd();
  glDisable(GL_BLEND);
  glTranslatef(4 + 6 * scale, 4 + 5 * scale, 0);
  glScalef(scale, scale, 1);
  static char buffer[99999];  // GL thread only; stb_easy_font's documented ~270 bytes per char
  glEnableClientState(GL_VERTEX_ARRAY);
  glColor3f(1.0f, 1.0f, 1.0f);
  for (size_t i = 0; i < lines.size(); ++i) {
    const int quads = stb_easy_font_print(0, i * line_h, const_cast<char*>(lines[i].c_str()), nullptr, buffer,
                                          sizeof buffer);
    glVertexPointer(2, GL_FLOAT, 16, buffer);
    glDrawArrays(GL_QUADS, 0, quads * 4);
  }
  glDisableClientState(GL_VERTEX_ARRAY);
}

/// A number with `digits` decimals.
std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  // -0.0, or a negative that rounds to zero, shows as 0.000 (no "-0.000").
  if (buf[0] == '-' && std::strspn(buf + 1, "0.") == std::strlen(buf + 1)) return std::string(buf + 1);
  return buf;
}

}  // namespace

int overlay_text_width(const std::string& line) { return stb_easy_font_width(const_cast<char*>(line.c_str())); }

std::vector<std::string> wrap_overlay_lines(const std::vector<std::string>& lines, int max_width, float scale) {
  std::vector<std::string> out;
  const auto fits = [&](const std::string& s) { return overlay_text_width(s) * scale <= max_width; };
  for (const std::string& line : lines) {
    if (fits(line)) {
      out.push_back(line);
      continue;
    }
    // Split into words (runs of spaces are kept with the word after them) and refill.
    std::vector<std::string> words;
    size_t i = 0;
    while (i < line.size()) {
      size_t j = line.find(' ', line.find_first_not_of(' ', i));
      if (j == std::string::npos) j = line.size();
      words.push_back(line.substr(i, j - i));
      i = j;
    }
    std::string current = words.front();
    for (size_t k = 1; k < words.size(); ++k) {
      const std::string& w = words[k];
      if (fits(current + w)) {
        current += w;
      } else {
        out.push_back(current);
        current = "  " + w.substr(std::min(w.find_first_not_of(' '), w.size()));
      }
    }
    if (!current.empty()) out.push_back(current);
  }
  return out;
}

std::vector<std::string> overlay_lines(const Caption& c, const Recording& rec, int frame) {
  std::vector<std::string> lines;
  std::string head;
  if (!c.task.empty()) head += "task " + c.task;
  if (c.generation >= 0) head += std::string(head.empty() ? "" : "   ") + "generation " + std::to_string(c.generation);
  if (!c.label.empty()) head += std::string(head.empty() ? "" : "   ") + c.label;
  if (!head.empty()) lines.push_back(head);
  if (c.has_fitness) {
    std::string f = "fitness " + fixed(c.fitness, 4);
    if (!c.fitness_note.empty()) f += " (" + c.fitness_note + ")";
    if (!c.terms.empty()) {
      f += "   style points:";
      for (const auto& [name, value] : c.terms) f += " " + name + " " + fixed(value, 3);
    }
    lines.push_back(f);
  }
  const int last = std::max(0, rec.frame_count() - 1);
  const int shown = std::clamp(frame, 0, last);
  lines.push_back("step " + std::to_string(shown) + " / " + std::to_string(last) + "   t " +
                  fixed(shown * rec.step, 2) + " s");
  std::string exit = "exit " + std::string(sim::exit_reason_name(rec.record.exit));
  if (rec.record.failed) exit += " (failed)";
  if (shown < last) exit += " at step " + std::to_string(last);
  lines.push_back(exit);
  return lines;
}

void draw_frame(const Recording& rec, int frame, const Camera& camera, int width, int height,
                const RenderOptions& options) {
  frame = std::clamp(frame, 0, std::max(0, rec.frame_count() - 1));
  glViewport(0, 0, width, height);
  glClearColor(kBackground[0] / 255.0f, kBackground[1] / 255.0f, kBackground[2] / 255.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDisable(GL_CULL_FACE);
  glShadeModel(GL_SMOOTH);

  glMatrixMode(GL_PROJECTION);
  const Mat4 p = camera.projection(static_cast<double>(width) / height);
  glLoadMatrixf(p.data());
  glMatrixMode(GL_MODELVIEW);
  const Mat4 v = camera.view();
  glLoadMatrixf(v.data());
  lights();  // after the view matrix: the light direction is in world space

  if (options.scene) {
    const sim::Vec3 centre = rec.root_position(frame);
    ground(centre);
    scene_boxes(rec.scene);
    if (rec.scene.has_target) target(rec.scene.target);
  }
  if (options.trail && !rec.frames.empty()) trail(rec, frame);
  if (options.bodies && !rec.frames.empty()) bodies(rec, frame);
  if (options.overlay) {
    std::vector<std::string> lines = overlay_lines(options.caption, rec, frame);
    lines.insert(lines.end(), options.extra_lines.begin(), options.extra_lines.end());
    const float scale = std::max(1.0f, std::round(height / 360.0f));
    // The panel starts 4 px in and pads 6 px each side: the text has width - 20 px.
    overlay(wrap_overlay_lines(lines, width - 20, scale), width, height, scale);
  }
  glFinish();
}

}  // namespace evo::viewer
