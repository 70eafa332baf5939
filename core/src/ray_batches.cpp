// The detail stage's ray tests in batches (rock/ray_batches.hpp).
#include "rock/ray_batches.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>

#include "simd_lanes.hpp"

namespace rock {
namespace {

using lanes::larger;
using lanes::load;
using lanes::smaller;

// The points are taken in groups of kGroup, each bounded by a sphere, and a group's rays are
// tested only against the sites and planes that can matter inside that sphere. Consecutive
// vertices of a subdivided rock lie together (each step appends its midpoints triangle by
// triangle): at iterations 7 a group of 32 spans a few per cent of the extent, and the talus's
// groups test about 5 of its 24 sites and 5 of its 24 planes (12 and 9 at iterations 5, where 32
// vertices cover more of the rock; groups of 16 cost more than they save). The rest are left out
// only where they could change no lane's result, so the bits are those of testing them all, in
// any group.
constexpr std::size_t kGroup = 32;

// A sphere about a group's points (about the centre of their box), widened by far more than
// the rounding of any dot product with them.
struct Bound {
  Vec3 centre;
  double reach = 0, margin = 0;
};

// What a group's rays are tested against, in their original order, split by the parity of their
// index: each parity is one chain of the batch body, as when every one is tested.
struct Picked {
  std::array<std::uint8_t, kMaxRayTargets> even, odd;
  std::size_t n_even = 0, n_odd = 0;
};

// The targets i < n with keep(i), gathered without branches (which would follow no pattern).
template <class Keep>
inline __attribute__((always_inline)) Picked pick(std::size_t n, const Keep& keep) {
  Picked picked;
  for (std::size_t i = 0; i < n; i += 2) {
    picked.even[picked.n_even] = static_cast<std::uint8_t>(i);
    picked.n_even += static_cast<std::size_t>(keep(i));
    if (i + 1 < n) {
      picked.odd[picked.n_odd] = static_cast<std::uint8_t>(i + 1);
      picked.n_odd += static_cast<std::size_t>(keep(i + 1));
    }
  }
  return picked;
}

// Runs step(target, chain 0 or 1) over the picked targets, the two chains interleaved.
template <class Step>
inline __attribute__((always_inline)) void over_picked(const Picked& picked, const Step& step) {
  for (std::size_t i = 0; i < std::max(picked.n_even, picked.n_odd); ++i) {
    if (i < picked.n_even) step(picked.even[i], 0);
    if (i < picked.n_odd) step(picked.odd[i], 1);
  }
}

// Sites or planes as lanes, padded to a whole batch with targets that are never picked: x, y, z
// their unit vectors, w a plane's d (10³⁰⁰ in the padding) or a site's bias (0; −10³⁰⁰ in the
// padding), norm a plane's |n|.
struct Targets {
  alignas(64) std::array<double, kMaxRayTargets> x{}, y{}, z{}, w{}, norm{};
  std::size_t n = 0;
};

// The largest lane.
template <class D>
inline __attribute__((always_inline)) double largest(D v) {
  double most = v[0];
  for (std::size_t i = 1; i < lanes::kDoubleLanes<D>; ++i) most = std::max(most, static_cast<double>(v[i]));
  return most;
}

// The targets whose lane of `keep` (a comparison's lanes, stored) is set.
inline __attribute__((always_inline)) Picked picked_where(const Targets& t, const std::int64_t* keep) {
  return pick(t.n, [&](std::size_t i) { return keep[i] != 0; });
}

// A site whose dot product is below the group's second-largest least one everywhere in the sphere
// is never among a ray's two largest: every ray there has two sites at least that high. The
// least of each site is its dot product with the centre less the reach; `second` is the second
// largest of those dot products, or less where two tie for the largest (a looser bound).
template <class D>
inline __attribute__((always_inline)) Picked pick_sites(const Targets& sites, const Bound& b) {
  constexpr std::size_t kLanes = lanes::kDoubleLanes<D>;
  alignas(64) double mid[kMaxRayTargets];
  alignas(64) std::int64_t keep[kMaxRayTargets];
  D first = D{} - 1e300;
  for (std::size_t i = 0; i < sites.n; i += kLanes) {
    const D m = load<D>(&sites.x[i]) * b.centre.x + load<D>(&sites.y[i]) * b.centre.y +
                load<D>(&sites.z[i]) * b.centre.z + load<D>(&sites.w[i]);
    std::memcpy(mid + i, &m, sizeof(D));
    first = larger(first, m);
  }
  const double top = largest(first);
  D second = D{} - 1e300;
  for (std::size_t i = 0; i < sites.n; i += kLanes) {
    const D m = load<D>(mid + i);
    second = larger(second, m < top ? m : D{} - 1e300);
  }
  const double floor = largest(second) - 2 * (b.reach + b.margin);
  for (std::size_t i = 0; i < sites.n; i += kLanes) {
    const auto k = load<D>(mid + i) >= floor;
    std::memcpy(keep + i, &k, sizeof(k));
  }
  return picked_where(sites, keep);
}

// A plane cuts a ray only where n·p > d. One below every point of the sphere is never nearer than
// the radius, nor than any plane that is: the comparison below (d·c' < d'·c, rounded) never
// prefers a plane with c ≤ d over a fraction d'/c' ≤ 1.
template <class D>
inline __attribute__((always_inline)) Picked pick_planes(const Targets& planes, const Bound& b) {
  constexpr std::size_t kLanes = lanes::kDoubleLanes<D>;
  alignas(64) std::int64_t keep[kMaxRayTargets];
  for (std::size_t i = 0; i < planes.n; i += kLanes) {
    const D most = load<D>(&planes.x[i]) * b.centre.x + load<D>(&planes.y[i]) * b.centre.y +
                   load<D>(&planes.z[i]) * b.centre.z + load<D>(&planes.norm[i]) * (b.reach + b.margin);
    const auto k = most > load<D>(&planes.w[i]);
    std::memcpy(keep + i, &k, sizeof(k));
  }
  return picked_where(planes, keep);
}

struct Batches {
  const std::vector<Vec3>& points;
  const std::vector<Vec3>& sites;
  const std::vector<Plane>& planes;
  Targets site_lanes, plane_lanes;
  RayFields& out;

