// rockd/memory_budget.hpp — one memory budget for the whole process, shared out among the caches.
//
// The rule (docs/operations.md, "One memory budget"): from --memory-mb, first take what the preview
// renderer holds once started (its noise volumes, compiled shaders and Mesa's own state, measured
// at start-up); of the rest, a quarter is kept for work in flight (generations, encodings,
// renders: transient buffers) and three quarters go to the caches: half to bodies, a quarter to
// generated meshes (an eighth of that to their ambient occlusion), a quarter to previews. A cache
// size given explicitly (--cache-mb, --mesh-cache-mb, --preview-cache-mb) is taken as it is and
// the others share what is left in the same proportions.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

namespace rockd {

// What one piece of work needs in transient memory, per triangle of its rock, rounded up from the
// peaks measured at iterations 7 (docs/operations.md): generation and GLB, glTF's
// base64 text, OBJ's text, /rock.json (shape, physics and the LOD chain), a preview (occlusion,
// Mesa's copies of the vertex buffers, the framebuffer), and the finer rock a normal map is
// baked from (rock/normal_transfer.hpp: its generation, adjacency and corner normals).
enum class Work { mesh, glb, gltf, obj, json, collider, preview, bake_source };
std::size_t work_estimate(std::uint64_t triangles, Work what);
// Baking textures of `pixels` square: three RGBA maps on the GPU (llvmpipe: in memory), read
// back, the dilation's queue and the PNG files (43 bytes per texel counted), and the finer
// rock's normals per texel, here and on the GPU (25 more): 72 bytes per texel. The finer rock
// itself is work_estimate(its triangles, Work::bake_source).
std::size_t texture_work(int pixels);
// Drawing a textured rock's preview with its maps (MeshRenderer::render_textured), besides the
// preview itself: the three baked images (12 bytes per texel) and their mip-mapped textures
// (16 more): 32 bytes per texel, counted 28.
std::size_t maps_work(int pixels);
// The most triangles the finer rock of a bake of `pixels` square can have on a server whose
// rocks have at most `max_triangles` (a coarser level reads level 0 itself).
std::uint64_t bake_source_triangles(int pixels, std::uint64_t max_triangles);
// Rendering a preview of width × height besides its triangles: the 4× multisampled colour and
// depth buffers (32 bytes a pixel on llvmpipe), the resolved image, its read-back and the PNG:
// 48 bytes a pixel, rounded up from 44 counted. A 2048² preview is 192 MiB of it.
std::size_t preview_pixels_work(int width, int height);

struct MemoryShares {
  std::size_t bodies = 0, meshes = 0, occlusions = 0, previews = 0;  // bytes
  std::size_t work = 0;                                              // kept free for work in flight
  std::size_t renderer = 0;            // what the renderer took at start-up (resident, library code included)
  std::size_t renderer_anonymous = 0;  // the heap part of that
  std::size_t caches() const { return bodies + meshes + occlusions + previews; }
};

struct MemoryRequest {
  std::size_t budget_mb = 512;
  std::size_t renderer_bytes = 0, renderer_anonymous_bytes = 0;
  std::optional<std::size_t> bodies_mb, meshes_mb, previews_mb;  // explicit overrides
  std::size_t largest_work_bytes = 0;  // the largest single piece of work allowed (--max-triangles)
};

// The shares, or nullopt with `error` naming the flags when the budget cannot hold them.
std::optional<MemoryShares> share_memory(const MemoryRequest& request, std::string& error);

// The memory plan of a server: the shares, with the work reserve sized for the largest single
// piece of work it allows (an OBJ of a --max-triangles rock, its preview when there is a
// renderer, a bake of --max-textures when asked), and the largest textures= it bakes: as asked,
// else the largest of 2048 … 256 whose bake fits the reserve beside the largest rock (0: none).
struct MemoryPlanRequest {
  MemoryRequest memory;  // largest_work_bytes is filled in here
  std::uint64_t max_triangles = 400'000;
  bool renderer = false;
  std::optional<int> max_textures;  // --max-textures as given
};
struct MemoryPlan {
  MemoryShares shares;
  int max_texture_pixels = 0;
};
std::optional<MemoryPlan> plan_memory(const MemoryPlanRequest& request, std::string& error);

// This process's resident memory in bytes (/proc/self/statm), and the anonymous part of it
// (heap and stacks, without mapped library code) from /proc/self/status; 0 where unreadable.
std::size_t resident_bytes();
std::size_t anonymous_resident_bytes();

// Hands freed heap memory back to the kernel (malloc_trim) when the resident memory that the
// caches do not account for exceeds `slack`; returns whether it trimmed. Cheap when it does not.
bool trim_if_above(std::size_t cached_bytes, std::size_t slack);

}  // namespace rockd
