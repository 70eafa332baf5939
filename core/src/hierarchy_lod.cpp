// Levels of detail from a subdivided rock's own hierarchy (rock/lod.hpp: hierarchy_chain).
#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>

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
std::vector<std::uint32_t> pair_triangles(const std::vector<Triangle>& triangles, std::size_t vertex_count) {
  const std::vector<std::uint32_t> next = edge_neighbours(triangles, vertex_count);
  const std::size_t F = triangles.size();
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
                                  const std::vector<std::uint32_t>& partner, std::vector<std::uint32_t>& from) {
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

// The step from `coarse` to `finer` as the vertices it made: each edge (a, b) of `coarse` once,
// with the vertex m the step put on it.
std::vector<std::array<std::uint32_t, 3>> step_vertices(const std::vector<Triangle>& coarse,
                                                        const std::vector<Triangle>& finer) {
  std::vector<std::array<std::uint32_t, 3>> out;
  out.reserve(coarse.size() * 3 / 2);
  for (std::size_t t = 0; t < coarse.size(); ++t)
    for (int e = 0; e < 3; ++e) {
      const std::uint32_t a = coarse[t][e], b = coarse[t][(e + 1) % 3];
      if (a < b) out.push_back({a, b, finer[4 * t + 3][e]});  // the other side has b < a
    }
  return out;
}

// The largest detail a step added: a new vertex's distance from its edge's midpoint, relative
// to the extent.
double step_detail(const Mesh& full, const std::vector<std::array<std::uint32_t, 3>>& step, double extent) {
  double most = 0;
  for (const auto& [a, b, m] : step)
    most = std::max(most, length(full.positions[m] - (full.positions[a] + full.positions[b]) * 0.5));
  return most / (extent > 0 ? extent : 1);
}

// Levels 1 … `levels` as triangles over level 0's vertices with their ancestors (hierarchy_levels,
// without the error), and each dropped step's vertices.
struct LevelTriangles {
  std::vector<std::vector<Triangle>> triangles;
  std::vector<std::vector<std::uint32_t>> origin;
  std::vector<std::vector<std::array<std::uint32_t, 3>>> steps;  // steps[k − 1]: the step from k to k − 1 up
};
LevelTriangles level_triangles(const std::vector<Triangle>& full, std::size_t vertex_count, int levels) {
  const int deepest = (levels + 1) / 2;  // steps up from `full` to the coarsest level
  // up[k]: the triangles k steps coarser than full's (up[0], full's own, is not copied).
  std::vector<std::vector<Triangle>> up(1);
  for (int k = 1; k <= deepest; ++k) up.push_back(coarser(k == 1 ? full : up.back()));
  const auto at = [&](int k) -> const std::vector<Triangle>& {
    return k == 0 ? full : up[static_cast<std::size_t>(k)];
  };
  LevelTriangles out;
  for (int k = 1; k <= deepest; ++k) out.steps.push_back(step_vertices(at(k), at(k - 1)));
  for (int n = 1; n <= levels; ++n) {
    const int k = (n + 1) / 2;
    const std::vector<Triangle>& coarse = at(k);
    std::vector<std::uint32_t> from(coarse.size());
    for (std::uint32_t t = 0; t < from.size(); ++t) from[t] = t;
    out.triangles.push_back(n % 2 == 0 ? coarse
                                       : split_pairs(coarse, at(k - 1), pair_triangles(coarse, vertex_count), from));
    // A triangle's ancestor j steps up is its index over 4^j (children are made 4t … 4t + 3).
    for (std::uint32_t& t : from) t >>= 2 * (deepest - k);
    out.origin.push_back(std::move(from));
  }
  return out;
}

}  // namespace

std::vector<HierarchyLevel> hierarchy_levels(const Mesh& full, int levels) {
  const double extent = longest_extent(full);
  LevelTriangles made = level_triangles(full.triangles, full.positions.size(), levels);
  std::vector<HierarchyLevel> out;
  double error = 0;
  for (int n = 1; n <= levels; ++n) {
    if (n % 2 == 1)
      error += step_detail(full, made.steps[static_cast<std::size_t>(n / 2)], extent);  // the step it drops
    const auto i = static_cast<std::size_t>(n - 1);
    out.push_back({std::move(made.triangles[i]), std::move(made.origin[i]), error});
  }
  return out;
}

