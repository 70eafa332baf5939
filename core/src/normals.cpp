#include "rock/normals.hpp"

#include <cmath>

namespace rock {

double length(Vec3 v) { return std::sqrt(dot(v, v)); }
Vec3 normalize(Vec3 v) {
  const double l = length(v);
  return l > 0 ? v * (1.0 / l) : v;
}

namespace {
Vec3 area_normal(const Mesh& m, const Triangle& t) {
  const Vec3 a = m.positions[t[0]];
  return cross(m.positions[t[1]] - a, m.positions[t[2]] - a);
}
}  // namespace

std::vector<Vec3> face_normals(const Mesh& mesh) {
  std::vector<Vec3> n(mesh.triangles.size());
  for (std::size_t f = 0; f < n.size(); ++f) n[f] = normalize(area_normal(mesh, mesh.triangles[f]));
  return n;
}

std::vector<Vec3> vertex_normals(const Mesh& mesh) {
  std::vector<Vec3> n(mesh.positions.size());
  for (const auto& t : mesh.triangles) {
    const Vec3 a = area_normal(mesh, t);  // |a| = 2·area: larger faces weigh more
    for (std::uint32_t v : t) n[v] = n[v] + a;
  }
  for (auto& v : n) v = normalize(v);
  return n;
}

VertexBuffer make_vertex_buffer(const Mesh& mesh, Normals mode, double mix) {
  VertexBuffer vb;
  auto push = [](std::vector<float>& out, Vec3 v) {
    out.push_back(static_cast<float>(v.x));
    out.push_back(static_cast<float>(v.y));
    out.push_back(static_cast<float>(v.z));
  };
  const std::vector<Vec3> smooth = vertex_normals(mesh);
  if (mode == Normals::smooth) {
    vb.positions.reserve(3 * mesh.positions.size());
    vb.normals.reserve(3 * mesh.positions.size());
    for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
      push(vb.positions, mesh.positions[v]);
      push(vb.normals, smooth[v]);
    }
    vb.indices.reserve(3 * mesh.triangles.size());
    for (const auto& t : mesh.triangles) vb.indices.insert(vb.indices.end(), t.begin(), t.end());
  } else {
    const double w = mode == Normals::mix ? mix : 0.0;
    vb.positions.reserve(9 * mesh.triangles.size());
    vb.normals.reserve(9 * mesh.triangles.size());
    vb.indices.resize(3 * mesh.triangles.size());
    for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
      const Triangle& t = mesh.triangles[f];
      const Vec3 face = normalize(area_normal(mesh, t));
      for (int c = 0; c < 3; ++c) {
        push(vb.positions, mesh.positions[t[c]]);
        push(vb.normals, w == 0 ? face : normalize(face * (1 - w) + smooth[t[c]] * w));
        vb.indices[3 * f + c] = static_cast<std::uint32_t>(3 * f + c);
      }
    }
  }
  for (int a = 0; a < 3; ++a) {
    vb.min[a] = vb.positions.empty() ? 0 : vb.positions[a];
    vb.max[a] = vb.min[a];
  }
  for (std::size_t i = 0; i < vb.positions.size(); i += 3)
    for (int a = 0; a < 3; ++a) {
      vb.min[a] = std::fmin(vb.min[a], vb.positions[i + a]);
      vb.max[a] = std::fmax(vb.max[a], vb.positions[i + a]);
    }
  return vb;
}

}  // namespace rock
