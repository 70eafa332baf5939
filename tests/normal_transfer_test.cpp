// The high-to-low transfer (rock/normal_transfer.hpp): which rock a bake reads, and that central
// projection finds it at every texel: onto itself it gives the rock's own normals, onto a coarser
// level of it the finer rock's, which differ from the level's own by the detail it cannot hold.
#include "rock/normal_transfer.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "parsed.hpp"
#include "rock/canonical_key.hpp"
#include "rock/export.hpp"
#include "rock/generate.hpp"
#include "rock/normals.hpp"
#include "rock/occlusion.hpp"

namespace rock {
namespace {

// "a=1 b=2" as the pairs of a query, after `first`.
Params rock_of(const char* text, std::vector<RawParam> raw) {
  std::string word;
  for (const char* c = text;; ++c) {
    if (*c == ' ' || *c == 0) {
      const auto eq = word.find('=');
      if (eq != std::string::npos) raw.emplace_back(word.substr(0, eq), word.substr(eq + 1));
      word.clear();
      if (*c == 0) break;
    } else {
      word += *c;
    }
  }
  return test::parsed(raw);
}

TEST(BakeSource, IsTheSameRockAtLevelZeroAsFineAsTheMapCanShow) {
  // At most one triangle per two texels: 1024² → 524,288, so an icosahedron at iterations 7.
  const auto source = [](std::vector<RawParam> raw) -> std::optional<Params> {
    const Params p = test::parsed(std::move(raw));
    const auto s = bake_source(p, generate(p).triangles.size());
    if (s) {
      EXPECT_LE(s->triangles, bake_source_triangles_at_most(p));
    }
    return s ? std::optional<Params>(s->params) : std::nullopt;
  };
  auto s = source({{"iterations", "4"}, {"textures", "1024"}});
  ASSERT_TRUE(s);
  EXPECT_EQ(s->iterations, 7);
  EXPECT_EQ(s->lod, 0);
  s = source({{"iterations", "4"}, {"textures", "256"}});  // 32,768: iterations 5
  ASSERT_TRUE(s);
  EXPECT_EQ(s->iterations, 5);
  s = source({{"iterations", "6"}, {"textures", "2048"}});  // the cap: iterations 8
  ASSERT_TRUE(s);
  EXPECT_EQ(s->iterations, 8);
  // Level 0 with no finer step that fits is its own source; a coarser level reads level 0.
  EXPECT_FALSE(source({{"iterations", "7"}, {"textures", "1024"}}));
  s = source({{"iterations", "7"}, {"textures", "1024"}, {"lod", "2"}});
  ASSERT_TRUE(s);
  EXPECT_EQ(s->iterations, 7);
  EXPECT_EQ(s->lod, 0);
  // Chipping refines its subdivisions, counting the rock's own triangles: eroded's 21,440 at
  // subdivisions 2 are 343,040 at 4 (within 524,288), block's 14,176 are 56,704 at 3 (within
  // 131,072) and 226,816 at 4 (not).
  s = source({{"preset", "eroded"}, {"textures", "1024"}});
  ASSERT_TRUE(s);
  EXPECT_EQ(s->subdivisions, 4);
  s = source({{"preset", "block"}, {"textures", "512"}});
  ASSERT_TRUE(s);
  EXPECT_EQ(s->subdivisions, 3);
  EXPECT_FALSE(source({{"iterations", "4"}}));  // no maps, no bake
}

// The texel centres inside each of the atlas's triangles, with their barycentric places: what the
// transfer visits, computed here on its own.
template <typename Visit>
void each_texel(const Mesh& mesh, const UvAtlas& atlas, Visit visit) {
  const int n = atlas.texture_size;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    double x[3], y[3];
    for (int i = 0; i < 3; ++i) {
      x[i] = atlas.corner_uv[3 * t + i][0] * n;
      y[i] = atlas.corner_uv[3 * t + i][1] * n;
    }
    const double area = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]);
    for (int py = 0; py < n; ++py)
      for (int px = 0; px < n; ++px) {
        const double cx = px + 0.5, cy = py + 0.5;
        if (cx < std::min({x[0], x[1], x[2]}) - 1 || cx > std::max({x[0], x[1], x[2]}) + 1 ||
            cy < std::min({y[0], y[1], y[2]}) - 1 || cy > std::max({y[0], y[1], y[2]}) + 1)
          continue;
        const double b1 = ((cx - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (cy - y[0])) / area;
        const double b2 = ((x[1] - x[0]) * (cy - y[0]) - (cx - x[0]) * (y[1] - y[0])) / area;
        const double b[3] = {1 - b1 - b2, b1, b2};
        if (b[0] > 1e-3 && b[1] > 1e-3 && b[2] > 1e-3) visit(t, std::size_t(py) * n + px, b);
      }
  }
}

Vec3 texel_normal(const TexelNormals& normals, std::size_t texel) {
  const std::int16_t* n = &normals.normal[4 * texel];
  return Vec3{n[0] / 32767.0, n[1] / 32767.0, n[2] / 32767.0};
}

TEST(NormalTransfer, OfARockOntoItselfIsItsOwnShadingNormals) {
  for (const char* rock : {"iterations=4 seed=3", "preset=talus iterations=4 seed=5", "preset=block seed=2"}) {
    SCOPED_TRACE(rock);
    const Params p = rock_of(rock, {{"textures", "256"}});
    const Mesh mesh = generate(p);
    const UvAtlas atlas = *prepare_rock(mesh, p).atlas;
    const TexelNormals normals = transfer_normals(mesh, atlas, mesh);
    EXPECT_EQ(normals.missed, 0u);
    const CreasedVertices split = split_at_creases(mesh);
    std::size_t texels = 0;
    double worst = 1;
    each_texel(mesh, atlas, [&](std::size_t t, std::size_t texel, const double* b) {
      Vec3 own{};
      for (int i = 0; i < 3; ++i) own = own + split.normals[split.corner_vertex[3 * t + i]] * b[i];
      worst = std::min(worst, dot(normalize(own), normalize(texel_normal(normals, texel))));
      ++texels;
    });
    EXPECT_GT(texels, 10000u);
    EXPECT_GT(worst, 0.99999);  // float rounding only
  }
}

