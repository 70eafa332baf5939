// The detail stage (rock/detail.hpp): radial operations only.
#include "rock/detail.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "rock/noise.hpp"
#include "rock/random.hpp"

namespace rock {
namespace {

// Streams of the seed for each operation, so that turning one on changes no other.
enum Stream : std::uint64_t { kSites = 0x64657461, kCrackNoise, kBedding, kLayer, kRelief, kImpact };

constexpr int kFacetPlanes = 24;
constexpr double kMaxCut = 0.15;        // the deepest facet cut, a fraction of the extent
constexpr double kCrackDepth = 0.035;   // the deepest crevice, a fraction of the extent
constexpr double kCrackWidth = 0.06;    // of Worley's F2 − F1 on the sphere of directions
constexpr double kBeddingDepth = 0.03;  // the deepest ledge, a fraction of the extent
constexpr double kRoundWidth = 0.25;    // weathering 1 rounds over this share of the extent
// Conchoidal fracture: the deepest scoop, its reach from the point of impact and the ripples'
// spacing, as shares of the extent; the rim, over which a scoop fades out towards the face's
// edges, keeping them sharp.
constexpr double kConchDepth = 0.06;
constexpr double kConchReach = 0.45;
constexpr double kConchRing = 0.06;
constexpr double kConchRim = 0.06;
// The relief's first octave: a wavelength (two lattice cells of the noise) of half the extent.
constexpr double kFirstWavelength = 0.5;
constexpr int kMaxOctaves = 12;
// The RMS of GradientNoise::at over space (measured over 10^6 points: 0.227), so that relief is
// about the RMS of the whole field.
constexpr double kNoiseRms = 0.227;

// A fixed rotation (the quaternion (1, 2, 3, 4)/√30, exact in rationals) between octaves, so
// that their lattices do not line up.
constexpr double kTurn[3][3] = {
    {-20 / 30.0, 4 / 30.0, 22 / 30.0}, {20 / 30.0, -10 / 30.0, 20 / 30.0}, {10 / 30.0, 28 / 30.0, 4 / 30.0}};
Vec3 turn(Vec3 p) {
  return {kTurn[0][0] * p.x + kTurn[0][1] * p.y + kTurn[0][2] * p.z,
          kTurn[1][0] * p.x + kTurn[1][1] * p.y + kTurn[1][2] * p.z,
          kTurn[2][0] * p.x + kTurn[2][1] * p.y + kTurn[2][2] * p.z};
}

double smoothstep(double t) {
  t = std::clamp(t, 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

// Polynomial smooth minimum (Quilez): min(a, b) where they differ by k or more, below it by up
// to k/4 where they meet. k = 0: the exact minimum.
double smooth_min(double a, double b, double k) {
  if (!(k > 0)) return std::min(a, b);
  const double h = std::max(k - std::abs(a - b), 0.0) / k;
  return std::min(a, b) - h * h * k * 0.25;
}

// The smooth minimum of values, folded in ascending order of those within k of the least.
double smooth_min_of(std::vector<double>& values, double k) {
  std::sort(values.begin(), values.end());
  double m = values.front();
  for (std::size_t i = 1; i < values.size() && values[i] < values.front() + k; ++i) m = smooth_min(m, values[i], k);
  return m;
}

// Relief octave o: its wavelength and amplitude over `extent`, worn by weathering.
struct Octave {
  double wavelength, amplitude;
};
Octave relief_octave(const Params& p, double extent, int o) {
  const double gain = octave_gain(p.hurst);
  // Normalised over every octave there could be, so relief means the same at any resolution.
  double amplitude = p.relief * extent * std::sqrt(1 - gain * gain) / kNoiseRms, wavelength = kFirstWavelength * extent;
  for (int i = 0; i < o; ++i) {
    amplitude *= gain;
    wavelength *= 0.5;
  }
  return {wavelength, amplitude * (1 - 0.5 * p.weathering * std::min(1.0, o / 5.0))};
}

// The first octave a mesh of mean edge `edge` cannot hold: no octave shorter than 1.5 mean edges
// (three vertices a wavelength); what is finer is the normal map's.
int first_fine_octave(const Params& p, double extent, double edge) {
  int o = 0;
  while (o < kMaxOctaves && relief_octave(p, extent, o).wavelength > 1.5 * edge) ++o;
  return o;
}

// What every vertex's operations read: the rock's measures and the seeded features.
struct DetailPlan {
  const Params& p;
  double extent = 0, edge = 0;
  std::vector<Plane> chip_planes;
  std::vector<Vec3> impact;  // per chip plane: the seeded point of impact on it
  std::vector<double> ring;  // per chip plane: its ripples' spacing
  std::array<Vec3, kFacetPlanes> sites{};
  std::vector<Plane> facet_planes;
  Vec3 bedding_normal;
  double layer = 1;
  std::vector<double> octave_amplitude;  // relief · extent · gain^o · wear / norm
  GradientNoise crack_noise, bedding_noise, relief_noise;

  DetailPlan(const Mesh& mesh, const Params& params, const std::vector<Plane>& planes)
      : p(params),
        extent(longest_extent(mesh)),
        edge(mean_edge(mesh)),
        chip_planes(planes),
        crack_noise(splitmix64(params.seed ^ kCrackNoise)),
        bedding_noise(splitmix64(params.seed ^ kBedding)),
        relief_noise(splitmix64(params.seed ^ kRelief)) {
    Rng rng(params.seed, kSites);
    for (Vec3& s : sites) s = random_direction(rng);
    std::vector<double> radius;
    if (p.facets > 0)
      for (const Vec3& q : mesh.positions) radius.push_back(length(q));
    if (p.facets > 0)
      for (const Vec3& s : sites) {
        const Vec3 n = normalize(s + random_direction(rng) * 0.3);
        // Below the surface where the plane's normal meets it (the vertex nearest that ray), not
        // below its farthest point: a cut then takes a broad face off a lumpy rock, not a bump's tip.
        double nearest = -2, at = 0;
        for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
          const double r = radius[v], c = r > 0 ? dot(mesh.positions[v], n) / r : -2;
          if (c > nearest) {
            nearest = c;
            at = r;
          }
        }
        const double cut = p.facets * extent * kMaxCut * rng.uniform(0.4, 1);
        facet_planes.push_back({n, std::max(at - cut, 0.3 * at)});
      }
    if (p.conchoidal > 0) {
      Rng impacts(params.seed, kImpact);
      for (const Plane& q : chip_planes) {
        // The plane's point nearest the centre, moved along it by up to a fifth of the extent.
        const Vec3 r = random_direction(impacts);
        const Vec3 along = r - q.n * dot(r, q.n);
        impact.push_back(q.n * q.d + along * (0.2 * extent * impacts.next_unit()));
        ring.push_back(kConchRing * extent * impacts.uniform(0.7, 1.3));
      }
    }
    Rng layers(params.seed, kBedding);
    bedding_normal = normalize(Vec3{0, 1, 0} + random_direction(layers) * 0.3);
    layer = extent * layers.uniform(0.08, 0.14);
    plan_relief();
  }

  void plan_relief() {
    if (!(p.relief > 0) || !(edge > 0)) return;
    for (int o = 0, n = first_fine_octave(p, extent, edge); o < n; ++o)
      octave_amplitude.push_back(relief_octave(p, extent, o).amplitude);
  }

  double rounding() const { return p.weathering * kRoundWidth * extent; }

  // The radius along u of the smooth minimum of `r` and the planes (those facing u).
  double cut_by(const std::vector<Plane>& planes, Vec3 u, double r, double k, std::vector<double>& scratch) const {
    scratch.assign(1, r);
    for (const Plane& q : planes) {
      const double c = dot(u, q.n);
      if (c > 1e-9 && q.d < (r + k) * c) scratch.push_back(q.d / c);
    }
    return scratch.size() == 1 ? r : smooth_min_of(scratch, k);
  }

  double chip_rounding(Vec3 u, double r, std::vector<double>& scratch) const {
    if (chip_planes.empty() || !(p.weathering > 0)) return r;
    // The vertex lies on the polytope (or off it by the roughness): only the rounding moves it.
    scratch.clear();
    for (const Plane& q : chip_planes) {
      const double c = dot(u, q.n);
      if (c > 1e-9) scratch.push_back(q.d / c);
    }
    if (scratch.empty()) return r;
    const double exact = *std::min_element(scratch.begin(), scratch.end());
    return r + (smooth_min_of(scratch, rounding()) - exact);
  }

  // Conchoidal fracture along ray u at radius r: the face the ray leaves the polytope through (the
  // nearest plane along it) is scooped around its point of impact, a bowl with ripples of a
  // smooth triangle wave (polynomials only: the same with every libm), fading to nothing where
  // another face is as near (the polytope's edges stay sharp). The new radius.
  double conchoidal(Vec3 u, double r) const {
    if (impact.empty()) return r;
    double first = 1e300, second = 1e300;
    std::size_t face = 0;
    for (std::size_t i = 0; i < chip_planes.size(); ++i) {
      const double c = dot(u, chip_planes[i].n);
      if (!(c > 1e-9)) continue;
      const double t = chip_planes[i].d / c;
      if (t < first) {
        second = first;
        first = t;
        face = i;
      } else if (t < second) {
        second = t;
      }
    }
    if (first == 1e300) return r;
    const Plane& q = chip_planes[face];
    const Vec3 on = u * first;  // where the ray meets the face
    const double reach = kConchReach * extent, rho = length(on - impact[face]);
    if (!(rho < reach)) return r;
    const double w = rho / ring[face], fraction = w - std::floor(w);
    const double tri = 1 - 4 * std::abs(fraction - 0.5);  // −1 … 1
    const double ripple = tri * (1.5 - 0.5 * tri * tri);  // smoothed: flat at its crests
    const double fall = 1 - rho / reach;
    // Never above the fracture plane: a conchoidal face is a hollow, its ripples inside it.
    const double depth = p.conchoidal * kConchDepth * extent * fall * std::max(0.6 * fall + 0.4 * ripple, 0.0);
    const double rim = smoothstep((second - first) / (kConchRim * extent));
    // Along the ray, a face's depth is depth / cos; never more than twice it where the ray grazes.
    const double c = std::max(dot(u, q.n), 0.5);
    return r - depth * rim / c;
  }

  double crevice(Vec3 u, Vec3 q) const {
    if (!(p.cracks > 0)) return 0;
    double d1 = -2, d2 = -2;
    for (const Vec3& s : sites) {
      const double d = dot(u, s);
      if (d > d1) {
        d2 = d1;
        d1 = d;
      } else if (d > d2) {
        d2 = d;
      }
    }
    const double t = std::min((d1 - d2) / kCrackWidth, 1.0);
    const double f = 3 / extent;
    const double along = std::clamp(0.45 + 2 * crack_noise.at(q.x * f, q.y * f, q.z * f), 0.0, 1.0);
    return p.cracks * kCrackDepth * extent * along * (1 - t) * (1 - t);
  }

  double ledge(Vec3 q) const {
    if (!(p.bedding > 0)) return 0;
    const double f = 2 / extent;
    const double s = dot(q, bedding_normal) / layer + 0.35 * bedding_noise.at(q.x * f, q.y * f, q.z * f);
    const double m = std::floor(s), in = s - m;
    const auto hardness = [&](double i) {
      return unit_at(p.seed, kLayer, static_cast<std::uint64_t>(static_cast<std::int64_t>(i)));
    };
    const double recess = hardness(m - 1) + (hardness(m) - hardness(m - 1)) * smoothstep(in / 0.2);
    const double a = std::max(0.0, 1 - in / 0.12), b = std::max(0.0, 1 - (1 - in) / 0.12);
    return p.bedding * kBeddingDepth * extent * (0.6 * (a * a + b * b) + recess);
  }

  double relief(Vec3 q) const {
    double sum = 0, f = 2 / (kFirstWavelength * extent);  // lattice cells per unit
    Vec3 x = q;
    for (std::size_t o = 0; o < octave_amplitude.size(); ++o) {
      const double shift = 7.3 * static_cast<double>(o + 1);
      sum += octave_amplitude[o] * relief_noise.at(x.x * f + shift, x.y * f + 2 * shift, x.z * f + 3 * shift);
      x = turn(x);
      f *= 2;
    }
    return sum;
  }

  // The vertex's new radius.
  double radius(Vec3 q, std::vector<double>& scratch) const {
    const double r0 = length(q);
    if (!(r0 > 0)) return r0;
    const Vec3 u = q * (1 / r0);
    double r = conchoidal(u, chip_rounding(u, r0, scratch));
    if (!facet_planes.empty()) r = cut_by(facet_planes, u, r, rounding(), scratch);
    r -= crevice(u, q) + ledge(q);
    r += relief(q);
    return std::max(r, 0.2 * r0);  // a radius stays positive
  }
};

}  // namespace

bool has_detail(const Params& p) {
  return p.relief > 0 || p.facets > 0 || p.cracks > 0 || p.bedding > 0 ||
         (p.method == Method::chip && (p.weathering > 0 || p.conchoidal > 0));
}

FineRelief fine_relief(const Params& p, double edge) {
  if (!(p.relief > 0) || !(edge > 0)) return {};
  const Octave o = relief_octave(p, p.size, first_fine_octave(p, p.size, edge));
  return {o.wavelength, o.amplitude, octave_gain(p.hurst)};
}

double octave_gain(double hurst) {
  // 2^−h = e^(−h ln 2), the series summed to below 1e-17 for h in 0 … 1.
  constexpr double kLn2 = 0.6931471805599453;
  const double x = -hurst * kLn2;
  double term = 1, sum = 1;
  for (int n = 1; n < 24; ++n) {
    term *= x / n;
    sum += term;
  }
  return sum;
}

void add_detail(Mesh& mesh, const Params& params, const std::vector<Plane>& planes) {
  if (!has_detail(params)) return;
  const DetailPlan plan(mesh, params, planes);
  std::vector<double> scratch;
  for (Vec3& q : mesh.positions) {
    const double r0 = length(q);
    if (r0 > 0) q = q * (plan.radius(q, scratch) / r0);
  }
}

}  // namespace rock
