// rock/uv_atlas.hpp — texture coordinates for a closed mesh: charts, flattened and packed.
//
// Each triangle goes to the one of the six cube directions nearest its broad normal (its normal
// averaged over a few rings of neighbours, so that relief does not speckle the directions) where
// its own normal is within 57° of that direction, else to the one nearest its own normal; each
// connected piece of one direction is a chart, flattened by orthographic projection along it.
// Projection keeps every triangle's shape up to its tilt θ: the map's singular values are 1 and
// cos θ, so in its nearest direction (cos θ ≥ 1/√3) a triangle's stretch (their ratio) is at most
// √3 ≈ 1.73 and its texel density within 0.58 … 1 of the flat value — by construction, not by
// tuning. A triangle two of whose neighbours chose another direction within 60° of its normal
// goes over to theirs (three passes; stretch ≤ 2, density ≥ 0.5 of flat): the ragged borders
// between directions on a lumpy or low-poly rock straighten, and straighter charts fill more of
// their rectangles. A piece under
// 1/50 of the triangles joins, whole, the direction most of its border has when every one of its
// triangles is within 60° of it (stretch ≤ 2, density ≥ 0.5 of flat), so the speckle along the
// cube edges of a rough rock does not become dozens of tiny charts. A rounded rock gets six
// pillow-shaped charts; a chipped rock's faces fall into the direction they face.
//
// A projected chart can still fold over itself (a spiral of front-facing triangles). Summed over
// positively oriented triangles, the number of triangles over a point is the winding number of the
// chart's boundary around it, so a chart whose boundary segments do not cross and form exactly one
// counter-clockwise loop (holes run clockwise) covers every point at most once. Where the boundary
// passes one vertex twice (a pinch) its loops may cross at that vertex unseen by a test of the
// segments, so there the wedges of the chart the passes bound must also be disjoint. A piece that fails
// is grown again from seed triangles, over neighbours within 53° of the seed's normal (stretch ≤
// 1/0.6), at half its size until it passes; one triangle always does. Charts left with fewer than
// 16 triangles then join the neighbour they border most where the union stays within 60° and
// passes the same check (a very rough rock leaves hundreds of them between its caps).
//
// Charts are turned to their smallest bounding rectangle (an edge of the convex hull: rotating
// calipers), scaled to one common texel density and skyline-packed (three sorted orders, then
// random neighbour swaps of the best, from a fixed stream) into the unit square with a gap of at
// least 4 texels (kPaddingTexels) between any two charts and 2 to the border at `texture_size`,
// at the largest density that fits. (Only if that many charts do not fit at any density does the
// gap shrink, to what fits: padding_texels.) Six pillows of about one size leave a third of any
// square empty however they are placed, so before the final packing up to six charts are cut in
// two (across their length or width, at a half, a third or a quarter), each time the cut of one
// of the three largest that packs densest, and the densest state seen is kept if it gains at
// least 1 %. A part of a chart keeps its direction, stretch and density and cannot fold over.
// Deterministic: additions, multiplications, divisions and sqrt only.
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

struct UvAtlas {
  int texture_size = 0;
  std::vector<std::uint32_t> chart;             // per triangle
  std::vector<std::array<float, 2>> corner_uv;  // 3 per triangle, in [0, 1]
  std::vector<UvChart> charts;
  double texels_per_metre = 0;
  int padding_texels = kPaddingTexels;  // the least gap between two charts (less only where
                                        // kPaddingTexels would not fit every chart at any density)
};

// What a user asks about an atlas (/rock.json), measured from its UVs: not made with every atlas,
// since an export needs none of it.
struct AtlasStats {
  std::size_t charts = 0;
  double utilisation = 0;     // UV area of the triangles / the unit square
  double density_within = 0;  // share of the surface whose UV/3D area ratio is 0.5 … 2 × the mean
  double density_spread = 0;  // largest / smallest ratio over the middle 95 % of the triangles
  double max_stretch = 0;     // largest ratio of a triangle map's singular values
};

UvAtlas make_uv_atlas(const Mesh& mesh, int texture_size);

// The atlas of the mesh made from `coarse`'s by `steps` rounds of sphere inflation's four-way
// split (rock/inflate.hpp: the children of triangle t are 4t … 4t + 3, the three corner children,
// then the centre): every triangle keeps its ancestor's chart, and every corner's UV is its
// ancestor's UVs at the corner's barycentric place: the same point of the subdivision domain.
// So a rough rock gets the few charts of its smooth coarse level, its triangles' UVs never fold
// (each is a piece of its ancestor's), and every level between the two shares the charts.
UvAtlas refine_atlas(const UvAtlas& coarse, int steps);

// The figures of AtlasStats computed from the UVs themselves.
AtlasStats atlas_stats(const Mesh& mesh, const UvAtlas& atlas);

}  // namespace rock
