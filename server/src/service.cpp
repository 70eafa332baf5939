// The routes of rockd: parameters → canonical key → cached body → streamed response.
#include "rockd/service.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "rock/canonical_key.hpp"
#include "rock/collider.hpp"
#include "rock/export.hpp"
#include "rock/generate.hpp"
#include "rock/normal_transfer.hpp"
#include "rock/occlusion.hpp"
#include "rock/physics_json.hpp"
#include "rock/render/preview_params.hpp"
#include "rock/shape.hpp"
#include "rock/uv_atlas.hpp"
#include "rock/vertex_buffer.hpp"
#include "rockd/embedded.hpp"
#include "rockd/gzip.hpp"
#include "rockd/logging.hpp"
#include "rockd/negotiation.hpp"
#include "rockd/problem.hpp"
#include "rockd/query.hpp"
#include "rockd/schema_json.hpp"

namespace rockd {
namespace {

using Clock = std::chrono::steady_clock;
// Cached bodies up to this size are sent by the gate's own thread (GatedServer: inline
// requests); larger ones by a worker, which can wait for a slow reader without copying.
constexpr std::size_t kInlineBodyBytes = 256 << 10;
constexpr const char* kImmutable = "public, max-age=31536000, immutable";
constexpr std::string_view kVendorPrefix = "/vendor/three/";

// The route table: exact paths for GET and HEAD, also the labels of the metrics and the paths
// where other methods get 405 instead of 404. It is served from the pre-routing handler:
// httplib's own routing tries a std::regex per route on every request, which cost a fifth of a
// cached hit. `inline_ok`: the handler, run on the gate's thread, only parses, looks up and
// sends, deferring to a worker (in obtain() and send_body()) whenever it would make something or
// wait (GatedServer: inline requests).
using Handler = void (RockService::*)(const httplib::Request&, httplib::Response&, RequestScope&);
struct Route {
  const char* path;
  Handler handler;
  bool inline_ok = false;
};
constexpr Route kRoutes[] = {
    {"/rock", &RockService::handle_rock, true},
    {"/rock.json", &RockService::handle_rock_json, true},
    {"/rock/preview.png", &RockService::handle_preview, true},
    {"/rock/collider.json", &RockService::handle_collider, true},
    {"/rock/collider.obj", &RockService::handle_collider, true},
    {"/", &RockService::handle_gallery},
    {"/healthz", &RockService::handle_healthz, true},
    {"/metrics", &RockService::handle_metrics},
    {"/openapi.yaml", &RockService::handle_openapi},
    {"/params.json", &RockService::handle_params},
};

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// Whether an If-None-Match header names this ETag (weak comparison, RFC 9110 §13.1.2).
bool etag_matches(const std::string& header, const std::string& etag) {
  if (header.empty()) return false;
  return header.find('*') != std::string::npos || header.find(etag) != std::string::npos;
}

// The host for absolute links: the request's Host if it is a plain host[:port], else ours.
std::string link_host(const httplib::Request& req, const std::string& fallback) {
  const std::string host = req.get_header_value("Host");
  if (host.empty() || host.size() > 255) return fallback;
  for (char c : host)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == ':' || c == '[' || c == ']'))
      return fallback;
  return host;
}

std::string canonical_query(const rock::Params& p) {
  std::string q;
  for (const auto& [name, value] : rock::canonical_fields(p)) {
    if (!q.empty()) q += '&';
    q += name + "=" + value;  // canonical values need no escaping: digits, letters, '.', ',', '-'
  }
  return q;
}

// Sends an immutable cached body: headers, then the bytes in chunks from the shared buffer.
void send_body(const httplib::Request& req, httplib::Response& res, RequestScope& scope, const BodyPtr& body,
               bool hit) {
  if (scope.on_gate_thread() && body->bytes.size() > kInlineBodyBytes) return scope.defer_to_worker();
  res.set_header("ETag", body->etag);
  res.set_header("Cache-Control", kImmutable);
  res.set_header("X-Cache", hit ? "HIT" : "MISS");
  if (!res.has_header("X-Rock-Key")) res.set_header("X-Rock-Key", body->key);
  if (!body->filename.empty()) res.set_header("Content-Disposition", "inline; filename=\"" + body->filename + "\"");
  if (!body->encoding.empty()) res.set_header("Content-Encoding", body->encoding);
  if (etag_matches(req.get_header_value("If-None-Match"), body->etag)) {
    res.status = 304;
    return;
  }
  res.status = 200;
  // The provider holds a reference, so an eviction during the send frees nothing.
  // One write of the whole rest: what the socket does not take at once, the gate writes from this
  // buffer as the client reads it (keep_until_sent), without a copy and without a worker.
  scope.keep_until_sent(body);
  res.set_content_provider(body->bytes.size(), body->content_type,
                           [body](std::size_t offset, std::size_t length, httplib::DataSink& sink) {
                             sink.write(body->bytes.data() + offset, length);
                             return true;
                           });
}

// The finer rock a textured rock's normal map is baked from, as work (none without one).
std::size_t bake_source_work(const rock::Params& params) {
  const std::uint64_t triangles = rock::bake_source_triangles_at_most(params);
  return triangles > 0 ? work_estimate(triangles, Work::bake_source) : 0;
}

