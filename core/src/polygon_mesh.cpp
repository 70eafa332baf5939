// Tessellation of a convex polygon with segmented edges; the contract is in rock/polygon_mesh.hpp.
//
// delaunay: Lawson's flip algorithm on a fan from an interior point gives the constrained
// Delaunay triangulation (the polygon's sides are the constraints: they have no neighbour and
// are never flipped), then Delaunay refinement (Chew 1989; Ruppert 1995) inserts the
// circumcentre of any triangle that is too large or has an angle under 25°, unless that point
// would encroach on a boundary segment — the boundary is shared with the neighbouring face and
// must not change. Every step keeps all triangles strictly positive, so the result is valid
// whatever the refinement manages.
#include "rock/polygon_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <deque>

namespace rock {
namespace {

using Tri = std::array<std::uint32_t, 3>;
constexpr std::int32_t kNone = -1;

double orient(Point2 a, Point2 b, Point2 c) { return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x); }
double dist2(Point2 a, Point2 b) { return (a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y); }

// > 0 when d lies inside the circumcircle of the counter-clockwise triangle abc.
double incircle(Point2 a, Point2 b, Point2 c, Point2 d) {
  const double adx = a.x - d.x, ady = a.y - d.y, bdx = b.x - d.x, bdy = b.y - d.y, cdx = c.x - d.x, cdy = c.y - d.y;
  const double ad = adx * adx + ady * ady, bd = bdx * bdx + bdy * bdy, cd = cdx * cdx + cdy * cdy;
  return adx * (bdy * cd - bd * cdy) - ady * (bdx * cd - bd * cdx) + ad * (bdx * cdy - bdy * cdx);
}

double min_angle_cos_max(Point2 a, Point2 b, Point2 c) {  // the largest cosine = the smallest angle
  auto cosine = [](Point2 o, Point2 p, Point2 q) {
    const double ux = p.x - o.x, uy = p.y - o.y, vx = q.x - o.x, vy = q.y - o.y;
    return (ux * vx + uy * vy) / std::sqrt((ux * ux + uy * uy) * (vx * vx + vy * vy));
  };
  return std::max({cosine(a, b, c), cosine(b, c, a), cosine(c, a, b)});
}

class Triangulation {
 public:
  std::vector<Point2> pts;
  std::vector<Tri> tris;
  std::vector<std::array<std::int32_t, 3>> nbr;  // across edge i = (tri[i], tri[i+1])
  double scale2 = 1;                              // squared size of the polygon, for tolerances

  Point2 p(std::uint32_t i) const { return pts[i]; }

  void set_neighbour(std::int32_t t, std::uint32_t a, std::uint32_t b, std::int32_t value) {
    if (t == kNone) return;
    for (int i = 0; i < 3; ++i)
      if (tris[t][i] == a && tris[t][(i + 1) % 3] == b) nbr[t][i] = value;
  }

  // Flips the edge i of t if the triangulation is not locally Delaunay there. True if flipped.
  bool maybe_flip(std::int32_t t, int i) {
    const std::int32_t u = nbr[t][i];
    if (u == kNone) return false;  // a boundary side: a constraint
    const std::uint32_t a = tris[t][i], b = tris[t][(i + 1) % 3], c = tris[t][(i + 2) % 3];
    int j = 0;
    while (!(tris[u][j] == b && tris[u][(j + 1) % 3] == a)) ++j;
    const std::uint32_t d = tris[u][(j + 2) % 3];
    if (incircle(p(a), p(b), p(c), p(d)) <= 1e-12 * scale2 * scale2) return false;
    // The new triangles (a, d, c) and (d, b, c) must both be strictly positive.
    const double eps = 1e-12 * scale2;
    if (orient(p(a), p(d), p(c)) <= eps || orient(p(d), p(b), p(c)) <= eps) return false;
    const std::int32_t t_bc = nbr[t][(i + 1) % 3], t_ca = nbr[t][(i + 2) % 3];
    const std::int32_t u_ad = nbr[u][(j + 1) % 3], u_db = nbr[u][(j + 2) % 3];
    tris[t] = {a, d, c};
    nbr[t] = {u_ad, u, t_ca};
    tris[u] = {d, b, c};
    nbr[u] = {u_db, t_bc, t};
    set_neighbour(u_ad, d, a, t);
    set_neighbour(t_bc, c, b, u);
    return true;
  }

