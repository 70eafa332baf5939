// rock/topology.hpp — adjacency of a triangle mesh: which corner of which triangle shares an edge.
#pragma once

#include <cstdint>
#include <vector>

#include "rock/mesh.hpp"

namespace rock {

// For each triangle edge (corner i to corner i+1), the corner of the neighbouring triangle that
// holds the same edge's start vertex: 3 per triangle; UINT32_MAX where there is none.
std::vector<std::uint32_t> edge_neighbours(const Mesh& mesh);
// The same for triangles over `vertex_count` vertices, without a mesh's positions.
std::vector<std::uint32_t> edge_neighbours(const std::vector<Triangle>& triangles, std::size_t vertex_count);

}  // namespace rock