namespace {

// A level over the vertices it uses, in first use: `remap` (level 0's size, all kNone) is
// scratch, left all kNone again.
ChainTopology::Level compact_level(std::vector<Triangle> triangles, bool adjacency, std::vector<std::uint32_t>& remap) {
  ChainTopology::Level level;
  for (Triangle& t : triangles)
    for (std::uint32_t& c : t) {
      std::uint32_t& v = remap[c];
      if (v == kNone) {
        v = static_cast<std::uint32_t>(level.vertices.size());
        level.vertices.push_back(c);
      }
      c = v;
    }
  for (std::uint32_t v : level.vertices) remap[v] = kNone;
  if (adjacency) level.neighbours = edge_neighbours(triangles, level.vertices.size());
  level.triangles = std::move(triangles);
  return level;
}

// Level `level` of `full` as a mesh: its positions gathered, its triangles (moved from a level
// made for this rock alone), its creases.
LodLevel level_mesh(const Mesh& full, const ChainTopology::Level& level, std::vector<Triangle> triangles,
                    double crease_degrees, double error) {
  LodLevel out{{}, error};
  out.mesh.positions.resize(level.vertices.size());
  for (std::size_t v = 0; v < level.vertices.size(); ++v) out.mesh.positions[v] = full.positions[level.vertices[v]];
  out.mesh.triangles = std::move(triangles);
  out.mesh.creases = level.neighbours.empty() ? crease_edges(out.mesh, crease_degrees)
                                              : crease_edges(out.mesh, crease_degrees, level.neighbours);
  return out;
}
LodLevel level_mesh(const Mesh& full, const ChainTopology::Level& shared, double crease_degrees, double error) {
  return level_mesh(full, shared, shared.triangles, crease_degrees, error);
}
LodLevel level_mesh(const Mesh& full, ChainTopology::Level&& own, double crease_degrees, double error) {
  std::vector<Triangle> triangles = std::move(own.triangles);
  return level_mesh(full, own, std::move(triangles), crease_degrees, error);
}

// What depends on a base solid and a depth alone, made on first use (thread-safe) and kept for
// the process, like the shared subdivision (rock/inflate.hpp).
template <class T, class Make>
const T& shared_per_base(Base base, int iterations, Make make) {
  struct Slot {
    std::once_flag made;
    std::unique_ptr<const T> value;
  };
  static Slot slots[4][kSharedChainIterations + 1];
  Slot& slot = slots[static_cast<int>(base)][iterations];
  std::call_once(slot.made, [&] { slot.value = std::make_unique<const T>(make()); });
  return *slot.value;
}

// The subdivision of `base` at `iterations` (≤ kSharedChainIterations) as a level of a rock one
// step deeper, with its triangles' matching: what that rock's levels 1 and 2 share with every
// rock of its base and depth.
struct SharedStep {
  ChainTopology::Level level;
  std::vector<Triangle> triangles;  // as the subdivision numbers its vertices
  std::vector<std::uint32_t> partner;
};
const SharedStep& shared_step(Base base, int iterations) {
  return shared_per_base<SharedStep>(base, iterations, [&] {
    SharedStep step;
    step.triangles = inflation_triangles(base, iterations);
    const std::size_t vertices = step.triangles.size() / 2 + 2;  // genus 0: V − E + F = 2, E = 3F/2
    std::vector<std::uint32_t> remap(vertices, kNone);
    step.level = compact_level(step.triangles, true, remap);
    step.partner = pair_triangles(step.triangles, vertices);
    return step;
  });
}

}  // namespace