// rockd's texture baker: the bake on a render thread of the pool, waiting at most `wait`. The
// thread may outlive the wait, so it gets the mesh and buffer as shared owners. After a failed
// bake, `outcome` and `detail` say why.
class PoolBaker final : public rock::TextureBaker {
 public:
  PoolBaker(rock::render::RenderPool& pool, std::shared_ptr<const rock::Mesh> mesh,
            std::shared_ptr<const std::vector<float>> occlusion, std::chrono::milliseconds wait)
      : pool_(pool), mesh_(std::move(mesh)), occlusion_(std::move(occlusion)), wait_(wait) {}
  std::optional<rock::TextureMaps> bake(const rock::Mesh&, std::shared_ptr<const rock::VertexBuffer> vb,
                                        const rock::UvAtlas&, const rock::Params& params,
                                        std::shared_ptr<const rock::TexelNormals> source_normals) override {
    rock::render::BakeParams bake = rock::render::bake_params(params);
    bake.detail = std::move(source_normals);
    auto baked = pool_.bake(mesh_, std::move(vb), occlusion_, std::move(bake), wait_);
    outcome = baked.outcome;
    detail = baked.detail;
    if (baked.outcome != rock::render::RenderOutcome::ok) return std::nullopt;
    return rock::render::encode_maps(baked.maps);
  }
  rock::render::RenderOutcome outcome = rock::render::RenderOutcome::ok;
  std::string detail;

 private:
  rock::render::RenderPool& pool_;
  std::shared_ptr<const rock::Mesh> mesh_;
  std::shared_ptr<const std::vector<float>> occlusion_;
  std::chrono::milliseconds wait_;
};

}  // namespace

std::string route_of(const std::string& path) {
  for (const Route& r : kRoutes)
    if (path == r.path) return r.path;
  return "other";
}

RockService::RockService(ServiceConfig config, std::shared_ptr<rock::render::RenderPool> renderer)
    : config_(std::move(config)),
      cache_(config_.memory.bodies),
      previews_(config_.memory.previews),
      meshes_(config_.memory.meshes),
      occlusions_(config_.memory.occlusions),
      admission_(std::max<std::size_t>(1, config_.max_inflight), config_.queue, config_.memory.work,
                 [this] { return bodies_outside_caches(); }),
      renderer_(std::move(renderer)) {
  const ServedLimits served{config_.max_triangles, config_.max_lod_triangles, config_.max_texture_pixels};
  params_body_ = params_schema_json(&served).dump(2) + "\n";
  params_etag_ = "\"params-" + std::string(rock::kRockdVersion) + "-" + std::to_string(rock::kGeneratorVersion) + "-" +
                 rock::hex16(rock::hash_text(params_body_)).substr(0, 8) + "\"";
}

MemoryShares default_memory() {
  std::string error;
  return *share_memory({}, error);
}

std::size_t RockService::bodies_outside_caches() const {
  const std::size_t live = Body::live_bytes().load(), cached = cache_.stats().bytes + previews_.stats().bytes;
  return live > cached ? live - cached : 0;
}

std::size_t RockService::cached_bytes() const {
  return cache_.stats().bytes + previews_.stats().bytes + meshes_.stats().bytes + occlusions_.stats().bytes;
}

bool RockService::keep_memory_in_budget() {
  // The heap holds the caches, the renderer's state and whatever work is in flight; beyond the
  // first two it is either work or freed buffers the allocator kept, and malloc_trim returns the
  // latter (a few milliseconds, at most four times a second). While nobody waits for a slot, the
  // heap keeps freed buffers up to the part of the work reserve no running work claims: the next
  // piece of work reuses them (one arena, main.cpp) instead of faulting them in afresh, which on
  // these VMs cost a textured miss about 150 ms of its 450. The work that can start before the
  // next check fits the unclaimed reserve, so it fits in those pages. When work queues (a flood),
  // the heap keeps 16 MiB, as the budget's bound needs no reuse then.
  const std::size_t claimed = admission_.claimed_bytes(), reserve = config_.memory.work;
  const std::size_t unclaimed = admission_.queued() == 0 && claimed < reserve ? reserve - claimed : 0;
  const bool trimmed =
      trim_if_above(cached_bytes() + config_.memory.renderer_anonymous, unclaimed + (std::size_t{16} << 20));
  if (trimmed) metrics_.count_trim();
  return trimmed;
}

RockService::Outcome RockService::overloaded() {
  metrics_.count_rejected();
  return {Outcome::Kind::overloaded};
}

RockService::Outcome RockService::obtain(RequestScope& scope, LruCache<Body>& cache, const std::string& cache_key,
                                         const std::function<Outcome()>& produce) {
  if (BodyPtr hit = cache.get(cache_key)) return {Outcome::Kind::hit, std::move(hit)};
  if (scope.on_gate_thread()) {  // making it takes a worker
    scope.defer_to_worker();
    return {Outcome::Kind::deferred};
  }
  auto flight = flights_.run(
      cache_key,
      [&] {
        Outcome made = produce();
        if (made.ok()) {
          made.body->account();
          cache.put(cache_key, made.body);
        }
        return made;
      },
      config_.flight_wait);
  if (!flight.value) return {Outcome::Kind::timed_out};
  return *flight.value;
}

RockService::Outcome RockService::serve_made(RequestScope& scope, LruCache<Body>& cache, const std::string& cache_key,
                                             const RockRequest& rock, std::size_t work,
                                             const std::function<Outcome(const MeshPtr&)>& make) {
  return obtain(scope, cache, cache_key, [&]() -> Outcome {
    const Admission::Slot slot = admission_.acquire(config_.queue_wait, work);
    if (!slot) return overloaded();
    const auto mesh = mesh_for(rock.params, rock.key.hex());
    if (!mesh.value) return {mesh.failure};
    return make(mesh.value);
  });
}

RockService::Outcome RockService::render_trouble(rock::render::RenderOutcome outcome, const std::string& detail,
                                                 const std::string& what) {
  // Failures are logged once, by the request that rendered; every waiter answers the same.
  if (outcome == rock::render::RenderOutcome::failed) {
    log_event(what + ": " + detail, LogLevel::error);
    return {Outcome::Kind::render_failed, nullptr, detail};
  }
  return {Outcome::Kind::render_busy, nullptr, detail};
}

