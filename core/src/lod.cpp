// Levels of detail by meshoptimizer's simplifier, checked (rock/lod.hpp).
#include "rock/lod.hpp"

#include <meshoptimizer.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "rock/vertex_buffer.hpp"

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
  // Every directed edge in an open-addressing set (a power of two at least twice their number,
  // keys hashed by a multiply): a repeat is an edge used twice in one direction; then each edge's
  // reverse must be there. Linear in the edges, where sorting them cost a third of a LOD chain.
  const std::size_t E = 3 * m.triangles.size();
  std::size_t capacity = 16;
  while (capacity < 2 * E) capacity *= 2;
  constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
  std::vector<std::uint64_t> table(capacity, kEmpty);
  auto slot = [&](std::uint64_t key) {
    std::size_t i = static_cast<std::size_t>((key * 0x9e3779b97f4a7c15ull) >> 20) & (capacity - 1);
    while (table[i] != kEmpty && table[i] != key) i = (i + 1) & (capacity - 1);
    return i;
  };
  double volume = 0;
  for (const Triangle& t : m.triangles) {
    volume += dot(m.positions[t[0]], cross(m.positions[t[1]], m.positions[t[2]]));
    for (int i = 0; i < 3; ++i) {
      const std::uint64_t key = (std::uint64_t{t[i]} << 32) | t[(i + 1) % 3];
      std::uint64_t& at = table[slot(key)];
      if (at == key) return "an edge is used twice in one direction";
      at = key;
    }
  }
  for (const Triangle& t : m.triangles)
    for (int i = 0; i < 3; ++i)
      if (const std::uint64_t reverse = (std::uint64_t{t[(i + 1) % 3]} << 32) | t[i]; table[slot(reverse)] != reverse)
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

namespace {

// A uniform grid of cells as long as the mean edge (0.7× and 2× were slower), each triangle
// listed in every cell its box touches (counting sort, no hashing). A pair is tested only in the
// cell that holds the lowest corner of the overlap of their boxes, so each pair once, without a
// pair list. That cell is, axis by axis, the larger of the two boxes' first cells (the cell of a
// coordinate grows with it), so a cell's entries carry their box's first cell and most pairs are
// dropped on three integer comparisons before any coordinate is read.
struct TriangleGrid {
  struct Box {
    Vec3 lo, hi;
  };
  struct Entry {
    std::int32_t x, y, z;  // the first cell of the triangle's box
    std::uint32_t f;
  };
  int nx = 0, ny = 0, nz = 0;
  std::vector<Box> box;              // per triangle
  std::vector<std::uint32_t> start;  // per cell, into items (one past the end last)
  std::vector<Entry> items;

  std::size_t cell(int x, int y, int z) const { return (static_cast<std::size_t>(z) * ny + y) * nx + x; }

