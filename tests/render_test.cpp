// The preview renderer on real EGL (Mesa's llvmpipe where there is no GPU): golden images within
// a stated tolerance, and properties that make an image worth having.
//
// Regenerate the references on purpose with:  ROCK_UPDATE_GOLDEN=1 build/bin/render_tests
#include <gtest/gtest.h>
#include <spng.h>
#include <xxhash.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>

#include "rock/canonical_key.hpp"
#include "rock/export.hpp"
#include "rock/generate.hpp"
#include "rock/normal_transfer.hpp"
#include "rock/occlusion.hpp"
#include "rock/render/gl_context.hpp"
#include "rock/render/mesh_renderer.hpp"
#include "rock/render/png.hpp"
#include "rock/render/texture_bake.hpp"

namespace rock::render {
namespace {

Image decode_png(const std::string& bytes) {
  Image image;
  std::unique_ptr<spng_ctx, decltype(&spng_ctx_free)> ctx(spng_ctx_new(0), spng_ctx_free);
  spng_set_png_buffer(ctx.get(), bytes.data(), bytes.size());
  spng_ihdr ihdr{};
  if (spng_get_ihdr(ctx.get(), &ihdr) != 0) return image;
  std::size_t size = 0;
  spng_decoded_image_size(ctx.get(), SPNG_FMT_RGBA8, &size);
  image.rgba.resize(size);
  if (spng_decode_image(ctx.get(), image.rgba.data(), size, SPNG_FMT_RGBA8, 0) != 0) return {};
  image.width = static_cast<int>(ihdr.width);
  image.height = static_cast<int>(ihdr.height);
  return image;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

class Render : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    std::string error;
    context_ = GlContext::create(&error).release();
    ASSERT_NE(context_, nullptr) << "no headless GL context: " << error;
    renderer_ = MeshRenderer::create(&error).release();
    ASSERT_NE(renderer_, nullptr) << error;
  }
  static void TearDownTestSuite() {
    delete renderer_;
    delete context_;
  }
  // Mesh and preview parameters in one query, as rockd gets them (mix belongs to the mesh).
  static Image draw(std::vector<RawParam> mesh_raw, std::vector<RawParam> preview_raw) {
    mesh_raw.insert(mesh_raw.end(), preview_raw.begin(), preview_raw.end());
    const auto [mesh_only, view] = split_preview_params(mesh_raw);
    const auto p = parse_params(mesh_only);
    EXPECT_TRUE(p) << p.error().detail;
    const auto v = parse_preview_params(view, p.value());
    EXPECT_TRUE(v) << v.error().detail;
    std::string gl_error;
    Image image = renderer_->render(generate(p.value()), v.value(), nullptr, &gl_error);
    EXPECT_EQ(gl_error, "");
    return image;
  }
  static GlContext* context_;
  static MeshRenderer* renderer_;
};
GlContext* Render::context_ = nullptr;
MeshRenderer* Render::renderer_ = nullptr;

// Share of pixels that differ from the top-left (background) pixel.
double coverage(const Image& im) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < im.rgba.size(); i += 4)
    n += std::abs(im.rgba[i] - im.rgba[0]) + std::abs(im.rgba[i + 1] - im.rgba[1]) +
             std::abs(im.rgba[i + 2] - im.rgba[2]) >
         12;
  return double(n) / (im.rgba.size() / 4);
}

// Mean absolute difference of neighbouring pixels inside the rock: texture, not just shading.
double grain(const Image& im) {
  double sum = 0;
  std::size_t n = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 1; x < im.width; ++x) {
      const std::size_t i = (std::size_t(y) * im.width + x) * 4;
      if (std::abs(im.rgba[i] - im.rgba[0]) < 12 || std::abs(im.rgba[i - 4] - im.rgba[0]) < 12) continue;
      sum += std::abs(im.rgba[i] - im.rgba[i - 4]);
      ++n;
    }
  return n ? sum / n : 0;
}

struct Golden {
  const char* name;
  std::vector<RawParam> mesh, preview;
};

