// Solid moments, principal axes, Zingg classes and sphericity (rock/shape.hpp).
#include "rock/shape.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "rock/random.hpp"

namespace rock {
namespace {

enum Stream : std::uint64_t { kProportions = 21 };

// Rotates rows/columns p and q of `a` so that a[p][q] becomes 0, and the same rotation into `v`.
void jacobi_rotate(Matrix3& a, Matrix3& v, int p, int q) {
  if (a[p][q] == 0) return;
  const double theta = (a[q][q] - a[p][p]) / (2 * a[p][q]);
  const double t = (theta >= 0 ? 1.0 : -1.0) / (std::abs(theta) + std::sqrt(theta * theta + 1));
  const double c = 1 / std::sqrt(t * t + 1), s = t * c;
  for (int k = 0; k < 3; ++k) {  // a ← a·J
    const double akp = a[k][p], akq = a[k][q];
    a[k][p] = c * akp - s * akq;
    a[k][q] = s * akp + c * akq;
  }
  for (int k = 0; k < 3; ++k) {  // a ← Jᵀ·a
    const double apk = a[p][k], aqk = a[q][k];
    a[p][k] = c * apk - s * aqk;
    a[q][k] = s * apk + c * aqk;
  }
  a[p][q] = a[q][p] = 0;
  for (int k = 0; k < 3; ++k) {
    const double vkp = v[k][p], vkq = v[k][q];
    v[k][p] = c * vkp - s * vkq;
    v[k][q] = s * vkp + c * vkq;
  }
}

double lerp(double lo, double hi, double t) { return lo + (hi - lo) * t; }

}  // namespace

SolidMoments solid_moments(const Mesh& mesh) {
  // Per tetrahedron (0, a, b, c) of signed volume V: ∫x dV = V(a+b+c)/4 and
  // ∫xxᵀ dV = V/20 · (aaᵀ + bbᵀ + ccᵀ + (a+b+c)(a+b+c)ᵀ).
  // The sums run over 6V (no division per tetrahedron); the constants divide once at the end.
  // Two triangles at a time, side by side in a pair of lanes (even and odd triangles, summed
  // apart and added at the end): GCC's and Clang's vector types do IEEE arithmetic lane by lane
  // on every target (SSE2 here, plain scalar code where there is none), so the bits are the
  // same everywhere, and on x86-64 the pair costs one instruction.
  using Pair = double __attribute__((vector_size(16)));
  SolidMoments m;
  Pair six = {0, 0}, first_pairs[3] = {}, second_pairs[6] = {};  // second: xx, xy, xz, yy, yz, zz
  const std::size_t F = mesh.triangles.size();
  for (std::size_t t = 0; t < F; t += 2) {
    const Triangle& t0 = mesh.triangles[t];
    const Vec3 a0 = mesh.positions[t0[0]], b0 = mesh.positions[t0[1]], c0 = mesh.positions[t0[2]];
    // An odd last triangle pairs with a degenerate one, whose 6V is 0.
    Vec3 a1, b1, c1;
    if (t + 1 < F) {
      const Triangle& t1 = mesh.triangles[t + 1];
      a1 = mesh.positions[t1[0]], b1 = mesh.positions[t1[1]], c1 = mesh.positions[t1[2]];
    }
    const Pair ax = {a0.x, a1.x}, ay = {a0.y, a1.y}, az = {a0.z, a1.z};
    const Pair bx = {b0.x, b1.x}, by = {b0.y, b1.y}, bz = {b0.z, b1.z};
    const Pair cx = {c0.x, c1.x}, cy = {c0.y, c1.y}, cz = {c0.z, c1.z};
    const Pair v6 = ax * (by * cz - bz * cy) + ay * (bz * cx - bx * cz) + az * (bx * cy - by * cx);  // a · (b × c)
    const Pair sx = ax + bx + cx, sy = ay + by + cy, sz = az + bz + cz;
    six += v6;
    first_pairs[0] += sx * v6;
    first_pairs[1] += sy * v6;
    first_pairs[2] += sz * v6;
    const Pair* p[3][4] = {{&ax, &bx, &cx, &sx}, {&ay, &by, &cy, &sy}, {&az, &bz, &cz, &sz}};
    int k = 0;
    // The upper triangle only: a product commutes exactly, so [j][i] would be the same bits.
    for (int i = 0; i < 3; ++i)
      for (int j = i; j < 3; ++j, ++k)
        second_pairs[k] += v6 * (*p[i][0] * *p[j][0] + *p[i][1] * *p[j][1] + *p[i][2] * *p[j][2] + *p[i][3] * *p[j][3]);
  }
  const double six_volume = six[0] + six[1];
  Vec3 first = {first_pairs[0][0] + first_pairs[0][1], first_pairs[1][0] + first_pairs[1][1],
                first_pairs[2][0] + first_pairs[2][1]};
  Matrix3 second{};
  int k = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = i; j < 3; ++j, ++k) second[i][j] = second_pairs[k][0] + second_pairs[k][1];
  m.volume = six_volume / 6;
  first = {first.x / 24, first.y / 24, first.z / 24};
  for (int i = 0; i < 3; ++i)
    for (int j = i; j < 3; ++j) second[i][j] /= 120;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < i; ++j) second[i][j] = second[j][i];
  if (m.volume <= 0) return m;
  m.centroid = first * (1 / m.volume);
  const double c[3] = {m.centroid.x, m.centroid.y, m.centroid.z};
  // The upper triangle, mirrored: (V·cᵢ)·cⱼ and (V·cⱼ)·cᵢ may round apart, and the tensor must be
  // exactly symmetric.
  for (int i = 0; i < 3; ++i)
    for (int j = i; j < 3; ++j) m.covariance[i][j] = m.covariance[j][i] = second[i][j] - m.volume * c[i] * c[j];
  return m;
}

