// rock/mesh.hpp — the triangle mesh that flows from generation to export.
//
// Plain data: positions, counter-clockwise (outward-facing) triangles, and the edges that are
// creases. Normals are computed from it on export (rock/normals.hpp), never stored twice.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace rock {

struct Vec3 {
  double x = 0, y = 0, z = 0;
  constexpr Vec3 operator+(Vec3 o) const { return {x + o.x, y + o.y, z + o.z}; }
  constexpr Vec3 operator-(Vec3 o) const { return {x - o.x, y - o.y, z - o.z}; }
  constexpr Vec3 operator*(double s) const { return {x * s, y * s, z * s}; }
  constexpr bool operator==(const Vec3&) const = default;
};
constexpr double dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
constexpr Vec3 cross(Vec3 a, Vec3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
// sqrt is correctly rounded (IEEE 754), so these give the same bits everywhere.
inline double length(Vec3 v) { return std::sqrt(dot(v, v)); }
inline Vec3 normalize(Vec3 v) {  // the zero vector stays zero
  const double l = length(v);
  return l > 0 ? v * (1.0 / l) : v;
}

using Triangle = std::array<std::uint32_t, 3>;
using Edge = std::array<std::uint32_t, 2>;  // vertex indices, lower first

struct Mesh {
  std::vector<Vec3> positions;
  std::vector<Triangle> triangles;  // counter-clockwise seen from outside
  // Creases: edges where the surface is not smooth (a chipped rock's feature edges, or where the
  // faces meet at more than `crease` degrees). Sorted; smooth normals are not averaged across them.
  std::vector<Edge> creases;
};

// Geometry a user asks about (/rock.json).
struct MeshStats {
  Vec3 min, max;      // bounding box
  double area = 0;    // surface area, m²
  double volume = 0;  // enclosed volume, m³ (divergence theorem; exact for a closed mesh)
};
MeshStats mesh_stats(const Mesh& mesh);

// The longest side of the bounding box (cheaper than mesh_stats when that is all one needs).
double longest_extent(const Mesh& mesh);

// The mean length of the triangles' edges (each shared edge counted from both sides); above
// 2 × `sample` triangles, of an even sample of at least `sample` of them (0: all).
double mean_edge(const Mesh& mesh, std::size_t sample = 4096);

}  // namespace rock