  // Worley's F2 − F1: the two largest dot products, kept without branches (first ≥ second) in two
  // chains over alternate sites that need not wait for each other, then merged (the same two
  // values in any order).
  template <class D>
  inline __attribute__((always_inline)) D site_gap(D x, D y, D z, D r, const Picked& picked) const {
    D first[2] = {D{} - 1e300, D{} - 1e300}, second[2] = {first[0], first[0]};
    over_picked(
        picked, [&](std::size_t i, int chain) __attribute__((always_inline)) {
          const Vec3& s = sites[i];
          const D d = x * s.x + y * s.y + z * s.z;
          second[chain] = larger(second[chain], smaller(first[chain], d));
          first[chain] = larger(first[chain], d);
        });
    const D d2 = larger(smaller(first[0], first[1]), larger(second[0], second[1]));
    const D d1 = larger(first[0], first[1]);
    return (d1 - d2) / r;
  }

  // The least d / n·p so far as a fraction d / c, in two chains over alternate planes that need
  // not wait for each other, merged at the end; 1 / 1 is the radius itself.
  template <class D>
  inline __attribute__((always_inline)) D facet_cut(D x, D y, D z, D r, const Picked& picked) const {
    if (picked.n_even + picked.n_odd == 0) return r;  // r · (1 / 1), without the division
    D d_min[2] = {D{} + 1.0, D{} + 1.0}, c_min[2] = {d_min[0], d_min[0]};
    const D facing = r * 1e-9;
    over_picked(
        picked, [&](std::size_t i, int chain) __attribute__((always_inline)) {
          const Plane& q = planes[i];
          const D c = x * q.n.x + y * q.n.y + z * q.n.z;
          // A plane turned away counts as c = 0, which is never nearer (d > 0): each comparison
          // feeds one selection, which every width compiles to its own blends.
          const D facing_c = c > facing ? c : D{};
          const auto nearer = q.d * c_min[chain] < d_min[chain] * facing_c;
          d_min[chain] = nearer ? D{} + q.d : d_min[chain];
          c_min[chain] = nearer ? facing_c : c_min[chain];
        });
    const auto b_nearer = d_min[1] * c_min[0] < d_min[0] * c_min[1];
    return r * ((b_nearer ? d_min[1] : d_min[0]) / (b_nearer ? c_min[1] : c_min[0]));
  }

