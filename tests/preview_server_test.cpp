// /rock/preview.png and the gallery through a real server with a real render pool (EGL).
#include <gtest/gtest.h>

#include <atomic>
#include <nlohmann/json.hpp>
#include <thread>

#include "rock/export.hpp"
#include "rock/generate.hpp"
#include "rock/render/render_pool.hpp"
#include "rock/uv_atlas.hpp"
#include "server_fixture.hpp"

namespace rockd {
namespace {

using test::RunningServer;

std::shared_ptr<rock::render::RenderPool> pool(std::size_t threads = 1, std::size_t queue = 16) {
  rock::render::RenderPool::Options o;
  o.threads = threads;
  o.queue = queue;
  o.noise_size = 32;  // keeps start-up quick; the texture size does not change what is tested
  return std::make_shared<rock::render::RenderPool>(o);
}

bool is_png(const std::string& b) { return b.size() > 24 && b.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0; }
std::uint32_t be32(const std::string& b, std::size_t at) {
  return (std::uint32_t(std::uint8_t(b[at])) << 24) | (std::uint32_t(std::uint8_t(b[at + 1])) << 16) |
         (std::uint32_t(std::uint8_t(b[at + 2])) << 8) | std::uint8_t(b[at + 3]);
}

TEST(Preview, RendersCachesAndRevalidates) {
  RunningServer s({}, pool());
  auto c = s.client();
  auto first = c.Get("/rock/preview.png?preset=boulder&seed=3&width=200&height=120&shader=green&wire=true");
  ASSERT_TRUE(first);
  ASSERT_EQ(first->status, 200) << first->body;
  EXPECT_EQ(first->get_header_value("Content-Type"), "image/png");
  ASSERT_TRUE(is_png(first->body));
  EXPECT_EQ(be32(first->body, 16), 200u);  // IHDR width
  EXPECT_EQ(be32(first->body, 20), 120u);  // IHDR height
  EXPECT_EQ(first->get_header_value("X-Cache"), "MISS");
  EXPECT_EQ(first->get_header_value("Cache-Control"), "public, max-age=31536000, immutable");
  const std::string etag = first->get_header_value("ETag");
  EXPECT_EQ(etag.find("\"" + first->get_header_value("X-Rock-Key") + "-"), 0u);  // extends the mesh key
  auto again = c.Get("/rock/preview.png?seed=3&preset=boulder&height=120&width=200&wire=true&shader=green");
  EXPECT_EQ(again->get_header_value("X-Cache"), "HIT");
  EXPECT_EQ(again->body, first->body);
  EXPECT_EQ(c.Get("/rock/preview.png?preset=boulder&seed=3&width=200&height=120&shader=green&wire=true",
                  {{"If-None-Match", etag}})
                ->status,
            304);
  // Another view of the same rock is another image, from the cached mesh.
  const auto generations = s.service().generations();
  auto turned = c.Get("/rock/preview.png?preset=boulder&seed=3&width=200&height=120&shader=green&wire=true&yaw=200");
  EXPECT_NE(turned->get_header_value("ETag"), etag);
  EXPECT_NE(turned->body, first->body);
  EXPECT_EQ(s.service().generations(), generations);
  auto health = nlohmann::json::parse(c.Get("/healthz")->body);
  EXPECT_EQ(health["renderer"]["state"], "ready");
  EXPECT_FALSE(health["renderer"]["renderer"].get<std::string>().empty());
}

// A render that fails fails for everyone waiting on it, with the same reason: the leader's
// outcome is the flight's result, not a guess by each waiter.
TEST(Preview, ConcurrentWaitersOfAFailedRenderAllGetItsReason) {
  ServiceConfig config;
  config.render_wait = std::chrono::milliseconds(50);  // far less than a 2048² frame on llvmpipe
  RunningServer s(config, pool());
  constexpr int kClients = 8;
  std::vector<std::thread> clients;
  std::vector<std::pair<int, std::string>> answers(kClients);
  for (int i = 0; i < kClients; ++i)
    clients.emplace_back([&, i] {
      auto c = s.client();
      auto r = c.Get("/rock/preview.png?seed=77&iterations=6&width=2048&height=2048&shader=granite");
      if (r) answers[i] = {r->status, nlohmann::json::parse(r->body).value("detail", "")};
    });
  for (auto& t : clients) t.join();
  for (const auto& [status, detail] : answers) {
    EXPECT_EQ(status, 503);
    EXPECT_EQ(detail, "the preview was not rendered in time; retry shortly");
  }
}

TEST(Preview, BadPreviewParametersAreNamed) {
  RunningServer s({}, pool());
  auto c = s.client();
  const std::pair<const char*, const char*> cases[] = {
      {"width=15", "width"},
      {"width=2049", "width"},
      {"height=abc", "height"},
      {"yaw=nan", "yaw"},
      {"pitch=91", "pitch"},
      {"shader=phong", "shader"},
      {"grain=0", "grain"},
      {"wire=yes", "wire"},
      {"background=red", "background"},
      {"background=%2312345", "background"},
      {"mix=2", "mix"},
      {"width=1&width=2", "width"},
      {"iterations=9", "iterations"},
      {"zoom=2", "zoom"},
  };
  for (auto [query, param] : cases) {
    auto r = c.Get(std::string("/rock/preview.png?") + query);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 400) << query;
    EXPECT_EQ(r->get_header_value("Content-Type"), "application/problem+json");
    EXPECT_EQ(nlohmann::json::parse(r->body).value("param", ""), param) << query << " " << r->body;
  }
}

TEST(Preview, ManyParallelRequestsAllSucceedOr503AndNoneHangs) {
  ServiceConfig config;
  config.render_wait = std::chrono::milliseconds(4000);
  RunningServer s(config, pool(2, 3));
  std::atomic<int> ok{0}, busy{0}, other{0};
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::thread> clients;
  for (int i = 0; i < 16; ++i)
    clients.emplace_back([&, i] {
      auto c = s.client();
      const int size = 64 << (i % 4);  // 64 … 512
      auto r = c.Get("/rock/preview.png?seed=" + std::to_string(i) + "&width=" + std::to_string(size) +
                     "&height=" + std::to_string(size));
      if (r && r->status == 200 && is_png(r->body))
        ok++;
      else if (r && r->status == 503 && r->has_header("Retry-After"))
        busy++;
      else
        other++;
    });
  for (auto& t : clients) t.join();
  EXPECT_EQ(ok + busy, 16);
  EXPECT_EQ(other.load(), 0);
  EXPECT_GE(ok.load(), 3);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(20));
}

