// BVH rotations: Euler angles in channel order to and from quaternions.
//
// BVH composes a joint's rotation channels left to right as matrices acting on
// column vectors: for "Zrotation Xrotation Yrotation", R = Rz(a) Rx(b) Ry(c).
// For an order (p, q, r) the decomposition uses the permutation's parity e
// (+1 for XYZ YZX ZXY, -1 for XZY YXZ ZYX):
//   sin b = e R[p][r],  a = atan2(-e R[q][r], R[r][r]),  c = atan2(-e R[p][q], R[p][p]).
#include <cmath>
#include <numbers>
#include <string>

#include "sim/sim.hpp"

namespace evo::sim {

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

// The three axes of an order string such as "ZXY"; UsageError unless a permutation of X, Y, Z.
void parse_order(std::string_view order, int axes[3]) {
  bool seen[3] = {false, false, false};
  if (order.size() != 3) throw evo::UsageError("BVH rotation order must be three letters from XYZ, got '" + std::string(order) + "'");
  for (int i = 0; i < 3; ++i) {
    const char c = order[static_cast<size_t>(i)];
    const int a = c == 'X' || c == 'x' ? 0 : c == 'Y' || c == 'y' ? 1 : c == 'Z' || c == 'z' ? 2 : -1;
    if (a < 0 || seen[a])
      throw evo::UsageError("BVH rotation order must be a permutation of XYZ, got '" + std::string(order) + "'");
    seen[a] = true;
    axes[i] = a;
  }
}

Quat mul(const Quat& a, const Quat& b) {
  return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
          a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}

Quat axis_quat(int axis, double radians) {
  const double s = std::sin(radians / 2), c = std::cos(radians / 2);
  Quat q{c, 0, 0, 0};
  (axis == 0 ? q.x : axis == 1 ? q.y : q.z) = s;
  return q;
}

}  // namespace

Quat bvh_euler_to_quat(std::string_view order, const double deg[3]) {
  int ax[3];
  parse_order(order, ax);
  return mul(mul(axis_quat(ax[0], deg[0] / kDeg), axis_quat(ax[1], deg[1] / kDeg)), axis_quat(ax[2], deg[2] / kDeg));
}

void bvh_quat_to_euler(const Quat& q0, std::string_view order, double deg[3]) {
  int ax[3];
  parse_order(order, ax);
  const double n = std::sqrt(q0.w * q0.w + q0.x * q0.x + q0.y * q0.y + q0.z * q0.z);
  const Quat q = n > 0 ? Quat{q0.w / n, q0.x / n, q0.y / n, q0.z / n} : Quat{};
  const double w = q.w, x = q.x, y = q.y, z = q.z;
  const double R[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                          {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                          {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
  const int p = ax[0], m = ax[1], r = ax[2];
  const double e = (m == (p + 1) % 3) ? 1.0 : -1.0;
  const double cb = std::hypot(R[p][p], R[p][m]);
  double a, b, c;
  b = std::atan2(e * R[p][r], cb);
  if (cb > 1e-12) {
    a = std::atan2(-e * R[m][r], R[r][r]);
    c = std::atan2(-e * R[p][m], R[p][p]);
  } else {  // gimbal lock: R = R_p(a) R_m(+-90 deg); put everything in a
    c = 0.0;
    a = std::atan2(e * R[r][m], R[m][m]);
  }
  deg[0] = a * kDeg;
  deg[1] = b * kDeg;
  deg[2] = c * kDeg;
}

}  // namespace evo::sim
