// Gradient noise: Perlin, "An image synthesizer" (1985) and "Improving noise" (2002), with the
// gradient construction of thesis section 2.3.2.
#include "rock/noise.hpp"

#include <cmath>

#include "rock/random.hpp"

namespace rock {
namespace {

double fade(double t) { return t * t * t * (t * (t * 6 - 15) + 10); }
double fade_derivative(double t) { return 30 * t * t * (t * (t - 2) + 1); }
double lerp(double a, double b, double t) { return a + t * (b - a); }

}  // namespace

GradientNoise::GradientNoise(std::uint64_t seed) {
  Rng rng(seed, 0x6e6f697365ull /* "noise" */);
  for (auto& g : grad_) {
    double x, y, z, r2;
    do {
      x = rng.uniform(-1, 1);
      y = rng.uniform(-1, 1);
      z = rng.uniform(-1, 1);
      r2 = x * x + y * y + z * z;
    } while (r2 > 1.0 || r2 < 1e-4);
    const double inv = 1.0 / std::sqrt(r2);
    g = {x * inv, y * inv, z * inv};
  }
  std::array<std::uint8_t, 256> p;
  for (int i = 0; i < 256; ++i) p[i] = static_cast<std::uint8_t>(i);
  for (std::uint32_t i = 255; i > 0; --i) std::swap(p[i], p[rng.below(i + 1)]);  // Fisher–Yates
  for (int i = 0; i < 512; ++i) perm_[i] = p[i & 255];
}

double GradientNoise::eval(double x, double y, double z, int period, double* gradient) const {
  const double fx = std::floor(x), fy = std::floor(y), fz = std::floor(z);
  const double dx = x - fx, dy = y - fy, dz = z - fz;
  // The two lattice coordinates on each axis, wrapped to the period (256 when not periodic: the
  // permutation's own), computed once: an integer division per corner was most of the cost.
  auto wrap = [period](double v) {
    long long i = static_cast<long long>(v) % period;
    return static_cast<int>(i < 0 ? i + period : i);
  };
  const auto cells = [&](double f) -> std::array<int, 2> {
    if (period == 256) {
      const int i = static_cast<int>(static_cast<long long>(f) & 255);
      return {i, (i + 1) & 255};
    }
    // Within the first period (every texel of a tiling volume) the wrap is the cell itself.
    const int i = f >= 0 && f < period ? static_cast<int>(f) : wrap(f);
    return {i & 255, (i + 1 == period ? 0 : i + 1) & 255};
  };
  const std::array<int, 2> cx = cells(fx), cy = cells(fy), cz = cells(fz);
  const int px[2] = {perm_[cx[0]], perm_[cx[1]]};
  auto grad = [&](int ox, int oy, int oz) -> const std::array<double, 3>& {
    return grad_[perm_[perm_[px[ox] + cy[oy]] + cz[oz]]];
  };
  auto corner = [&](int ox, int oy, int oz) {
    const auto& g = grad(ox, oy, oz);
    return g[0] * (dx - ox) + g[1] * (dy - oy) + g[2] * (dz - oz);
  };
  const double u = fade(dx), v = fade(dy), w = fade(dz);
  const double x00 = lerp(corner(0, 0, 0), corner(1, 0, 0), u), x10 = lerp(corner(0, 1, 0), corner(1, 1, 0), u);
  const double x01 = lerp(corner(0, 0, 1), corner(1, 0, 1), u), x11 = lerp(corner(0, 1, 1), corner(1, 1, 1), u);
  if (gradient) {
    // d/dx of Σ weights·corner values: the weights' derivatives times the values, plus the
    // weights times each corner's own gradient.
    const double du = fade_derivative(dx), dv = fade_derivative(dy), dw = fade_derivative(dz);
    double g[3] = {0, 0, 0};
    for (int oz = 0; oz < 2; ++oz)
      for (int oy = 0; oy < 2; ++oy)
        for (int ox = 0; ox < 2; ++ox) {
          const double wx = ox ? u : 1 - u, wy = oy ? v : 1 - v, wz = oz ? w : 1 - w;
          const double sx = ox ? du : -du, sy = oy ? dv : -dv, sz = oz ? dw : -dw;
          const double c = corner(ox, oy, oz);
          const auto& cg = grad(ox, oy, oz);
          g[0] += sx * wy * wz * c + wx * wy * wz * cg[0];
          g[1] += wx * sy * wz * c + wx * wy * wz * cg[1];
          g[2] += wx * wy * sz * c + wx * wy * wz * cg[2];
        }
    for (int i = 0; i < 3; ++i) gradient[i] = 1.2 * g[i];
  }
  // With unit gradients the values stay within about ±0.9; 1.2 spreads them over about [−1, 1].
  return 1.2 * lerp(lerp(x00, x10, v), lerp(x01, x11, v), w);
}

double GradientNoise::at(double x, double y, double z) const { return eval(x, y, z, 256, nullptr); }

double GradientNoise::at_periodic(double x, double y, double z, int period) const {
  return eval(x, y, z, period, nullptr);
}

double GradientNoise::at_periodic(double x, double y, double z, int period, double gradient[3]) const {
  return eval(x, y, z, period, gradient);
}

double GradientNoise::fbm(double x, double y, double z, int octaves) const {
  double sum = 0, amplitude = 1, total = 0, f = 1;
  for (int o = 0; o < octaves; ++o) {
    sum += amplitude * at(x * f, y * f, z * f);
    total += amplitude;
    amplitude *= 0.5;
    f *= 2;
  }
  return total > 0 ? sum / total : 0;
}

std::vector<std::uint8_t> noise_volume_rgba8(std::uint64_t seed, int size) {
  GradientNoise noise(seed);
  std::vector<std::uint8_t> out(static_cast<std::size_t>(size) * size * size * 4);
  const double inv = 1.0 / size;
  std::size_t o = 0;
  for (int z = 0; z < size; ++z)
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x)
        for (int octave = 0; octave < 4; ++octave) {
          const int period = 4 << octave;  // 4, 8, 16, 32 cells across the volume: it tiles
          double n = noise.at_periodic(x * inv * period, y * inv * period, z * inv * period, period);
          n = n * 0.5 + 0.5;
          n = n < 0 ? 0 : n > 1 ? 1 : n;
          out[o++] = static_cast<std::uint8_t>(n * 255 + 0.5);
        }
  return out;
}

std::vector<float> bump_volume_rgba32f(std::uint64_t seed, int size) {
  GradientNoise noise(seed);
  std::vector<float> out(static_cast<std::size_t>(size) * size * size * 4);
  const double inv = 1.0 / size;
  std::size_t o = 0;
  for (int z = 0; z < size; ++z)
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x) {
        double h = 0, g[3] = {0, 0, 0};
        for (int period : {16, 32}) {
          double d[3];
          h += 0.5 * noise.at_periodic(x * inv * period, y * inv * period, z * inv * period, period, d);
          for (int i = 0; i < 3; ++i) g[i] += 0.5 * period * d[i];  // chain rule: d/d(x·inv) = period·d/dx
        }
        for (int i = 0; i < 3; ++i) out[o++] = static_cast<float>(g[i]);
        out[o++] = static_cast<float>(h);
      }
  return out;
}

}  // namespace rock