  // Restores the Delaunay property with flips, starting from the given edges.
  void legalize(std::deque<std::pair<std::int32_t, int>> edges) {
    std::size_t guard = 0;
    while (!edges.empty() && guard++ < 200000) {
      auto [t, i] = edges.front();
      edges.pop_front();
      if (maybe_flip(t, i)) {
        const std::int32_t u = nbr[t][1];  // after the flip t = (a, d, c) and its neighbour u = (d, b, c)
        for (int k = 0; k < 3; ++k) {
          edges.emplace_back(t, k);
          edges.emplace_back(u, k);
        }
      }
    }
  }

  // Inserts q strictly inside triangle t: three triangles, then legalization.
  void insert_in(std::int32_t t, Point2 q) {
    const std::uint32_t v = static_cast<std::uint32_t>(pts.size());
    pts.push_back(q);
    const auto [a, b, c] = tris[t];
    const auto [n_ab, n_bc, n_ca] = nbr[t];
    const std::int32_t t1 = static_cast<std::int32_t>(tris.size()), t2 = t1 + 1;
    tris[t] = {a, b, v};
    nbr[t] = {n_ab, t1, t2};
    tris.push_back({b, c, v});
    nbr.push_back({n_bc, t2, t});
    tris.push_back({c, a, v});
    nbr.push_back({n_ca, t, t1});
    set_neighbour(n_bc, c, b, t1);
    set_neighbour(n_ca, a, c, t2);
    legalize({{t, 0}, {t1, 0}, {t2, 0}});
  }

