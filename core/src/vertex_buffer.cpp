// The vertex buffer of an export: vertices laid out by the normals mode and the atlas, in GPU
// order (rock/vertex_buffer.hpp).
#include "rock/vertex_buffer.hpp"

#include <meshoptimizer.h>

#include <algorithm>
#include <cmath>
#include <cstring>

namespace rock {
namespace {

// GPU order (meshoptimizer): triangles reordered for a 16-entry post-transform vertex cache, then
// vertices in the order the triangles first use them, so fetches stream. The FIFO optimiser, not
// meshopt_optimizeVertexCache: on these meshes it is 6–7× faster (10 ms against 69 ms at 327,680
// triangles, the larger part of a one-shot rockgen) and as good or better under every cache model
// meshopt_analyzeVertexCache has but Intel's 128-entry one (docs/game-servers.md, "GPU order").
constexpr unsigned kVertexCacheSize = 16;

// min and max of the stored positions, per axis.
void set_bounds(VertexBuffer& vb) {
  for (int a = 0; a < 3; ++a) {
    vb.min[a] = vb.positions.empty() ? 0 : vb.positions[a];
    vb.max[a] = vb.min[a];
  }
  for (std::size_t i = 0; i < vb.positions.size(); i += 3)
    for (int a = 0; a < 3; ++a) {
      vb.min[a] = std::min(vb.min[a], vb.positions[i + a]);
      vb.max[a] = std::max(vb.max[a], vb.positions[i + a]);
    }
}

void optimize_for_gpu(VertexBuffer& vb, GpuOrder order) {
  const std::size_t n = vb.vertex_count();
  if (n == 0) return;
  if (order == GpuOrder::compact)
    meshopt_optimizeVertexCacheStrip(vb.indices.data(), vb.indices.data(), vb.indices.size(), n);
  else
    meshopt_optimizeVertexCacheFifo(vb.indices.data(), vb.indices.data(), vb.indices.size(), n, kVertexCacheSize);
  std::vector<unsigned int> remap(n);
  meshopt_optimizeVertexFetchRemap(remap.data(), vb.indices.data(), vb.indices.size(), n);
  meshopt_remapIndexBuffer(vb.indices.data(), vb.indices.data(), vb.indices.size(), remap.data());
  meshopt_remapVertexBuffer(vb.positions.data(), vb.positions.data(), n, 3 * sizeof(float), remap.data());
  meshopt_remapVertexBuffer(vb.normals.data(), vb.normals.data(), n, 3 * sizeof(float), remap.data());
  if (vb.uvs.empty()) return;
  meshopt_remapVertexBuffer(vb.uvs.data(), vb.uvs.data(), n, 2 * sizeof(float), remap.data());
  meshopt_remapVertexBuffer(vb.tangents.data(), vb.tangents.data(), n, 4 * sizeof(float), remap.data());
  meshopt_remapVertexBuffer(vb.source.data(), vb.source.data(), n, sizeof(std::uint32_t), remap.data());
}

// The tangent of a vertex with normal n in a chart: the chart's u direction made perpendicular
// to n, and the sign that makes cross(n, tangent) point up the image like the chart's up_axis.
void put_tangent(float* out, Vec3 n, const UvChart& chart) {
  Vec3 t = normalize(chart.u_axis - n * dot(n, chart.u_axis));
  if (dot(t, t) == 0) t = normalize(cross(chart.up_axis, n));
  const double w = dot(cross(n, t), chart.up_axis) >= 0 ? 1.0 : -1.0;
  out[0] = static_cast<float>(t.x);
  out[1] = static_cast<float>(t.y);
  out[2] = static_cast<float>(t.z);
  out[3] = static_cast<float>(w);
}

void put(float* out, Vec3 v) {
  out[0] = static_cast<float>(v.x);
  out[1] = static_cast<float>(v.y);
  out[2] = static_cast<float>(v.z);
}

void size_texturing(VertexBuffer& vb, std::size_t n) {
  vb.uvs.resize(2 * n);
  vb.tangents.resize(4 * n);
  vb.source.resize(n);
}

// Vertex v takes the atlas's UV of `corner`, a tangent along its chart, and its source vertex.
void add_texturing(VertexBuffer& vb, const UvAtlas& atlas, std::size_t v, std::size_t corner, std::uint32_t source,
                   Vec3 normal) {
  const auto& uv = atlas.corner_uv[corner];
  vb.uvs[2 * v] = uv[0];
  vb.uvs[2 * v + 1] = uv[1];
  put_tangent(&vb.tangents[4 * v], normal, atlas.charts[atlas.chart[corner / 3]]);
  vb.source[v] = source;
}

// Smooth and textured: one vertex per (split vertex, chart), so seams only at chart borders and
// creases. Each split vertex lists its vertices, each known by the first corner that used it.
void chart_vertices(VertexBuffer& vb, const Mesh& mesh, const CreasedVertices& smooth, const UvAtlas& atlas) {
  struct Entry {
    std::uint32_t split, corner, next;
  };
  std::vector<std::uint32_t> head(smooth.source.size(), UINT32_MAX);
  std::vector<Entry> vertices;
  vertices.reserve(smooth.source.size() + smooth.source.size() / 4);
  vb.indices.resize(smooth.corner_vertex.size());
  for (std::uint32_t k = 0; k < smooth.corner_vertex.size(); ++k) {
    const std::uint32_t s = smooth.corner_vertex[k], chart = atlas.chart[k / 3];
    std::uint32_t e = head[s];
    while (e != UINT32_MAX && atlas.chart[vertices[e].corner / 3] != chart) e = vertices[e].next;
    if (e == UINT32_MAX) {
      e = static_cast<std::uint32_t>(vertices.size());
      vertices.push_back({s, k, head[s]});
      head[s] = e;
    }
    vb.indices[k] = e;
  }
  vb.positions.resize(3 * vertices.size());
  vb.normals.resize(3 * vertices.size());
  size_texturing(vb, vertices.size());
  for (std::size_t v = 0; v < vertices.size(); ++v) {
    const std::uint32_t s = vertices[v].split;
    put(&vb.positions[3 * v], mesh.positions[smooth.source[s]]);
    put(&vb.normals[3 * v], smooth.normals[s]);
    add_texturing(vb, atlas, v, vertices[v].corner, smooth.source[s], smooth.normals[s]);
  }
}

// Smooth without an atlas: the split vertices as they are.
void split_vertices(VertexBuffer& vb, const Mesh& mesh, CreasedVertices& smooth) {
  const std::size_t n = smooth.source.size();
  vb.positions.resize(3 * n);
  vb.normals.resize(3 * n);
  for (std::size_t v = 0; v < n; ++v) {
    put(&vb.positions[3 * v], mesh.positions[smooth.source[v]]);
    put(&vb.normals[3 * v], smooth.normals[v]);
  }
  vb.indices = std::move(smooth.corner_vertex);  // not needed after this
}

// Flat or mixed: a vertex per corner, its normal the face's, or mixed with the smooth one by w.
void corner_vertices(VertexBuffer& vb, const Mesh& mesh, const CreasedVertices& smooth, double w,
                     const UvAtlas* atlas) {
  const std::size_t n = 3 * mesh.triangles.size();
  vb.positions.resize(3 * n);
  vb.normals.resize(3 * n);
  vb.indices.resize(n);
  if (atlas) size_texturing(vb, n);
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const Triangle& t = mesh.triangles[f];
    const Vec3 face = normalize(area_normal(mesh, t));
    for (std::size_t c = 0; c < 3; ++c) {
      const std::size_t v = 3 * f + c;
      const Vec3 normal = w == 0 ? face : normalize(face * (1 - w) + smooth.normals[smooth.corner_vertex[v]] * w);
      put(&vb.positions[3 * v], mesh.positions[t[c]]);
      put(&vb.normals[3 * v], normal);
      vb.indices[v] = static_cast<std::uint32_t>(v);
      if (atlas) add_texturing(vb, *atlas, v, v, t[c], normal);
    }
  }
}

}  // namespace

