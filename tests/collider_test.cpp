// Colliders (rock/collider.hpp): the hull contains every render vertex, is convex and within its
// vertex budget; the box contains the mesh.
#include "rock/collider.hpp"

#include <gtest/gtest.h>

#include "mesh_check.hpp"
#include "rock/generate.hpp"
#include "rock/lod.hpp"
#include "rock/shape.hpp"

namespace rock {
namespace {

// The largest signed distance of any point outside any face plane of `hull` (≤ 0: all inside).
double farthest_outside(const Mesh& hull, const std::vector<Vec3>& points) {
  double worst = -1e300;
  for (const Triangle& t : hull.triangles) {
    const Vec3 a = hull.positions[t[0]];
    const Vec3 n = normalize(cross(hull.positions[t[1]] - a, hull.positions[t[2]] - a));
    for (const Vec3& p : points) worst = std::max(worst, dot(n, p - a));
  }
  return worst;
}

TEST(Collider, HullsContainEveryVertexAreConvexAndKeepTheirBudget) {
  for (const char* preset : {"boulder", "lumpy", "menhir", "block", "shard", "eroded"})
    for (int budget : {4, 16, 64, 255})
      for (int seed = 0; seed < 3; ++seed) {
        SCOPED_TRACE(testing::Message() << preset << " hull_vertices " << budget << " seed " << seed);
        auto p = parse_params(std::vector<RawParam>{{"preset", preset}, {"seed", std::to_string(seed)}});
        ASSERT_TRUE(p);
        const Mesh m = generate(p.value());
        const Collider c = make_collider(m, ColliderKind::hull, budget);
        EXPECT_LE(c.mesh.positions.size(), static_cast<std::size_t>(budget));
        EXPECT_GE(c.mesh.positions.size(), 4u);
        EXPECT_EQ(check_closed_manifold(c.mesh), "");
        EXPECT_LE(farthest_outside(c.mesh, m.positions), 1e-9 * p.value().size);  // contains the rock
        EXPECT_LE(farthest_outside(c.mesh, c.mesh.positions), 1e-9);              // convex
        EXPECT_GE(c.volume, mesh_stats(m).volume * (1 - 1e-12));                  // equal for a convex rock
      }
}

// A reduced hull stays close to the exact one (the hull of every vertex, built here only to
// compare): rocks of 2,562 to 40,962 vertices, whose reduced hulls come from support points, not
// from Qhull over every vertex. (Farthest-point sampling of the exact hull's vertices, before,
// measured up to 1.43× at 64 vertices and 1.15× at 255 on these rocks.)
TEST(Collider, AReducedHullStaysCloseToTheExactOne) {
  for (const auto& raw : std::vector<std::vector<RawParam>>{{{"preset", "lumpy"}},
                                                            {{"preset", "menhir"}},
                                                            {{"method", "chip"}, {"unit", "0.03"}},
                                                            {{"iterations", "5"}},
                                                            {{"iterations", "6"}, {"shape", "blade"}}})
    for (int seed = 0; seed < 3; ++seed) {
      std::vector<RawParam> q = raw;
      q.push_back({"seed", std::to_string(seed)});
      const auto p = parse_params(q);
      ASSERT_TRUE(p);
      const Mesh m = generate(p.value());
      ASSERT_GT(m.positions.size(), 1024u);
      const double exact = make_collider(m, ColliderKind::hull, 1 << 30).volume;
      for (const auto& [budget, bound] : {std::pair{64, 1.45}, std::pair{255, 1.12}}) {
        const double reduced = make_collider(m, ColliderKind::hull, budget).volume;
        SCOPED_TRACE(testing::Message() << q.front().first << "=" << q.front().second << " seed " << seed
                                        << " hull_vertices " << budget);
        EXPECT_GE(reduced, exact * (1 - 1e-12));
        EXPECT_LE(reduced, exact * bound);
      }
    }
}

// Above 1,024 vertices the hull comes from support points found through bounded grid cells;
// however thin, rough, large or small the rock, and however the directions fall between a cell's
// bounds, it still contains every vertex: 5 shapes × 2 sizes × 2 roughnesses × 3 budgets.
TEST(Collider, SampledHullsContainEveryVertexOfThinRoughLargeAndSmallRocks) {
  int rocks = 0;
  for (const char* shape : {"equant", "disc", "rod", "blade", "any"})
    for (const char* size : {"0.01", "1000"})
      for (const char* roughness : {"0", "0.25"})
        for (int budget : {4, 64, 255}) {
          const auto p = parse_params(std::vector<RawParam>{{"shape", shape},
                                                            {"size", size},
                                                            {"roughness", roughness},
                                                            {"iterations", "5"},
                                                            {"seed", std::to_string(++rocks)}});
          ASSERT_TRUE(p);
          const Mesh m = generate(p.value());
          ASSERT_GT(m.positions.size(), 1024u);
          const Collider c = make_collider(m, ColliderKind::hull, budget);
          SCOPED_TRACE(testing::Message()
                       << shape << " size " << size << " roughness " << roughness << " hull_vertices " << budget);
          EXPECT_LE(c.mesh.positions.size(), static_cast<std::size_t>(budget));
          EXPECT_LE(farthest_outside(c.mesh, m.positions), 1e-9 * p.value().size);
        }
}

TEST(Collider, TheOrientedBoxContainsTheRockAlongItsPrincipalAxes) {
  for (const char* preset : {"boulder", "slab", "menhir"}) {
    auto p = parse_params(std::vector<RawParam>{{"preset", preset}, {"seed", "5"}});
    const Mesh m = generate(p.value());
    const Collider c = make_collider(m, ColliderKind::box, 64);
    EXPECT_EQ(c.mesh.positions.size(), 8u);
    EXPECT_EQ(c.mesh.triangles.size(), 12u);
    EXPECT_EQ(check_closed_manifold(c.mesh), "");
    EXPECT_LE(farthest_outside(c.mesh, m.positions), 1e-9);
    const ShapeStats s = shape_stats(m);
    EXPECT_NEAR(c.volume, s.extents[0] * s.extents[1] * s.extents[2], 1e-9);
  }
  EXPECT_TRUE(make_collider(test::unit_cube(), ColliderKind::none, 64).mesh.positions.empty());
}

// A hull of a unit cube's eight corners is the cube.
TEST(Collider, TheHullOfACubeIsTheCube) {
  const Collider c = make_collider(test::unit_cube(), ColliderKind::hull, 64);
  EXPECT_EQ(c.mesh.positions.size(), 8u);
  EXPECT_NEAR(c.volume, 1, 1e-12);
}

}  // namespace
}  // namespace rock
