// The detail stage (rock/detail.hpp) and the hierarchy it keeps: every rock it makes is still a
// closed, outward genus-0 manifold without self-intersections; relief has the roughness
// exponent it is given; levels of detail are the rock's own coarser levels. The relief's noise
// gives the same bits on every instruction set.
#include "rock/detail.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "mesh_check.hpp"
#include "parsed.hpp"
#include "rock/canonical_key.hpp"
#include "rock/chip.hpp"
#include "rock/generate.hpp"
#include "rock/inflate.hpp"
#include "rock/lod.hpp"
#include "rock/octave_noise.hpp"
#include "rock/random.hpp"
#include "rock/ray_batches.hpp"
#include "rock/relief.hpp"

namespace rock {
namespace {

// Both methods at the ends of every detail parameter's range, alone and together.
TEST(Detail, EveryOperationAtEveryStrengthKeepsTheRockAValidSolid) {
  const std::vector<std::vector<RawParam>> details = {
      {{"relief", "0.1"}, {"hurst", "0.5"}},
      {{"relief", "0.1"}, {"hurst", "1"}},
      {{"facets", "1"}},
      {{"cracks", "1"}},
      {{"bedding", "1"}},
      {{"weathering", "1"}, {"facets", "1"}},
      {{"conchoidal", "1"}},
      {{"conchoidal", "1"}, {"weathering", "1"}, {"relief", "0.05"}},
      {{"relief", "0.1"}, {"facets", "1"}, {"cracks", "1"}, {"bedding", "1"}, {"weathering", "1"}, {"hurst", "0.5"}},
  };
  const std::vector<std::vector<RawParam>> rocks = {
      {{"iterations", "4"}},
      {{"base", "tetra"}, {"iterations", "5"}, {"growth", "0,2"}, {"roughness", "0.25"}},
      {{"method", "chip"}, {"subdivisions", "1"}, {"chips", "8"}, {"rounds", "3"}},
      {{"method", "chip"}, {"shape", "blade"}, {"subdivisions", "2"}, {"pose", "standing"}},
  };
  for (const auto& rock : rocks)
    for (const auto& detail : details)
      for (const char* seed : {"1", "2"}) {
        std::vector<RawParam> raw = rock;
        raw.insert(raw.end(), detail.begin(), detail.end());
        raw.emplace_back("seed", seed);
        const Params p = test::parsed(raw);
        SCOPED_TRACE(canonical_key(p).text);
        const Mesh m = generate(p);
        EXPECT_EQ(test::check_closed_manifold_genus0(m), "");
        EXPECT_EQ(check_no_self_intersections(m), "");
        EXPECT_NEAR(longest_extent(m), p.size, 1e-9 * p.size);
      }
}

// Conchoidal fracture scoops the faces of a chipped rock and keeps its edges: every corner of
// the polytope stays on its ray at the same radius (both rocks scaled to size alike), the faces'
// insides move in, never out, and by a visible share. (Facets, relief and roughness off, so the
// scoops alone differ.)
TEST(Detail, ConchoidalFractureScoopsFacesAndKeepsTheEdges) {
  for (const char* seed : {"1", "2", "3"}) {
    const std::vector<RawParam> base{
        {"preset", "shard"}, {"facets", "0"}, {"relief", "0"}, {"roughness", "0"}, {"seed", seed}};
    std::vector<RawParam> with = base;
    with.emplace_back("conchoidal", "1");
    std::vector<RawParam> without = base;
    without.emplace_back("conchoidal", "0");
    const Params plain = test::parsed(without), shell = test::parsed(with);
    const ChipRock rock = chip_rock(plain);
    const Mesh a = generate(plain), b = generate(shell);
    ASSERT_EQ(a.positions.size(), b.positions.size());
    const std::uint32_t first = rock.corners.front();
    const double k = length(b.positions[first]) / length(a.positions[first]);  // scale_to_size's ratio
    for (std::uint32_t c : rock.corners) EXPECT_NEAR(length(b.positions[c]), k * length(a.positions[c]), 1e-9) << c;
    double deepest = 0;
    for (std::size_t v = 0; v < a.positions.size(); ++v) {
      EXPECT_LE(length(b.positions[v]), k * length(a.positions[v]) + 1e-9);
      deepest = std::max(deepest, k * length(a.positions[v]) - length(b.positions[v]));
    }
    EXPECT_GT(deepest, 0.01 * shell.size) << seed;  // a scoop of a centimetre or more on a 1 m shard
  }
}

// The relief measure tells a smooth rock from a rough one, and relief's exponent shows in it:
// relief grows with scale about as 2^hurst per doubling where the mesh holds the octaves.
TEST(Detail, ReliefIsSelfAffineWithTheHurstExponentItIsGiven) {
  constexpr double kScales[] = {0.02, 0.04, 0.08};
  const auto exponents = [&](std::vector<RawParam> raw) {
    raw.emplace_back("iterations", "6");
    raw.emplace_back("seed", "3");
    const std::vector<double> r = relief_at(generate(test::parsed(raw)), kScales);
    return std::vector<double>{std::log2(r[1] / r[0]), std::log2(r[2] / r[1]), r[0]};
  };
  const auto smooth = exponents({});
  const auto rough = exponents({{"relief", "0.02"}, {"hurst", "0.8"}});
  const auto rougher = exponents({{"relief", "0.02"}, {"hurst", "0.6"}});
  std::printf("H 2–4 %%, 4–8 %%: smooth %.2f %.2f; hurst 0.8: %.2f %.2f; hurst 0.6: %.2f %.2f\n", smooth[0], smooth[1],
              rough[0], rough[1], rougher[0], rougher[1]);
  EXPECT_GT(smooth[0], 1.3);
  EXPECT_LT(rough[0], 1.05);
  EXPECT_LT(rougher[0], rough[0]);
  EXPECT_GT(rough[2], 4 * smooth[2]);  // relief at 2 % of the extent
}

TEST(Detail, StandingPutsTheLongestAxisUp) {
  for (const char* seed : {"1", "2", "3"}) {
    const Mesh m = generate(test::parsed({{"preset", "menhir"}, {"seed", seed}}));
    Vec3 lo = m.positions[0], hi = m.positions[0];
    for (const Vec3& q : m.positions) {
      lo = {std::min(lo.x, q.x), std::min(lo.y, q.y), std::min(lo.z, q.z)};
      hi = {std::max(hi.x, q.x), std::max(hi.y, q.y), std::max(hi.z, q.z)};
    }
    EXPECT_GT(hi.y - lo.y, hi.x - lo.x) << seed;
    EXPECT_GT(hi.y - lo.y, hi.z - lo.z) << seed;
  }
}

// Level 2k of an inflated rock's chain is the rock at iterations − k: its triangles are the
// subdivision's, and its vertices are level 0's own, in place.
TEST(Detail, LevelsOfDetailAreTheRocksOwnCoarserLevels) {
  const Params p = test::parsed({{"preset", "boulder"}, {"seed", "8"}, {"iterations", "5"}});
  const Mesh full = generate(p);
  const std::vector<LodLevel> chain = rock_lods(full, p, kMaxLod);
  for (int k = 1; k <= 2; ++k) {
    const Mesh& level = chain[static_cast<std::size_t>(2 * k)].mesh;
    const std::vector<Triangle> expected = inflation_triangles(p.base, p.iterations - k);
    ASSERT_EQ(level.triangles.size(), expected.size());
    for (std::size_t t = 0; t < expected.size(); ++t)
      for (int c = 0; c < 3; ++c)
        ASSERT_EQ(level.positions[level.triangles[t][c]].x, full.positions[expected[t][c]].x) << "level " << 2 * k;
    // The half level between: twice the triangles, but for the few the matching leaves single.
    const std::size_t half = chain[static_cast<std::size_t>(2 * k - 1)].mesh.triangles.size();
    EXPECT_GE(half, 2 * expected.size() * 95 / 100);
    EXPECT_LE(half, 2 * expected.size());
  }
}

// The relief's octaves over arrays of points: every batch width this CPU runs (16, 8 and 4
// lanes) gives each point the bits of the one-point reference, whatever its place in a batch
// (1,013 points: the last batch is partial).
TEST(OctaveNoise, EveryInstructionSetGivesTheReferencesBits) {
  std::vector<NoiseOctave> octaves;
  Rng rng(5, 1);
  for (int o = 0; o < 5; ++o) {
    NoiseOctave q{};
    for (auto& row : q.m)
      for (float& m : row) m = static_cast<float>(rng.uniform(-1, 1) * (4 << o));
    for (float& s : q.shift) s = static_cast<float>(rng.uniform(-20, 20));
    q.amplitude = static_cast<float>(1.0 / (1 << o));
    octaves.push_back(q);
  }
  const OctaveNoise noise(77, octaves);
  std::vector<Vec3> points;
  for (int i = 0; i < 1013; ++i) points.push_back({rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-3, 3)});
  for (const Simd simd : {Simd::best, Simd::avx2, Simd::sse41, Simd::sse2}) {
    const std::vector<float> sums = noise.sum(points, simd);
    ASSERT_EQ(sums.size(), points.size());
    int differ = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const float one = noise.sum_at(points[i]);
      differ += std::memcmp(&sums[i], &one, sizeof one) != 0;
    }
    EXPECT_EQ(differ, 0) << "instruction set " << static_cast<int>(simd);
  }
}

