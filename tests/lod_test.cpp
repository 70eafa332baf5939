// Levels of detail (rock/lod.hpp): the counts, the invariants of every level, the errors.
#include "rock/lod.hpp"

#include <gtest/gtest.h>

#include <set>

#include "mesh_check.hpp"
#include "parsed.hpp"
#include "rock/canonical_key.hpp"
#include "rock/export.hpp"
#include "rock/generate.hpp"
#include "rock/vertex_buffer.hpp"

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
  EXPECT_GE(reached * 10, levels * 9);                  // and of the chipped ones': their presets subdivide twice
}

// A chipped rock of subdivisions ≥ 2 is its own hierarchy too: level 4 is its polytope's own
// tessellation (the rock at subdivisions − 2), its planar faces in few triangles, and level 2
// the rock one subdivision coarser.
TEST(Lod, ChippedLevelsAreTheTessellationsCoarserSubdivisions) {
  for (const char* preset : {"block", "slab", "eroded", "shard"})
    for (int seed = 0; seed < 3; ++seed) {
      SCOPED_TRACE(testing::Message() << preset << " seed " << seed);
      const Params p = test::parsed({{"preset", preset}, {"seed", std::to_string(seed)}});
      ASSERT_EQ(p.subdivisions, 2);
      ASSERT_TRUE(levels_from_hierarchy(p));
      const auto chain = rock_lods(generate(p), p, kMaxLod);
      Params once = p, none = p;
      once.subdivisions = 1;
      none.subdivisions = 0;
      EXPECT_EQ(chain[2].mesh.triangles.size(), generate(once).triangles.size());
      EXPECT_EQ(chain[4].mesh.triangles.size(), generate(none).triangles.size());
      EXPECT_EQ(chain[4].mesh.triangles.size() * 16, chain[0].mesh.triangles.size());
    }
}

// A textured rock's levels (lods=true with textures) are simplified over its textured vertex
// buffer: every level keeps level 0's vertices as they are (position, normal, UV, tangent), no
// triangle spans two charts (its corners' UVs lie in one chart's rectangle), the rock with its
// seams closed keeps every invariant of an untextured level, and most inflated rocks' levels
// halve: fewer than without textures (19 of 24 against 67 of 72), since meshoptimizer 0.18 at
// times collapses one side of a seam only, which the checks refuse, and the level repeats.
TEST(Lod, TexturedLevelsShareLevelZerosAtlasAndNeverCrossASeam) {
  std::size_t levels = 0, reached = 0, triangles = 0, folded = 0;
  for (const char* preset : {"boulder", "lumpy", "block", "eroded"})
    for (int seed = 0; seed < 3; ++seed) {
      SCOPED_TRACE(testing::Message() << preset << " seed " << seed);
      const Params p = test::parsed({{"preset", preset},
                                     {"seed", std::to_string(seed)},
                                     {"iterations", "5"},
                                     {"textures", "512"},
                                     {"lods", "true"}});
      const Mesh full = generate(p);
      const PreparedRock rock = prepare_rock(full, p);
      ASSERT_TRUE(rock.atlas);
      ASSERT_EQ(rock.info.lods.size(), static_cast<std::size_t>(kMaxLod));
      const VertexBuffer& vb0 = rock.vb;
      // Each level-0 vertex as its attribute tuple, to find the level's vertices among them.
      std::set<std::vector<float>> level0;
      auto tuple = [](const VertexBuffer& vb, std::size_t v) {
        std::vector<float> t(&vb.positions[3 * v], &vb.positions[3 * v] + 3);
        t.insert(t.end(), &vb.normals[3 * v], &vb.normals[3 * v] + 3);
        t.insert(t.end(), &vb.uvs[2 * v], &vb.uvs[2 * v] + 2);
        t.insert(t.end(), &vb.tangents[4 * v], &vb.tangents[4 * v] + 4);
        return t;
      };
      for (std::size_t v = 0; v < vb0.vertex_count(); ++v) level0.insert(tuple(vb0, v));
      auto chart_of = [&](const float* uv) {
        const int size = rock.atlas->texture_size;
        for (std::size_t c = 0; c < rock.atlas->charts.size(); ++c) {
          const auto& r = rock.atlas->charts[c].texels;
          if (uv[0] * size >= r[0] && uv[0] * size <= r[0] + r[2] && uv[1] * size >= r[1] &&
              uv[1] * size <= r[1] + r[3])
            return static_cast<int>(c);
        }
        return -1;
      };
      std::size_t previous = vb0.indices.size() / 3;
      for (int n = 1; n <= kMaxLod; ++n) {
        const VertexBuffer& lod = rock.info.lods[static_cast<std::size_t>(n - 1)];
        for (std::size_t v = 0; v < lod.vertex_count(); ++v)
          ASSERT_TRUE(level0.count(tuple(lod, v))) << "level " << n << " made a vertex of its own";
        for (std::size_t i = 0; i < lod.indices.size(); i += 3) {
          const float* uv[3] = {&lod.uvs[2 * lod.indices[i]], &lod.uvs[2 * lod.indices[i + 1]],
                                &lod.uvs[2 * lod.indices[i + 2]]};
          const int chart = chart_of(uv[0]);
          ASSERT_GE(chart, 0);
          ASSERT_EQ(chart_of(uv[1]), chart) << "level " << n << " triangle " << i / 3 << " spans two charts";
          ASSERT_EQ(chart_of(uv[2]), chart) << "level " << n << " triangle " << i / 3 << " spans two charts";
          // Counted, not required: a collapse may tilt a triangle past its chart's direction.
          const double area = (double(uv[1][0]) - uv[0][0]) * (double(uv[2][1]) - uv[0][1]) -
                              (double(uv[2][0]) - uv[0][0]) * (double(uv[1][1]) - uv[0][1]);
          folded += area >= 0;  // glTF's v runs down the image: a front face is clockwise in (u, v)
          ++triangles;
        }
        // With the seams closed, the level is a rock like any untextured level.
        Mesh closed;
        closed.positions = full.positions;
        for (std::size_t i = 0; i < lod.indices.size(); i += 3)
          closed.triangles.push_back(
              {lod.source[lod.indices[i]], lod.source[lod.indices[i + 1]], lod.source[lod.indices[i + 2]]});
        EXPECT_EQ(check_closed_manifold(closed), "") << "level " << n;
        EXPECT_EQ(check_no_self_intersections(closed), "") << "level " << n;
        const std::size_t count = lod.indices.size() / 3;
        EXPECT_LE(count, previous) << "level " << n;
        previous = count;
        if (p.method == Method::inflate) {
          const double share = double(count) / double(vb0.indices.size() / 3);
          reached += share <= 1.1 / (1 << n) && share >= 0.9 / (1 << n);
          ++levels;
        }
      }
    }
  std::printf("textured inflated levels at ½ⁿ ± 10 %%: %zu of %zu; UV-folded triangles %zu of %zu\n", reached, levels,
              folded, triangles);
  EXPECT_GE(reached * 3, levels * 2);
  EXPECT_LE(folded * 100, triangles);  // at most 1 % drawn with a mirrored texture
}