void RockService::answer(const httplib::Request& req, httplib::Response& res, RequestScope& scope,
                         const Outcome& outcome) const {
  using Kind = Outcome::Kind;
  switch (outcome.kind) {
    case Kind::hit:
    case Kind::made:
      return send_body(req, res, scope, outcome.body, outcome.kind == Kind::hit);
    case Kind::deferred:
      return;  // a worker answers
    case Kind::overloaded:
      res.set_header("Retry-After", "1");
      return send_problem(res, 503, "rockd is generating as many rocks as it may and its queue is full; retry shortly");
    case Kind::timed_out:
      res.set_header("Retry-After", "1");
      return send_problem(res, 503, "another request is making this and it did not finish in time; retry shortly");
    case Kind::render_failed:
      return send_problem(res, 500, outcome.detail);  // the renderer's state, not a parameter's
    case Kind::render_busy:
      res.set_header("Retry-After", "1");
      return send_problem(res, 503,
                          outcome.detail.empty() ? "the preview queue is full; retry shortly" : outcome.detail);
  }
}

std::shared_ptr<const std::vector<float>> RockService::occlusion_for(const rock::Mesh& mesh, const std::string& key) {
  if (auto hit = occlusions_.get(key)) return hit;
  // Computed on the HTTP worker, not the render thread; two workers may race to the same key,
  // which costs one computation twice and nothing else.
  auto occlusion = std::make_shared<const std::vector<float>>(rock::vertex_occlusion(mesh));
  occlusions_.put(key, occlusion);
  return occlusion;
}

RockService::Made<rock::Mesh> RockService::mesh_for(const rock::Params& params, const std::string& key) {
  if (auto hit = meshes_.get(key)) return {std::move(hit)};
  auto flight = mesh_flights_.run(
      key,
      [&]() -> Made<rock::Mesh> {
        Admission::Slot slot =
            admission_.acquire(config_.queue_wait, work_estimate(rock::triangle_count(params), Work::mesh));
        if (!slot) return {nullptr, overloaded().kind};
        const auto start = Clock::now();
        auto mesh = std::make_shared<const rock::Mesh>(rock::generate(params));
        metrics_.count_generation(seconds_since(start));
        meshes_.put(key, mesh);
        return {std::move(mesh)};
      },
      config_.flight_wait);
  return flight.value ? *flight.value : Made<rock::Mesh>{nullptr, Outcome::Kind::timed_out};
}

std::optional<RockService::RockRequest> RockService::accept_rock(std::span<const rock::RawParam> raw,
                                                                 httplib::Response& res) const {
  const auto parsed = rock::parse_params(raw);
  if (!parsed) {
    send_problem(res, 400, parsed.error().detail, parsed.error().param);
    return std::nullopt;
  }
  const rock::Params& params = parsed.value();
  const auto tris = rock::triangle_count(params);
  const int pixels = rock::texture_pixels(params.textures);
  if (pixels > config_.max_texture_pixels) {
    send_problem(res, 400,
                 config_.max_texture_pixels == 0
                     ? std::string("this server bakes no textures (--max-textures 0)")
                     : "textures=" + std::to_string(pixels) + " is more than this server bakes (at most " +
                           std::to_string(config_.max_texture_pixels) + ", --max-textures / --memory-mb)",
                 "textures");
    return std::nullopt;
  }
  if (tris <= config_.max_triangles) {
    if ((params.lod == 0 && !params.lods) || makes_levels(params))
      return RockRequest{params, rock::canonical_key(params), tris, pixels};
    send_problem(res, 400,
                 std::string(params.lod > 0 ? "lod" : "lods") + " is for simplified rocks of at most " +
                     std::to_string(config_.max_lod_triangles) + " triangles on this server (--max-lod-triangles); " +
                     (params.method == rock::Method::chip ? "this one's parameters allow up to " : "this one has ") +
                     std::to_string(tris),
                 params.lod > 0 ? "lod" : "lods");
    return std::nullopt;
  }
  const std::string limit =
      " triangles; this server allows at most " + std::to_string(config_.max_triangles) + " (--max-triangles)";
  if (params.method == rock::Method::chip)
    send_problem(res, 400,
                 "unit=" + rock::format_number(params.unit) + " may make up to " + std::to_string(tris) + limit +
                     ": use a larger unit",
                 "unit");
  else
    send_problem(res, 400,
                 "iterations=" + std::to_string(params.iterations) + " with base=" +
                     std::string(rock::to_string(params.base)) + " makes " + std::to_string(tris) + limit,
                 "iterations");
  return std::nullopt;
}

std::optional<RockService::RockRequest> RockService::accept_query(const httplib::Request& req,
                                                                  httplib::Response& res) const {
  const auto raw = parse_query(req.target);
  if (!raw) {
    send_problem(res, 400, raw.error().detail, raw.error().param);
    return std::nullopt;
  }
  return accept_rock(raw.value(), res);
}

// Previews and textured rocks need the render pool: without it they are a 503 that says why
// (meshes are still served). False when it answered.
bool RockService::renderer_ready(httplib::Response& res, const std::string& what) const {
  if (renderer_ && renderer_->ready()) return true;
  res.set_header("Retry-After", "60");
  send_problem(res, 503,
               renderer_
                   ? "the renderer, which makes " + what + ", is unavailable: " + renderer_->failure()
                   : "the renderer, which makes " + what + ", is disabled (--no-renderer); meshes are still served");
  return false;
}

