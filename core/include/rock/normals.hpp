// rock/normals.hpp — face and vertex normals (thesis 3.4.1), creases, and the split vertices of
// smooth shading.
//
// Face normals are the normalised cross product of two edges. Vertex normals are the sum of the
// area-weighted face normals around a vertex, normalised: one pass over the triangles, O(V + F)
// (the thesis searched all faces for each vertex, O(V·F): 6.7 s at 20,480 triangles).
#pragma once

#include <cstdint>
#include <vector>

#include "rock/mesh.hpp"

namespace rock {

// The cross product of two edges of t: its normal, twice its area long.
Vec3 area_normal(const Mesh& mesh, const Triangle& t);
std::vector<Vec3> face_normals(const Mesh& mesh);    // one per triangle, unit length
std::vector<Vec3> vertex_normals(const Mesh& mesh);  // one per vertex, unit length

// Every edge whose two faces' normals differ by more than `degrees` (0 … 180), sorted. Used for
// inflated rocks, which have no feature edges of their own; 180 gives none.
std::vector<Edge> crease_edges(const Mesh& mesh, double degrees);
// The same with the mesh's edge_neighbours() at hand (rock/topology.hpp).
std::vector<Edge> crease_edges(const Mesh& mesh, double degrees, const std::vector<std::uint32_t>& neighbours);

// The vertices of smooth shading with creases: a mesh vertex is split into one vertex per fan of
// its triangles between creases, each with the area-weighted normal of its own fan. Without
// creases there is one vertex per mesh vertex, with vertex_normals()' normal, bit for bit.
struct CreasedVertices {
  std::vector<std::uint32_t> corner_vertex;  // 3 per triangle: the split vertex of each corner
  std::vector<std::uint32_t> source;         // per split vertex: the mesh vertex it came from
  std::vector<Vec3> normals;                 // per split vertex, unit length
};
CreasedVertices split_at_creases(const Mesh& mesh);

}  // namespace rock
