// Convex hull and oriented box colliders (rock/collider.hpp).
#include "rock/collider.hpp"

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <optional>

#include "rock/shape.hpp"

namespace rock {
namespace {

double signed_volume(const Mesh& m) {
  double v = 0;
  for (const Triangle& t : m.triangles) v += dot(m.positions[t[0]], cross(m.positions[t[1]], m.positions[t[2]])) / 6;
  return v;
}

// The convex hull of `points` as outward triangles over its own vertices (Qhull, triangulated
// output "Qt"; no joggle, so the result depends only on the input). Nothing for a degenerate set.
// With `source`, source[v] is the index in `points` of the hull's vertex v.
std::optional<Mesh> qhull(const std::vector<Vec3>& points, std::vector<std::uint32_t>* source = nullptr) {
  if (points.size() < 4) return std::nullopt;
  std::vector<coordT> coords;
  coords.reserve(3 * points.size());
  for (const Vec3& p : points) coords.insert(coords.end(), {p.x, p.y, p.z});
  // Qhull reports its errors to a stream; the core prints nothing, so they go to memory.
  char* log = nullptr;
  std::size_t log_size = 0;
  FILE* errors = open_memstream(&log, &log_size);
  qhT state;
  qhT* qh = &state;
  qh_zero(qh, errors);
  char command[] = "qhull Qt";
  const int failed =
      qh_new_qhull(qh, 3, static_cast<int>(points.size()), coords.data(), False, command, nullptr, errors);
  std::optional<Mesh> hull;
  if (!failed) {
    Mesh m;
    std::vector<std::uint32_t> index(points.size(), UINT32_MAX);
    facetT* facet;
    vertexT *vertex, **vertexp;
    FORALLfacets {
      Triangle t{};
      int corner = 0;
      FOREACHvertex_(facet->vertices) {
        const int id = qh_pointid(qh, vertex->point);
        std::uint32_t& at = index[static_cast<std::size_t>(id)];
        if (at == UINT32_MAX) {
          at = static_cast<std::uint32_t>(m.positions.size());
          m.positions.push_back(points[static_cast<std::size_t>(id)]);
          if (source) source->push_back(static_cast<std::uint32_t>(id));
        }
        if (corner < 3) t[corner++] = at;
      }
      if (corner != 3) continue;
      const Vec3 normal{facet->normal[0], facet->normal[1], facet->normal[2]};
      const Vec3 a = m.positions[t[0]];
      if (dot(cross(m.positions[t[1]] - a, m.positions[t[2]] - a), normal) < 0) std::swap(t[1], t[2]);
      m.triangles.push_back(t);
    }
    if (m.triangles.size() >= 4) hull = std::move(m);
  }
  qh_freeqhull(qh, !qh_ALL);
  int still_long = 0, total_long = 0;
  qh_memfreeshort(qh, &still_long, &total_long);
  std::fclose(errors);
  std::free(log);
  return hull;
}

// The points bucketed in a coarse grid, each cell with its support in the 26 directions of a
// cube's faces, edges and corners (a 26-DOP), so that the support of a direction (the largest
// dot(d, p) over the points) skips every cell that cannot hold it. d lies in the cone of one face,
// one edge and one corner direction, d = a·F + b·E + c·C with a, b, c ≥ 0, so no point of a cell
// has a dot above a·S(F) + b·S(E) + c·S(C): three numbers per cell, and much tighter than a box
// (which is the same bound from the 6 face directions). On a rock's surface a query reads those
// bounds and a few cells instead of every vertex. The answer does not depend on the grid: it is
// the largest dot, the lowest index among equals. Bounds and scans run two lanes at a time in GCC
// vector types (SSE2 on x86-64, NEON on Arm), each lane the same sum as dot() term by term, so
// the same bits as a scalar loop.
class SupportIndex {
 public:
  explicit SupportIndex(const std::vector<Vec3>& points) : points_(points) {
    Vec3 lo = points[0], hi = points[0];
    for (const Vec3& p : points) {
      lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
      hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
    }
    const Vec3 size = hi - lo;
    // Never zero: a flat set of points still has a direction across it.
    const double floor = 1e-9 * (size.x + size.y + size.z) + 1e-300;
    extent_ = {std::max(size.x, floor), std::max(size.y, floor), std::max(size.z, floor)};
    // Each point's cell, once (a multiply, not a division: any bucketing gives the same answers).
    const Vec3 scale = {kGrid / extent_.x, kGrid / extent_.y, kGrid / extent_.z};
    auto axis = [](double v, double l, double s) { return std::clamp(static_cast<int>((v - l) * s), 0, kGrid - 1); };
    std::vector<std::uint16_t> cell(points.size());
    for (std::size_t i = 0; i < points.size(); ++i)
      cell[i] = static_cast<std::uint16_t>(
          (axis(points[i].z, lo.z, scale.z) * kGrid + axis(points[i].y, lo.y, scale.y)) * kGrid +
          axis(points[i].x, lo.x, scale.x));
    // Counting sort by cell: each cell's points in index order, contiguous.
    std::vector<std::uint32_t> start(kGrid * kGrid * kGrid + 1, 0);
    for (std::uint16_t c : cell) ++start[c + 1];
    for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
    order_.resize(points.size());
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::uint32_t i = 0; i < points.size(); ++i) order_[fill[cell[i]]++] = i;
    // The points themselves in that order, coordinate by coordinate: a cell's scan reads three
    // runs of memory instead of gathering through order_.
    px_.resize(points.size());
    py_.resize(points.size());
    pz_.resize(points.size());
    for (std::size_t k = 0; k < points.size(); ++k) {
      px_[k] = points[order_[k]].x;
      py_[k] = points[order_[k]].y;
      pz_[k] = points[order_[k]].z;
    }
    // Rounding in the dot products cannot hide a point behind its cell's bound.
    double magnitude = 0;
    for (const Vec3& p : points) magnitude = std::max(magnitude, std::abs(p.x) + std::abs(p.y) + std::abs(p.z));
    const double slack = 1e-12 * magnitude + 1e-300;
    for (std::size_t c = 0; c + 1 < start.size(); ++c) {
      if (start[c] == start[c + 1]) continue;
      double most[26];
      // The 13 forms in three passes over the cell, each a few pairs of lanes that stay in
      // registers: the axes, then the sums and differences of two, then of three coordinates.
      extremes<3>(start[c], start[c + 1], most, [](Pair x, Pair y, Pair z, Pair* f) { f[0] = x, f[1] = y, f[2] = z; });
      extremes<6>(start[c], start[c + 1], most + 6, [](Pair x, Pair y, Pair z, Pair* f) {
        f[0] = x + y, f[1] = x - y, f[2] = y + z, f[3] = y - z, f[4] = x + z, f[5] = x - z;
      });
      extremes<4>(start[c], start[c + 1], most + 18, [](Pair x, Pair y, Pair z, Pair* f) {
        f[0] = x + y + z, f[1] = x + y - z, f[2] = x - y + z, f[3] = x - y - z;
      });
      for (int i = 0; i < 26; ++i) dop_[i].push_back(most[i] + slack);
      begin_.push_back(start[c]);
      end_.push_back(start[c + 1]);
    }
    // An even number of cells for the pairs of lanes; the padding cell is empty.
    if (begin_.size() % 2 != 0) {
      for (std::vector<double>& v : dop_) v.push_back(0);
      begin_.push_back(0);
      end_.push_back(0);
    }
    bound_.resize(begin_.size());
  }

