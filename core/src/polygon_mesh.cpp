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
#include <initializer_list>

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
  std::vector<std::array<std::int32_t, 3>> nbr;   // across edge i = (tri[i], tri[i+1])
  double scale2 = 1;                              // squared size of the polygon, for tolerances
  std::deque<std::pair<std::int32_t, int>> work;  // edges to check, for legalize()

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

  // Restores the Delaunay property with flips, starting from the given edges. The queue is the
  // member `work`, reused across insertions (one deque per insertion was a tenth of the time).
  void legalize(std::initializer_list<std::pair<std::int32_t, int>> start) {
    work.assign(start.begin(), start.end());
    legalize_work();
  }
  void legalize_work() {
    auto& edges = work;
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

  // Whether triangle t contains q with a margin from its edges.
  bool holds(std::size_t t, Point2 q) const {
    const Point2 a = p(tris[t][0]), b = p(tris[t][1]), c = p(tris[t][2]);
    const double margin = 1e-6 * orient(a, b, c);
    return orient(a, b, q) > margin && orient(b, c, q) > margin && orient(c, a, q) > margin;
  }

  // The triangle that contains q with a margin from its edges, or kNone. A visibility walk from
  // `start` (a circumcentre lies near its triangle): cross an edge that q is beyond until none
  // is, which terminates in a Delaunay triangulation of a convex polygon (Devillers, Pion and
  // Teillaud 2002); leaving through the boundary means q is outside. Only a triangle that holds
  // q with the margin is returned, and at most one does, so the answer is the linear scan's.
  std::int32_t locate(Point2 q, std::int32_t start) const {
    std::int32_t t = start;
    for (std::size_t steps = 0; steps <= tris.size(); ++steps) {
      int beyond = -1;
      for (int i = 0; i < 3 && beyond < 0; ++i)
        if (orient(p(tris[t][i]), p(tris[t][(i + 1) % 3]), q) < 0) beyond = i;
      if (beyond < 0) return holds(static_cast<std::size_t>(t), q) ? t : kNone;
      t = nbr[t][beyond];
      if (t == kNone) return kNone;
    }
    for (std::size_t u = 0; u < tris.size(); ++u)  // never reached in practice; the scan is the answer
      if (holds(u, q)) return static_cast<std::int32_t>(u);
    return kNone;
  }
};

// Which boundary segment a point encroaches on: inside the segment's diametral circle (a little
// enlarged), or beyond the segment. Refinement must not insert such a point: it would call for
// splitting the segment, which belongs to the neighbour face too.
//
// Cells about S_unit wide over the polygon's box, grown by one cell: a cell that no segment's
// diametral circle (its box) reaches holds no boundary point, so it lies wholly inside or wholly
// outside the polygon; a flood fill from the outer ring tells which. A point in an inside cell is
// strictly inside and at least a circle's margin from every segment: it encroaches on none, and
// needs no scan of the boundary. Elsewhere the scan answers.
class EncroachmentGrid {
 public:
  EncroachmentGrid(const std::vector<Point2>& boundary, Point2 lo, Point2 hi, double unit, double scale2)
      : boundary_(boundary), lo_(lo), cell_(unit) {
    nx_ = std::min(512, static_cast<int>((hi.x - lo.x) / cell_) + 3);
    ny_ = std::min(512, static_cast<int>((hi.y - lo.y) / cell_) + 3);
    cell_x_ = (hi.x - lo.x + 2 * cell_) / (nx_ - 1);
    cell_y_ = (hi.y - lo.y + 2 * cell_) / (ny_ - 1);
    cells_.assign(static_cast<std::size_t>(nx_) * ny_, kUnknown);
    mark_near_boundary(scale2);
    mark_outside();
  }

  // The segment whose diametral circle holds q (or that q is beyond), or boundary.size() for none.
  std::size_t encroached_by(Point2 q) const {
    const std::size_t B = boundary_.size();
    int cx, cy;
    if (cell_of(q.x, q.y, cx, cy) && cells_[static_cast<std::size_t>(cy) * nx_ + cx] == kUnknown) return B;
    for (std::size_t k = 0; k < B; ++k) {
      const Point2 a = boundary_[k], b = boundary_[(k + 1) % B];
      const Point2 m{(a.x + b.x) / 2, (a.y + b.y) / 2};
      if (dist2(q, m) < dist2(a, b) / 4 * 1.02 || orient(a, b, q) <= 0) return k;
    }
    return B;
  }

