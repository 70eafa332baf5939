// rock/ray_batches.hpp — the detail stage's tests of every vertex's ray against its seeded sites
// and facet planes (rock/detail.hpp), over arrays of vertices in SIMD batches (rock/simd.hpp).
//
// Both are a few dozen dot products per vertex that no branch predictor follows; in lanes of
// doubles they cost a few nanoseconds a vertex. Every width gives the same bits.
#pragma once

#include <vector>

#include "rock/detail.hpp"
#include "rock/mesh.hpp"
#include "rock/simd.hpp"

namespace rock {

// For each point p at radius r = |p| > 0 (given): the gap (D₁ − D₂)/r between its two largest
// dot products D with the unit `sites`, Worley's F2 − F1 on the sphere of directions (0 on a
// border between two sites' cells). At least two sites.
std::vector<double> site_gaps(const std::vector<Vec3>& points, const std::vector<double>& radius,
                              const std::vector<Vec3>& sites, Simd simd = Simd::best);

// For each point p at radius r = |p| > 0: the radius along its ray of the exact minimum of r and
// the planes n·x = d (d > 0) that face it (n·p > 10⁻⁹ r): r · min(1, d / n·p), the plane
// found by comparing d·n'·p against d'·n·p (no division but the last).
std::vector<double> plane_cuts(const std::vector<Vec3>& points, const std::vector<double>& radius,
                               const std::vector<Plane>& planes, Simd simd = Simd::best);

}  // namespace rock