  // Group by group: copied into lanes (a short last group padded with its first point, whose
  // results are dropped), bounded, its targets picked, then its batches.
  template <class, class D>
  inline __attribute__((always_inline)) void run() {
    constexpr std::size_t kLanes = lanes::kDoubleLanes<D>;
    static_assert(kGroup % kLanes == 0);
    const bool gaps = !out.site_gap.empty(), cuts = !out.facet_cut.empty();
    alignas(64) double gx[kGroup], gy[kGroup], gz[kGroup], radius[kGroup], gap[kGroup], cut[kGroup];
    for (std::size_t group = 0; group < points.size(); group += kGroup) {
      const std::size_t n = std::min(kGroup, points.size() - group);
      for (std::size_t i = 0; i < kGroup; ++i) {
        const Vec3& p = points[group + (i < n ? i : 0)];
        gx[i] = p.x;
        gy[i] = p.y;
        gz[i] = p.z;
      }
      // The centre of the group's box, then the farthest point from it.
      D lo_x = load<D>(gx), hi_x = lo_x, lo_y = load<D>(gy), hi_y = lo_y, lo_z = load<D>(gz), hi_z = lo_z;
      for (std::size_t i = kLanes; i < kGroup; i += kLanes) {
        lo_x = smaller(lo_x, load<D>(gx + i)), hi_x = larger(hi_x, load<D>(gx + i));
        lo_y = smaller(lo_y, load<D>(gy + i)), hi_y = larger(hi_y, load<D>(gy + i));
        lo_z = smaller(lo_z, load<D>(gz + i)), hi_z = larger(hi_z, load<D>(gz + i));
      }
      Bound b{{0.5 * (-largest(-lo_x) + largest(hi_x)), 0.5 * (-largest(-lo_y) + largest(hi_y)),
               0.5 * (-largest(-lo_z) + largest(hi_z))}};
      D reach2 = D{};
      for (std::size_t i = 0; i < kGroup; i += kLanes) {
        const D dx = load<D>(gx + i) - b.centre.x, dy = load<D>(gy + i) - b.centre.y;
        const D dz = load<D>(gz + i) - b.centre.z;
        reach2 = larger(reach2, dx * dx + dy * dy + dz * dz);
      }
      double most = 0;
      for (std::size_t i = 0; i < kLanes; ++i) most = std::max(most, static_cast<double>(reach2[i]));
      b.reach = std::sqrt(most);
      b.margin = 1e-9 * (std::abs(b.centre.x) + std::abs(b.centre.y) + std::abs(b.centre.z) + b.reach);
      const Picked near_sites = gaps ? pick_sites<D>(site_lanes, b) : Picked{};
      const Picked near_planes = cuts ? pick_planes<D>(plane_lanes, b) : Picked{};
      for (std::size_t i = 0; i < kGroup; i += kLanes) {
        const D x = load<D>(gx + i), y = load<D>(gy + i), z = load<D>(gz + i);
        // The same sum as rock::length's dot(p, p); a square root is exact at every width.
        const D r = lanes::root(x * x + y * y + z * z);
        std::memcpy(radius + i, &r, sizeof(D));
        if (gaps) {
          const D g = site_gap(x, y, z, r, near_sites);
          std::memcpy(gap + i, &g, sizeof(D));
        }
        if (cuts) {
          const D c = facet_cut(x, y, z, r, near_planes);
          std::memcpy(cut + i, &c, sizeof(D));
        }
      }
      const auto at = static_cast<std::ptrdiff_t>(group);
      std::copy(radius, radius + n, out.radius.begin() + at);
      if (gaps) std::copy(gap, gap + n, out.site_gap.begin() + at);
      if (cuts) std::copy(cut, cut + n, out.facet_cut.begin() + at);
    }
  }
};

// For each direction, over the points in batches, without a division in the lanes: the largest
// n·p · (1/|p|), within a few units of rounding of n·p / |p|. Where no other product is near it,
// its point is the plain loop's choice; otherwise the first largest quotient among those near.
struct NearestPoints {
  const std::vector<Vec3>& points;
  const std::vector<Vec3>& directions;
  std::vector<std::size_t>& out;

