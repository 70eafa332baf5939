// rock/detail.hpp — the detail stage: relief at every scale, after either method's shape and
// before the rock is scaled to its size.
//
// Every operation here changes each vertex's distance from the origin along its own ray, and
// only that: p ↦ p · r'/r with r' > 0, where r' is a function of the vertex's position before
// the stage (and of a few numbers of the whole rock: its extent, its mean edge, the support of
// the facet planes). Both methods give a surface that is star-shaped about the origin
// (rock/inflate.hpp; a chipped polytope is convex around it), and
//   det(r_a·a, r_b·b, r_c·c) = r_a·r_b·r_c·det(a, b, c),
// so no triangle seen from the origin turns over and no two meet: the rock stays a closed,
// outward, self-intersection-free 2-manifold whatever the parameters. And because r' depends on
// a vertex's own position, the vertices a coarser subdivision shares with a finer one move
// alike: level k stays a sampling of level k + 1.
//
// In order, each on the radius the last left:
//  - weathering of a chipped polytope: the radius becomes a smooth minimum of the distances to
//    its face planes along the ray, so edges and corners round over a width that grows with
//    `weathering`; crisp (the exact minimum) at 0;
//  - fracture facets (`facets`): 24 seeded planes, each cutting up to 15 % of the
//    rock's extent off the surface, the radius their (weathering-smoothed) minimum: planar
//    fracture faces meeting in sharp edges;
//  - crevices (`cracks`): grooves along the borders of the Voronoi cells of the facets' sites
//    on the sphere of directions (Worley's F2 − F1), their depth varying along them;
//  - bedding (`bedding`): ledges and grooves along a seeded bedding plane, layer by layer;
//  - self-affine relief (`relief`, `hurst`): octaves of gradient noise (rock/octave_noise.hpp,
//    every vertex at once; the crevices' and the bedding's noise too) from a
//    half of the extent down, each at twice the frequency and 2^−hurst of the amplitude
//    (Mandelbrot's fractional Brownian surface; fractured rock has hurst ≈ 0.8), band-limited
//    to what the mesh can hold: no octave shorter than 1.5 mean edge lengths (what is finer
//    belongs to the baked normal map). Weathering damps the finest octaves.
// Deterministic: additions, multiplications, divisions, sqrt and floor only.
#pragma once

#include <vector>

#include "rock/mesh.hpp"
#include "rock/params.hpp"

namespace rock {

// A plane n·x = d with unit n, of a convex polytope around the origin (d > 0).
struct Plane {
  Vec3 n;
  double d;
};

// Whether the parameters ask for any detail at all (else add_detail changes nothing).
bool has_detail(const Params& params);

// The detail stage over `mesh` (unit space, about the origin). `planes`: the face planes of a
// chipped rock's polytope (rock/chip.hpp), which weathering rounds; empty for inflation.
void add_detail(Mesh& mesh, const Params& params, const std::vector<Plane>& planes);

// The relief octaves' amplitude ratio 2^−hurst, from + and × only (a series, not libm's pow).
double octave_gain(double hurst);

// The relief octaves finer than a mesh of mean edge `mean_edge` (metres, at the rock's size) can
// hold: what the preview's bump mapping and the baked normal map draw, continuing the geometry's
// series. The first such octave's wavelength and amplitude (metres) and the gain per octave; an
// amplitude of 0 when there is no relief.
struct FineRelief {
  double wavelength = 0, amplitude = 0, gain = 0;
};
FineRelief fine_relief(const Params& params, double mean_edge);

}  // namespace rock
