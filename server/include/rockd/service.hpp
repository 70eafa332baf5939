// rockd/service.hpp — the HTTP routes of rockd over one generation core (api/openapi.yaml).
//
// RockService owns the caches, the admission control and the metrics, and installs its routes
// on an httplib::Server. Handlers are plain functions of (Request, Response), so tests can call
// them without sockets as well as through a real server on loopback.
#pragma once

#include <httplib.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>

#include "rock/canonical_key.hpp"
#include "rock/collider.hpp"
#include "rock/params.hpp"
#include "rock/render/preview_params.hpp"
#include "rock/render/render_pool.hpp"
#include "rockd/admission.hpp"
#include "rockd/gated_server.hpp"
#include "rockd/lru_cache.hpp"
#include "rockd/memory_budget.hpp"
#include "rockd/metrics.hpp"
#include "rockd/single_flight.hpp"
#include "rockd/vendor_files.hpp"

namespace rockd {

// The shares of the default budget (512 MiB, no renderer counted).
MemoryShares default_memory();

struct ServiceConfig {
  // The caches' sizes: by default share_memory() of a 512 MiB budget (rockd/memory_budget.hpp).
  MemoryShares memory = default_memory();
  std::size_t memory_budget_bytes = std::size_t{512} << 20;
  std::chrono::milliseconds render_wait{15000};  // longest wait for a preview
  std::string three_dir;                         // three.js package for the gallery's 3D view ("" = none)
  std::uint64_t max_triangles = 400'000;
  // Largest textures= baked (0: none); main() lowers the default to what the work reserve holds.
  int max_texture_pixels = 2048;
  // Simplified levels of detail (lod > 0, lods=true, /rock.json "lods" of a chipped rock below
  // subdivisions 2, or inflation below iterations 3) only for rocks up to this many triangles
  // (by their parameters' bound); a subdivided rock's come from its hierarchy at any size. By
  // default --max-triangles: levels for every rock the server makes (main.cpp).
  std::uint64_t max_lod_triangles = 400'000;
  std::size_t max_inflight = 2;                  // generations at once
  std::size_t queue = 64;                        // requests waiting for a generation slot before 503
  std::chrono::milliseconds queue_wait{5000};    // longest wait for a slot
  std::chrono::milliseconds flight_wait{30000};  // longest wait for someone else's generation
  std::string public_host = "127.0.0.1:8080";    // for absolute links when Host is unusable

  // Connection limits, set explicitly instead of the library's compile-time defaults.
  // HTTP worker threads. They only ever see requests whose head has arrived (GatedServer):
  // idle, slow and keep-alive connections wait in the gate, so this bounds requests being
  // served at once (including those waiting for a generation or a preview), not clients.
  std::size_t threads = 64;
  std::size_t max_connections = 10000;             // open at once, beyond which a connection gets 503
  std::size_t max_waiting_head_bytes = 32u << 20;  // unfinished heads held by the gate, in all
  int read_timeout_s = 10;                         // the whole request head within this, and each read of a body
  int write_timeout_s = 10;
  std::size_t keep_alive_max = 1000;  // requests per connection (each reconnect may wait for a free worker)
  int keep_alive_timeout_s = 5;
  bool access_log = true;
};

class RockService {
 public:
  // `renderer` null means previews are disabled (--no-renderer); a pool that is not ready means
  // the renderer could not start. Either way meshes are served and previews answer 503.
  explicit RockService(ServiceConfig config, std::shared_ptr<rock::render::RenderPool> renderer = nullptr);

  // Routes, error and exception handlers, CORS preflight, 405s, limits and the access log.
  // The server's gate figures appear in /metrics and /healthz.
  void install(GatedServer& server);

  void handle_rock(const httplib::Request& req, httplib::Response& res, RequestScope& scope);
  void handle_rock_json(const httplib::Request& req, httplib::Response& res, RequestScope& scope);
  void handle_healthz(const httplib::Request& req, httplib::Response& res, RequestScope& scope);
  void handle_metrics(const httplib::Request& req, httplib::Response& res, RequestScope& scope);
  void handle_openapi(const httplib::Request& req, httplib::Response& res, RequestScope& scope);
  void handle_params(const httplib::Request& req, httplib::Response& res, RequestScope& scope);
  void handle_preview(const httplib::Request& req, httplib::Response& res, RequestScope& scope);
  void handle_collider(const httplib::Request& req, httplib::Response& res, RequestScope& scope);
  void handle_gallery(const httplib::Request& req, httplib::Response& res, RequestScope& scope);
  // GET /vendor/three/<path>: one of the three.js modules the gallery's 3D view loads, or 404.
  void handle_vendor(const httplib::Request& req, httplib::Response& res, RequestScope& scope);

  // Counted by the access logger once the response is on its way.
  void record(const httplib::Request& req, const httplib::Response& res, double seconds);

  std::uint64_t generations() const { return metrics_.generations(); }

  // Graceful shutdown: from now on new requests get 503 with Connection: close, and the caller
  // waits for active_requests() to reach zero before stopping the server (httplib's stop()
  // would cut off bodies that are still being written).
  void begin_drain() {
    draining_ = true;
    if (gate_ != nullptr) gate_->begin_drain();
  }
  std::size_t active_requests() const { return active_.load(); }
  CacheStats cache_stats() const { return cache_.stats(); }
  CacheStats preview_cache_stats() const { return previews_.stats(); }
  // Bytes held by every cache together.
  std::size_t cached_bytes() const;
  // Bytes of bodies that no cache holds any more but a connection is still sending.
  std::size_t bodies_outside_caches() const;
  // Called about four times a second by rockd's housekeeping: gives freed heap memory back to
  // the kernel when the process holds more than its caches, the renderer and the work reserve.
  bool keep_memory_in_budget();