 private:
  enum : std::uint8_t { kUnknown, kNearBoundary, kOutside };

  bool cell_of(double x, double y, int& cx, int& cy) const {
    cx = static_cast<int>(std::floor((x - lo_.x + cell_) / cell_x_));
    cy = static_cast<int>(std::floor((y - lo_.y + cell_) / cell_y_));
    return cx >= 0 && cy >= 0 && cx < nx_ && cy < ny_;
  }

  void mark_near_boundary(double scale2) {
    const std::size_t B = boundary_.size();
    for (std::size_t k = 0; k < B; ++k) {
      const Point2 a = boundary_[k], b = boundary_[(k + 1) % B];
      const Point2 m{(a.x + b.x) / 2, (a.y + b.y) / 2};
      const double r = std::sqrt(dist2(a, b) / 4 * 1.02) * 1.01 + 1e-9 * std::sqrt(scale2);
      int x0, y0, x1, y1;
      cell_of(m.x - r, m.y - r, x0, y0);
      cell_of(m.x + r, m.y + r, x1, y1);
      for (int y = std::max(0, y0); y <= std::min(ny_ - 1, y1); ++y)
        for (int x = std::max(0, x0); x <= std::min(nx_ - 1, x1); ++x)
          cells_[static_cast<std::size_t>(y) * nx_ + x] = kNearBoundary;
    }
  }

  void mark_outside() {
    std::vector<std::uint32_t> fill;
    auto reach = [&](int x, int y) {
      std::uint8_t& state = cells_[static_cast<std::size_t>(y) * nx_ + x];
      if (state != kUnknown) return;
      state = kOutside;
      fill.push_back(static_cast<std::uint32_t>(y * nx_ + x));
    };
    for (int x = 0; x < nx_; ++x) reach(x, 0), reach(x, ny_ - 1);
    for (int y = 0; y < ny_; ++y) reach(0, y), reach(nx_ - 1, y);
    while (!fill.empty()) {
      const int at = static_cast<int>(fill.back()), x = at % nx_, y = at / nx_;
      fill.pop_back();
      if (x > 0) reach(x - 1, y);
      if (x + 1 < nx_) reach(x + 1, y);
      if (y > 0) reach(x, y - 1);
      if (y + 1 < ny_) reach(x, y + 1);
    }
  }

  const std::vector<Point2>& boundary_;
  Point2 lo_;
  double cell_, cell_x_ = 0, cell_y_ = 0;
  int nx_ = 0, ny_ = 0;
  std::vector<std::uint8_t> cells_;
};

// A fan from the boundary's centroid (valid for any convex polygon, collinear side points
// included), made Delaunay by edge flips.
void triangulate_fan(Triangulation& T, const std::vector<Point2>& boundary, Point2 centre) {
  const std::size_t B = boundary.size();
  const std::uint32_t c = static_cast<std::uint32_t>(B);
  T.pts = boundary;
  T.pts.push_back(centre);
  for (std::uint32_t k = 0; k < B; ++k) {
    const std::uint32_t next = static_cast<std::uint32_t>((k + 1) % B);
    T.tris.push_back({c, k, next});
    T.nbr.push_back({static_cast<std::int32_t>((k + B - 1) % B), kNone, static_cast<std::int32_t>(next)});
  }
  T.work.clear();
  for (std::size_t t = 0; t < T.tris.size(); ++t)
    for (int i = 0; i < 3; ++i) T.work.emplace_back(static_cast<std::int32_t>(t), i);
  T.legalize_work();
}

