#include "rock/normals.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace rock {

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
  // Written in scalars on purpose: with Vec3 temporaries GCC 12 spills `a` to the stack as a
  // 16 + 8 byte pair and reloads it across the seam, a store-forwarding stall that made this
  // loop three times slower.
  const double* p = &mesh.positions.data()->x;
  double* out = &n.data()->x;
  for (const auto& t : mesh.triangles) {
    const double* a = p + 3 * t[0];
    const double* b = p + 3 * t[1];
    const double* c = p + 3 * t[2];
    const double ux = b[0] - a[0], uy = b[1] - a[1], uz = b[2] - a[2];
    const double vx = c[0] - a[0], vy = c[1] - a[1], vz = c[2] - a[2];
    // |cross| = 2·area: larger faces weigh more.
    const double cx = uy * vz - uz * vy, cy = uz * vx - ux * vz, cz = ux * vy - uy * vx;
    for (std::uint32_t v : t) {
      out[3 * v] += cx;
      out[3 * v + 1] += cy;
      out[3 * v + 2] += cz;
    }
  }
  for (auto& v : n) v = normalize(v);
  return n;
}

VertexBuffer make_vertex_buffer(const Mesh& mesh, Normals mode, double mix) {
  VertexBuffer vb;
  // Flat normals need no vertex normals at all.
  const std::vector<Vec3> smooth = mode == Normals::flat ? std::vector<Vec3>{} : vertex_normals(mesh);
  auto put = [](float* out, Vec3 v) {
    out[0] = static_cast<float>(v.x);
    out[1] = static_cast<float>(v.y);
    out[2] = static_cast<float>(v.z);
  };
  if (mode == Normals::smooth) {
    const std::size_t n = mesh.positions.size();
    vb.positions.resize(3 * n);
    vb.normals.resize(3 * n);
    for (std::size_t v = 0; v < n; ++v) {
      put(&vb.positions[3 * v], mesh.positions[v]);
      put(&vb.normals[3 * v], smooth[v]);
    }
    vb.indices.resize(3 * mesh.triangles.size());
    std::memcpy(vb.indices.data(), mesh.triangles.data(), vb.indices.size() * sizeof(std::uint32_t));
  } else {
    const double w = mode == Normals::mix ? mix : 0.0;
    const std::size_t n = 3 * mesh.triangles.size();
    vb.positions.resize(3 * n);
    vb.normals.resize(3 * n);
    vb.indices.resize(n);
    for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
      const Triangle& t = mesh.triangles[f];
      const Vec3 face = normalize(area_normal(mesh, t));
      for (std::size_t c = 0; c < 3; ++c) {
        const std::size_t v = 3 * f + c;
        put(&vb.positions[3 * v], mesh.positions[t[c]]);
        put(&vb.normals[3 * v], w == 0 ? face : normalize(face * (1 - w) + smooth[t[c]] * w));
        vb.indices[v] = static_cast<std::uint32_t>(v);
      }
    }
  }
  for (int a = 0; a < 3; ++a) {
    vb.min[a] = vb.positions.empty() ? 0 : vb.positions[a];
    vb.max[a] = vb.min[a];
  }
  for (std::size_t i = 0; i < vb.positions.size(); i += 3)
    for (int a = 0; a < 3; ++a) {
      vb.min[a] = std::min(vb.min[a], vb.positions[i + a]);
      vb.max[a] = std::max(vb.max[a], vb.positions[i + a]);
    }
  return vb;
}

}  // namespace rock
