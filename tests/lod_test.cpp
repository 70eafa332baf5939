// Levels of detail (rock/lod.hpp): the counts, the invariants of every level, the errors.
#include "rock/lod.hpp"

#include <gtest/gtest.h>

#include "mesh_check.hpp"
#include "parsed.hpp"
#include "rock/canonical_key.hpp"
#include "rock/export.hpp"
#include "rock/generate.hpp"

namespace rock {
namespace {

// Both methods, many seeds: every level is a closed genus-0 manifold without self-intersections
// or degenerate triangles, has no more triangles and no less error than the level before, and
// most levels reach ½ⁿ of level 0's triangles within 10 %. (Not all: Debian's meshoptimizer 0.18
// folds the surface near some targets, those attempts are refused, and a level that no target
// within ±10 % gives cleanly repeats the one before. The test prints the share reached.)
TEST(Lod, EveryLevelKeepsTheInvariantsAndMostHalveTheTriangles) {
  std::size_t levels = 0, reached = 0, inflate_levels = 0, inflate_reached = 0;
  for (const char* preset : {"boulder", "lumpy", "menhir", "block", "slab", "eroded"})
    for (int seed = 0; seed < 6; ++seed) {
      SCOPED_TRACE(testing::Message() << preset << " seed " << seed);
      const Params p = test::parsed({{"preset", preset}, {"seed", std::to_string(seed)}, {"iterations", "5"}});
      const Mesh full = generate(p);
      const auto chain = rock_lods(full, p, kMaxLod);
      ASSERT_EQ(chain.size(), 5u);
      EXPECT_EQ(chain[0].mesh.triangles.size(), full.triangles.size());
      for (int n = 1; n <= kMaxLod; ++n) {
        const Mesh& m = chain[n].mesh;
        EXPECT_LE(m.triangles.size(), chain[n - 1].mesh.triangles.size()) << "level " << n;
        const double share = double(m.triangles.size()) / double(full.triangles.size());
        const bool hit = share <= 1.1 / (1 << n) && share >= 0.9 / (1 << n);
        reached += hit;
        ++levels;
        if (p.method == Method::inflate) {
          inflate_reached += hit;
          ++inflate_levels;
        }
        EXPECT_EQ(test::check_closed_manifold_genus0(m), "") << "level " << n;
        EXPECT_EQ(check_no_self_intersections(m), "") << "level " << n;
        EXPECT_EQ(test::check_nondegenerate(m, 1e-14), "") << "level " << n;
        EXPECT_GE(chain[n].error, chain[n - 1].error) << "level " << n;
        EXPECT_LT(chain[n].error, 0.2) << "level " << n;
      }
    }
  std::printf("levels at ½ⁿ ± 10 %%: %zu of %zu (inflate %zu of %zu)\n", reached, levels, inflate_reached,
              inflate_levels);
  EXPECT_GE(inflate_reached * 10, inflate_levels * 9);  // at least 90 % of the inflated rocks' levels
}

// lod=n asks for level n alone: the same mesh as the chain's, in the key, in any format.
TEST(Lod, TheLodParameterIsTheChainsLevel) {
  const Params full = test::parsed({{"seed", "4"}});
  const auto chain = rock_lods(generate(full), full, 3);
  const Params lod3 = test::parsed({{"seed", "4"}, {"lod", "3"}});
  const Mesh m = generate(lod3);
  EXPECT_EQ(m.triangles.size(), chain[3].mesh.triangles.size());
  EXPECT_EQ(m.positions, chain[3].mesh.positions);
  EXPECT_NE(canonical_key(lod3).hex(), canonical_key(full).hex());
  EXPECT_FALSE(parse_params(std::vector<RawParam>{{"lod", "5"}}));
  EXPECT_EQ(parse_params(std::vector<RawParam>{{"lod", "5"}}).error().param, "lod");
}

TEST(Lod, TheChecksFindAFlippedTriangleAHoleAndAnIntersection) {
  Mesh cube = test::unit_cube();
  EXPECT_EQ(check_closed_manifold(cube), "");
  EXPECT_EQ(check_no_self_intersections(cube), "");
  Mesh flipped = cube;
  std::swap(flipped.triangles[3][1], flipped.triangles[3][2]);
  EXPECT_NE(check_closed_manifold(flipped), "");
  Mesh holed = cube;
  holed.triangles.pop_back();
  EXPECT_NE(check_closed_manifold(holed), "");
  // One corner pushed through the opposite face: still closed and oriented, but it intersects.
  Mesh pierced = cube;
  pierced.positions[6] = {-0.9, -0.9, -0.9};
  EXPECT_NE(check_no_self_intersections(pierced), "");
  // The generated rocks themselves pass.
  EXPECT_EQ(check_no_self_intersections(generate(test::parsed({{"preset", "lumpy"}}))), "");
  EXPECT_EQ(check_no_self_intersections(generate(test::parsed({{"preset", "eroded"}}))), "");
}

}  // namespace
}  // namespace rock
