// rockd over real HTTP on loopback: routes, caching, negotiation, limits and hostile input.
#include <gtest/gtest.h>
#include <zlib.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "rock/canonical_key.hpp"
#include "rock/export.hpp"
#include "rock/generate.hpp"
#include "rock/render/preview_params.hpp"
#include "rock/shape.hpp"
#include "rockd/gzip.hpp"
#include "rockd/negotiation.hpp"
#include "rockd/query.hpp"
#include "rockd/schema_json.hpp"
#include "schema_cases.hpp"
#include "server_fixture.hpp"

namespace rockd {
namespace {

using test::RunningServer;

std::string expected_body(std::vector<rock::RawParam> raw) {
  const auto p = rock::parse_params(raw);
  EXPECT_TRUE(p);
  return rock::encode_rock(rock::generate(p.value()), p.value());
}

// The whole of a gzip stream, at any compression ratio; "(not gzip)" where zlib refuses it.
std::string gunzip(const std::string& in) {
  z_stream z{};
  inflateInit2(&z, 15 + 16);
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data()));
  z.avail_in = static_cast<uInt>(in.size());
  std::string out;
  int rc = Z_OK;
  while (rc == Z_OK) {
    char piece[1 << 16];
    z.next_out = reinterpret_cast<Bytef*>(piece);
    z.avail_out = sizeof piece;
    rc = inflate(&z, Z_NO_FLUSH);
    out.append(piece, sizeof piece - z.avail_out);
  }
  inflateEnd(&z);
  return rc == Z_STREAM_END ? out : "(not gzip)";
}

TEST(Server, EveryFormatIsTheCoresBytesWithTheContractsHeaders) {
  RunningServer s;
  auto c = s.client();
  struct Case {
    const char* query;
    const char* type;
    std::vector<rock::RawParam> raw;
  } cases[] = {
      {"/rock?seed=42", "model/gltf-binary", {{"seed", "42"}}},
      {"/rock?seed=42&format=gltf", "model/gltf+json", {{"seed", "42"}, {"format", "gltf"}}},
      {"/rock?seed=42&format=obj&base=cube&iterations=3",
       "model/obj",
       {{"seed", "42"}, {"format", "obj"}, {"base", "cube"}, {"iterations", "3"}}},
  };
  for (const auto& cs : cases) {
    SCOPED_TRACE(cs.query);
    auto r = c.Get(cs.query);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200);
    EXPECT_EQ(r->body, expected_body(cs.raw));
    EXPECT_EQ(r->get_header_value("Content-Type"), cs.type);
    EXPECT_EQ(r->get_header_value("Content-Length"), std::to_string(r->body.size()));
    EXPECT_EQ(r->get_header_value("Cache-Control"), "public, max-age=31536000, immutable");
    EXPECT_EQ(r->get_header_value("Access-Control-Allow-Origin"), "*");
    EXPECT_EQ(r->get_header_value("Vary"), "Accept, Accept-Encoding");
    const auto p = rock::parse_params(cs.raw).value();
    const std::string key = rock::canonical_key(p).hex();
    EXPECT_EQ(r->get_header_value("X-Rock-Key"), key);
    EXPECT_EQ(r->get_header_value_count("X-Rock-Key"), 1u);
    EXPECT_EQ(r->get_header_value("ETag").rfind("\"" + key, 0), 0u);
    EXPECT_EQ(r->get_header_value("Content-Disposition"),
              "inline; filename=\"rock-" + key + "." + std::string(rock::file_extension(p.format)) + "\"");
  }
}

TEST(Server, ChippedRocksAreServedLikeInflatedOnes) {
  ServiceConfig config;
  config.max_triangles = 150'000;  // the chipped presets' bounds at subdivisions=2: up to 112,208
  RunningServer s(config);
  auto c = s.client();
  for (const char* q :
       {"preset=block&seed=1", "preset=eroded&seed=2&format=obj", "method=chip&tessellation=sharpest&chips=8"}) {
    auto r = c.Get(std::string("/rock?") + q);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200) << q << r->body;
    const auto raw = parse_query(std::string("/rock?") + q);
    EXPECT_EQ(r->body, expected_body(raw.value())) << q;
  }
  const auto j = nlohmann::json::parse(c.Get("/rock.json?preset=slab&seed=3")->body);
  EXPECT_EQ(j["params"]["method"], "chip");
  EXPECT_EQ(j["params"]["tessellation"], "delaunay");
  EXPECT_FALSE(j["params"].contains("iterations"));
  EXPECT_GT(j["triangles"].get<int>(), 100);
  // The triangle budget names the parameter that sets the density of a chipped rock.
  auto over = c.Get("/rock?method=chip&unit=0.02&subdivisions=1");
  EXPECT_EQ(over->status, 400);
  EXPECT_EQ(nlohmann::json::parse(over->body)["param"], "unit");
}

