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

#include <array>
#include <optional>
#include <string>

#include "rock/mesh.hpp"
#include "rock/params.hpp"

namespace rock {

// A box along three orthonormal, right-handed axes: what OMI_physics_shape's `box` and every
// engine's box shape take (a size, and the node's translation and rotation).
struct OrientedBox {
  Vec3 center;
  std::array<Vec3, 3> axes;  // right-handed: cross(axes[0], axes[1]) = axes[2]
  Vec3 size;                 // full extents along axes[0], axes[1], axes[2]
};

struct Collider {
  Mesh mesh;                       // closed, convex, outward triangles
  double volume = 0;               // m³
  std::optional<OrientedBox> box;  // kind box: the box itself (mesh holds its 12 triangles)
};

// The collider `kind` asks for (Collider::none gives an empty one). A hull Qhull could not build
// (fewer than four points off a plane, never the case for a rock) falls back to the box.
Collider make_collider(const Mesh& mesh, ColliderKind kind, int max_vertices);

// The oriented box around `mesh` along its principal axes, and the same box as 12 outward
// triangles over its 8 corners.
OrientedBox principal_box(const Mesh& mesh);
Mesh box_mesh(const OrientedBox& box);
Mesh oriented_box(const Mesh& mesh);

}  // namespace rock
