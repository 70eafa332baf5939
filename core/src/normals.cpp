#include "rock/normals.hpp"

#include <meshoptimizer.h>

#include <algorithm>
#include <cmath>
#include <cstring>

namespace rock {

namespace {
Vec3 area_normal(const Mesh& m, const Triangle& t) {
  const Vec3 a = m.positions[t[0]];
  return cross(m.positions[t[1]] - a, m.positions[t[2]] - a);
}

// cos of an angle in degrees by its Taylor series: additions and multiplications only, so the
// crease threshold has the same bits under every libm (std::cos need not be correctly rounded).
double cos_degrees(double degrees) {
  const double x = degrees * (3.14159265358979323846 / 180);
  double term = 1, sum = 1;
  for (int k = 1; k <= 20; ++k) {
    term *= -x * x / ((2 * k - 1) * (2 * k));
    sum += term;
  }
  return sum;
}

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

void optimize_for_gpu(VertexBuffer& vb) {
  const std::size_t n = vb.vertex_count();
  if (n == 0) return;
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

bool is_crease(const std::vector<Edge>& creases, std::uint32_t a, std::uint32_t b) {
  const Edge e = {std::min(a, b), std::max(a, b)};
  return std::binary_search(creases.begin(), creases.end(), e);
}
}  // namespace

// Found through each vertex's triangle list (a closed 2-manifold has one neighbour per edge).
std::vector<std::uint32_t> edge_neighbours(const Mesh& mesh) {
  const std::size_t V = mesh.positions.size(), F = mesh.triangles.size();
  std::vector<std::uint32_t> offset(V + 1, 0), around(3 * F);
  for (const Triangle& t : mesh.triangles)
    for (std::uint32_t v : t) ++offset[v + 1];
  for (std::size_t v = 0; v < V; ++v) offset[v + 1] += offset[v];
  std::vector<std::uint32_t> fill(offset.begin(), offset.end() - 1);
  for (std::uint32_t k = 0; k < 3 * F; ++k) around[fill[mesh.triangles[k / 3][k % 3]]++] = k;
  std::vector<std::uint32_t> out(3 * F, UINT32_MAX);
  for (std::uint32_t k = 0; k < 3 * F; ++k) {
    const std::uint32_t t = k / 3, a = mesh.triangles[t][k % 3], b = mesh.triangles[t][(k + 1) % 3];
    for (std::uint32_t i = offset[a]; i < offset[a + 1]; ++i) {
      const std::uint32_t c = around[i], n = c / 3;         // corner c of triangle n is at a
      if (n != t && mesh.triangles[n][(c + 2) % 3] == b) {  // n runs b → a: the same edge
        out[k] = c;
        break;
      }
    }
  }
  return out;
}

std::vector<Edge> crease_edges(const Mesh& mesh, double degrees) {
  std::vector<Edge> out;
  if (degrees >= 180) return out;
  const double threshold = cos_degrees(degrees);
  const std::vector<Vec3> n = face_normals(mesh);
  const std::vector<std::uint32_t> next = edge_neighbours(mesh);
  for (std::uint32_t k = 0; k < next.size(); ++k) {
    if (next[k] == UINT32_MAX || next[k] / 3 < k / 3) continue;  // each edge once
    if (dot(n[k / 3], n[next[k] / 3]) < threshold) {
      const std::uint32_t a = mesh.triangles[k / 3][k % 3], b = mesh.triangles[k / 3][(k + 1) % 3];
      out.push_back({std::min(a, b), std::max(a, b)});
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

CreasedVertices split_at_creases(const Mesh& mesh) {
  CreasedVertices out;
  const std::size_t F = mesh.triangles.size();
  out.corner_vertex.resize(3 * F);
  if (mesh.creases.empty()) {
    std::memcpy(out.corner_vertex.data(), mesh.triangles.data(), 3 * F * sizeof(std::uint32_t));
    out.source.resize(mesh.positions.size());
    for (std::uint32_t v = 0; v < out.source.size(); ++v) out.source[v] = v;
    out.normals = vertex_normals(mesh);
    return out;
  }
  // Corners that share a vertex across an edge that is not a crease are one split vertex.
  std::vector<std::uint32_t> parent(3 * F);
  for (std::uint32_t k = 0; k < parent.size(); ++k) parent[k] = k;
  auto root = [&](std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  auto join = [&](std::uint32_t x, std::uint32_t y) {
    x = root(x);
    y = root(y);
    if (x != y) parent[std::max(x, y)] = std::min(x, y);
  };
  const std::vector<std::uint32_t> next = edge_neighbours(mesh);
  for (std::uint32_t k = 0; k < 3 * F; ++k) {
    const std::uint32_t c = next[k];
    if (c == UINT32_MAX || c / 3 < k / 3) continue;
    const std::uint32_t t = k / 3, a = mesh.triangles[t][k % 3], b = mesh.triangles[t][(k + 1) % 3];
    if (is_crease(mesh.creases, a, b)) continue;
    join(k, c);                                            // at a
    join(3 * t + (k + 1) % 3, 3 * (c / 3) + (c + 2) % 3);  // at b
  }
  std::vector<std::uint32_t> id(3 * F, UINT32_MAX);
  for (std::uint32_t k = 0; k < 3 * F; ++k) {
    std::uint32_t& r = id[root(k)];
    if (r == UINT32_MAX) {
      r = static_cast<std::uint32_t>(out.source.size());
      out.source.push_back(mesh.triangles[k / 3][k % 3]);
    }
    out.corner_vertex[k] = r;
  }
  // The same sums, in the same order, as vertex_normals(): equal bits where nothing was split.
  std::vector<Vec3> sum(out.source.size());
  for (std::uint32_t t = 0; t < F; ++t) {
    const Vec3 c = area_normal(mesh, mesh.triangles[t]);
    for (std::uint32_t i = 0; i < 3; ++i) {
      Vec3& s = sum[out.corner_vertex[3 * t + i]];
      s = {s.x + c.x, s.y + c.y, s.z + c.z};
    }
  }
  out.normals.resize(sum.size());
  for (std::size_t v = 0; v < sum.size(); ++v) out.normals[v] = normalize(sum[v]);
  return out;
}

std::vector<Vec3> face_normals(const Mesh& mesh) {
  std::vector<Vec3> n(mesh.triangles.size());
  for (std::size_t f = 0; f < n.size(); ++f) n[f] = normalize(area_normal(mesh, mesh.triangles[f]));
  return n;
}

std::vector<Vec3> vertex_normals(const Mesh& mesh) {
  std::vector<Vec3> n(mesh.positions.size());
  // Written in scalars on purpose: with Vec3 temporaries GCC 12 spills `a` to the stack as a
  // 16 + 8 byte pair and reloads it across the seam, a store-forwarding stall that made this
  // loop three times slower.
  const double* p = &mesh.positions.data()->x;
  double* out = &n.data()->x;
  for (const auto& t : mesh.triangles) {
    const double* a = p + 3 * t[0];
    const double* b = p + 3 * t[1];
    const double* c = p + 3 * t[2];
    const double ux = b[0] - a[0], uy = b[1] - a[1], uz = b[2] - a[2];
    const double vx = c[0] - a[0], vy = c[1] - a[1], vz = c[2] - a[2];
    // |cross| = 2·area: larger faces weigh more.
    const double cx = uy * vz - uz * vy, cy = uz * vx - ux * vz, cz = ux * vy - uy * vx;
    for (std::uint32_t v : t) {
      out[3 * v] += cx;
      out[3 * v + 1] += cy;
      out[3 * v + 2] += cz;
    }
  }
  for (auto& v : n) v = normalize(v);
  return n;
}

namespace {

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

VertexBuffer make_vertex_buffer(const Mesh& mesh, Normals mode, double mix, const UvAtlas* atlas) {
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
  optimize_for_gpu(vb);
  set_bounds(vb);
  return vb;
}

VertexBuffer sub_buffer(const VertexBuffer& vb, const std::vector<std::uint32_t>& indices) {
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
  optimize_for_gpu(out);
  set_bounds(out);
  return out;
}

}  // namespace rock
