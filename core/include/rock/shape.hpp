// rock/shape.hpp — what a rock's shape is, measured, and the proportions the `shape` parameter
// asks for.
//
// Geologists describe a clast by its principal extents L ≥ I ≥ S (long, intermediate, short) and
// classify it by Zingg's (1935) ratios I/L and S/I, each against 2/3: equant (both ≥ 2/3), disc
// (flat: S/I < 2/3), rod (long: I/L < 2/3), blade (both < 2/3). Wadell's sphericity
// ψ = π^⅓ (6V)^⅔ / A is 1 for a ball and falls as a shape flattens, lengthens or grows corners.
//
// Measured here from the closed mesh itself: the solid's moments by the divergence theorem
// (a tetrahedron from the origin per triangle, as in Eberly's "Polyhedral Mass Properties"), the
// principal axes as the eigenvectors of its covariance (cyclic Jacobi: square roots and divisions
// only, so the same bits everywhere), and the extents as the spread of the vertices along them.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

#include "rock/mesh.hpp"
#include "rock/params.hpp"

namespace rock {

using Matrix3 = std::array<std::array<double, 3>, 3>;

// The solid's volume, centroid and covariance ∫(x − c)(x − c)ᵀ dV about the centroid, for a closed
// outward mesh. Exact for the triangle mesh (no voxels, no sampling).
struct SolidMoments {
  double volume = 0;
  Vec3 centroid;
  Matrix3 covariance{};
};
SolidMoments solid_moments(const Mesh& mesh);

// Eigen-decomposition of a symmetric matrix: values in descending order, axes[i] the unit
// eigenvector of values[i] (sign chosen so its largest component is positive).
struct Eigen3 {
  std::array<double, 3> values{};
  std::array<Vec3, 3> axes;
};
Eigen3 symmetric_eigen(const Matrix3& m);

enum class Zingg { equant, disc, rod, blade };
std::string_view to_string(Zingg);
Zingg zingg_class(double i_over_l, double s_over_i);

struct ShapeStats {
  std::array<double, 3> extents{};  // L ≥ I ≥ S, along `axes`
  std::array<Vec3, 3> axes;         // the principal axes they were measured along
  double i_over_l = 0, s_over_i = 0;
  Zingg zingg = Zingg::equant;
  double sphericity = 0;  // Wadell's ψ, in (0, 1]
};
ShapeStats shape_stats(const Mesh& mesh);

// The proportions the `shape` parameter asks for: drawn by the seed from the class's part of
// Zingg's diagram, kept 0.05 away from its 2/3 borders so that what chipping or noise does
// afterwards does not change the class.
struct Proportions {
  double i_over_l = 1, s_over_i = 1;
};
Proportions draw_proportions(Shape shape, std::uint64_t seed);

// Scales the mesh about the origin along its own principal axes so that its extents have the
// given proportions, L unchanged. A linear map with positive determinant: closed, outward,
// free of self-intersections and star-shaped about the origin stay so.
void fit_proportions(Mesh& mesh, Proportions target);

}  // namespace rock