void RockService::handle_rock(const httplib::Request& req, httplib::Response& res, RequestScope& scope) {
  auto raw = parse_query(req.target);
  if (!raw) return send_problem(res, 400, raw.error().detail, raw.error().param);
  bool has_format = false;
  for (const auto& [name, value] : raw.value()) has_format |= name == "format";
  if (!has_format) {
    const auto negotiated = format_from_accept(req.get_header_value("Accept"));
    if (!negotiated)
      return send_problem(
          res, 406, "Accept names no format rockd makes: model/gltf-binary, model/gltf+json or model/obj", "format");
    raw.value().emplace_back("format", std::string(rock::to_string(*negotiated)));
  }
  const auto accepted = accept_rock(raw.value(), res);
  if (!accepted) return;
  const RockRequest& rock = *accepted;

  const std::string identity_key = rock.key.hex() + "." + std::string(rock::file_extension(rock.params.format));
  const bool want_gzip =
      rock.params.format != rock::Format::glb && accepts_gzip(req.get_header_value("Accept-Encoding"));
  res.set_header("Vary", "Accept, Accept-Encoding");
  res.set_header("X-Rock-Key", rock.key.hex());

  // The ETag follows from the parameters alone, so a revalidation costs no generation at all.
  const std::string etag = "\"" + identity_key + (want_gzip ? ".gz" : "") + "\"";
  if (etag_matches(req.get_header_value("If-None-Match"), etag)) {
    res.set_header("ETag", etag);
    res.set_header("Cache-Control", kImmutable);
    res.set_header("X-Cache", "HIT");  // answered from the parameters alone: nothing was made
    res.status = 304;
    return;
  }
  // After the revalidation: a client that holds the bytes needs no renderer.
  if (rock.texture_pixels > 0 && !renderer_ready(res, "textured rocks")) return;

  const Work work = rock.params.format == rock::Format::obj    ? Work::obj
                    : rock.params.format == rock::Format::gltf ? Work::gltf
                                                               : Work::glb;
  auto identity = [&] {
    return serve_made(scope, cache_, identity_key, rock,
                      // lods=true: levels 1–4 add fewer triangles than level 0 has.
                      work_estimate(rock.params.lods ? 2 * rock.triangles : rock.triangles, work) +
                          texture_work(rock.texture_pixels) + bake_source_work(rock.params),
                      [&](const MeshPtr& mesh) { return rock_file(rock, mesh, identity_key); });
  };
  if (!want_gzip) return answer(req, res, scope, identity());
  answer(req, res, scope, obtain(scope, cache_, identity_key + ".gz", [&]() -> Outcome {
           const Outcome plain = identity();
           if (!plain.ok()) return plain;
           // Compressing is work too: admitted by its memory (the compressed bytes twice at most,
           // and zlib's 256 KiB), and the identity bytes are read, not copied.
           const Admission::Slot slot =
               admission_.acquire(config_.queue_wait, plain.body->bytes.size() + (std::size_t{1} << 20));
           if (!slot) return overloaded();
           auto body = std::make_shared<Body>();
           body->content_type = plain.body->content_type;
           body->key = plain.body->key;
           body->filename = plain.body->filename;
           body->bytes = gzip(plain.body->bytes);
           body->encoding = "gzip";
           body->etag = "\"" + identity_key + ".gz\"";
           return {Outcome::Kind::made, std::move(body)};
         }));
}

// The rock's file: the mesh encoded, or for textured rocks the atlas and vertex buffer here, the
// bake on a render thread, then the PNGs and the file here again.
RockService::Outcome RockService::rock_file(const RockRequest& rock, const MeshPtr& mesh,
                                            const std::string& identity_key) {
  const rock::Params& params = rock.params;
  auto body = std::make_shared<Body>();
  if (rock.texture_pixels == 0) {
    body->bytes = rock::encode_rock(*mesh, params);
  } else {
    PoolBaker baker(*renderer_, mesh, occlusion_for(*mesh, rock.key.hex()), config_.render_wait);
    auto textured = rock::encode_textured_rock(*mesh, params, baker);
    if (!textured) return render_trouble(baker.outcome, baker.detail, "textures " + identity_key);
    body->bytes = std::move(*textured);
  }
  body->content_type = std::string(rock::mime_type(params.format));
  body->etag = "\"" + identity_key + "\"";
  body->key = rock.key.hex();
  body->filename = "rock-" + identity_key;
  return {Outcome::Kind::made, std::move(body)};
}

namespace {
// Zingg's description of the rock: principal extents L ≥ I ≥ S (metres), their ratios, class, ψ.
nlohmann::json shape_json(const rock::ShapeStats& s) {
  nlohmann::json axes = nlohmann::json::array();
  for (const rock::Vec3& a : s.axes) axes.push_back({a.x, a.y, a.z});
  return {{"extents", {s.extents[0], s.extents[1], s.extents[2]}},
          {"axes", axes},
          {"i_over_l", s.i_over_l},
          {"s_over_i", s.s_over_i},
          {"zingg", rock::to_string(s.zingg)},
          {"sphericity", s.sphericity}};
}

}  // namespace

bool RockService::makes_levels(const rock::Params& params) const {
  // A rock's own hierarchy is cheap at any size; the cap is for the simplifier's levels.
  return rock::levels_from_hierarchy(params) || rock::triangle_count(params) <= config_.max_lod_triangles;
}

