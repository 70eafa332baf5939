// UV atlas: cube-direction charts, the fold-over check, the smallest-rectangle turn and skyline
// packing (see the header).
#include "rock/uv_atlas.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>

#include "rock/normals.hpp"
#include "rock/random.hpp"
#include "rock/topology.hpp"

namespace rock {
namespace {

constexpr double kMinCos = 0.6;              // a triangle joins a chart within acos(0.6) ≈ 53° of its normal
constexpr int kPad = kPaddingTexels / 2;     // per side of a chart's rectangle
constexpr double kMergeCos = 0.5;            // a small piece may join a direction within 60° (stretch ≤ 2)
constexpr std::size_t kSmallPiece = 50;      // "small": under 1/50 of the triangles
constexpr std::size_t kTinyChart = 16;       // charts below this many triangles try to join a neighbour
constexpr int kShuffles = 24;                // packing orders tried beyond the three sorted ones
constexpr int kMaxSplits = 6;                // cuts of charts for a denser packing, at most
constexpr std::size_t kSplitCandidates = 3;  // the largest rectangles tried for each cut
constexpr double kSplitGain = 0.01;          // the least density gain that keeps the cuts
constexpr double kTrialFloor = 0.9;          // a trial looks for densities above this share of the best
constexpr int kBroadRounds = 4;              // neighbourhood rounds of the broad normal that labels triangles
constexpr double kBroadCos = 0.55;           // a triangle takes its broad direction within 57° (stretch < 2)

struct P2 {
  double x, y;
};
double orient(P2 a, P2 b, P2 c) { return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x); }

// Two perpendicular unit vectors with u × v = n.
void basis(Vec3 n, Vec3& u, Vec3& v) {
  const double ax = std::abs(n.x), ay = std::abs(n.y), az = std::abs(n.z);
  const Vec3 helper = ax <= ay && ax <= az ? Vec3{1, 0, 0} : ay <= az ? Vec3{0, 1, 0} : Vec3{0, 0, 1};
  u = normalize(cross(helper, n));
  v = cross(n, u);
}

struct Segment {
  P2 a, b;
  std::uint32_t va, vb;  // mesh vertices
  std::uint32_t corner;  // the half-edge: edge corner % 3 of triangle corner / 3
};

// Whether two boundary segments that share no vertex cross or touch.
bool segments_meet(const Segment& s, const Segment& t) {
  const double o1 = orient(s.a, s.b, t.a), o2 = orient(s.a, s.b, t.b);
  const double o3 = orient(t.a, t.b, s.a), o4 = orient(t.a, t.b, s.b);
  if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0))) return true;
  auto on = [](P2 a, P2 b, P2 p, double o) {
    return o == 0 && std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y &&
           p.y <= std::max(a.y, b.y);
  };
  return on(s.a, s.b, t.a, o1) || on(s.a, s.b, t.b, o2) || on(t.a, t.b, s.a, o3) || on(t.a, t.b, s.b, o4);
}

// Skyline bottom-left packing (Jylänki, "A Thousand Ways to Pack the Bin", 2010): rectangles in
// the given order, each where its top ends lowest (either way round), on the outline of those
// placed. False when one does not fit into width × height.
struct Placement {
  int x = 0, y = 0;
  bool turned = false;
};
bool skyline_pack(const std::vector<std::array<int, 2>>& rects, int width, int height, std::vector<Placement>* out) {
  struct Node {
    int x, y, w;
  };
  std::vector<Node> sky{{0, 0, width}};
  if (out) out->assign(rects.size(), {});
  auto fit = [&](std::size_t i, int w, int h) {
    if (sky[i].x + w > width) return -1;
    int y = 0;
    for (std::size_t j = i; w > 0; w -= sky[j].w, ++j) y = std::max(y, sky[j].y);
    return y + h <= height ? y : -1;
  };
  for (std::size_t r = 0; r < rects.size(); ++r) {
    int best_top = INT32_MAX, best_y = 0, best_w = 0, best_h = 0;
    std::size_t best_i = 0;
    bool best_turned = false;
    for (int turn = 0; turn < 2; ++turn) {
      const int w = turn ? rects[r][1] : rects[r][0], h = turn ? rects[r][0] : rects[r][1];
      for (std::size_t i = 0; i < sky.size(); ++i) {
        const int y = fit(i, w, h);
        if (y >= 0 && y + h < best_top) {
          best_top = y + h;
          best_y = y;
          best_i = i;
          best_w = w;
          best_h = h;
          best_turned = turn == 1;
        }
      }
    }
    if (best_top == INT32_MAX) return false;
    const int x = sky[best_i].x;
    if (out) (*out)[r] = {x, best_y, best_turned};
    if (best_w == 0) continue;
    // The new top covers [x, x + w); what it hides of the nodes after it goes.
    sky.insert(sky.begin() + static_cast<std::ptrdiff_t>(best_i), Node{x, best_y + best_h, best_w});
    for (std::size_t j = best_i + 1; j < sky.size();) {
      const int end = x + best_w;
      if (sky[j].x >= end) break;
      const int cut = end - sky[j].x;
      if (cut >= sky[j].w) {
        sky.erase(sky.begin() + static_cast<std::ptrdiff_t>(j));
        continue;
      }
      sky[j].x += cut;
      sky[j].w -= cut;
      break;
    }
    for (std::size_t j = 0; j + 1 < sky.size();) {
      if (sky[j].y == sky[j + 1].y) {
        sky[j].w += sky[j + 1].w;
        sky.erase(sky.begin() + static_cast<std::ptrdiff_t>(j + 1));
      } else {
        ++j;
      }
    }
  }
  return true;
}