// Gradient noise: 0 at the lattice, continuous, zero-mean, with the RMS the relief divides by.
TEST(OctaveNoise, IsZeroAtTheLatticeContinuousAndHasItsRms) {
  EXPECT_EQ(OctaveNoise::noise(3, 4, -5, 6), 0.0f);
  EXPECT_EQ(OctaveNoise::noise(3, -300, 0, 17), 0.0f);
  Rng rng(11, 2);
  double sum = 0, squares = 0, worst_step = 0;
  constexpr int kPoints = 200000;
  for (int i = 0; i < kPoints; ++i) {
    const auto x = static_cast<float>(rng.uniform(-60, 60)), y = static_cast<float>(rng.uniform(-60, 60)),
               z = static_cast<float>(rng.uniform(-60, 60));
    const double n = OctaveNoise::noise(9, x, y, z);
    sum += n;
    squares += n * n;
    worst_step = std::max(worst_step, std::abs(n - OctaveNoise::noise(9, x + 1e-3f, y, z)));
  }
  EXPECT_LT(std::abs(sum / kPoints), 0.01);
  EXPECT_NEAR(std::sqrt(squares / kPoints), OctaveNoise::kRms, 0.01);
  EXPECT_LT(worst_step, 0.01);  // a thousandth of a cell moves it by less than 1 %
  EXPECT_NE(OctaveNoise::noise(9, 0.5f, 0.25f, 0.75f), OctaveNoise::noise(10, 0.5f, 0.25f, 0.75f));
}

