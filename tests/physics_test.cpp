// The rock as a rigid body (rock/physics.hpp): closed forms, and an independent voxel estimate.
#include "rock/physics.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "mesh_check.hpp"
#include "rock/generate.hpp"
#include "rock/inflate.hpp"

namespace rock {
namespace {

TEST(Physics, AUnitCubeHasItsClosedForm) {
  const RigidBody b = rigid_body(test::unit_cube(), 1000);
  EXPECT_NEAR(b.mass, 1000, 1e-9);
  EXPECT_NEAR(length(b.center_of_mass), 0, 1e-12);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(b.inertia[i][j], i == j ? 1000.0 / 6 : 0, 1e-9);  // m(a² + b²)/12
}

TEST(Physics, ARegularIcosahedronHasItsClosedForm) {
  const Mesh ico = base_solid(Base::icosa);  // circumradius 1
  const double phi = (1 + std::sqrt(5.0)) / 2, edge = 4 / std::sqrt(10 + 2 * std::sqrt(5.0));
  const double volume = 5.0 / 12 * (3 + std::sqrt(5.0)) * edge * edge * edge;
  const RigidBody b = rigid_body(ico, 2700);
  EXPECT_NEAR(b.mass, 2700 * volume, 1e-9);
  const double moment = phi * phi / 10 * b.mass * edge * edge;  // the same about every axis
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(b.principal_moments[i], moment, 1e-9);
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(b.inertia[i][j], i == j ? moment : 0, 1e-9);
  }
}

// t > 0 where the ray from the origin along d meets triangle (a, b, c), else −1 (Möller–Trumbore).
double ray_hit(Vec3 d, Vec3 a, Vec3 b, Vec3 c) {
  const Vec3 e1 = b - a, e2 = c - a, p = cross(d, e2);
  const double det = dot(e1, p);
  if (std::abs(det) < 1e-18) return -1;
  const Vec3 s = Vec3{} - a;
  const double u = dot(s, p) / det;
  if (u < 0 || u > 1) return -1;
  const Vec3 q = cross(s, e1);
  const double v = dot(d, q) / det;
  if (v < 0 || u + v > 1) return -1;
  return dot(e2, q) / det;
}

// A voxel estimate that shares nothing with the divergence theorem: 40³ cell centres, each inside
// if the ray from the origin (the rock is star-shaped about it) leaves the rock beyond it.
TEST(Physics, MassCentreAndInertiaAgreeWithAVoxelEstimate) {
  for (const char* preset : {"chunky", "block", "menhir"}) {
    SCOPED_TRACE(preset);
    auto p = parse_params(std::vector<RawParam>{{"preset", preset}, {"seed", "3"}, {"iterations", "2"}});
    ASSERT_TRUE(p);
    if (p.value().method == Method::chip) p.value().unit = 0.25;  // a few hundred triangles
    const Mesh m = generate(p.value());
    const double density = 2700;
    const RigidBody exact = rigid_body(m, density);
    const MeshStats s = mesh_stats(m);
    constexpr int kCells = 40;
    const Vec3 extent = s.max - s.min;
    const Vec3 h = extent * (1.0 / kCells);
    const double cell = h.x * h.y * h.z;
    double mass = 0;
    Vec3 first;
    Matrix3 second{};
    for (int i = 0; i < kCells; ++i)
      for (int j = 0; j < kCells; ++j)
        for (int k = 0; k < kCells; ++k) {
          const Vec3 x = s.min + Vec3{(i + 0.5) * h.x, (j + 0.5) * h.y, (k + 0.5) * h.z};
          double exit = -1;
          for (const Triangle& t : m.triangles)
            if ((exit = ray_hit(x, m.positions[t[0]], m.positions[t[1]], m.positions[t[2]])) > 0) break;
          if (exit <= 1) continue;  // the surface is nearer than x: outside
          const double dm = density * cell;
          mass += dm;
          first = first + x * dm;
          const double c[3] = {x.x, x.y, x.z};
          for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b) second[a][b] += dm * c[a] * c[b];
        }
    EXPECT_NEAR(mass / exact.mass, 1, 0.01);
    const Vec3 centre = first * (1 / mass);
    EXPECT_LT(length(centre - exact.center_of_mass), 0.01 * s.max.x - 0.01 * s.min.x + 1e-9);
    // Inertia about the centre: I = tr(C)·1 − C with C the second moment about the centre.
    const double c[3] = {centre.x, centre.y, centre.z};
    Matrix3 cov{};
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) cov[a][b] = second[a][b] - mass * c[a] * c[b];
    const double trace = cov[0][0] + cov[1][1] + cov[2][2];
    for (int a = 0; a < 3; ++a) {
      const double voxel = trace - cov[a][a];
      EXPECT_NEAR(voxel / exact.inertia[a][a], 1, 0.01) << "axis " << a;
    }
  }
}

TEST(Physics, PrincipalAxesAreRightHandedAndTheOrientationRotatesOntoThem) {
  auto p = parse_params(std::vector<RawParam>{{"preset", "shard"}, {"seed", "2"}}).value();
  const RigidBody b = rigid_body(generate(p), p.density);
  EXPECT_NEAR(dot(cross(b.principal_axes[0], b.principal_axes[1]), b.principal_axes[2]), 1, 1e-9);
  const auto [x, y, z, w] = b.orientation;
  EXPECT_NEAR(x * x + y * y + z * z + w * w, 1, 1e-12);
  // The quaternion's rotation of the x axis is the first principal axis.
  const Vec3 rx{1 - 2 * (y * y + z * z), 2 * (x * y + z * w), 2 * (x * z - y * w)};
  EXPECT_NEAR(dot(rx, b.principal_axes[0]), 1, 1e-9);
  EXPECT_GE(b.principal_moments[0], b.principal_moments[1]);
  EXPECT_GE(b.principal_moments[1], b.principal_moments[2]);
}

// A physics engine takes the tensor as given: it must be symmetric to the last bit, whatever the
// rounding of the centre's products (the server test that found this compared [0][1] with [1][0]).
TEST(Physics, TheInertiaTensorIsExactlySymmetric) {
  for (const char* preset : {"boulder", "lumpy", "block", "shard", "eroded", "slab"})
    for (int seed = 0; seed < 8; ++seed) {
      auto p = parse_params(std::vector<RawParam>{{"preset", preset}, {"seed", std::to_string(seed)}}).value();
      const RigidBody b = rigid_body(generate(p), p.density);
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) ASSERT_EQ(b.inertia[i][j], b.inertia[j][i]) << preset << " seed " << seed;
    }
}

}  // namespace
}  // namespace rock
