// Adjacency of a triangle mesh (rock/topology.hpp).
#include "rock/topology.hpp"

namespace rock {

// Found through each vertex's triangle list (a closed 2-manifold has one neighbour per edge).
std::vector<std::uint32_t> edge_neighbours(const Mesh& mesh) {
  return edge_neighbours(mesh.triangles, mesh.positions.size());
}

std::vector<std::uint32_t> edge_neighbours(const std::vector<Triangle>& triangles, std::size_t vertex_count) {
  const std::size_t V = vertex_count, F = triangles.size();
  std::vector<std::uint32_t> offset(V + 1, 0), around(3 * F);
  for (const Triangle& t : triangles)
    for (std::uint32_t v : t) ++offset[v + 1];
  for (std::size_t v = 0; v < V; ++v) offset[v + 1] += offset[v];
  // Beside each corner around a vertex, the vertex before it in its triangle: the search below
  // then reads one array in order instead of each candidate's triangle.
  std::vector<std::uint32_t> fill(offset.begin(), offset.end() - 1), before(3 * F);
  for (std::uint32_t t = 0; t < F; ++t)
    for (std::uint32_t j = 0; j < 3; ++j) {
      const std::uint32_t i = fill[triangles[t][j]]++;
      around[i] = 3 * t + j;
      before[i] = triangles[t][(j + 2) % 3];
    }
  std::vector<std::uint32_t> out(3 * F, UINT32_MAX);
  for (std::uint32_t t = 0; t < F; ++t)
    for (std::uint32_t j = 0; j < 3; ++j) {
      const std::uint32_t a = triangles[t][j], b = triangles[t][(j + 1) % 3];
      for (std::uint32_t i = offset[a]; i < offset[a + 1]; ++i)
        // corner around[i] is at a in a triangle that runs b → a: the same edge
        if (before[i] == b && around[i] / 3 != t) {
          out[3 * t + j] = around[i];
          break;
        }
    }
  return out;
}

}  // namespace rock
