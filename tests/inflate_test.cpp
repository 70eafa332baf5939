// Sphere inflation (thesis 3.2): the invariants of rock/inflate.hpp over the whole parameter space.
#include "rock/inflate.hpp"

#include <gtest/gtest.h>

#include "mesh_check.hpp"
#include "rock/generate.hpp"
#include "rock/params.hpp"

namespace rock {
namespace {

Params params_for(Base base, int iterations, std::uint64_t seed) {
  Params p;
  p.base = base;
  p.iterations = iterations;
  p.phase1 = iterations;
  p.seed = seed;
  return p;
}

void expect_valid_rock(const Mesh& m, const Params& p) {
  ASSERT_EQ(m.triangles.size(), triangle_count(p));
  EXPECT_EQ(m.positions.size(), m.triangles.size() / 2 + 2);
  EXPECT_EQ(test::check_closed_manifold_genus0(m), "");
  EXPECT_EQ(test::check_star_shaped(m), "");
  const double edge = p.size / (1 << p.iterations);  // a generous floor for a triangle's scale
  EXPECT_EQ(test::check_nondegenerate(m, 1e-6 * edge * edge), "");
}

TEST(BaseSolid, EveryBaseIsAClosedOutwardSolidOnTheUnitSphere) {
  const std::pair<Base, std::size_t> expected[] = {
      {Base::tetra, 4}, {Base::octa, 8}, {Base::icosa, 20}, {Base::cube, 12}};
  for (auto [base, faces] : expected) {
    const Mesh m = base_solid(base);
    EXPECT_EQ(m.triangles.size(), faces);
    EXPECT_EQ(test::check_closed_manifold_genus0(m), "");
    EXPECT_EQ(test::check_star_shaped(m), "");
    for (Vec3 p : m.positions) EXPECT_NEAR(length(p), 1.0, 1e-12);
  }
}

TEST(Inflate, TriangleCountIsBaseTimesFourToTheIterations) {
  for (Base base : {Base::tetra, Base::octa, Base::icosa, Base::cube})
    for (int it = 0; it <= 6; ++it)
      EXPECT_EQ(inflate(params_for(base, it, 1)).triangles.size(), triangle_count(params_for(base, it, 1)));
  EXPECT_EQ(triangle_count(params_for(Base::icosa, 5, 0)), 20480u);
  EXPECT_EQ(triangle_count(params_for(Base::icosa, 8, 0)), 1310720u);
}

// All bases × iterations 0–6 × seeds (more seeds where meshes are small).
TEST(Inflate, EveryRockIsAClosedStarShapedGenusZeroManifold) {
  for (Base base : {Base::tetra, Base::octa, Base::icosa, Base::cube})
    for (int it = 0; it <= 6; ++it) {
      const int seeds = it <= 2 ? 40 : it <= 4 ? 8 : 2;
      for (int s = 0; s < seeds; ++s) {
        const Params p = params_for(base, it, 1000 * it + s);
        SCOPED_TRACE(testing::Message() << to_string(base) << " iterations=" << it << " seed=" << p.seed);
        expect_valid_rock(generate(p), p);
      }
    }
}

// The random ranges at their limits: the widest growth, the strongest squash, half movement,
// no smoothing, full k, and roughness at its maximum.
TEST(Inflate, InvariantsHoldWithRandomRangesAtTheirLimits) {
  int cases = 0;
  for (Base base : {Base::tetra, Base::octa, Base::icosa, Base::cube})
    for (Movement movement : {Movement::edge, Movement::half})
      for (Interval growth : {Interval{0, 2}, Interval{2, 2}, Interval{0, 0}})
        for (Interval squash : {Interval{0.05, 1}, Interval{0.05, 0.05}})
          for (double roughness : {0.0, 0.25})
            for (std::uint64_t seed : {3ull, 0xffffffffffffffffull}) {
              Params p = params_for(base, 4, seed);
              p.movement = movement;
              p.k = 1;
              p.smoothing = false;
              p.growth = growth;
              p.squash_y = squash;
              p.squash_z = squash;
              p.roughness = roughness;
              p.phase1 = 2;
              p.shape = static_cast<Shape>(cases % 5);
              SCOPED_TRACE(testing::Message()
                           << to_string(base) << " " << to_string(movement) << " growth=" << growth.lo << ","
                           << growth.hi << " squash=" << squash.lo << " roughness=" << roughness << " seed=" << seed
                           << " shape=" << to_string(p.shape));
              const Mesh m = generate(p);
              ASSERT_EQ(test::check_closed_manifold_genus0(m), "");
              ASSERT_EQ(test::check_star_shaped(m), "");
              ASSERT_EQ(test::check_nondegenerate(m, 1e-14), "");
              ++cases;
            }
  EXPECT_EQ(cases, 4 * 2 * 3 * 2 * 2 * 2);
}

TEST(Inflate, HighIterationsStayValid) {
  const Params p = params_for(Base::icosa, 7, 77);
  expect_valid_rock(generate(p), p);
}

TEST(Inflate, LongestExtentIsTheSize) {
  for (double size : {0.01, 1.0, 37.5, 1000.0}) {
    Params p = params_for(Base::octa, 3, 5);
    p.size = size;
    const MeshStats s = mesh_stats(generate(p));
    const double extent = std::max({s.max.x - s.min.x, s.max.y - s.min.y, s.max.z - s.min.z});
    EXPECT_NEAR(extent, size, size * 1e-12);
    EXPECT_GT(s.volume, 0);
  }
}

TEST(Inflate, SameParametersSameMeshDifferentSeedsDifferentMeshes) {
  const Params a = params_for(Base::icosa, 4, 9);
  Params b = a;
  b.seed = 10;
  EXPECT_EQ(generate(a).positions, generate(a).positions);
  EXPECT_NE(generate(a).positions, generate(b).positions);
}

TEST(Inflate, SquashFlattensYAndZButKeepsX) {
  Params p = params_for(Base::icosa, 0, 4);
  p.squash_y = {0.25, 0.25};
  p.squash_z = {0.5, 0.5};
  const Mesh m = inflate(p);
  const Mesh base = base_solid(Base::icosa);
  for (std::size_t v = 0; v < m.positions.size(); ++v) {
    EXPECT_DOUBLE_EQ(m.positions[v].x, base.positions[v].x);
    EXPECT_DOUBLE_EQ(m.positions[v].y, 0.25 * base.positions[v].y);
    EXPECT_DOUBLE_EQ(m.positions[v].z, 0.5 * base.positions[v].z);
  }
}

// With growth 0 no vertex moves: every new vertex stays on its edge's midpoint, so the rock is
// the (distorted) base solid subdivided flat, with the same volume.
TEST(Inflate, ZeroGrowthOnlySubdivides) {
  Params p = params_for(Base::cube, 3, 8);
  p.growth = {0, 0};
  Params p0 = p;
  p0.iterations = p0.phase1 = 0;
  EXPECT_NEAR(mesh_stats(inflate(p)).volume, mesh_stats(inflate(p0)).volume, 1e-12);
}

// Phase 2 grows half as much: the first new vertex of a phase-2 step moves half as far.
TEST(Inflate, PhaseTwoGrowsHalfAsMuch) {
  Params full = params_for(Base::tetra, 1, 2);
  Params half = full;
  half.phase1 = 0;
  const Mesh base = inflate(params_for(Base::tetra, 0, 2));
  const Triangle& t = base.triangles[0];
  const double r0 = length((base.positions[t[0]] + base.positions[t[1]]) * 0.5);  // midpoint of edge 0
  const std::size_t v = base.positions.size();                                    // the vertex made on that edge
  const double grown_full = length(inflate(full).positions[v]) - r0;
  const double grown_half = length(inflate(half).positions[v]) - r0;
  EXPECT_GT(grown_full, 0);
  EXPECT_NEAR(grown_half, 0.5 * grown_full, 1e-12);
}

}  // namespace
}  // namespace rock
