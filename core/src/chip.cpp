// Segmented edges, feature edges and corner chipping: Söderlund (2015), section 3.3, which the
// thesis left unfinished; the contract is in rock/chip.hpp.
//
// Why the exact polyhedron first: the thesis cut whole mesh edges only and then had to find the
// new feature edges in a tessellated mesh, which is where its geometry bug lived. Cutting the
// convex polyhedron by a plane is exact, every vertex of it stays a corner of degree three, and
// tessellation afterwards sees only planar convex faces with fixed, shared boundaries.
#include "rock/chip.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <unordered_map>

#include "rock/generate.hpp"
#include "rock/polygon_mesh.hpp"
#include "rock/random.hpp"
#include "rock/shape.hpp"

namespace rock {
namespace {

enum Stream : std::uint64_t { kChipOrder = 11, kChipDepth, kSegmentJitter, kBoxVariation, kChipCount, kChipTilt };

// A later round's cut: its depth below the corner, a share of chip_depth that shrinks by kLaterShrink
// with each further round, and how far its plane tilts from square to the corner's ray.
constexpr double kLaterDepth = 0.3;
constexpr double kLaterShrink = 0.75;
constexpr double kLaterTilt = 0.45;

Vec3 newell_normal(const Polyhedron& p, const std::vector<std::uint32_t>& f) {
  Vec3 n;
  for (std::size_t i = 0; i < f.size(); ++i) {
    const Vec3 a = p.vertices[f[i]], b = p.vertices[f[(i + 1) % f.size()]];
    n = n + Vec3{(a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y)};
  }
  return normalize(n);
}

std::uint64_t edge_id(std::uint32_t a, std::uint32_t b) {
  return (std::uint64_t{std::min(a, b)} << 32) | std::max(a, b);
}

}  // namespace

Vec3 chip_box(const Params& params) {
  if (params.shape != Shape::any) {
    // Lying flat, as a rock comes to rest: L along x, I along z, S up.
    const Proportions p = draw_proportions(params.shape, params.seed);
    return {1.0, p.i_over_l * p.s_over_i, p.i_over_l};
  }
  Rng rng(params.seed, kBoxVariation);
  auto vary = [&](double d) { return d * (1 + params.box_variation * (2 * rng.next_unit() - 1)); };
  const double x = vary(params.box.x), y = vary(params.box.y), z = vary(params.box.z);
  return {x, y, z};
}

Polyhedron make_box(Vec3 box) {
  const double m = std::max({box.x, box.y, box.z});
  const double x = box.x / m / 2, y = box.y / m / 2, z = box.z / m / 2;
  Polyhedron p;
  p.vertices = {{-x, -y, -z}, {x, -y, -z}, {x, y, -z}, {-x, y, -z}, {-x, -y, z}, {x, -y, z}, {x, y, z}, {-x, y, z}};
  p.faces = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
  return p;
}

std::string check_features(const Polyhedron& p) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  std::map<std::uint32_t, std::set<std::uint32_t>> neighbours;
  for (std::size_t fi = 0; fi < p.faces.size(); ++fi) {
    const auto& f = p.faces[fi];
    if (f.size() < 3) return "face " + std::to_string(fi) + " has fewer than three corners";
    const Vec3 n = newell_normal(p, f);
    for (std::size_t i = 0; i < f.size(); ++i) {
      const std::uint32_t a = f[i], b = f[(i + 1) % f.size()], c = f[(i + 2) % f.size()];
      if (++directed[{a, b}] > 1) return "edge used twice in one direction";
      neighbours[a].insert(b);
      neighbours[b].insert(a);
      const Vec3 pa = p.vertices[a], pb = p.vertices[b], pc = p.vertices[c];
      if (std::abs(dot(pb - p.vertices[f[0]], n)) > 1e-9) return "face " + std::to_string(fi) + " is not planar";
      if (dot(cross(pb - pa, pc - pb), n) <= 0) return "face " + std::to_string(fi) + " is not strictly convex";
    }
  }
  for (const auto& [edge, count] : directed)
    if (!directed.count({edge.second, edge.first})) return "edge borders only one face";
  for (const auto& [v, ns] : neighbours)
    if (ns.size() != 3)
      return "vertex " + std::to_string(v) + " has " + std::to_string(ns.size()) + " feature edges, not 3";
  return {};
}