nlohmann::json RockService::lods_json(const rock::Params& params, const std::string& host) {
  if (params.lods && rock::texture_pixels(params.textures) > 0) return embedded_lods_json(params, host);
  rock::Params full = params;
  full.lod = 0;
  nlohmann::json out = nlohmann::json::array();
  // Over the LOD budget the levels are not made: the list is empty, as the links would be refused.
  if (!makes_levels(full)) return out;
  const auto mesh = mesh_for(full, rock::canonical_key(full).hex()).value;
  if (!mesh) return out;
  const auto chain = rock::rock_lods(*mesh, full, rock::kMaxLod);
  for (std::size_t level = 0; level < chain.size(); ++level) {
    rock::Params at = full;
    at.lod = static_cast<int>(level);
    out.push_back({{"lod", level},
                   {"triangles", chain[level].mesh.triangles.size()},
                   {"error", chain[level].error},
                   {"glb", "http://" + host + "/rock?" + canonical_query(at) + "&format=glb"}});
  }
  return out;
}

// A textured file with lods=true carries levels of its own: simplified over its textured vertex
// buffer so that all share its atlas and maps (seam_preserving_lods), not the full rock's chain
// that lod=n links to. So these are listed as the file has them: its nodes, the triangles and
// error of each, and the file itself as the link.
nlohmann::json RockService::embedded_lods_json(const rock::Params& params, const std::string& host) {
  nlohmann::json out = nlohmann::json::array();
  const rock::CanonicalKey key = rock::canonical_key(params);
  const auto mesh = mesh_for(params, key.hex()).value;
  if (!mesh) return out;
  const rock::PreparedRock rock = rock::prepare_rock(*mesh, params);
  const std::string glb = "http://" + host + "/rock?" + canonical_query(params) + "&format=glb";
  const std::string node = "rock-" + key.hex() + "_LOD";
  out.push_back({{"lod", params.lod},
                 {"node", node + "0"},
                 {"triangles", rock.vb.indices.size() / 3},
                 {"error", 0.0},
                 {"glb", glb}});
  for (std::size_t i = 0; i < rock.info.lods.size(); ++i)
    out.push_back({{"lod", params.lod + static_cast<int>(i) + 1},
                   {"node", node + std::to_string(i + 1)},
                   {"triangles", rock.info.lods[i].indices.size() / 3},
                   {"error", rock.lod_errors[i]},
                   {"glb", glb}});
  return out;
}

void RockService::handle_rock_json(const httplib::Request& req, httplib::Response& res, RequestScope& scope) {
  const auto accepted = accept_query(req, res);
  if (!accepted) return;
  const RockRequest& rock = *accepted;
  const std::string host = link_host(req, config_.public_host);
  res.set_header("X-Rock-Key", rock.key.hex());
  const Outcome got =
      serve_made(scope, cache_, rock.key.hex() + ".json@" + host, rock, work_estimate(rock.triangles, Work::json),
                 [&](const MeshPtr& mesh) { return rock_metadata(rock, *mesh, host); });
  if (got.ok()) res.set_header("Vary", "Host");
  answer(req, res, scope, got);
}

// /rock.json's body: the key, the parameters, the measures of the mesh, its levels and links.
RockService::Outcome RockService::rock_metadata(const RockRequest& rock, const rock::Mesh& mesh,
                                                const std::string& host) {
  const rock::Params& params = rock.params;
  const rock::MeshStats s = rock::mesh_stats(mesh);
  const std::string base = "http://" + host;
  const std::string q = canonical_query(params);
  nlohmann::json j = {
      {"key", rock.key.hex()},
      {"canonical", rock.key.text},
      {"params", rock_params_json(params)},
      {"vertices", mesh.positions.size()},
      {"triangles", mesh.triangles.size()},
      {"bbox", {{"min", {s.min.x, s.min.y, s.min.z}}, {"max", {s.max.x, s.max.y, s.max.z}}}},
      {"area", s.area},
      {"volume", s.volume},
      {"shape", shape_json(rock::shape_stats(mesh))},
      {"physics", rock::rigid_body(mesh, params.density)},  // rock/physics_json.hpp
      {"lods", lods_json(params, host)},
      {"links",
       {{"glb", base + "/rock?" + q + "&format=glb"},
        {"gltf", base + "/rock?" + q + "&format=gltf"},
        {"obj", base + "/rock?" + q + "&format=obj"},
        {"preview", base + "/rock/preview.png?" + q}}},
  };
  if (rock.texture_pixels > 0) {
    j["links"].erase("obj");                                     // OBJ has no place for the maps
    const rock::UvAtlas atlas = rock::file_atlas(mesh, params);  // the file's own, as the GLB carries it
    const rock::AtlasStats stats = rock::atlas_stats(mesh, atlas);
    j["atlas"] = {{"texture_size", rock.texture_pixels},        {"charts", stats.charts},
                  {"utilisation", stats.utilisation},           {"density_within_half_to_double", stats.density_within},
                  {"density_spread", stats.density_spread},     {"max_stretch", stats.max_stretch},
                  {"texels_per_metre", atlas.texels_per_metre}, {"padding_texels", atlas.padding_texels}};
    // The finer rock the normal map is baked from (rock/normal_transfer.hpp); none when it is
    // this mesh itself. Its preview is what the maps show.
    if (const std::optional<rock::BakeSource> source = rock::bake_source(params, mesh.triangles.size())) {
      rock::Params shown = source->params;
      shown.textures = rock::TextureSize::none;
      const std::string sq = canonical_query(shown);
      const bool chip = shown.method == rock::Method::chip;
      j["atlas"]["normal_map_source"] = {
          {"method", rock::to_string(shown.method)},
          {chip ? "subdivisions" : "iterations", chip ? shown.subdivisions : shown.iterations},
          {"triangles", source->triangles}};
      // Its preview, where this server draws rocks that large (a chipped rock's by its bound).
      if (rock::triangle_count(shown) <= config_.max_triangles)
        j["atlas"]["normal_map_source"]["preview"] = base + "/rock/preview.png?" + sq;
    } else {
      j["atlas"]["normal_map_source"] = nullptr;
    }
  }
  auto body = std::make_shared<Body>();
  body->bytes = j.dump(2) + "\n";
  body->content_type = "application/json";
  // The links name the host, so each host's body is its own representation with its own tag.
  body->etag = "\"" + rock.key.hex() + ".json-" + rock::hex16(rock::hash_text(host)).substr(0, 8) + "\"";
  body->key = rock.key.hex();
  return {Outcome::Kind::made, std::move(body)};
}

