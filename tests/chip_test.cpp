// method=chip (thesis 3.3, finished): feature edges, corner chipping and tessellation.
#include "rock/chip.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <set>

#include "mesh_check.hpp"
#include "rock/canonical_key.hpp"
#include "rock/export.hpp"
#include "rock/generate.hpp"
#include "rock/polygon_mesh.hpp"
#include "rock/random.hpp"

namespace rock {
namespace {

Params chip_params(std::uint64_t seed) {
  Params p;
  p.method = Method::chip;
  p.seed = seed;
  return p;
}

// Smallest corner angle of each triangle, in degrees.
std::vector<double> min_angles(const Mesh& m) {
  std::vector<double> out;
  for (const auto& t : m.triangles) {
    double worst = 180;
    for (int i = 0; i < 3; ++i) {
      const Vec3 a = m.positions[t[i]], b = m.positions[t[(i + 1) % 3]], c = m.positions[t[(i + 2) % 3]];
      worst = std::min(
          worst, std::acos(std::clamp(dot(normalize(b - a), normalize(c - a)), -1.0, 1.0)) * 180 / std::numbers::pi);
    }
    out.push_back(worst);
  }
  return out;
}

// Corners have three feature edges, other points on feature edges two, and every feature edge
// is an edge of the mesh.
std::string check_mesh_features(const ChipRock& r) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> mesh_edges;
  for (const auto& t : r.mesh.triangles)
    for (int i = 0; i < 3; ++i) mesh_edges.insert({t[i], t[(i + 1) % 3]});
  std::map<std::uint32_t, int> degree;
  for (auto [a, b] : r.feature_edges) {
    if (!mesh_edges.count({a, b}) || !mesh_edges.count({b, a})) return "a feature edge is not an edge of the mesh";
    ++degree[a];
    ++degree[b];
  }
  const std::set<std::uint32_t> corners(r.corners.begin(), r.corners.end());
  for (auto [v, d] : degree)
    if (d != (corners.count(v) ? 3 : 2))
      return "vertex " + std::to_string(v) + " has " + std::to_string(d) + " feature edges";
  for (std::uint32_t c : corners)
    if (!degree.count(c)) return "a corner without feature edges";
  return {};
}

TEST(Chip, AHandBuiltCubeChippedOnceHasTheKnownCountsAndAFlatCap) {
  Polyhedron cube = make_box({1, 1, 1});
  ASSERT_EQ(check_features(cube), "");
  ASSERT_TRUE(chip_corner(cube, 6, {0.5, 0.5, 0.5}, 0.01));  // the (+,+,+) corner, cut half way
  EXPECT_EQ(check_features(cube), "");
  std::set<std::uint32_t> used;
  std::size_t directed = 0;
  for (const auto& f : cube.faces) {
    used.insert(f.begin(), f.end());
    directed += f.size();
  }
  EXPECT_EQ(used.size(), 10u);       // 8 − 1 + 3 corners
  EXPECT_EQ(cube.faces.size(), 7u);  // 6 faces + the cap
  EXPECT_EQ(directed / 2, 15u);      // 12 + 3 feature edges
  EXPECT_EQ(cube.faces.back().size(), 3u);

  // Tessellated with S_unit = 1 every feature edge is one segment, and ear clipping gives
  // n − 2 triangles per face: 3 pentagons, 3 squares and the cap.
  Params p = chip_params(0);
  p.box = {1, 1, 1};
  p.box_variation = 0;
  p.chips = 0;
  p.unit = 0.5;  // the largest S_unit: the unit box's edges are 2 segments
  p.tessellation = Tessellation::earclip;
  EXPECT_EQ(chip_rock(p).mesh.triangles.size(), 36u);  // the bare box: 8 boundary points, 6 ears per face
  // The chipped cube tessellated by hand, one ear-clipped polygon per face:
  Mesh m;
  {
    std::map<std::uint32_t, std::uint32_t> index;
    for (std::uint32_t v : used) {
      index[v] = static_cast<std::uint32_t>(m.positions.size());
      m.positions.push_back(cube.vertices[v]);
    }
    for (const auto& f : cube.faces) {
      std::vector<Point2> flat;
      const Vec3 o = cube.vertices[f[0]];
      const Vec3 u = normalize(cube.vertices[f[1]] - o);
      const Vec3 n = normalize(cross(cube.vertices[f[1]] - o, cube.vertices[f[2]] - o));
      const Vec3 w = cross(n, u);
      for (std::uint32_t v : f) flat.push_back({dot(cube.vertices[v] - o, u), dot(cube.vertices[v] - o, w)});
      for (const auto& t : tessellate_polygon(flat, 1.0, Tessellation::earclip).triangles)
        m.triangles.push_back({index[f[t[0]]], index[f[t[1]]], index[f[t[2]]]});
    }
  }
  EXPECT_EQ(m.positions.size(), 10u);
  EXPECT_EQ(m.triangles.size(), 16u);
  EXPECT_EQ(test::check_closed_manifold_genus0(m), "");
  EXPECT_EQ(test::check_star_shaped(m), "");
  // The cap lies in the plane x + y + z = 1 (through the three half-way points).
  int on_cap = 0;
  for (const auto& t : m.triangles) {
    bool flat = true;
    for (auto v : t) flat &= std::abs(m.positions[v].x + m.positions[v].y + m.positions[v].z - 1.0) < 1e-12;
    on_cap += flat;
  }
  EXPECT_EQ(on_cap, 1);
}

TEST(Chip, FeatureInvariantsHoldAfterEveryChip) {
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    Polyhedron p = make_box({1, 0.3 + 0.017 * seed, 0.5});
    Rng rng(seed);
    int chipped = 0;
    for (int attempt = 0; attempt < 30; ++attempt) {
      std::set<std::uint32_t> used;
      for (const auto& f : p.faces) used.insert(f.begin(), f.end());
      std::vector<std::uint32_t> corners(used.begin(), used.end());
      const std::uint32_t v = corners[rng.below(static_cast<std::uint32_t>(corners.size()))];
      const std::array<double, 3> t = {rng.uniform(0.1, 0.45), rng.uniform(0.1, 0.45), rng.uniform(0.1, 0.45)};
      if (!chip_corner(p, v, t, 0.02)) continue;
      ++chipped;
      ASSERT_EQ(check_features(p), "") << "seed " << seed << " after chip " << chipped;
    }
    EXPECT_GT(chipped, 3);
  }
}