TEST_F(Render, MatchesTheGoldenImagesWithinTolerance) {
  const Golden cases[] = {
      // Each material on the preset that wears it, as shader=material draws it by default.
      {"boulder-granite", {{"preset", "boulder"}, {"seed", "1"}}, {{"width", "256"}, {"height", "256"}}},
      {"pebble-basalt", {{"preset", "pebble"}, {"seed", "1"}}, {{"width", "256"}, {"height", "256"}}},
      {"lumpy-sandstone", {{"preset", "lumpy"}, {"seed", "1"}}, {{"width", "256"}, {"height", "256"}}},
      {"block-limestone", {{"preset", "block"}, {"seed", "1"}}, {{"width", "256"}, {"height", "256"}}},
      {"gem-gem", {{"preset", "gem"}, {"seed", "1"}}, {{"width", "256"}, {"height", "256"}}},
      {"slab-sandstone-ground",
       {{"preset", "slab"}, {"seed", "2"}},
       {{"width", "320"}, {"height", "240"}, {"ground", "true"}, {"pitch", "30"}}},
      // The views.
      {"icosa-green-wire",
       {{"seed", "2"}, {"iterations", "3"}},
       {{"width", "256"}, {"height", "256"}, {"shader", "green"}, {"wire", "true"}}},
      {"cube-normals",
       {{"seed", "3"}, {"base", "cube"}},
       {{"width", "192"}, {"height", "256"}, {"shader", "normals"}, {"yaw", "-60"}}},
      {"eroded-green-wire",
       {{"preset", "eroded"}, {"seed", "2"}},
       {{"width", "256"}, {"height", "256"}, {"shader", "green"}, {"wire", "true"}, {"yaw", "120"}}},
      {"chunky-granite-flat",
       {{"preset", "chunky"}, {"seed", "4"}},
       {{"width", "256"}, {"height", "192"}, {"mix", "0"}, {"pitch", "45"}, {"background", "transparent"}}},
  };
  const bool update = std::getenv("ROCK_UPDATE_GOLDEN") != nullptr;
  for (const auto& g : cases) {
    SCOPED_TRACE(g.name);
    const Image image = draw(g.mesh, g.preview);
    const std::string path = std::string(ROCK_GOLDEN_DIR) + "/" + g.name + ".png";
    if (update) {
      std::ofstream(path, std::ios::binary) << encode_png(image);
      continue;
    }
    const Image golden = decode_png(read_file(path));
    ASSERT_EQ(golden.width, image.width) << "missing or different golden image " << path;
    ASSERT_EQ(golden.height, image.height);
    // Tolerance: llvmpipe versions and GPUs rasterise edges and round a little differently, so
    // compare statistics: mean channel difference under 2 levels, and under 1% of pixels off by
    // more than 48 levels in any channel.
    double total = 0;
    std::size_t far_off = 0;
    for (std::size_t i = 0; i < image.rgba.size(); i += 4) {
      int worst = 0;
      for (int c = 0; c < 4; ++c) {
        const int d = std::abs(image.rgba[i + c] - golden.rgba[i + c]);
        total += d;
        worst = std::max(worst, d);
      }
      far_off += worst > 48;
    }
    const double pixels = image.rgba.size() / 4.0;
    EXPECT_LT(total / image.rgba.size(), 2.0);
    EXPECT_LT(far_off / pixels, 0.01);
  }
}

TEST_F(Render, TheRockFillsASensibleShareOfTheFrame) {
  for (const char* base : {"tetra", "octa", "icosa", "cube"}) {
    const double c = coverage(draw({{"seed", "5"}, {"base", base}}, {{"width", "200"}, {"height", "200"}}));
    EXPECT_GT(c, 0.15) << base;
    EXPECT_LT(c, 0.85) << base;
  }
  // The whole rock inside any frame, with a margin: every pixel within 2% of each border is
  // background, for long, flat and round rocks at wide, tall and very wide aspect ratios.
  for (const char* preset : {"boulder", "menhir", "slab", "shard"})
    for (auto [w, h] : {std::pair{320, 240}, std::pair{240, 320}, std::pair{512, 128}, std::pair{100, 400}})
      for (const char* yaw : {"35", "90"}) {
        SCOPED_TRACE(testing::Message() << preset << " " << w << "×" << h << " yaw " << yaw);
        const Image im = draw({{"preset", preset}, {"seed", "6"}},
                              {{"width", std::to_string(w)}, {"height", std::to_string(h)}, {"yaw", yaw}});
        const int mx = std::max(1, w / 50), my = std::max(1, h / 50);
        std::size_t touched = 0;
        for (int y = 0; y < h; ++y)
          for (int x = 0; x < w; ++x) {
            if (x >= mx && x < w - mx && y >= my && y < h - my) continue;
            const std::size_t i = (std::size_t(y) * w + x) * 4;
            touched += im.rgba[i] != im.rgba[0] || im.rgba[i + 1] != im.rgba[1] || im.rgba[i + 2] != im.rgba[2];
          }
        EXPECT_EQ(touched, 0u);
        EXPECT_GT(coverage(im), 0.04);
      }
}