// The collider alone, for physics engines on the server side: collider=hull (also when the query
// leaves it at none) or box, as plain arrays or as OBJ.
void RockService::handle_collider(const httplib::Request& req, httplib::Response& res, RequestScope& scope) {
  const auto accepted = accept_query(req, res);
  if (!accepted) return;
  const RockRequest& rock = *accepted;
  const rock::ColliderKind kind =
      rock.params.collider == rock::ColliderKind::none ? rock::ColliderKind::hull : rock.params.collider;
  const bool obj = req.path.ends_with(".obj");
  // hull_vertices is in the key only under collider=hull; the route's default kind needs it too.
  const std::string name = std::string(".collider-") + std::string(rock::to_string(kind)) +
                           (kind == rock::ColliderKind::hull ? std::to_string(rock.params.hull_vertices) : "") +
                           (obj ? ".obj" : ".json");
  res.set_header("X-Rock-Key", rock.key.hex());
  answer(req, res, scope,
         serve_made(scope, cache_, rock.key.hex() + name, rock, work_estimate(rock.triangles, Work::collider),
                    [&](const MeshPtr& mesh) { return collider_file(rock, *mesh, kind, obj, name); }));
}

RockService::Outcome RockService::collider_file(const RockRequest& rock, const rock::Mesh& mesh,
                                                rock::ColliderKind kind, bool obj, const std::string& name) {
  const rock::Collider c = rock::make_collider(mesh, kind, rock.params.hull_vertices);
  auto body = std::make_shared<Body>();
  body->bytes = obj ? rock::encode_collider_obj(c, kind, rock.key) : rock::encode_collider_json(c, kind, rock.key);
  body->content_type = obj ? "model/obj" : "application/json";
  body->etag = "\"" + rock.key.hex() + name + "\"";
  body->key = rock.key.hex();
  return {Outcome::Kind::made, std::move(body)};
}

nlohmann::json RockService::renderer_state() const {
  if (!renderer_) return {{"state", "disabled"}, {"reason", "started with --no-renderer"}};
  if (!renderer_->ready()) return {{"state", "unavailable"}, {"reason", renderer_->failure()}};
  return {{"state", "ready"},
          {"platform", renderer_->platform()},
          {"vendor", renderer_->vendor()},
          {"renderer", renderer_->renderer()},
          {"threads", renderer_->threads()},
          {"noise_ms", renderer_->noise_ms()}};
}

void RockService::handle_healthz(const httplib::Request&, httplib::Response& res, RequestScope&) {
  const auto c = cache_.stats();
  const auto pc = previews_.stats();
  const nlohmann::json j = {
      {"status", "ok"},
      {"version", rock::kRockdVersion},
      {"generator", rock::kGeneratorVersion},
      {"uptime_s", seconds_since(started_)},
      {"cache",
       {{"entries", c.entries}, {"bytes", c.bytes}, {"capacity", c.capacity}, {"hits", c.hits}, {"misses", c.misses}}},
      {"generation",
       {{"inflight", admission_.inflight()}, {"queued", admission_.queued()}, {"total", metrics_.generations()}}},
      {"renderer", renderer_state()},
      {"previews", {{"entries", pc.entries}, {"bytes", pc.bytes}, {"capacity", pc.capacity}}},
      {"memory", memory_json()},
      {"connections", connections_json()},
  };
  res.set_header("Cache-Control", "no-store");
  res.set_content(j.dump(2) + "\n", "application/json");
}

nlohmann::json RockService::memory_json() const {
  const auto& m = config_.memory;
  return {{"budget", config_.memory_budget_bytes},
          {"resident", resident_bytes()},
          {"anonymous", anonymous_resident_bytes()},
          {"renderer", m.renderer},
          {"work_reserve", m.work},
          {"bodies_being_sent", bodies_outside_caches()},
          {"caches",
           {{"bodies", {{"bytes", cache_.stats().bytes}, {"capacity", m.bodies}}},
            {"meshes", {{"bytes", meshes_.stats().bytes}, {"capacity", m.meshes}}},
            {"occlusions", {{"bytes", occlusions_.stats().bytes}, {"capacity", m.occlusions}}},
            {"previews", {{"bytes", previews_.stats().bytes}, {"capacity", m.previews}}}}}};
}

nlohmann::json RockService::connections_json() const {
  if (gate_ == nullptr) return nullptr;
  const GateStats g = gate_->gate_stats();
  return {{"waiting_bytes", g.waiting_bytes},
          {"open", g.open},
          {"waiting", g.waiting},
          {"accepted", g.accepted},
          {"refused", g.refused},
          {"head_timeouts", g.head_timeouts},
          {"oversize_heads", g.oversize_heads},
          {"malformed_heads", g.malformed_heads},
          {"writing", g.writing},
          {"write_timeouts", g.write_timeouts},
          {"served_inline", g.served_inline},
          {"deferred", g.deferred},
          {"limit", gate_->gate_config().max_connections}};
}

