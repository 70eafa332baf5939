// Shape measurement (rock/shape.hpp) and the spread of shapes the presets and `shape` make.
#include "rock/shape.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>

#include "mesh_check.hpp"
#include "parsed.hpp"
#include "rock/chip.hpp"
#include "rock/generate.hpp"
#include "rock/inflate.hpp"
#include "rock/occlusion.hpp"

namespace rock {
namespace {

Mesh unit_sphere(int iterations) {
  Params p;
  p.iterations = iterations;
  p.squash_y = {1, 1};
  p.squash_z = {1, 1};
  p.movement = Movement::half;
  p.growth = {2, 2};  // half-distance movement with R = 2 puts every midpoint on the unit sphere
  p.smoothing = false;
  return inflate(p);
}

TEST(Shape, BoxMomentsAndExtentsAreExact) {
  Mesh m = test::unit_cube();
  for (Vec3& p : m.positions) p = Vec3{p.x * 4, p.y * 1, p.z * 2} + Vec3{1, 2, 3};  // 4 × 1 × 2, off-centre
  const SolidMoments s = solid_moments(m);
  EXPECT_NEAR(s.volume, 8, 1e-12);
  EXPECT_NEAR(s.centroid.x, 1, 1e-12);
  EXPECT_NEAR(s.centroid.y, 2, 1e-12);
  EXPECT_NEAR(s.centroid.z, 3, 1e-12);
  // ∫x² dV over a box a × b × c about its centre: V·a²/12.
  EXPECT_NEAR(s.covariance[0][0], 8 * 16 / 12.0, 1e-12);
  EXPECT_NEAR(s.covariance[1][1], 8 * 1 / 12.0, 1e-12);
  EXPECT_NEAR(s.covariance[2][2], 8 * 4 / 12.0, 1e-12);
  EXPECT_NEAR(s.covariance[0][1], 0, 1e-12);
  const ShapeStats st = shape_stats(m);
  EXPECT_NEAR(st.extents[0], 4, 1e-12);
  EXPECT_NEAR(st.extents[1], 2, 1e-12);
  EXPECT_NEAR(st.extents[2], 1, 1e-12);
  EXPECT_NEAR(std::abs(st.axes[0].x), 1, 1e-12);
  EXPECT_NEAR(std::abs(st.axes[2].y), 1, 1e-12);
  EXPECT_EQ(st.zingg, Zingg::blade);  // I/L = S/I = 0.5, both below 2/3
}

TEST(Shape, ZinggClassesSplitAtTwoThirds) {
  EXPECT_EQ(zingg_class(0.9, 0.9), Zingg::equant);
  EXPECT_EQ(zingg_class(0.9, 0.3), Zingg::disc);
  EXPECT_EQ(zingg_class(0.4, 0.9), Zingg::rod);
  EXPECT_EQ(zingg_class(0.4, 0.3), Zingg::blade);
  EXPECT_EQ(zingg_class(2.0 / 3, 2.0 / 3), Zingg::equant);
}

TEST(Shape, EigenvectorsOfARotatedTensorAreFound) {
  // Axes rotated 30° about z, values 3, 2, 1.
  const double c = std::sqrt(3.0) / 2, s = 0.5;
  const Vec3 u{c, s, 0}, v{-s, c, 0}, w{0, 0, 1};
  Matrix3 m{};
  const double values[3] = {3, 2, 1};
  const Vec3 axes[3] = {u, v, w};
  for (int k = 0; k < 3; ++k) {
    const double a[3] = {axes[k].x, axes[k].y, axes[k].z};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) m[i][j] += values[k] * a[i] * a[j];
  }
  const Eigen3 e = symmetric_eigen(m);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(e.values[k], values[k], 1e-12);
    EXPECT_NEAR(std::abs(dot(e.axes[k], axes[k])), 1, 1e-12);
  }
}

TEST(Shape, SphericityOfAFineIcosphereIsNearlyOne) {
  const ShapeStats s = shape_stats(unit_sphere(6));
  EXPECT_GT(s.sphericity, 0.99);
  EXPECT_LE(s.sphericity, 1.0);
  EXPECT_EQ(s.zingg, Zingg::equant);
}