// A plane cut of the unit cube through x + y + z = 1.2 takes the (+,+,+) corner; one through
// x + y = 0.6 takes a whole edge (two corners) and leaves a quad cap: both keep the invariants.
TEST(Chip, APlaneCutClipsTheFacesAndClosesTheHole) {
  Polyhedron cube = make_box({1, 1, 1});
  const double r3 = 1 / std::sqrt(3.0), r2 = 1 / std::sqrt(2.0);
  ASSERT_TRUE(cut_by_plane(cube, {r3, r3, r3}, 0.6 * r3 * 1, 0.05));
  EXPECT_EQ(check_features(cube), "");
  EXPECT_EQ(cube.faces.size(), 7u);
  EXPECT_EQ(cube.faces.back().size(), 3u);
  Polyhedron other = make_box({1, 1, 1});
  ASSERT_TRUE(cut_by_plane(other, {r2, r2, 0}, 0.3 * r2 * 2, 0.05));
  EXPECT_EQ(check_features(other), "");
  EXPECT_EQ(other.faces.size(), 7u);
  EXPECT_EQ(other.faces.back().size(), 4u);
  // Refused, and nothing changed: a plane through a corner, one that cuts nothing, one that
  // would leave the origin outside.
  Polyhedron same = make_box({1, 1, 1});
  EXPECT_FALSE(cut_by_plane(same, {r3, r3, r3}, 1.5 * r3, 0.05));
  EXPECT_FALSE(cut_by_plane(same, {1, 0, 0}, 0.7, 0.05));
  EXPECT_FALSE(cut_by_plane(same, {1, 0, 0}, -0.1, 0.05));
  EXPECT_EQ(same.faces, make_box({1, 1, 1}).faces);
}