// Andrew's monotone chain: the convex hull, counter-clockwise, without collinear points.
// `p` is sorted by x, then y, without repeats.
std::vector<P2> convex_hull(const std::vector<P2>& p) {
  if (p.size() < 3) return p;
  std::vector<P2> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && orient(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && orient(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);
  return h;
}

constexpr std::uint32_t kNone = UINT32_MAX, kRegrow = UINT32_MAX - 1;
constexpr std::uint8_t kNoLabel = 255;
const Vec3 kDirections[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};

// The mesh as every stage reads it: each triangle's unit normal, the same averaged over its
// neighbourhood (the direction of the surface around it, without the relief's small-scale
// tilt), and the corner across each edge.
struct Surface {
  explicit Surface(const Mesh& m) : mesh(m), F(m.triangles.size()), normal(F), broad(F), next(edge_neighbours(m)) {
    std::vector<Vec3> at_vertex(m.positions.size()), mean(m.positions.size());
    for (std::size_t f = 0; f < F; ++f) {
      const Triangle& t = m.triangles[f];
      const Vec3 n = cross(m.positions[t[1]] - m.positions[t[0]], m.positions[t[2]] - m.positions[t[0]]);
      normal[f] = normalize(n);
      for (std::uint32_t v : t) at_vertex[v] = at_vertex[v] + n;  // area-weighted
    }
    // Each round a vertex's sum gathers its triangles' corners: about an edge further each time.
    for (int round = 0; round < kBroadRounds; ++round) {
      std::fill(mean.begin(), mean.end(), Vec3{});
      for (const Triangle& t : m.triangles) {
        const Vec3 sum = at_vertex[t[0]] + at_vertex[t[1]] + at_vertex[t[2]];
        for (std::uint32_t v : t) mean[v] = mean[v] + sum;
      }
      for (Vec3& n : mean) n = normalize(n);
      at_vertex.swap(mean);
    }
    for (std::size_t f = 0; f < F; ++f) {
      const Triangle& t = m.triangles[f];
      broad[f] = normalize(at_vertex[t[0]] + at_vertex[t[1]] + at_vertex[t[2]]);
    }
  }
  const Mesh& mesh;
  const std::size_t F;
  std::vector<Vec3> normal, broad;
  std::vector<std::uint32_t> next;
};

// ---- Stage 1, segment: the surface in charts, each projected along one axis without folding.

struct Charts {
  std::vector<std::uint32_t> of;                    // per triangle: its chart
  std::vector<std::vector<std::uint32_t>> members;  // per chart: its triangles
  std::vector<Vec3> axis;                           // per chart: the projection direction
};

// The connected piece of `seed`'s direction label: the triangles reached from it across edges,
// through triangles of the same label not yet marked, each marked `id` (`tris`, breadth-first).
void flood(const Surface& s, std::uint32_t seed, const std::vector<std::uint8_t>& label,
           std::vector<std::uint32_t>& mark, std::uint32_t id, std::vector<std::uint32_t>& tris) {
  tris.assign(1, seed);
  mark[seed] = id;
  for (std::size_t head = 0; head < tris.size(); ++head)
    for (int e = 0; e < 3; ++e) {
      const std::uint32_t k = s.next[3 * tris[head] + e];
      if (k == kNone || mark[k / 3] != kNone || label[k / 3] != label[seed]) continue;
      mark[k / 3] = id;
      tris.push_back(k / 3);
    }
}

// A piece of one direction smaller than kSmallPiece of the triangles goes over, whole, to the
// direction most of its border neighbours have, if every one of its triangles is within 60° of
// it (cos ≥ 0.5: stretch ≤ 2, density ≥ half the flat value). Speckle along the cube edges of a
// rough rock would otherwise become dozens of tiny charts, each a rectangle of its own.
void merge_small_pieces(const Surface& s, std::vector<std::uint8_t>& label) {
  const std::size_t small = std::max<std::size_t>(8, s.F / kSmallPiece);
  std::vector<std::uint32_t> piece(s.F, kNone), tris;
  for (std::uint32_t seed = 0; seed < s.F; ++seed) {
    if (piece[seed] != kNone || label[seed] == kNoLabel) continue;
    flood(s, seed, label, piece, seed, tris);
    if (tris.size() >= small) continue;
    std::size_t votes[6] = {0, 0, 0, 0, 0, 0};
    for (std::uint32_t t : tris)
      for (int e = 0; e < 3; ++e) {
        const std::uint32_t k = s.next[3 * t + e];
        if (k != kNone && label[k / 3] != label[seed] && label[k / 3] != kNoLabel) ++votes[label[k / 3]];
      }
    const auto best = static_cast<std::uint8_t>(std::max_element(votes, votes + 6) - votes);
    if (votes[best] == 0) continue;
    bool within = true;
    for (std::uint32_t t : tris) within = within && dot(s.normal[t], kDirections[best]) >= kMergeCos;
    if (!within) continue;
    for (std::uint32_t t : tris) label[t] = best;
  }
}

// Each triangle's cube direction: the one nearest its broad normal where that is within 60° of
// its own (else the one nearest its own, cos ≥ 1/√3), then the odd triangle
// two of whose neighbours chose another direction within 60° over to theirs (stretch ≤ 2, as for
// small pieces): the ragged cube-edge borders of a lumpy or low-poly rock straighten, and a
// straighter chart fills more of its rectangle. Three passes: a triangle that went over can tip
// its neighbour in the next. Then the small pieces merge.
std::vector<std::uint8_t> direction_labels(const Surface& s) {
  const auto nearest = [](Vec3 n) {
    const double c[6] = {n.x, -n.x, n.y, -n.y, n.z, -n.z};
    return static_cast<std::uint8_t>(std::max_element(c, c + 6) - c);
  };
  std::vector<std::uint8_t> label(s.F);
  for (std::size_t f = 0; f < s.F; ++f) {
    const Vec3 n = s.normal[f];
    // A triangle without area has no direction: it becomes a chart of its own.
    if (!(dot(n, n) > 0)) {
      label[f] = kNoLabel;
      continue;
    }
    // The broad normal's direction where the triangle itself is within 57° of it (stretch < 2),
    // so that relief does not speckle the directions; else its own nearest.
    const std::uint8_t broad = nearest(s.broad[f]);
    label[f] = dot(n, kDirections[broad]) >= kBroadCos ? broad : nearest(n);
  }
  for (int pass = 0; pass < 3; ++pass)
    for (std::size_t f = 0; f < s.F; ++f) {
      std::uint8_t l[3];
      for (int e = 0; e < 3; ++e) l[e] = s.next[3 * f + e] == kNone ? label[f] : label[s.next[3 * f + e] / 3];
      const std::uint8_t other = l[0] == l[1] || l[0] == l[2] ? l[0] : l[1] == l[2] ? l[1] : label[f];
      if (other != label[f] && other != kNoLabel && label[f] != kNoLabel &&
          dot(s.normal[f], kDirections[other]) >= kMergeCos)
        label[f] = other;
    }
  merge_small_pieces(s, label);
  return label;
}

// Whether two boundary segments meet anywhere but at a vertex they share: a sweep along x.
// (Where they share one, pinched_folds() looks.)
bool boundary_crosses(const std::vector<Segment>& boundary) {
  std::vector<std::uint32_t> by_x(boundary.size());
  std::iota(by_x.begin(), by_x.end(), 0u);
  auto lo = [&](std::uint32_t s) { return std::min(boundary[s].a.x, boundary[s].b.x); };
  auto hi = [&](std::uint32_t s) { return std::max(boundary[s].a.x, boundary[s].b.x); };
  std::sort(by_x.begin(), by_x.end(), [&](std::uint32_t a, std::uint32_t b) { return lo(a) < lo(b); });
  for (std::size_t i = 0; i < by_x.size(); ++i) {
    const Segment& s = boundary[by_x[i]];
    for (std::size_t j = i + 1; j < by_x.size() && lo(by_x[j]) <= hi(by_x[i]); ++j) {
      const Segment& t = boundary[by_x[j]];
      if (s.va == t.va || s.va == t.vb || s.vb == t.va || s.vb == t.vb) continue;
      if (segments_meet(s, t)) return true;
    }
  }
  return false;
}

// Each boundary segment's successor: a boundary edge a → b continues with the boundary edge that
// leaves b next around b inside the chart (turning across the chart's own edges), so a vertex
// where the boundary touches itself splits the loops as the surface does. kNone where the walk
// around b does not end (a chart of `chart_size` triangles).
std::vector<std::uint32_t> successors(const Surface& s, const std::vector<std::uint32_t>& chart_of,
                                      const std::vector<Segment>& boundary, std::uint32_t id, std::size_t chart_size) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> by_corner(boundary.size());
  for (std::uint32_t i = 0; i < boundary.size(); ++i) by_corner[i] = {boundary[i].corner, i};
  std::sort(by_corner.begin(), by_corner.end());
  std::vector<std::uint32_t> out(boundary.size(), kNone);
  for (std::uint32_t b = 0; b < boundary.size(); ++b) {
    std::uint32_t t = boundary[b].corner / 3, e = (boundary[b].corner % 3 + 1) % 3;
    for (std::size_t guard = 0; guard <= chart_size; ++guard) {
      const std::uint32_t k = 3 * t + e, across = s.next[k];
      if (across == kNone || chart_of[across / 3] != id) {
        out[b] = std::lower_bound(by_corner.begin(), by_corner.end(), std::make_pair(k, 0u))->second;
        break;
      }
      t = across / 3;
      e = across % 3;
    }
  }
  return out;
}