TEST(Server, MissThenHitThen304AndHeadHasHeadersOnly) {
  RunningServer s;
  auto c = s.client();
  auto first = c.Get("/rock?seed=5&iterations=3");
  auto second = c.Get("/rock?iterations=03&seed=5");  // equal meaning, same key
  ASSERT_TRUE(first && second);
  EXPECT_EQ(first->get_header_value("X-Cache"), "MISS");
  EXPECT_EQ(second->get_header_value("X-Cache"), "HIT");
  EXPECT_EQ(first->body, second->body);
  const std::string etag = first->get_header_value("ETag");
  auto revalidate = c.Get("/rock?seed=5&iterations=3", {{"If-None-Match", etag}});
  ASSERT_TRUE(revalidate);
  EXPECT_EQ(revalidate->status, 304);
  EXPECT_TRUE(revalidate->body.empty());
  EXPECT_EQ(revalidate->get_header_value("ETag"), etag);
  // A revalidation of a rock never generated costs nothing: the ETag follows from the parameters.
  const auto before = s.service().generations();
  auto cold = c.Get(
      "/rock?seed=777",
      {{"If-None-Match",
        "\"" + rock::canonical_key(rock::parse_params(std::vector<rock::RawParam>{{"seed", "777"}}).value()).hex() +
            ".glb\""}});
  EXPECT_EQ(cold->status, 304);
  EXPECT_EQ(s.service().generations(), before);
  auto head = c.Head("/rock?seed=5&iterations=3");
  ASSERT_TRUE(head);
  EXPECT_EQ(head->status, 200);
  EXPECT_TRUE(head->body.empty());
  EXPECT_EQ(head->get_header_value("Content-Length"), std::to_string(first->body.size()));
  EXPECT_EQ(head->get_header_value("ETag"), etag);
}

TEST(Server, AcceptChoosesTheFormatAndFormatWins) {
  RunningServer s;
  auto c = s.client();
  const std::pair<const char*, const char*> cases[] = {
      {"model/gltf+json", "model/gltf+json"},
      {"model/obj", "model/obj"},
      {"model/gltf-binary", "model/gltf-binary"},
      {"*/*", "model/gltf-binary"},
      {"text/html,model/obj;q=0.9,*/*;q=0.8", "model/obj"},
      {"model/obj;q=0.2, model/gltf+json;q=0.7", "model/gltf+json"},
  };
  for (auto [accept, type] : cases) {
    auto r = c.Get("/rock?seed=1&iterations=1", {{"Accept", accept}});
    ASSERT_TRUE(r);
    EXPECT_EQ(r->get_header_value("Content-Type"), type) << accept;
  }
  auto explicit_format = c.Get("/rock?seed=1&iterations=1&format=obj", {{"Accept", "model/gltf-binary"}});
  EXPECT_EQ(explicit_format->get_header_value("Content-Type"), "model/obj");
  auto none = c.Get("/rock?seed=1", {{"Accept", "image/png"}});
  EXPECT_EQ(none->status, 406);
  EXPECT_EQ(none->get_header_value("Content-Type"), "application/problem+json");
}

// gzip() writes 256 KiB pieces and joins them: empty, tiny, incompressible bodies that span
// several pieces and large compressible ones all come back whole, in a string of about the
// compressed size (not the input's).
TEST(Gzip, BodiesOfEverySizeComeBackWhole) {
  std::string noise(700 << 10, '\0');
  std::uint64_t x = 42;
  for (char& c : noise) {
    x = x * 6364136223846793005ull + 1442695040888963407ull;
    c = static_cast<char>(x >> 56);
  }
  std::string text;
  while (text.size() < (3u << 20)) text += "v 0.125000 -0.500000 0.250000\nvn 0.000000 1.000000 0.000000\n";
  for (const std::string& body : {std::string(), std::string("x"), noise, text}) {
    const std::string z = gzip(body);
    EXPECT_EQ(gunzip(z), body) << body.size() << " bytes";
    EXPECT_LT(z.capacity(), z.size() + 32) << body.size() << " bytes";  // not deflateBound's
  }
  EXPECT_GT(gzip(noise).size(), 2 * (256u << 10));  // three pieces
}