// Refinement: circumcentres of triangles too large (circumradius over 0.8·S_unit) or too sharp
// (an angle under 25°) are inserted, except where they encroach on the boundary.
void refine(Triangulation& T, const EncroachmentGrid& grid, std::size_t B, double unit, std::size_t max_points,
            std::vector<std::size_t>* encroached) {
  const double max_radius = 0.8 * unit;
  // cos 25°, correctly rounded, as a literal: no libm call in the geometry path (glibc's std::cos
  // gave these very bits, so no rock changed).
  constexpr double cos_min_angle = 0x1.d0079302dd767p-1;
  // A triangle whose circumcentre was refused stays refused until the next insertion changes the
  // mesh: an epoch per insertion instead of clearing a flag per triangle each time.
  std::vector<std::uint32_t> rejected;
  std::uint32_t epoch = 1;
  // A triangle found good enough keeps that verdict while it has the same corners: every pass
  // re-reads the whole list, and most of it is already fine (the verdict is a function of the
  // corners alone, so skipping it changes nothing).
  std::vector<Tri> good;
  // Likewise a triangle whose circumcentre encroaches on the boundary: that depends on its corners
  // and the boundary alone, which no insertion changes.
  std::vector<Tri> encroaching;
  for (bool changed = true; changed && T.pts.size() < max_points;) {
    changed = false;
    for (std::size_t t = 0; t < T.tris.size() && T.pts.size() < max_points; ++t) {
      rejected.resize(T.tris.size(), 0);
      good.resize(T.tris.size(), {UINT32_MAX, UINT32_MAX, UINT32_MAX});
      encroaching.resize(T.tris.size(), {UINT32_MAX, UINT32_MAX, UINT32_MAX});
      if (rejected[t] == epoch) continue;
      if (good[t] == T.tris[t] || encroaching[t] == T.tris[t]) continue;
      const Point2 a = T.p(T.tris[t][0]), b = T.p(T.tris[t][1]), cc = T.p(T.tris[t][2]);
      const double d = 2 * orient(a, b, cc);
      const double a2 = a.x * a.x + a.y * a.y, b2 = b.x * b.x + b.y * b.y, c2 = cc.x * cc.x + cc.y * cc.y;
      const Point2 centre_t{(a2 * (b.y - cc.y) + b2 * (cc.y - a.y) + c2 * (a.y - b.y)) / d,
                            (a2 * (cc.x - b.x) + b2 * (a.x - cc.x) + c2 * (b.x - a.x)) / d};
      const double radius2 = dist2(centre_t, a);
      const bool sharp = min_angle_cos_max(a, b, cc) > cos_min_angle;
      if (radius2 <= max_radius * max_radius && !sharp) {
        good[t] = T.tris[t];
        continue;
      }
      const std::size_t segment = grid.encroached_by(centre_t);
      const std::int32_t where = segment < B ? kNone : T.locate(centre_t, static_cast<std::int32_t>(t));
      if (where == kNone) {
        // Only sharp triangles ask for the boundary to be split; large ones stay as they are.
        if (sharp && segment < B && encroached) encroached->push_back(segment);
        if (segment < B)
          encroaching[t] = T.tris[t];
        else
          rejected[t] = epoch;  // not located: a later insertion may change that
        continue;
      }
      T.insert_in(where, centre_t);
      ++epoch;
      changed = true;
    }
  }
}

PolygonMesh delaunay(const std::vector<Point2>& boundary, double unit, std::vector<std::size_t>* encroached) {
  Triangulation T;
  const std::size_t B = boundary.size();
  Point2 lo = boundary[0], hi = boundary[0], centre{0, 0};
  for (const Point2& q : boundary) {
    lo = {std::min(lo.x, q.x), std::min(lo.y, q.y)};
    hi = {std::max(hi.x, q.x), std::max(hi.y, q.y)};
    centre = {centre.x + q.x / B, centre.y + q.y / B};
  }
  T.scale2 = std::max(dist2(lo, hi), 1e-30);
  triangulate_fan(T, boundary, centre);
  const EncroachmentGrid grid(boundary, lo, hi, unit, T.scale2);
  const std::size_t max_points = B + 40 + static_cast<std::size_t>(8 * (hi.x - lo.x) * (hi.y - lo.y) / (unit * unit));
  refine(T, grid, B, unit, max_points, encroached);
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
  for (std::size_t i = 0; i < boundary.size(); ++i)
    area += orient({0, 0}, boundary[i], boundary[(i + 1) % boundary.size()]);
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
  if (loop.size() == 3 && orient(P(loop[0]), P(loop[1]), P(loop[2])) > eps)
    out.triangles.push_back({loop[0], loop[1], loop[2]});
  return out;
}

