#include <algorithm>

#include "rock/mesh.hpp"

namespace rock {

MeshStats mesh_stats(const Mesh& mesh) {
  MeshStats s;
  if (!mesh.positions.empty()) s.min = s.max = mesh.positions[0];
  for (const Vec3& p : mesh.positions) {
    s.min = {std::min(s.min.x, p.x), std::min(s.min.y, p.y), std::min(s.min.z, p.z)};
    s.max = {std::max(s.max.x, p.x), std::max(s.max.y, p.y), std::max(s.max.z, p.z)};
  }
  for (const auto& t : mesh.triangles) {
    const Vec3 a = mesh.positions[t[0]], b = mesh.positions[t[1]], c = mesh.positions[t[2]];
    s.area += 0.5 * length(cross(b - a, c - a));
    s.volume += dot(a, cross(b, c)) / 6.0;  // signed tetrahedron with the origin
  }
  return s;
}

double longest_extent(const Mesh& mesh) {
  if (mesh.positions.empty()) return 0;
  Vec3 lo = mesh.positions[0], hi = lo;
  for (const Vec3& p : mesh.positions) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  return std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
}

double mean_edge(const Mesh& mesh, std::size_t sample) {
  // Every k-th triangle's edges, evenly through the list (a subdivided rock's triangles lie in
  // order of their parents): the mean within about 0.5 % from 4,096, where at iterations 7 the
  // whole sum had cost a third of the relief.
  const std::size_t stride = sample == 0 ? 1 : std::max<std::size_t>(1, mesh.triangles.size() / sample);
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < mesh.triangles.size(); i += stride, ++n) {
    const Triangle& t = mesh.triangles[i];
    for (int e = 0; e < 3; ++e) sum += length(mesh.positions[t[(e + 1) % 3]] - mesh.positions[t[e]]);
  }
  return n == 0 ? 0 : sum / (3.0 * static_cast<double>(n));
}

}  // namespace rock
