// bench/spread.hpp: repeated measurements and how the benchmarks print them.
//
// Every timing is repeated; a figure is printed as four `name: value unit` lines, its median
// and its spread over the repetitions:
//   NAME_median: 10.30 us
//   NAME_min: 10.12 us
//   NAME_max: 12.80 us
//   NAME_reps: 5 reps
// A ratio or share is computed per repetition from two quantities measured in that repetition
// (interleaved: A, B, A, B, ...), and its spread is printed the same way. A share is a part
// over its whole, so a value outside 0-100% is a bug in the measurement, not a figure: it is
// reported on stderr, nothing is printed for it, and the program's exit status becomes 1
// (bench::exit_status()).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <string>
#include <vector>

namespace evo::bench {

/// The values of one figure, one per repetition, in the order measured.
struct Spread {
  std::vector<double> values;  ///< one per repetition
  /// Adds one repetition's value.
  void add(double v) { values.push_back(v); }
  /// Number of repetitions.
  size_t reps() const { return values.size(); }
  /// Smallest value (0 if none).
  double min() const { return values.empty() ? 0.0 : *std::min_element(values.begin(), values.end()); }
  /// Largest value (0 if none).
  double max() const { return values.empty() ? 0.0 : *std::max_element(values.begin(), values.end()); }
  /// Median (the mean of the middle two for an even count; 0 if none).
  double median() const {
    if (values.empty()) return 0.0;
    std::vector<double> v = values;
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  }
};

/// CPU seconds the calling thread has used (CLOCK_THREAD_CPUTIME_ID). Unlike wall time it
/// does not count the time the thread waited for a core while other processes ran; it still
/// counts what they cost it (caches, memory bandwidth, the other hyperthread).
inline double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

/// Wall and thread-CPU seconds of one call of `f`.
struct Elapsed {
  double wall = 0.0;  ///< steady_clock seconds
  double cpu = 0.0;   ///< CPU seconds of the calling thread
};

/// Set once a share was out of range; main returns exit_status().
inline bool& bug_reported() {
  static bool b = false;
  return b;
}

/// 1 if some share was outside 0-100% (a bug was reported), else 0.
inline int exit_status() { return bug_reported() ? 1 : 0; }

/// The program's name for messages on stderr (set by main).
inline const char*& program_name() {
  static const char* p = "bench";
  return p;
}

/// Prints one `name: value unit` line with `decimals` decimals.
inline void print_value(const std::string& name, double value, const char* unit, int decimals) {
  std::printf("%s: %.*f %s\n", name.c_str(), decimals, value, unit);
}

/// Prints a count as one `name: value unit` line.
inline void print_count(const std::string& name, long long value, const char* unit) {
  std::printf("%s: %lld %s\n", name.c_str(), value, unit);
}

/// Prints NAME_median, NAME_min, NAME_max (scaled by `scale`) and NAME_reps.
inline void print_spread(const std::string& name, const Spread& s, const char* unit, int decimals,
                         double scale = 1.0) {
  print_value(name + "_median", scale * s.median(), unit, decimals);
  print_value(name + "_min", scale * s.min(), unit, decimals);
  print_value(name + "_max", scale * s.max(), unit, decimals);
  print_count(name + "_reps", static_cast<long long>(s.reps()), "reps");
}

/// Prints a share (values are fractions, printed as %) unless a repetition lies outside
/// [0, 1] or is not finite: then reports the bug on stderr instead and prints nothing.
inline void print_share(const std::string& name, const Spread& s, int decimals = 1) {
  for (size_t r = 0; r < s.values.size(); ++r) {
    const double v = s.values[r];
    if (!(v >= 0.0 && v <= 1.0)) {
      std::fprintf(stderr,
                   "%s: bug: share %s is %.2f%% in repetition %zu of %zu, outside 0-100%%: a part "
                   "measured larger than its whole (or negative); not printed\n",
                   program_name(), name.c_str(), 100.0 * v, r + 1, s.values.size());
      bug_reported() = true;
      return;
    }
  }
  print_spread(name, s, "%", decimals, 100.0);
}

}  // namespace evo::bench
