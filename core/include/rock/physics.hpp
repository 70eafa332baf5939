// rock/physics.hpp — the rock as a rigid body: mass, centre of mass and inertia, exact for the
// closed triangle mesh (the solid's moments by the divergence theorem, rock/shape.hpp), at a
// uniform density. What a physics engine (Jolt, PhysX, Bullet, Godot, Unity) needs to drop the
// rock in without computing it again.
#pragma once

#include <array>

#include "rock/mesh.hpp"
#include "rock/shape.hpp"

namespace rock {

struct RigidBody {
  double mass = 0;                            // kg
  Vec3 center_of_mass;                        // m, in the mesh's frame
  Matrix3 inertia{};                          // kg·m², about the centre of mass, in the mesh's frame
  std::array<double, 3> principal_moments{};  // kg·m², descending
  std::array<Vec3, 3> principal_axes;         // unit, right-handed, the axes of principal_moments
  // The rotation that takes the mesh's axes onto principal_axes, as a unit quaternion x, y, z, w
  // (glTF's order): what OMI_physics_body's inertiaOrientation asks for.
  std::array<double, 4> orientation{0, 0, 0, 1};
};

// `density` in kg/m³. The inertia tensor is I = ρ (tr(C)·1 − C) with C the covariance of the solid.
RigidBody rigid_body(const Mesh& mesh, double density);

}  // namespace rock
