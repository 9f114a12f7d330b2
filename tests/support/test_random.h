// A replicable random source for randomized tests: the seed comes from EGP_TEST_SEED when set,
// otherwise from the clock, and is always printed so a failure can be replayed.
#pragma once

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

namespace egp::test {

inline uint64_t test_seed() {
  static const uint64_t seed = [] {
    const char* env = std::getenv("EGP_TEST_SEED");
    uint64_t s = env ? std::strtoull(env, nullptr, 10)
                     : static_cast<uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count());
    std::printf("[egp] random seed %llu (replay with EGP_TEST_SEED=%llu)\n",
                static_cast<unsigned long long>(s), static_cast<unsigned long long>(s));
    return s;
  }();
  return seed;
}

// One generator per test case: seeded from the run's seed and a per-case salt, so cases do not
// depend on the order they run in.
inline std::mt19937_64 make_rng(uint64_t salt) { return std::mt19937_64(test_seed() ^ (salt * 0x9E3779B97F4A7C15ull)); }

// Uniform in [lo, hi) from 24 random bits. Not std::uniform_real_distribution: with clang on
// arm64 that does software long-double maths, which made the emulated (qemu) tests 2-3x slower.
inline float random_float(std::mt19937_64& rng, float lo, float hi) {
  const float unit = static_cast<float>(rng() >> 40) * (1.0f / 16777216.0f);
  return lo + (hi - lo) * unit;
}

inline std::vector<float> random_floats(std::mt19937_64& rng, size_t n, float lo = -3.0f, float hi = 3.0f) {
  std::vector<float> v(n);
  for (auto& x : v) x = random_float(rng, lo, hi);
  return v;
}

inline int random_int(std::mt19937_64& rng, int lo, int hi) {
  return std::uniform_int_distribution<int>(lo, hi)(rng);
}

}  // namespace egp::test
