// Convex hull and oriented box colliders (rock/collider.hpp).
#include "rock/collider.hpp"

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include <algorithm>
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
std::optional<Mesh> qhull(const std::vector<Vec3>& points) {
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

// Up to `k` of `points` spread over them: the first, then each time the one farthest from all
// chosen so far (Gonzalez 1985); ties go to the lower index, so the choice is deterministic.
std::vector<Vec3> farthest_points(const std::vector<Vec3>& points, std::size_t k) {
  std::vector<Vec3> chosen;
  std::vector<double> distance(points.size(), 1e300);
  std::size_t next = 0;
  for (std::size_t i = 1; i < points.size(); ++i)  // start at an extreme point: the largest x
    if (points[i].x > points[next].x) next = i;
  while (chosen.size() < std::min(k, points.size())) {
    chosen.push_back(points[next]);
    std::size_t best = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const Vec3 d = points[i] - chosen.back();
      distance[i] = std::min(distance[i], dot(d, d));
      if (distance[i] > distance[best]) best = i;
    }
    next = best;
  }
  return chosen;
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
  std::optional<Mesh> hull = kind == ColliderKind::hull ? qhull(mesh.positions) : std::nullopt;
  if (hull && hull->positions.size() > static_cast<std::size_t>(max_vertices)) {
    // Fewer vertices: the hull of a spread subset, scaled about its centroid until every render
    // vertex is inside again (the factor is the largest ratio of a vertex's height over a face
    // plane to the plane's own height above the centroid).
    std::optional<Mesh> reduced = qhull(farthest_points(hull->positions, static_cast<std::size_t>(max_vertices)));
    if (reduced) {
      const Vec3 centre = solid_moments(*reduced).centroid;
      double factor = 1;
      for (const Triangle& t : reduced->triangles) {
        const Vec3 a = reduced->positions[t[0]];
        const Vec3 n = normalize(cross(reduced->positions[t[1]] - a, reduced->positions[t[2]] - a));
        const double plane = dot(n, a - centre);
        if (plane <= 0) continue;
        for (const Vec3& p : hull->positions) factor = std::max(factor, dot(n, p - centre) / plane);
      }
      factor *= 1 + 1e-12;  // on the plane counts as inside, after rounding too
      for (Vec3& p : reduced->positions) p = centre + (p - centre) * factor;
    }
    hull = std::move(reduced);
  }
  c.mesh = hull ? std::move(*hull) : oriented_box(mesh);
  c.volume = signed_volume(c.mesh);
  return c;
}

}  // namespace rock
