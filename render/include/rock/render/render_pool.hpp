// rock/render/render_pool.hpp — dedicated render threads, each owning one GL context.
//
// HTTP workers never touch GL: they submit a job to a bounded queue and wait for it with a
// deadline. A full queue or a missed deadline is an outcome, never a hang. If no thread can
// make a context, the pool says so (state "unavailable" and why) and renders nothing. The pool
// knows nothing of HTTP: it names outcomes, and the server maps them to status codes.
#pragma once

#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "rock/mesh.hpp"
#include "rock/render/mesh_renderer.hpp"
#include "rock/render/preview_params.hpp"
#include "rock/render/texture_bake.hpp"
#include "rock/vertex_buffer.hpp"

namespace rock::render {

enum class RenderOutcome {
  ok,
  unavailable,  // no render thread could make a context
  queue_full,   // too many jobs waiting
  timed_out,    // not rendered before the deadline
  failed,       // GL reported an error, or PNG encoding failed
};
std::string_view to_string(RenderOutcome outcome);

class RenderPool {
 public:
  struct Options {
    std::size_t threads = 1;
    std::size_t queue = 16;       // jobs waiting beyond the running ones before 503
    int noise_size = kNoiseSize;  // granite texture (another size changes the images)
  };
  struct Result {
    std::string png;  // empty unless outcome == ok
    RenderOutcome outcome = RenderOutcome::ok;
    std::string detail;  // a sentence for the client when outcome != ok
    RenderTiming timing;
    double encode_ms = 0;
  };

  // Starts the threads and waits until each has made its context (or failed to).
  explicit RenderPool(Options options);
  ~RenderPool();

  bool ready() const { return ready_threads_ > 0; }
  const std::string& failure() const { return failure_; }  // why not ready
  const std::string& vendor() const { return vendor_; }
  const std::string& renderer() const { return renderer_; }
  const std::string& platform() const { return platform_; }
  double noise_ms() const { return noise_ms_; }
  std::size_t threads() const { return ready_threads_; }

  // `occlusion`: the mesh's per-vertex ambient occlusion if the caller caches it with the mesh.
  // With `textured`, the preview of a textured rock (MeshRenderer::render_textured): its maps
  // baked with `bake`, then drawn, on the render thread.
  Result render(std::shared_ptr<const Mesh> mesh, const PreviewParams& params, std::chrono::milliseconds deadline,
                std::shared_ptr<const std::vector<float>> occlusion = nullptr,
                std::shared_ptr<const TexturedSurface> textured = nullptr, const BakeParams& bake = {});

  struct BakeResult {
    BakedMaps maps;  // empty unless outcome == ok
    RenderOutcome outcome = RenderOutcome::ok;
    std::string detail;
    BakeTiming timing;
  };
  // The textures of a prepared rock (its vertex buffer with an atlas), on a render thread.
  BakeResult bake(std::shared_ptr<const Mesh> mesh, std::shared_ptr<const VertexBuffer> vb,
                  std::shared_ptr<const std::vector<float>> occlusion, const BakeParams& params,
                  std::chrono::milliseconds deadline);

 private:
  struct Job;
  void run(std::size_t index);
  // Queues `work` for a render thread; false when the queue is full or the deadline passes first.
  enum class Wait { done, queue_full, timed_out };
  Wait submit(std::function<void(MeshRenderer&)> work, std::chrono::milliseconds deadline);

  Options options_;
  std::vector<std::thread> threads_;
  std::mutex mutex_;
  std::condition_variable wake_, started_;
  std::deque<std::shared_ptr<Job>> queue_;
  bool stopping_ = false;
  std::size_t started_threads_ = 0, ready_threads_ = 0;
  std::string failure_, vendor_, renderer_, platform_;
  double noise_ms_ = 0;
};

}  // namespace rock::render