// Mean colour of the rock's pixels (those that differ from the background corner).
std::array<double, 3> mean_rock_colour(const Image& im) {
  std::array<double, 3> sum{};
  std::size_t n = 0;
  for (std::size_t i = 0; i < im.rgba.size(); i += 4) {
    if (std::abs(im.rgba[i] - im.rgba[0]) + std::abs(im.rgba[i + 1] - im.rgba[1]) +
            std::abs(im.rgba[i + 2] - im.rgba[2]) <=
        12)
      continue;
    for (int c = 0; c < 3; ++c) sum[c] += im.rgba[i + c];
    ++n;
  }
  for (double& v : sum) v /= std::max<std::size_t>(n, 1);
  return sum;
}

TEST_F(Render, EveryMaterialHasItsOwnColour) {
  const std::vector<RawParam> rock = {{"seed", "7"}, {"iterations", "4"}};
  std::vector<std::pair<std::string, std::array<double, 3>>> means;
  for (const char* m : {"granite", "basalt", "sandstone", "limestone", "gem"})
    means.emplace_back(m, mean_rock_colour(draw(rock, {{"width", "128"}, {"height", "128"}, {"shader", m}})));
  for (std::size_t i = 0; i < means.size(); ++i)
    for (std::size_t j = 0; j < i; ++j) {
      double d = 0;
      for (int c = 0; c < 3; ++c) d += std::abs(means[i].second[c] - means[j].second[c]);
      EXPECT_GT(d, 15) << means[i].first << " and " << means[j].first << " look alike";
    }
  // shader=material draws the rock's own material: the same image as naming it.
  const Image own =
      draw({{"seed", "7"}, {"iterations", "4"}, {"material", "basalt"}}, {{"width", "64"}, {"height", "64"}});
  const Image named = draw({{"seed", "7"}, {"iterations", "4"}, {"material", "basalt"}},
                           {{"width", "64"}, {"height", "64"}, {"shader", "basalt"}});
  EXPECT_EQ(own.rgba, named.rgba);
}

// Bump mapping makes a smooth mesh read as a rough surface: more local contrast than without.
TEST_F(Render, BumpMappingRaisesLocalContrastOnASmoothMesh) {
  const std::vector<RawParam> smooth = {{"seed", "3"}, {"iterations", "5"}, {"material", "limestone"}};
  const double flat = grain(draw(smooth, {{"width", "256"}, {"height", "256"}, {"bump", "0"}}));
  const double bumped = grain(draw(smooth, {{"width", "256"}, {"height", "256"}, {"bump", "1"}}));
  EXPECT_GT(bumped, 1.15 * flat) << "bump=1 " << bumped << " vs bump=0 " << flat;
}

// The occlusion a server keeps with the mesh gives the very image the renderer computes itself.
TEST_F(Render, CachedOcclusionGivesTheSameImage) {
  const Params p = parse_params(std::vector<RawParam>{{"preset", "lumpy"}, {"seed", "3"}}).value();
  const Mesh mesh = generate(p);
  PreviewParams view = parse_preview_params({}, p).value();
  view.width = view.height = 96;
  const std::vector<float> occlusion = vertex_occlusion(mesh);
  const Image own = renderer_->render(mesh, view);
  const Image given = renderer_->render(mesh, view, nullptr, nullptr, &occlusion);
  EXPECT_EQ(own.rgba, given.rgba);
  const std::vector<float> open(mesh.positions.size(), 1.f);  // and it is used: all open differs
  EXPECT_NE(renderer_->render(mesh, view, nullptr, nullptr, &open).rgba, own.rgba);
}