void RockService::handle_metrics(const httplib::Request&, httplib::Response& res, RequestScope&) {
  Metrics::Snapshot s{};
  s.bodies = cache_.stats();
  s.previews = previews_.stats();
  s.meshes = meshes_.stats();
  s.occlusions = occlusions_.stats();
  s.inflight = admission_.inflight();
  s.queued = admission_.queued();
  s.uptime_seconds = seconds_since(started_);
  s.resident_bytes = resident_bytes();
  s.anonymous_bytes = anonymous_resident_bytes();
  s.budget_bytes = config_.memory_budget_bytes;
  if (gate_ != nullptr) s.gate = gate_->gate_stats();
  res.set_header("Cache-Control", "no-store");
  res.set_content(metrics_.prometheus_text(s), "text/plain; version=0.0.4; charset=utf-8");
}

void RockService::handle_openapi(const httplib::Request&, httplib::Response& res, RequestScope&) {
  res.set_header("Cache-Control", "public, max-age=3600");
  res.set_content(std::string(embedded::openapi_yaml), "application/yaml");
}

void RockService::handle_params(const httplib::Request&, httplib::Response& res, RequestScope&) {
  // The schema changes only with the binary and the server's limits: cacheable for a while,
  // revalidated by a tag of its bytes.
  res.set_header("Cache-Control", "public, max-age=3600");
  res.set_header("ETag", params_etag_);
  res.set_content(params_body_, "application/json");
}

void RockService::handle_preview(const httplib::Request& req, httplib::Response& res, RequestScope& scope) {
  auto raw = parse_query(req.target);
  if (!raw) return send_problem(res, 400, raw.error().detail, raw.error().param);
  const auto [mesh_raw, preview_raw] = rock::render::split_preview_params(raw.value());
  const auto accepted = accept_rock(mesh_raw, res);
  if (!accepted) return;
  const RockRequest& rock = *accepted;
  const auto preview = rock::render::parse_preview_params(preview_raw, rock.params);
  if (!preview) return send_problem(res, 400, preview.error().detail, preview.error().param);
  const rock::render::PreviewParams& view = preview.value();

  // The preview's key extends the rock's: same rock, same view, same bytes.
  const std::string cache_key =
      rock.key.hex() + "-" +
      rock::hex16(rock::hash_text(rock.key.text + "#" + rock::render::preview_canonical_text(view))) + ".png";
  res.set_header("X-Rock-Key", rock.key.hex());
  const std::string etag = "\"" + cache_key + "\"";
  if (etag_matches(req.get_header_value("If-None-Match"), etag)) {
    res.set_header("ETag", etag);
    res.set_header("Cache-Control", kImmutable);
    res.set_header("X-Cache", "HIT");
    res.status = 304;
    return;
  }
  if (!renderer_ready(res, "previews")) return;
  std::size_t work = work_estimate(rock.triangles, Work::preview) + preview_pixels_work(view.width, view.height);
  // A textured rock's preview bakes its file's maps first: the file's work, or the drawing with
  // the maps held (3 images and their mip-mapped textures), whichever is more at its peak.
  if (view.draws_maps())
    work = std::max(
        work_estimate(rock.triangles, Work::glb) + texture_work(rock.texture_pixels) + bake_source_work(rock.params),
        work + maps_work(rock.texture_pixels));
  answer(req, res, scope, serve_made(scope, previews_, cache_key, rock, work, [&](const MeshPtr& mesh) {
           return preview_image(rock, mesh, view, cache_key);
         }));
}

RockService::Outcome RockService::preview_image(const RockRequest& rock, const MeshPtr& mesh,
                                                const rock::render::PreviewParams& view, const std::string& cache_key) {
  std::shared_ptr<const rock::TexturedSurface> textured;
  if (view.draws_maps())  // the file's surface, made here; its bake and drawing on a render thread
    textured = std::make_shared<const rock::TexturedSurface>(*rock::textured_surface(*mesh, rock.params));
  auto result = renderer_->render(mesh, view, config_.render_wait,
                                  view.drawn_material() ? occlusion_for(*mesh, rock.key.hex()) : nullptr,
                                  std::move(textured), rock::render::bake_params(rock.params));
  if (result.outcome != rock::render::RenderOutcome::ok)
    return render_trouble(result.outcome, result.detail, "preview " + cache_key);
  auto body = std::make_shared<Body>();
  body->bytes = std::move(result.png);
  body->content_type = "image/png";
  body->etag = "\"" + cache_key + "\"";
  body->key = rock.key.hex();
  body->filename = "rock-" + cache_key;
  return {Outcome::Kind::made, std::move(body)};
}

void RockService::handle_gallery(const httplib::Request&, httplib::Response& res, RequestScope&) {
  res.set_header("Cache-Control", "no-cache");
  res.set_content(std::string(embedded::gallery_html), "text/html; charset=utf-8");
}

void RockService::handle_vendor(const httplib::Request& req, httplib::Response& res, RequestScope& scope) {
  // The path as the client wrote it (req.target), not httplib's decoding of it: "%00", "%2e%2e"
  // or any other escape names no file here.
  const std::string_view target = std::string_view(req.target).substr(0, req.target.find('?'));
  const std::string* file = vendor_ ? vendor_->find(target.substr(kVendorPrefix.size())) : nullptr;
  if (file == nullptr) return send_problem(res, 404, "no route " + req.path.substr(0, 200));
  res.set_header("Cache-Control", "public, max-age=86400");
  // Sent from the loaded file itself, which lives as long as the service (an owner that owns nothing).
  scope.keep_until_sent(std::shared_ptr<const void>(std::shared_ptr<void>(), file));
  res.set_content_provider(file->size(), "text/javascript; charset=utf-8",
                           [file](std::size_t offset, std::size_t length, httplib::DataSink& sink) {
                             sink.write(file->data() + offset, length);
                             return true;
                           });
}

void RockService::record(const httplib::Request& req, const httplib::Response& res, double seconds) {
  metrics_.count_request(route_of(req.path), res.status, seconds);
}

