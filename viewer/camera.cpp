// viewer/camera.cpp: the orbit camera's matrices, projection and mouse moves.
#include "viewer/viewer.hpp"

#include <algorithm>
#include <cmath>

namespace evo::viewer {
namespace {

/// a - b.
sim::Vec3 sub(const sim::Vec3& a, const sim::Vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
/// a x b.
sim::Vec3 cross(const sim::Vec3& a, const sim::Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
/// a . b.
double dot(const sim::Vec3& a, const sim::Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
/// a / |a|.
sim::Vec3 unit(const sim::Vec3& a) {
  const double n = std::sqrt(dot(a, a));
  return n > 0 ? sim::Vec3{a.x / n, a.y / n, a.z / n} : sim::Vec3{0, 0, 0};
}
/// m * (x y z 1) for a column-major matrix: the four components.
std::array<double, 4> transform(const Mat4& m, const std::array<double, 4>& v) {
  std::array<double, 4> out{};
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) out[r] += m[c * 4 + r] * v[c];
  return out;
}

}  // namespace

sim::Vec3 Camera::eye() const {
  return {target.x + distance * std::cos(pitch) * std::sin(yaw), target.y + distance * std::sin(pitch),
          target.z + distance * std::cos(pitch) * std::cos(yaw)};
}

Mat4 Camera::view() const {
  const sim::Vec3 e = eye();
  const sim::Vec3 f = unit(sub(target, e));
  const sim::Vec3 s = unit(cross(f, {0, 1, 0}));
  const sim::Vec3 u = cross(s, f);
  Mat4 m{};
  m[0] = s.x, m[4] = s.y, m[8] = s.z;
  m[1] = u.x, m[5] = u.y, m[9] = u.z;
  m[2] = -f.x, m[6] = -f.y, m[10] = -f.z;
  m[12] = -dot(s, e), m[13] = -dot(u, e), m[14] = dot(f, e);
  m[15] = 1;
  return m;
}

Mat4 Camera::projection(double aspect) const {
  const double f = 1.0 / std::tan(fov_y / 2);
  Mat4 m{};
  m[0] = f / aspect;
  m[5] = f;
  m[10] = (far_plane + near_plane) / (near_plane - far_plane);
  m[11] = -1;
  m[14] = 2 * far_plane * near_plane / (near_plane - far_plane);
  return m;
}

bool Camera::project(const sim::Vec3& world, int width, int height, double* px, double* py) const {
  const auto eye_space = transform(view(), {world.x, world.y, world.z, 1.0});
  const auto clip = transform(projection(static_cast<double>(width) / height), eye_space);
  if (clip[3] <= 0) return false;
  const double nx = clip[0] / clip[3], ny = clip[1] / clip[3], nz = clip[2] / clip[3];
  if (std::abs(nx) > 1 || std::abs(ny) > 1 || std::abs(nz) > 1) return false;
  *px = (nx + 1) / 2 * width;
  *py = (ny + 1) / 2 * height;
  return true;
}

void Camera::orbit(double dyaw, double dpitch) {
  yaw += dyaw;
  pitch = std::clamp(pitch + dpitch, -1.5, 1.5);
}

void Camera::zoom(double factor) { distance = std::clamp(distance * factor, 0.3, 500.0); }

void Camera::pan(double right, double up) {
  const sim::Vec3 f = unit(sub(target, eye()));
  const sim::Vec3 s = unit(cross(f, {0, 1, 0}));
  const sim::Vec3 u = cross(s, f);
  target.x += (s.x * right + u.x * up) * distance;
  target.y += (s.y * right + u.y * up) * distance;
  target.z += (s.z * right + u.z * up) * distance;
}

Camera framing_camera(const Recording& rec, int frame) {
  Camera cam;
  cam.target = rec.root_position(frame);
  // Size of the figure: the largest distance of a body corner from the root in frame 0.
  double extent = 1.0;
  if (!rec.frames.empty()) {
    const sim::Vec3 r0 = rec.root_position(0);
    for (size_t b = 0; b < rec.creature.bodies.size() && b < rec.frames[0].size(); ++b) {
      const sim::Vec3 d = sub(rec.frames[0][b].position, r0);
      const sim::Vec3& s = rec.creature.bodies[b].size;
      extent = std::max(extent, std::sqrt(dot(d, d)) + 0.5 * std::sqrt(dot(s, s)));
    }
  }
  cam.distance = std::clamp(2.6 * extent, 1.5, 200.0);
  cam.yaw = 0.75;
  cam.pitch = 0.32;
  return cam;
}

}  // namespace evo::viewer