// ground=true puts a soft shadow under the rock and nothing else: below the rock the image darkens.
TEST_F(Render, GroundAddsAContactShadowUnderTheRock) {
  const std::vector<RawParam> rock = {{"preset", "boulder"}, {"seed", "2"}};
  const Image bare = draw(rock, {{"width", "128"}, {"height", "128"}, {"pitch", "30"}, {"background", "ffffff"}});
  const Image ground =
      draw(rock, {{"width", "128"}, {"height", "128"}, {"pitch", "30"}, {"background", "ffffff"}, {"ground", "true"}});
  std::size_t darker = 0;
  for (std::size_t i = 0; i < bare.rgba.size(); i += 4) darker += ground.rgba[i] + 8 < bare.rgba[i];
  EXPECT_GT(darker, bare.rgba.size() / 4 / 50);
  EXPECT_EQ(ground.rgba[0], 255);  // the corner stays background
}

TEST_F(Render, GraniteHasGrainGreenDoesNotAndWireAddsEdges) {
  const std::vector<RawParam> rock = {{"seed", "7"}, {"iterations", "3"}, {"material", "granite"}};
  const double granite = grain(draw(rock, {{"width", "256"}, {"height", "256"}}));
  const double green = grain(draw(rock, {{"width", "256"}, {"height", "256"}, {"shader", "green"}}));
  EXPECT_GT(granite, 3 * green) << "granite " << granite << " vs green " << green;
  const Image plain = draw(rock, {{"width", "256"}, {"height", "256"}, {"shader", "green"}});
  const Image wired = draw(rock, {{"width", "256"}, {"height", "256"}, {"shader", "green"}, {"wire", "true"}});
  std::size_t bluish = 0, changed = 0;
  for (std::size_t i = 0; i < wired.rgba.size(); i += 4) {
    changed += wired.rgba[i + 2] != plain.rgba[i + 2];
    bluish += wired.rgba[i + 2] > wired.rgba[i + 1] + 20;
  }
  EXPECT_GT(changed, wired.rgba.size() / 4 / 20);  // edges on more than 5% of the frame
  EXPECT_GT(bluish, 500u);
  // `grain` scales the pattern: the same rock at another grain is visibly another image. (Very
  // fine grains blur through the texture's mipmaps instead of aliasing, as in the thesis's
  // fig. 23c, so "finer" does not mean "more contrast".)
  const Image coarse = draw(rock, {{"width", "256"}, {"height", "256"}, {"grain", "1"}});
  const Image fine = draw(rock, {{"width", "256"}, {"height", "256"}, {"grain", "4"}});
  double diff = 0;
  for (std::size_t i = 0; i < fine.rgba.size(); ++i) diff += std::abs(fine.rgba[i] - coarse.rgba[i]);
  EXPECT_GT(diff / fine.rgba.size(), 3.0);
}

TEST_F(Render, PngRoundTripsAndTransparencyIsKept) {
  const Image im =
      draw({{"seed", "8"}, {"iterations", "2"}}, {{"width", "64"}, {"height", "48"}, {"background", "transparent"}});
  const Image back = decode_png(encode_png(im));
  EXPECT_EQ(back.width, 64);
  EXPECT_EQ(back.height, 48);
  EXPECT_EQ(back.rgba, im.rgba);
  EXPECT_EQ(im.rgba[3], 0);  // the corner is background: fully transparent
}

TEST_F(Render, ContextReportsItsPlatform) {
  EXPECT_FALSE(context_->renderer().empty());
  EXPECT_TRUE(context_->platform() == "device" || context_->platform() == "surfaceless" ||
              context_->platform() == "default");
}

}  // namespace
}  // namespace rock::render