namespace {

// A planned chip of corner v: the three faces around it, its neighbours in ascending order, and
// the cut's points on the edges towards them.
struct CornerCut {
  std::vector<std::size_t> around;
  std::vector<std::uint32_t> ns;
  Vec3 q[3];
};

// Where the cut meets v's three edges (at fractions t of them), or nullopt when no well-shaped
// cut fits: every angle of the cap and of the faces it shortens at least 30°, no edge shorter
// than min_edge.
std::optional<CornerCut> plan_cut(const Polyhedron& p, std::uint32_t v, const std::array<double, 3>& t,
                                  double min_edge) {
  CornerCut cut;
  for (std::size_t fi = 0; fi < p.faces.size(); ++fi) {
    const auto& f = p.faces[fi];
    const auto it = std::find(f.begin(), f.end(), v);
    if (it == f.end()) continue;
    cut.around.push_back(fi);
    cut.ns.push_back(f[(static_cast<std::size_t>(it - f.begin()) + 1) % f.size()]);
  }
  if (cut.around.size() != 3) return std::nullopt;
  std::sort(cut.ns.begin(), cut.ns.end());
  const Vec3 pv = p.vertices[v];
  Vec3 dir[3];
  double len[3], d[3];
  for (int i = 0; i < 3; ++i) {
    dir[i] = normalize(p.vertices[cut.ns[i]] - pv);
    len[i] = length(p.vertices[cut.ns[i]] - pv);
    d[i] = t[i] * len[i];
  }
  // The smallest angle of the cut: at the cap's corners and where the cut meets each old face.
  // A sharp one could not be tessellated well (no triangle can beat the polygon's own corner).
  auto sharpest_corner = [&](const double* dist) {
    Vec3 q[3];
    for (int i = 0; i < 3; ++i) q[i] = pv + dir[i] * dist[i];
    double worst = -1;  // the largest cosine
    for (int i = 0; i < 3; ++i) {
      // At q[i]: the cap's corner between a and b, and the cut lines a and b meeting edge i —
      // at no less than 30° either way, so neither the old faces nor what is cut away leaves
      // a sliver beside the cut.
      const Vec3 a = normalize(q[(i + 1) % 3] - q[i]), b = normalize(q[(i + 2) % 3] - q[i]);
      worst = std::max({worst, dot(a, b), std::abs(dot(a, dir[i])), std::abs(dot(b, dir[i]))});
    }
    return worst;
  };
  constexpr double kCos30 = 0.8660254037844387;
  if (sharpest_corner(d) > kCos30) {
    // Fractions of very unequal edges (a corner made by an earlier chip) give a sliver of a
    // cap; equal distances along the three edges give a well-shaped one.
    const double mean = (d[0] + d[1] + d[2]) / 3;
    for (int i = 0; i < 3; ++i) d[i] = std::min(mean, 0.45 * std::min({len[0], len[1], len[2]}));
    if (sharpest_corner(d) > kCos30) return std::nullopt;
  }
  for (int i = 0; i < 3; ++i) {
    cut.q[i] = pv + dir[i] * d[i];
    if (len[i] - d[i] < min_edge) return std::nullopt;
  }
  for (int i = 0; i < 3; ++i)
    if (length(cut.q[i] - cut.q[(i + 1) % 3]) < min_edge) return std::nullopt;
  return cut;
}

// Replaces v by the cut: each face around it gets the two cut points in v's place, and the cap
// closes the hole, counter-clockwise seen from outside (from the side v was on).
void apply_cut(Polyhedron& p, std::uint32_t v, const CornerCut& cut, bool flipped) {
  const std::uint32_t first = static_cast<std::uint32_t>(p.vertices.size());
  for (const Vec3& x : cut.q) p.vertices.push_back(x);
  auto cut_on = [&](std::uint32_t n) {
    return first + static_cast<std::uint32_t>(std::find(cut.ns.begin(), cut.ns.end(), n) - cut.ns.begin());
  };
  for (std::size_t fi : cut.around) {
    auto& f = p.faces[fi];
    const std::size_t k = static_cast<std::size_t>(std::find(f.begin(), f.end(), v) - f.begin());
    const std::uint32_t prev = f[(k + f.size() - 1) % f.size()], next = f[(k + 1) % f.size()];
    f[k] = cut_on(prev);  // … prev → (cut on v–prev) → (cut on v–next) → next …
    f.insert(f.begin() + static_cast<std::ptrdiff_t>(k) + 1, cut_on(next));
  }
  p.faces.push_back(flipped ? std::vector<std::uint32_t>{first, first + 2, first + 1}
                            : std::vector<std::uint32_t>{first, first + 1, first + 2});
}

}  // namespace

