// rock/random.hpp — the project's own deterministic random numbers.
//
// std::*_distribution differ between standard libraries, so every random number in rockd comes
// from here: SplitMix64 (Steele, Lea, Flood 2014) for mixing and a counter-based draw, so that the
// value given to a vertex depends only on (seed, stream, index), never on the order of the calls.
// Doubles are made from the top 53 bits: exact, and identical on every platform.
#pragma once

#include <cmath>
#include <cstdint>

#include "rock/mesh.hpp"

namespace rock {

constexpr std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

// A sequential generator for when order is fixed anyway (a permutation table, base distortion).
class Rng {
 public:
  explicit constexpr Rng(std::uint64_t seed, std::uint64_t stream = 0)
      : state_(splitmix64(seed ^ splitmix64(stream + 0x5851f42d4c957f2dull))) {}

  constexpr std::uint64_t next_u64() { return splitmix64(state_++); }
  // Uniform in [0, 1).
  constexpr double next_unit() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }
  // Uniform in [lo, hi]; exactly lo when lo == hi.
  constexpr double uniform(double lo, double hi) { return lo + (hi - lo) * next_unit(); }
  // Uniform integer in [0, n), n > 0 (Lemire's multiply-shift; the tiny bias is irrelevant here).
  constexpr std::uint32_t below(std::uint32_t n) { return static_cast<std::uint32_t>(((next_u64() >> 32) * n) >> 32); }

 private:
  std::uint64_t state_;
};

// A random number keyed by (seed, stream, index): the counter-based draw used per vertex.
constexpr double unit_at(std::uint64_t seed, std::uint64_t stream, std::uint64_t index) {
  const std::uint64_t h = splitmix64(splitmix64(seed ^ (stream * 0xd1b54a32d192ed03ull)) + index);
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

// A uniformly random unit vector: rejection from the cube [−1, 1]³ (noise.hpp draws its
// gradients the same way), then projected onto the sphere. sqrt is correctly rounded: the same
// vector on every platform.
inline Vec3 random_direction(Rng& rng) {
  for (;;) {
    const Vec3 v{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
    const double l2 = dot(v, v);
    if (l2 > 1e-4 && l2 <= 1) return v * (1 / std::sqrt(l2));
  }
}

}  // namespace rock
