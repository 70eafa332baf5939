// Levels of detail from sphere inflation's own hierarchy (rock/lod.hpp: hierarchy_chain).
#include <algorithm>
#include <cmath>

#include "rock/inflate.hpp"
#include "rock/lod.hpp"
#include "rock/normals.hpp"
#include "rock/topology.hpp"

namespace rock {
namespace {

constexpr std::uint32_t kNone = UINT32_MAX;

// A maximal matching of the triangles across edges: greedy in triangle order, then one round of
// augmenting paths of three edges (t – u = w – x becomes t = u, w = x), which on these regular
// meshes leaves a few in a thousand single. partner[t]: the triangle t is paired with, or kNone.
std::vector<std::uint32_t> pair_triangles(const Mesh& m) {
  const std::vector<std::uint32_t> next = edge_neighbours(m);
  const std::size_t F = m.triangles.size();
  std::vector<std::uint32_t> partner(F, kNone);
  auto neighbour = [&](std::uint32_t t, int e) { return next[3 * t + e] == kNone ? kNone : next[3 * t + e] / 3; };
  for (std::uint32_t t = 0; t < F; ++t)
    for (int e = 0; e < 3 && partner[t] == kNone; ++e)
      if (const std::uint32_t u = neighbour(t, e); u != kNone && partner[u] == kNone && u != t) {
        partner[t] = u;
        partner[u] = t;
      }
  for (std::uint32_t t = 0; t < F; ++t) {
    if (partner[t] != kNone) continue;
    for (int e = 0; e < 3 && partner[t] == kNone; ++e) {
      const std::uint32_t u = neighbour(t, e);
      if (u == kNone) continue;
      const std::uint32_t w = partner[u];
      for (int f = 0; f < 3 && w != kNone; ++f) {
        const std::uint32_t x = neighbour(w, f);
        if (x == kNone || x == t || x == u || partner[x] != kNone) continue;
        partner[t] = u;
        partner[u] = t;
        partner[w] = x;
        partner[x] = w;
        break;
      }
    }
  }
  return partner;
}

// The rock at `steps` with its triangles paired and each pair split at their shared edge's
// midpoint (made by the next step): {a, m, c} and {m, b, c} from {a, b, c} with m on a–b. The
// midpoint of edge e of triangle t is corner e of t's centre child, 4t + 3, one step finer
// (rock/inflate.hpp). Each output triangle's own triangle among `coarse` goes to `from`.
std::vector<Triangle> split_pairs(const std::vector<Triangle>& coarse, Base base, int steps,
                                  std::vector<std::uint32_t>& from) {
  Mesh shape;
  shape.triangles = coarse;
  std::uint32_t vertices = 0;
  for (const Triangle& t : coarse) vertices = std::max({vertices, t[0] + 1, t[1] + 1, t[2] + 1});
  shape.positions.resize(vertices);
  const std::vector<std::uint32_t> partner = pair_triangles(shape);
  const std::vector<Triangle> finer = inflation_triangles(base, steps + 1);
  std::vector<Triangle> out;
  out.reserve(2 * coarse.size());
  from.clear();
  for (std::uint32_t t = 0; t < coarse.size(); ++t) {
    const Triangle& tri = coarse[t];
    const std::uint32_t u = partner[t];
    int shared = -1;
    for (int e = 0; e < 3 && u != kNone; ++e) {
      const std::uint32_t a = tri[e], b = tri[(e + 1) % 3];
      const Triangle& o = coarse[u];
      for (int f = 0; f < 3; ++f)
        if (o[f] == b && o[(f + 1) % 3] == a) shared = e;
    }
    if (shared < 0) {
      out.push_back(tri);
      from.push_back(t);
      continue;
    }
    const std::uint32_t a = tri[shared], b = tri[(shared + 1) % 3], c = tri[(shared + 2) % 3];
    const std::uint32_t m = finer[4 * t + 3][shared];
    out.push_back({a, m, c});
    out.push_back({m, b, c});
    from.insert(from.end(), 2, t);
  }
  return out;
}

// The largest detail `step` added: a new vertex's distance from its edge's midpoint, relative to
// the extent.
double step_detail(const Mesh& full, Base base, int step, double extent) {
  double most = 0;
  for (const auto& [a, b, m] : inflation_midpoints(base, step))
    most = std::max(most, length(full.positions[m] - (full.positions[a] + full.positions[b]) * 0.5));
  return most / (extent > 0 ? extent : 1);
}

Mesh level_of(const Mesh& full, const std::vector<Triangle>& triangles, double crease_degrees) {
  std::vector<std::uint32_t> remap(full.positions.size(), kNone);
  Mesh out;
  out.triangles.reserve(triangles.size());
  for (const Triangle& t : triangles) {
    Triangle r;
    for (int c = 0; c < 3; ++c) {
      std::uint32_t& v = remap[t[c]];
      if (v == kNone) {
        v = static_cast<std::uint32_t>(out.positions.size());
        out.positions.push_back(full.positions[t[c]]);
      }
      r[c] = v;
    }
    out.triangles.push_back(r);
  }
  out.creases = crease_edges(out, crease_degrees);
  return out;
}

}  // namespace

std::vector<HierarchyLevel> hierarchy_levels(const Mesh& full, Base base, int iterations, int levels) {
  const double extent = longest_extent(full);
  const int coarsest = iterations - (levels + 1) / 2;
  std::vector<HierarchyLevel> out;
  double error = 0;
  for (int n = 1; n <= levels; ++n) {
    const int steps = iterations - (n + 1) / 2;
    if (n % 2 == 1) error += step_detail(full, base, steps + 1, extent);  // the step this level drops
    HierarchyLevel level;
    level.error = error;
    const std::vector<Triangle> coarse = inflation_triangles(base, steps);
    std::vector<std::uint32_t> from(coarse.size());
    for (std::uint32_t t = 0; t < from.size(); ++t) from[t] = t;
    level.triangles = n % 2 == 0 ? coarse : split_pairs(coarse, base, steps, from);
    // A triangle's ancestor k steps up is its index over 4^k (children are made 4t … 4t + 3).
    for (std::uint32_t& t : from) t >>= 2 * (steps - coarsest);
    level.origin = std::move(from);
    out.push_back(std::move(level));
  }
  return out;
}

std::vector<LodLevel> hierarchy_chain(const Mesh& full, Base base, int iterations, int levels, double crease_degrees) {
  std::vector<LodLevel> chain{{full, 0}};
  for (const HierarchyLevel& level : hierarchy_levels(full, base, iterations, levels))
    chain.push_back({level_of(full, level.triangles, crease_degrees), level.error});
  return chain;
}

}  // namespace rock