// The number of counter-clockwise loops of the boundary (holes run clockwise).
int outer_loops(const std::vector<Segment>& boundary, const std::vector<std::uint32_t>& next) {
  std::vector<bool> used(boundary.size(), false);
  int outer = 0;
  for (std::uint32_t first = 0; first < boundary.size(); ++first) {
    if (used[first]) continue;
    double twice_area = 0;
    for (std::uint32_t b = first; b != kNone && !used[b]; b = next[b]) {
      used[b] = true;
      twice_area += boundary[b].a.x * boundary[b].b.y - boundary[b].b.x * boundary[b].a.y;
    }
    if (twice_area > 0) ++outer;
  }
  return outer;
}

// Whether direction p lies strictly inside the counter-clockwise sector from a to b.
bool in_sector(P2 a, P2 b, P2 p) {
  const auto cross2 = [](P2 u, P2 v) { return u.x * v.y - u.y * v.x; };
  if (cross2(a, b) >= 0) return cross2(a, p) > 0 && cross2(p, b) > 0;
  return !(cross2(b, p) >= 0 && cross2(p, a) >= 0);  // a reflex sector: not in the closed b → a
}

// Whether the chart covers some point next to a pinch (a vertex its boundary passes twice) twice:
// there, each pass of the boundary bounds a wedge of the chart, from the edge leaving to the edge
// arriving, and the wedges must be disjoint. The sweep cannot see this, since the segments share
// the vertex.
bool pinched_folds(const std::vector<Segment>& boundary, const std::vector<std::uint32_t>& next) {
  struct Wedge {
    std::uint32_t vertex;
    P2 from, to;  // directions out of the vertex
  };
  std::vector<Wedge> wedges;
  for (std::uint32_t b = 0; b < boundary.size(); ++b) {
    if (next[b] == kNone) continue;
    const Segment &in = boundary[b], &out = boundary[next[b]];
    wedges.push_back({in.vb, {out.b.x - out.a.x, out.b.y - out.a.y}, {in.a.x - in.b.x, in.a.y - in.b.y}});
  }
  std::sort(wedges.begin(), wedges.end(), [](const Wedge& x, const Wedge& y) { return x.vertex < y.vertex; });
  for (std::size_t i = 0; i < wedges.size(); ++i)
    for (std::size_t j = i + 1; j < wedges.size() && wedges[j].vertex == wedges[i].vertex; ++j) {
      const Wedge &u = wedges[i], &w = wedges[j];
      if (in_sector(u.from, u.to, w.from) || in_sector(w.from, w.to, u.from) ||
          (u.from.x * w.from.y == u.from.y * w.from.x && u.from.x * w.from.x + u.from.y * w.from.y > 0))
        return true;
    }
  return false;
}