ChainTopology chain_topology(const std::vector<Triangle>& full, std::size_t vertex_count, bool adjacency, int levels) {
  LevelTriangles made = level_triangles(full, vertex_count, levels);
  ChainTopology out;
  out.steps = std::move(made.steps);
  std::vector<std::uint32_t> remap(vertex_count, kNone);
  for (std::vector<Triangle>& triangles : made.triangles)
    out.levels.push_back(compact_level(std::move(triangles), adjacency, remap));
  return out;
}

const ChainTopology* shared_chain_topology(Base base, int iterations) {
  if (iterations < 2 || iterations > kSharedChainIterations) return nullptr;
  return &shared_per_base<ChainTopology>(base, iterations, [&] {
    const std::vector<Triangle> triangles = inflation_triangles(base, iterations);
    // A closed genus-0 triangle mesh: V − E + F = 2 with E = 3F/2.
    return chain_topology(triangles, triangles.size() / 2 + 2, true, kMaxLod);
  });
}

std::vector<LodLevel> hierarchy_chain(const Mesh& full, int levels, double crease_degrees,
                                      const ChainTopology* topology) {
  std::vector<LodLevel> chain{{full, 0}};
  for (LodLevel& level : hierarchy_levels_of(full, levels, crease_degrees, topology)) chain.push_back(std::move(level));
  return chain;
}

std::vector<LodLevel> hierarchy_levels_of(const Mesh& full, int levels, double crease_degrees,
                                          const ChainTopology* topology) {
  ChainTopology own;
  if (!topology) {
    own = chain_topology(full.triangles, full.positions.size(), crease_degrees < 180, levels);
    topology = &own;
  }
  const double extent = longest_extent(full);
  std::vector<LodLevel> chain;
  double error = 0;
  for (int n = 1; n <= levels; ++n) {
    if (n % 2 == 1) error += step_detail(full, topology->steps[static_cast<std::size_t>(n / 2)], extent);
    // A topology made here is the level's own: its triangles move instead of being copied.
    const auto i = static_cast<std::size_t>(n - 1);
    chain.push_back(topology == &own ? level_mesh(full, std::move(own.levels[i]), crease_degrees, error)
                                     : level_mesh(full, topology->levels[i], crease_degrees, error));
  }
  return chain;
}

namespace {

std::vector<LodLevel> deep_inflation_levels(const Mesh& full, Base base, int levels, double crease_degrees) {
  // One step deeper than the shared topologies: level 1 is the shared step one coarser with its
  // pairs split at this rock's own midpoints, level 2 that step itself, levels 3 and 4 the
  // shared chain's 1 and 2 (the same vertices: a subdivision numbers the coarser ones first).
  if (levels <= 0) return {};
  const int iterations = kSharedChainIterations + 1;
  const SharedStep& step = shared_step(base, iterations - 1);
  const ChainTopology& coarser_chain = *shared_chain_topology(base, iterations - 1);
  const double extent = longest_extent(full);
  std::vector<LodLevel> chain;
  double error = step_detail(full, step_vertices(step.triangles, full.triangles), extent);
  std::vector<std::uint32_t> from, remap(full.positions.size(), kNone);
  ChainTopology::Level first =
      compact_level(split_pairs(step.triangles, full.triangles, step.partner, from), crease_degrees < 180, remap);
  chain.push_back(level_mesh(full, std::move(first), crease_degrees, error));
  if (levels >= 2) chain.push_back(level_mesh(full, step.level, crease_degrees, error));
  if (levels >= 3) error += step_detail(full, coarser_chain.steps[0], extent);
  for (int n = 3; n <= levels; ++n)
    chain.push_back(level_mesh(full, coarser_chain.levels[static_cast<std::size_t>(n - 3)], crease_degrees, error));
  return chain;
}

}  // namespace

std::vector<LodLevel> inflated_levels(const Mesh& full, Base base, int iterations, int levels, double crease_degrees) {
  if (iterations == kSharedChainIterations + 1) return deep_inflation_levels(full, base, levels, crease_degrees);
  return hierarchy_levels_of(full, levels, crease_degrees, shared_chain_topology(base, iterations));
}

}  // namespace rock