GateConfig gate_config(const ServiceConfig& config) {
  GateConfig gate;
  gate.workers = std::max<std::size_t>(1, config.threads);
  gate.max_connections = config.max_connections;
  gate.max_waiting_bytes = config.max_waiting_head_bytes;
  gate.head_timeout = std::chrono::seconds(config.read_timeout_s);
  gate.read_timeout = std::chrono::seconds(config.read_timeout_s);
  gate.write_timeout = std::chrono::seconds(config.write_timeout_s);
  gate.keep_alive_timeout = std::chrono::seconds(config.keep_alive_timeout_s);
  gate.keep_alive_max = config.keep_alive_max;
  return gate;
}

void RockService::install(GatedServer& server) {
  gate_ = &server;
  server.set_inline_filter([](std::string_view, std::string_view path) {
    return std::any_of(std::begin(kRoutes), std::end(kRoutes),
                       [&](const Route& r) { return r.inline_ok && path == r.path; });
  });
  server.set_access_logger([this](const httplib::Request& q, const httplib::Response& r, RequestScope& scope) {
    const double seconds = scope.routed_at ? seconds_since(*scope.routed_at) : 0.0;
    if (scope.routed_at) --active_;
    if (scope.deferred()) return;  // the worker that serves it records it
    record(q, r, seconds);
    // The access line waits for the answer to leave, so that it records the bytes really sent.
    if (config_.access_log) scope.when_sent(access_line(q, r, seconds));
  });

  // three.js for the gallery's 3D view, from the npm package (no CDN: the gallery works offline):
  // only the modules it loads, from memory (handle_vendor).
  if (!config_.three_dir.empty()) {
    std::string error;
    vendor_ = VendorFiles::load(config_.three_dir, error);
    if (!vendor_)
      log_event("three.js at " + config_.three_dir + " is incomplete (" + error + "); the gallery's 3D view is off",
                LogLevel::warn);
  }

  // Every other method: 405 on a known route (with Allow), 404 elsewhere; OPTIONS is CORS preflight.
  // These take a content reader so that httplib does not wait for a body first; since the body
  // is never read, the connection closes after the answer.
  auto not_allowed = [](const httplib::Request& q, httplib::Response& r, const httplib::ContentReader&) {
    r.set_header("Connection", "close");
    if (route_of(q.path) == "other") return send_problem(r, 404, "no route " + q.path.substr(0, 200));
    r.set_header("Allow", "GET, HEAD, OPTIONS");
    send_problem(r, 405, q.method + " is not allowed on " + q.path + "; use GET or HEAD");
  };
  server.Post(".*", not_allowed);
  server.Put(".*", not_allowed);
  server.Patch(".*", not_allowed);
  server.Delete(".*", not_allowed);
  server.Options(".*", [](const httplib::Request& q, httplib::Response& r) {
    if (route_of(q.path) == "other") return send_problem(r, 404, "no route " + q.path.substr(0, 200));
    r.status = 204;
    r.set_header("Allow", "GET, HEAD, OPTIONS");
    r.set_header("Access-Control-Allow-Methods", "GET, HEAD, OPTIONS");
    r.set_header("Access-Control-Allow-Headers", "Accept, Accept-Encoding, If-None-Match");
    r.set_header("Access-Control-Max-Age", "86400");
  });

  server.set_router([this](const httplib::Request& q, httplib::Response& r, RequestScope& scope) {
    ++active_;
    if (draining_) {
      r.set_header("Connection", "close");
      r.set_header("Retry-After", "1");
      send_problem(r, 503, "rockd is shutting down");
      return true;
    }
    r.set_header("Access-Control-Allow-Origin", "*");
    r.set_header("Access-Control-Expose-Headers", "ETag, X-Cache, X-Rock-Key, Content-Disposition");
    // GET and HEAD take no body: a request that sends one is malformed, not ignored.
    const bool has_body = !q.body.empty() || q.has_header("Transfer-Encoding") ||
                          (q.has_header("Content-Length") && q.get_header_value("Content-Length") != "0");
    if ((q.method == "GET" || q.method == "HEAD") && has_body) {
      send_problem(r, 400, q.method + " takes no request body");
      return true;
    }
    if (q.method == "GET" || q.method == "HEAD") {
      for (const Route& route : kRoutes)
        if (q.path == route.path) {
          (this->*route.handler)(q, r, scope);
          return true;
        }
      if (q.path.starts_with(kVendorPrefix)) {
        handle_vendor(q, r, scope);
        return true;
      }
    }
    return false;
  });
  server.set_error_handler([](const httplib::Request& q, httplib::Response& r) {
    if (!r.body.empty() || r.status == 304) return;
    // httplib's bare 400s are malformed requests: over-long header lines never reach it (the
    // gate answers them 431), so a 400 here is a 400, as nginx would say.
    switch (r.status) {
      case 404:
        return send_problem(r, 404, "no route " + q.path.substr(0, 200));
      case 413:
        return send_problem(r, 413, "rockd accepts no request bodies");
      case 414:
        return send_problem(r, 414, "the request target is too long");
      default:
        return send_problem(r, r.status, "the request could not be served");
    }
  });
  server.set_exception_handler([](const httplib::Request& q, httplib::Response& r, std::exception_ptr ep) {
    std::string what = "unknown exception";
    try {
      if (ep) std::rethrow_exception(ep);
    } catch (const std::exception& e) {
      what = e.what();
    } catch (...) {
    }
    log_event("unhandled exception on " + q.method + " " + q.path + ": " + what, LogLevel::error);
    send_problem(r, 500, "internal error; it has been logged");
  });
}

}  // namespace rockd