// Whether the chart `id` (the triangles `tris`, marked in chart_of) projected along `axis`
// covers no point twice (see the header). The first `checked` triangles are known to be
// positively oriented in this projection.
bool unfolded(const Surface& s, const std::vector<std::uint32_t>& chart_of, const std::vector<std::uint32_t>& tris,
              std::uint32_t id, Vec3 axis, std::size_t checked = 0) {
  Vec3 u, v;
  basis(axis, u, v);
  auto at = [&](std::uint32_t i) { return P2{dot(s.mesh.positions[i], u), dot(s.mesh.positions[i], v)}; };
  std::vector<Segment> boundary;
  for (std::size_t i = 0; i < tris.size(); ++i) {
    const std::uint32_t t = tris[i];
    const Triangle& tri = s.mesh.triangles[t];
    if (i >= checked && !(orient(at(tri[0]), at(tri[1]), at(tri[2])) > 0)) return false;
    for (int e = 0; e < 3; ++e) {
      const std::uint32_t k = s.next[3 * t + e];
      if (k != kNone && chart_of[k / 3] == id) continue;
      const std::uint32_t a = tri[e], b = tri[(e + 1) % 3];
      boundary.push_back({at(a), at(b), a, b, 3 * t + static_cast<std::uint32_t>(e)});
    }
  }
  if (boundary_crosses(boundary)) return false;
  const std::vector<std::uint32_t> next = successors(s, chart_of, boundary, id, tris.size());
  return outer_loops(boundary, next) == 1 && !pinched_folds(boundary, next);
}

// Breadth first from the seed over edges to neighbours within kMinCos of its normal, up to
// `limit` triangles, each marked `id` in chart_of.
std::vector<std::uint32_t> grow(const Surface& s, std::vector<std::uint32_t>& chart_of, std::uint32_t seed,
                                std::uint32_t id, std::size_t limit) {
  std::vector<std::uint32_t> tris{seed};
  chart_of[seed] = id;
  const Vec3 axis = s.normal[seed];
  for (std::size_t head = 0; head < tris.size() && tris.size() < limit; ++head) {
    const std::uint32_t t = tris[head];
    for (int e = 0; e < 3 && tris.size() < limit; ++e) {
      const std::uint32_t k = s.next[3 * t + e];
      if (k == kNone) continue;
      const std::uint32_t n = k / 3;
      if (chart_of[n] != kNone || dot(s.normal[n], axis) < kMinCos) continue;
      chart_of[n] = id;
      tris.push_back(n);
    }
  }
  return tris;
}

// Each connected piece of one direction a chart, where it does not fold over (on a rounded rock
// six pillow-shaped charts that fill their rectangles well). The triangles of the pieces that
// fold are grown again from seeds, at half the size until they pass; one triangle always does.
Charts grow_charts(const Surface& s) {
  const std::vector<std::uint8_t> label = direction_labels(s);
  Charts charts;
  charts.of.assign(s.F, kNone);
  for (std::uint32_t seed = 0; seed < s.F; ++seed) {
    if (charts.of[seed] != kNone || label[seed] == kNoLabel) continue;
    const auto id = static_cast<std::uint32_t>(charts.members.size());
    std::vector<std::uint32_t> tris;
    flood(s, seed, label, charts.of, id, tris);
    if (unfolded(s, charts.of, tris, id, kDirections[label[seed]])) {
      charts.members.push_back(std::move(tris));
      charts.axis.push_back(kDirections[label[seed]]);
    } else {
      for (std::uint32_t t : tris) charts.of[t] = kRegrow;
    }
  }
  for (std::uint32_t& c : charts.of)
    if (c == kRegrow) c = kNone;
  for (std::uint32_t seed = 0; seed < s.F; ++seed) {
    if (charts.of[seed] != kNone) continue;
    std::size_t limit = s.F;
    for (;;) {
      const auto id = static_cast<std::uint32_t>(charts.members.size());
      std::vector<std::uint32_t> tris = grow(s, charts.of, seed, id, limit);
      if (tris.size() == 1 || unfolded(s, charts.of, tris, id, s.normal[seed])) {
        charts.members.push_back(std::move(tris));
        charts.axis.push_back(s.normal[seed]);
        break;
      }
      for (std::uint32_t t : tris) charts.of[t] = kNone;
      limit = tris.size() / 2;
    }
  }
  return charts;
}

// The charts that chart c shares edges with, most shared first, at most two (each try of a merge
// checks a whole chart).
std::vector<std::uint32_t> chief_neighbours(const Surface& s, const Charts& charts, std::uint32_t c) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> shared;  // (chart, edges)
  for (std::uint32_t t : charts.members[c])
    for (int e = 0; e < 3; ++e) {
      const std::uint32_t k = s.next[3 * t + e];
      if (k == kNone || charts.of[k / 3] == c) continue;
      const std::uint32_t d = charts.of[k / 3];
      auto it = std::find_if(shared.begin(), shared.end(), [&](const auto& x) { return x.first == d; });
      if (it == shared.end())
        shared.push_back({d, 1});
      else
        ++it->second;
    }
  std::stable_sort(shared.begin(), shared.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
  std::vector<std::uint32_t> out;
  for (std::size_t i = 0; i < shared.size() && i < 2; ++i) out.push_back(shared[i].first);
  return out;
}

// The charts without the emptied ones, renumbered in order.
Charts without_empty(Charts charts) {
  std::vector<std::uint32_t> id(charts.members.size(), kNone);
  std::size_t kept = 0;
  for (std::size_t c = 0; c < charts.members.size(); ++c) {
    if (charts.members[c].empty()) continue;
    id[c] = static_cast<std::uint32_t>(kept);
    if (kept != c) {  // moving a vector onto itself would empty it
      charts.members[kept] = std::move(charts.members[c]);
      charts.axis[kept] = charts.axis[c];
    }
    ++kept;
  }
  charts.members.resize(kept);
  charts.axis.resize(kept);
  for (std::uint32_t& c : charts.of) c = id[c];
  return charts;
}

