// rock/relief.hpp — how much relief a surface has at each length scale: the measure the detail
// stage is judged by (rock/detail.hpp, bench/RESULTS.md).
//
// Relief at scale ℓ is the RMS distance, along each vertex's normal, from the surface to its own
// smoothing at that scale: the umbrella operator (each vertex moved half-way to the mean of its
// neighbours, all at once) applied (ℓ / mean edge)² times, which smooths away what is shorter
// than about ℓ. As a fraction of the longest extent L. A self-affine surface (fractured rock)
// has relief ∝ ℓ^H with a Hurst exponent H of about 0.8; a smooth one grows faster (H ≥ 1.2).
#pragma once

#include <span>
#include <vector>

#include "rock/mesh.hpp"

namespace rock {

// Relief at each of `scales` (fractions of L, ascending), as fractions of L.
std::vector<double> relief_at(const Mesh& mesh, std::span<const double> scales);

}  // namespace rock
