// Shared helpers for the viewer tests: a short walking run and pixel comparisons.
#pragma once

#include <cstdlib>
#include <string>

#include "../sim/sim_test_support.hpp"
#include "viewer/viewer.hpp"

namespace viewer_test {

/// The walk task cut to `steps` steps.
inline evo::sim::TaskDef short_walk(int steps) {
  evo::sim::TaskDef t = evo::sim::walk_task();
  t.episode.max_steps = steps;
  t.episode.inactivity_on = false;
  return t;
}

/// The sim tests' alternating arm gait (it walks toward +Z).
inline evo::Controller walker(const evo::sim::TaskDef& t) { return sim_test::gait(t.creature, 7, -0.5, 3.14, false); }

/// Sum of absolute channel differences of two pixels.
inline int pixel_distance(const std::array<uint8_t, 3>& a, const std::array<uint8_t, 3>& b) {
  return std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]);
}

/// A fresh scratch directory under the build tree's working directory.
inline std::string scratch_dir(const std::string& name) {
  const std::string dir = "viewer-test-" + name;
  std::system(("rm -rf '" + dir + "' && mkdir -p '" + dir + "'").c_str());
  return dir;
}

}  // namespace viewer_test