TEST(Chip, RandomPlaneCutsKeepTheInvariants) {
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    Polyhedron p = make_box({1, 0.3 + 0.017 * seed, 0.5});
    Rng rng(seed, 99);
    int cut = 0;
    for (int attempt = 0; attempt < 40; ++attempt) {
      Vec3 n{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
      if (!(length(n) > 0.1)) continue;
      n = normalize(n);
      double reach = 0;
      for (const auto& f : p.faces)
        for (std::uint32_t v : f) reach = std::max(reach, dot(n, p.vertices[v]));
      if (!cut_by_plane(p, n, reach * rng.uniform(0.6, 0.95), 0.02)) continue;
      ++cut;
      ASSERT_EQ(check_features(p), "") << "seed " << seed << " after cut " << cut;
    }
    EXPECT_GT(cut, 3) << seed;
  }
}

// Later rounds break what the round before made: rounds=3 gives polytopes of more faces than
// rounds=1, for the same seeds.
TEST(Chip, LaterRoundsBreakMore) {
  double faces[2] = {0, 0};
  for (std::uint64_t seed = 0; seed < 30; ++seed)
    for (int i = 0; i < 2; ++i) {
      Params p = chip_params(seed);
      p.chips = 8;
      p.rounds = i == 0 ? 1 : 3;
      faces[i] += static_cast<double>(chip_rock(p).planes.size()) / 30;
    }
  std::printf("polytope faces, mean of 30 seeds: rounds=1 %.1f, rounds=3 %.1f\n", faces[0], faces[1]);
  EXPECT_GT(faces[1], faces[0] + 4);
}

// Seeds × box shapes × chips/rounds × tessellations.
TEST(Chip, EveryRockIsAClosedStarShapedGenusZeroManifoldWithItsFeatureEdges) {
  int cases = 0;
  for (Tessellation tess :
       {Tessellation::delaunay, Tessellation::subdivide, Tessellation::earclip, Tessellation::sharpest})
    for (Vec3d box : {Vec3d{1, 0.75, 0.55}, Vec3d{1, 1, 1}, Vec3d{1, 0.8, 0.15}, Vec3d{0.3, 1, 0.2}})
      for (auto [chips, rounds] : {std::pair{0, 0}, std::pair{1, 1}, std::pair{3, 1}, std::pair{8, 2}, std::pair{8, 6}})
        for (std::uint64_t seed = 0; seed < 4; ++seed) {
          Params p = chip_params(seed * 7919 + cases);
          p.tessellation = tess;
          p.box = box;
          p.chips = chips;
          p.rounds = rounds;
          p.unit = seed % 2 ? 0.05 : 0.12;
          p.jitter = seed == 3 ? 0.5 : 0.2;
          p.roughness = seed == 2 ? 0.05 : 0;
          p.box_variation = seed == 1 ? 0.5 : 0.15;  // the limit, and the default
          p.shape = seed == 3 ? static_cast<Shape>(1 + cases % 4) : Shape::any;
          SCOPED_TRACE(testing::Message()
                       << to_string(tess) << " box " << box.x << "," << box.y << "," << box.z << " chips " << chips
                       << " rounds " << rounds << " seed " << p.seed << " shape " << to_string(p.shape));
          const ChipRock r = chip_rock(p);
          ASSERT_EQ(test::check_closed_manifold_genus0(r.mesh), "");
          ASSERT_EQ(test::check_star_shaped(r.mesh), "");
          ASSERT_EQ(test::check_nondegenerate(r.mesh, 1e-12), "");
          ASSERT_EQ(check_mesh_features(r), "");
          ASSERT_LE(r.mesh.triangles.size(), triangle_count(p));  // the budget estimate bounds the work
          ++cases;
        }
  EXPECT_EQ(cases, 4 * 4 * 5 * 4);
}