  template <class, class D>
  inline __attribute__((always_inline)) void run() {
    constexpr std::size_t kLanes = lanes::kDoubleLanes<D>;
    // The points as lanes, padded at radius 0 (never chosen).
    const std::size_t padded = (points.size() + kLanes - 1) / kLanes * kLanes;
    std::vector<double> x(padded, 0.0), y(padded, 0.0), z(padded, 0.0), r(padded, 0.0), inverse(padded, 0.0);
    std::vector<double> index(padded);
    for (std::size_t v = 0; v < padded; ++v) index[v] = static_cast<double>(v);
    for (std::size_t v = 0; v < points.size(); ++v) {
      x[v] = points[v].x;
      y[v] = points[v].y;
      z[v] = points[v].z;
    }
    for (std::size_t v = 0; v < padded; v += kLanes) {
      const D px = load<D>(&x[v]), py = load<D>(&y[v]), pz = load<D>(&z[v]);
      const D length = lanes::root(px * px + py * py + pz * pz);  // rock::length's sum
      const D reciprocal = length > 0.0 ? 1.0 / length : D{};
      std::memcpy(&r[v], &length, sizeof(D));
      std::memcpy(&inverse[v], &reciprocal, sizeof(D));
    }
    for (std::size_t d = 0; d < directions.size(); ++d) {
      const Vec3 n = directions[d];
      const auto product = [&](std::size_t v) __attribute__((always_inline)) {
        const D c = (load<D>(&x[v]) * n.x + load<D>(&y[v]) * n.y + load<D>(&z[v]) * n.z) * load<D>(&inverse[v]);
        return load<D>(&r[v]) > 0.0 ? c : D{} - 2.0;
      };
      // The largest product of each lane and where it is, then of all.
      D most = D{} - 2.0, where = D{};
      for (std::size_t v = 0; v < padded; v += kLanes) {
        const D c = product(v);
        const auto more = c > most;
        most = more ? c : most;
        where = more ? load<D>(&index[v]) : where;
      }
      double m = -2, at = 0;
      for (std::size_t i = 0; i < kLanes; ++i)
        if (most[i] > m) {
          m = most[i];
          at = where[i];
        }
      out[d] = points.size();
      if (!(m > -2)) continue;
      // How many products are near the largest: usually only it, which is then the choice.
      const D floor = D{} + (m - 1e-12 * std::abs(m) - 1e-300);
      D count = D{};
      for (std::size_t v = 0; v < padded; v += kLanes) count += product(v) >= floor ? D{} + 1.0 : D{};
      double near = 0;
      for (std::size_t i = 0; i < kLanes; ++i) near += count[i];
      if (near == 1) {
        out[d] = static_cast<std::size_t>(at);
        continue;
      }
      double best = -2;
      for (std::size_t v = 0; v < points.size(); ++v)
        if (r[v] > 0 && (x[v] * n.x + y[v] * n.y + z[v] * n.z) * inverse[v] >= floor[0]) {
          const double q = dot(points[v], n) / r[v];
          if (q > best) {
            best = q;
            out[d] = v;
          }
        }
    }
  }
};

}  // namespace

RayFields ray_fields(const std::vector<Vec3>& points, const std::vector<Vec3>& sites, const std::vector<Plane>& planes,
                     Simd simd) {
  if (sites.size() == 1 || sites.size() > kMaxRayTargets || planes.size() > kMaxRayTargets)
    throw std::invalid_argument("ray_fields: sites must be none or 2 to kMaxRayTargets, planes at most kMaxRayTargets");
  RayFields out;
  out.radius.resize(points.size());
  if (!sites.empty()) out.site_gap.resize(points.size());
  if (!planes.empty()) out.facet_cut.resize(points.size());
  Batches batches{points, sites, planes, {}, {}, out};
  Targets& s = batches.site_lanes;
  s.n = sites.size();
  s.w.fill(-1e300);
  for (std::size_t i = 0; i < sites.size(); ++i) {
    s.x[i] = sites[i].x;
    s.y[i] = sites[i].y;
    s.z[i] = sites[i].z;
    s.w[i] = 0;
  }
  Targets& q = batches.plane_lanes;
  q.n = planes.size();
  q.w.fill(1e300);
  for (std::size_t i = 0; i < planes.size(); ++i) {
    q.x[i] = planes[i].n.x;
    q.y[i] = planes[i].n.y;
    q.z[i] = planes[i].n.z;
    q.w[i] = planes[i].d;
    q.norm[i] = length(planes[i].n);
  }
  lanes::dispatch(simd, batches);
  return out;
}

std::vector<std::size_t> nearest_points(const std::vector<Vec3>& points, const std::vector<Vec3>& directions,
                                        Simd simd) {
  std::vector<std::size_t> out(directions.size(), points.size());
  if (points.empty()) return out;
  NearestPoints batches{points, directions, out};
  lanes::dispatch(simd, batches);
  return out;
}

}  // namespace rock
