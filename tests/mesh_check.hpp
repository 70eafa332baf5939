// Invariant checks of a closed triangle mesh, shared by the tests of every generation method.
// Each returns an empty string when the invariant holds, else a sentence saying where it breaks.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include "rock/mesh.hpp"

namespace rock::test {

// Every directed edge appears once and its reverse once (closed, consistently oriented 2-manifold
// along edges); every vertex is used and its triangles form one fan (manifold at vertices); the
// mesh is connected and V − E + F = 2 (genus 0).
inline std::string check_closed_manifold_genus0(const Mesh& m) {
  const std::size_t V = m.positions.size(), F = m.triangles.size();
  if (F < 4) return "fewer than 4 triangles";
  struct HalfEdge {
    std::uint64_t key;
    std::uint32_t face;
    bool operator<(const HalfEdge& o) const { return key < o.key; }
  };
  std::vector<HalfEdge> he;
  he.reserve(3 * F);
  for (std::uint32_t f = 0; f < F; ++f)
    for (int i = 0; i < 3; ++i) {
      const std::uint32_t a = m.triangles[f][i], b = m.triangles[f][(i + 1) % 3];
      if (a >= V || b >= V) return "index out of range in triangle " + std::to_string(f);
      if (a == b) return "repeated vertex in triangle " + std::to_string(f);
      he.push_back({(std::uint64_t{a} << 32) | b, f});
    }
  std::sort(he.begin(), he.end());
  for (std::size_t i = 1; i < he.size(); ++i)
    if (he[i].key == he[i - 1].key) return "directed edge used twice (inconsistent orientation or non-manifold edge)";
  auto find = [&](std::uint64_t key) -> const HalfEdge* {
    auto it = std::lower_bound(he.begin(), he.end(), HalfEdge{key, 0});
    return it != he.end() && it->key == key ? &*it : nullptr;
  };
  // Reverse of each edge, and connectivity over faces.
  std::vector<std::uint32_t> parent(F);
  for (std::uint32_t f = 0; f < F; ++f) parent[f] = f;
  auto root = [&](std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const HalfEdge& h : he) {
    const std::uint64_t rev = (h.key << 32) | (h.key >> 32);
    const HalfEdge* r = find(rev);
    if (!r)
      return "open edge (boundary) at vertices " + std::to_string(h.key >> 32) + "-" +
             std::to_string(h.key & 0xffffffff);
    parent[root(h.face)] = root(r->face);
  }
  for (std::uint32_t f = 0; f < F; ++f)
    if (root(f) != root(0)) return "mesh is not connected";
  // One fan per vertex: walking from one outgoing edge around the vertex visits all its triangles.
  std::vector<std::uint32_t> degree(V, 0), start(V, UINT32_MAX);
  for (const HalfEdge& h : he) {
    const std::uint32_t a = static_cast<std::uint32_t>(h.key >> 32);
    ++degree[a];
    start[a] = static_cast<std::uint32_t>(h.key & 0xffffffff);
  }
  for (std::uint32_t v = 0; v < V; ++v) {
    if (!degree[v]) return "unused vertex " + std::to_string(v);
    std::uint32_t b = start[v], steps = 0;
    do {
      const HalfEdge* h = find((std::uint64_t{v} << 32) | b);
      const Triangle& t = m.triangles[h->face];
      const int i = t[0] == v ? 0 : t[1] == v ? 1 : 2;
      b = t[(i + 2) % 3];  // the edge v→c of this triangle's other side is the next fan edge
      ++steps;
    } while (b != start[v] && steps <= degree[v]);
    if (steps != degree[v]) return "vertex " + std::to_string(v) + " is not manifold (several fans)";
  }
  const long long euler = static_cast<long long>(V) - static_cast<long long>(3 * F / 2) + static_cast<long long>(F);
  if (euler != 2) return "Euler characteristic " + std::to_string(euler) + ", not 2 (genus 0)";
  return {};
}

// No triangle with an area below `min_area` or a corner angle below `min_angle_deg`.
inline std::string check_nondegenerate(const Mesh& m, double min_area, double min_angle_deg = 0.01) {
  const double min_cos = std::cos(min_angle_deg * std::numbers::pi / 180);
  for (std::size_t f = 0; f < m.triangles.size(); ++f) {
    const auto& t = m.triangles[f];
    const Vec3 p[3] = {m.positions[t[0]], m.positions[t[1]], m.positions[t[2]]};
    if (0.5 * length(cross(p[1] - p[0], p[2] - p[0])) < min_area) return "degenerate triangle " + std::to_string(f);
    for (int i = 0; i < 3; ++i) {
      const Vec3 u = normalize(p[(i + 1) % 3] - p[i]), w = normalize(p[(i + 2) % 3] - p[i]);
      if (dot(u, w) > min_cos) return "sliver triangle " + std::to_string(f);
    }
  }
  return {};
}

// Star-shaped about `c` and embedded: every triangle faces away from c (positive det), and the
// solid angles of the triangles seen from c add up to 4π, so the radial projection onto a sphere
// about c has degree one and is a bijection. Together: no self-intersections, outward normals.
inline std::string check_star_shaped(const Mesh& m, Vec3 c = {}) {
  double total = 0;
  for (std::size_t f = 0; f < m.triangles.size(); ++f) {
    const auto& t = m.triangles[f];
    const Vec3 a = m.positions[t[0]] - c, b = m.positions[t[1]] - c, d = m.positions[t[2]] - c;
    const double det = dot(a, cross(b, d));
    if (!(det > 0)) return "triangle " + std::to_string(f) + " does not face away from the centre";
    // Van Oosterom & Strackee (1983): solid angle of a triangle seen from the origin.
    const double la = length(a), lb = length(b), ld = length(d);
    total += 2 * std::atan2(det, la * lb * ld + dot(a, b) * ld + dot(a, d) * lb + dot(b, d) * la);
  }
  if (std::abs(total - 4 * std::numbers::pi) > 1e-6)
    return "the surface winds around the centre " + std::to_string(total / (4 * std::numbers::pi)) + " times";
  return {};
}

// A unit cube centred on the origin, twelve outward triangles.
inline Mesh unit_cube() {
  Mesh m;
  m.positions = {{-.5, -.5, -.5}, {.5, -.5, -.5}, {.5, .5, -.5}, {-.5, .5, -.5},
                 {-.5, -.5, .5},  {.5, -.5, .5},  {.5, .5, .5},  {-.5, .5, .5}};
  const std::array<std::array<std::uint32_t, 4>, 6> quads = {
      {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}}};
  for (const auto& q : quads) {
    m.triangles.push_back({q[0], q[1], q[2]});
    m.triangles.push_back({q[0], q[2], q[3]});
  }
  return m;
}

}  // namespace rock::test
