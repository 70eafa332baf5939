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
  std::vector<std::uint32_t> fill(offset.begin(), offset.end() - 1);
  for (std::uint32_t k = 0; k < 3 * F; ++k) around[fill[triangles[k / 3][k % 3]]++] = k;
  std::vector<std::uint32_t> out(3 * F, UINT32_MAX);
  for (std::uint32_t k = 0; k < 3 * F; ++k) {
    const std::uint32_t t = k / 3, a = triangles[t][k % 3], b = triangles[t][(k + 1) % 3];
    for (std::uint32_t i = offset[a]; i < offset[a + 1]; ++i) {
      const std::uint32_t c = around[i], n = c / 3;    // corner c of triangle n is at a
      if (n != t && triangles[n][(c + 2) % 3] == b) {  // n runs b → a: the same edge
        out[k] = c;
        break;
      }
    }
  }
  return out;
}

}  // namespace rock
