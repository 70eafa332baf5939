// rock/occlusion.hpp — per-vertex ambient occlusion of a closed mesh, for the preview's lighting.
//
// Each vertex is a small disc of a third of its triangles' area (Bunnell, "Dynamic Ambient
// Occlusion and Indirect Lighting", GPU Gems 2, ch. 14). A receiver at p with normal n is occluded
// by a disc at q of area A facing it by A / (πd² + A) · max(0, n·v) · max(0, −n_q·v), v the unit
// direction from p to q and d the distance. On a convex surface every other point lies below the
// tangent plane, so nothing is occluded; in a hollow the rim is above it and faces inward.
// Occluders farther than a fifth of the rock's extent are ignored (a uniform grid finds the near
// ones), and a fine mesh is thinned to about 1,024 occluders, so the cost stays O(V): ambient
// occlusion is low-frequency, and 1,024 discs over a rock are about 5 cm apart on a 1 m one.
#pragma once

#include <vector>

#include "rock/mesh.hpp"

namespace rock {

// One value per vertex: 1 = fully open, towards 0 = enclosed.
std::vector<float> vertex_occlusion(const Mesh& mesh);

}  // namespace rock
