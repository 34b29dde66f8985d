// World settings: validation and ODE's process-wide and per-thread set-up.
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <string>

#include "sim/ode_world.hpp"
#include "sim/checks.hpp"
#include "sim/sim.hpp"

namespace evo::sim {

namespace {

constexpr detail::DefinitionCheck require{"WorldDef"};

}  // namespace

// The accepted ranges keep ODE away from overflow inside a single step (a
// finite but absurd setting such as a density of 1e-300 makes ODE abort the
// process on a NaN quaternion). docs/sim.md lists them.
void validate(const WorldDef& w) {
  auto in = [](double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; };
  require(in(w.gravity.x, -1e3, 1e3) && in(w.gravity.y, -1e3, 1e3) && in(w.gravity.z, -1e3, 1e3),
          "gravity components must be finite and within [-1e3, 1e3]");
  require(in(w.step, 1e-4, 0.05), "step must be in [1e-4, 0.05] seconds");
  require(in(w.linear_damping, 0.0, 1.0), "linear_damping must be in [0, 1]");
  require(in(w.angular_damping, 0.0, 1.0), "angular_damping must be in [0, 1]");
  require(in(w.max_angular_speed, 1e-6, 1e6), "max_angular_speed must be in [1e-6, 1e6]");
  require(in(w.contact_max_correcting_vel, 0.0, 1e6), "contact_max_correcting_vel must be in [0, 1e6]");
  require(in(w.contact_surface_layer, 0.0, 1.0), "contact_surface_layer must be in [0, 1]");
  require(in(w.cfm, 1e-10, 1.0), "cfm must be in [1e-10, 1] (0 makes redundant constraints singular)");
  require(in(w.erp, 0.0, 1.0), "erp must be in [0, 1]");
  require(w.mu < 0.0 || in(w.mu, 0.0, 1e9), "mu must be negative (dInfinity) or in [0, 1e9]");
  require(in(w.mu2, 0.0, 1e9), "mu2 must be in [0, 1e9]");
  require(in(w.bounce, 0.0, 1.0), "bounce must be in [0, 1]");
  require(in(w.bounce_vel, 0.0, 1e6), "bounce_vel must be in [0, 1e6]");
  require(in(w.soft_cfm, 0.0, 1.0), "soft_cfm must be in [0, 1]");
  require(in(w.soft_erp, 0.0, 1.0), "soft_erp must be in [0, 1]");
  require(w.max_contacts_per_pair >= 1 && w.max_contacts_per_pair <= 16, "max_contacts_per_pair must be in 1..16");
  require(w.nonfoot_contacts_per_pair >= 0 && w.nonfoot_contacts_per_pair <= 16,
          "nonfoot_contacts_per_pair must be in 0..16 (0: max_contacts_per_pair)");
  require(w.friction == WorldDef::Friction::ForceLimit || w.friction == WorldDef::Friction::Coulomb,
          "unknown friction model");
  require(w.solver == WorldDef::Solver::Step || w.solver == WorldDef::Solver::QuickStep ||
              w.solver == WorldDef::Solver::Auto,
          "unknown solver");
  require(w.quickstep_iterations >= 1 && w.quickstep_iterations <= 1000, "quickstep_iterations must be in 1..1000");
  require(std::isfinite(w.quickstep_w) && w.quickstep_w > 0.0 && w.quickstep_w < 2.0,
          "quickstep_w must be in (0, 2)");
}

bool WorldDef::uses_quickstep(const CreatureDef& c) const {
  return solver == Solver::QuickStep ||
         (solver == Solver::Auto && static_cast<int>(c.joints.size()) > kAutoStepJoints);
}

namespace detail {

namespace {

// ODE calls this for internal errors and failed assertions and would abort()
// if it returned. Throwing unwinds out of dWorldStep (ODE is C++ built with
// unwind tables) to run_episode, which discards the world.
[[noreturn]] void ode_fault(int errnum, const char* msg, va_list ap) {
  char text[512];
  std::vsnprintf(text, sizeof text, msg, ap);
  throw OdeFault("ODE error " + std::to_string(errnum) + ": " + text);
}

thread_local std::uint64_t t_messages = 0;
std::atomic<std::uint64_t> g_messages{0};
const bool g_print_messages = std::getenv("EVO_ODE_MESSAGES") != nullptr;

// ODE calls this for non-fatal messages, e.g. "LCP internal error, s <= 0", which dWorldStep's
// Dantzig solver reports for a degenerate pivot with finite friction and then carries on. They
// are counted, not printed (docs/tuning.md, the LCP note at the end of "Measurements"),
// unless EVO_ODE_MESSAGES is set.
void ode_message(int errnum, const char* msg, va_list ap) {
  ++t_messages;
  g_messages.fetch_add(1, std::memory_order_relaxed);
  if (g_print_messages) {
    char text[512];
    std::vsnprintf(text, sizeof text, msg, ap);
    std::fprintf(stderr, "ODE message %d: %s\n", errnum, text);
  }
}

}  // namespace

void ensure_ode_thread() {
  static std::once_flag once;
  std::call_once(once, [] {
    dInitODE2(0);
    dSetErrorHandler(&ode_fault);
    dSetDebugHandler(&ode_fault);
    dSetMessageHandler(&ode_message);
  });
  // Idempotent: ODE allocates only what the thread does not have yet.
  dAllocateODEDataForThread(dAllocateMaskAll);
}

}  // namespace detail

OdeMessageCounts ode_message_counts() {
  detail::ensure_ode_thread();
  return {detail::t_messages, detail::g_messages.load(std::memory_order_relaxed)};
}

}  // namespace evo::sim
