// rock/uv_atlas.hpp — texture coordinates for a closed mesh: charts, flattened and packed.
//
// Charts grow from seed triangles over edge neighbours whose normal is within about 53° of the
// seed's (cos ≥ 0.6) and are flattened by orthographic projection along that normal. Projection
// keeps every triangle's shape up to the tilt: its map's singular values are 1 and cos θ ≥ 0.6, so
// the stretch (their ratio) is at most 1/0.6 ≈ 1.67 and the texel density of every triangle lies
// within 0.6 … 1 of the flat value — by construction, not by tuning. A chipped rock's planar faces
// become charts of their own; an inflated rock gets a few caps and the pieces between them.
//
// A projected chart can still fold over itself (a spiral of front-facing triangles). Summed over
// positively oriented triangles, the number of triangles over a point is the winding number of the
// chart's boundary around it, so a chart whose boundary segments do not cross and form exactly one
// counter-clockwise loop (holes run clockwise) covers every point at most once. A chart that fails
// is grown again at half its size until it passes; one triangle always does.
//
// Charts are turned to their principal axes, scaled to one common texel density and packed in
// shelves into the unit square with a gap of at least 4 texels (kPaddingTexels) between any two
// charts and 2 to the border at `texture_size`, at the largest density that fits. Deterministic:
// additions, multiplications, divisions and sqrt only.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "rock/mesh.hpp"

namespace rock {

inline constexpr int kPaddingTexels = 4;

struct UvChart {
  Vec3 normal;   // the projection direction
  Vec3 u_axis;   // the 3D direction in which u grows
  Vec3 up_axis;  // the 3D direction in which v falls (up in the image: glTF's v runs down it)
  std::uint32_t triangles = 0;
  std::array<int, 4> texels{};  // its rectangle in the texture: x, y, width, height (with padding)
};

struct AtlasStats {
  std::size_t charts = 0;
  double utilisation = 0;     // UV area of the triangles / the unit square
  double density_within = 0;  // share of the surface whose UV/3D area ratio is 0.5 … 2 × the mean
  double density_spread = 0;  // largest / smallest ratio over the middle 95 % of the triangles
  double max_stretch = 0;     // largest ratio of a triangle map's singular values
  double texels_per_metre = 0;
};

struct UvAtlas {
  int texture_size = 0;
  std::vector<std::uint32_t> chart;             // per triangle
  std::vector<std::array<float, 2>> corner_uv;  // 3 per triangle, in [0, 1]
  std::vector<UvChart> charts;
  AtlasStats stats;
};

UvAtlas make_uv_atlas(const Mesh& mesh, int texture_size);

// The figures of AtlasStats computed from the UVs themselves.
AtlasStats atlas_stats(const Mesh& mesh, const UvAtlas& atlas);

}  // namespace rock