namespace rock::render {
namespace {

// The bake (rock/render/texture_bake.hpp): every texel whose centre a UV triangle covers is
// written, the dilation fills all the rest, and the normal map holds unit normals facing out.
TEST_F(Render, BakeCoversEveryTexelOfEveryTriangleAndDilationFillsTheRest) {
  const std::vector<RawParam> raw = {{"seed", "4"}, {"iterations", "4"}, {"textures", "256"}};
  const auto p = parse_params(raw);
  ASSERT_TRUE(p) << p.error().detail;
  const Mesh mesh = generate(p.value());
  const PreparedRock rock = prepare_rock(mesh, p.value());
  ASSERT_TRUE(rock.atlas);
  BakeParams bake;
  bake.size = 256;
  bake.seed = 4;
  BakeTiming timing;
  std::string gl_error;
  const BakedMaps maps = renderer_->bake(mesh, rock.vb, vertex_occlusion(mesh), bake, &timing, &gl_error);
  ASSERT_EQ(gl_error, "");
  const int n = bake.size;
  ASSERT_EQ(maps.covered.size(), std::size_t(n) * n);
  std::size_t inside = 0, missed = 0, covered = 0;
  for (std::uint8_t c : maps.covered) covered += c;
  const auto& uv = rock.atlas->corner_uv;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    double x[3], y[3];
    for (int i = 0; i < 3; ++i) {
      x[i] = uv[3 * t + i][0] * n;
      y[i] = uv[3 * t + i][1] * n;
    }
    for (int py = int(std::min({y[0], y[1], y[2]})); py <= int(std::max({y[0], y[1], y[2]})) && py < n; ++py)
      for (int px = int(std::min({x[0], x[1], x[2]})); px <= int(std::max({x[0], x[1], x[2]})) && px < n; ++px) {
        const double cx = px + 0.5, cy = py + 0.5;
        double e[3];
        for (int i = 0; i < 3; ++i) {
          const int j = (i + 1) % 3;
          e[i] = (x[j] - x[i]) * (cy - y[i]) - (y[j] - y[i]) * (cx - x[i]);
        }
        // Clearly inside (a hundredth of a texel from every edge), whichever the orientation.
        const double len = std::max({std::abs(x[1] - x[0]) + std::abs(y[1] - y[0]), 1e-9});
        const double m = 0.01 * len;
        const bool in = (e[0] > m && e[1] > m && e[2] > m) || (e[0] < -m && e[1] < -m && e[2] < -m);
        if (!in) continue;
        ++inside;
        missed += maps.covered[std::size_t(py) * n + px] == 0;
      }
  }
  EXPECT_GT(inside, std::size_t(n) * n / 3);
  EXPECT_EQ(missed, 0u);
  EXPECT_LT(covered, std::size_t(n) * n);  // the padding is there to be filled
  for (const Image* m : {&maps.base_color, &maps.normal, &maps.orm})
    for (std::size_t i = 3; i < m->rgba.size(); i += 4) ASSERT_EQ(m->rgba[i], 255) << "texel " << i / 4;
  for (std::size_t i = 0; i < maps.normal.rgba.size(); i += 4) {
    const double nx = maps.normal.rgba[i] / 127.5 - 1, ny = maps.normal.rgba[i + 1] / 127.5 - 1,
                 nz = maps.normal.rgba[i + 2] / 127.5 - 1;
    ASSERT_NEAR(nx * nx + ny * ny + nz * nz, 1.0, 0.05);
    ASSERT_GT(nz, 0.5);  // bump detail tilts, never flips
  }
  // Golden figures of the maps: each channel's mean over the covered texels, within 1.5 levels,
  // which hold on a GPU too (TexturedGlbBytesAreGoldenOnLlvmpipe pins llvmpipe's exact bytes);
  // a changed material or bake moves these.
  const double golden[3][3] = {{152.59, 148.14, 143.58}, {127.49, 127.47, 255.00}, {255.00, 216.96, 0.00}};
  const Image* golden_maps[3] = {&maps.base_color, &maps.normal, &maps.orm};
  for (int m = 0; m < 3; ++m) {
    double mean[3] = {0, 0, 0};
    for (std::size_t i = 0; i < maps.covered.size(); ++i)
      if (maps.covered[i])
        for (int c = 0; c < 3; ++c) mean[c] += golden_maps[m]->rgba[4 * i + c];
    for (int c = 0; c < 3; ++c) {
      mean[c] /= static_cast<double>(covered);
      EXPECT_NEAR(mean[c], golden[m][c], 1.5) << "map " << m << " channel " << c;
    }
  }
  // And the bump detail in the normal map: its mean tilt, |x| + |y| in levels (3.69 while the
  // grain's bump was a quarter as high, too little to see).
  double tilt = 0;
  for (std::size_t i = 0; i < maps.covered.size(); ++i)
    if (maps.covered[i])
      tilt += std::abs(maps.normal.rgba[4 * i] - 127.5) + std::abs(maps.normal.rgba[4 * i + 1] - 127.5);
  EXPECT_NEAR(tilt / static_cast<double>(covered), 15.44, 0.5);
  const TextureMaps files = encode_maps(maps, &timing);
  EXPECT_EQ(files.size, n);
  for (const std::string* f : {&files.base_color, &files.normal, &files.orm}) EXPECT_EQ(f->substr(1, 3), "PNG");
}

// The high-to-low bake (rock/normal_transfer.hpp): on a coarser level, the normal map decodes,
// in the frame a viewer builds from the level's NORMAL and TANGENT (three.js: normalize(TBN · n)
// with the interpolated, normalised vectors), to the finer rock's own normal at that texel,
// within the map's 8 bits; without the finer rock it decodes to the level's own normal. (bump = 0:
// the grain and the relief below the source, which the map adds on top, are off.)
TEST_F(Render, NormalMapOfACoarserLevelDecodesToTheFinerRocksNormals) {
  for (const char* lod : {"2", "3"}) {
    SCOPED_TRACE(std::string("lod=") + lod);
    const std::vector<RawParam> raw = {{"preset", "boulder"}, {"seed", "6"}, {"lod", lod}, {"textures", "512"}};
    const auto p = parse_params(raw);
    ASSERT_TRUE(p) << p.error().detail;
    const Mesh mesh = generate(p.value()), source = generate(bake_source(p.value(), mesh.triangles.size())->params);
    const PreparedRock rock = prepare_rock(mesh, p.value());
    auto detail = std::make_shared<const TexelNormals>(transfer_normals(mesh, *rock.atlas, source));
    BakeParams bake = bake_params(p.value());
    bake.bump = 0;
    std::string gl_error;
    const BakedMaps own = renderer_->bake(mesh, rock.vb, vertex_occlusion(mesh), bake, nullptr, &gl_error);
    bake.detail = detail;
    const BakedMaps fine = renderer_->bake(mesh, rock.vb, vertex_occlusion(mesh), bake, nullptr, &gl_error);
    ASSERT_EQ(gl_error, "");
    const int n = bake.size;
    const VertexBuffer& vb = rock.vb;
    const auto at = [&](const std::vector<float>& a, int k, std::uint32_t v) {
      return Vec3{a[k * v], a[k * v + 1], a[k * v + 2]};
    };
    std::size_t texels = 0, close_to_source = 0, close_to_own = 0, own_close_to_own = 0;
    for (std::size_t i = 0; i < vb.indices.size(); i += 3) {
      const std::uint32_t c[3] = {vb.indices[i], vb.indices[i + 1], vb.indices[i + 2]};
      double x[3], y[3];
      for (int k = 0; k < 3; ++k) {
        x[k] = vb.uvs[2 * c[k]] * n;
        y[k] = vb.uvs[2 * c[k] + 1] * n;
      }
      const double area = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]);
      if (!(std::abs(area) > 1e-9)) continue;
      for (int py = int(std::min({y[0], y[1], y[2]})); py <= int(std::max({y[0], y[1], y[2]})) && py < n; ++py)
        for (int px = int(std::min({x[0], x[1], x[2]})); px <= int(std::max({x[0], x[1], x[2]})) && px < n; ++px) {
          const double cx = px + 0.5, cy = py + 0.5;
          const double b1 = ((cx - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (cy - y[0])) / area;
          const double b2 = ((x[1] - x[0]) * (cy - y[0]) - (cx - x[0]) * (y[1] - y[0])) / area;
          const double b[3] = {1 - b1 - b2, b1, b2};
          if (!(b[0] > 0.01 && b[1] > 0.01 && b[2] > 0.01)) continue;
          Vec3 normal{}, tangent{}, bitangent{};
          for (int k = 0; k < 3; ++k) {
            const Vec3 nk = at(vb.normals, 3, c[k]), tk = at(vb.tangents, 4, c[k]);
            normal = normal + nk * b[k];
            tangent = tangent + tk * b[k];
            bitangent = bitangent + normalize(cross(nk, tk) * vb.tangents[4 * c[k] + 3]) * b[k];
          }
          normal = normalize(normal);
          tangent = normalize(tangent);
          bitangent = normalize(bitangent);
          const std::size_t texel = std::size_t(py) * n + px;
          const auto decoded = [&](const Image& map) {
            const std::uint8_t* m = &map.rgba[4 * texel];
            return normalize(tangent * (m[0] / 127.5 - 1) + bitangent * (m[1] / 127.5 - 1) +
                             normal * (m[2] / 127.5 - 1));
          };
          const std::int16_t* d = &detail->normal[4 * texel];
          const Vec3 finer = normalize(Vec3{d[0] / 32767.0, d[1] / 32767.0, d[2] / 32767.0});
          ++texels;
          close_to_source += dot(decoded(fine.normal), finer) > std::cos(2.0 * 3.14159265 / 180);
          close_to_own += dot(decoded(fine.normal), normal) > std::cos(2.0 * 3.14159265 / 180);
          own_close_to_own += dot(decoded(own.normal), normal) > std::cos(2.0 * 3.14159265 / 180);
        }
    }
    ASSERT_GT(texels, std::size_t(n) * n / 3);
    EXPECT_GT(close_to_source, 0.99 * texels);   // the map carries the finer rock
    EXPECT_LT(close_to_own, 0.5 * texels);       // which is not the level itself
    EXPECT_GT(own_close_to_own, 0.99 * texels);  // as the bake without it is
  }
}