TEST(Preview, WithoutARendererMeshesAreServedAndPreviewsAnswer503) {
  RunningServer s;  // no render pool: as rockd --no-renderer
  auto c = s.client();
  auto p = c.Get("/rock/preview.png?seed=1");
  ASSERT_TRUE(p);
  EXPECT_EQ(p->status, 503);
  EXPECT_EQ(p->get_header_value("Content-Type"), "application/problem+json");
  EXPECT_NE(nlohmann::json::parse(p->body)["detail"].get<std::string>().find("disabled"), std::string::npos);
  EXPECT_EQ(c.Get("/rock?seed=1")->status, 200);
  EXPECT_EQ(nlohmann::json::parse(c.Get("/healthz")->body)["renderer"]["state"], "disabled");
  EXPECT_EQ(c.Get("/rock/preview.png?width=5")->status, 400);  // bad input is still 400 first
  // A textured rock needs the renderer too: 503 saying so, after the parameters were checked.
  auto textured = c.Get("/rock?seed=1&textures=256");
  EXPECT_EQ(textured->status, 503);
  EXPECT_NE(textured->body.find("disabled"), std::string::npos) << textured->body;
  EXPECT_EQ(c.Get("/rock?seed=1&textures=300")->status, 400);
}

// The JSON chunk of a GLB (glTF 2.0 §4.4: 12-byte header, then the JSON chunk's length and type).
nlohmann::json glb_json(const std::string& glb) {
  const auto u32 = [&](std::size_t at) {
    return std::uint32_t(std::uint8_t(glb[at])) | std::uint32_t(std::uint8_t(glb[at + 1])) << 8 |
           std::uint32_t(std::uint8_t(glb[at + 2])) << 16 | std::uint32_t(std::uint8_t(glb[at + 3])) << 24;
  };
  return nlohmann::json::parse(glb.substr(20, u32(12)));
}

