// rock/inflate.hpp — sphere inflation (Söderlund 2015, section 3.2).
//
// A base solid on the unit sphere is distorted per vertex (y by squash_y, z by squash_z, x kept),
// then subdivided `iterations` times, each triangle into four. Every new vertex starts at its
// edge's midpoint m and moves radially outward by
//     M · s · R · strength · w
// where M is the edge-length movement L·k (eq. 3) or the half-distance movement (1 − |m|) / 2
// (eq. 2), s = 1/step under recursive smoothing (eq. 5), R a random factor drawn from `growth`
// (eq. 4), strength 1 in phase 1 and ½ afterwards (Phases), and w = |d ⊙ (1, ry, rz)| the
// per-axis vector scaling of the movement with fresh random ry, rz from the squash ranges.
//
// Guarantees, for every parameter set: exactly B·4^iterations triangles; a closed, outward,
// crack-free 2-manifold (a midpoint is made once per edge and shared by both triangles); and a
// surface that is star-shaped about the origin. The last follows because vertices only ever
// move along their own ray to a positive radius: det(a, b, c) of a triangle is multiplied by a
// positive factor, and the four children of a positive triangle are positive (det/4 each), so
// every triangle faces away from the origin and the radial projection onto the sphere is a
// bijection. Hence no self-intersections and genus 0.
#pragma once

#include "rock/mesh.hpp"
#include "rock/params.hpp"

namespace rock {

// The undistorted base solid: vertices on the unit sphere, triangles counter-clockwise outward.
Mesh base_solid(Base base);

// Sphere inflation in unit space (radius about 1), before roughness and scaling to `size`.
Mesh inflate(const Params& params);

// The hierarchy inflation builds, whatever the seed: vertex v of the rock at s steps is vertex v
// of the rock at more steps (never moved once placed), and its triangles are the parents of
// theirs. The triangles after `steps` steps of `base`:
std::vector<Triangle> inflation_triangles(Base base, int steps);
// The vertices step `step` (1 …) makes, each as {a, b, m}: m halves the edge a–b of the rock at
// step − 1.
std::vector<std::array<std::uint32_t, 3>> inflation_midpoints(Base base, int step);

}  // namespace rock