// Mean |ΔY| (Rec. 709 luminance, 0 … 255) of 8×8-pixel blocks where both images show only rock:
// the shading of the relief, with a granite's speckle (whose exact phase a texel blurs) averaged
// out.
double mean_luminance_difference(const Image& a, const Image& b, int block = 8) {
  const auto rock_at = [](const Image& im, std::size_t i) {
    return std::abs(im.rgba[i] - im.rgba[0]) + std::abs(im.rgba[i + 1] - im.rgba[1]) +
               std::abs(im.rgba[i + 2] - im.rgba[2]) >
           12;
  };
  const auto y = [](const Image& im, std::size_t i) {
    return 0.2126 * im.rgba[i] + 0.7152 * im.rgba[i + 1] + 0.0722 * im.rgba[i + 2];
  };
  double sum = 0;
  std::size_t n = 0;
  for (int by = 0; by + block <= a.height; by += block)
    for (int bx = 0; bx + block <= a.width; bx += block) {
      double ya = 0, yb = 0;
      bool inside = true;
      for (int py = by; py < by + block && inside; ++py)
        for (int px = bx; px < bx + block; ++px) {
          const std::size_t i = (std::size_t(py) * a.width + px) * 4;
          inside = inside && rock_at(a, i) && rock_at(b, i);
          ya += y(a, i);
          yb += y(b, i);
        }
      if (!inside) continue;
      sum += std::abs(ya - yb) / (block * block);
      ++n;
    }
  return n ? sum / n : 1e9;
}

