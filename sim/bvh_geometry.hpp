// Internal to sim/'s BVH creature files (sim/bvh_creature.cpp, sim/bvh_fold.cpp): the vector
// and quaternion helpers they share, and fold_bodies. Never included outside sim/*.cpp.
#pragma once

#include <cmath>
#include <vector>

#include "sim/sim.hpp"

namespace evo::sim::detail {

namespace bvh_geometry {

inline Vec3 add(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Vec3 sub(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec3 mul(Vec3 a, double s) { return {a.x * s, a.y * s, a.z * s}; }
inline double dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline double norm(Vec3 a) { return std::sqrt(dot(a, a)); }
inline Vec3 cross(Vec3 a, Vec3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
// q v q^-1 and q^-1 v q for a unit quaternion q.
inline Vec3 qrot(const Quat& q, Vec3 v) {
  const Vec3 u{q.x, q.y, q.z};
  const Vec3 t = mul(cross(u, v), 2.0);
  return add(add(v, mul(t, q.w)), cross(u, t));
}
inline Vec3 qrot_inv(const Quat& q, Vec3 v) { return qrot(Quat{q.w, -q.x, -q.y, -q.z}, v); }

}  // namespace bvh_geometry

/// Folds the bodies marked in `folded` into their nearest unfolded ancestors (docs/bvh.md,
/// "Folding joints"): each such ancestor's box becomes the box, in its own frame, around its
/// box's and its folded parts' corners, its mass the sum of theirs; a folded foot makes it a
/// foot. The folded bodies' joints and DOFs go; their children's joints hang from the ancestor.
/// Body i is BVH joint i, joint k the BVH joint k + 1 (bvh_to_creature's order).
void fold_bodies(CreatureDef& c, const std::vector<unsigned char>& folded, std::vector<unsigned char>& foot);

}  // namespace evo::sim::detail
