// evomotion interp: the random engine (xoshiro256** seeded through SplitMix64).
#include <cmath>
#include <numbers>

#include "interp/interp.hpp"

namespace evo {

namespace {

/// The SplitMix64 increment (the golden ratio in 64-bit fixed point).
constexpr uint64_t kGolden = 0x9e3779b97f4a7c15ULL;

/// One SplitMix64 step: advances `state` and returns the mixed output.
uint64_t splitmix64(uint64_t& state) {
  uint64_t z = (state += kGolden);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

/// Left rotation.
constexpr uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

}  // namespace

Rng::Rng(uint64_t seed) {
  uint64_t sm = seed;
  // Four consecutive SplitMix64 outputs are distinct (it is a bijection of
  // distinct states), so the xoshiro state is never all zero.
  for (uint64_t& w : s_) w = splitmix64(sm);
}

Rng Rng::stream(uint64_t seed, uint64_t generation, uint64_t index, Purpose purpose) {
  // Chain the keys through SplitMix64: each key is folded into the running
  // state and mixed before the next one, so the order of keys matters and any
  // change in any key gives an unrelated seed.
  uint64_t state = seed;
  uint64_t h = splitmix64(state);
  state = h ^ generation;
  h = splitmix64(state);
  state = h ^ index;
  h = splitmix64(state);
  state = h ^ static_cast<uint64_t>(purpose);
  h = splitmix64(state);
  return Rng(h);
}

uint64_t Rng::next() {
  const uint64_t result = rotl(s_[1] * 5, 7) * 9;
  const uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}

double Rng::uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

double Rng::uniform(double lo, double hi) {
  const double r = lo + (hi - lo) * uniform();
  // Rounding can land exactly on `hi`; keep the interval half-open.
  if (r >= hi && hi > lo) return std::nextafter(hi, lo);
  return r;
}

uint64_t Rng::below(uint64_t n) {
  if (n == 0) throw UsageError("Rng::below: n must be > 0");
  // Reject the lowest (2^64 mod n) values so every residue is equally likely.
  const uint64_t threshold = (0 - n) % n;
  for (;;) {
    const uint64_t r = next();
    if (r >= threshold) return r % n;
  }
}

bool Rng::chance(double p) { return uniform() < p; }

double Rng::normal() {
  // Box-Muller, using only the cosine branch: no cached second value.
  const double u1 = 1.0 - uniform();  // (0, 1]: log is finite
  const double u2 = uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

}  // namespace evo
