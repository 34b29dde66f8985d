// scheme/profile_glue.cpp: wall-clock counters of the evolve loop, for benchmarks.
//
// (%profile-start!) clears the counters and starts gathering: from then on %evaluate times
// itself, its simulations (and has its evaluator's workers time their episodes, split into
// dWorldStep, genome evaluation and the rest of the step loop) and counts cache hits, and
// %breed and %random-controllers time themselves. (%profile) returns the counters so far as an
// alist; (%profile-stop!) stops gathering. Nothing here changes a result: run records are the
// same with profiling on or off. bench/thesis-run is the user.
#include "scheme/arguments.hpp"
#include "scheme/boundary.hpp"
#include "scheme/glue.hpp"
#include "scheme/sim_glue.hpp"

#include <chrono>

namespace evo::guile {
namespace {

/// The counters and whether they are being gathered.
Profile g_profile;
bool g_profiling = false;

/// Steady-clock time in seconds.
double now_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// (%profile-start!): clears the counters and starts gathering.
SCM prim_profile_start() {
  g_profile = Profile{};
  g_profiling = true;
  return SCM_UNSPECIFIED;
}

/// (%profile-stop!): stops gathering (the counters stay readable).
SCM prim_profile_stop() {
  g_profiling = false;
  return SCM_UNSPECIFIED;
}

/// (%profile): the counters as an alist of (NAME . NUMBER); seconds are wall-clock, the
/// worker-* ones summed over the worker threads.
SCM prim_profile() {
  const Profile& p = g_profile;
  auto real = [](const char* k, double v) { return scm_cons(scm_from_utf8_symbol(k), scm_from_double(v)); };
  auto count = [](const char* k, size_t v) { return scm_cons(scm_from_utf8_symbol(k), scm_from_size_t(v)); };
  SCM out = SCM_EOL;
  // The backend's own counters, as (backend-NAME . NUMBER).
  for (auto it = p.backend.rbegin(); it != p.backend.rend(); ++it)
    out = scm_cons(scm_cons(make_symbol("backend-" + it->first), scm_from_double(it->second)), out);
  out = scm_cons(real("worker-genome-seconds", p.workers.steps.genome_seconds), out);
  out = scm_cons(real("worker-world-step-seconds", p.workers.steps.world_step_seconds), out);
  out = scm_cons(real("worker-step-loop-seconds", p.workers.steps.total_seconds), out);
  out = scm_cons(real("worker-episode-seconds", p.workers.episode_seconds), out);
  out = scm_cons(count("steps", static_cast<size_t>(p.workers.steps.steps)), out);
  out = scm_cons(count("episodes", static_cast<size_t>(p.workers.episodes)), out);
  out = scm_cons(count("threads", p.threads), out);
  out = scm_cons(real("running-seconds", p.running_seconds), out);
  out = scm_cons(real("ready-late-seconds", p.ready_late_seconds), out);
  out = scm_cons(real("ready-early-seconds", p.ready_early_seconds), out);
  out = scm_cons(count("scored-late", p.scored_late), out);
  out = scm_cons(count("scored-early", p.scored_early), out);
  out = scm_cons(count("duplicate-hits", p.duplicate_hits), out);
  out = scm_cons(count("cache-hits", p.cache_hits), out);
  out = scm_cons(count("simulated", p.simulated), out);
  out = scm_cons(count("evaluated", p.evaluated), out);
  out = scm_cons(real("breed-seconds", p.breed_seconds), out);
  out = scm_cons(real("simulate-seconds", p.simulate_seconds), out);
  out = scm_cons(real("evaluate-seconds", p.evaluate_seconds), out);
  return out;
}

/// (%profile-batches): per %evaluate call profiled, oldest first, a vector of the steps of
/// each episode it simulated, in the order its jobs were handed to the backend.
SCM prim_profile_batches() {
  SCM out = SCM_EOL;
  for (auto it = g_profile.batch_steps.rbegin(); it != g_profile.batch_steps.rend(); ++it) {
    SCM v = scm_c_make_vector(it->size(), SCM_BOOL_F);
    for (size_t j = 0; j < it->size(); ++j) scm_c_vector_set_x(v, j, scm_from_int((*it)[j]));
    out = scm_cons(v, out);
  }
  return out;
}

}  // namespace

Profile* active_profile() { return g_profiling ? &g_profile : nullptr; }

ScopedSeconds::ScopedSeconds(double* seconds) : seconds_(seconds), start_(seconds ? now_seconds() : 0.0) {}

ScopedSeconds::~ScopedSeconds() {
  if (seconds_) *seconds_ += now_seconds() - start_;
}

void init_profile_glue() {
  define_primitive("%profile-start!", prim_profile_start);
  define_primitive("%profile-stop!", prim_profile_stop);
  define_primitive("%profile", prim_profile);
  define_primitive("%profile-batches", prim_profile_batches);
}

}  // namespace evo::guile
