// shape_mesh: the triangle meshes of the solids (sim/creature.hpp), which the viewer and the
// glTF export draw. Pure geometry: no ODE.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "sim/sim.hpp"

namespace evo::sim {

namespace {

// A box of full extents `size`, 4 vertices per face with the face's normal, counter-clockwise
// seen from outside (the layout the glTF export has always written for boxes).
void box_mesh(Vec3 size, ShapeMesh* m) {
  const double h[3] = {size.x / 2, size.y / 2, size.z / 2};
  for (int a = 0; a < 3; ++a)
    for (int s : {1, -1}) {
      const int u = (a + 1) % 3, w = (a + 2) % 3;
      const double corner[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
      const auto base = static_cast<uint16_t>(m->vertices());
      for (int k = 0; k < 4; ++k) {
        const int c = s > 0 ? k : 3 - k;
        double p[3];
        p[a] = s * h[a];
        p[u] = corner[c][0] * h[u];
        p[w] = corner[c][1] * h[w];
        for (int i = 0; i < 3; ++i) {
          m->position.push_back(static_cast<float>(p[i]));
          m->normal.push_back(static_cast<float>(i == a ? s : 0));
        }
      }
      for (int t : {0, 1, 2, 0, 2, 3}) m->index.push_back(static_cast<uint16_t>(base + t));
    }
}

// A sphere of radius r split at its equator, the upper half raised by `half` and the lower
// lowered by it (half = 0: the sphere; else a capsule along Y). Rings of `segments` vertices at
// latitudes k * 90 / rings degrees from each pole; vertex j of a ring at longitude
// 2 pi j / segments, from +Z toward +X.
void round_mesh(double r, double half, int segments, ShapeMesh* m) {
  const int rings = segments / 4;
  const double pi = std::numbers::pi;
  auto vertex = [&](double nx, double ny, double nz, double dy) {
    const double len = std::sqrt(nx * nx + ny * ny + nz * nz);
    nx /= len, ny /= len, nz /= len;
    m->position.push_back(static_cast<float>(r * nx));
    m->position.push_back(static_cast<float>(r * ny + dy));
    m->position.push_back(static_cast<float>(r * nz));
    m->normal.push_back(static_cast<float>(nx));
    m->normal.push_back(static_cast<float>(ny));
    m->normal.push_back(static_cast<float>(nz));
  };
  auto ring = [&](int k, double sign, double dy) {  // k: 1 .. rings, from the pole to the equator
    const double theta = k == rings ? pi / 2 : k * (pi / 2) / rings;
    const double st = k == rings ? 1.0 : std::sin(theta), ct = k == rings ? 0.0 : std::cos(theta);
    for (int j = 0; j < segments; ++j) {
      const double phi = 2 * pi * j / segments;
      vertex(st * std::sin(phi), sign * ct, st * std::cos(phi), dy);
    }
  };
  // Rows of the mesh from the top: the pole (one vertex), then rings.
  vertex(0, 1, 0, half);
  for (int k = 1; k <= rings; ++k) ring(k, 1, half);
  int row_count = rings;  // rings so far
  if (half > 0) {
    ring(rings, -1, -half);
    ++row_count;
  }
  for (int k = rings - 1; k >= 1; --k) {
    ring(k, -1, -half);
    ++row_count;
  }
  vertex(0, -1, 0, -half);
  const auto at = [&](int row, int j) { return static_cast<uint16_t>(1 + row * segments + (j % segments)); };
  const auto bottom = static_cast<uint16_t>(m->vertices() - 1);
  auto tri = [&](uint16_t a, uint16_t b, uint16_t c) {
    m->index.push_back(a), m->index.push_back(b), m->index.push_back(c);
  };
  for (int j = 0; j < segments; ++j) tri(0, at(0, j), at(0, j + 1));
  for (int row = 0; row + 1 < row_count; ++row)
    for (int j = 0; j < segments; ++j) {
      tri(at(row, j), at(row + 1, j), at(row + 1, j + 1));
      tri(at(row, j), at(row + 1, j + 1), at(row, j + 1));
    }
  for (int j = 0; j < segments; ++j) tri(at(row_count - 1, j), bottom, at(row_count - 1, j + 1));
}

}  // namespace

ShapeMesh shape_mesh(Shape shape, Vec3 size, int segments) {
  if (segments < 8 || segments > kMaxShapeSegments || segments % 4 != 0)
    throw UsageError("shape_mesh: segments must be a multiple of 4 in [8, " + std::to_string(kMaxShapeSegments) +
                     "], not " + std::to_string(segments));
  for (double v : {size.x, size.y, size.z})
    if (!(std::isfinite(v) && v > 0)) throw UsageError("shape_mesh: the size must be finite and positive");
  ShapeMesh m;
  switch (shape) {
    case Shape::Box: box_mesh(size, &m); break;
    case Shape::Sphere: round_mesh(size.x / 2, 0.0, segments, &m); break;
    case Shape::Capsule: round_mesh(size.x / 2, std::max(0.0, (size.y - size.x) / 2), segments, &m); break;
  }
  return m;
}

}  // namespace evo::sim
