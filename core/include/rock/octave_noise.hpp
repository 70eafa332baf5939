// rock/octave_noise.hpp — the relief's octaves of gradient noise, summed over arrays of points.
//
// The noise is Perlin's ("Improving noise", 2002: a lattice of gradients, the quintic fade, the
// twelve cube-edge gradients), as rock/noise.hpp's, with one change that makes it fast: each
// lattice point's gradient comes from an integer hash of the point and the seed instead of a
// permutation table. With no table to look up, a batch of points goes through the same
// instructions at once (rock/simd.hpp: 16 with AVX-512, 8 with AVX2, else 4; the same bits on
// every x86-64 CPU and in the one-point reference; `rock_bench --benchmark_filter=DetailBatches`:
// 1.94, 3.6, 7.6 (SSE4.1) and 16.5 (SSE2) ns a point and octave, against 17–20 for
// rock/noise.hpp's table lookups). It is single precision: a lattice coordinate below 2^13
// keeps its fraction to 2^−10 of a cell, far below anything a mesh shows.
#pragma once

#include <cstdint>
#include <vector>

#include "rock/mesh.hpp"
#include "rock/simd.hpp"

namespace rock {

// One octave: its lattice coordinates m·p + shift of a point p, and its amplitude.
struct NoiseOctave {
  float m[3][3];
  float shift[3];
  float amplitude;
};

class OctaveNoise {
 public:
  OctaveNoise(std::uint64_t seed, std::vector<NoiseOctave> octaves);

  // Σ amplitude · noise(m·p + shift) over the octaves, at every point (single precision), in
  // batches of the width `simd` allows.
  std::vector<float> sum(const std::vector<Vec3>& points, Simd simd = Simd::best) const;

  // The same sum at one point, without the batches: the reference the tests hold sum() to.
  float sum_at(Vec3 p) const;

  // The noise itself at a lattice coordinate: 0 at every lattice point, within about ±1.
  static float noise(std::uint32_t seed, float x, float y, float z);

  // The RMS of noise() over space: 0.2699–0.2703 over 10^6 uniform points for each of 4 seeds.
  static constexpr double kRms = 0.270;

  bool empty() const { return octaves_.empty(); }

 private:
  std::uint32_t seed_;
  std::vector<NoiseOctave> octaves_;
};

}  // namespace rock