// A convex surface occludes nothing; a hand-made hollow (a sphere with a dimple pressed in) is
// darkest at the bottom of the hollow and open on the far side.
TEST(Occlusion, ConvexIsOpenAndAHollowIsDark) {
  const Mesh sphere = unit_sphere(3);
  for (float ao : vertex_occlusion(sphere)) EXPECT_GT(ao, 0.999f);
  Mesh dimpled = sphere;
  std::size_t bottom = 0, far_side = 0;  // the vertices on +x and −x, before the press
  for (std::size_t v = 0; v < sphere.positions.size(); ++v) {
    if (sphere.positions[v].x > sphere.positions[bottom].x) bottom = v;
    if (sphere.positions[v].x < sphere.positions[far_side].x) far_side = v;
    Vec3& p = dimpled.positions[v];
    if (p.x > 0.85) p = p * (1 - 0.35 * (p.x - 0.85) / 0.15);  // deepest at x = 1
  }
  const std::vector<float> ao = vertex_occlusion(dimpled);
  EXPECT_LT(ao[bottom], 0.95f);
  EXPECT_GT(ao[far_side], 0.999f);
}

struct Spread {
  double mean = 0, sd = 0;
};
Spread spread(const std::vector<double>& x) {
  Spread s;
  for (double v : x) s.mean += v;
  s.mean /= static_cast<double>(x.size());
  for (double v : x) s.sd += (v - s.mean) * (v - s.mean);
  s.sd = std::sqrt(s.sd / static_cast<double>(x.size()));
  return s;
}

// The table, over 48 seeds per preset, printed so that a reader sees what changed.
TEST(Shape, PresetsBetweenThemMakeEveryClassAndAWideRangeOfSphericity) {
  constexpr int kSeeds = 48;
  std::map<Zingg, int> classes_seen;
  double least = 1, most = 0;
  std::printf("| preset | I/L mean ± sd | S/I mean ± sd | sphericity mean ± sd | classes seen |\n");
  std::printf("| --- | --- | --- | --- | --- |\n");
  for (const Preset& preset : presets()) {
    std::vector<double> il, si, psi;
    std::map<Zingg, int> classes;
    Method method = Method::inflate;
    for (int seed = 0; seed < kSeeds; ++seed) {
      const Params p = test::parsed({{"preset", std::string(preset.name)}, {"seed", std::to_string(seed)}});
      method = p.method;
      const ShapeStats s = shape_stats(generate(p));
      il.push_back(s.i_over_l);
      si.push_back(s.s_over_i);
      psi.push_back(s.sphericity);
      ++classes[s.zingg];
      ++classes_seen[s.zingg];
    }
    const Spread a = spread(il), b = spread(si), c = spread(psi);
    least = std::min(least, c.mean);
    most = std::max(most, c.mean);
    std::string seen;
    for (const auto& [z, n] : classes)
      seen += std::string(seen.empty() ? "" : ", ") + std::string(to_string(z)) + " " + std::to_string(n);
    std::printf("| %s | %.2f ± %.2f | %.2f ± %.2f | %.3f ± %.3f | %s |\n", std::string(preset.name).c_str(), a.mean,
                a.sd, b.mean, b.sd, c.mean, c.sd, seen.c_str());
    if (method == Method::inflate) {
      EXPECT_GE(a.sd, 0.05) << preset.name << ": I/L hardly varies with the seed";
      EXPECT_GE(b.sd, 0.05) << preset.name << ": S/I hardly varies with the seed";
    } else {
      EXPECT_GE(c.sd, 0.02) << preset.name << ": sphericity hardly varies with the seed";
    }
  }
  for (Zingg z : {Zingg::equant, Zingg::disc, Zingg::rod, Zingg::blade})
    EXPECT_GT(classes_seen[z], 0) << "no preset makes a " << to_string(z);
  EXPECT_LE(least, 0.65);
  EXPECT_GE(most, 0.93);
}

// `shape` steers both methods into its class, for nearly every seed.
TEST(Shape, TheShapeParameterGivesItsClass) {
  for (const char* method : {"inflate", "chip"})
    for (const char* shape : {"equant", "disc", "rod", "blade"}) {
      int hits = 0;
      for (int seed = 0; seed < 24; ++seed) {
        const Params p = test::parsed({{"method", method}, {"shape", shape}, {"seed", std::to_string(seed)}});
        const Mesh m = generate(p);
        if (to_string(shape_stats(m).zingg) == shape) ++hits;
        if (seed < 4) {
          EXPECT_EQ(test::check_closed_manifold_genus0(m), "") << method << " " << shape;
        }
      }
      EXPECT_GE(hits, 22) << method << " shape=" << shape;
    }
}

}  // namespace
}  // namespace rock