 private:
  // One request for a rock, computed once: its parameters, key and the figures its cost follows.
  struct RockRequest {
    rock::Params params;
    rock::CanonicalKey key;
    std::uint64_t triangles = 0;
    int texture_pixels = 0;
  };
  // What became of a request for a body. Every route maps it to HTTP in one place (answer()).
  struct Outcome {
    enum class Kind {
      hit,            // from the cache
      made,           // made now, or by a flight this request joined
      deferred,       // not cached, and this request runs on the gate: a worker makes it
      overloaded,     // no admission slot within --queue's wait (503, counted)
      timed_out,      // the flight making it did not finish within its wait (503)
      render_failed,  // the renderer's own trouble (500, logged once)
      render_busy,    // the renderer is unavailable, its queue full or its wait over (503)
    };
    Outcome(Kind k = Kind::made, BodyPtr b = nullptr, std::string d = {})
        : kind(k), body(std::move(b)), detail(std::move(d)) {}
    Kind kind;
    BodyPtr body;        // hit, made
    std::string detail;  // render_failed, render_busy: the renderer's words, the same for every waiter
    bool ok() const { return kind == Kind::hit || kind == Kind::made; }
  };
  template <class T>
  struct Made {  // a value made under admission, or why there is none
    Made(std::shared_ptr<const T> v = nullptr, Outcome::Kind why = Outcome::Kind::made)
        : value(std::move(v)), failure(why) {}
    std::shared_ptr<const T> value;
    Outcome::Kind failure;
  };
  // No slot for the work in time: counted.
  Outcome overloaded();
  // The body under `cache_key`: from the cache, from a flight already running, or made now by
  // `produce` (which must not throw on bad input: that is checked before).
  Outcome obtain(RequestScope& scope, LruCache<Body>& cache, const std::string& cache_key,
                 const std::function<Outcome()>& produce);
  // The one path of the rock routes: obtain(), where making means a slot for `work` bytes, the
  // rock's mesh, then `make` over it.
  using MeshPtr = std::shared_ptr<const rock::Mesh>;
  Outcome serve_made(RequestScope& scope, LruCache<Body>& cache, const std::string& cache_key, const RockRequest& rock,
                     std::size_t work, const std::function<Outcome(const MeshPtr&)>& make);
  // A render or bake that did not succeed, as an outcome (a failure is logged once, here).
  static Outcome render_trouble(rock::render::RenderOutcome outcome, const std::string& detail,
                                const std::string& what);
  // Sends the body, or the problem the outcome is.
  void answer(const httplib::Request& req, httplib::Response& res, RequestScope& scope, const Outcome& outcome) const;
  // The mesh of `params`: from the mesh cache, from a generation under way, or generated now
  // within the admission limits.
  Made<rock::Mesh> mesh_for(const rock::Params& params, const std::string& key);
  std::shared_ptr<const std::vector<float>> occlusion_for(const rock::Mesh& mesh, const std::string& key);
  // The bodies the rock routes make from a mesh.
  Outcome rock_file(const RockRequest& rock, const MeshPtr& mesh, const std::string& identity_key);
  Outcome rock_metadata(const RockRequest& rock, const rock::Mesh& mesh, const std::string& host);
  Outcome collider_file(const RockRequest& rock, const rock::Mesh& mesh, rock::ColliderKind kind, bool obj,
                        const std::string& name);
  Outcome preview_image(const RockRequest& rock, const MeshPtr& mesh, const rock::render::PreviewParams& view,
                        const std::string& cache_key);
  // /rock.json's "lods": every level's triangles, error (relative to the size) and link.
  nlohmann::json lods_json(const rock::Params& params, const std::string& host);
  nlohmann::json embedded_lods_json(const rock::Params& params, const std::string& host);
  // The rock, or nullopt after answering 400: malformed, out of range, or over --max-triangles
  // (naming iterations, or unit for method=chip), --max-textures or --max-lod-triangles.
  std::optional<RockRequest> accept_rock(std::span<const rock::RawParam> raw, httplib::Response& res) const;
  // Whether this server makes the levels of detail of the rock of `params` (lod=0): those from the
  // rock's own hierarchy at any size, simplified ones up to --max-lod-triangles.
  bool makes_levels(const rock::Params& params) const;
  // The same from the request's whole query (a 400 for a malformed one).
  std::optional<RockRequest> accept_query(const httplib::Request& req, httplib::Response& res) const;
  nlohmann::json renderer_state() const;
  bool renderer_ready(httplib::Response& res, const std::string& what) const;
  nlohmann::json memory_json() const;
  nlohmann::json connections_json() const;

  ServiceConfig config_;
  GatedServer* gate_ = nullptr;
  LruCache<Body> cache_, previews_;
  LruCache<rock::Mesh> meshes_;
  // Each previewed mesh's ambient occlusion, kept beside it (an eighth of the mesh cache's bytes:
  // 4 bytes per vertex against the mesh's 36 or more), so another view of a rock reuses it.
  LruCache<std::vector<float>> occlusions_;
  Admission admission_;
  SingleFlight<Outcome> flights_;
  SingleFlight<Made<rock::Mesh>> mesh_flights_;
  std::shared_ptr<rock::render::RenderPool> renderer_;
  std::optional<VendorFiles> vendor_;      // three.js for the gallery, when config_.three_dir has it
  std::string params_body_, params_etag_;  // GET /params.json, with this server's limits
  Metrics metrics_;
  std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
  std::atomic<bool> draining_{false};
  std::atomic<std::size_t> active_{0};
};

// The gate settings that match the service's connection limits.
GateConfig gate_config(const ServiceConfig& config);

// The route label of a path for metrics: one of the known routes, or "other".
std::string route_of(const std::string& path);

}  // namespace rockd
