// sim::shape_mesh, the triangle meshes the viewer and the glTF export draw: vertex and
// triangle counts, a closed and consistently wound surface, every vertex on the solid's
// surface with its outward normal, the enclosed volume converging to the solid's, and errors
// for bad segment counts and sizes.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <utility>

#include "sim/sim.hpp"

using namespace evo::sim;
using Catch::Matchers::Contains;

namespace {

using V3 = std::array<double, 3>;

V3 pos(const ShapeMesh& m, size_t i) { return {m.position[3 * i], m.position[3 * i + 1], m.position[3 * i + 2]}; }
V3 nrm(const ShapeMesh& m, size_t i) { return {m.normal[3 * i], m.normal[3 * i + 1], m.normal[3 * i + 2]}; }
V3 sub(V3 a, V3 b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double dot(V3 a, V3 b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
V3 cross(V3 a, V3 b) { return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}; }
double norm(V3 a) { return std::sqrt(dot(a, a)); }

// The point of the solid's core nearest to p: a capsule's segment on Y between the caps'
// centres (half = 0: the sphere's centre).
V3 core(V3 p, double half) { return {0, std::clamp(p[1], -half, half), 0}; }

// Every directed edge appears once and its reverse once: a closed surface, wound consistently.
void check_closed(const ShapeMesh& m) {
  std::map<std::pair<int, int>, int> edges;
  for (size_t t = 0; t < m.index.size(); t += 3)
    for (int k = 0; k < 3; ++k) ++edges[{m.index[t + k], m.index[t + (k + 1) % 3]}];
  for (const auto& [e, n] : edges) {
    INFO("edge " << e.first << " -> " << e.second);
    CHECK(n == 1);
    CHECK(edges.count({e.second, e.first}) == 1);
  }
}

// The volume the triangles enclose (divergence theorem), positive if they face outward.
double enclosed_volume(const ShapeMesh& m) {
  double v = 0;
  for (size_t t = 0; t < m.index.size(); t += 3)
    v += dot(pos(m, m.index[t]), cross(pos(m, m.index[t + 1]), pos(m, m.index[t + 2]))) / 6;
  return v;
}

// A round solid (sphere: half = 0; capsule: half the distance between the caps' centres) of
// radius r: every vertex at distance r from the core, its normal the unit outward direction
// there, every triangle facing outward and agreeing with its vertices' normals.
void check_round(const ShapeMesh& m, double r, double half) {
  REQUIRE(m.normal.size() == m.position.size());
  REQUIRE(m.index.size() % 3 == 0);
  for (size_t i = 0; i < m.vertices(); ++i) {
    const V3 p = pos(m, i), n = nrm(m, i), d = sub(p, core(p, half));
    INFO("vertex " << i << " at " << p[0] << " " << p[1] << " " << p[2]);
    CHECK(norm(d) == Approx(r).epsilon(1e-6));
    CHECK(norm(n) == Approx(1).epsilon(1e-6));
    CHECK(dot(n, d) / norm(d) == Approx(1).epsilon(1e-6));  // along the outward direction
  }
  for (size_t t = 0; t < m.index.size(); t += 3) {
    const uint16_t a = m.index[t], b = m.index[t + 1], c = m.index[t + 2];
    REQUIRE(a < m.vertices());
    REQUIRE(b < m.vertices());
    REQUIRE(c < m.vertices());
    const V3 fn = cross(sub(pos(m, b), pos(m, a)), sub(pos(m, c), pos(m, a)));
    INFO("triangle " << t / 3);
    REQUIRE(norm(fn) > 0);  // not degenerate
    const V3 centroid{(pos(m, a)[0] + pos(m, b)[0] + pos(m, c)[0]) / 3, (pos(m, a)[1] + pos(m, b)[1] + pos(m, c)[1]) / 3,
                      (pos(m, a)[2] + pos(m, b)[2] + pos(m, c)[2]) / 3};
    CHECK(dot(fn, sub(centroid, core(centroid, half))) > 0);
    for (uint16_t v : {a, b, c}) CHECK(dot(fn, nrm(m, v)) > 0);
  }
  check_closed(m);
}

}  // namespace

TEST_CASE("shape_mesh: a box is its 6 faces, 4 vertices each with the face's normal", "[sim][shape]") {
  const ShapeMesh m = shape_mesh(Shape::Box, {0.4, 1.0, 0.2});
  REQUIRE(m.vertices() == 24);
  REQUIRE(m.index.size() == 36);
  for (size_t i = 0; i < m.vertices(); ++i) {
    const V3 p = pos(m, i), n = nrm(m, i);
    // A corner of the box, its normal one of the axes pointing out of the face it lies on.
    CHECK(std::abs(p[0]) == Approx(0.2));
    CHECK(std::abs(p[1]) == Approx(0.5));
    CHECK(std::abs(p[2]) == Approx(0.1));
    CHECK(norm(n) == 1.0);
    int axis = -1;
    for (int a = 0; a < 3; ++a)
      if (n[a] != 0) axis = a;
    REQUIRE(axis >= 0);
    CHECK(n[axis] * p[axis] > 0);
  }
  for (size_t t = 0; t < m.index.size(); t += 3) {
    const uint16_t a = m.index[t], b = m.index[t + 1], c = m.index[t + 2];
    const V3 fn = cross(sub(pos(m, b), pos(m, a)), sub(pos(m, c), pos(m, a)));
    CHECK(dot(fn, nrm(m, a)) > 0);  // counter-clockwise seen from outside
    CHECK(nrm(m, a) == nrm(m, b));
    CHECK(nrm(m, a) == nrm(m, c));
  }
  CHECK(enclosed_volume(m) == Approx(0.4 * 1.0 * 0.2).epsilon(1e-6));
}

TEST_CASE("shape_mesh: a sphere's vertices lie on it with outward normals; a closed surface", "[sim][shape]") {
  for (int s : {8, 12, 24, 64}) {
    INFO("segments " << s);
    const double d = 0.3;
    const ShapeMesh m = shape_mesh(Shape::Sphere, {d, d, d}, s);
    const size_t rings = static_cast<size_t>(s / 4), seg = static_cast<size_t>(s);
    // Two poles and 2 rings - 1 latitude rings (the equator once); 2 V - 4 triangles.
    CHECK(m.vertices() == 2 + seg * (2 * rings - 1));
    CHECK(m.index.size() / 3 == 2 * m.vertices() - 4);
    check_round(m, d / 2, 0.0);
    // Bounds: the poles and the equator's vertices at longitudes 0, 90, 180, 270 degrees.
    double lo[3] = {1, 1, 1}, hi[3] = {-1, -1, -1};
    for (size_t i = 0; i < m.vertices(); ++i)
      for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], pos(m, i)[a]), hi[a] = std::max(hi[a], pos(m, i)[a]);
    for (int a = 0; a < 3; ++a) {
      CHECK(hi[a] == Approx(d / 2).epsilon(1e-6));
      CHECK(lo[a] == Approx(-d / 2).epsilon(1e-6));
    }
  }
  // The enclosed volume approaches the sphere's from below as the segments grow.
  const double exact = std::numbers::pi * 0.3 * 0.3 * 0.3 / 6;
  const double v8 = enclosed_volume(shape_mesh(Shape::Sphere, {0.3, 0.3, 0.3}, 8));
  const double v64 = enclosed_volume(shape_mesh(Shape::Sphere, {0.3, 0.3, 0.3}, 64));
  CHECK(v8 < v64);
  CHECK(v64 < exact);
  CHECK(v64 == Approx(exact).epsilon(0.01));
}

