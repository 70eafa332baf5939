#include "rockd/memory_budget.hpp"

#include <malloc.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstring>

#include "rock/normal_transfer.hpp"

namespace rockd {

std::size_t texture_work(int pixels) { return std::size_t{72} * static_cast<std::size_t>(pixels) * pixels; }

std::size_t maps_work(int pixels) { return std::size_t{32} * static_cast<std::size_t>(pixels) * pixels; }

std::uint64_t bake_source_triangles(int pixels, std::uint64_t max_triangles) {
  return std::max(rock::bake_source_limit(pixels), max_triangles);
}

std::size_t preview_pixels_work(int width, int height) {
  return std::size_t{48} * static_cast<std::size_t>(std::max(width, 0)) * static_cast<std::size_t>(std::max(height, 0));
}

std::size_t work_estimate(std::uint64_t triangles, Work what) {
  std::size_t per_triangle = 0;
  switch (what) {
    case Work::mesh:
      per_triangle = 96;
      break;
    case Work::glb:
      per_triangle = 128;
      break;  // measured 64
    case Work::gltf:
      per_triangle = 256;
      break;  // measured 210
    case Work::obj:
      per_triangle = 320;
      break;  // measured 256
    case Work::json:
      per_triangle = 128;
      break;  // measured 75 with the LOD chain at iterations 6
    case Work::collider:
      per_triangle = 128;
      break;  // measured 29
    case Work::preview:
      per_triangle = 512;
      break;  // measured 470: llvmpipe bins every triangle
    case Work::bake_source:
      per_triangle = 128;
      break;  // counted 100 while it is made, then 62 held: the mesh, its adjacency, its split normals
  }
  return static_cast<std::size_t>(triangles) * per_triangle + (std::size_t{1} << 20);
}

std::optional<MemoryShares> share_memory(const MemoryRequest& r, std::string& error) {
  constexpr std::size_t MiB = std::size_t{1} << 20;
  const std::size_t budget = r.budget_mb * MiB;
  const std::size_t explicit_bytes =
      (r.bodies_mb.value_or(0) + r.meshes_mb.value_or(0) + r.previews_mb.value_or(0)) * MiB;
  if (budget < r.renderer_bytes + 16 * MiB) {
    error = "--memory-mb " + std::to_string(r.budget_mb) + " is too small: the preview renderer alone holds " +
            std::to_string(r.renderer_bytes / MiB) +
            " MiB, and rockd needs 16 MiB beyond it (raise it, or --no-renderer)";
    return std::nullopt;
  }
  MemoryShares s;
  s.renderer = r.renderer_bytes;
  s.renderer_anonymous = r.renderer_anonymous_bytes;
  const std::size_t usable = budget - r.renderer_bytes;
  // The work reserve: a quarter, and at least the largest single piece of work.
  s.work = std::max(usable / 4, r.largest_work_bytes);
  if (s.work + 16 * MiB > usable) {
    error =
        "--memory-mb " + std::to_string(r.budget_mb) + " leaves " + std::to_string(usable / MiB) +
        " MiB after the renderer, but the largest rock this server makes may need " +
        std::to_string(r.largest_work_bytes / MiB) +
        " MiB of work memory (--max-triangles) and the caches need 16 MiB: raise --memory-mb or lower --max-triangles";
    return std::nullopt;
  }
  const std::size_t caches = usable - s.work;
  if (explicit_bytes > caches) {
    error = "--cache-mb + --mesh-cache-mb + --preview-cache-mb = " + std::to_string(explicit_bytes / MiB) +
            " MiB, more than the " + std::to_string(caches / MiB) + " MiB of --memory-mb " +
            std::to_string(r.budget_mb) +
            " that goes to caches (three quarters of what the renderer leaves); raise --memory-mb";
    return std::nullopt;
  }
  // Weights: bodies 2, meshes (with occlusion) 1, previews 1; explicit sizes drop out of the split.
  const std::size_t weight = (r.bodies_mb ? 0 : 2) + (r.meshes_mb ? 0 : 1) + (r.previews_mb ? 0 : 1);
  const std::size_t rest = caches - explicit_bytes;
  const auto share = [&](std::optional<std::size_t> given, std::size_t w) {
    return given ? *given * MiB : (weight == 0 ? 0 : rest / weight * w);
  };
  s.bodies = share(r.bodies_mb, 2);
  const std::size_t mesh_part = share(r.meshes_mb, 1);
  s.occlusions = mesh_part / 8;
  s.meshes = mesh_part - s.occlusions;
  s.previews = share(r.previews_mb, 1);
  return s;
}

std::optional<MemoryPlan> plan_memory(const MemoryPlanRequest& r, std::string& error) {
  MemoryRequest memory = r.memory;
  // The largest single piece of work: an OBJ or a preview of the largest rock allowed.
  memory.largest_work_bytes = std::max(work_estimate(r.max_triangles, Work::obj),
                                       r.renderer ? work_estimate(r.max_triangles, Work::preview) : std::size_t{0});
  const auto bake = [&](int pixels) {
    return work_estimate(r.max_triangles, Work::glb) + texture_work(pixels) +
           work_estimate(bake_source_triangles(pixels, r.max_triangles), Work::bake_source);
  };
  if (r.max_textures)  // asked for: the budget must hold it
    memory.largest_work_bytes = std::max(memory.largest_work_bytes, bake(*r.max_textures));
  const auto shares = share_memory(memory, error);
  if (!shares) return std::nullopt;
  MemoryPlan plan{*shares, r.max_textures.value_or(2048)};
  if (!r.max_textures)
    while (plan.max_texture_pixels > 0 && bake(plan.max_texture_pixels) > shares->work)
      plan.max_texture_pixels = plan.max_texture_pixels > 256 ? plan.max_texture_pixels / 2 : 0;
  return plan;
}

std::size_t resident_bytes() {
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if (!f) return 0;
  unsigned long size = 0, resident = 0;
  const int n = std::fscanf(f, "%lu %lu", &size, &resident);
  std::fclose(f);
  return n == 2 ? resident * static_cast<std::size_t>(sysconf(_SC_PAGESIZE)) : 0;
}

std::size_t anonymous_resident_bytes() {
  std::FILE* f = std::fopen("/proc/self/status", "r");
  if (!f) return 0;
  char line[256];
  std::size_t kb = 0;
  while (std::fgets(line, sizeof line, f))
    if (std::strncmp(line, "RssAnon:", 8) == 0) {
      kb = std::strtoul(line + 8, nullptr, 10);
      break;
    }
  std::fclose(f);
  return kb * 1024;
}

bool trim_if_above(std::size_t cached_bytes, std::size_t slack) {
  const std::size_t anon = anonymous_resident_bytes();
  if (anon <= cached_bytes + slack) return false;
  malloc_trim(0);
  return true;
}

}  // namespace rockd