  // The size of the points' bounding box along x, y and z (each above zero).
  Vec3 extent() const { return extent_; }

  // The point with the largest dot(d, p) (the lowest index among equals) and that dot; d unit.
  // `hint`, a point near the answer, starts the bar that a cell's bound must reach.
  std::pair<std::uint32_t, double> support(const Vec3& d, std::uint32_t hint) {
    return support_above(d, hint, dot(d, points_[hint]));
  }

  // The largest dot(d, p) where it is above `bar`, else `bar` (and no point is read for a cell
  // whose bound stays below it): all a containment test needs to know.
  double largest_above(const Vec3& d, double bar) { return support_above(d, UINT32_MAX, bar).second; }

 private:
  // support() from a bar: the best point and its dot among those at or above `bar`, else
  // (`best`, `bar`).
  std::pair<std::uint32_t, double> support_above(const Vec3& d, std::uint32_t best, double best_dot) {
    const Cone cone = cone_of(d);
    const std::vector<double>&sf = dop_[cone.face], &se = dop_[cone.edge], &sc = dop_[cone.corner];
    const Pair ca = {cone.a, cone.a}, cb = {cone.b, cone.b}, cc = {cone.c, cone.c};  // all ≥ 0
    for (std::size_t i = 0; i < bound_.size(); i += 2) {
      const Pair bound = ca * load(sf, i) + cb * load(se, i) + cc * load(sc, i);
      std::memcpy(&bound_[i], &bound, sizeof bound);
    }
    for (std::size_t c = 0; c < bound_.size(); ++c) {
      if (bound_[c] < best_dot || begin_[c] == end_[c]) continue;
      // The cell's largest dot first, without a branch per point; only a cell that reaches the
      // bar is read again for the point that gives it.
      const double top = largest_dot(d, begin_[c], end_[c]);
      if (top < best_dot) continue;
      for (std::uint32_t k = begin_[c]; k < end_[c]; ++k)
        if (dot_at(d, k) == top && (top > best_dot || order_[k] < best)) {
          best = order_[k];
          best_dot = top;
        }
    }
    return {best, best_dot};
  }

