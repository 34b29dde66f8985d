// Helpers shared by the benchmark programs (bench-humanoid, bench-mujoco).
#pragma once

#include <cstdio>
#include <ctime>
#include <string>

#include "interp/interp.hpp"
#include "sim/sim.hpp"

namespace bench {

/// CPU time of the calling thread (s): less sensitive to a busy machine than wall time.
inline double thread_seconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// A controller whose every genome is the constant 0: it holds the rest pose.
inline evo::Controller zero_controller(const evo::sim::CreatureDef& c) {
  evo::Controller out;
  out.dofs = c.dof_names();
  for (size_t i = 0; i < out.dofs.size(); ++i) out.genomes.push_back(evo::constant_genome(0.0));
  return out;
}

/// A number as part of a figure's name (which takes [a-z0-9_] only): "1.3" is "1p3", "1e-05"
/// is "1em05".
inline std::string number_name(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  std::string out;
  for (const char* c = b; *c; ++c) {
    if (*c == '.') out += 'p';
    else if (*c == '-') out += 'm';
    else if (*c != '+') out += *c;
  }
  return out;
}

}  // namespace bench