// A textured rock's preview shows its file's maps: a coarse level whose normal map was baked from
// a finer rock looks like that finer rock's own preview, much more than the level drawn bare does.
TEST_F(Render, ATexturedRocksPreviewShowsTheFinerRockItsMapsComeFrom) {
  const Params level =
      parse_params(std::vector<RawParam>{{"preset", "boulder"}, {"seed", "5"}, {"lod", "2"}, {"textures", "512"}})
          .value();
  const Mesh mesh = generate(level);
  const std::optional<BakeSource> source = bake_source(level, mesh.triangles.size());
  ASSERT_TRUE(source);
  PreviewParams view = parse_preview_params({}, level).value();
  view.width = view.height = 320;
  ASSERT_TRUE(view.draws_maps());
  std::string gl_error;
  const Image mapped = renderer_->render_textured(mesh, *textured_surface(mesh, level), vertex_occlusion(mesh),
                                                  bake_params(level), view, nullptr, &gl_error);
  EXPECT_EQ(gl_error, "");
  const Image bare = renderer_->render(mesh, view);
  Params finer = source->params;
  finer.textures = TextureSize::none;
  PreviewParams finer_view = parse_preview_params({}, finer).value();
  finer_view.width = finer_view.height = view.width;
  EXPECT_FALSE(finer_view.draws_maps());
  const Image truth = renderer_->render(generate(finer), finer_view);
  const double with_maps = mean_luminance_difference(mapped, truth), without = mean_luminance_difference(bare, truth);
  // Measured 5.5 against 7.5 levels; drawn without the maps it would be the bare image again.
  EXPECT_LT(with_maps, 0.85 * without) << "with the maps " << with_maps << ", without " << without;
  // Everything a preview draws around the rock is the same: the rock covers the same pixels.
  EXPECT_NEAR(coverage(mapped), coverage(bare), 0.002);
  // Another material or view draws the mesh itself.
  view.shader = Shader::basalt;
  EXPECT_FALSE(view.draws_maps());
}

}  // namespace
}  // namespace rock::render