TEST(Textures, ATexturedRockIsBakedOnceAndServedFromTheCache) {
  RunningServer s({}, pool());
  auto c = s.client();
  auto first = c.Get("/rock?seed=3&iterations=3&textures=256");
  ASSERT_TRUE(first);
  ASSERT_EQ(first->status, 200) << first->body;
  EXPECT_EQ(first->get_header_value("Content-Type"), "model/gltf-binary");
  const nlohmann::json doc = glb_json(first->body);
  ASSERT_EQ(doc["images"].size(), 3u);
  for (const auto& image : doc["images"]) EXPECT_EQ(image["mimeType"], "image/png");
  EXPECT_EQ(doc["materials"][0]["normalTexture"]["index"], 1);
  EXPECT_TRUE(doc["meshes"][0]["primitives"][0]["attributes"].contains("TEXCOORD_0"));
  EXPECT_TRUE(doc["meshes"][0]["primitives"][0]["attributes"].contains("TANGENT"));
  auto again = c.Get("/rock?iterations=3&textures=256&seed=3");
  EXPECT_EQ(again->get_header_value("X-Cache"), "HIT");
  EXPECT_EQ(again->body, first->body);
  // The untextured rock is another body with neither maps nor UVs.
  EXPECT_FALSE(glb_json(c.Get("/rock?seed=3&iterations=3")->body).contains("images"));
  // OBJ has no place for maps; /rock.json describes the atlas and offers no OBJ.
  auto obj = c.Get("/rock?seed=3&iterations=3&textures=256&format=obj");
  EXPECT_EQ(obj->status, 400);
  EXPECT_EQ(nlohmann::json::parse(obj->body)["param"], "textures");
  const auto info = nlohmann::json::parse(c.Get("/rock.json?seed=3&iterations=3&textures=256")->body);
  EXPECT_EQ(info["atlas"]["texture_size"], 256);
  EXPECT_GT(info["atlas"]["utilisation"].get<double>(), 0.5);
  EXPECT_LE(info["atlas"]["max_stretch"].get<double>(), 2.0 + 1e-9);
  EXPECT_FALSE(info["links"].contains("obj"));
  // A whole inflated rock's file takes its coarse level's charts, refined: /rock.json describes
  // that atlas, the one in the GLB, not the one the mesh alone would get.
  const rock::Params deep =
      rock::parse_params(std::vector<rock::RawParam>{{"seed", "3"}, {"iterations", "5"}, {"textures", "256"}}).value();
  const rock::Mesh mesh = rock::generate(deep);
  const auto deep_info = nlohmann::json::parse(c.Get("/rock.json?seed=3&iterations=5&textures=256")->body);
  EXPECT_EQ(deep_info["atlas"]["charts"], rock::atlas_stats(mesh, rock::file_atlas(mesh, deep)).charts);
  EXPECT_NE(rock::file_atlas(mesh, deep).chart, rock::make_uv_atlas(mesh, 256).chart);
}

// A textured rock's preview draws its file's maps (shaders/textured.frag), so it is another image
// than the bare rock's; the green and normals views draw the mesh itself, maps or not.
TEST(Textures, APreviewOfATexturedRockDrawsItsMaps) {
  RunningServer s({}, pool());
  auto c = s.client();
  const std::string view = "/rock/preview.png?seed=5&iterations=4&width=160&height=160";
  auto mapped = c.Get(view + "&textures=256");
  ASSERT_TRUE(mapped);
  ASSERT_EQ(mapped->status, 200) << mapped->body;
  ASSERT_TRUE(is_png(mapped->body));
  EXPECT_EQ(be32(mapped->body, 16), 160u);
  auto bare = c.Get(view);
  ASSERT_EQ(bare->status, 200);
  EXPECT_NE(mapped->body, bare->body);
  EXPECT_NE(mapped->get_header_value("ETag"), bare->get_header_value("ETag"));
  EXPECT_EQ(c.Get(view + "&textures=256")->get_header_value("X-Cache"), "HIT");
  EXPECT_EQ(c.Get(view + "&textures=256&shader=green")->body, c.Get(view + "&shader=green")->body);
}