  using Pair = double __attribute__((vector_size(16)));
  static Pair load(const std::vector<double>& v, std::size_t at) {
    Pair p;
    std::memcpy(&p, &v[at], sizeof p);
    return p;
  }

  // For each of N forms of a point (`forms(x, y, z, out)`), its largest value and its largest
  // negated value over the points [begin, end), into most[2i] and most[2i + 1]; two points a step.
  template <int N, class Forms>
  void extremes(std::uint32_t begin, std::uint32_t end, double* most, const Forms& forms) const {
    const Pair x0 = {px_[begin], px_[begin]}, y0 = {py_[begin], py_[begin]}, z0 = {pz_[begin], pz_[begin]};
    Pair hi[N], lo[N];
    forms(x0, y0, z0, hi);
    for (int i = 0; i < N; ++i) lo[i] = hi[i];
    auto take = [&](Pair x, Pair y, Pair z) {
      Pair f[N];
      forms(x, y, z, f);
      for (int i = 0; i < N; ++i) {
        hi[i] = f[i] > hi[i] ? f[i] : hi[i];
        lo[i] = f[i] < lo[i] ? f[i] : lo[i];
      }
    };
    std::uint32_t k = begin;
    for (; k + 2 <= end; k += 2) take(load(px_, k), load(py_, k), load(pz_, k));
    if (k < end) take(Pair{px_[k], px_[k]}, Pair{py_[k], py_[k]}, Pair{pz_[k], pz_[k]});
    for (int i = 0; i < N; ++i) {
      most[2 * i] = std::max(hi[i][0], hi[i][1]);
      most[2 * i + 1] = -std::min(lo[i][0], lo[i][1]);
    }
  }

  // dot(d, p) for the k-th point in order_: the same sum, term by term, as dot(), so the same bits.
  double dot_at(const Vec3& d, std::uint32_t k) const { return d.x * px_[k] + d.y * py_[k] + d.z * pz_[k]; }

  // The largest dot_at(d, k) for k in [begin, end), not empty: four points a step in two pairs
  // of lanes.
  double largest_dot(const Vec3& d, std::uint32_t begin, std::uint32_t end) const {
    double top = dot_at(d, begin);
    std::uint32_t k = begin + 1;
    if (end - k >= 4) {
      const Pair dx = {d.x, d.x}, dy = {d.y, d.y}, dz = {d.z, d.z};
      Pair most[2] = {{top, top}, {top, top}};
      for (; k + 4 <= end; k += 4)
        for (int h = 0; h < 2; ++h) {
          const Pair v = dx * load(px_, k + 2 * h) + dy * load(py_, k + 2 * h) + dz * load(pz_, k + 2 * h);
          most[h] = v > most[h] ? v : most[h];
        }
      top = std::max(std::max(most[0][0], most[0][1]), std::max(most[1][0], most[1][1]));
    }
    for (; k < end; ++k) top = std::max(top, dot_at(d, k));
    return top;
  }

  // d as a·F + b·E + c·C over one face, edge and corner direction (unnormalized: F = ±e_i,
  // E = F ± e_j, C = E ± e_k, for |d_i| ≥ |d_j| ≥ |d_k|), named by their index in dop_.
  struct Cone {
    int face, edge, corner;
    double a, b, c;
  };
  static Cone cone_of(const Vec3& d) {
    const double v[3] = {d.x, d.y, d.z};
    int i = 0, j = 1, k = 2;  // axes by |d| descending
    if (std::abs(v[j]) > std::abs(v[i])) std::swap(i, j);
    if (std::abs(v[k]) > std::abs(v[j])) std::swap(j, k);
    if (std::abs(v[j]) > std::abs(v[i])) std::swap(i, j);
    // dop_ follows `along` in the constructor: x, y, z, x±y, y±z, x±z, x±y±z, each then negated.
    auto sign = [&](int axis) { return v[axis] < 0 ? -1 : 1; };
    auto single = [&](int axis) { return 2 * axis + (sign(axis) < 0); };
    auto pair = [&](int p, int q) {  // the form ±(e_p ± e_q), p < q
      if (p > q) std::swap(p, q);
      const int base = p == 0 && q == 1 ? 3 : p == 1 && q == 2 ? 5 : 7;
      const int form = base + (sign(p) != sign(q));  // x + y or x − y
      return 2 * form + (sign(p) < 0);
    };
    const int form = 9 + 2 * (sign(0) != sign(1)) + (sign(0) != sign(2));  // x ± y ± z
    return {single(i),
            pair(i, j),
            2 * form + (sign(0) < 0),
            std::abs(v[i]) - std::abs(v[j]),
            std::abs(v[j]) - std::abs(v[k]),
            std::abs(v[k])};
  }

