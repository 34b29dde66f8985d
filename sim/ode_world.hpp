// Internal to sim/: ODE initialisation and RAII ownership of ODE handles.
// Never included outside sim/*.cpp (and tests/sim/test_quickstep_random.cpp, which tests a detail).
#pragma once

#include <ode/ode.h>

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <type_traits>

namespace evo::sim::detail {

/// Thrown by the ODE error and debug handlers that ensure_ode_thread installs:
/// ODE's own reaction to an internal error (a NaN quaternion, a singular
/// matrix) is abort(). run_episode catches it and ends the run as non-finite.
struct OdeFault : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Initialises ODE once per process (dInitODE2(0), std::call_once, which also
/// installs the OdeFault-throwing error and debug handlers) and
/// allocates ODE's per-thread data for the calling thread (idempotent).
/// With init flags 0, ODE frees a thread's data itself when the thread exits;
/// dCleanupODEAllDataForThread must then never be called (odeinit.h).
void ensure_ode_thread();

/// One draw in 0..n-1 of ODE's dRandInt from the generator state `state`, which it advances:
/// ODE's own generator and map (sim/quickstep_random.cpp, which defines dRandInt with it).
uint32_t quickstep_draw(uint32_t& state, int n);

/// dWorldQuickStep(world, dt) with the row-reordering draws from the episode's generator
/// `state`, which it advances: the same draws at any thread count and whatever else the process
/// steps. Lock-free once this process's dRandInt has been seen serving libode; until then (or
/// for good, with a link where libode keeps its own) under a process-wide lock with `state`
/// swapped into libode's generator (sim/quickstep_random.cpp).
void quickstep(dWorldID world, double dt, uint32_t& state);

/// True once QuickSteps run without the lock (and not sim::set_quickstep_lock(true)).
bool quickstep_random_per_thread();

/// Deleters for each ODE handle kind.
struct WorldDeleter { void operator()(dxWorld* w) const { dWorldDestroy(w); } };
struct SpaceDeleter { void operator()(dxSpace* s) const { dSpaceDestroy(s); } };
struct BodyDeleter { void operator()(dxBody* b) const { dBodyDestroy(b); } };
struct GeomDeleter { void operator()(dxGeom* g) const { dGeomDestroy(g); } };
struct JointDeleter { void operator()(dxJoint* j) const { dJointDestroy(j); } };
struct JointGroupDeleter { void operator()(dxJointGroup* g) const { dJointGroupDestroy(g); } };
struct ThreadingDeleter {
  void operator()(dxThreadingImplementation* t) const { dThreadingFreeImplementation(t); }
};

/// Owning handles. Declare them in the order world-threading first, geoms
/// last, so that destruction runs geoms, spaces, joints, bodies, world, threading.
using World = std::unique_ptr<dxWorld, WorldDeleter>;
using Space = std::unique_ptr<dxSpace, SpaceDeleter>;
using Body = std::unique_ptr<dxBody, BodyDeleter>;
using Geom = std::unique_ptr<dxGeom, GeomDeleter>;
using Joint = std::unique_ptr<dxJoint, JointDeleter>;
using JointGroup = std::unique_ptr<dxJointGroup, JointGroupDeleter>;
using Threading = std::unique_ptr<dxThreadingImplementation, ThreadingDeleter>;

}  // namespace evo::sim::detail