bool chip_corner(Polyhedron& p, std::uint32_t v, const std::array<double, 3>& t, double min_edge) {
  const auto cut = plan_cut(p, v, t, min_edge);
  if (!cut) return false;
  const Vec3* q = cut->q;
  Vec3 normal = normalize(cross(q[1] - q[0], q[2] - q[0]));
  const bool flipped = dot(normal, p.vertices[v] - q[0]) < 0;
  if (flipped) normal = normal * -1.0;
  // Only v may lie outside the cut, with a margin, and the origin must stay well inside: the
  // rock stays star-shaped about it.
  const double margin = 0.05 * min_edge;
  if (dot(normal, Vec3{} - q[0]) > -margin) return false;
  std::set<std::uint32_t> used;
  for (const auto& f : p.faces) used.insert(f.begin(), f.end());
  for (std::uint32_t w : used)
    if (w != v && dot(normal, p.vertices[w] - q[0]) > -margin) return false;
  apply_cut(p, v, *cut, flipped);
  return true;
}

bool cut_by_plane(Polyhedron& p, Vec3 n, double d, double min_edge) {
  const double margin = 0.05 * min_edge;
  if (!(d > margin)) return false;  // the origin stays well inside: the rock stays star-shaped
  std::set<std::uint32_t> used;
  for (const auto& f : p.faces) used.insert(f.begin(), f.end());
  std::unordered_map<std::uint32_t, double> side;  // signed distance of every used vertex
  bool cuts = false;
  for (std::uint32_t v : used) {
    const double s = dot(n, p.vertices[v]) - d;
    if (std::abs(s) <= margin) return false;  // a new vertex of degree four, or a sliver
    cuts |= s > 0;
    side[v] = s;
  }
  if (!cuts) return false;
  // The clipped faces: the inside corners in order, with a new vertex where an edge crosses the
  // plane (one per edge, shared by its two faces).
  Polyhedron out{p.vertices, {}};
  std::map<std::uint64_t, std::uint32_t> crossing;
  auto point_on = [&](std::uint32_t a, std::uint32_t b) {
    const auto [it, fresh] = crossing.try_emplace(edge_id(a, b), static_cast<std::uint32_t>(out.vertices.size()));
    if (fresh) {
      const std::uint32_t lo = std::min(a, b), hi = std::max(a, b);  // the same point from either face
      const double t = side[lo] / (side[lo] - side[hi]);
      out.vertices.push_back(p.vertices[lo] + (p.vertices[hi] - p.vertices[lo]) * t);
    }
    return it->second;
  };
  std::map<std::uint32_t, std::uint32_t> cap_next;  // the cap's loop: enter point → exit point
  for (const auto& f : p.faces) {
    std::vector<std::uint32_t> kept;
    std::uint32_t exit_point = 0, enter_point = 0;
    for (std::size_t i = 0; i < f.size(); ++i) {
      const std::uint32_t a = f[i], b = f[(i + 1) % f.size()];
      if (side[a] < 0) kept.push_back(a);
      if ((side[a] < 0) != (side[b] < 0)) {
        const std::uint32_t q = point_on(a, b);
        kept.push_back(q);
        (side[a] < 0 ? exit_point : enter_point) = q;
      }
    }
    if (kept.empty()) continue;                         // wholly cut away
    if (kept != f) cap_next[enter_point] = exit_point;  // the face was clipped
    out.faces.push_back(std::move(kept));
  }
  // The face walks exit → enter along the cut; the cap walks each such edge the other way.
  std::vector<std::uint32_t> cap{cap_next.begin()->first};
  while (cap.size() <= cap_next.size()) {
    const auto it = cap_next.find(cap.back());
    if (it == cap_next.end()) return false;  // not one loop: never for a convex polyhedron
    if (it->second == cap.front()) break;
    cap.push_back(it->second);
  }
  if (cap.size() != cap_next.size()) return false;
  out.faces.push_back(cap);
  // Shape: no new edge under min_edge, no corner of a face at a new vertex under 40° (a plane
  // meets faces at any angle, a corner chip's equal fractions do not; 30° let Delaunay make 9°).
  constexpr double kCos40 = 0.766044443118978;
  const std::uint32_t first_new = static_cast<std::uint32_t>(p.vertices.size());
  for (const auto& f : out.faces)
    for (std::size_t i = 0; i < f.size(); ++i) {
      const std::uint32_t a = f[(i + f.size() - 1) % f.size()], b = f[i], c = f[(i + 1) % f.size()];
      if (b < first_new && c < first_new) continue;
      if (length(out.vertices[c] - out.vertices[b]) < min_edge) return false;
      if (b >= first_new &&
          dot(normalize(out.vertices[a] - out.vertices[b]), normalize(out.vertices[c] - out.vertices[b])) > kCos40)
        return false;
    }
  // No face through a new vertex narrower than min_edge anywhere: a vertex that close to an edge
  // of its own face leaves the tessellation a sliver whatever its corners.
  for (const auto& f : out.faces) {
    if (std::none_of(f.begin(), f.end(), [&](std::uint32_t v) { return v >= first_new; })) continue;
    for (std::size_t i = 0; i < f.size(); ++i)
      for (std::size_t j = 0; j < f.size(); ++j) {
        const std::size_t k = (j + 1) % f.size();
        if (i == j || i == k) continue;
        const Vec3 x = out.vertices[f[i]], a = out.vertices[f[j]], b = out.vertices[f[k]];
        const double t = std::clamp(dot(x - a, b - a) / dot(b - a, b - a), 0.0, 1.0);
        if (length(x - (a + (b - a) * t)) < min_edge) return false;
      }
  }
  // The vertices cut away stay in the array, unused, as chip_corner leaves its corner: every
  // other vertex keeps its number.
  p = std::move(out);
  return true;
}