Eigen3 symmetric_eigen(const Matrix3& m) {
  Matrix3 a = m, v{};
  for (int i = 0; i < 3; ++i) v[i][i] = 1;
  double scale = 0;
  for (const auto& row : m)
    for (double x : row) scale = std::max(scale, std::abs(x));
  // Cyclic sweeps converge quadratically; a 3×3 needs fewer than ten.
  for (int sweep = 0; sweep < 32; ++sweep) {
    const double off = std::abs(a[0][1]) + std::abs(a[0][2]) + std::abs(a[1][2]);
    if (off <= 1e-15 * scale) break;
    jacobi_rotate(a, v, 0, 1);
    jacobi_rotate(a, v, 0, 2);
    jacobi_rotate(a, v, 1, 2);
  }
  int order[3] = {0, 1, 2};
  std::sort(order, order + 3, [&](int x, int y) { return a[x][x] > a[y][y] || (a[x][x] == a[y][y] && x < y); });
  Eigen3 e;
  for (int i = 0; i < 3; ++i) {
    const int k = order[i];
    e.values[i] = a[k][k];
    Vec3 axis{v[0][k], v[1][k], v[2][k]};
    const double big = std::abs(axis.x) >= std::max(std::abs(axis.y), std::abs(axis.z)) ? axis.x
                       : std::abs(axis.y) >= std::abs(axis.z)                           ? axis.y
                                                                                        : axis.z;
    e.axes[i] = normalize(big < 0 ? axis * -1.0 : axis);
  }
  return e;
}

std::string_view to_string(Zingg z) {
  constexpr std::string_view names[] = {"equant", "disc", "rod", "blade"};
  return names[static_cast<int>(z)];
}

Zingg zingg_class(double i_over_l, double s_over_i) {
  constexpr double kBorder = 2.0 / 3.0;
  if (i_over_l >= kBorder) return s_over_i >= kBorder ? Zingg::equant : Zingg::disc;
  return s_over_i >= kBorder ? Zingg::rod : Zingg::blade;
}

ShapeStats shape_stats(const Mesh& mesh) {
  ShapeStats s;
  if (mesh.positions.empty()) return s;
  const SolidMoments m = solid_moments(mesh);
  const Eigen3 e = symmetric_eigen(m.covariance);
  for (int i = 0; i < 3; ++i) {
    double lo = dot(mesh.positions[0], e.axes[i]), hi = lo;
    for (const Vec3& p : mesh.positions) {
      const double x = dot(p, e.axes[i]);
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
    s.extents[i] = hi - lo;
    s.axes[i] = e.axes[i];
  }
  // The largest variance is nearly always the longest extent, but not by definition.
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2 - i; ++j)
      if (s.extents[j] < s.extents[j + 1]) {
        std::swap(s.extents[j], s.extents[j + 1]);
        std::swap(s.axes[j], s.axes[j + 1]);
      }
  s.i_over_l = s.extents[0] > 0 ? s.extents[1] / s.extents[0] : 0;
  s.s_over_i = s.extents[1] > 0 ? s.extents[2] / s.extents[1] : 0;
  s.zingg = zingg_class(s.i_over_l, s.s_over_i);
  double area = 0;
  for (const auto& t : mesh.triangles) {
    const Vec3 a = mesh.positions[t[0]];
    area += 0.5 * length(cross(mesh.positions[t[1]] - a, mesh.positions[t[2]] - a));
  }
  // Metadata, not geometry: cbrt may differ in its last bit between libms, and nothing is built on it.
  if (area > 0 && m.volume > 0) s.sphericity = std::cbrt(std::numbers::pi * 36 * m.volume * m.volume) / area;
  return s;
}

Proportions draw_proportions(Shape shape, std::uint64_t seed) {
  // Each ratio from its side of 2/3, with a margin of 0.05: [0.72, 0.95] or [0.40, 0.61].
  const bool long_ = shape == Shape::rod || shape == Shape::blade;
  const bool flat = shape == Shape::disc || shape == Shape::blade;
  Rng rng(seed, kProportions);
  const double u = rng.next_unit(), w = rng.next_unit();
  Proportions p;
  p.i_over_l = long_ ? lerp(0.40, 0.61, u) : lerp(0.72, 0.95, u);
  p.s_over_i = flat ? lerp(0.40, 0.61, w) : lerp(0.72, 0.95, w);
  return p;
}

void fit_proportions(Mesh& mesh, Proportions target) {
  const ShapeStats s = shape_stats(mesh);
  if (s.extents[2] <= 0) return;
  const double want[3] = {s.extents[0], s.extents[0] * target.i_over_l,
                          s.extents[0] * target.i_over_l * target.s_over_i};
  const double factor[3] = {1.0, want[1] / s.extents[1], want[2] / s.extents[2]};
  for (Vec3& p : mesh.positions) {
    Vec3 q = p;
    for (int i = 0; i < 3; ++i) q = q + s.axes[i] * ((factor[i] - 1) * dot(p, s.axes[i]));
    p = q;
  }
}

}  // namespace rock
