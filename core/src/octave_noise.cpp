// The relief's octaves over arrays of points (rock/octave_noise.hpp).
#include "rock/octave_noise.hpp"

#include <algorithm>
#include <bit>
#include <cstddef>

#include "simd_lanes.hpp"

namespace rock {
namespace {

using lanes::Lanes;

// Large odd multipliers: a lattice coordinate's hash along each axis, and the final mix (the
// top bits of a product depend on every bit of the factor).
constexpr std::uint32_t kHashX = 0x8da6b343u, kHashY = 0xd8163841u, kHashZ = 0xcb1ab31fu, kMix = 0x9e3779b1u;

// The conversions, the same for one lane and for many: truncation towards zero, exact back,
// and the same bits read as signed or unsigned.
template <class F>
inline __attribute__((always_inline)) typename Lanes<F>::I to_int(F x) {
  if constexpr (Lanes<F>::n == 1)
    return static_cast<std::int32_t>(x);
  else
    return __builtin_convertvector(x, typename Lanes<F>::I);
}
template <class F>
inline __attribute__((always_inline)) F to_float(typename Lanes<F>::I i) {
  if constexpr (Lanes<F>::n == 1)
    return static_cast<float>(i);
  else
    return __builtin_convertvector(i, F);
}
template <class F>
inline __attribute__((always_inline)) typename Lanes<F>::U to_unsigned(typename Lanes<F>::I i) {
  return std::bit_cast<typename Lanes<F>::U>(i);
}
template <class F>
inline __attribute__((always_inline)) typename Lanes<F>::I to_signed(typename Lanes<F>::U u) {
  return std::bit_cast<typename Lanes<F>::I>(u);
}

template <class F>
inline __attribute__((always_inline)) F fade(F t) {
  return t * t * t * (t * (t * 6.0f - 15.0f) + 10.0f);
}
template <class F>
inline __attribute__((always_inline)) F lerp(F a, F b, F t) {
  return a + t * (b - a);
}

// Perlin's gradient of a 4-bit hash dotted with the offset: one of the 12 cube edges (±1, ±1, 0)
// and its turns, four of them twice, chosen and signed by the hash's bits.
template <class F, class I>
inline __attribute__((always_inline)) F gradient_dot(I h, F x, F y, F z) {
  const F u = h < 8 ? x : y;
  const F v = h < 4 ? y : (h & 13) == 12 ? x : z;  // 12 and 14
  return ((h & 1) == 0 ? u : -u) + ((h & 2) == 0 ? v : -v);
}

// A lattice corner's contribution: its hash, the xor of a multiple of each coordinate, mixed by
// a product whose top 4 bits pick the gradient.
template <class F, class U>
inline __attribute__((always_inline)) F corner(U hx, U hy, U hz, F ox, F oy, F oz) {
  return gradient_dot(to_signed<F>(((hx ^ hy ^ hz) * kMix) >> 28), ox, oy, oz);
}

// The noise at (x, y, z): the same expression for one lane (F = float) and for a batch.
template <class F, class I, class U>
inline __attribute__((always_inline)) F perlin(F x, F y, F z, U seed) {
  // floor: truncation, less one where that rounded up (negative coordinates).
  I ix = to_int(x), iy = to_int(y), iz = to_int(z);
  ix = to_float<F>(ix) > x ? ix - 1 : ix;
  iy = to_float<F>(iy) > y ? iy - 1 : iy;
  iz = to_float<F>(iz) > z ? iz - 1 : iz;
  const F dx = x - to_float<F>(ix), dy = y - to_float<F>(iy), dz = z - to_float<F>(iz);
  // Each axis's multiples, the next coordinate's one multiplier more; the seed in x's.
  const U hx0 = to_unsigned<F>(ix) * kHashX + seed, hx1 = hx0 + kHashX;
  const U hy0 = to_unsigned<F>(iy) * kHashY, hy1 = hy0 + kHashY;
  const U hz0 = to_unsigned<F>(iz) * kHashZ, hz1 = hz0 + kHashZ;
  const F ex = dx - 1.0f, ey = dy - 1.0f, ez = dz - 1.0f;
  const F u = fade(dx), v = fade(dy), w = fade(dz);
  const F x00 = lerp(corner(hx0, hy0, hz0, dx, dy, dz), corner(hx1, hy0, hz0, ex, dy, dz), u);
  const F x10 = lerp(corner(hx0, hy1, hz0, dx, ey, dz), corner(hx1, hy1, hz0, ex, ey, dz), u);
  const F x01 = lerp(corner(hx0, hy0, hz1, dx, dy, ez), corner(hx1, hy0, hz1, ex, dy, ez), u);
  const F x11 = lerp(corner(hx0, hy1, hz1, dx, ey, ez), corner(hx1, hy1, hz1, ex, ey, ez), u);
  return lerp(lerp(x00, x10, v), lerp(x01, x11, v), w);
}

// Σ amplitude · noise over the octaves at one point or a batch of them.
template <class F, class U>
inline __attribute__((always_inline)) F octave_sum(const std::vector<NoiseOctave>& octaves, const U& seed, const F& px,
                                                   const F& py, const F& pz) {
  using I = typename Lanes<F>::I;
  F sum{};
  for (const NoiseOctave& o : octaves) {
    const F x = o.m[0][0] * px + o.m[0][1] * py + o.m[0][2] * pz + o.shift[0];
    const F y = o.m[1][0] * px + o.m[1][1] * py + o.m[1][2] * pz + o.shift[1];
    const F z = o.m[2][0] * px + o.m[2][1] * py + o.m[2][2] * pz + o.shift[2];
    sum += o.amplitude * perlin<F, I, U>(x, y, z, seed);
  }
  return sum;
}

// The sums at the dispatched width (simd_lanes.hpp): the points in groups of F's lanes, the last
// group padded with the origin.
struct SumBatches {
  const std::vector<NoiseOctave>& octaves;
  std::uint32_t seed;
  const std::vector<Vec3>& points;
  std::vector<float>& out;
  template <class F, class>
  inline __attribute__((always_inline)) void run() {
    constexpr std::size_t kLanes = Lanes<F>::n;
    const typename Lanes<F>::U seeds = typename Lanes<F>::U{} + seed;
    for (std::size_t begin = 0; begin < points.size(); begin += kLanes) {
      const std::size_t n = std::min(kLanes, points.size() - begin);
      F x{}, y{}, z{};
      for (std::size_t i = 0; i < n; ++i) {
        x[i] = static_cast<float>(points[begin + i].x);
        y[i] = static_cast<float>(points[begin + i].y);
        z[i] = static_cast<float>(points[begin + i].z);
      }
      const F s = octave_sum(octaves, seeds, x, y, z);
      for (std::size_t i = 0; i < n; ++i) out[begin + i] = s[i];
    }
  }
};

}  // namespace

OctaveNoise::OctaveNoise(std::uint64_t seed, std::vector<NoiseOctave> octaves)
    : seed_(static_cast<std::uint32_t>(seed ^ (seed >> 32))), octaves_(std::move(octaves)) {}

std::vector<float> OctaveNoise::sum(const std::vector<Vec3>& points, Simd simd) const {
  std::vector<float> out(points.size(), 0.0f);
  if (octaves_.empty()) return out;
  SumBatches batches{octaves_, seed_, points, out};
  lanes::dispatch(simd, batches);
  return out;
}

float OctaveNoise::sum_at(Vec3 p) const {
  return octave_sum(octaves_, seed_, static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z));
}

float OctaveNoise::noise(std::uint32_t seed, float x, float y, float z) {
  return perlin<float, std::int32_t, std::uint32_t>(x, y, z, seed);
}

}  // namespace rock