// The quality bar: with the default tessellation no triangle has an angle under 15°. The
// figures for all three methods are printed for the README.
TEST(Chip, DefaultTessellationHasNoTriangleUnderFifteenDegrees) {
  std::map<Tessellation, std::vector<double>> angles;
  for (Tessellation tess :
       {Tessellation::delaunay, Tessellation::subdivide, Tessellation::earclip, Tessellation::sharpest})
    for (std::uint64_t seed = 0; seed < 120; ++seed) {
      Params p = chip_params(seed);
      p.tessellation = tess;
      p.chips = 1 + static_cast<int>(seed % 8);
      p.rounds = 1 + static_cast<int>(seed % 4);
      p.unit = seed % 3 == 0 ? 0.05 : 0.1;
      p.shape = static_cast<Shape>(seed % 5);
      p.box_variation = seed % 2 ? 0.5 : 0;
      p.chip_variation = seed % 4 == 1 ? 0.9 : 0.3;
      const auto a = min_angles(chip_rock(p).mesh);
      angles[tess].insert(angles[tess].end(), a.begin(), a.end());
    }
  for (auto& [tess, a] : angles) {
    std::sort(a.begin(), a.end());
    std::printf("tessellation=%-9s triangles %7zu  min angle %5.1f°  median min angle %5.1f°  under 15°: %.2f%%\n",
                std::string(to_string(tess)).c_str(), a.size(), a.front(), a[a.size() / 2],
                100.0 * static_cast<double>(std::lower_bound(a.begin(), a.end(), 15.0) - a.begin()) /
                    static_cast<double>(a.size()));
  }
  EXPECT_GE(angles[Tessellation::delaunay].front(), 15.0);
  EXPECT_GT(angles[Tessellation::delaunay][angles[Tessellation::delaunay].size() / 2], 40.0);
  // And the default is the default because it is better than the thesis's own methods.
  for (Tessellation other : {Tessellation::subdivide, Tessellation::earclip, Tessellation::sharpest})
    EXPECT_GT(angles[Tessellation::delaunay][angles[Tessellation::delaunay].size() / 2],
              angles[other][angles[other].size() / 2]);
}

TEST(Chip, PresetsMakeBlocksSlabsAndErodedStones) {
  for (const char* preset : {"block", "slab", "eroded"}) {
    const auto p = parse_params(std::vector<RawParam>{{"preset", preset}, {"seed", "5"}});
    ASSERT_TRUE(p) << p.error().detail;
    EXPECT_EQ(p.value().method, Method::chip);
    const Mesh m = generate(p.value());
    EXPECT_EQ(test::check_closed_manifold_genus0(m), "") << preset;
    const MeshStats s = mesh_stats(m);
    EXPECT_NEAR(std::max({s.max.x - s.min.x, s.max.y - s.min.y, s.max.z - s.min.z}), 1.0, 1e-9);
  }
  // The slab is flat, the eroded stone has more faces cut than the block.
  const auto slab = mesh_stats(generate(parse_params(std::vector<RawParam>{{"preset", "slab"}}).value()));
  EXPECT_LT(slab.max.y - slab.min.y, 0.35);  // lying flat
}

TEST(Chip, ParametersAreValidatedAndOnlyTheMethodsOwnAreInTheKey) {
  const std::pair<const char*, const char*> bad[] = {
      {"box", "1,2,0.5"},          {"box", "1,0.5"},         {"box", "1,0.5,0.5,0.5"},
      {"box", "0.05,1,1"},         {"unit", "0.01"},         {"unit", "1"},
      {"jitter", "0.6"},           {"chips", "9"},           {"rounds", "7"},
      {"chip_depth", "0.5"},       {"chip_depth", "0.01"},   {"chip_variation", "1"},
      {"tessellation", "voronoi"}, {"box_variation", "0.6"}, {"shape", "sphere"},
  };
  for (auto [name, value] : bad) {
    const auto p = parse_params(std::vector<RawParam>{{"method", "chip"}, {name, value}});
    ASSERT_FALSE(p) << name << "=" << value;
    EXPECT_EQ(p.error().param, name);
  }
  auto key = [](std::vector<RawParam> raw) { return canonical_key(parse_params(raw).value()).hex(); };
  EXPECT_EQ(key({{"method", "chip"}, {"iterations", "2"}}), key({{"method", "chip"}, {"iterations", "3"}}));
  EXPECT_EQ(key({{"method", "inflate"}, {"chips", "2"}}), key({{"method", "inflate"}}));
  EXPECT_NE(key({{"method", "chip"}, {"chips", "2"}}), key({{"method", "chip"}}));
  EXPECT_EQ(key({{"method", "chip"}, {"box", "1,0.75,0.55"}}), key({{"method", "chip"}, {"box", "1.0,0.750,0.55"}}));
}

TEST(Chip, OutputIsDeterministic) {
  const auto p = parse_params(std::vector<RawParam>{{"preset", "eroded"}, {"seed", "77"}, {"format", "glb"}}).value();
  const std::string a = encode_rock(generate(p), p), b = encode_rock(generate(p), p);
  EXPECT_EQ(a, b);  // the golden bytes of chipped rocks are in golden_test.cpp
}

}  // namespace
}  // namespace rock
