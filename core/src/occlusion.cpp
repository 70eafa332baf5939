// Ambient occlusion by disc occluders (rock/occlusion.hpp).
#include "rock/occlusion.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "rock/normals.hpp"

namespace rock {

std::vector<float> vertex_occlusion(const Mesh& mesh) {
  const std::size_t V = mesh.positions.size();
  std::vector<float> out(V, 1.0f);
  if (V == 0) return out;
  const std::vector<Vec3> normal = vertex_normals(mesh);
  std::vector<double> area(V, 0);
  for (const Triangle& t : mesh.triangles) {
    const Vec3 a = mesh.positions[t[0]];
    const double third = length(cross(mesh.positions[t[1]] - a, mesh.positions[t[2]] - a)) / 6;
    for (std::uint32_t v : t) area[v] += third;
  }
  // Occluders: every vertex, or every k-th one standing for k vertices' area.
  constexpr std::size_t kMaxOccluders = 1024;
  const std::size_t stride = (V + kMaxOccluders - 1) / kMaxOccluders;

  const MeshStats bounds = mesh_stats(mesh);
  const double reach =
      0.2 * std::max({bounds.max.x - bounds.min.x, bounds.max.y - bounds.min.y, bounds.max.z - bounds.min.z, 1e-12});
  auto cell_of = [&](double x, double lo) { return static_cast<int>((x - lo) / reach); };
  const int nx = cell_of(bounds.max.x, bounds.min.x) + 1, ny = cell_of(bounds.max.y, bounds.min.y) + 1,
            nz = cell_of(bounds.max.z, bounds.min.z) + 1;
  auto cell_index = [&](int x, int y, int z) { return (static_cast<std::size_t>(z) * ny + y) * nx + x; };
  // Occluders bucketed by cell (counting sort).
  std::vector<std::uint32_t> start(static_cast<std::size_t>(nx) * ny * nz + 1, 0), items;
  auto cell_of_vertex = [&](std::size_t v) {
    const Vec3 p = mesh.positions[v];
    return cell_index(cell_of(p.x, bounds.min.x), cell_of(p.y, bounds.min.y), cell_of(p.z, bounds.min.z));
  };
  for (std::size_t v = 0; v < V; v += stride) ++start[cell_of_vertex(v) + 1];
  for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
  items.resize(start.back());
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  for (std::size_t v = 0; v < V; v += stride) items[fill[cell_of_vertex(v)]++] = static_cast<std::uint32_t>(v);

  const double weight = static_cast<double>(stride);
  for (std::size_t r = 0; r < V; ++r) {
    const Vec3 p = mesh.positions[r], n = normal[r];
    const int cx = cell_of(p.x, bounds.min.x), cy = cell_of(p.y, bounds.min.y), cz = cell_of(p.z, bounds.min.z);
    double occlusion = 0;
    for (int z = std::max(cz - 1, 0); z <= std::min(cz + 1, nz - 1); ++z)
      for (int y = std::max(cy - 1, 0); y <= std::min(cy + 1, ny - 1); ++y)
        for (int x = std::max(cx - 1, 0); x <= std::min(cx + 1, nx - 1); ++x) {
          const std::size_t c = cell_index(x, y, z);
          for (std::uint32_t i = start[c]; i < start[c + 1]; ++i) {
            const std::uint32_t e = items[i];
            if (e == r) continue;
            const Vec3 d = mesh.positions[e] - p;
            const double d2 = dot(d, d);
            if (d2 <= 0 || d2 > reach * reach) continue;
            const Vec3 v = d * (1 / std::sqrt(d2));
            const double facing = std::max(0.0, dot(n, v)) * std::max(0.0, -dot(normal[e], v));
            if (facing <= 0) continue;
            const double a = area[e] * weight;
            occlusion += a / (std::numbers::pi * d2 + a) * facing;
          }
        }
    out[r] = static_cast<float>(std::clamp(1.0 - occlusion, 0.0, 1.0));
  }
  return out;
}

}  // namespace rock
