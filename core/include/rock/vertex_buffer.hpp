// rock/vertex_buffer.hpp — the vertex buffer of an export: float arrays ready for a file or a GPU,
// laid out by the normals mode (smooth vertices split at creases, or a vertex per corner) and
// the UV atlas, in GPU order.
#pragma once

#include <cstdint>
#include <vector>

#include "rock/mesh.hpp"
#include "rock/normals.hpp"
#include "rock/params.hpp"
#include "rock/uv_atlas.hpp"

namespace rock {

// Interleaving-free float arrays ready for a file or a GPU: xyz per vertex, 3 indices per triangle.
struct VertexBuffer {
  std::vector<float> positions;
  std::vector<float> normals;
  std::vector<std::uint32_t> indices;
  // With an atlas (textures): TEXCOORD_0 (u, v per vertex), glTF TANGENT (xyz, w = ±1: the
  // bitangent is cross(normal, tangent) · w, up in the texture image), and the mesh vertex each
  // vertex came from (the baker reads the mesh's own per-vertex values through it).
  std::vector<float> uvs, tangents;
  std::vector<std::uint32_t> source;
  float min[3] = {0, 0, 0}, max[3] = {0, 0, 0};  // bounds of `positions`, exactly as stored
  std::size_t vertex_count() const { return positions.size() / 3; }
};

// Every buffer is in GPU order: triangles reordered for the vertex cache and vertices for fetch
// (meshoptimizer), so the same mesh in another order is another file. GpuOrder::cache is the FIFO
// optimiser's order (the best post-transform cache use per millisecond, docs/game-servers.md);
// GpuOrder::compact is meshopt_optimizeVertexCacheStrip's, which keeps consecutive triangles
// sharing edges, so meshoptimizer's index and vertex codecs pack it about a tenth smaller
// (compress=meshopt, where bytes on the wire are the point, as gltfpack -cc chooses), at the
// price of about 1.6× the vertex shading (ACMR 0.98 against 0.62 under a 16-entry FIFO at
// iterations 7; BM_VertexCacheOrder's compact_* counters).
enum class GpuOrder { cache, compact };
// normals=smooth shares vertices and uses vertex normals, split along the mesh's creases. normals=flat gives each
// triangle its own three vertices with the face normal; normals=mix does the same with normalize(lerp(face, vertex,
// mix)) (3.4.2), so mix = 0 is flat and mix = 1 is smooth.
// With `atlas`, vertices are split along chart borders too, and carry UVs, tangents and sources.
VertexBuffer make_vertex_buffer(const Mesh& mesh, Normals normals, double mix, const UvAtlas* atlas = nullptr,
                                GpuOrder order = GpuOrder::cache);

// The vertices of `vb` that `indices` (into vb's vertices) use, with their attributes as they are,
// in GPU order: a level of detail that keeps level 0's normals, UVs and tangents, so it shares
// the textured rock's atlas and maps.
VertexBuffer sub_buffer(const VertexBuffer& vb, const std::vector<std::uint32_t>& indices,
                        GpuOrder order = GpuOrder::cache);

}  // namespace rock