TEST_CASE("shape_mesh: a capsule is two hemispheres and a cylinder along Y, of its bounding size", "[sim][shape]") {
  // DeepMimic's upper arm: diameter 0.09 m, 0.36 m overall (0.27 m between the caps' centres).
  const double d = 0.09, len = 0.36, half = (len - d) / 2;
  for (int s : {8, 24, 32, 64}) {
    INFO("segments " << s);
    const ShapeMesh m = shape_mesh(Shape::Capsule, {d, len, d}, s);
    const size_t rings = static_cast<size_t>(s / 4), seg = static_cast<size_t>(s);
    // Two poles and 2 rings latitude rings (the equator twice, at y = +-half).
    CHECK(m.vertices() == 2 + seg * 2 * rings);
    CHECK(m.index.size() / 3 == 2 * m.vertices() - 4);
    check_round(m, d / 2, half);
    int top_equator = 0, bottom_equator = 0;
    double ylo = 1, yhi = -1;
    for (size_t i = 0; i < m.vertices(); ++i) {
      const V3 p = pos(m, i);
      ylo = std::min(ylo, p[1]), yhi = std::max(yhi, p[1]);
      const bool on_ring = std::abs(std::hypot(p[0], p[2]) - d / 2) < 1e-6;
      top_equator += on_ring && std::abs(p[1] - half) < 1e-6;
      bottom_equator += on_ring && std::abs(p[1] + half) < 1e-6;
      // The cylinder's vertices have horizontal normals.
      if (on_ring) CHECK(std::abs(nrm(m, i)[1]) < 1e-6);
    }
    CHECK(top_equator == s);
    CHECK(bottom_equator == s);
    CHECK(yhi == Approx(len / 2).epsilon(1e-6));
    CHECK(ylo == Approx(-len / 2).epsilon(1e-6));
  }
  const double exact = std::numbers::pi * d * d / 4 * (len - d) + std::numbers::pi * d * d * d / 6;
  CHECK(enclosed_volume(shape_mesh(Shape::Capsule, {d, len, d}, 64)) == Approx(exact).epsilon(0.01));
  // A capsule whose length is its diameter is the sphere's mesh.
  const ShapeMesh ball = shape_mesh(Shape::Capsule, {0.2, 0.2, 0.2}, 16);
  const ShapeMesh sphere = shape_mesh(Shape::Sphere, {0.2, 0.2, 0.2}, 16);
  CHECK(ball.position == sphere.position);
  CHECK(ball.normal == sphere.normal);
  CHECK(ball.index == sphere.index);
}