TEST(Server, GzipForTextFormatsOnlyWhenAsked) {
  RunningServer s;
  auto c = s.client();
  auto obj = c.Get("/rock?seed=2&format=obj", {{"Accept-Encoding", "gzip, deflate"}});
  ASSERT_TRUE(obj);
  EXPECT_EQ(obj->get_header_value("Content-Encoding"), "gzip");
  EXPECT_EQ(gunzip(obj->body), expected_body({{"seed", "2"}, {"format", "obj"}}));
  EXPECT_LT(obj->body.size(), expected_body({{"seed", "2"}, {"format", "obj"}}).size() / 2);
  EXPECT_NE(obj->get_header_value("ETag"), c.Get("/rock?seed=2&format=obj")->get_header_value("ETag"));
  auto plain = c.Get("/rock?seed=2&format=gltf");
  EXPECT_FALSE(plain->has_header("Content-Encoding"));
  auto glb = c.Get("/rock?seed=2", {{"Accept-Encoding", "gzip"}});
  EXPECT_FALSE(glb->has_header("Content-Encoding"));  // GLB is mostly floats: gzip barely shrinks it
  auto refused = c.Get("/rock?seed=2&format=obj", {{"Accept-Encoding", "gzip;q=0"}});
  EXPECT_FALSE(refused->has_header("Content-Encoding"));
}

// The collider alone: hull by default within its vertex budget, or the box; JSON and OBJ agree.
TEST(Server, ColliderRoutesServeTheHullOrTheBox) {
  RunningServer s;
  auto c = s.client();
  auto hull = c.Get("/rock/collider.json?preset=lumpy&seed=2&hull_vertices=24");
  ASSERT_EQ(hull->status, 200);
  EXPECT_EQ(hull->get_header_value("Content-Type"), "application/json");
  const auto j = nlohmann::json::parse(hull->body);
  EXPECT_EQ(j["type"], "hull");
  EXPECT_LE(j["vertices"].size(), 24u);
  EXPECT_GT(j["volume"].get<double>(), 0);
  auto other_budget = c.Get("/rock/collider.json?preset=lumpy&seed=2&hull_vertices=12");
  EXPECT_LE(nlohmann::json::parse(other_budget->body)["vertices"].size(), 12u);
  auto box = c.Get("/rock/collider.obj?preset=lumpy&seed=2&collider=box");
  ASSERT_EQ(box->status, 200);
  EXPECT_EQ(box->get_header_value("Content-Type"), "model/obj");
  std::size_t v = 0, f = 0;
  for (std::size_t at = 0; (at = box->body.find('\n', at)) != std::string::npos; ++at) {
    v += box->body.compare(at + 1, 2, "v ") == 0;
    f += box->body.compare(at + 1, 2, "f ") == 0;
  }
  EXPECT_EQ(v, 8u);
  EXPECT_EQ(f, 12u);
  EXPECT_EQ(c.Get("/rock/collider.json?hull_vertices=300")->status, 400);
}

