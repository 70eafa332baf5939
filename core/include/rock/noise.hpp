// rock/noise.hpp — seeded 3D gradient noise and fBm (thesis 2.3).
//
// Perlin's gradient noise as the thesis describes it: a random unit gradient at every integer
// lattice point (points drawn uniformly in [−1, 1]³, those outside the unit ball rejected, the
// rest projected onto the sphere), a hashed lattice through a seeded permutation, and the quintic
// fade 6t⁵ − 15t⁴ + 10t³ for a C² interpolation. No transcendental functions: the values are the
// same with every libm. The preview shaders sample the same function from a 3D texture.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace rock {

class GradientNoise {
 public:
  explicit GradientNoise(std::uint64_t seed);

  // Noise at a point: 0 at every lattice point, roughly within [−1, 1].
  double at(double x, double y, double z) const;

  // Fractional Brownian motion: `octaves` octaves, each at twice the frequency and half the
  // amplitude of the one before (eq. 1), divided by the sum of amplitudes.
  double fbm(double x, double y, double z, int octaves) const;

  // Noise whose lattice repeats every `period` cells (1 … 256), for tileable textures.
  double at_periodic(double x, double y, double z, int period) const;

  // The same periodic noise and its exact gradient (the derivative of the interpolation, not a
  // finite difference), written to `gradient`: what bump mapping needs (thesis 5.1.2).
  double at_periodic(double x, double y, double z, int period, double gradient[3]) const;

 private:
  double eval(double x, double y, double z, int period, double* gradient) const;
  std::array<std::uint8_t, 512> perm_;
  std::array<std::array<double, 3>, 256> grad_;
};

// A size³ RGBA8 volume holding four octaves of the noise, octave o (4·2^o lattice cells across)
// in channel o, 128 meaning zero. Every octave tiles, so the texture can repeat. This is the 3D
// texture of the granite shader (thesis 3.4.3).
std::vector<std::uint8_t> noise_volume_rgba8(std::uint64_t seed, int size);

// A size³ RGBA float volume of the bump height h = ½·n₁₆ + ½·n₃₂ (octaves of 16 and 32 cells
// across, so it tiles) with its analytic gradient: RGB = ∇h in units of the volume's side, A = h.
std::vector<float> bump_volume_rgba32f(std::uint64_t seed, int size);

}  // namespace rock
