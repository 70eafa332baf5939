// The relief measure (rock/relief.hpp).
#include "rock/relief.hpp"

#include <algorithm>
#include <cmath>

namespace rock {

std::vector<double> relief_at(const Mesh& mesh, std::span<const double> scales) {
  const std::size_t V = mesh.positions.size();
  std::vector<std::vector<std::uint32_t>> around(V);
  std::vector<Vec3> normal(V);
  for (const Triangle& t : mesh.triangles) {
    const Vec3 n = cross(mesh.positions[t[1]] - mesh.positions[t[0]], mesh.positions[t[2]] - mesh.positions[t[0]]);
    for (int e = 0; e < 3; ++e) {
      around[t[e]].push_back(t[(e + 1) % 3]);
      around[t[e]].push_back(t[(e + 2) % 3]);
      normal[t[e]] = normal[t[e]] + n;
    }
  }
  for (auto& a : around) {
    std::sort(a.begin(), a.end());
    a.erase(std::unique(a.begin(), a.end()), a.end());
  }
  for (Vec3& n : normal) n = normalize(n);
  const double edge = mean_edge(mesh, 0);  // a measure: every edge
  const double extent = longest_extent(mesh);
  std::vector<Vec3> p = mesh.positions, next(V);
  std::vector<double> out;
  long done = 0;
  for (const double scale : scales) {
    const double ratio = scale * extent / edge;
    const long steps = std::lround(ratio * ratio);
    for (; done < steps; ++done) {
      for (std::size_t i = 0; i < V; ++i) {
        if (around[i].empty()) {
          next[i] = p[i];
          continue;
        }
        Vec3 mean;
        for (std::uint32_t j : around[i]) mean = mean + p[j];
        mean = mean * (1.0 / static_cast<double>(around[i].size()));
        next[i] = p[i] + (mean - p[i]) * 0.5;
      }
      p.swap(next);
    }
    double sum = 0;
    for (std::size_t i = 0; i < V; ++i) {
      const double d = dot(mesh.positions[i] - p[i], normal[i]);
      sum += d * d;
    }
    out.push_back(std::sqrt(sum / static_cast<double>(std::max<std::size_t>(1, V))) / extent);
  }
  return out;
}

}  // namespace rock
