// World settings: validation and ODE's process-wide and per-thread set-up.
#include <cmath>
#include <mutex>
#include <string>

#include "sim/ode_world.hpp"
#include "sim/sim.hpp"

namespace evo::sim {

namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw evo::UsageError("WorldDef: " + what);
}

bool finite(Vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

}  // namespace

void validate(const WorldDef& w) {
  require(finite(w.gravity), "gravity must be finite");
  require(std::isfinite(w.step) && w.step > 0.0 && w.step <= 1.0, "step must be in (0, 1] seconds");
  require(std::isfinite(w.linear_damping) && w.linear_damping >= 0.0 && w.linear_damping <= 1.0,
          "linear_damping must be in [0, 1]");
  require(std::isfinite(w.angular_damping) && w.angular_damping >= 0.0 && w.angular_damping <= 1.0,
          "angular_damping must be in [0, 1]");
  require(std::isfinite(w.max_angular_speed) && w.max_angular_speed > 0.0, "max_angular_speed must be > 0");
  require(std::isfinite(w.contact_max_correcting_vel) && w.contact_max_correcting_vel >= 0.0,
          "contact_max_correcting_vel must be >= 0");
  require(std::isfinite(w.contact_surface_layer) && w.contact_surface_layer >= 0.0,
          "contact_surface_layer must be >= 0");
  require(std::isfinite(w.cfm) && w.cfm >= 0.0 && w.cfm <= 1.0, "cfm must be in [0, 1]");
  require(std::isfinite(w.erp) && w.erp >= 0.0 && w.erp <= 1.0, "erp must be in [0, 1]");
  require(!std::isnan(w.mu) && w.mu != INFINITY, "mu must be finite (negative means dInfinity)");
  require(std::isfinite(w.mu2) && w.mu2 >= 0.0, "mu2 must be >= 0");
  require(std::isfinite(w.bounce) && w.bounce >= 0.0 && w.bounce <= 1.0, "bounce must be in [0, 1]");
  require(std::isfinite(w.bounce_vel) && w.bounce_vel >= 0.0, "bounce_vel must be >= 0");
  require(std::isfinite(w.soft_cfm) && w.soft_cfm >= 0.0, "soft_cfm must be >= 0");
  require(std::isfinite(w.soft_erp) && w.soft_erp >= 0.0 && w.soft_erp <= 1.0, "soft_erp must be in [0, 1]");
  require(w.max_contacts_per_pair >= 1 && w.max_contacts_per_pair <= 16, "max_contacts_per_pair must be in 1..16");
}

namespace detail {

void ensure_ode_thread() {
  static std::once_flag once;
  std::call_once(once, [] { dInitODE2(0); });
  // Idempotent: ODE allocates only what the thread does not have yet.
  dAllocateODEDataForThread(dAllocateMaskAll);
}

}  // namespace detail

}  // namespace evo::sim