// Charts of fewer than kTinyChart triangles (what is left between caps on a very rough rock)
// join the neighbouring chart they share most edges with, if all their triangles lie within
// 60° of its direction and the union still passes the fold-over check. Each tiny chart would
// otherwise cost a padded rectangle of its own.
Charts merge_tiny_charts(const Surface& s, Charts charts) {
  for (std::uint32_t c = 0; c < charts.members.size(); ++c) {
    std::vector<std::uint32_t>& tiny = charts.members[c];
    if (tiny.empty() || tiny.size() >= kTinyChart) continue;
    for (const std::uint32_t d : chief_neighbours(s, charts, c)) {
      bool within = true;
      for (std::uint32_t t : tiny) within = within && dot(s.normal[t], charts.axis[d]) >= kMergeCos;
      if (!within) continue;
      std::vector<std::uint32_t> joined = charts.members[d];
      joined.insert(joined.end(), tiny.begin(), tiny.end());
      for (std::uint32_t t : tiny) charts.of[t] = d;
      if (unfolded(s, charts.of, joined, d, charts.axis[d], charts.members[d].size())) {
        charts.members[d] = std::move(joined);
        tiny.clear();
        break;
      }
      for (std::uint32_t t : tiny) charts.of[t] = c;
    }
  }
  return without_empty(std::move(charts));
}

Charts segment(const Surface& s) { return merge_tiny_charts(s, grow_charts(s)); }

// ---- Stage 2, frame: each chart turned to its smallest bounding rectangle.

// A chart's frame: the projection direction's plane turned to the chart's smallest bounding
// rectangle, the longer side along u, and the chart's extent in it.
struct Frame {
  Vec3 u_axis, up_axis;
  double min_u, max_u, min_v, max_v;
  double side_u() const { return max_u - min_u; }
  double side_v() const { return max_v - min_v; }
  double area() const { return side_u() * side_v(); }
};

// A quarter turn of a chart about its normal: its u and v extents trade places (exactly: the
// new v is the old u negated, and a negated dot product is the dot product of a negated axis).
void quarter_turn(Frame& f) {
  const Vec3 turned = f.up_axis;
  f.up_axis = f.u_axis * -1.0;
  f.u_axis = turned;
  const double min_u = f.min_u, max_u = f.max_u;
  f.min_u = f.min_v;
  f.max_u = f.max_v;
  f.min_v = -max_u;
  f.max_v = -min_u;
}

// The chart's boundary vertices. Its extreme points in its plane are among them: an interior
// vertex is surrounded by its triangles, which do not fold over.
//
// Sorted by their place in the plane of basis(axis) (x, then y, without repeats), so that the
// points of any subset, in order, are ready for convex_hull.
std::vector<std::uint32_t> rim_of(const Surface& s, const Charts& charts, std::size_t c) {
  Vec3 u, v;
  basis(charts.axis[c], u, v);
  std::vector<std::pair<P2, std::uint32_t>> at;
  for (std::uint32_t t : charts.members[c])
    for (int e = 0; e < 3; ++e) {
      const std::uint32_t k = s.next[3 * t + e];
      if (k != kNone && charts.of[k / 3] == c) continue;
      const std::uint32_t i = s.mesh.triangles[t][e];
      at.push_back({{dot(s.mesh.positions[i], u), dot(s.mesh.positions[i], v)}, i});
    }
  std::sort(at.begin(), at.end(), [](const auto& a, const auto& b) {
    return a.first.x != b.first.x ? a.first.x < b.first.x : a.first.y < b.first.y;
  });
  at.erase(std::unique(at.begin(), at.end(),
                       [](const auto& a, const auto& b) { return a.first.x == b.first.x && a.first.y == b.first.y; }),
           at.end());
  std::vector<std::uint32_t> rim(at.size());
  for (std::size_t i = 0; i < at.size(); ++i) rim[i] = at[i].second;
  return rim;
}

// The direction of the smallest rectangle around a convex polygon (counter-clockwise): for each
// hull edge, the farthest points along it, against it and across it, by three calipers that only
// ever move forward around the hull (its edge's own corners lie lowest across it).
std::array<double, 2> smallest_rectangle_direction(const std::vector<P2>& hull) {
  const std::size_t n = hull.size();
  double ex = 1, ey = 0, best = INFINITY;
  std::size_t ahead = 1, across = 1, behind = 1;  // counters, taken modulo n
  for (std::size_t h = 0; h < n; ++h) {
    const P2 a = hull[h], b = hull[(h + 1) % n];
    const double dx = b.x - a.x, dy = b.y - a.y, l = std::sqrt(dx * dx + dy * dy);
    if (!(l > 0)) continue;
    const double cx = dx / l, cy = dy / l;
    auto along = [&](std::size_t k) { return hull[k % n].x * cx + hull[k % n].y * cy; };
    auto up = [&](std::size_t k) { return hull[k % n].y * cx - hull[k % n].x * cy; };
    ahead = std::max(ahead, h + 1);
    while (ahead < h + n && along(ahead + 1) >= along(ahead)) ++ahead;
    across = std::max(across, ahead);
    while (across < h + n && up(across + 1) >= up(across)) ++across;
    behind = std::max(behind, across);
    while (behind < h + n && along(behind + 1) <= along(behind)) ++behind;
    const double area = (along(ahead) - along(behind)) * (up(across) - up(h));
    if (area < best) {
      best = area;
      ex = cx;
      ey = cy;
    }
  }
  return {ex, ey};
}

// The frame of a chart projected along `axis` whose boundary vertices are `rim` (in rim_of's
// order, or a subset of it): their convex hull's edges hold the direction of the smallest
// bounding rectangle (rotating calipers).
Frame frame_of(const Surface& s, Vec3 axis, const std::vector<std::uint32_t>& rim) {
  Vec3 u, v;
  basis(axis, u, v);
  std::vector<P2> points(rim.size());
  for (std::size_t i = 0; i < rim.size(); ++i) {
    const Vec3 q = s.mesh.positions[rim[i]];
    points[i] = {dot(q, u), dot(q, v)};
  }
  const auto [ex, ey] = smallest_rectangle_direction(convex_hull(points));
  Frame f;
  f.u_axis = normalize(u * ex + v * ey);
  f.up_axis = cross(axis, f.u_axis);
  f.min_u = f.min_v = INFINITY;
  f.max_u = f.max_v = -INFINITY;
  for (std::uint32_t i : rim) {
    const double x = dot(s.mesh.positions[i], f.u_axis), y = dot(s.mesh.positions[i], f.up_axis);
    f.min_u = std::min(f.min_u, x);
    f.max_u = std::max(f.max_u, x);
    f.min_v = std::min(f.min_v, y);
    f.max_v = std::max(f.max_v, y);
  }
  if (f.side_v() > f.side_u()) quarter_turn(f);  // lying down: the longer side along u
  return f;
}

