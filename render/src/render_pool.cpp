#include "rock/render/render_pool.hpp"

#include <future>

#include "rock/occlusion.hpp"
#include "rock/render/gl_context.hpp"
#include "rock/render/png.hpp"

namespace rock::render {

std::string_view to_string(RenderOutcome outcome) {
  switch (outcome) {
    case RenderOutcome::ok:
      return "ok";
    case RenderOutcome::unavailable:
      return "unavailable";
    case RenderOutcome::queue_full:
      return "queue_full";
    case RenderOutcome::timed_out:
      return "timed_out";
    case RenderOutcome::failed:
      return "failed";
  }
  return "?";
}

struct RenderPool::Job {
  std::function<void(MeshRenderer&)> work;  // fills in what its waiter reads, then signals
  std::promise<void> done;
  std::atomic<bool> abandoned{false};  // the waiter gave up: skip it if it has not started
};

RenderPool::RenderPool(Options options) : options_(options) {
  for (std::size_t i = 0; i < std::max<std::size_t>(1, options_.threads); ++i)
    threads_.emplace_back([this, i] { run(i); });
  std::unique_lock lock(mutex_);
  started_.wait(lock, [&] { return started_threads_ == threads_.size(); });
}

RenderPool::~RenderPool() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  for (auto& t : threads_) t.join();
}

void RenderPool::run(std::size_t) {
  std::string error;
  std::unique_ptr<GlContext> context = GlContext::create(&error);
  std::unique_ptr<MeshRenderer> renderer = context ? MeshRenderer::create(&error, options_.noise_size) : nullptr;
  {
    std::lock_guard lock(mutex_);
    ++started_threads_;
    if (renderer) {
      ++ready_threads_;
      vendor_ = context->vendor();
      renderer_ = context->renderer();
      platform_ = context->platform();
      noise_ms_ = renderer->noise_ms();
    } else {
      failure_ = error;
    }
  }
  started_.notify_all();
  if (!renderer) {
    renderer.reset();
    context.reset();
    return;
  }
  for (;;) {
    std::shared_ptr<Job> job;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
      if (stopping_ && queue_.empty()) break;
      job = std::move(queue_.front());
      queue_.pop_front();
    }
    if (job->abandoned) continue;
    job->work(*renderer);
    job->done.set_value();
  }
  renderer.reset();  // GL objects go while their context is still current
}

RenderPool::Wait RenderPool::submit(std::function<void(MeshRenderer&)> work, std::chrono::milliseconds deadline) {
  auto job = std::make_shared<Job>();
  job->work = std::move(work);
  auto future = job->done.get_future();
  {
    std::lock_guard lock(mutex_);
    if (queue_.size() >= options_.queue) return Wait::queue_full;
    queue_.push_back(job);
  }
  wake_.notify_one();
  if (future.wait_for(deadline) != std::future_status::ready) {
    job->abandoned = true;
    return Wait::timed_out;
  }
  return Wait::done;
}

RenderPool::Result RenderPool::render(std::shared_ptr<const Mesh> mesh, const PreviewParams& params,
                                      std::chrono::milliseconds deadline,
                                      std::shared_ptr<const std::vector<float>> occlusion,
                                      std::shared_ptr<const TexturedSurface> textured, const BakeParams& bake) {
  if (!ready()) return {{}, RenderOutcome::unavailable, "the preview renderer is unavailable: " + failure_, {}, 0};
  // Shared with the job: a job that outlives its waiter's deadline still has somewhere to write.
  auto result = std::make_shared<Result>();
  const Wait wait = submit(
      [result, mesh = std::move(mesh), occlusion = std::move(occlusion), textured = std::move(textured), params,
       bake](MeshRenderer& renderer) {
        try {
          std::string gl_error;
          const Image image =
              textured ? renderer.render_textured(*mesh, *textured, occlusion ? *occlusion : vertex_occlusion(*mesh),
                                                  bake, params, &result->timing, &gl_error)
                       : renderer.render(*mesh, params, &result->timing, &gl_error, occlusion.get());
          if (!gl_error.empty()) {
            *result = {{}, RenderOutcome::failed, "the preview could not be rendered: " + gl_error, {}, 0};
            return;
          }
          const auto start = std::chrono::steady_clock::now();
          result->png = encode_png(image);
          result->encode_ms =
              std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
          if (result->png.empty()) *result = {{}, RenderOutcome::failed, "PNG encoding failed", {}, 0};
        } catch (const std::exception& e) {
          *result = {{}, RenderOutcome::failed, std::string("render failed: ") + e.what(), {}, 0};
        }
      },
      deadline);
  if (wait == Wait::queue_full)
    return {{}, RenderOutcome::queue_full, "the render queue is full; retry shortly", {}, 0};
  if (wait == Wait::timed_out)
    return {{}, RenderOutcome::timed_out, "the preview was not rendered in time; retry shortly", {}, 0};
  return std::move(*result);
}

RenderPool::BakeResult RenderPool::bake(std::shared_ptr<const Mesh> mesh, std::shared_ptr<const VertexBuffer> vb,
                                        std::shared_ptr<const std::vector<float>> occlusion, const BakeParams& params,
                                        std::chrono::milliseconds deadline) {
  if (!ready())
    return {{}, RenderOutcome::unavailable, "textures need the renderer, which is unavailable: " + failure_, {}};
  auto result = std::make_shared<BakeResult>();
  const Wait wait = submit(
      [result, mesh = std::move(mesh), vb = std::move(vb), occlusion = std::move(occlusion),
       params](MeshRenderer& renderer) {
        try {
          std::string gl_error;
          result->maps = renderer.bake(*mesh, *vb, *occlusion, params, &result->timing, &gl_error);
          if (!gl_error.empty())
            *result = {{}, RenderOutcome::failed, "the textures could not be baked: " + gl_error, {}};
        } catch (const std::exception& e) {
          *result = {{}, RenderOutcome::failed, std::string("baking failed: ") + e.what(), {}};
        }
      },
      deadline);
  if (wait == Wait::queue_full) return {{}, RenderOutcome::queue_full, "the render queue is full; retry shortly", {}};
  if (wait == Wait::timed_out)
    return {{}, RenderOutcome::timed_out, "the textures were not baked in time; retry shortly", {}};
  return std::move(*result);
}

}  // namespace rock::render
