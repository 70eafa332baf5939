// rockd — the procedural rock service. `rockd --help` lists every flag; each flag can also be
// set from the environment as ROCKD_<FLAG> (ROCKD_PORT=9000, ROCKD_CACHE_MB=512).
#include <httplib.h>
#include <malloc.h>
#include <signal.h>
#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <sys/socket.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <filesystem>
#include <thread>

#include "rock/canonical_key.hpp"
#include "rock/render/render_pool.hpp"
#include "rockd/logging.hpp"
#include "rockd/schema_json.hpp"
#include "rockd/service.hpp"

namespace {

// three.js for the gallery, found relative to the binary, never at a path compiled in: beside an
// installed rockd (bin/../share/rockd/three, as in the Docker image), or in the checkout a built
// rockd runs from (build/bin/../../tools/node_modules/three). "" when neither has it.
std::string find_three_dir() {
  std::error_code ec;
  const std::filesystem::path bin = std::filesystem::read_symlink("/proc/self/exe", ec).parent_path();
  if (ec) return "";
  for (const auto& candidate : {bin / "../share/rockd/three", bin / "../../tools/node_modules/three"})
    if (std::filesystem::exists(candidate / "build/three.module.js", ec))
      return std::filesystem::weakly_canonical(candidate, ec).string();
  return "";
}

}  // namespace