namespace {

// Phase 1 — chipping rounds (3.3.6). Round 1 chips among the box's corners; every later round
// breaks chunks off where the round before left corners: a plane across the corner's ray, tilted
// at random, as deep as a shrinking share of chip_depth, which may take neighbouring corners with
// it (cut_by_plane). So each round breaks what the last one made, and the polytope grows
// irregular instead of a box with bevels.
// Before: `params` valid. After: check_features(result) is empty (exact, convex, degree three).
Polyhedron chip_rounds(const Params& params, double min_edge) {
  Polyhedron poly = make_box(chip_box(params));
  std::vector<std::uint32_t> candidates = {0, 1, 2, 3, 4, 5, 6, 7};
  Rng order(params.seed, kChipOrder);
  Rng depth(params.seed, kChipDepth);
  Rng count(params.seed, kChipCount);
  Rng tilt(params.seed, kChipTilt);
  // The rock's own depth: chip_depth varied by chip_variation, then each edge by it again.
  const double rock_depth = params.chip_depth * (1 + params.chip_variation * (2 * depth.next_unit() - 1));
  for (int round = 0; round < params.rounds && !candidates.empty(); ++round) {
    // Between ⌈chips/2⌉ and chips corners this round.
    const int low = (params.chips + 1) / 2;
    const int chips = low + static_cast<int>(count.below(static_cast<std::uint32_t>(params.chips - low + 1)));
    for (std::uint32_t i = static_cast<std::uint32_t>(candidates.size()) - 1; i > 0; --i)
      std::swap(candidates[i], candidates[order.below(i + 1)]);
    std::vector<std::uint32_t> made;
    int chipped = 0;
    for (std::uint32_t v : candidates) {
      if (chipped == chips) break;
      const std::uint32_t before = static_cast<std::uint32_t>(poly.vertices.size());
      bool chipped_here = false;
      if (round == 0) {
        std::array<double, 3> t;
        for (double& x : t) x = rock_depth * (1 + params.chip_variation * (2 * depth.next_unit() - 1));
        chipped_here = chip_corner(poly, v, t, min_edge);
      } else {
        // An earlier chip of this round may have taken the corner already.
        if (std::none_of(poly.faces.begin(), poly.faces.end(),
                         [&](const auto& f) { return std::find(f.begin(), f.end(), v) != f.end(); }))
          continue;
        const Vec3 at = poly.vertices[v];
        double h = rock_depth * kLaterDepth * (1 + params.chip_variation * (2 * depth.next_unit() - 1));
        for (int r = 1; r < round; ++r) h *= kLaterShrink;
        // A few tilts, the first that leaves a well-shaped polytope.
        for (int attempt = 0; attempt < 3 && !chipped_here; ++attempt) {
          const Vec3 n = normalize(normalize(at) + random_direction(tilt) * kLaterTilt);
          chipped_here = cut_by_plane(poly, n, dot(n, at) - h, min_edge);
        }
      }
      if (!chipped_here) continue;
      assert(check_features(poly).empty());  // debug builds check the invariant after every chip
      ++chipped;
      for (std::uint32_t w = before; w < poly.vertices.size(); ++w) made.push_back(w);
    }
    // A corner made this round may have been cut away again by a later chip of the same round.
    std::set<std::uint32_t> used;
    for (const auto& f : poly.faces) used.insert(f.begin(), f.end());
    candidates.clear();
    for (std::uint32_t w : made)
      if (used.count(w)) candidates.push_back(w);
  }
  return poly;
}

// The segmented feature edges: mesh positions (corners first), and for every polyhedron edge the
// chain of mesh vertices along it, from its lower to its higher polyhedron vertex.
struct SegmentedEdges {
  std::vector<Vec3> positions;
  std::vector<std::uint32_t> corners;                          // mesh indices of the polyhedron's corners
  std::map<std::uint64_t, std::vector<std::uint32_t>> chains;  // edge_id → mesh vertices, end to end
  double shortest = 0;                                         // the shortest feature edge (or unit)

