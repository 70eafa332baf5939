// Mass properties of a closed mesh (rock/physics.hpp).
#include "rock/physics.hpp"

#include <cmath>

namespace rock {
namespace {

// The unit quaternion (x, y, z, w) of the rotation matrix with columns c0, c1, c2 (Shepperd's
// method: the largest of the four candidates, so no square root of a small difference).
std::array<double, 4> quaternion_of(Vec3 c0, Vec3 c1, Vec3 c2) {
  const double m00 = c0.x, m10 = c0.y, m20 = c0.z, m01 = c1.x, m11 = c1.y, m21 = c1.z, m02 = c2.x, m12 = c2.y,
               m22 = c2.z;
  const double trace = m00 + m11 + m22;
  std::array<double, 4> q;
  if (trace > 0) {
    const double s = 2 * std::sqrt(1 + trace);
    q = {(m21 - m12) / s, (m02 - m20) / s, (m10 - m01) / s, s / 4};
  } else if (m00 > m11 && m00 > m22) {
    const double s = 2 * std::sqrt(1 + m00 - m11 - m22);
    q = {s / 4, (m01 + m10) / s, (m02 + m20) / s, (m21 - m12) / s};
  } else if (m11 > m22) {
    const double s = 2 * std::sqrt(1 + m11 - m00 - m22);
    q = {(m01 + m10) / s, s / 4, (m12 + m21) / s, (m02 - m20) / s};
  } else {
    const double s = 2 * std::sqrt(1 + m22 - m00 - m11);
    q = {(m02 + m20) / s, (m12 + m21) / s, s / 4, (m10 - m01) / s};
  }
  if (q[3] < 0)
    for (double& v : q) v = -v;  // one of the two signs, always the same one
  return q;
}

}  // namespace

RigidBody rigid_body(const Mesh& mesh, double density) {
  RigidBody body;
  const SolidMoments m = solid_moments(mesh);
  body.mass = density * m.volume;
  body.center_of_mass = m.centroid;
  const Matrix3& c = m.covariance;
  const double trace = c[0][0] + c[1][1] + c[2][2];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) body.inertia[i][j] = density * ((i == j ? trace : 0) - c[i][j]);
  const Eigen3 e = symmetric_eigen(body.inertia);
  body.principal_moments = e.values;
  body.principal_axes = {e.axes[0], e.axes[1], cross(e.axes[0], e.axes[1])};  // right-handed
  body.orientation = quaternion_of(body.principal_axes[0], body.principal_axes[1], body.principal_axes[2]);
  return body;
}

}  // namespace rock