namespace {
// Runs the service until a signal drains it or listening fails; false on failure.
bool serve(const rockd::ServiceConfig& config, const std::shared_ptr<rock::render::RenderPool>& pool,
           const std::string& host, int port, std::size_t memory_mb, const sigset_t& signals);

// Everything rockd's flags set (each flag also from ROCKD_<FLAG>).
struct Flags {
  rockd::ServiceConfig config;
  std::string host = "127.0.0.1";
  int port = 8080;
  std::string log_level = "info", log_format = "text";
  bool no_renderer = false, print_params = false;
  std::size_t memory_mb = 512, bodies_mb = 0, meshes_mb = 0, previews_mb = 0;
  int max_textures = 0;
  rock::render::RenderPool::Options render;
};

// Where rockd listens and how many clients it serves at once.
void add_listen_flags(CLI::App& app, Flags& f) {
  const auto env = [](const char* n) { return std::string("ROCKD_") + n; };
  app.add_option("--host", f.host, "address to listen on")->envname(env("HOST"))->capture_default_str();
  app.add_option("--port", f.port, "TCP port (0 picks a free one)")
      ->envname(env("PORT"))
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  app.add_option("--threads", f.config.threads, "HTTP worker threads (requests served at once; idle clients take none)")
      ->envname(env("THREADS"))
      ->check(CLI::Range(1, 1024))
      ->capture_default_str();
  app.add_option("--max-connections", f.config.max_connections,
                 "open connections at once; more get 503 (also capped by the file descriptor limit)")
      ->envname(env("MAX_CONNECTIONS"))
      ->check(CLI::Range(1, 1 << 20))
      ->capture_default_str();
}

// What rockd makes and keeps: the memory budget, the largest work, generations at once.
void add_capacity_flags(CLI::App& app, Flags& f) {
  const auto env = [](const char* n) { return std::string("ROCKD_") + n; };
  app.add_option(
         "--memory-mb", f.memory_mb,
         "memory budget in MiB: renderer, caches and work in flight together (docs/operations.md: One memory budget)")
      ->envname(env("MEMORY_MB"))
      ->check(CLI::Range(16, 1 << 20))
      ->capture_default_str();
  app.add_option("--cache-mb", f.bodies_mb,
                 "body cache (GLB, glTF, OBJ, JSON) in MiB, instead of its share of the budget")
      ->envname(env("CACHE_MB"))
      ->check(CLI::Range(0, 1 << 20));
  app.add_option("--max-triangles", f.config.max_triangles,
                 "largest rock served, in triangles (larger is 400 naming iterations)")
      ->envname(env("MAX_TRIANGLES"))
      ->check(CLI::Range(1, 1 << 30))
      ->capture_default_str();
  app.add_option("--max-textures", f.max_textures,
                 "largest textures= baked, in pixels (0 = none); by default the largest of 256 … 2048 whose bake "
                 "fits the memory budget's work reserve beside the largest rock")
      ->envname(env("MAX_TEXTURES"))
      ->check(CLI::IsMember({0, 256, 512, 1024, 2048}));
  app.add_option("--max-lod-triangles", f.config.max_lod_triangles,
                 "largest rock whose levels of detail are simplified (lod, lods, /rock.json lods: method=chip below "
                 "subdivisions 2, and inflation below iterations 3), in triangles of level 0 (the parameters' "
                 "bound); a subdivided rock takes its own from the hierarchy at any size. Default: --max-triangles")
      ->envname(env("MAX_LOD_TRIANGLES"))
      ->check(CLI::Range(0, 1 << 30));
  f.config.max_inflight = std::max(1u, std::thread::hardware_concurrency());
  app.add_option("--max-inflight", f.config.max_inflight, "generations running at once")
      ->envname(env("MAX_INFLIGHT"))
      ->check(CLI::Range(1, 1024))
      ->capture_default_str();
  app.add_option("--queue", f.config.queue, "requests waiting for a generation before 503")
      ->envname(env("QUEUE"))
      ->check(CLI::Range(0, 100000))
      ->capture_default_str();
}

// How long clients may take.
void add_timeout_flags(CLI::App& app, Flags& f) {
  const auto env = [](const char* n) { return std::string("ROCKD_") + n; };
  app.add_option("--read-timeout", f.config.read_timeout_s, "seconds a client may take to send a request")
      ->envname(env("READ_TIMEOUT"))
      ->check(CLI::Range(1, 3600))
      ->capture_default_str();
  app.add_option("--write-timeout", f.config.write_timeout_s,
                 "seconds a client may take no byte of its answer before it is dropped")
      ->envname(env("WRITE_TIMEOUT"))
      ->check(CLI::Range(1, 3600))
      ->capture_default_str();
  app.add_option("--keep-alive-max", f.config.keep_alive_max, "requests per keep-alive connection")
      ->envname(env("KEEP_ALIVE_MAX"))
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  app.add_option("--keep-alive-timeout", f.config.keep_alive_timeout_s,
                 "seconds an idle keep-alive connection stays open")
      ->envname(env("KEEP_ALIVE_TIMEOUT"))
      ->check(CLI::Range(1, 3600))
      ->capture_default_str();
}

// Logging, the renderer, the preview and mesh caches, three.js.
void add_service_flags(CLI::App& app, Flags& f) {
  const auto env = [](const char* n) { return std::string("ROCKD_") + n; };
  app.add_option("--log-level", f.log_level, "trace, debug, info, warn, error, critical or off")
      ->envname(env("LOG_LEVEL"))
      ->capture_default_str();
  app.add_option("--log-format", f.log_format, "text or json")
      ->envname(env("LOG_FORMAT"))
      ->check(CLI::IsMember({"text", "json"}))
      ->capture_default_str();
  app.add_flag("--no-renderer", f.no_renderer, "start without the preview renderer")->envname(env("NO_RENDERER"));
  app.add_option("--render-threads", f.render.threads, "preview render threads, one GL context each")
      ->envname(env("RENDER_THREADS"))
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  app.add_option("--render-queue", f.render.queue, "previews waiting for a render thread before 503")
      ->envname(env("RENDER_QUEUE"))
      ->check(CLI::Range(0, 10000))
      ->capture_default_str();
  app.add_option("--preview-cache-mb", f.previews_mb, "preview cache in MiB, instead of its share of the budget")
      ->envname(env("PREVIEW_CACHE_MB"))
      ->check(CLI::Range(0, 1 << 20));
  app.add_option("--mesh-cache-mb", f.meshes_mb, "generated-mesh cache in MiB, instead of its share of the budget")
      ->envname(env("MESH_CACHE_MB"))
      ->check(CLI::Range(0, 1 << 20));
  app.add_option("--three-dir", f.config.three_dir,
                 "the three npm package, served at /vendor/three for the gallery's 3D view "
                 "(default: share/rockd/three beside the binary, or the checkout's tools/node_modules/three)")
      ->envname(env("THREE_DIR"));

  app.add_flag("--print-params", f.print_params, "print GET /params.json (the parameter schema) and exit");
}

// Every open connection is a file descriptor: take the hard limit, and keep the connection cap
// below it with room for caches, logs and the renderer.
void raise_file_limit(rockd::ServiceConfig& config) {
  rlimit files{};
  if (getrlimit(RLIMIT_NOFILE, &files) != 0) return;
  files.rlim_cur = files.rlim_max;
  setrlimit(RLIMIT_NOFILE, &files);
  getrlimit(RLIMIT_NOFILE, &files);
  const auto room = files.rlim_cur > 128 ? files.rlim_cur - 128 : 1;
  if (config.max_connections > room) {
    rockd::log_event("--max-connections " + std::to_string(config.max_connections) + " lowered to " +
                     std::to_string(room) + " (file descriptor limit " + std::to_string(files.rlim_cur) + ")");
    config.max_connections = room;
  }
}

// The preview renderer (null with --no-renderer), and what it took of the process's memory.
std::shared_ptr<rock::render::RenderPool> start_renderer(const Flags& f, rockd::MemoryRequest& memory) {
  if (f.no_renderer) {
    rockd::log_event("preview renderer disabled (--no-renderer); previews answer 503");
    return nullptr;
  }
  const std::size_t resident_before = rockd::resident_bytes(), anonymous_before = rockd::anonymous_resident_bytes();
  auto pool = std::make_shared<rock::render::RenderPool>(f.render);
  if (pool->ready())
    rockd::log_event("preview renderer ready: " + pool->renderer() + " (" + pool->vendor() + ", EGL " +
                     pool->platform() + " platform, " + std::to_string(pool->threads()) +
                     " thread(s); granite noise texture in " + std::to_string(static_cast<int>(pool->noise_ms())) +
                     " ms)");
  else
    rockd::log_event("preview renderer unavailable, serving meshes only: " + pool->failure());
  // Measured: Mesa's llvmpipe and the noise volumes are most of the fixed cost.
  const std::size_t resident = rockd::resident_bytes(), anonymous = rockd::anonymous_resident_bytes();
  memory.renderer_bytes = resident - std::min(resident, resident_before);
  memory.renderer_anonymous_bytes = anonymous - std::min(anonymous, anonymous_before);
  return pool;
}

// The memory plan (rockd::plan_memory) from the flags, into the config; false after saying why not.
bool apply_memory_plan(const CLI::App& app, Flags& f, rockd::MemoryRequest memory, bool renderer) {
  memory.budget_mb = f.memory_mb;
  if (app.count("--cache-mb")) memory.bodies_mb = f.bodies_mb;
  if (app.count("--mesh-cache-mb")) memory.meshes_mb = f.meshes_mb;
  if (app.count("--preview-cache-mb")) memory.previews_mb = f.previews_mb;
  rockd::MemoryPlanRequest request{memory, f.config.max_triangles, renderer, std::nullopt};
  if (app.count("--max-textures")) request.max_textures = f.max_textures;
  std::string error;
  const auto plan = rockd::plan_memory(request, error);
  if (!plan) {
    rockd::log_event(error, rockd::LogLevel::critical);
    return false;
  }
  const rockd::MemoryShares& shares = plan->shares;
  f.config.memory = shares;
  f.config.max_texture_pixels = plan->max_texture_pixels;
  f.config.memory_budget_bytes = f.memory_mb << 20;
  const auto mib = [](std::size_t bytes) { return std::to_string(bytes >> 20); };
  rockd::log_event("memory budget " + std::to_string(f.memory_mb) + " MiB: renderer " + mib(shares.renderer) +
                   ", bodies " + mib(shares.bodies) + ", meshes " + mib(shares.meshes) + " (+" +
                   mib(shares.occlusions) + " occlusion), previews " + mib(shares.previews) + ", work " +
                   mib(shares.work) + " MiB; textures up to " + std::to_string(plan->max_texture_pixels) + " px");
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  // SIGINT and SIGTERM go to one thread that drains the requests in flight (new ones get 503),
  // then stops the server. They are blocked before any thread starts (spdlog starts one), so
  // every thread inherits the mask and none dies of the default action.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  signal(SIGPIPE, SIG_IGN);

  Flags f;
  CLI::App app{"rockd: procedural rocks over HTTP (GET /rock?seed=42&iterations=4). See api/openapi.yaml.", "rockd"};
  app.get_formatter()->column_width(36);
  add_listen_flags(app, f);
  add_capacity_flags(app, f);
  add_timeout_flags(app, f);
  add_service_flags(app, f);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  // Levels for every rock the server makes, unless asked otherwise.
  if (app.count("--max-lod-triangles") == 0) f.config.max_lod_triangles = f.config.max_triangles;
  if (f.print_params) {
    std::fputs((rockd::params_schema_json().dump(2) + "\n").c_str(), stdout);
    return 0;
  }
  if (!rockd::setup_logging(f.log_level, f.log_format == "json" ? rockd::LogFormat::json : rockd::LogFormat::text)) {
    std::fprintf(stderr, "rockd: --log-level must be one of trace, debug, info, warn, error, critical, off\n");
    return 2;
  }

  // Keep freed buffers in the heap rather than unmapping them: rocks are made and freed all day,
  // and on these VMs re-faulting fresh pages costs more than generating the triangles in them.
  // What the heap keeps is bounded by the budget instead: see keep_memory_in_budget below.
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 64 << 20);
  // One arena: each keeps its own freed memory, which only its threads reuse, and 64 workers
  // would otherwise make 16 of them. With one, a piece of work reuses what the last one freed
  // on whatever thread it runs (keep_memory_in_budget relies on that); cached hits measured the
  // same throughput as with two (wrk -t2 -c64, 22.3k against 22.8–23.0k requests/s).
  mallopt(M_ARENA_MAX, 1);
  raise_file_limit(f.config);