  // The boundary of face `f` as mesh vertices, counter-clockwise; `where` (if given) receives,
  // for each boundary segment, its chain and segment index in that chain.
  std::vector<std::uint32_t> boundary_of(const std::vector<std::uint32_t>& f,
                                         std::vector<std::pair<std::uint64_t, std::size_t>>* where) const {
    std::vector<std::uint32_t> boundary;
    for (std::size_t i = 0; i < f.size(); ++i) {
      const std::uint32_t a = f[i], b = f[(i + 1) % f.size()];
      const auto& chain = chains.at(edge_id(a, b));
      for (std::size_t k = 0; k + 1 < chain.size(); ++k) {
        boundary.push_back(a < b ? chain[k] : chain[chain.size() - 1 - k]);
        if (where) where->emplace_back(edge_id(a, b), a < b ? k : chain.size() - 2 - k);
      }
    }
    return boundary;
  }
};

// Phase 2 — edge segmentation (3.3.1). Each feature edge is divided once into N = floor(L / unit)
// segments, its inner points jittered along the edge, so they stay on both faces.
// Before: check_features(poly) is empty. After: every polyhedron edge has a chain whose ends are
// its corners' mesh vertices, and chain points are strictly ordered along the edge.
SegmentedEdges segment_edges(const Polyhedron& poly, const Params& params) {
  assert(check_features(poly).empty());
  SegmentedEdges out;
  std::map<std::uint32_t, std::uint32_t> corner_index;
  for (const auto& f : poly.faces)
    for (std::uint32_t v : f)
      if (!corner_index.count(v)) {
        corner_index[v] = static_cast<std::uint32_t>(out.positions.size());
        out.positions.push_back(poly.vertices[v]);
        out.corners.push_back(corner_index[v]);
      }
  // A face narrower than the unit needs its jitter and its segment splits scaled to its width.
  const double unit = params.unit;
  out.shortest = unit;
  for (const auto& f : poly.faces)
    for (std::size_t i = 0; i < f.size(); ++i)
      out.shortest = std::min(out.shortest, length(poly.vertices[f[(i + 1) % f.size()]] - poly.vertices[f[i]]));
  const double jitter_scale = std::min(unit, out.shortest);

  for (const auto& f : poly.faces)
    for (std::size_t i = 0; i < f.size(); ++i) {
      const std::uint32_t a = std::min(f[i], f[(i + 1) % f.size()]), b = std::max(f[i], f[(i + 1) % f.size()]);
      const std::uint64_t id = edge_id(a, b);
      if (out.chains.count(id)) continue;
      const Vec3 pa = poly.vertices[a], pb = poly.vertices[b];
      const double L = length(pb - pa);
      const int n = std::max(1, static_cast<int>(std::floor(L / unit)));
      std::vector<std::uint32_t> chain = {corner_index[a]};
      for (int k = 1; k < n; ++k) {
        // |shift| ≤ ½·jitter·S ≤ ¼ segment (jitter ≤ 0.5), so the points keep their order.
        const double shift = params.jitter * jitter_scale *
                             (unit_at(params.seed, kSegmentJitter, id * 64 + static_cast<std::uint64_t>(k)) - 0.5);
        const double s = static_cast<double>(k) / n + shift / L;
        chain.push_back(static_cast<std::uint32_t>(out.positions.size()));
        out.positions.push_back(pa + (pb - pa) * s);
      }
      chain.push_back(corner_index[b]);
      out.chains[id] = std::move(chain);
    }
  return out;
}

// A face's plane: origin, and two orthonormal in-plane axes (u, w) with u × w the outward normal.
struct FaceFrame {
  Vec3 o, u, w;
  Point2 flatten(Vec3 p) const { return {dot(p - o, u), dot(p - o, w)}; }
  Vec3 lift(Point2 q) const { return o + u * q.x + w * q.y; }
};

// Each face's triangulation in its own plane, and the mesh vertices of its boundary points.
struct FaceMeshes {
  std::vector<FaceFrame> frames;
  std::vector<PolygonMesh> meshes;
  std::vector<std::vector<std::uint32_t>> boundaries;
};

// Splits chain segment `k` of `chain`: at the midpoint, or, next to a corner, at unit·2^j from
// the corner (Ruppert's concentric shells), so split points on the two sides of a corner sit at
// equal distances and the splits stop chasing each other into it.
void split_segment(std::vector<std::uint32_t>& chain, std::size_t k, double unit, std::vector<Vec3>& positions) {
  const Vec3 a = positions[chain[k]], b = positions[chain[k + 1]];
  const double L = length(b - a);
  double d = unit;
  while (d > 0.75 * L) d *= 0.5;
  while (d < 0.25 * L) d *= 2;
  Vec3 m = (a + b) * 0.5;
  if (k == 0)
    m = a + (b - a) * (d / L);
  else if (k + 2 == chain.size())
    m = b + (a - b) * (d / L);
  chain.insert(chain.begin() + static_cast<std::ptrdiff_t>(k) + 1, static_cast<std::uint32_t>(positions.size()));
  positions.push_back(m);
}

// Phase 3 — face tessellation (3.3.2–3.3.4). Each face is tessellated inside the boundary its
// chains give it. Where refinement needs a boundary segment split, the chain is split — for both
// faces that share it — and the faces are tessellated again, at most kPasses times.
// Before: `edges` made by segment_edges(poly). After: every face has a triangulation whose first
// points are exactly its boundary, and both faces of an edge see the same chain.
FaceMeshes tessellate_faces(const Polyhedron& poly, SegmentedEdges& edges, const Params& params) {
  FaceMeshes out;
  for (const auto& f : poly.faces) {
    const Vec3 n = newell_normal(poly, f);
    const Vec3 o = poly.vertices[f[0]];
    const Vec3 u = normalize(poly.vertices[f[1]] - o);
    out.frames.push_back({o, u, cross(n, u)});
  }
  const double min_split = 0.3 * edges.shortest;  // splits stop there
  out.meshes.resize(poly.faces.size());
  out.boundaries.resize(poly.faces.size());
  constexpr int kPasses = 16;
  for (int pass = 0; pass < kPasses; ++pass) {
    std::map<std::uint64_t, std::set<std::size_t>> splits;
    for (std::size_t fi = 0; fi < poly.faces.size(); ++fi) {
      std::vector<std::pair<std::uint64_t, std::size_t>> where;
      out.boundaries[fi] = edges.boundary_of(poly.faces[fi], &where);
      std::vector<Point2> flat;
      for (std::uint32_t v : out.boundaries[fi]) flat.push_back(out.frames[fi].flatten(edges.positions[v]));
      std::vector<std::size_t> encroached;
      out.meshes[fi] = tessellate_polygon(flat, params.unit, params.tessellation, &encroached);
      for (std::size_t k : encroached) {
        const auto& chain = edges.chains.at(where[k].first);
        const Vec3 a = edges.positions[chain[where[k].second]], b = edges.positions[chain[where[k].second + 1]];
        if (length(b - a) > min_split) splits[where[k].first].insert(where[k].second);
      }
    }
    if (splits.empty() || pass == kPasses - 1) break;  // the last pass meshes what is there
    for (auto& [id, segments] : splits)
      for (auto it = segments.rbegin(); it != segments.rend(); ++it)  // back to front: indices stay valid
        split_segment(edges.chains.at(id), *it, params.unit, edges.positions);
  }
  return out;
}

// Phase 4 — assembly: the chains' segments become the feature edges, each face's interior points
// are lifted back into 3D, its triangles renumbered into the shared mesh.
// Before: `faces` made by tessellate_faces(poly, edges). After: a closed, outward-oriented mesh.
ChipRock assemble(SegmentedEdges&& edges, const FaceMeshes& faces) {
  ChipRock out;
  out.mesh.positions = std::move(edges.positions);
  out.corners = std::move(edges.corners);
  for (const auto& [id, chain] : edges.chains)
    for (std::size_t k = 0; k + 1 < chain.size(); ++k) out.feature_edges.emplace_back(chain[k], chain[k + 1]);
  for (std::size_t fi = 0; fi < faces.meshes.size(); ++fi) {
    const PolygonMesh& pm = faces.meshes[fi];
    assert(pm.points.size() >= faces.boundaries[fi].size());
    std::vector<std::uint32_t> global(faces.boundaries[fi]);
    for (std::size_t k = global.size(); k < pm.points.size(); ++k) {
      global.push_back(static_cast<std::uint32_t>(out.mesh.positions.size()));
      out.mesh.positions.push_back(faces.frames[fi].lift(pm.points[k]));
    }
    for (const auto& t : pm.triangles) out.mesh.triangles.push_back({global[t[0]], global[t[1]], global[t[2]]});
  }
  return out;
}

}  // namespace

