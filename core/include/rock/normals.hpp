// rock/normals.hpp — face and vertex normals (thesis 3.4.1) and the vertex buffer of an export.
//
// Face normals are the normalised cross product of two edges. Vertex normals are the sum of the
// area-weighted face normals around a vertex, normalised: one pass over the triangles, O(V + F)
// (the thesis searched all faces for each vertex, O(V·F): 6.7 s at 20,480 triangles).
#pragma once

#include <cstdint>
#include <vector>

#include "rock/mesh.hpp"
#include "rock/params.hpp"
#include "rock/uv_atlas.hpp"

namespace rock {

std::vector<Vec3> face_normals(const Mesh& mesh);    // one per triangle, unit length
std::vector<Vec3> vertex_normals(const Mesh& mesh);  // one per vertex, unit length

// For each triangle edge (corner i to corner i+1), the corner of the neighbouring triangle that
// holds the same edge's start vertex: 3 per triangle; UINT32_MAX where there is none.
std::vector<std::uint32_t> edge_neighbours(const Mesh& mesh);

// Every edge whose two faces' normals differ by more than `degrees` (0 … 180), sorted. Used for
// inflated rocks, which have no feature edges of their own; 180 gives none.
std::vector<Edge> crease_edges(const Mesh& mesh, double degrees);

// The vertices of smooth shading with creases: a mesh vertex is split into one vertex per fan of
// its triangles between creases, each with the area-weighted normal of its own fan. Without
// creases there is one vertex per mesh vertex, with vertex_normals()' normal, bit for bit.
struct CreasedVertices {
  std::vector<std::uint32_t> corner_vertex;  // 3 per triangle: the split vertex of each corner
  std::vector<std::uint32_t> source;         // per split vertex: the mesh vertex it came from
  std::vector<Vec3> normals;                 // per split vertex, unit length
};
CreasedVertices split_at_creases(const Mesh& mesh);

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
// (meshoptimizer), so the same mesh in another order is another file.
// normals=smooth shares vertices and uses vertex normals, split along the mesh's creases. normals=flat gives each
// triangle its own three vertices with the face normal; normals=mix does the same with normalize(lerp(face, vertex,
// mix)) (3.4.2), so mix = 0 is flat and mix = 1 is smooth.
// With `atlas`, vertices are split along chart borders too, and carry UVs, tangents and sources.
VertexBuffer make_vertex_buffer(const Mesh& mesh, Normals normals, double mix, const UvAtlas* atlas = nullptr);

// The vertices of `vb` that `indices` (into vb's vertices) use, with their attributes as they are,
// in GPU order: a level of detail that keeps level 0's normals, UVs and tangents, so it shares
// the textured rock's atlas and maps.
VertexBuffer sub_buffer(const VertexBuffer& vb, const std::vector<std::uint32_t>& indices);

}  // namespace rock
