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
  // Cells a third of the reach wide: the cells that can hold a point within reach of one are about
  // a ball around it, fewer occluders to test than in the 3³ cells of the reach around it.
  constexpr int kSplit = 3;
  const double cell_size = reach / kSplit;
  auto cell_of = [&](double x, double lo) { return static_cast<int>((x - lo) / cell_size); };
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

  // Receivers cell by cell, each cell's candidates (the occluders of the cells around it that can
  // lie within reach, in one fixed order) gathered once into one array that stays in cache.
  struct Occluder {
    Vec3 position, normal;
    double area;
    std::uint32_t vertex;
  };
  const double weight = static_cast<double>(stride);
  // dot(n, d) and dot(n, d/|d|) each round by under 3 ulp of |n|·|d| (a candidate beyond reach is
  // skipped anyway, so |d| ≤ reach, |n| = 1): a margin of 1e-14·reach, about 45 ulp, puts a
  // culled candidate's dot products on the same side of 0 in both.
  const double cull = 1e-14 * reach;
  std::vector<std::uint32_t> receivers_start(start.size(), 0), receivers(V);
  for (std::size_t r = 0; r < V; ++r) ++receivers_start[cell_of_vertex(r) + 1];
  for (std::size_t c = 1; c < receivers_start.size(); ++c) receivers_start[c] += receivers_start[c - 1];
  std::vector<std::uint32_t> placed(receivers_start.begin(), receivers_start.end() - 1);
  for (std::size_t r = 0; r < V; ++r) receivers[placed[cell_of_vertex(r)]++] = static_cast<std::uint32_t>(r);
  // The least distance between points of two cells k cells apart on an axis, in cells.
  const auto gap = [](int k) { return std::max(std::abs(k) - 1, 0); };
  std::vector<Occluder> near;
  for (int cz = 0; cz < nz; ++cz)
    for (int cy = 0; cy < ny; ++cy)
      for (int cx = 0; cx < nx; ++cx) {
        const std::size_t cell = cell_index(cx, cy, cz);
        if (receivers_start[cell] == receivers_start[cell + 1]) continue;
        near.clear();
        for (int z = std::max(cz - kSplit, 0); z <= std::min(cz + kSplit, nz - 1); ++z)
          for (int y = std::max(cy - kSplit, 0); y <= std::min(cy + kSplit, ny - 1); ++y)
            for (int x = std::max(cx - kSplit, 0); x <= std::min(cx + kSplit, nx - 1); ++x) {
              // No point of that cell within reach of this one's: skip it.
              if (gap(x - cx) * gap(x - cx) + gap(y - cy) * gap(y - cy) + gap(z - cz) * gap(z - cz) > kSplit * kSplit)
                continue;
              const std::size_t c = cell_index(x, y, z);
              for (std::uint32_t i = start[c]; i < start[c + 1]; ++i) {
                const std::uint32_t e = items[i];
                near.push_back({mesh.positions[e], normal[e], area[e] * weight, e});
              }
            }
        for (std::uint32_t i = receivers_start[cell]; i < receivers_start[cell + 1]; ++i) {
          const std::uint32_t r = receivers[i];
          const Vec3 p = mesh.positions[r], n = normal[r];
          double occlusion = 0;
          for (const Occluder& o : near) {
            if (o.vertex == r) continue;
            const Vec3 d = o.position - p;
            // Below the receiver's tangent plane, or the disc's back turned to it, by more than
            // any rounding of the normalised dot products below could undo: no occlusion, and no
            // square root to take (most candidates on a rock). The floats stay those of the full
            // test, which would find `facing` ≤ 0 here.
            if (dot(n, d) < -cull || dot(o.normal, d) > cull) continue;
            const double d2 = dot(d, d);
            if (d2 <= 0 || d2 > reach * reach) continue;
            const Vec3 v = d * (1 / std::sqrt(d2));
            const double facing = std::max(0.0, dot(n, v)) * std::max(0.0, -dot(o.normal, v));
            if (facing <= 0) continue;
            occlusion += o.area / (std::numbers::pi * d2 + o.area) * facing;
          }
          out[r] = static_cast<float>(std::clamp(1.0 - occlusion, 0.0, 1.0));
        }
      }
  return out;
}

}  // namespace rock