// Recursive subdivision of segmented edges (thesis 3.3.4). The face is first cut into
// triangle-like polygons by a fan of chords from its first corner; a triangle-like polygon —
// a loop of points with three corners — is split into four by the points nearest the middle
// of its three sides, joined by new segmented chords; a side of one segment cannot be split
// without changing the neighbour's boundary, so a polygon with such a side is finished by
// sharpest-ear clipping (3.3.3) instead.
class Subdivider {
 public:
  Subdivider(const std::vector<Point2>& boundary, double unit) : unit_(unit) { out_.points = boundary; }

  PolygonMesh run(const std::vector<std::uint32_t>& corners_of_face) {
    const std::size_t B = out_.points.size();
    const std::size_t k = corners_of_face.size();
    // Fan: triangle-like pieces (c0, c_j, c_{j+1}), with chords c0→c_j for 2 ≤ j ≤ k−2.
    std::vector<std::vector<std::uint32_t>> chords(k);  // chords[j]: c0 → c_j, inclusive
    for (std::size_t j = 2; j + 1 < k; ++j) chords[j] = chord(corners_of_face[0], corners_of_face[j]);
    auto along = [&](std::uint32_t from, std::uint32_t to) {  // boundary points from → to, inclusive
      std::vector<std::uint32_t> side;
      for (std::uint32_t i = from;; i = static_cast<std::uint32_t>((i + 1) % B)) {
        side.push_back(i);
        if (i == to) break;
      }
      return side;
    };
    for (std::size_t j = 1; j + 1 < k; ++j) {
      const std::uint32_t c0 = corners_of_face[0], a = corners_of_face[j], b = corners_of_face[j + 1];
      std::vector<std::uint32_t> loop;
      std::array<std::size_t, 3> corner{};
      // Side 1: c0 → a (boundary when j == 1, else the chord).
      std::vector<std::uint32_t> s1 = j == 1 ? along(c0, a) : chords[j];
      std::vector<std::uint32_t> s2 = along(a, b);
      std::vector<std::uint32_t> s3 = j + 2 == k ? along(b, c0) : reversed(chords[j + 1]);
      corner[0] = 0;
      loop.insert(loop.end(), s1.begin(), s1.end() - 1);
      corner[1] = loop.size();
      loop.insert(loop.end(), s2.begin(), s2.end() - 1);
      corner[2] = loop.size();
      loop.insert(loop.end(), s3.begin(), s3.end() - 1);
      split(loop, corner, 0);
    }
    return std::move(out_);
  }

 private:
  static std::vector<std::uint32_t> reversed(std::vector<std::uint32_t> v) {
    std::reverse(v.begin(), v.end());
    return v;
  }
  // A new straight, segmented chord from a to b (N = floor(L / S_unit)), inclusive.
  std::vector<std::uint32_t> chord(std::uint32_t a, std::uint32_t b) {
    const Point2 pa = out_.points[a], pb = out_.points[b];
    const int n = std::max(1, static_cast<int>(std::floor(std::sqrt(dist2(pa, pb)) / unit_)));
    std::vector<std::uint32_t> c = {a};
    for (int i = 1; i < n; ++i) {
      c.push_back(static_cast<std::uint32_t>(out_.points.size()));
      out_.points.push_back({pa.x + (pb.x - pa.x) * i / n, pa.y + (pb.y - pa.y) * i / n});
    }
    c.push_back(b);
    return c;
  }
  // The loop index of the point nearest the middle (by length) of the side from corner i.
  std::size_t middle(const std::vector<std::uint32_t>& loop, std::size_t from, std::size_t to) const {
    const std::size_t n = loop.size();
    std::vector<double> at = {0};
    for (std::size_t i = from; i != to; i = (i + 1) % n)
      at.push_back(at.back() + std::sqrt(dist2(out_.points[loop[i]], out_.points[loop[(i + 1) % n]])));
    std::size_t best = 1;
    for (std::size_t i = 1; i + 1 < at.size(); ++i)
      if (std::abs(at[i] - at.back() / 2) < std::abs(at[best] - at.back() / 2)) best = i;
    return (from + best) % n;
  }

