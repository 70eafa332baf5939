// The detail stage's ray tests in batches (rock/ray_batches.hpp).
#include "rock/ray_batches.hpp"

#include <algorithm>
#include <cstddef>

#include "simd_lanes.hpp"

namespace rock {
namespace {

template <class D>
inline __attribute__((always_inline)) D larger(D a, D b) {
  return a < b ? b : a;
}
template <class D>
inline __attribute__((always_inline)) D smaller(D a, D b) {
  return b < a ? b : a;
}

// out[v] = ray(x, y, z, r) of every point v and its radius, in batches of D's lanes (the last
// one padded with the point (0, 0, 1) at radius 1). `ray` must be always_inline.
template <class D, class Ray>
inline __attribute__((always_inline)) void over_batches(const std::vector<Vec3>& points,
                                                        const std::vector<double>& radius, std::vector<double>& out,
                                                        const Ray& ray) {
  constexpr std::size_t kLanes = lanes::kDoubleLanes<D>;
  for (std::size_t begin = 0; begin < points.size(); begin += kLanes) {
    const std::size_t n = std::min(kLanes, points.size() - begin);
    D x = D{} + 0.0, y = x, z = D{} + 1.0, r = z;
    for (std::size_t i = 0; i < n; ++i) {
      x[i] = points[begin + i].x;
      y[i] = points[begin + i].y;
      z[i] = points[begin + i].z;
      r[i] = radius[begin + i];
    }
    const D value = ray(x, y, z, r);
    for (std::size_t i = 0; i < n; ++i) out[begin + i] = value[i];
  }
}

struct SiteGaps {
  const std::vector<Vec3>& points;
  const std::vector<double>& radius;
  const std::vector<Vec3>& sites;
  std::vector<double>& out;
  template <class, class D>
  inline __attribute__((always_inline)) void run() {
    over_batches<D>(
        points, radius, out, [&](D x, D y, D z, D r) __attribute__((always_inline)) {
          // The two largest, kept without branches (first ≥ second) in two chains over alternate
          // sites that need not wait for each other, then merged: the same two values in any order.
          D a1 = D{} - 1e300, a2 = a1, b1 = a1, b2 = a1;
          const auto step = [&](const Vec3& s, D& first, D& second) __attribute__((always_inline)) {
            const D d = x * s.x + y * s.y + z * s.z;
            second = larger(second, smaller(first, d));
            first = larger(first, d);
          };
          for (std::size_t i = 0; i < sites.size(); ++i) i % 2 ? step(sites[i], b1, b2) : step(sites[i], a1, a2);
          const D d2 = larger(smaller(a1, b1), larger(a2, b2)), d1 = larger(a1, b1);
          return (d1 - d2) / r;
        });
  }
};

struct PlaneCuts {
  const std::vector<Vec3>& points;
  const std::vector<double>& radius;
  const std::vector<Plane>& planes;
  std::vector<double>& out;
  template <class, class D>
  inline __attribute__((always_inline)) void run() {
    over_batches<D>(
        points, radius, out, [&](D x, D y, D z, D r) __attribute__((always_inline)) {
          // The least d / n·p so far as a fraction d / c, in two chains over alternate planes that
          // need not wait for each other, merged at the end; 1 / 1 is the radius itself.
          D da = D{} + 1.0, ca = da, db = da, cb = da;
          const D facing = r * 1e-9;
          const auto step = [&](const Plane& q, D& d_min, D& c_min) __attribute__((always_inline)) {
            const D c = x * q.n.x + y * q.n.y + z * q.n.z;
            // A plane turned away counts as c = 0, which is never nearer (d > 0): each comparison
            // feeds one selection, which every width compiles to its own blends.
            const D facing_c = c > facing ? c : D{};
            const auto nearer = q.d * c_min < d_min * facing_c;
            d_min = nearer ? D{} + q.d : d_min;
            c_min = nearer ? facing_c : c_min;
          };
          for (std::size_t i = 0; i < planes.size(); ++i) i % 2 ? step(planes[i], db, cb) : step(planes[i], da, ca);
          const auto b_nearer = db * ca < da * cb;
          return r * ((b_nearer ? db : da) / (b_nearer ? cb : ca));
        });
  }
};

}  // namespace

std::vector<double> site_gaps(const std::vector<Vec3>& points, const std::vector<double>& radius,
                              const std::vector<Vec3>& sites, Simd simd) {
  std::vector<double> out(points.size(), 0.0);
  if (sites.size() < 2) return out;
  SiteGaps batches{points, radius, sites, out};
  lanes::dispatch(simd, batches);
  return out;
}

std::vector<double> plane_cuts(const std::vector<Vec3>& points, const std::vector<double>& radius,
                               const std::vector<Plane>& planes, Simd simd) {
  std::vector<double> out(radius);
  if (planes.empty()) return out;
  PlaneCuts batches{points, radius, planes, out};
  lanes::dispatch(simd, batches);
  return out;
}

}  // namespace rock