// The ray tests in batches: a point's fields are the same bits at every width and in any company
// (a group of neighbours tests only the sites and planes near it, a scattered one nearly all),
// and the values a plain loop gives.
TEST(RayBatches, APointsFieldsAreTheSameAtEveryWidthAndInAnyOrder) {
  Params p;
  p.seed = 8;
  p.iterations = p.phase1 = 5;
  const std::vector<Vec3> points = generate(p).positions;  // neighbours in a row, as the stage meets them
  Rng rng(8, 3);
  std::vector<Vec3> sites;
  std::vector<Plane> planes;
  for (int i = 0; i < 24; ++i) {
    sites.push_back(random_direction(rng));
    const Vec3 n = random_direction(rng);
    double support = 0;
    for (const Vec3& q : points) support = std::max(support, dot(q, n));
    planes.push_back({n, support * rng.uniform(0.75, 0.95)});  // each takes a cap off
  }
  const RayFields fields = ray_fields(points, sites, planes);
  for (const Simd simd : {Simd::avx2, Simd::sse41, Simd::sse2}) {
    const RayFields narrower = ray_fields(points, sites, planes, simd);
    EXPECT_EQ(narrower.radius, fields.radius) << static_cast<int>(simd);
    EXPECT_EQ(narrower.site_gap, fields.site_gap) << static_cast<int>(simd);
    EXPECT_EQ(narrower.facet_cut, fields.facet_cut) << static_cast<int>(simd);
  }
  std::vector<std::size_t> order(points.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  for (std::size_t i = order.size() - 1; i > 0; --i) std::swap(order[i], order[rng.next_u64() % (i + 1)]);
  std::vector<Vec3> shuffled;
  for (const std::size_t v : order) shuffled.push_back(points[v]);
  const RayFields scattered = ray_fields(shuffled, sites, planes);
  std::size_t cut = 0;
  for (std::size_t i = 0; i < order.size(); ++i) {
    const std::size_t v = order[i];
    ASSERT_EQ(scattered.site_gap[i], fields.site_gap[v]) << v;
    ASSERT_EQ(scattered.facet_cut[i], fields.facet_cut[v]) << v;
    cut += fields.facet_cut[v] < fields.radius[v];
  }
  EXPECT_GT(cut, points.size() / 10);  // the planes do cut
  for (std::size_t v = 0; v < points.size(); ++v) {
    EXPECT_EQ(fields.radius[v], length(points[v]));
    const Vec3 u = points[v] * (1 / fields.radius[v]);
    std::vector<double> d;
    for (const Vec3& s : sites) d.push_back(dot(u, s));
    std::sort(d.rbegin(), d.rend());
    EXPECT_NEAR(fields.site_gap[v], d[0] - d[1], 1e-12);
    double nearest = fields.radius[v];
    for (const Plane& q : planes)
      if (dot(u, q.n) > 1e-9) nearest = std::min(nearest, q.d / dot(u, q.n));
    EXPECT_NEAR(fields.facet_cut[v], nearest, 1e-12 * nearest);
  }
  EXPECT_TRUE(ray_fields(points, {}, {}).site_gap.empty());
  EXPECT_THROW(ray_fields(points, {sites[0]}, {}), std::invalid_argument);
}

// The facet planes' supports: for each direction, the first point of the largest n·p / |p| (as a
// plain loop finds it, at every width), never one at the centre.
TEST(RayBatches, NearestPointsAreAPlainLoopsFirstChoice) {
  Params p;
  p.seed = 11;
  p.iterations = p.phase1 = 3;
  std::vector<Vec3> points = generate(p).positions;
  points.insert(points.begin() + 5, Vec3{0, 0, 0});
  points.push_back(points[17]);        // a tie, later: never chosen over the first
  points.push_back(points[40] * 2.0);  // a tie in direction too
  Rng rng(11, 4);
  std::vector<Vec3> directions;
  for (int i = 0; i < 30; ++i) directions.push_back(random_direction(rng));
  directions.push_back(normalize(points[17]));
  directions.push_back(normalize(points[40]));
  std::vector<std::size_t> expected;
  for (const Vec3& n : directions) {
    double nearest = -2;
    std::size_t at = points.size();
    for (std::size_t v = 0; v < points.size(); ++v) {
      const double r = length(points[v]), c = r > 0 ? dot(points[v], n) / r : -2;
      if (c > nearest) {
        nearest = c;
        at = v;
      }
    }
    expected.push_back(at);
  }
  for (const Simd simd : {Simd::best, Simd::avx2, Simd::sse41, Simd::sse2})
    EXPECT_EQ(nearest_points(points, directions, simd), expected) << static_cast<int>(simd);
  EXPECT_EQ(nearest_points({Vec3{0, 0, 0}}, directions).front(), 1u);  // none away from the centre
}

}  // namespace
}  // namespace rock