  explicit TriangleGrid(const Mesh& m) {
    const std::size_t F = m.triangles.size();
    Vec3 min = m.positions[m.triangles[0][0]], max = min;
    for (const Triangle& t : m.triangles)
      for (std::uint32_t v : t) {
        const Vec3 p = m.positions[v];
        min = {std::min(min.x, p.x), std::min(min.y, p.y), std::min(min.z, p.z)};
        max = {std::max(max.x, p.x), std::max(max.y, p.y), std::max(max.z, p.z)};
      }
    double edges = 0;
    for (const Triangle& t : m.triangles) edges += length(m.positions[t[1]] - m.positions[t[0]]);
    const double per_cell = 1 / std::max(edges / static_cast<double>(F), 1e-12);
    const Vec3 extent = max - min;
    nx = static_cast<int>(extent.x * per_cell) + 1;
    ny = static_cast<int>(extent.y * per_cell) + 1;
    nz = static_cast<int>(extent.z * per_cell) + 1;
    auto index = [&](double v, double lo, int n) { return std::min(static_cast<int>((v - lo) * per_cell), n - 1); };
    box.resize(F);
    std::vector<std::array<int, 6>> range(F);  // cell ranges x0, x1, y0, y1, z0, z1
    start.assign(static_cast<std::size_t>(nx) * ny * nz + 1, 0);
    for (std::uint32_t f = 0; f < F; ++f) {
      Vec3 a = m.positions[m.triangles[f][0]], b = a;
      for (std::uint32_t v : m.triangles[f]) {
        const Vec3 p = m.positions[v];
        a = {std::min(a.x, p.x), std::min(a.y, p.y), std::min(a.z, p.z)};
        b = {std::max(b.x, p.x), std::max(b.y, p.y), std::max(b.z, p.z)};
      }
      box[f] = {a, b};
      range[f] = {index(a.x, min.x, nx), index(b.x, min.x, nx), index(a.y, min.y, ny),
                  index(b.y, min.y, ny), index(a.z, min.z, nz), index(b.z, min.z, nz)};
      for (int z = range[f][4]; z <= range[f][5]; ++z)
        for (int y = range[f][2]; y <= range[f][3]; ++y)
          for (int x = range[f][0]; x <= range[f][1]; ++x) ++start[cell(x, y, z) + 1];
    }
    for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
    items.resize(start.back());
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::uint32_t f = 0; f < F; ++f)
      for (int z = range[f][4]; z <= range[f][5]; ++z)
        for (int y = range[f][2]; y <= range[f][3]; ++y)
          for (int x = range[f][0]; x <= range[f][1]; ++x)
            items[fill[cell(x, y, z)]++] = {range[f][0], range[f][2], range[f][4], f};
  }

  // Whether two triangles listed in cell (x, y, z) are tested there and intersect.
  bool intersect_here(const Mesh& m, const Entry& ea, const Entry& eb, int x, int y, int z) const {
    if (std::max(ea.x, eb.x) != x || std::max(ea.y, eb.y) != y || std::max(ea.z, eb.z) != z)
      return false;  // tested in another cell, or the boxes are apart
    const Box& ba = box[ea.f];
    const Box& bb = box[eb.f];
    if (std::max(ba.lo.x, bb.lo.x) > std::min(ba.hi.x, bb.hi.x) ||
        std::max(ba.lo.y, bb.lo.y) > std::min(ba.hi.y, bb.hi.y) ||
        std::max(ba.lo.z, bb.lo.z) > std::min(ba.hi.z, bb.hi.z))
      return false;  // boxes apart
    const Triangle& ta = m.triangles[ea.f];
    const Triangle& tb = m.triangles[eb.f];
    bool shared = false;
    for (std::uint32_t u : ta)
      for (std::uint32_t v : tb) shared |= u == v;
    if (shared) return false;  // neighbours touch by construction
    const std::array<Vec3, 3> a = {m.positions[ta[0]], m.positions[ta[1]], m.positions[ta[2]]};
    const std::array<Vec3, 3> b = {m.positions[tb[0]], m.positions[tb[1]], m.positions[tb[2]]};
    return !apart(a, b);
  }
};

}  // namespace

std::string check_no_self_intersections(const Mesh& m) {
  if (m.triangles.empty()) return {};
  const TriangleGrid grid(m);
  for (int z = 0; z < grid.nz; ++z)
    for (int y = 0; y < grid.ny; ++y)
      for (int x = 0; x < grid.nx; ++x) {
        const std::size_t c = grid.cell(x, y, z);
        for (std::uint32_t i = grid.start[c]; i < grid.start[c + 1]; ++i)
          for (std::uint32_t j = i + 1; j < grid.start[c + 1]; ++j) {
            const auto& ea = grid.items[i];
            const auto& eb = grid.items[j];
            if (grid.intersect_here(m, ea, eb, x, y, z))
              return "triangles " + std::to_string(std::min(ea.f, eb.f)) + " and " +
                     std::to_string(std::max(ea.f, eb.f)) + " intersect";
          }
      }
  return {};
}