// Charts with each one's boundary vertices and frame.
struct FramedCharts {
  Charts charts;
  std::vector<std::vector<std::uint32_t>> rims;
  std::vector<Frame> frames;
  void frame(const Surface& s, std::size_t c) {
    rims[c] = rim_of(s, charts, c);
    frames[c] = frame_of(s, charts.axis[c], rims[c]);
  }
};

FramedCharts frame_charts(const Surface& s, Charts charts) {
  FramedCharts out{std::move(charts), {}, {}};
  out.rims.resize(out.charts.members.size());
  out.frames.resize(out.charts.members.size());
  for (std::size_t c = 0; c < out.frames.size(); ++c) out.frame(s, c);
  return out;
}

// ---- Cuts: a chart in two, across its length or width. A part of a chart that does not fold
// over does not either, and keeps its direction, stretch and density; it only costs a seam.

struct Cut {
  bool along_v;
  double fraction;
};
// Across the length or the width, at the middle, a third or a quarter.
constexpr Cut kCuts[] = {{false, 0.5}, {true, 0.5}, {false, 1.0 / 3}, {true, 1.0 / 3}, {false, 0.25}};

// Where a cut of a chart with frame f falls along `axis`, times three: a triangle's side is
// that of the sum of its corners (three times its centre).
double cut_position(const Frame& f, Cut cut, Vec3& axis) {
  axis = cut.along_v ? f.up_axis : f.u_axis;
  const double lo = cut.along_v ? f.min_v : f.min_u, hi = cut.along_v ? f.max_v : f.max_u;
  return 3 * (lo + cut.fraction * (hi - lo));
}

// The frames of the two sides of a cut of chart c, estimated from its boundary vertices on each
// side (the cut's own ends are within an edge of them): what a trial packs, at a cost of the
// boundary rather than the chart. False when a side has none.
bool cut_frames(const Surface& s, const FramedCharts& framed, std::uint32_t c, Cut cut, Frame& after, Frame& before) {
  Vec3 axis;
  const double at = cut_position(framed.frames[c], cut, axis) / 3;  // a vertex against the cut itself
  std::vector<std::uint32_t> sides[2];
  for (std::uint32_t i : framed.rims[c]) sides[dot(s.mesh.positions[i], axis) < at].push_back(i);
  if (sides[0].empty() || sides[1].empty()) return false;
  after = frame_of(s, framed.charts.axis[c], sides[0]);
  before = frame_of(s, framed.charts.axis[c], sides[1]);
  return true;
}

// Chart c cut in two: the triangles whose centre lies before the cut become a new chart, the
// last one, and both sides are framed again. Nullopt when a side would be empty.
std::optional<FramedCharts> cut_chart(const Surface& s, const FramedCharts& framed, std::uint32_t c, Cut cut) {
  Vec3 axis;
  const double at = cut_position(framed.frames[c], cut, axis);
  std::vector<std::uint32_t> before, after;
  for (std::uint32_t t : framed.charts.members[c]) {
    const Triangle& tri = s.mesh.triangles[t];
    const Vec3 p[3] = {s.mesh.positions[tri[0]], s.mesh.positions[tri[1]], s.mesh.positions[tri[2]]};
    (dot(p[0] + p[1] + p[2], axis) < at ? before : after).push_back(t);
  }
  if (before.empty() || after.empty()) return std::nullopt;
  FramedCharts out = framed;
  Charts& charts = out.charts;
  const auto id = static_cast<std::uint32_t>(charts.members.size());
  for (std::uint32_t t : before) charts.of[t] = id;
  charts.members[c] = std::move(after);
  charts.members.push_back(std::move(before));
  charts.axis.push_back(charts.axis[c]);
  out.rims.emplace_back();
  out.frames.emplace_back();
  out.frame(s, c);
  out.frame(s, id);
  return out;
}

// ---- Stage 3, pack: one common density, the largest at which the skyline packs every chart.

// The densest layout found: its texels per metre, the padding per side and the order the
// skyline placed the charts in.
struct Layout {
  double density = 0;
  int pad = kPad;
  std::vector<std::uint32_t> order;
};

// Each chart's padded rectangle at density k, in `order`, skyline-packed into the square less
// its border (which keeps pad beside each chart's own).
bool skyline_at(const std::vector<Frame>& frames, const std::vector<std::uint32_t>& order, double k, int pad, int size,
                std::vector<Placement>* placed) {
  std::vector<std::array<int, 2>> rects(order.size());
  for (std::size_t r = 0; r < order.size(); ++r)
    rects[r] = {static_cast<int>(std::ceil(frames[order[r]].side_u() * k)) + 2 * pad,
                static_cast<int>(std::ceil(frames[order[r]].side_v() * k)) + 2 * pad};
  return skyline_pack(rects, size - 2 * pad, size - 2 * pad, placed);
}

// The packing order of try `rule`: three sorted orders (longer side, shorter side, area: each
// first), then random neighbour swaps of the best so far (from `shuffle`, a fixed stream).
void packing_order(const std::vector<Frame>& frames, int rule, const Layout& best, Rng& shuffle,
                   std::vector<std::uint32_t>& order) {
  const std::size_t C = frames.size();
  if (rule >= 3) {
    order = best.order;
    for (int swaps = 0; swaps < 2 && C > 1; ++swaps) {
      const std::uint32_t i = shuffle.below(static_cast<std::uint32_t>(C - 1));
      std::swap(order[i], order[i + 1]);
    }
    return;
  }
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    if (rule == 0) return frames[a].side_u() > frames[b].side_u();
    if (rule == 1) return frames[a].side_v() > frames[b].side_v();
    return frames[a].area() > frames[b].area();
  });
}