// With lods=true a textured file carries levels simplified over its own textured buffer (they
// share its atlas), so /rock.json lists those: each node of the file with the triangles the
// file's own accessors hold, not the full rock's chain that lod=n links to.
TEST(Textures, RockJsonListsTheLevelsATexturedFileCarries) {
  RunningServer s({}, pool());
  auto c = s.client();
  const std::string q = "seed=5&iterations=4&textures=256&lods=true";
  auto file = c.Get("/rock?" + q);
  ASSERT_EQ(file->status, 200) << file->body;
  const nlohmann::json doc = glb_json(file->body);
  const auto info = nlohmann::json::parse(c.Get("/rock.json?" + q)->body);
  const auto& lods = info["lods"];
  ASSERT_EQ(lods.size(), 5u);
  std::size_t before = SIZE_MAX;
  for (std::size_t n = 0; n < lods.size(); ++n) {
    EXPECT_EQ(lods[n]["lod"], n);
    const std::string node = "rock-" + file->get_header_value("X-Rock-Key") + "_LOD" + std::to_string(n);
    EXPECT_EQ(lods[n]["node"], node);
    // The file's node of that name, its mesh, and the count of its indices.
    std::size_t mesh = SIZE_MAX;
    for (const auto& x : doc["nodes"])
      if (x["name"] == node) mesh = x.contains("mesh") ? x["mesh"].get<std::size_t>() : SIZE_MAX;
    ASSERT_NE(mesh, SIZE_MAX) << node;
    const std::size_t indices =
        doc["accessors"][doc["meshes"][mesh]["primitives"][0]["indices"].get<std::size_t>()]["count"];
    EXPECT_EQ(lods[n]["triangles"], indices / 3) << node;
    EXPECT_LT(lods[n]["triangles"].get<std::size_t>(), before);
    before = lods[n]["triangles"];
    EXPECT_NE(lods[n]["glb"].get<std::string>().find("lods=true"), std::string::npos);
    EXPECT_NE(lods[n]["glb"].get<std::string>().find("textures=256"), std::string::npos);
  }
  // Without textures the list is the full rock's chain, each level its own file.
  const auto plain = nlohmann::json::parse(c.Get("/rock.json?seed=5&iterations=4&lods=true")->body);
  EXPECT_NE(plain["lods"][2]["glb"].get<std::string>().find("lod=2"), std::string::npos);
  EXPECT_FALSE(plain["lods"][2].contains("node"));
}

TEST(Textures, SizesBeyondTheServersLimitAreRefusedNamingTextures) {
  ServiceConfig config;
  config.max_texture_pixels = 512;
  RunningServer s(config, pool());
  auto c = s.client();
  auto big = c.Get("/rock?seed=3&textures=1024");
  EXPECT_EQ(big->status, 400);
  const auto problem = nlohmann::json::parse(big->body);
  EXPECT_EQ(problem["param"], "textures");
  EXPECT_NE(problem["detail"].get<std::string>().find("at most 512"), std::string::npos) << problem["detail"];
  EXPECT_EQ(s.service().generations(), 0u);  // refused before any work
}

TEST(Gallery, IsServedAsHtml) {
  RunningServer s;
  auto r = s.client().Get("/");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(r->get_header_value("Content-Type"), "text/html; charset=utf-8");
  EXPECT_NE(r->body.find("/rock/preview.png?"), std::string::npos);
  EXPECT_NE(r->body.find("GLTFLoader"), std::string::npos);
}

}  // namespace
}  // namespace rockd
