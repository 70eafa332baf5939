// Levels of detail from a subdivided rock's own hierarchy (rock/lod.hpp: hierarchy_chain).
#include <algorithm>
#include <cmath>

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

// The triangles one step coarser than `fine`. Both subdivisions (inflation's and chipping's)
// make the children of triangle t as 4t … 4t + 3, child i < 3 at corner i of t, so t's corner i
// is corner i of child 4t + i; and child 4t + 3 is the centre, its corner e the midpoint of t's
// edge e.
std::vector<Triangle> coarser(const std::vector<Triangle>& fine) {
  std::vector<Triangle> out(fine.size() / 4);
  for (std::size_t t = 0; t < out.size(); ++t) out[t] = {fine[4 * t][0], fine[4 * t + 1][1], fine[4 * t + 2][2]};
  return out;
}

// The rock's triangles with its triangles paired and each pair split at their shared edge's
// midpoint (made by the next step, `finer`): {a, m, c} and {m, b, c} from {a, b, c} with m on
// a–b, the corner of t's centre child 4t + 3 on that edge. Each output triangle's own triangle
// among `coarse` goes to `from`.
std::vector<Triangle> split_pairs(const std::vector<Triangle>& coarse, const std::vector<Triangle>& finer,
                                  std::vector<std::uint32_t>& from) {
  Mesh shape;
  shape.triangles = coarse;
  std::uint32_t vertices = 0;
  for (const Triangle& t : coarse) vertices = std::max({vertices, t[0] + 1, t[1] + 1, t[2] + 1});
  shape.positions.resize(vertices);
  const std::vector<std::uint32_t> partner = pair_triangles(shape);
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

// The largest detail the step from `coarse` to `finer` added: a new vertex's distance from its
// edge's midpoint, relative to the extent.
double step_detail(const Mesh& full, const std::vector<Triangle>& coarse, const std::vector<Triangle>& finer,
                   double extent) {
  double most = 0;
  for (std::size_t t = 0; t < coarse.size(); ++t)
    for (int e = 0; e < 3; ++e) {
      const Vec3 a = full.positions[coarse[t][e]], b = full.positions[coarse[t][(e + 1) % 3]];
      most = std::max(most, length(full.positions[finer[4 * t + 3][e]] - (a + b) * 0.5));
    }
  return most / (extent > 0 ? extent : 1);
}

// The level's own mesh over the vertices it uses. `remap` (full's size, all kNone) is scratch
// shared by the levels, and left all kNone again.
Mesh level_of(const Mesh& full, const std::vector<Triangle>& triangles, double crease_degrees,
              std::vector<std::uint32_t>& remap) {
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
  for (const Triangle& t : triangles)
    for (std::uint32_t v : t) remap[v] = kNone;
  out.creases = crease_edges(out, crease_degrees);
  return out;
}

}  // namespace

std::vector<HierarchyLevel> hierarchy_levels(const Mesh& full, int levels) {
  const double extent = longest_extent(full);
  const int deepest = (levels + 1) / 2;  // steps up from `full` to the coarsest level
  // steps[k]: the triangles k steps coarser than full's (steps[0], full's own, is not copied).
  std::vector<std::vector<Triangle>> steps(1);
  for (int k = 1; k <= deepest; ++k) steps.push_back(coarser(k == 1 ? full.triangles : steps.back()));
  const auto at = [&](int k) -> const std::vector<Triangle>& {
    return k == 0 ? full.triangles : steps[static_cast<std::size_t>(k)];
  };
  std::vector<HierarchyLevel> out;
  double error = 0;
  for (int n = 1; n <= levels; ++n) {
    const int k = (n + 1) / 2;
    if (n % 2 == 1) error += step_detail(full, at(k), at(k - 1), extent);  // the step this level drops
    HierarchyLevel level;
    level.error = error;
    const std::vector<Triangle>& coarse = at(k);
    std::vector<std::uint32_t> from(coarse.size());
    for (std::uint32_t t = 0; t < from.size(); ++t) from[t] = t;
    level.triangles = n % 2 == 0 ? coarse : split_pairs(coarse, at(k - 1), from);
    // A triangle's ancestor j steps up is its index over 4^j (children are made 4t … 4t + 3).
    for (std::uint32_t& t : from) t >>= 2 * (deepest - k);
    level.origin = std::move(from);
    out.push_back(std::move(level));
  }
  return out;
}

std::vector<LodLevel> hierarchy_chain(const Mesh& full, int levels, double crease_degrees) {
  std::vector<LodLevel> chain{{full, 0}};
  std::vector<std::uint32_t> remap(full.positions.size(), kNone);
  for (const HierarchyLevel& level : hierarchy_levels(full, levels))
    chain.push_back({level_of(full, level.triangles, crease_degrees, remap), level.error});
  return chain;
}

}  // namespace rock
