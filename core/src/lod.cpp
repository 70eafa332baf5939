// Levels of detail by meshoptimizer's simplifier, checked (rock/lod.hpp).
#include "rock/lod.hpp"

#include <meshoptimizer.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "rock/normals.hpp"

namespace rock {
namespace {

// The mesh made of `indices` into `from`'s vertices, with the unused vertices dropped (in order).
Mesh compact(const Mesh& from, const std::vector<unsigned int>& indices) {
  std::vector<std::uint32_t> remap(from.positions.size(), UINT32_MAX);
  Mesh out;
  out.triangles.reserve(indices.size() / 3);
  for (std::size_t i = 0; i < indices.size(); i += 3) {
    Triangle t;
    for (int c = 0; c < 3; ++c) {
      std::uint32_t& r = remap[indices[i + c]];
      if (r == UINT32_MAX) {
        r = static_cast<std::uint32_t>(out.positions.size());
        out.positions.push_back(from.positions[indices[i + c]]);
      }
      t[c] = r;
    }
    out.triangles.push_back(t);
  }
  return out;
}

// No triangle so thin that its normal is noise: every corner above about 1°.
bool without_slivers(const Mesh& m) {
  constexpr double kCos1 = 0.99999998;  // cos 0.01°
  for (const Triangle& t : m.triangles)
    for (int i = 0; i < 3; ++i) {
      const Vec3 p = m.positions[t[i]];
      const Vec3 u = normalize(m.positions[t[(i + 1) % 3]] - p), w = normalize(m.positions[t[(i + 2) % 3]] - p);
      if (!(dot(u, w) < kCos1)) return false;
    }
  return true;
}

}  // namespace

std::string check_closed_manifold(const Mesh& m) {
  std::vector<std::uint64_t> directed;
  directed.reserve(3 * m.triangles.size());
  double volume = 0;
  for (const Triangle& t : m.triangles) {
    volume += dot(m.positions[t[0]], cross(m.positions[t[1]], m.positions[t[2]]));
    for (int i = 0; i < 3; ++i) directed.push_back((std::uint64_t{t[i]} << 32) | t[(i + 1) % 3]);
  }
  std::sort(directed.begin(), directed.end());
  for (std::size_t i = 1; i < directed.size(); ++i)
    if (directed[i] == directed[i - 1]) return "an edge is used twice in one direction";
  for (std::uint64_t e : directed)
    if (!std::binary_search(directed.begin(), directed.end(), (e << 32) | (e >> 32)))
      return "an edge borders one triangle";
  if (!(volume > 0)) return "the surface faces inward";
  return {};
}

namespace {

// Whether two triangles are apart: some axis separates their projections (the separating axis
// theorem for convex sets; the candidates are both normals, the nine edge×edge directions, and
// each normal × each edge, which separates coplanar triangles).
bool apart(const std::array<Vec3, 3>& a, const std::array<Vec3, 3>& b) {
  const Vec3 ea[3] = {a[1] - a[0], a[2] - a[1], a[0] - a[2]}, eb[3] = {b[1] - b[0], b[2] - b[1], b[0] - b[2]};
  const Vec3 na = cross(ea[0], ea[1]), nb = cross(eb[0], eb[1]);
  auto separates = [&](Vec3 axis) {
    if (dot(axis, axis) == 0) return false;
    double lo_a = dot(a[0], axis), hi_a = lo_a, lo_b = dot(b[0], axis), hi_b = lo_b;
    for (int i = 1; i < 3; ++i) {
      lo_a = std::min(lo_a, dot(a[i], axis));
      hi_a = std::max(hi_a, dot(a[i], axis));
      lo_b = std::min(lo_b, dot(b[i], axis));
      hi_b = std::max(hi_b, dot(b[i], axis));
    }
    return hi_a < lo_b || hi_b < lo_a;
  };
  if (separates(na) || separates(nb)) return true;
  for (const Vec3& x : ea)
    for (const Vec3& y : eb)
      if (separates(cross(x, y))) return true;
  for (int i = 0; i < 3; ++i)
    if (separates(cross(na, ea[i])) || separates(cross(na, eb[i])) || separates(cross(nb, ea[i])) ||
        separates(cross(nb, eb[i])))
      return true;
  return false;
}

}  // namespace

std::string check_no_self_intersections(const Mesh& m) {
  const std::size_t F = m.triangles.size();
  if (F == 0) return {};
  // A uniform grid of cells about twice the mean edge long; each triangle in every cell its box
  // touches; pairs that share a cell are tested, each once.
  const MeshStats s = mesh_stats(m);
  double edges = 0;
  for (const Triangle& t : m.triangles) edges += length(m.positions[t[1]] - m.positions[t[0]]);
  const double cell = std::max(2 * edges / static_cast<double>(F), 1e-12);
  const Vec3 extent = s.max - s.min;
  const int nx = static_cast<int>(extent.x / cell) + 1, ny = static_cast<int>(extent.y / cell) + 1,
            nz = static_cast<int>(extent.z / cell) + 1;
  auto index = [&](double v, double lo, int n) { return std::min(static_cast<int>((v - lo) / cell), n - 1); };
  std::vector<std::pair<std::uint64_t, std::uint32_t>> entries;  // (cell, triangle)
  for (std::uint32_t f = 0; f < F; ++f) {
    Vec3 lo = m.positions[m.triangles[f][0]], hi = lo;
    for (std::uint32_t v : m.triangles[f]) {
      const Vec3 p = m.positions[v];
      lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
      hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
    }
    for (int z = index(lo.z, s.min.z, nz); z <= index(hi.z, s.min.z, nz); ++z)
      for (int y = index(lo.y, s.min.y, ny); y <= index(hi.y, s.min.y, ny); ++y)
        for (int x = index(lo.x, s.min.x, nx); x <= index(hi.x, s.min.x, nx); ++x)
          entries.emplace_back((static_cast<std::uint64_t>(z) * ny + y) * nx + x, f);
  }
  std::sort(entries.begin(), entries.end());
  std::vector<std::uint64_t> pairs;
  for (std::size_t i = 0; i < entries.size();) {
    std::size_t j = i;
    while (j < entries.size() && entries[j].first == entries[i].first) ++j;
    for (std::size_t a = i; a < j; ++a)
      for (std::size_t b = a + 1; b < j; ++b)
        pairs.push_back((std::uint64_t{entries[a].second} << 32) | entries[b].second);
    i = j;
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  for (std::uint64_t pair : pairs) {
    const Triangle& ta = m.triangles[pair >> 32];
    const Triangle& tb = m.triangles[pair & 0xffffffffu];
    bool shared = false;
    for (std::uint32_t u : ta)
      for (std::uint32_t v : tb) shared |= u == v;
    if (shared) continue;  // neighbours touch by construction
    const std::array<Vec3, 3> a = {m.positions[ta[0]], m.positions[ta[1]], m.positions[ta[2]]};
    const std::array<Vec3, 3> b = {m.positions[tb[0]], m.positions[tb[1]], m.positions[tb[2]]};
    if (!apart(a, b))
      return "triangles " + std::to_string(pair >> 32) + " and " + std::to_string(pair & 0xffffffffu) + " intersect";
  }
  return {};
}

namespace {

// Level `goal`/3 triangles of `from` (whose error from level 0 is `base_error`), or nothing when
// no target within ±10 % gives a clean mesh. meshopt_simplify can fold a pair of triangles onto
// each other near the end of a run; a slightly different target takes another sequence of collapses.
std::optional<LodLevel> simplify_to(const Mesh& from, double base_error, std::size_t goal, double extent,
                                    double crease_degrees) {
  std::vector<float> positions(3 * from.positions.size());
  for (std::size_t v = 0; v < from.positions.size(); ++v) {
    positions[3 * v] = static_cast<float>(from.positions[v].x);
    positions[3 * v + 1] = static_cast<float>(from.positions[v].y);
    positions[3 * v + 2] = static_cast<float>(from.positions[v].z);
  }
  std::vector<unsigned int> indices(3 * from.triangles.size());
  for (std::size_t f = 0; f < from.triangles.size(); ++f)
    for (int c = 0; c < 3; ++c) indices[3 * f + c] = from.triangles[f][c];
  // meshopt's error is relative to the extent of what it simplifies; ours to the rock's.
  const float scale = meshopt_simplifyScale(positions.data(), from.positions.size(), 3 * sizeof(float));
  for (const double share : {1.0, 0.97, 1.03, 0.94, 1.06, 0.91, 1.09}) {
    const auto target = static_cast<std::size_t>(static_cast<double>(goal / 3) * share) * 3;
    if (target >= indices.size() || target < 12) continue;
    std::vector<unsigned int> out(indices.size());
    float error = 0;
    out.resize(meshopt_simplify(out.data(), indices.data(), indices.size(), positions.data(), from.positions.size(),
                                3 * sizeof(float), target, 1.0f, 0, &error));
    Mesh candidate = compact(from, out);
    if (candidate.triangles.size() < 4 || !check_closed_manifold(candidate).empty() || !without_slivers(candidate) ||
        !check_no_self_intersections(candidate).empty())
      continue;
    candidate.creases = crease_edges(candidate, crease_degrees);
    return LodLevel{std::move(candidate), base_error + static_cast<double>(error) * scale / (extent > 0 ? extent : 1)};
  }
  return std::nullopt;
}

}  // namespace

std::vector<LodLevel> lod_chain(const Mesh& full, int levels, double crease_degrees) {
  std::vector<LodLevel> chain;
  chain.push_back({full, 0});
  const double extent = longest_extent(full);
  for (int level = 1; level <= levels; ++level) {
    const std::size_t goal = (full.triangles.size() >> level) * 3;  // ½ⁿ of level 0
    // From level n − 1 (cheaper, and the errors add up), else from level 0 (another sequence of
    // collapses), else the level repeats the one before.
    auto next = simplify_to(chain.back().mesh, chain.back().error, goal, extent, crease_degrees);
    if (!next && level > 1) next = simplify_to(full, 0, goal, extent, crease_degrees);
    if (next && next->error < chain.back().error) next->error = chain.back().error;  // an upper bound stays one
    chain.push_back(next ? std::move(*next) : chain.back());
  }
  return chain;
}

}  // namespace rock