// Each texel carries the source's occlusion there (w = ½ + ½ · occlusion): transferred onto
// itself, a rock's own vertex occlusion, interpolated.
TEST(NormalTransfer, OfARockOntoItselfCarriesItsOwnOcclusion) {
  const Params p = rock_of("preset=talus iterations=4 seed=5", {{"textures", "256"}});
  const Mesh mesh = generate(p);
  const UvAtlas atlas = *prepare_rock(mesh, p).atlas;
  const TexelNormals normals = transfer_normals(mesh, atlas, mesh);
  const std::vector<float> own = vertex_occlusion(mesh);
  double worst = 0, enclosed = 0;
  std::size_t texels = 0;
  each_texel(mesh, atlas, [&](std::size_t t, std::size_t texel, const double* b) {
    double expected = 0;
    for (int i = 0; i < 3; ++i) expected += own[mesh.triangles[t][i]] * b[i];
    worst = std::max(worst, std::abs(normals.normal[4 * texel + 3] / 32767.0 * 2 - 1 - expected));
    enclosed += 1 - expected;
    ++texels;
  });
  ASSERT_GT(texels, 10000u);
  EXPECT_GT(enclosed / texels, 0.005);  // the talus has crevices: there is occlusion to carry
  EXPECT_LT(worst, 1e-3);               // 16-bit rounding and float occlusion only
}

// A coarser level (or the same rock at fewer steps) gets the finer rock's normals at every texel:
// close to its own (it is the same surface, seen finer) but not equal (the detail it cannot hold).
TEST(NormalTransfer, OfTheFinerRockOntoACoarserLevelCarriesTheDetailItCannotHold) {
  for (const char* rock :
       {"preset=boulder iterations=4 seed=1", "preset=boulder iterations=5 lod=2 seed=2",
        "preset=talus iterations=4 seed=7", "preset=eroded lod=1 seed=4", "preset=shard lod=2 seed=9"}) {
    SCOPED_TRACE(rock);
    const Params p = rock_of(rock, {{"textures", "512"}});
    const Mesh mesh = generate(p);
    const auto s = bake_source(p, mesh.triangles.size());
    ASSERT_TRUE(s);
    const Mesh source = generate(s->params);
    if (p.method == Method::chip && p.lod % 2 == 1)  // level 0's count from an odd level: about
      EXPECT_NEAR(double(s->triangles) / double(source.triangles.size()), 1, 0.05);
    else
      EXPECT_EQ(source.triangles.size(), s->triangles);
    ASSERT_GT(source.triangles.size(), 3 * mesh.triangles.size() / 2);
    const UvAtlas atlas = *prepare_rock(mesh, p).atlas;
    const TexelNormals normals = transfer_normals(mesh, atlas, source);
    EXPECT_EQ(normals.missed, 0u);
    EXPECT_LT(normals.source_edge, 0.75 * mean_edge(mesh));  // a half step at least
    const CreasedVertices split = split_at_creases(mesh);
    double sum = 0;
    std::size_t texels = 0, found = 0;
    each_texel(mesh, atlas, [&](std::size_t t, std::size_t texel, const double* b) {
      Vec3 own{};
      for (int i = 0; i < 3; ++i) own = own + split.normals[split.corner_vertex[3 * t + i]] * b[i];
      const Vec3 fine = texel_normal(normals, texel);
      found += std::abs(length(fine) - 1) < 1e-4;  // a unit normal in 16 bits
      sum += 1 - dot(normalize(own), normalize(fine));
      ++texels;
    });
    EXPECT_EQ(found, texels);
    // 1 − cos θ averaged: θ of about 3° … 35° (1 − cos θ ≈ θ²/2).
    const double mean = sum / static_cast<double>(texels);
    EXPECT_GT(mean, 0.0015);
    EXPECT_LT(mean, 0.2);
  }
}

// Every preset, simplified levels and hierarchy levels, rough and odd base solids: every texel
// the atlas covers finds the finer rock along its ray (both are star-shaped about the origin).
TEST(NormalTransfer, FindsTheSourceAtEveryTexelOfEveryRock) {
  std::vector<std::string> rocks;
  for (const auto& preset : presets())
    for (const char* lod : {"0", "1", "3"}) rocks.push_back("preset=" + std::string(preset.name) + " lod=" + lod);
  rocks.push_back("base=tetra iterations=3 growth=0,2 roughness=0.25");
  rocks.push_back("base=cube iterations=2 lod=1");
  rocks.push_back("method=chip subdivisions=0 lod=2 chips=8 rounds=3");
  for (const std::string& rock : rocks) {
    SCOPED_TRACE(rock);
    const Params p = rock_of(rock.c_str(), {{"textures", "512"}, {"seed", "11"}});
    const Mesh mesh = generate(p);
    const auto s = bake_source(p, mesh.triangles.size());
    if (!s) continue;
    const TexelNormals normals = transfer_normals(mesh, *prepare_rock(mesh, p).atlas, generate(s->params));
    EXPECT_EQ(normals.missed, 0u);
  }
}

}  // namespace
}  // namespace rock