// The three sorted orders, then `shuffles` swaps of the best so far (the same rock packs the same
// way everywhere); for each the largest density that packs, by bisection.
//
// A trial passes the density to beat as `floor` and fewer bisection `steps`: it only ranks
// cuts, and an order that does not pack at the floor is dropped after one try. Its result
// is density 0 when nothing beats the floor.
Layout densest_layout(const std::vector<Frame>& frames, int size, int shuffles, double floor = 0, int steps = 14) {
  // At most the density where the bare rectangles would fill the square.
  double area = 0;
  for (const Frame& f : frames) area += f.area();
  std::vector<std::uint32_t> order(frames.size());
  Layout best;
  best.density = floor;
  Rng shuffle(0x7061636bull /* "pack" */);
  // The padding is kPad texels on each side of every chart; only when so many charts do not fit
  // even at a vanishing density (thousands of them on a very rough rock at 256²) does it shrink,
  // to what fits, and stats.padding_texels says so.
  for (int pad = kPad;; --pad) {
    for (int rule = 0; rule < 3 + shuffles; ++rule) {
      packing_order(frames, rule, best, shuffle, order);
      double a = best.density, b = area > 0 ? size / std::sqrt(area) : 1;
      if (a == 0) a = b * 1e-6;  // the least density tried: below it every chart is a point
      if (!skyline_at(frames, order, a, pad, size, nullptr)) continue;
      for (int i = 0; i < steps; ++i) {  // 14: to 1/16384 of the bound, a fraction of a texel
        const double mid = 0.5 * (a + b);
        (skyline_at(frames, order, mid, pad, size, nullptr) ? a : b) = mid;
      }
      if (a > best.density || best.order.empty()) best = {a, pad, order};
    }
    if (!best.order.empty() || pad == 0 || floor > 0) break;
  }
  if (floor > 0 && best.order.empty()) return {};
  if (best.order.empty()) best = {0, 0, order};  // nothing fits even unpadded: all UVs collapse
  return best;
}

// The cut of one of the kSplitCandidates largest charts that packs densest in a trial (over
// estimated frames), or nullopt when none can be cut.
std::optional<std::pair<std::uint32_t, Cut>> densest_cut(const Surface& s, const FramedCharts& framed, int size,
                                                         double best_density) {
  const std::vector<Frame>& frames = framed.frames;
  // The largest rectangles are the candidates: cutting a small one frees little.
  std::vector<std::uint32_t> by_area(frames.size());
  std::iota(by_area.begin(), by_area.end(), 0u);
  std::stable_sort(by_area.begin(), by_area.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return frames[a].area() > frames[b].area(); });
  std::optional<std::pair<std::uint32_t, Cut>> chosen;
  double densest = 0;
  for (std::size_t i = 0; i < by_area.size() && i < kSplitCandidates; ++i) {
    const std::uint32_t c = by_area[i];
    if (framed.charts.members[c].size() < 2 * kTinyChart) continue;
    for (const Cut cut : kCuts) {
      std::vector<Frame> trial = frames;
      trial.emplace_back();
      if (!cut_frames(s, framed, c, cut, trial[c], trial.back())) continue;
      const double density = densest_layout(trial, size, 0, std::max(densest, kTrialFloor * best_density), 8).density;
      if (density > densest) {
        densest = density;
        chosen = {c, cut};
      }
    }
  }
  return chosen;
}

// Six pillow-shaped charts of similar size (a rounded rock) leave a third of any square empty,
// however they are ordered: so charts are cut in two, one cut at a time, up to kMaxSplits
// times. Greedy, with look-ahead: each step makes the cut that packs densest, even when that is
// no denser yet (two cuts of six squares can gain where one cannot); the densest state seen is
// kept where it gains at least kSplitGain.
FramedCharts cut_for_density(const Surface& s, FramedCharts framed, int size) {
  const Layout first = densest_layout(framed.frames, size, 0);
  double best = first.density;
  const bool padded = first.pad == kPad;
  FramedCharts kept = framed;
  for (int split = 0; split < kMaxSplits && padded; ++split) {
    const auto chosen = densest_cut(s, framed, size, best);
    if (!chosen) break;
    auto cut = cut_chart(s, framed, chosen->first, chosen->second);
    if (!cut) break;
    framed = std::move(*cut);
    // The trial packed estimated frames; the chart's own may pack a little differently.
    const double density = densest_layout(framed.frames, size, 0).density;
    if (density > best * (1 + kSplitGain)) {
      best = density;
      kept = framed;
    }
  }
  return kept;
}

// The atlas: each chart's rectangle where the layout put it, and every corner's UV in it.
UvAtlas place(const Surface& s, const FramedCharts& framed, const Layout& layout, int size) {
  const Charts& charts = framed.charts;
  std::vector<Frame> frames = framed.frames;
  UvAtlas atlas;
  atlas.texture_size = size;
  atlas.chart = charts.of;
  atlas.corner_uv.resize(3 * s.F);
  const std::size_t C = charts.members.size();
  atlas.charts.resize(C);
  const int pad = layout.pad;
  const double k = layout.density;
  std::vector<Placement> placed;
  skyline_at(frames, layout.order, k, pad, size, &placed);
  for (std::size_t r = 0; r < C; ++r) {
    const std::uint32_t c = layout.order[r];
    Frame& f = frames[c];
    const int w = static_cast<int>(std::ceil(f.side_u() * k)) + 2 * pad,
              h = static_cast<int>(std::ceil(f.side_v() * k)) + 2 * pad;
    if (placed[r].turned) quarter_turn(f);
    UvChart& chart = atlas.charts[c];
    chart.normal = charts.axis[c];
    chart.triangles = static_cast<std::uint32_t>(charts.members[c].size());
    chart.u_axis = f.u_axis;
    chart.up_axis = f.up_axis;
    chart.texels = {pad + placed[r].x, pad + placed[r].y, placed[r].turned ? h : w, placed[r].turned ? w : h};
  }
  const double inv = 1.0 / size;
  for (std::size_t c = 0; c < C; ++c) {
    const UvChart& chart = atlas.charts[c];
    const Frame& f = frames[c];
    for (std::uint32_t t : charts.members[c])
      for (int i = 0; i < 3; ++i) {
        const Vec3 p = s.mesh.positions[s.mesh.triangles[t][i]];
        const double u = chart.texels[0] + pad + (dot(p, f.u_axis) - f.min_u) * k;
        const double v = chart.texels[1] + pad + (f.max_v - dot(p, f.up_axis)) * k;
        atlas.corner_uv[3 * t + i] = {static_cast<float>(u * inv), static_cast<float>(v * inv)};
      }
  }
  atlas.texels_per_metre = k;
  atlas.padding_texels = 2 * pad;
  return atlas;
}

}  // namespace