TEST_CASE("shape_mesh: the largest mesh fits 16-bit indices", "[sim][shape]") {
  const ShapeMesh m = shape_mesh(Shape::Capsule, {0.1, 1.0, 0.1}, kMaxShapeSegments);
  CHECK(m.vertices() == 2 + 64 * 32);
  for (uint16_t i : m.index) REQUIRE(i < m.vertices());
}

TEST_CASE("shape_mesh: bad segment counts and sizes are usage errors naming shape_mesh", "[sim][shape]") {
  for (int s : {-4, 0, 4, 6, 10, 30, kMaxShapeSegments + 4, 1 << 20}) {
    INFO("segments " << s);
    CHECK_THROWS_WITH(shape_mesh(Shape::Sphere, {0.1, 0.1, 0.1}, s), Contains("shape_mesh") && Contains("segments"));
    CHECK_THROWS_AS(shape_mesh(Shape::Box, {0.1, 0.1, 0.1}, s), evo::UsageError);
  }
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  for (Shape sh : {Shape::Box, Shape::Capsule, Shape::Sphere})
    for (Vec3 size : {Vec3{0, 0.1, 0.1}, Vec3{0.1, -0.2, 0.1}, Vec3{0.1, 0.1, nan}, Vec3{inf, 0.1, 0.1}}) {
      INFO(shape_name(sh) << " " << size.x << " " << size.y << " " << size.z);
      CHECK_THROWS_AS(shape_mesh(sh, size), evo::UsageError);
      CHECK_THROWS_WITH(shape_mesh(sh, size), Contains("shape_mesh") && Contains("size"));
    }
}