namespace {

// One level of `goal`/3 triangles from `indices` over `positions` (floats, `vertices` of them):
// `accept(candidate, error)` checks a simplified index buffer (error relative to the positions'
// extent) and keeps it if it is clean; false when no target within ±10 % gives one.
// meshopt_simplify can fold a pair of triangles onto each other near the end of a run; a slightly
// different target takes another sequence of collapses.
template <class Accept>
bool simplify_indices(const std::vector<float>& positions, std::size_t vertices,
                      const std::vector<unsigned int>& indices, std::size_t goal, const Accept& accept) {
  for (const double share : {1.0, 0.97, 1.03, 0.94, 1.06, 0.91, 1.09}) {
    const auto target = static_cast<std::size_t>(static_cast<double>(goal / 3) * share) * 3;
    if (target >= indices.size() || target < 12) continue;
    std::vector<unsigned int> out(indices.size());
    float error = 0;
    out.resize(meshopt_simplify(out.data(), indices.data(), indices.size(), positions.data(), vertices,
                                3 * sizeof(float), target, 1.0f, 0, &error));
    if (accept(std::move(out), error)) return true;
  }
  return false;
}

// The checks every level passes (rock/lod.hpp).
bool clean_level(const Mesh& m) {
  return m.triangles.size() >= 4 && check_closed_manifold(m).empty() && without_slivers(m) &&
         check_no_self_intersections(m).empty();
}

// Level `goal`/3 triangles of `from` (whose error from level 0 is `base_error`), or nothing.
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
  std::optional<LodLevel> level;
  simplify_indices(positions, from.positions.size(), indices, goal, [&](std::vector<unsigned int> out, float error) {
    Mesh candidate = compact(from, out);
    if (!clean_level(candidate)) return false;
    candidate.creases = crease_edges(candidate, crease_degrees);
    level = LodLevel{std::move(candidate), base_error + static_cast<double>(error) * scale / (extent > 0 ? extent : 1)};
    return true;
  });
  return level;
}

}  // namespace

namespace {

// The chain both kinds of levels follow: level n from level n − 1 (cheaper, and the errors add
// up), else from level 0 (another sequence of collapses), else a repeat of the one before; the
// error stays an upper bound. `simplify(from, goal)` gives a level of `goal` indices from `from`.
template <class Level, class Simplify>
std::vector<Level> chain_of(Level first, std::size_t triangles, int levels, const Simplify& simplify) {
  std::vector<Level> chain;
  chain.push_back(std::move(first));
  for (int n = 1; n <= levels; ++n) {
    const std::size_t goal = (triangles >> n) * 3;  // ½ⁿ of level 0
    std::optional<Level> next = simplify(chain.back(), goal);
    if (!next && n > 1) next = simplify(chain.front(), goal);
    if (next && next->error < chain.back().error) next->error = chain.back().error;
    chain.push_back(next ? std::move(*next) : chain.back());
  }
  return chain;
}

}  // namespace

std::vector<LodLevel> lod_chain(const Mesh& full, int levels, double crease_degrees) {
  const double extent = longest_extent(full);
  return chain_of(LodLevel{full, 0}, full.triangles.size(), levels, [&](const LodLevel& from, std::size_t goal) {
    return simplify_to(from.mesh, from.error, goal, extent, crease_degrees);
  });
}

std::vector<BufferLod> seam_preserving_lods(const VertexBuffer& vb, const Mesh& full, int levels) {
  // Not split from `full`: nothing to check the levels against.
  if (vb.source.size() != vb.vertex_count()) return {BufferLod{vb.indices, 0}};
  const double extent = longest_extent(full);
  const float scale = meshopt_simplifyScale(vb.positions.data(), vb.vertex_count(), 3 * sizeof(float));
  auto level_from = [&](const BufferLod& from, std::size_t goal) {
    std::optional<BufferLod> level;
    simplify_indices(
        vb.positions, vb.vertex_count(), from.indices, goal, [&](std::vector<unsigned int> out, float error) {
          // The checks see the seams closed: corners named by the rock's own vertices.
          std::vector<unsigned int> merged(out.size());
          for (std::size_t i = 0; i < out.size(); ++i) merged[i] = vb.source[out[i]];
          if (!clean_level(compact(full, merged))) return false;
          level =
              BufferLod{std::move(out), from.error + static_cast<double>(error) * scale / (extent > 0 ? extent : 1)};
          return true;
        });
    return level;
  };
  return chain_of(BufferLod{vb.indices, 0}, vb.indices.size() / 3, levels, level_from);
}

}  // namespace rock