TEST(Server, RockJsonHasMetadataAndLinks) {
  RunningServer s;
  auto c = s.client();
  auto r = c.Get("/rock.json?seed=3&base=octa&iterations=2", {{"Host", "rocks.example:9000"}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(r->get_header_value("Content-Type"), "application/json");
  const auto j = nlohmann::json::parse(r->body);
  const auto p =
      rock::parse_params(std::vector<rock::RawParam>{{"seed", "3"}, {"base", "octa"}, {"iterations", "2"}}).value();
  const rock::Mesh mesh = rock::generate(p);
  EXPECT_EQ(j["key"], rock::canonical_key(p).hex());
  EXPECT_EQ(j["triangles"], 128);
  EXPECT_EQ(j["vertices"], mesh.positions.size());
  EXPECT_EQ(j["params"]["base"], "octa");
  EXPECT_EQ(j["params"]["seed"], 3);
  EXPECT_NEAR(j["volume"].get<double>(), rock::mesh_stats(mesh).volume, 1e-12);
  EXPECT_GT(j["area"].get<double>(), 0);
  EXPECT_EQ(j["bbox"]["min"].size(), 3u);
  // Zingg's description, of the very mesh served; a rod asked for is a rod.
  const auto& shape = j["shape"];
  const auto extents = shape["extents"].get<std::vector<double>>();
  ASSERT_EQ(extents.size(), 3u);
  EXPECT_GE(extents[0], extents[1]);
  EXPECT_GE(extents[1], extents[2]);
  EXPECT_NEAR(shape["i_over_l"].get<double>(), extents[1] / extents[0], 1e-12);
  EXPECT_NEAR(shape["s_over_i"].get<double>(), extents[2] / extents[1], 1e-12);
  EXPECT_GT(shape["sphericity"].get<double>(), 0.5);
  EXPECT_LE(shape["sphericity"].get<double>(), 1.0);
  EXPECT_EQ(shape["zingg"], rock::to_string(rock::shape_stats(mesh).zingg));
  // The rigid body at the density asked for: mass = density × volume, a symmetric tensor.
  const auto& physics = j["physics"];
  EXPECT_NEAR(physics["mass"].get<double>(), 2700 * rock::mesh_stats(mesh).volume, 1e-9);
  EXPECT_EQ(physics["inertia"][0][1], physics["inertia"][1][0]);
  EXPECT_EQ(physics["principal_moments"].size(), 3u);
  const auto heavy = nlohmann::json::parse(c.Get("/rock.json?seed=3&base=octa&iterations=2&density=5400")->body);
  EXPECT_NEAR(heavy["physics"]["mass"].get<double>(), 2 * physics["mass"].get<double>(), 1e-9);
  // Every level of detail, with its triangles, its error and a link that serves it.
  const auto& lods = j["lods"];
  ASSERT_EQ(lods.size(), 5u);
  EXPECT_EQ(lods[0]["triangles"], 128);
  for (std::size_t n = 1; n < lods.size(); ++n) {
    EXPECT_LE(lods[n]["triangles"].get<int>(), lods[n - 1]["triangles"].get<int>());
    EXPECT_GE(lods[n]["error"].get<double>(), lods[n - 1]["error"].get<double>());
  }
  const std::string lod2 = lods[2]["glb"];
  ASSERT_NE(lod2.find("lod=2"), std::string::npos);
  auto lod2_body = c.Get(lod2.substr(std::string("http://rocks.example:9000").size()));
  ASSERT_EQ(lod2_body->status, 200);
  auto lod2_params = rock::parse_params(
      std::vector<rock::RawParam>{{"seed", "3"}, {"base", "octa"}, {"iterations", "2"}, {"lod", "2"}});
  EXPECT_EQ(lod2_body->body, rock::encode_rock(rock::generate(lod2_params.value()), lod2_params.value()));
  // Levels for every rock the server makes: by default simplified ones (a chipped rock below
  // subdivisions 2) up to --max-triangles too. With a lower --max-lod-triangles, beyond it a 400
  // naming the parameter and an empty list, before any work; an inflated rock's come from its
  // hierarchy and have no cap below --max-triangles.
  EXPECT_EQ(nlohmann::json::parse(c.Get("/rock.json?method=chip&unit=0.03&subdivisions=1")->body)["lods"].size(), 5u);
  EXPECT_EQ(c.Get("/rock?method=chip&unit=0.03&subdivisions=1&lod=1")->status, 200);
  ServiceConfig capped;
  capped.max_lod_triangles = 81'920;
  RunningServer small_cap(capped);
  auto sc = small_cap.client();
  auto big = sc.Get("/rock?method=chip&unit=0.03&subdivisions=1&lods=true");
  EXPECT_EQ(big->status, 400);
  EXPECT_EQ(nlohmann::json::parse(big->body)["param"], "lods");
  EXPECT_EQ(nlohmann::json::parse(sc.Get("/rock?method=chip&unit=0.03&subdivisions=1&lod=1")->body)["param"], "lod");
  EXPECT_EQ(nlohmann::json::parse(sc.Get("/rock.json?method=chip&unit=0.03&subdivisions=1")->body)["lods"].size(), 0u);
  EXPECT_EQ(sc.Get("/rock?seed=3&iterations=7&lod=1")->status, 200);
  const auto big_inflated = nlohmann::json::parse(c.Get("/rock.json?seed=3&iterations=7")->body)["lods"];
  ASSERT_EQ(big_inflated.size(), 5u);
  for (int n = 0; n <= 4; ++n)
    EXPECT_NEAR(big_inflated[n]["triangles"].get<double>(), 327680 >> n, 0.1 * (327680 >> n)) << n;
  EXPECT_EQ(c.Get("/rock?seed=3&iterations=7&lod=1")->status, 200);
  auto rod = c.Get("/rock.json?seed=3&shape=rod");
  EXPECT_EQ(nlohmann::json::parse(rod->body)["shape"]["zingg"], "rod");
  for (const char* link : {"glb", "gltf", "obj", "preview"})
    EXPECT_EQ(j["links"][link].get<std::string>().rfind("http://rocks.example:9000/rock", 0), 0u) << link;
  // The links lead to the same rock.
  const std::string glb = j["links"]["glb"];
  auto via_link = c.Get(glb.substr(std::string("http://rocks.example:9000").size()));
  EXPECT_EQ(via_link->get_header_value("X-Rock-Key"), j["key"]);
  EXPECT_EQ(via_link->body, rock::encode_rock(mesh, p));
  // A Host that is no host is a bad request (RFC 9112 §3.2); one that is a host but not a plain
  // host[:port] (sub-delims are allowed there) gives links to ours.
  auto hostile_host = s.client().Get("/rock.json?seed=3", {{"Host", "evil\"<script>"}});
  EXPECT_EQ(hostile_host->status, 400);
  auto odd_host = s.client().Get("/rock.json?seed=3", {{"Host", "evil!$&'()*+,;=%41"}});
  EXPECT_EQ(nlohmann::json::parse(odd_host->body)["links"]["glb"].get<std::string>().find("evil"), std::string::npos);
}

TEST(Server, HealthzMetricsAndOpenApi) {
  RunningServer s;
  auto c = s.client();
  c.Get("/rock?seed=1&iterations=1");
  auto h = c.Get("/healthz");
  ASSERT_TRUE(h);
  const auto j = nlohmann::json::parse(h->body);
  EXPECT_EQ(j["status"], "ok");
  EXPECT_EQ(j["version"], rock::kRockdVersion);
  EXPECT_EQ(j["cache"]["entries"], 1);
  EXPECT_TRUE(j.contains("renderer"));
  auto m = c.Get("/metrics");
  ASSERT_TRUE(m);
  EXPECT_EQ(m->get_header_value("Content-Type").rfind("text/plain", 0), 0u);
  for (const char* name :
       {"rockd_requests_total{route=\"/rock\",status=\"200\"} 1", "rockd_cache_misses_total",
        "rockd_generation_duration_seconds_bucket", "rockd_request_duration_seconds_count{route=\"/healthz\"}",
        "rockd_inflight_generations", "rockd_queued_generations", "rockd_cache_evictions_total"})
    EXPECT_NE(m->body.find(name), std::string::npos) << name;
  auto o = c.Get("/openapi.yaml");
  ASSERT_TRUE(o);
  EXPECT_EQ(o->body.rfind("openapi: 3.1", 0), 0u);
}

// Every row of the tables over HTTP: its limits accepted, just outside them a 400 naming it.
// If-None-Match: * answers an accepted rock 304 from its parameters alone, so nothing is generated.
TEST(Server, EveryParameterRowHoldsItsLimitsOverHttp) {
  ServiceConfig config;
  config.max_triangles = std::uint64_t{1} << 40;  // the budget is tested on its own
  RunningServer s(config);
  auto c = s.client();
  auto check = [&](const std::string& route, const rock::ParamInfo& f, std::uint64_t bound) {
    for (const auto& limit : rock::testing::limit_cases(f, bound)) {
      const std::string target =
          route + "?" + std::string(f.name) + "=" + httplib::detail::encode_query_param(limit.value);
      auto r = c.Get(target, {{"If-None-Match", "*"}});
      ASSERT_TRUE(r) << target;
      if (limit.accepted) {
        EXPECT_EQ(r->status, 304) << target << " " << r->body;
        continue;
      }
      EXPECT_EQ(r->status, 400) << target;
      EXPECT_EQ(nlohmann::json::parse(r->body).value("param", ""), f.name) << target << " " << r->body;
    }
  };
  for (const auto& f : rock::param_fields())
    check("/rock", f,
          f.bound.empty() ? 0 : rock::find_field(rock::param_fields(), f.bound)->get(rock::Params{}).integer);
  for (const auto& f : rock::render::preview_fields()) check("/rock/preview.png", f, 0);
}

// A running server's /params.json states what it serves within the types' limits, and it serves
// exactly that: the most iterations of each base, and the texture sizes its memory plan bakes.
TEST(Server, ParamsJsonStatesThisServersOwnLimits) {
  ServiceConfig config;
  config.max_triangles = 100'000;
  config.max_texture_pixels = 512;
  RunningServer s(config);
  auto c = s.client();
  const auto j = nlohmann::json::parse(c.Get("/params.json")->body);
  EXPECT_EQ(j["server"]["max_triangles"], 100'000);
  EXPECT_EQ(j["server"]["max_texture_pixels"], 512);
  for (const auto& row : j["mesh"]) {
    if (row["name"] == "textures") {
      EXPECT_EQ(row["values"].size(), 5u);  // the type's
      EXPECT_EQ(row["served"]["values"], nlohmann::json({"0", "256", "512"}));
    }
    if (row["name"] != "iterations") continue;
    EXPECT_EQ(row["maximum"], 8);  // the type's
    const auto& by_base = row["served"]["maximum_by_base"];
    EXPECT_EQ(by_base["icosa"], 6);  // 20·4^6 = 81,920; 4^7 would be 327,680
    EXPECT_EQ(by_base["tetra"], 7);
    EXPECT_EQ(row["served"]["maximum"], 7);
    for (const auto& [base, most] : by_base.items()) {
      const std::string q = "/rock.json?base=" + base + "&iterations=";
      EXPECT_EQ(c.Get(q + std::to_string(most.get<int>()))->status, 200) << base;
      EXPECT_EQ(c.Get(q + std::to_string(most.get<int>() + 1))->status, 400) << base;
    }
  }
  // --print-params (the docs) keeps the types' limits only.
  EXPECT_FALSE(params_schema_json().contains("server"));
}

// GET /params.json is the tables themselves: every row, typed limits and defaults, presets.
TEST(Server, ParamsJsonPublishesEveryRow) {
  RunningServer s;
  auto c = s.client();
  auto r = c.Get("/params.json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(r->get_header_value("Content-Type"), "application/json");
  const auto j = nlohmann::json::parse(r->body);
  EXPECT_EQ(j["generator"], rock::kGeneratorVersion);
  ASSERT_EQ(j["mesh"].size(), rock::param_fields().size());
  for (std::size_t i = 0; i < rock::param_fields().size(); ++i) {
    const auto& f = rock::param_fields()[i];
    const auto& row = j["mesh"][i];
    EXPECT_EQ(row["name"], f.name);
    EXPECT_EQ(row["type"], rock::to_string(f.type));
    EXPECT_EQ(row["range"], rock::range_text(f));
    EXPECT_EQ(row["default_text"], rock::default_text(f));
    EXPECT_EQ(row["in_key"], f.in_key);
  }
  auto row_named = [&](const char* name) {
    for (const auto& row : j["mesh"])
      if (row["name"] == name) return row;
    return nlohmann::json{};
  };
  const auto iterations = row_named("iterations");
  EXPECT_EQ(iterations["name"], "iterations");
  EXPECT_EQ(iterations["minimum"], 0);
  EXPECT_EQ(iterations["maximum"], 8);
  EXPECT_EQ(iterations["default"], 4);
  EXPECT_EQ(iterations["methods"], nlohmann::json({"inflate"}));
  EXPECT_EQ(row_named("phase1")["bound"], "iterations");
  ASSERT_EQ(j["preview"].size(), rock::render::preview_fields().size());
  ASSERT_EQ(j["presets"].size(), rock::presets().size());
  EXPECT_EQ(j["presets"][0]["name"], "boulder");
  EXPECT_EQ(j["presets"][0]["settings"]["iterations"], 5);
  EXPECT_EQ(row_named("hurst")["only_when"], nlohmann::json({{"param", "relief"}, {"value", "0"}, {"not", true}}));
  // Every preset's settings are rows of the mesh table.
  for (const auto& preset : j["presets"])
    for (const auto& [name, value] : preset["settings"].items())
      EXPECT_TRUE(rock::find_field(rock::param_fields(), name)) << preset["name"] << " sets " << name;
}

struct Hostile {
  std::string target;
  int status;
  std::string param;  // expected "param", or "" for none
};

TEST(Server, HostileQueriesGetProblemJsonAndTheServerStaysHealthy) {
  ServiceConfig config;
  config.max_triangles = 100'000;
  config.read_timeout_s = 1;
  RunningServer s(config);
  auto c = s.client();
  const Hostile cases[] = {
      {"/rock?seed=-1", 400, "seed"},
      {"/rock?seed=18446744073709551616", 400, "seed"},
      {"/rock?seed=99999999999999999999999999", 400, "seed"},
      {"/rock?seed=1e3", 400, "seed"},
      {"/rock?seed=0x1", 400, "seed"},
      {"/rock?seed=%201", 400, "seed"},
      {"/rock?seed=1&seed=2", 400, "seed"},
      {"/rock?seed", 400, "seed"},
      {"/rock?iterations=9", 400, "iterations"},
      {"/rock?iterations=8", 400, "iterations"},  // over this server's --max-triangles
      {"/rock?iterations=-0", 200, ""},
      {"/rock?iterations=4.5", 400, "iterations"},
      {"/rock?iterations=", 400, "iterations"},
      {"/rock?iterations=4abc", 400, "iterations"},
      {"/rock?phase1=7", 400, "phase1"},
      {"/rock?k=NaN", 400, "k"},
      {"/rock?k=nan", 400, "k"},
      {"/rock?k=inf", 400, "k"},
      {"/rock?k=-inf", 400, "k"},
      {"/rock?k=1e309", 400, "k"},
      {"/rock?k=0.5.5", 400, "k"},
      {"/rock?growth=0.5", 400, "growth"},
      {"/rock?growth=2,1", 400, "growth"},
      {"/rock?growth=nan,1", 400, "growth"},
      {"/rock?growth=0,3", 400, "growth"},
      {"/rock?squash_y=0,1", 400, "squash_y"},
      {"/rock?squash_z=0.5,1,2", 400, "squash_z"},
      {"/rock?roughness=0.26", 400, "roughness"},
      {"/rock?size=0", 400, "size"},
      {"/rock?size=-5", 400, "size"},
      {"/rock?size=1e99", 400, "size"},
      {"/rock?base=sphere", 400, "base"},
      {"/rock?base=%00icosa", 400, "base"},
      {"/rock?base=icosa%", 400, "base"},
      {"/rock?base=icosa%zz", 400, "base"},
      {"/rock?movement=", 400, "movement"},
      {"/rock?smoothing=1", 400, "smoothing"},
      {"/rock?format=stl", 400, "format"},
      {"/rock?normals=vertex", 400, "normals"},
      {"/rock?mix=1.5", 400, "mix"},
      {"/rock?method=chip&box=1,1", 400, "box"},
      {"/rock?method=chip&unit=0.01", 400, "unit"},
      {"/rock?method=chip&tessellation=voronoi", 400, "tessellation"},
      {"/rock?preset=../../etc/passwd", 400, "preset"},
      {"/rock?preset=slab&chips=99", 400, "chips"},
      {"/rock?material=gold", 400, "material"},
      {"/rock?evil=1", 400, "evil"},
      {"/rock?%3Cscript%3E=1", 400, "<script>"},
      {"/rock?" + std::string(200, 'x') + "=1", 400, std::string(64, 'x')},
      {"/rock.json?iterations=99", 400, "iterations"},
      {"/rock.json?seed=abc", 400, "seed"},
      {"/nope", 404, ""},
      {"/rock/", 404, ""},
      {"/ROCK", 404, ""},
  };
  for (const auto& h : cases) {
    SCOPED_TRACE(h.target);
    auto r = c.Get(h.target);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, h.status);
    if (h.status >= 400) {
      EXPECT_EQ(r->get_header_value("Content-Type"), "application/problem+json");
      const auto j = nlohmann::json::parse(r->body);
      EXPECT_EQ(j["status"], h.status);
      EXPECT_TRUE(j.contains("type") && j.contains("title") && j.contains("detail"));
      if (!h.param.empty()) {
        EXPECT_EQ(j.value("param", ""), h.param) << r->body;
      }
    }
  }
  EXPECT_GE(std::size(cases), 40u);
  // Methods, bodies and sizes that no client library sends on its own.
  auto status_of = [&](const std::string& request) {
    const std::string out = s.raw(request);
    return out.size() > 12 ? std::stoi(out.substr(9, 3)) : 0;
  };
  EXPECT_EQ(status_of("POST /rock HTTP/1.1\r\nHost: x\r\n\r\n"), 405);
  EXPECT_EQ(status_of("DELETE /rock.json HTTP/1.1\r\nHost: x\r\n\r\n"), 405);
  EXPECT_EQ(status_of("PUT /nowhere HTTP/1.1\r\nHost: x\r\nContent-Length: 3\r\n\r\nabc"), 404);
  EXPECT_EQ(status_of("GET /rock HTTP/1.1\r\nHost: x\r\nContent-Length: 5\r\n\r\nhello"), 400);
  EXPECT_EQ(status_of("GET /rock?" + std::string(9000, 'a') + " HTTP/1.1\r\nHost: x\r\n\r\n"), 414);
  EXPECT_EQ(status_of("GET /rock HTTP/1.1\r\nHost: x\r\nX-Big: " + std::string(9000, 'a') + "\r\n\r\n"), 431);
  EXPECT_EQ(status_of("OPTIONS /rock HTTP/1.1\r\nHost: x\r\nOrigin: http://a\r\n\r\n"), 204);
  EXPECT_EQ(status_of("BREW /rock HTTP/1.1\r\nHost: x\r\n\r\n"), 501);  // a method no one implements
  EXPECT_EQ(status_of("\x16\x03\x01garbage\r\n\r\n") / 100, 4);         // a TLS hello on plain HTTP
  EXPECT_EQ(status_of("GARBAGE\r\n\r\n"), 400);                         // not a request line: 400, not 431
  EXPECT_EQ(status_of("GET /rock\r\n\r\n"), 400);
  // A client that stops mid-request is dropped after the read timeout, not held forever.
  const auto start = std::chrono::steady_clock::now();
  status_of("GET /rock HTTP/1.1\r\nHost: x\r\n");
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(config.read_timeout_s + 3));
  // Still healthy, and still right.
  auto health = c.Get("/healthz");
  ASSERT_TRUE(health);
  EXPECT_EQ(health->status, 200);
  EXPECT_EQ(c.Get("/rock?seed=42")->body, expected_body({{"seed", "42"}}));
}

TEST(Server, ConcurrentIdenticalMissesGenerateOnce) {
  ServiceConfig config;
  config.threads = 16;
  config.max_inflight = 2;
  RunningServer s(config);
  const auto before = s.service().generations();
  std::vector<std::thread> clients;
  std::vector<std::string> bodies(12);
  for (std::size_t i = 0; i < bodies.size(); ++i)
    clients.emplace_back([&, i] {
      auto c = s.client();
      auto r = c.Get("/rock?seed=31337&iterations=6");
      if (r && r->status == 200) bodies[i] = r->body;
    });
  for (auto& t : clients) t.join();
  EXPECT_EQ(s.service().generations() - before, 1u);
  for (const auto& b : bodies) EXPECT_EQ(b, bodies[0]);
  EXPECT_FALSE(bodies[0].empty());
  const std::string metrics = s.client().Get("/metrics")->body;
  EXPECT_NE(metrics.find("rockd_generations_total " + std::to_string(before + 1)), std::string::npos);
}

TEST(Server, CacheStaysWithinItsBudgetUnderAFloodOfSeeds) {
  ServiceConfig config;
  config.memory.bodies = std::size_t{1} << 20;
  RunningServer s(config);
  auto c = s.client();
  for (int seed = 0; seed < 60; ++seed) {
    auto r = c.Get("/rock?iterations=4&seed=" + std::to_string(seed));  // ~94 KB each
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 200);
    ASSERT_LE(s.service().cache_stats().bytes, s.service().cache_stats().capacity);
  }
  const auto st = s.service().cache_stats();
  EXPECT_GT(st.evictions, 40u);
  EXPECT_LE(st.bytes, std::size_t{1} << 20);
  // An evicted rock comes back identical.
  EXPECT_EQ(c.Get("/rock?iterations=4&seed=0")->body, expected_body({{"iterations", "4"}, {"seed", "0"}}));
}

TEST(Server, OverloadAnswers503WithRetryAfterWhileHitsStillSucceed) {
  ServiceConfig config;
  config.threads = 12;
  config.max_inflight = 1;
  config.queue = 0;
  config.max_triangles = 2'000'000;  // iterations=8: each miss takes long enough to overlap the others
  RunningServer s(config);
  ASSERT_EQ(s.client().Get("/rock?seed=1&iterations=2")->status, 200);  // cached before the storm
  std::atomic<int> ok{0}, overloaded{0}, other{0};
  std::atomic<bool> retry_after_seen{false};
  std::vector<std::thread> clients;
  for (int i = 0; i < 8; ++i)
    clients.emplace_back([&, i] {
      auto c = s.client();
      auto r = c.Get("/rock?iterations=8&seed=" + std::to_string(1000 + i));
      if (!r)
        other++;
      else if (r->status == 200)
        ok++;
      else if (r->status == 503) {
        overloaded++;
        if (r->has_header("Retry-After") && r->get_header_value("Content-Type") == "application/problem+json")
          retry_after_seen = true;
      } else
        other++;
    });
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  auto hit = s.client().Get("/rock?seed=1&iterations=2");
  for (auto& t : clients) t.join();
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->status, 200);
  EXPECT_EQ(hit->get_header_value("X-Cache"), "HIT");
  EXPECT_GE(ok.load(), 1);
  EXPECT_GE(overloaded.load(), 1);
  EXPECT_TRUE(retry_after_seen.load());
  EXPECT_EQ(other.load(), 0);
}

