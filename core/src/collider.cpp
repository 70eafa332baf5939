// Convex hull and oriented box colliders (rock/collider.hpp).
#include "rock/collider.hpp"

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include <algorithm>
#include <cmath>
#include <cstdio>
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

// The points bucketed in a coarse grid, each cell with a bounding sphere, so that the support of
// a direction (the largest dot(d, p) over the points) skips every cell that cannot hold it: on a
// rock's surface a query reads a few hundred bounds and a few cells instead of every vertex.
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
    auto cell_of = [&](const Vec3& p) {
      auto axis = [](double v, double l, double extent) {
        const int c = extent > 0 ? static_cast<int>((v - l) / extent * kGrid) : 0;
        return std::clamp(c, 0, kGrid - 1);
      };
      return static_cast<std::size_t>((axis(p.z, lo.z, size.z) * kGrid + axis(p.y, lo.y, size.y)) * kGrid +
                                      axis(p.x, lo.x, size.x));
    };
    // Counting sort by cell: each cell's points in index order, contiguous.
    std::vector<std::uint32_t> start(kGrid * kGrid * kGrid + 1, 0);
    for (const Vec3& p : points) ++start[cell_of(p) + 1];
    for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
    order_.resize(points.size());
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::uint32_t i = 0; i < points.size(); ++i) order_[fill[cell_of(points[i])]++] = i;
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
    const double slack = 1e-12 * (size.x + size.y + size.z);
    for (std::size_t c = 0; c + 1 < start.size(); ++c) {
      if (start[c] == start[c + 1]) continue;
      Vec3 a = points[order_[start[c]]], b = a;
      for (std::uint32_t k = start[c]; k < start[c + 1]; ++k) {
        const Vec3& p = points[order_[k]];
        a = {std::min(a.x, p.x), std::min(a.y, p.y), std::min(a.z, p.z)};
        b = {std::max(b.x, p.x), std::max(b.y, p.y), std::max(b.z, p.z)};
      }
      const Vec3 centre = (a + b) * 0.5, half = (b - a) * 0.5;
      cx_.push_back(centre.x);
      cy_.push_back(centre.y);
      cz_.push_back(centre.z);
      hx_.push_back(half.x * (1 + 1e-9) + slack);
      hy_.push_back(half.y * (1 + 1e-9) + slack);
      hz_.push_back(half.z * (1 + 1e-9) + slack);
      begin_.push_back(start[c]);
      end_.push_back(start[c + 1]);
    }
    bound_.resize(cx_.size());
  }

  // The size of the points' bounding box along x, y and z (each above zero).
  Vec3 extent() const { return extent_; }

  // The point with the largest dot(d, p) (the lowest index among equals) and that dot; d unit.
  // `hint`, a point near the answer, starts the bar that a cell's bound must reach.
  std::pair<std::uint32_t, double> support(const Vec3& d, std::uint32_t hint) {
    std::uint32_t best = hint;
    double best_dot = dot(d, points_[hint]);
    const double ax = std::abs(d.x), ay = std::abs(d.y), az = std::abs(d.z);
    for (std::size_t c = 0; c < bound_.size(); ++c)  // plain arrays: the compiler vectorizes this
      bound_[c] = d.x * cx_[c] + d.y * cy_[c] + d.z * cz_[c] + (ax * hx_[c] + ay * hy_[c] + az * hz_[c]);
    for (std::size_t c = 0; c < bound_.size(); ++c) {
      if (bound_[c] < best_dot) continue;
      for (std::uint32_t k = begin_[c]; k < end_[c]; ++k) {
        // The same sum as dot(d, p), term by term, so the same bits.
        const double v = d.x * px_[k] + d.y * py_[k] + d.z * pz_[k];
        if (v > best_dot || (v == best_dot && order_[k] < best)) best = order_[k], best_dot = v;
      }
    }
    return {best, best_dot};
  }

 private:
  static constexpr int kGrid = 8;
  const std::vector<Vec3>& points_;
  Vec3 extent_;
  std::vector<std::uint32_t> order_;                         // point indices, cell by cell
  std::vector<double> px_, py_, pz_;                         // their coordinates, in that order
  std::vector<double> cx_, cy_, cz_, hx_, hy_, hz_, bound_;  // per non-empty cell: centre, half size
  std::vector<std::uint32_t> begin_, end_;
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
    const double support = index.support(n, sample_ids[source[t[0]]]).second;  // its corner: near the top
    factor = std::max(factor, (support - dot(n, centre)) / plane);
  }
  if (factor > 1) {
    factor *= 1 + 1e-12;  // on the plane counts as inside, after rounding too
    for (Vec3& p : hull->positions) p = centre + (p - centre) * factor;
  }
  return hull;
}

}  // namespace

Mesh oriented_box(const Mesh& mesh) {
  const ShapeStats s = shape_stats(mesh);
  double lo[3], hi[3];
  for (int i = 0; i < 3; ++i) {
    lo[i] = hi[i] = mesh.positions.empty() ? 0 : dot(mesh.positions[0], s.axes[i]);
    for (const Vec3& p : mesh.positions) {
      lo[i] = std::min(lo[i], dot(p, s.axes[i]));
      hi[i] = std::max(hi[i], dot(p, s.axes[i]));
    }
  }
  Mesh box;
  for (int z = 0; z < 2; ++z)
    for (int y = 0; y < 2; ++y)
      for (int x = 0; x < 2; ++x)
        box.positions.push_back(s.axes[0] * (x ? hi[0] : lo[0]) + s.axes[1] * (y ? hi[1] : lo[1]) +
                                s.axes[2] * (z ? hi[2] : lo[2]));
  // Corner i has bits x, y, z; the faces as quads, then each split in two.
  const std::uint32_t quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                     {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    box.triangles.push_back({q[0], q[1], q[2]});
    box.triangles.push_back({q[0], q[2], q[3]});
  }
  // The axes may form a left-handed frame: then every triangle faces inward.
  if (signed_volume(box) < 0)
    for (Triangle& t : box.triangles) std::swap(t[1], t[2]);
  return box;
}

Collider make_collider(const Mesh& mesh, ColliderKind kind, int max_vertices) {
  Collider c;
  if (kind == ColliderKind::none || mesh.positions.empty()) return c;
  std::optional<Mesh> hull =
      kind == ColliderKind::hull ? bounded_hull(mesh.positions, static_cast<std::size_t>(max_vertices)) : std::nullopt;
  c.mesh = hull ? std::move(*hull) : oriented_box(mesh);
  c.volume = signed_volume(c.mesh);
  return c;
}

}  // namespace rock