VertexBuffer make_vertex_buffer(const Mesh& mesh, Normals mode, double mix, const UvAtlas* atlas, GpuOrder order) {
  VertexBuffer vb;
  // Flat normals need no vertex normals at all.
  CreasedVertices smooth = mode == Normals::flat ? CreasedVertices{} : split_at_creases(mesh);
  if (mode == Normals::smooth && atlas)
    chart_vertices(vb, mesh, smooth, *atlas);
  else if (mode == Normals::smooth)
    split_vertices(vb, mesh, smooth);
  else
    corner_vertices(vb, mesh, smooth, mode == Normals::mix ? mix : 0.0, atlas);
  // The split vertices' normals and sources are in the buffer now: their memory goes back before
  // the GPU order's own large temporaries are made, not after.
  smooth = CreasedVertices{};
  optimize_for_gpu(vb, order);
  set_bounds(vb);
  return vb;
}

VertexBuffer sub_buffer(const VertexBuffer& vb, const std::vector<std::uint32_t>& indices, GpuOrder order) {
  VertexBuffer out;
  std::vector<std::uint32_t> remap(vb.vertex_count(), UINT32_MAX);
  const bool textured = !vb.uvs.empty();
  out.indices.reserve(indices.size());
  for (std::uint32_t v : indices) {
    std::uint32_t& r = remap[v];
    if (r == UINT32_MAX) {
      r = static_cast<std::uint32_t>(out.vertex_count());
      out.positions.insert(out.positions.end(), &vb.positions[3 * v], &vb.positions[3 * v] + 3);
      out.normals.insert(out.normals.end(), &vb.normals[3 * v], &vb.normals[3 * v] + 3);
      if (textured) {
        out.uvs.insert(out.uvs.end(), &vb.uvs[2 * v], &vb.uvs[2 * v] + 2);
        out.tangents.insert(out.tangents.end(), &vb.tangents[4 * v], &vb.tangents[4 * v] + 4);
        out.source.push_back(vb.source[v]);
      }
    }
    out.indices.push_back(r);
  }
  optimize_for_gpu(out, order);
  set_bounds(out);
  return out;
}

}  // namespace rock