  void split(const std::vector<std::uint32_t>& loop, std::array<std::size_t, 3> corner, int depth) {
    const std::size_t n = loop.size();
    auto side_points = [&](int i) { return (corner[(i + 1) % 3] + n - corner[i]) % n; };  // segments of side i
    if (n == 3) {
      emit_triangle(loop[0], loop[1], loop[2]);
      return;
    }
    if (depth > 12 || side_points(0) < 2 || side_points(1) < 2 || side_points(2) < 2) {
      finish_by_ears(loop);
      return;
    }
    std::array<std::size_t, 3> d;
    for (int i = 0; i < 3; ++i) d[i] = middle(loop, corner[i], corner[(i + 1) % 3]);
    const std::vector<std::uint32_t> c01 = chord(loop[d[0]], loop[d[1]]), c12 = chord(loop[d[1]], loop[d[2]]),
                                     c20 = chord(loop[d[2]], loop[d[0]]);
    auto piece = [&](std::size_t from, std::size_t to, const std::vector<std::uint32_t>& back) {
      // loop[from] … loop[to] along the parent, then back along a chord (its interior points).
      std::vector<std::uint32_t> p;
      for (std::size_t i = from; i != to; i = (i + 1) % n) p.push_back(loop[i]);
      p.push_back(loop[to]);
      p.insert(p.end(), back.rbegin() + 1, back.rend() - 1);
      return p;
    };
    for (int i = 0; i < 3; ++i) {
      // The corner piece around corner i+1: from d[i] to d[i+1] along the parent, back by chord.
      const auto& c = i == 0 ? c01 : i == 1 ? c12 : c20;
      const std::vector<std::uint32_t> p = piece(d[i], d[(i + 1) % 3], c);
      const std::size_t corner_at = (corner[(i + 1) % 3] + n - d[i]) % n;
      const std::size_t end_at = (d[(i + 1) % 3] + n - d[i]) % n;
      split(p, {0, corner_at, end_at}, depth + 1);
    }
    std::vector<std::uint32_t> centre;
    centre.insert(centre.end(), c01.begin(), c01.end() - 1);
    const std::size_t at1 = centre.size();
    centre.insert(centre.end(), c12.begin(), c12.end() - 1);
    const std::size_t at2 = centre.size();
    centre.insert(centre.end(), c20.begin(), c20.end() - 1);
    split(centre, {0, at1, at2}, depth + 1);
  }

  void emit_triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    if (orient(out_.points[a], out_.points[b], out_.points[c]) > 0) out_.triangles.push_back({a, b, c});
  }
  void finish_by_ears(const std::vector<std::uint32_t>& loop) {
    std::vector<Point2> pts;
    for (std::uint32_t v : loop) pts.push_back(out_.points[v]);
    const PolygonMesh m = clip_ears(pts, unit_, true);
    std::vector<std::uint32_t> global(loop);
    for (std::size_t i = loop.size(); i < m.points.size(); ++i) {
      global.push_back(static_cast<std::uint32_t>(out_.points.size()));
      out_.points.push_back(m.points[i]);
    }
    for (const auto& t : m.triangles) out_.triangles.push_back({global[t[0]], global[t[1]], global[t[2]]});
  }

  double unit_;
  PolygonMesh out_;
};

}  // namespace

PolygonMesh tessellate_polygon(const std::vector<Point2>& boundary, double unit, Tessellation method,
                               std::vector<std::size_t>* encroached) {
  switch (method) {
    case Tessellation::delaunay:
      return delaunay(boundary, unit, encroached);
    case Tessellation::earclip:
      return clip_ears(boundary, unit, false);
    case Tessellation::sharpest:
      return clip_ears(boundary, unit, true);
    case Tessellation::subdivide: {
      // The polygon's corners: boundary points where it turns (the rest lie on straight sides).
      std::vector<std::uint32_t> corners;
      const std::size_t B = boundary.size();
      double size2 = 0;
      for (const Point2& q : boundary) size2 = std::max(size2, dist2(q, boundary[0]));
      for (std::size_t i = 0; i < B; ++i)
        if (orient(boundary[(i + B - 1) % B], boundary[i], boundary[(i + 1) % B]) > 1e-9 * size2)
          corners.push_back(static_cast<std::uint32_t>(i));
      return Subdivider(boundary, unit).run(corners);
    }
  }
  return {};
}

}  // namespace rock
