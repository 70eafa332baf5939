// rock/collider.hpp — a collision shape for physics engines, shipped with the rock so a game
// need not compute one (engines cap convex hulls at 255 vertices: PhysX's limit).
//
//  - hull: the convex hull of the render vertices (Qhull, Barber, Dobkin & Huhdanpaa 1996),
//    reduced to at most `max_vertices`: candidate vertices (the exact hull's for up to 1,024 points,
//    else the support points of a few hundred directions), spread by farthest-point sampling, their
//    hull, then scaled about its centroid just enough to contain every render vertex again;
//  - box: the oriented bounding box along the solid's principal axes (rock/shape.hpp).
// Both contain every vertex of the mesh; the hull is convex with outward triangles.
#pragma once

#include <string>

#include "rock/mesh.hpp"
#include "rock/params.hpp"

namespace rock {

struct Collider {
  Mesh mesh;          // closed, convex, outward triangles
  double volume = 0;  // m³
};

// The collider `kind` asks for (Collider::none gives an empty one). A hull Qhull could not build
// (fewer than four points off a plane, never the case for a rock) falls back to the box.
Collider make_collider(const Mesh& mesh, ColliderKind kind, int max_vertices);

// The oriented box around `mesh` along its principal axes, as 12 outward triangles.
Mesh oriented_box(const Mesh& mesh);

}  // namespace rock
