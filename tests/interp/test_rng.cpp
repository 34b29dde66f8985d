// Tests of the random engine and its draws.
#include <catch2/catch.hpp>

#include <cmath>
#include <set>
#include <vector>

#include "interp/interp.hpp"

using namespace evo;

TEST_CASE("rng is deterministic per seed", "[interp][rng]") {
  Rng a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 1000; ++i) {
    const uint64_t x = a.next();
    REQUIRE(x == b.next());
    differs = differs || x != c.next();
  }
  CHECK(differs);
  // Seed 0 is a valid seed (SplitMix64 seeding never gives the all-zero state).
  Rng z(0);
  std::set<uint64_t> seen;
  for (int i = 0; i < 100; ++i) seen.insert(z.next());
  CHECK(seen.size() == 100);
}

TEST_CASE("xoshiro256** seeded by SplitMix64 matches the reference algorithm", "[interp][rng]") {
  // An independent straightforward implementation of the published algorithms.
  uint64_t sm = 7, s[4];
  for (auto& w : s) {
    uint64_t z = (sm += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    w = z ^ (z >> 31);
  }
  auto rotl = [](uint64_t x, int k) { return (x << k) | (x >> (64 - k)); };
  Rng r(7);
  for (int i = 0; i < 100; ++i) {
    const uint64_t expect = rotl(s[1] * 5, 7) * 9;
    const uint64_t t = s[1] << 17;
    s[2] ^= s[0], s[3] ^= s[1], s[1] ^= s[2], s[0] ^= s[3], s[2] ^= t, s[3] = rotl(s[3], 45);
    REQUIRE(r.next() == expect);
  }
}

TEST_CASE("streams are reproducible and independent", "[interp][rng]") {
  auto first = [](Rng r) {
    std::vector<uint64_t> v;
    for (int i = 0; i < 4; ++i) v.push_back(r.next());
    return v;
  };
  CHECK(first(Rng::stream(1, 2, 3, Purpose::Breed)) == first(Rng::stream(1, 2, 3, Purpose::Breed)));
  // Every key matters, and swapping keys gives a different stream.
  std::set<std::vector<uint64_t>> starts;
  for (uint64_t seed = 0; seed < 4; ++seed)
    for (uint64_t gen = 0; gen < 4; ++gen)
      for (uint64_t idx = 0; idx < 8; ++idx)
        for (Purpose p : {Purpose::Init, Purpose::Breed, Purpose::Regenerate, Purpose::Experiment})
          starts.insert(first(Rng::stream(seed, gen, idx, p)));
  CHECK(starts.size() == 4 * 4 * 8 * 4);
  CHECK(first(Rng::stream(1, 2, 0, Purpose::Init)) != first(Rng::stream(2, 1, 0, Purpose::Init)));

  // Neighbouring streams are uncorrelated: matching bits between stream i and
  // i+1 average 32 of 64.
  double matching = 0;
  const int n = 2000;
  for (int i = 0; i < n; ++i) {
    Rng a = Rng::stream(9, 0, static_cast<uint64_t>(i), Purpose::Breed);
    Rng b = Rng::stream(9, 0, static_cast<uint64_t>(i) + 1, Purpose::Breed);
    matching += 64 - __builtin_popcountll(a.next() ^ b.next());
  }
  CHECK(std::fabs(matching / n - 32.0) < 0.5);
}

TEST_CASE("uniform draws lie in 0..1 (half-open) and lo..hi", "[interp][rng]") {
  Rng r(5);
  double sum = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform();
    REQUIRE(u >= 0.0);
    REQUIRE(u < 1.0);
    sum += u;
    const double v = r.uniform(-5.0, 5.0);
    REQUIRE(v >= -5.0);
    REQUIRE(v < 5.0);
  }
  CHECK(std::fabs(sum / n - 0.5) < 0.005);
  // A one-ulp interval can only give its lower end.
  const double lo = 1.0, hi = std::nextafter(1.0, 2.0);
  for (int i = 0; i < 1000; ++i) REQUIRE(r.uniform(lo, hi) == lo);
}

TEST_CASE("below(n) stays in range and is roughly uniform", "[interp][rng]") {
  Rng r(11);
  CHECK_THROWS_AS(r.below(0), UsageError);
  for (int i = 0; i < 100; ++i) REQUIRE(r.below(1) == 0);
  const uint64_t n = 7;
  std::vector<int> counts(n, 0);
  const int draws = 70000;
  for (int i = 0; i < draws; ++i) {
    const uint64_t x = r.below(n);
    REQUIRE(x < n);
    ++counts[x];
  }
  double chi2 = 0;
  for (int c : counts) chi2 += (c - draws / 7.0) * (c - draws / 7.0) / (draws / 7.0);
  CHECK(chi2 < 30.0);  // 6 degrees of freedom: p < 1e-4 if uniform
  // A range close to 2^64 exercises the rejection branch.
  const uint64_t big = (uint64_t{1} << 63) + 12345;
  int upper = 0;
  for (int i = 0; i < 10000; ++i) {
    const uint64_t x = r.below(big);
    REQUIRE(x < big);
    upper += x >= big / 2;
  }
  CHECK(std::abs(upper - 5000) < 300);
}

TEST_CASE("chance and normal", "[interp][rng]") {
  Rng r(3);
  int hits = 0;
  for (int i = 0; i < 100000; ++i) hits += r.chance(0.25);
  CHECK(std::abs(hits - 25000) < 600);
  for (int i = 0; i < 100; ++i) {
    CHECK_FALSE(r.chance(0.0));
    CHECK(r.chance(1.0));
  }
  double s = 0, s2 = 0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const double x = r.normal();
    REQUIRE(std::isfinite(x));
    s += x;
    s2 += x * x;
  }
  CHECK(std::fabs(s / n) < 0.02);
  CHECK(std::fabs(s2 / n - 1.0) < 0.03);
  // No hidden cached value: every normal() consumes exactly two draws, so the
  // engine state alone determines what comes next.
  Rng a(8), b(8);
  a.normal();
  a.normal();
  for (int i = 0; i < 4; ++i) b.next();
  CHECK(a.next() == b.next());
}
