// Face and vertex normals, creases and the split vertices of smooth shading (rock/normals.hpp).
#include "rock/normals.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "rock/topology.hpp"

namespace rock {
namespace {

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

// cross(b − a, c − a) of triangle t, twice its area vector, from the positions as plain doubles
// `p`: the same operations as area_normal, in scalars. With Vec3 temporaries GCC 12 spills `a` to
// the stack as a 16 + 8 byte pair and reloads it across the seam, a store-forwarding stall that
// made the loops below three to four times slower.
struct Doubled {
  double x, y, z;
};
inline __attribute__((always_inline)) Doubled doubled_area(const double* p, const Triangle& t) {
  const double* a = p + 3 * t[0];
  const double* b = p + 3 * t[1];
  const double* c = p + 3 * t[2];
  const double ux = b[0] - a[0], uy = b[1] - a[1], uz = b[2] - a[2];
  const double vx = c[0] - a[0], vy = c[1] - a[1], vz = c[2] - a[2];
  return {uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx};
}

bool is_crease(const std::vector<Edge>& creases, std::uint32_t a, std::uint32_t b) {
  const Edge e = {std::min(a, b), std::max(a, b)};
  return std::binary_search(creases.begin(), creases.end(), e);
}
}  // namespace

Vec3 area_normal(const Mesh& m, const Triangle& t) {
  const Vec3 a = m.positions[t[0]];
  return cross(m.positions[t[1]] - a, m.positions[t[2]] - a);
}

std::vector<Edge> crease_edges(const Mesh& mesh, double degrees) {
  if (degrees >= 180) return {};
  return crease_edges(mesh, degrees, edge_neighbours(mesh));
}

std::vector<Edge> crease_edges(const Mesh& mesh, double degrees, const std::vector<std::uint32_t>& next) {
  std::vector<Edge> out;
  if (degrees >= 180) return out;
  const double threshold = cos_degrees(degrees);
  const std::vector<Vec3> n = face_normals(mesh);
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
  // normalize(area_normal(…)), the same operations in the same order, in scalars.
  const double* p = &mesh.positions.data()->x;
  for (std::size_t f = 0; f < n.size(); ++f) {
    const Doubled c = doubled_area(p, mesh.triangles[f]);
    const double l = std::sqrt(c.x * c.x + c.y * c.y + c.z * c.z), s = l > 0 ? 1.0 / l : 1.0;
    n[f] = {c.x * s, c.y * s, c.z * s};
  }
  return n;
}

std::vector<Vec3> vertex_normals(const Mesh& mesh) {
  std::vector<Vec3> n(mesh.positions.size());
  const double* p = &mesh.positions.data()->x;
  double* out = &n.data()->x;
  for (const auto& t : mesh.triangles) {
    const Doubled c = doubled_area(p, t);  // |c| = 2·area: larger faces weigh more
    for (std::uint32_t v : t) {
      out[3 * v] += c.x;
      out[3 * v + 1] += c.y;
      out[3 * v + 2] += c.z;
    }
  }
  for (auto& v : n) v = normalize(v);
  return n;
}

}  // namespace rock