// An inflated rock one step deeper than the shared topologies takes its levels from theirs:
// the same levels, bit for bit, as the chain made from its own triangles, for every base, with
// and without creases, and for fewer levels.
TEST(Lod, ADeepRocksLevelsFromTheSharedTopologiesAreItsOwn) {
  for (const char* base : {"tetra", "octa", "icosa", "cube"})
    for (const char* crease : {"180", "40"}) {
      SCOPED_TRACE(testing::Message() << base << " crease " << crease);
      const Params p = test::parsed({{"base", base},
                                     {"iterations", std::to_string(kSharedChainIterations + 1)},
                                     {"crease", crease},
                                     {"relief", "0.02"},
                                     {"seed", "3"}});
      const Mesh full = generate(p);
      const double degrees = std::stod(crease);
      for (int levels : {kMaxLod, 1, 3}) {
        const auto shared = inflated_levels(full, p.base, p.iterations, levels, degrees);
        const auto own = hierarchy_levels_of(full, levels, degrees);
        ASSERT_EQ(shared.size(), own.size());
        for (std::size_t n = 0; n < own.size(); ++n) {
          EXPECT_EQ(shared[n].mesh.positions, own[n].mesh.positions) << "level " << n + 1;
          EXPECT_EQ(shared[n].mesh.triangles, own[n].mesh.triangles) << "level " << n + 1;
          EXPECT_EQ(shared[n].mesh.creases, own[n].mesh.creases) << "level " << n + 1;
          EXPECT_EQ(shared[n].error, own[n].error) << "level " << n + 1;
        }
      }
    }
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

// On a rock of 20,480 triangles (thousands of grid cells), any one vertex pulled through the rock
// to just beyond its antipode makes its fan cross the far side, whichever cells that spans.
TEST(Lod, TheIntersectionCheckFindsOneVertexPulledThroughARock) {
  const Mesh rock = generate(test::parsed({{"seed", "3"}, {"iterations", "5"}}));
  ASSERT_EQ(check_no_self_intersections(rock), "");
  Vec3 centre{};
  for (const Vec3& p : rock.positions) centre = centre + p * (1.0 / static_cast<double>(rock.positions.size()));
  for (std::uint32_t v : {0u, 17u, 4321u, 10241u}) {
    Mesh pulled = rock;
    pulled.positions[v] = centre + (centre - rock.positions[v]) * 1.5;
    EXPECT_NE(check_no_self_intersections(pulled), "") << "vertex " << v;
  }
}

}  // namespace
}  // namespace rock
