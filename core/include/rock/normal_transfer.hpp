// rock/normal_transfer.hpp — a finer rock's normals at every texel of a coarser one's atlas: the
// geometry half of a high-to-low bake (the renderer turns them into the tangent-space normal map).
//
// Both rocks are star-shaped about the origin (rock/detail.hpp: every operation after the shape
// only moves a vertex along its own ray), so each is the graph of a radius over the sphere of
// directions, and a point of one corresponds to the point of the other on the same ray from the
// origin: central projection, one-to-one between the two surfaces whatever their triangulations
// (a coarser level of the hierarchy, a simplified level, or the same rock subdivided further). So
// no texel is missed or counted twice, and no cage or ray distance is needed, as a ray-cast bake
// (xNormal, Substance) needs them.
//
// For every texel centre inside a triangle of the target's atlas (inclusive, so every texel GL
// draws is among them), the target point is its barycentric place on the triangle; the source
// triangle whose cone from the origin holds it is found by walking across the source from the
// last one found (step over the edge whose plane through the origin the ray lies beyond, the
// farthest), and the source's normal there is its corners' shading normals (split at its creases,
// as its vertex buffer has them) at the ray's barycentric place. Texels are visited triangle by
// triangle in the target's order, so consecutive walks are a step or two. Deterministic:
// additions, multiplications, divisions and sqrt only, in one order.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "rock/mesh.hpp"
#include "rock/params.hpp"
#include "rock/uv_atlas.hpp"

namespace rock {

// The finest rock a bake reads is at most iterations 8 of an icosahedron.
inline constexpr std::uint64_t kMaxBakeSourceTriangles = 1310720;

// The rock a textured rock's normal map is baked from: the same rock at level 0, subdivided
// further (iterations for inflation, subdivisions for chipping) while the finer rock has at most
// one triangle per two texels of the map (finer than that a texel could not show it) and at most
// kMaxBakeSourceTriangles. nullopt when that is the served mesh itself (level 0, no finer step
// fits): its own normals and the analytic bump are then the whole bake. `served_triangles`, the
// served mesh's, counts a chipped rock (whose triangles the parameters only bound: level 0 has
// about served_triangles · 2^lod); inflation's counts are exact. A function of the parameters
// alone (the served mesh is), so the bytes are the same on every server.
struct BakeSource {
  Params params;
  std::uint64_t triangles = 0;  // exact, but for a chipped rock's odd level (about)
};
std::optional<BakeSource> bake_source(const Params& served, std::uint64_t served_triangles);

// The most triangles a finer rock is refined to for maps of `pixels` square: one per two
// texels, at most kMaxBakeSourceTriangles (a coarser level's own level 0 may be larger).
std::uint64_t bake_source_limit(int pixels);

// At most how many triangles bake_source's rock has, from the parameters alone (for budgets,
// before the served mesh exists); 0 without textures.
std::uint64_t bake_source_triangles_at_most(const Params& served);

struct TexelNormals {
  int size = 0;  // texels per side, the atlas's
  // 4 per texel, row v = 0 first, as 16-bit signed normalized integers (x · 32767): the unit
  // normal and ½ + ½ · the source's ambient occlusion there (rock/occlusion.hpp, of its vertices,
  // interpolated; so w > 0: 1 open, ½ enclosed), or 0, 0, 0, 0 where no triangle covers the
  // texel (w = −1: its ray found none).
  // Four, as GL keeps them, so the upload is a copy; 16 bits, 50 times finer than the map's 8.
  std::vector<std::int16_t> normal;
  double source_edge = 0;  // the source's mean edge: the baked bump continues its relief below it
  std::size_t missed = 0;  // covered texels whose ray found no source triangle (none expected)
};

// The source's shading normals and ambient occlusion at the texels of `atlas` (made for `target`).
TexelNormals transfer_normals(const Mesh& target, const UvAtlas& atlas, const Mesh& source);

}  // namespace rock