TEST(Query, StrictParsing) {
  auto q = parse_query("/rock?a=1&b=x%20y&&c=%2C&");
  ASSERT_TRUE(q);
  ASSERT_EQ(q.value().size(), 3u);
  EXPECT_EQ(q.value()[1].second, "x y");
  EXPECT_EQ(q.value()[2].second, ",");
  EXPECT_FALSE(parse_query("/rock?a=%4"));
  EXPECT_FALSE(parse_query("/rock?a=%0a"));
  EXPECT_FALSE(parse_query("/rock?novalue"));
  EXPECT_TRUE(parse_query("/rock").value().empty());
}

TEST(Negotiation, AcceptAndAcceptEncoding) {
  EXPECT_EQ(format_from_accept(""), rock::Format::glb);
  EXPECT_EQ(format_from_accept("model/*"), rock::Format::glb);
  EXPECT_EQ(format_from_accept("model/obj;q=0, */*;q=0.1"), rock::Format::glb);
  EXPECT_FALSE(format_from_accept("model/obj;q=0"));
  EXPECT_FALSE(format_from_accept("text/html"));
  EXPECT_TRUE(accepts_gzip("br, gzip;q=0.5"));
  EXPECT_TRUE(accepts_gzip("*"));
  EXPECT_FALSE(accepts_gzip("gzip;q=0, *"));
  EXPECT_FALSE(accepts_gzip("identity"));
  EXPECT_FALSE(accepts_gzip(""));
}

}  // namespace
}  // namespace rockd
