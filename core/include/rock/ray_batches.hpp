// rock/ray_batches.hpp — the detail stage's tests of every vertex's ray against its seeded sites
// and facet planes (rock/detail.hpp), and the search for the planes' supports, over arrays of
// vertices in SIMD batches (rock/simd.hpp).
//
// They are dot products that no branch predictor follows, done in lanes of doubles; consecutive
// points are tested together only against the sites and planes near them, which leaves a few of
// the 24 each and the same bits as testing them all.
#pragma once

#include <cstddef>
#include <vector>

#include "rock/detail.hpp"
#include "rock/mesh.hpp"
#include "rock/simd.hpp"

namespace rock {

// The most sites or planes ray_fields takes (the detail stage has 24 of each).
constexpr std::size_t kMaxRayTargets = 64;

// What every point's ray meets, found in one pass over the points in SIMD batches:
struct RayFields {
  // |p|, each point's radius.
  std::vector<double> radius;
  // Where there are sites: the gap (D₁ − D₂)/r between its two largest dot products D with the
  // unit sites, Worley's F2 − F1 on the sphere of directions (0 on a border between two cells).
  std::vector<double> site_gap;
  // Where there are planes n·x = d (d > 0): the radius along its ray of the exact minimum of r
  // and those that face it (n·p > 10⁻⁹ r), r · min(1, d / n·p), the plane found by comparing
  // d·n'·p against d'·n·p (no division but the last).
  std::vector<double> facet_cut;
};

// The fields of every point (the gap is finite away from the origin): none or 2 to kMaxRayTargets sites, up to
// kMaxRayTargets planes. Each point's values are the same bits at every width and whichever
// points are passed with it.
RayFields ray_fields(const std::vector<Vec3>& points, const std::vector<Vec3>& sites, const std::vector<Plane>& planes,
                     Simd simd = Simd::best);

// For each direction n: the index of the point whose ray is nearest it, the largest n·p / |p|
// (the first of equal ones) among those away from the origin; points.size() where there is none.
std::vector<std::size_t> nearest_points(const std::vector<Vec3>& points, const std::vector<Vec3>& directions,
                                        Simd simd = Simd::best);

}  // namespace rock