  static constexpr int kGrid = 6;
  const std::vector<Vec3>& points_;
  Vec3 extent_;
  std::vector<std::uint32_t> order_;        // point indices, cell by cell
  std::vector<double> px_, py_, pz_;        // their coordinates, in that order
  std::vector<double> dop_[26], bound_;     // per non-empty cell: its support in 26 directions
  std::vector<std::uint32_t> begin_, end_;  // and its points in order_
};

// Directions over the sphere without trigonometry (the same bits under every libm): an m × m grid
// on each face of the cube, normalized.
std::vector<Vec3> cube_directions(int m) {
  std::vector<Vec3> out;
  for (int axis = 0; axis < 3; ++axis)
    for (double sign : {-1.0, 1.0})
      for (int i = 0; i < m; ++i)
        for (int j = 0; j < m; ++j) {
          const double u = (2.0 * i + 1) / m - 1, v = (2.0 * j + 1) / m - 1;
          const double c[3] = {sign, u, v};
          out.push_back(normalize(Vec3{c[(3 - axis) % 3], c[(4 - axis) % 3], c[(5 - axis) % 3]}));
        }
  return out;
}

// Up to `k` of `points` spread over them, as indices: the first, then each time the one farthest
// from all chosen so far (Gonzalez 1985); ties go to the lower index, so the choice is
// deterministic.
std::vector<std::uint32_t> farthest_points(const std::vector<Vec3>& points, std::size_t k) {
  std::vector<std::uint32_t> chosen;
  std::vector<double> distance(points.size(), 1e300);
  std::size_t next = 0;
  for (std::size_t i = 1; i < points.size(); ++i)  // start at an extreme point: the largest x
    if (points[i].x > points[next].x) next = i;
  while (chosen.size() < std::min(k, points.size())) {
    chosen.push_back(static_cast<std::uint32_t>(next));
    const Vec3 last = points[next];
    std::size_t best = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const Vec3 d = points[i] - last;
      distance[i] = std::min(distance[i], dot(d, d));
      if (distance[i] > distance[best]) best = i;
    }
    next = best;
  }
  return chosen;
}

