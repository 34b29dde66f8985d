// sim/quickstep_random.cpp: the generator dWorldQuickStep reorders its constraint rows with,
// kept per thread, so that the QuickSteps of different threads run at the same time.
//
// ODE's QuickStep draws its row order from dRandInt, which reads and advances one process-wide
// word (dRand: a 32-bit linear congruential generator, state read and set by
// dRandGetSeed/dRandSetSeed). This file defines dRandInt itself. libode calls dRandInt through
// its procedure linkage table, so the dynamic linker binds that call to the first definition in
// the lookup order: this one, in the executable or the extension that links sim/. Each draw then
// advances the state of the episode the calling thread steps (QuickStepRandom), never a shared
// word, and no lock is needed.
//
// The draws are ODE's own: the same generator, and the same map from a 32-bit draw onto 0..n-1
// (fold the draw onto as many low bits as n's size class needs, then scale), so a record is the
// one ODE's process-wide generator gives with the episode's state swapped in.
// tests/sim/test_quickstep_random.cpp compares every draw with libode's own dRandInt.
//
// Whether libode's QuickStep really calls this definition is found out by the first QuickStep
// that draws at all: quickstep() runs it under the process-wide lock with the episode's state
// both swapped into libode's generator and installed for this file's draws, so that whichever
// generator libode uses, the draws are the episode's. Once one of this file's draws is seen,
// every later QuickStep runs without the lock. A link that binds libode's call to libode's own
// definition never shows one, and QuickSteps keep taking the lock, as they did before this file.
#include <ode/ode.h>

#include <atomic>
#include <cstdint>
#include <mutex>

#include "sim/ode_world.hpp"
#include "sim/sim.hpp"

namespace evo::sim::detail {
namespace {

thread_local uint32_t* t_state = nullptr;  // the state of the episode this thread steps
thread_local uint32_t t_own = 0;           // draws outside any episode (nothing in sim/ makes them)
thread_local uint64_t t_draws = 0;         // draws made on this thread, for the check
std::atomic<bool> g_force_lock{false};

/// The next word of ODE's generator from `state`, which it advances.
uint32_t next_word(uint32_t& state) {
  state = 1664525u * state + 1013904223u;
  return state;
}

/// While it lives, the dRandInt draws of the calling thread (those of its dWorldQuickStep
/// calls) advance `*state` instead of any shared word. Nests.
class QuickStepRandom {
 public:
  explicit QuickStepRandom(uint32_t* state) : previous_(t_state) { t_state = state; }
  ~QuickStepRandom() { t_state = previous_; }
  QuickStepRandom(const QuickStepRandom&) = delete;
  QuickStepRandom& operator=(const QuickStepRandom&) = delete;

 private:
  uint32_t* previous_;
};

}  // namespace

uint32_t quickstep_draw(uint32_t& state, int n) {
  uint32_t r = next_word(state);
  const uint32_t un = static_cast<uint32_t>(n);
  if (un > 0x10000u) return static_cast<uint32_t>((static_cast<uint64_t>(r) * un) >> 32);
  // The low bits kept for n's size class, and the draw folded onto them (each fold halves the
  // bits, from 32 down to `bits`).
  const unsigned bits = un <= 2u ? 1 : un <= 4u ? 2 : un <= 16u ? 4 : un <= 256u ? 8 : 16;
  for (unsigned shift = 16; shift >= bits; shift /= 2) r ^= r >> shift;
  return ((r & ((1u << bits) - 1u)) * un) >> bits;
}

namespace {
std::atomic<bool> g_per_thread{false};  // a draw of this file's dRandInt was seen

std::mutex& quickstep_lock() {
  static std::mutex m;
  return m;
}
}  // namespace

bool quickstep_random_per_thread() {
  return g_per_thread.load(std::memory_order_acquire) && !g_force_lock.load(std::memory_order_relaxed);
}

void quickstep(dWorldID world, double dt, uint32_t& state) {
  if (quickstep_random_per_thread()) {
    const QuickStepRandom mine(&state);
    dWorldQuickStep(world, dt);
    return;
  }
  // The lock is released if an OdeFault unwinds out of the step; the world is then discarded.
  std::lock_guard<std::mutex> hold(quickstep_lock());
  const uint64_t before = t_draws;
  dRandSetSeed(state);
  {
    const QuickStepRandom mine(&state);  // for this file's dRandInt, if libode calls it
    dWorldQuickStep(world, dt);
  }
  if (t_draws != before)
    g_per_thread.store(true, std::memory_order_release);  // `state` has advanced with the draws
  else
    state = static_cast<uint32_t>(dRandGetSeed());  // libode's generator, or no draw at all
}

}  // namespace evo::sim::detail

void evo::sim::set_quickstep_lock(bool on) {
  evo::sim::detail::g_force_lock.store(on, std::memory_order_relaxed);
}

/// ODE's dRandInt (ode/misc.h): a draw in 0..n-1 from the calling thread's episode generator
/// (see the top of this file). Replaces libode's definition for the whole process.
int dRandInt(int n) {
  using namespace evo::sim::detail;
  ++t_draws;
  return static_cast<int>(quickstep_draw(t_state ? *t_state : t_own, n));
}