namespace rock::render {
namespace {

// The generator version the texture hashes below were recorded with (as in golden_test.cpp).
constexpr int kGoldenTextureVersion = 11;

// A textured GLB made as rockgen and rockd make it: the one textured pipeline, with this renderer.
std::string textured_glb(const std::vector<RawParam>& raw, MeshRenderer& renderer) {
  const auto p = parse_params(raw);
  EXPECT_TRUE(p) << p.error().detail;
  RendererBaker baker(renderer);
  const auto glb = encode_textured_rock(generate(p.value()), p.value(), baker);
  EXPECT_EQ(baker.error, "");
  return glb.value_or("");
}

// On llvmpipe the baked maps are exact bytes, the same on every x86-64 machine and from rockd
// and rockgen alike (these are the bytes rockd serves; rockgen drew with a 64³ granite texture
// until both took kNoiseSize): the renderer
// pins llvmpipe's code generation to SSE4.1 (gl_context.cpp), so FMA and vector width no longer
// follow the CPU. On a GPU, or with the pin overridden, bytes differ and this test skips.
TEST_F(Render, TexturedGlbBytesAreGoldenOnLlvmpipe) {
  if (context_->renderer().find("llvmpipe") == std::string::npos) GTEST_SKIP() << "not llvmpipe";
  const char* caps = std::getenv("GALLIUM_OVERRIDE_CPU_CAPS");
  if (!caps || std::string(caps) != "sse4.1") GTEST_SKIP() << "llvmpipe is not pinned to sse4.1";
  struct Case {
    std::vector<RawParam> raw;
    std::uint64_t hash;
  };
  const Case cases[] = {
      {{{"seed", "5"}, {"iterations", "4"}, {"textures", "256"}}, 0xe23d7913a2b612f8ull},  // baked from iterations 5
      {{{"preset", "block"}, {"seed", "3"}, {"textures", "512"}, {"compress", "quantize"}}, 0x21c791c628e3e96aull},
      {{{"preset", "lumpy"}, {"seed", "23"}, {"textures", "256"}, {"lods", "true"}}, 0x5c0026a91258ccb0ull},
      // Levels baked from level 0: a chipped one and an inflated one with facets and cracks.
      {{{"preset", "eroded"}, {"seed", "26"}, {"lod", "1"}, {"textures", "256"}}, 0xdf710cd708614995ull},
      {{{"preset", "talus"}, {"seed", "27"}, {"lod", "2"}, {"textures", "512"}}, 0x63b31a24b2a053faull},
  };
  for (const Case& c : cases) {
    const std::string glb = textured_glb(c.raw, *renderer_);
    const std::uint64_t h = XXH3_64bits(glb.data(), glb.size());
    if (h == c.hash) continue;
    std::ostringstream hex;
    hex << "0x" << std::hex << h << "ull";
    ADD_FAILURE() << "the textured bytes of " << canonical_key(parse_params(c.raw).value()).text << " are " << hex.str()
                  << (kGeneratorVersion != kGoldenTextureVersion
                          ? ": kGeneratorVersion moved, record them and kGoldenTextureVersion"
                          : ", not the recorded ones: the bake, the maps or llvmpipe changed");
  }
}

}  // namespace
}  // namespace rock::render