  // The triangle that contains q with a margin from its edges, or kNone.
  std::int32_t locate(Point2 q) const {
    for (std::size_t t = 0; t < tris.size(); ++t) {
      const Point2 a = p(tris[t][0]), b = p(tris[t][1]), c = p(tris[t][2]);
      const double area = orient(a, b, c);
      const double margin = 1e-6 * area;
      if (orient(a, b, q) > margin && orient(b, c, q) > margin && orient(c, a, q) > margin) return static_cast<std::int32_t>(t);
    }
    return kNone;
  }
};

PolygonMesh delaunay(const std::vector<Point2>& boundary, double unit, std::vector<std::size_t>* encroached) {
  Triangulation T;
  const std::size_t B = boundary.size();
  T.pts = boundary;
  Point2 lo = boundary[0], hi = boundary[0], centre{0, 0};
  for (const Point2& q : boundary) {
    lo = {std::min(lo.x, q.x), std::min(lo.y, q.y)};
    hi = {std::max(hi.x, q.x), std::max(hi.y, q.y)};
    centre = {centre.x + q.x / B, centre.y + q.y / B};
  }
  T.scale2 = std::max(dist2(lo, hi), 1e-30);
  // A fan from an interior point: valid for any convex polygon, collinear side points included.
  const std::uint32_t c = static_cast<std::uint32_t>(B);
  T.pts.push_back(centre);
  for (std::uint32_t k = 0; k < B; ++k) {
    const std::uint32_t next = static_cast<std::uint32_t>((k + 1) % B);
    T.tris.push_back({c, k, next});
    T.nbr.push_back({static_cast<std::int32_t>((k + B - 1) % B), kNone, static_cast<std::int32_t>(next)});
  }
  std::deque<std::pair<std::int32_t, int>> all;
  for (std::size_t t = 0; t < T.tris.size(); ++t)
    for (int i = 0; i < 3; ++i) all.emplace_back(static_cast<std::int32_t>(t), i);
  T.legalize(all);

  // Refinement. A circumcentre within the diametral circle of a boundary segment is not used:
  // it would call for splitting the segment, which belongs to the neighbour face too.
  const double max_radius = 0.8 * unit;
  const double cos_min_angle = std::cos(25.0 * 3.14159265358979323846 / 180.0);
  // The boundary segment whose diametral circle holds q (or that q is beyond), or B for none.
  auto encroaches = [&](Point2 q) {
    for (std::size_t k = 0; k < B; ++k) {
      const Point2 a = boundary[k], b = boundary[(k + 1) % B];
      const Point2 m{(a.x + b.x) / 2, (a.y + b.y) / 2};
      if (dist2(q, m) < dist2(a, b) / 4 * 1.02 || orient(a, b, q) <= 0) return k;
    }
    return B;
  };
  std::vector<char> rejected;
  const std::size_t max_points = B + 40 + static_cast<std::size_t>(8 * (hi.x - lo.x) * (hi.y - lo.y) / (unit * unit));
  for (bool changed = true; changed && T.pts.size() < max_points;) {
    changed = false;
    rejected.resize(T.tris.size(), 0);
    for (std::size_t t = 0; t < T.tris.size() && T.pts.size() < max_points; ++t) {
      if (rejected[t]) continue;
      const Point2 a = T.p(T.tris[t][0]), b = T.p(T.tris[t][1]), cc = T.p(T.tris[t][2]);
      const double d = 2 * orient(a, b, cc);
      const double a2 = a.x * a.x + a.y * a.y, b2 = b.x * b.x + b.y * b.y, c2 = cc.x * cc.x + cc.y * cc.y;
      const Point2 centre_t{(a2 * (b.y - cc.y) + b2 * (cc.y - a.y) + c2 * (a.y - b.y)) / d,
                            (a2 * (cc.x - b.x) + b2 * (a.x - cc.x) + c2 * (b.x - a.x)) / d};
      const double radius2 = dist2(centre_t, a);
      const bool sharp = min_angle_cos_max(a, b, cc) > cos_min_angle;
      if (radius2 <= max_radius * max_radius && !sharp) continue;
      const std::size_t segment = encroaches(centre_t);
      const std::int32_t where = segment < B ? kNone : T.locate(centre_t);
      if (where == kNone) {
        // Only sharp triangles ask for the boundary to be split; large ones stay as they are.
        if (sharp && segment < B && encroached) encroached->push_back(segment);
        rejected[t] = 1;
        continue;
      }
      T.insert_in(where, centre_t);
      rejected.assign(T.tris.size(), 0);
      changed = true;
    }
  }
  return {std::move(T.pts), std::move(T.tris)};
}

// Ear clipping on the boundary alone. `sharpest` picks the smallest ear angle and splits a new
// edge of 2·unit or more; otherwise ears are cut in boundary order (the thesis's march).
PolygonMesh clip_ears(const std::vector<Point2>& boundary, double unit, bool sharpest) {
  PolygonMesh out;
  out.points = boundary;
  std::vector<std::uint32_t> loop(boundary.size());
  for (std::uint32_t i = 0; i < loop.size(); ++i) loop[i] = i;
  auto P = [&](std::uint32_t i) { return out.points[i]; };
  double area = 0;
  for (std::size_t i = 0; i < boundary.size(); ++i) area += orient({0, 0}, boundary[i], boundary[(i + 1) % boundary.size()]);
  const double eps = 1e-9 * std::abs(area);
  std::size_t start = 0;
  while (loop.size() > 3) {
    const std::size_t n = loop.size();
    std::size_t best = n;
    double best_score = 1e300;
    for (std::size_t s = 0; s < n; ++s) {
      const std::size_t i = (start + s) % n;
      const Point2 a = P(loop[(i + n - 1) % n]), b = P(loop[i]), c = P(loop[(i + 1) % n]);
      const double ear = orient(a, b, c);
      if (ear <= eps || area - ear <= eps) continue;  // degenerate ear, or nothing left after it
      if (!sharpest) {
        best = i;
        break;
      }
      // The sharpest ear: the smallest angle at its tip b, i.e. the largest cosine.
      const double ux = a.x - b.x, uy = a.y - b.y, vx = c.x - b.x, vy = c.y - b.y;
      const double angle_cos = (ux * vx + uy * vy) / std::sqrt((ux * ux + uy * uy) * (vx * vx + vy * vy));
      if (-angle_cos < best_score) {
        best_score = -angle_cos;
        best = i;
      }
    }
    if (best == n) break;  // cannot happen for a convex polygon with positive area
    const std::uint32_t a = loop[(best + n - 1) % n], b = loop[best], c = loop[(best + 1) % n];
    const double ear = orient(P(a), P(b), P(c));
    if (sharpest && dist2(P(a), P(c)) >= 4 * unit * unit) {
      const std::uint32_t m = static_cast<std::uint32_t>(out.points.size());
      out.points.push_back({(P(a).x + P(c).x) / 2, (P(a).y + P(c).y) / 2});
      out.triangles.push_back({a, b, m});
      out.triangles.push_back({m, b, c});
      loop[best] = m;
    } else {
      out.triangles.push_back({a, b, c});
      loop.erase(loop.begin() + static_cast<std::ptrdiff_t>(best));
      start = best % loop.size();
    }
    area -= ear;
  }
  if (loop.size() == 3 && orient(P(loop[0]), P(loop[1]), P(loop[2])) > eps) out.triangles.push_back({loop[0], loop[1], loop[2]});
  return out;
}

}  // namespace

PolygonMesh tessellate_polygon(const std::vector<Point2>& boundary, double unit, Tessellation method,
                               std::vector<std::size_t>* encroached) {
  switch (method) {
    case Tessellation::delaunay: return delaunay(boundary, unit, encroached);
    case Tessellation::earclip: return clip_ears(boundary, unit, false);
    case Tessellation::sharpest: return clip_ears(boundary, unit, true);
  }
  return {};
}

}  // namespace rock
