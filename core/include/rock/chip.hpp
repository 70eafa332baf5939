// rock/chip.hpp — segmented edges, feature edges and corner chipping (thesis 3.3), finished.
//
// The rock starts as a box whose 12 edges are feature edges (3.3.5). A corner is a vertex where
// exactly three feature edges meet. Chipping a corner (3.3.6) walks each of its three feature
// edges a fraction chip_depth (varied per edge by chip_variation) of its length and cuts the
// solid with the plane through the three points; the cut face's border becomes feature edges,
// so the three new corners again have three feature edges each. The work is done on the exact
// polyhedron first (every face a planar convex polygon, every vertex of degree three: the
// invariant holds by construction and check_features() verifies it), and only then tessellated:
// every feature edge is divided into N = floor(L / S_unit) segments with a small jitter along the
// edge (3.3.1), and each face is tessellated inside its fixed, shared boundary
// (rock/polygon_mesh.hpp), so neighbouring faces always fit.
//
// The result is convex before the optional radial roughness, so it is a closed, outward,
// star-shaped genus-0 manifold by the same argument as sphere inflation (rock/inflate.hpp).
#pragma once

#include <array>
#include <string>
#include <utility>
#include <vector>

#include "rock/detail.hpp"
#include "rock/mesh.hpp"
#include "rock/params.hpp"

namespace rock {

// A convex polyhedron: vertices and faces as counter-clockwise (seen from outside) vertex loops.
struct Polyhedron {
  std::vector<Vec3> vertices;
  std::vector<std::vector<std::uint32_t>> faces;
};

// The box a chipped rock starts from, before make_box() scales its longest side to 1: for
// shape=any, `box` with each dimension varied by ±box_variation by the seed; for another shape,
// the proportions draw_proportions() gives, lying flat (L along x, I along z, S along y).
Vec3 chip_box(const Params& params);

// The box of relative dimensions `box`, centred on the origin, longest side 1.
Polyhedron make_box(Vec3 box);

// "" when every vertex has exactly three feature edges (polyhedron edges), every edge borders
// exactly two faces in opposite directions and every face is planar and convex; else what breaks.
std::string check_features(const Polyhedron& p);

// Chips corner `v`, cutting each of its edges at the given fractions (edge order as found from
// the faces). False (and no change) if the cut would pass too close to other vertices, leave an
// edge shorter than `min_edge` or put the origin outside.
bool chip_corner(Polyhedron& p, std::uint32_t v, const std::array<double, 3>& fractions, double min_edge);

// Cuts away everything on the positive side of the plane {x : dot(n, x) = d} (n a unit vector):
// each face is clipped, a new face closes the cut, so the result is again a convex polyhedron
// whose every vertex has three feature edges. A chip of later rounds: it may take several corners
// at once, which a corner chip cannot. False (and no change) if the plane passes within a margin
// of a vertex, cuts nothing, would put the origin outside, or leaves an edge shorter than
// `min_edge` or a corner of a face under 30° (no good tessellation beats a face's own corner).
bool cut_by_plane(Polyhedron& p, Vec3 n, double d, double min_edge);

struct ChipRock {
  Mesh mesh;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> feature_edges;  // mesh edges on feature edges
  std::vector<std::uint32_t> corners;                                  // mesh vertices that are corners
  std::vector<Plane> planes;  // the polytope's face planes, which weathering rounds (rock/detail.hpp)
};

// The whole method for method=chip: box, rounds of chips, segmentation, tessellation, jitter,
// `subdivisions` (each triangle into four in its own plane) and roughness, in unit space (longest box side 1) before
// scaling to `size`.
ChipRock chip_rock(const Params& params);

}  // namespace rock
