// The four base solids of sphere inflation (thesis 2.1.2 and fig. 4): tetrahedron, octahedron,
// icosahedron and a cube with each side split into two triangles.
#include <cmath>

#include "rock/inflate.hpp"

namespace rock {
namespace {

// Orients every triangle of a solid that contains the origin so that it faces outward.
void orient_outward(Mesh& m) {
  for (auto& t : m.triangles) {
    const Vec3 a = m.positions[t[0]], b = m.positions[t[1]], c = m.positions[t[2]];
    if (dot(a, cross(b, c)) < 0) std::swap(t[1], t[2]);
  }
}

void project_to_unit_sphere(Mesh& m) {
  for (auto& p : m.positions) p = normalize(p);
}

Mesh icosahedron() {
  const double phi = (1 + std::sqrt(5.0)) / 2;
  Mesh m;
  for (double s1 : {-1.0, 1.0})
    for (double s2 : {-1.0, 1.0}) {
      m.positions.push_back({0, s1, s2 * phi});
      m.positions.push_back({s1, s2 * phi, 0});
      m.positions.push_back({s2 * phi, 0, s1});
    }
  // The faces are the triples of mutually adjacent vertices (squared edge length 4).
  auto adjacent = [&](std::uint32_t i, std::uint32_t j) {
    const Vec3 d = m.positions[i] - m.positions[j];
    return std::abs(dot(d, d) - 4.0) < 1e-9;
  };
  for (std::uint32_t i = 0; i < 12; ++i)
    for (std::uint32_t j = i + 1; j < 12; ++j)
      for (std::uint32_t k = j + 1; k < 12; ++k)
        if (adjacent(i, j) && adjacent(j, k) && adjacent(i, k)) m.triangles.push_back({i, j, k});
  return m;
}

}  // namespace

Mesh base_solid(Base base) {
  Mesh m;
  switch (base) {
    case Base::tetra:
      m.positions = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
      m.triangles = {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};
      break;
    case Base::octa:
      m.positions = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
      m.triangles = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
      break;
    case Base::icosa:
      m = icosahedron();
      break;
    case Base::cube:
      m.positions = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                     {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
      m.triangles = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                     {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
      break;
  }
  project_to_unit_sphere(m);
  orient_outward(m);
  return m;
}

}  // namespace rock