  rockd::MemoryRequest memory;
  const auto pool = start_renderer(f, memory);
  if (!apply_memory_plan(app, f, memory, pool != nullptr)) return 2;

  rockd::ServiceConfig& config = f.config;
  if (config.three_dir.empty()) config.three_dir = find_three_dir();
  if (!std::filesystem::exists(config.three_dir + "/build/three.module.js")) {
    rockd::log_event("three.js not found at " + config.three_dir + "; the gallery's 3D view is off (--three-dir)");
    config.three_dir.clear();
  }
  config.public_host = f.host + ":" + std::to_string(f.port);
  const bool ok = serve(config, pool, f.host, f.port, f.memory_mb, signals);
  rockd::log_event("rockd stopped");
  spdlog::shutdown();  // after the server and its connections are gone: the last log lines are theirs
  return ok ? 0 : 1;
}

namespace {

bool serve(const rockd::ServiceConfig& config, const std::shared_ptr<rock::render::RenderPool>& pool,
           const std::string& host, int port, std::size_t memory_mb, const sigset_t& signals) {
  rockd::RockService service(config, pool);
  // Declared after the service, so its gate (and every worker still answering) stops first.
  rockd::GatedServer server(rockd::gate_config(config));
  service.install(server);

  const int bound = port == 0 ? server.bind_to_any_port(host) : (server.bind_to_port(host, port) ? port : -1);
  if (bound < 0) {
    rockd::log_event("cannot listen on " + host + ":" + std::to_string(port), rockd::LogLevel::critical);
    return 1;
  }
  server.widen_listen_backlog();
  std::thread stopper([&] {
    int sig = 0;
    sigwait(&signals, &sig);
    if (!server.is_running()) return;  // woken by main after listen returned on its own
    rockd::log_event(std::string("received ") + (sig == SIGTERM ? "SIGTERM" : "SIGINT") +
                     ", draining requests in flight");
    service.begin_drain();  // also the gate: idle keep-alive connections close
    // Requests being handled, then answers the gate is still writing to their clients.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(config.write_timeout_s + 5);
    while ((service.active_requests() > 0 || server.gate_stats().writing > 0) &&
           std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    server.stop();
  });
  // Housekeeping: freed heap memory goes back to the kernel whenever the process holds more than
  // its caches, the renderer and the work reserve.
  std::atomic<bool> housekeeping{true};
  std::thread keeper([&] {
    while (housekeeping) {
      service.keep_memory_in_budget();
      std::this_thread::sleep_for(std::chrono::milliseconds(250));
    }
  });
  rockd::log_event("rockd " + std::string(rock::kRockdVersion) + " listening on http://" + host + ":" +
                   std::to_string(bound) + " (threads " + std::to_string(config.threads) + ", max-connections " +
                   std::to_string(config.max_connections) + ", memory " + std::to_string(memory_mb) +
                   " MiB, max-inflight " + std::to_string(config.max_inflight) + ", queue " +
                   std::to_string(config.queue) + ")");
  const bool ok = server.listen_after_bind();
  // listen returned on its own (not through a signal): wake the stopper so it can be joined.
  if (stopper.joinable()) {
    pthread_kill(stopper.native_handle(), SIGTERM);
    stopper.join();
  }
  housekeeping = false;
  keeper.join();
  return ok;
}

}  // namespace