// The hull of at most `max_vertices` points that contains all of `points`. Candidates for its
// vertices are hull vertices: those of the exact hull when there are at most 1,024 points, else the
// support points of at least 216 directions (a rock's vertices are nearly all on its hull, and Qhull over
// 10,000 of them takes 20 ms). Farthest-point sampling spreads them to `max_vertices`; their
// hull is then scaled about its centroid just enough to contain every point again (the factor
// is the largest ratio of a face's support over the points to the face plane's own height above
// the centroid). When the sample already holds every point the factor is 1: the exact hull.
std::optional<Mesh> bounded_hull(const std::vector<Vec3>& points, std::size_t max_vertices) {
  constexpr std::size_t kExactUpTo = 1024;  // points; Qhull over them costs about what sampling does
  SupportIndex index(points);
  std::vector<std::uint32_t> ids;  // candidate vertices, as indices into points
  if (points.size() <= std::max(kExactUpTo, max_vertices)) {
    std::optional<Mesh> all = qhull(points, &ids);
    if (!all || all->positions.size() <= max_vertices) return all;
  } else {
    // 6·m² directions, at least three per allowed vertex (support points repeat).
    int m = 6;
    while (m < 16 && 2 * static_cast<std::size_t>(m * m) < max_vertices) ++m;
    std::uint32_t hint = 0;
    // Spread over the rock scaled to a cube, so that a slab or a blade gets as many directions
    // across its thin side as along its long one.
    const Vec3 extent = index.extent();
    for (const Vec3& d : cube_directions(m)) {
      const Vec3 across = normalize({d.x / extent.x, d.y / extent.y, d.z / extent.z});
      ids.push_back(hint = index.support(across, hint).first);
    }
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  }
  std::vector<Vec3> candidates;
  for (std::uint32_t i : ids) candidates.push_back(points[i]);
  std::vector<Vec3> sample;
  std::vector<std::uint32_t> sample_ids;
  for (std::uint32_t c : farthest_points(candidates, max_vertices)) {
    sample.push_back(candidates[c]);
    sample_ids.push_back(ids[c]);
  }
  std::vector<std::uint32_t> source;
  std::optional<Mesh> hull = qhull(sample, &source);
  if (!hull) return hull;
  const Vec3 centre = solid_moments(*hull).centroid;
  double factor = 1;
  for (const Triangle& t : hull->triangles) {
    const Vec3 a = hull->positions[t[0]];
    const Vec3 n = normalize(cross(hull->positions[t[1]] - a, hull->positions[t[2]] - a));
    const double plane = dot(n, a - centre);
    if (plane <= 0) continue;
    // Only a point above 1 − 1e-9 of the present factor can raise it, so the others are not
    // read; the factor is the same, bit for bit, as from every face's whole support.
    const double bar = dot(n, centre) + factor * plane * (1 - 1e-9);
    const double support = index.largest_above(n, bar);
    if (support > bar) factor = std::max(factor, (support - dot(n, centre)) / plane);
  }
  if (factor > 1) {
    factor *= 1 + 1e-12;  // on the plane counts as inside, after rounding too
    for (Vec3& p : hull->positions) p = centre + (p - centre) * factor;
  }
  return hull;
}

}  // namespace

OrientedBox principal_box(const Mesh& mesh) {
  const ShapeStats s = shape_stats(mesh);
  OrientedBox box{{}, s.axes, {}};
  // The principal axes may form a left-handed frame; a rotation needs a right-handed one.
  if (dot(cross(box.axes[0], box.axes[1]), box.axes[2]) < 0) box.axes[2] = box.axes[2] * -1.0;
  double lo[3], hi[3];
  for (int i = 0; i < 3; ++i) {
    lo[i] = hi[i] = mesh.positions.empty() ? 0 : dot(mesh.positions[0], box.axes[i]);
    for (const Vec3& p : mesh.positions) {
      lo[i] = std::min(lo[i], dot(p, box.axes[i]));
      hi[i] = std::max(hi[i], dot(p, box.axes[i]));
    }
  }
  box.center = box.axes[0] * (0.5 * (lo[0] + hi[0])) + box.axes[1] * (0.5 * (lo[1] + hi[1])) +
               box.axes[2] * (0.5 * (lo[2] + hi[2]));
  box.size = {hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]};
  return box;
}

Mesh box_mesh(const OrientedBox& b) {
  Mesh box;
  const double half[3] = {0.5 * b.size.x, 0.5 * b.size.y, 0.5 * b.size.z};
  for (int z = 0; z < 2; ++z)
    for (int y = 0; y < 2; ++y)
      for (int x = 0; x < 2; ++x)
        box.positions.push_back(b.center + b.axes[0] * (x ? half[0] : -half[0]) + b.axes[1] * (y ? half[1] : -half[1]) +
                                b.axes[2] * (z ? half[2] : -half[2]));
  // Corner i has bits x, y, z; the faces as quads, then each split in two.
  const std::uint32_t quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                     {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    box.triangles.push_back({q[0], q[1], q[2]});
    box.triangles.push_back({q[0], q[2], q[3]});
  }
  if (signed_volume(box) < 0)  // a frame given left-handed: every triangle faced inward
    for (Triangle& t : box.triangles) std::swap(t[1], t[2]);
  return box;
}

Mesh oriented_box(const Mesh& mesh) { return box_mesh(principal_box(mesh)); }

Collider make_collider(const Mesh& mesh, ColliderKind kind, int max_vertices) {
  Collider c;
  if (kind == ColliderKind::none || mesh.positions.empty()) return c;
  std::optional<Mesh> hull =
      kind == ColliderKind::hull ? bounded_hull(mesh.positions, static_cast<std::size_t>(max_vertices)) : std::nullopt;
  if (hull) {
    c.mesh = std::move(*hull);
  } else {
    c.box = principal_box(mesh);
    c.mesh = box_mesh(*c.box);
  }
  c.volume = signed_volume(c.mesh);
  return c;
}

}  // namespace rock