// segment → frame → (cut) → pack.
UvAtlas make_uv_atlas(const Mesh& mesh, int texture_size) {
  const Surface surface(mesh);
  const FramedCharts framed = cut_for_density(surface, frame_charts(surface, segment(surface)), texture_size);
  return place(surface, framed, densest_layout(framed.frames, texture_size, kShuffles), texture_size);
}

UvAtlas refine_atlas(const UvAtlas& coarse, int steps) {
  UvAtlas out = coarse;
  const std::size_t per = std::size_t{1} << (2 * steps);
  const std::size_t F = coarse.chart.size() * per;
  out.chart.resize(F);
  out.corner_uv.resize(3 * F);
  for (UvChart& c : out.charts) c.triangles *= static_cast<std::uint32_t>(per);
  using Weights = std::array<double, 3>;  // barycentric, over the ancestor's corners
  const auto half = [](const Weights& a, const Weights& b) {
    return Weights{0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.5 * (a[2] + b[2])};
  };
  for (std::size_t f = 0; f < F; ++f) {
    const std::size_t ancestor = f / per;
    std::array<Weights, 3> w = {Weights{1, 0, 0}, Weights{0, 1, 0}, Weights{0, 0, 1}};
    for (int level = steps - 1; level >= 0; --level) {  // the child digits, the first split first
      const std::size_t child = (f >> (2 * level)) & 3;
      const Weights m0 = half(w[0], w[1]), m1 = half(w[1], w[2]), m2 = half(w[2], w[0]);
      if (child == 0)
        w = {w[0], m0, m2};
      else if (child == 1)
        w = {m0, w[1], m1};
      else if (child == 2)
        w = {m2, m1, w[2]};
      else
        w = {m0, m1, m2};
    }
    out.chart[f] = coarse.chart[ancestor];
    for (int i = 0; i < 3; ++i) {
      // Dyadic weights are exact, and a vertex on a coarse edge has the same two products in
      // either of its coarse triangles: the same UV wherever it is shared within a chart.
      double u = 0, v = 0;
      for (int k = 0; k < 3; ++k) {
        u += w[i][k] * coarse.corner_uv[3 * ancestor + k][0];
        v += w[i][k] * coarse.corner_uv[3 * ancestor + k][1];
      }
      out.corner_uv[3 * f + i] = {static_cast<float>(u), static_cast<float>(v)};
    }
  }
  return out;
}

AtlasStats atlas_stats(const Mesh& mesh, const UvAtlas& atlas) {
  AtlasStats s;
  s.charts = atlas.charts.size();
  const std::size_t F = mesh.triangles.size();
  struct Sample {
    double ratio, area;
  };
  std::vector<Sample> samples(F);
  double uv_total = 0, area_total = 0;
  for (std::size_t f = 0; f < F; ++f) {
    const Triangle& t = mesh.triangles[f];
    const Vec3 e1 = mesh.positions[t[1]] - mesh.positions[t[0]], e2 = mesh.positions[t[2]] - mesh.positions[t[0]];
    const auto& a = atlas.corner_uv[3 * f];
    const auto& b = atlas.corner_uv[3 * f + 1];
    const auto& c = atlas.corner_uv[3 * f + 2];
    const double du1 = double(b[0]) - a[0], dv1 = double(b[1]) - a[1], du2 = double(c[0]) - a[0],
                 dv2 = double(c[1]) - a[1];
    const double uv_area = 0.5 * std::abs(du1 * dv2 - du2 * dv1);
    const double area = 0.5 * length(cross(e1, e2));
    uv_total += uv_area;
    area_total += area;
    samples[f] = {area > 0 ? uv_area / area : 0, area};
    // The map from the triangle's plane (orthonormal x along e1) to UV, and its singular values.
    if (area <= 0 || uv_area <= 0) continue;
    const double l1 = length(e1);
    const double x2 = dot(e2, e1) / l1, y2 = 2 * area / l1;
    // J · (l1, 0) = (du1, dv1), J · (x2, y2) = (du2, dv2).
    const double j11 = du1 / l1, j21 = dv1 / l1;
    const double j12 = (du2 - j11 * x2) / y2, j22 = (dv2 - j21 * x2) / y2;
    const double p = j11 * j11 + j21 * j21, q = j11 * j12 + j21 * j22, r = j12 * j12 + j22 * j22;
    const double mean = 0.5 * (p + r), dev = std::sqrt(0.25 * (p - r) * (p - r) + q * q);
    const double big = mean + dev, small = mean - dev;
    if (small > 0) s.max_stretch = std::max(s.max_stretch, std::sqrt(big / small));
  }
  s.utilisation = uv_total;
  if (area_total <= 0) return s;
  const double mean = uv_total / area_total;
  double within = 0;
  for (const Sample& x : samples)
    if (x.ratio >= 0.5 * mean && x.ratio <= 2 * mean) within += x.area;
  s.density_within = within / area_total;
  // The middle 95 % of the triangles (by count: two selections instead of a sort).
  auto by_ratio = [](const Sample& a, const Sample& b) { return a.ratio < b.ratio; };
  const std::size_t first = F / 40, last = F - 1 - F / 40;
  std::nth_element(samples.begin(), samples.begin() + static_cast<std::ptrdiff_t>(last), samples.end(), by_ratio);
  const double high = samples[last].ratio;
  std::nth_element(samples.begin(), samples.begin() + static_cast<std::ptrdiff_t>(first),
                   samples.begin() + static_cast<std::ptrdiff_t>(last), by_ratio);
  const double low = samples[first].ratio;
  s.density_spread = low > 0 ? high / low : 0;
  return s;
}

}  // namespace rock