namespace {

// Each triangle into four at its edges' midpoints, `times` times. Every child lies in its
// parent's plane, so the surface is the same one, closed and outward; a feature edge becomes its
// two halves.
void subdivide_in_place(ChipRock& rock, int times) {
  Mesh& mesh = rock.mesh;
  for (int s = 0; s < times; ++s) {
    std::unordered_map<std::uint64_t, std::uint32_t> mid;
    mid.reserve(mesh.triangles.size() * 3 / 2);
    auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
      const auto [it, made] = mid.try_emplace(edge_id(a, b), static_cast<std::uint32_t>(mesh.positions.size()));
      if (made) mesh.positions.push_back((mesh.positions[a] + mesh.positions[b]) * 0.5);
      return it->second;
    };
    std::vector<Triangle> finer;
    finer.reserve(4 * mesh.triangles.size());
    for (const Triangle& t : mesh.triangles) {
      const std::uint32_t ab = midpoint(t[0], t[1]), bc = midpoint(t[1], t[2]), ca = midpoint(t[2], t[0]);
      finer.push_back({t[0], ab, ca});
      finer.push_back({ab, t[1], bc});
      finer.push_back({ca, bc, t[2]});
      finer.push_back({ab, bc, ca});
    }
    mesh.triangles = std::move(finer);
    std::vector<std::pair<std::uint32_t, std::uint32_t>> halves;
    halves.reserve(2 * rock.feature_edges.size());
    for (const auto& [a, b] : rock.feature_edges) {
      const std::uint32_t m = mid.at(edge_id(a, b));
      halves.emplace_back(a, m);
      halves.emplace_back(m, b);
    }
    rock.feature_edges = std::move(halves);
  }
}

}  // namespace

ChipRock chip_rock(const Params& params) {
  const double min_edge = 0.6 * params.unit;  // no feature edge shorter: faces stay meshable
  const Polyhedron poly = chip_rounds(params, min_edge);
  SegmentedEdges edges = segment_edges(poly, params);
  const FaceMeshes faces = tessellate_faces(poly, edges, params);
  ChipRock out = assemble(std::move(edges), faces);
  for (const auto& f : poly.faces) {
    const Vec3 n = newell_normal(poly, f);
    out.planes.push_back({n, dot(n, poly.vertices[f[0]])});
  }
  subdivide_in_place(out, params.subdivisions);
  roughen(out.mesh, params.roughness, params.seed);
  return out;
}

}  // namespace rock
