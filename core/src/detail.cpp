// The detail stage (rock/detail.hpp): radial operations only.
#include "rock/detail.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "rock/octave_noise.hpp"
#include "rock/random.hpp"
#include "rock/ray_batches.hpp"
#include "simd_lanes.hpp"

namespace rock {
namespace {

// Streams of the seed for each operation, so that turning one on changes no other.
enum Stream : std::uint64_t { kSites = 0x64657461, kCrackNoise, kBedding, kLayer, kRelief, kImpact };

constexpr int kFacetPlanes = 24;
// The vertices a facet plane's support is found among on an inflated rock: an icosahedron's
// after 4 subdivisions (about 4° apart), and the first of any finer inflated rock.
constexpr std::size_t kSupportSample = 2562;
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
// The RMS of GradientNoise::at over space (measured over 10^6 points: 0.227): the scale the
// crevices' and the bedding's noise were tuned at before they moved to rock/octave_noise.hpp
// (0.270), kept so that they vary as much; the bump (materials.glsl) still reads an octave's
// amplitude as a factor of that noise, so it keeps its look.
constexpr double kGradientNoiseRms = 0.227;
constexpr double kRescale = kGradientNoiseRms / OctaveNoise::kRms;

// A fixed rotation (the quaternion (1, 2, 3, 4)/√30, exact in rationals) between octaves, so
// that their lattices do not line up: octave o is turned by its o-th power.
constexpr double kTurn[3][3] = {
    {-20 / 30.0, 4 / 30.0, 22 / 30.0}, {20 / 30.0, -10 / 30.0, 20 / 30.0}, {10 / 30.0, 28 / 30.0, 4 / 30.0}};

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

// The smooth minimum of values[0, n), folded in ascending order of those within k of the least
// (only they are sorted: usually one or two). Reorders the values.
double smooth_min_of(double* values, std::size_t n, double k) {
  const double least = *std::min_element(values, values + n);
  if (!(k > 0)) return least;  // the fold of exact minima
  std::size_t near = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (values[i] < least + k) values[near++] = values[i];
  if (near == 2 && values[1] < values[0]) std::swap(values[0], values[1]);  // the usual case
  if (near > 2) std::sort(values, values + near);
  double m = values[0];
  for (std::size_t i = 1; i < near; ++i) m = smooth_min(m, values[i], k);
  return m;
}

// A vertex's new radius from r0, its radius before the stage, the radius the polytope and the
// facet planes leave along its ray (`cut`) and its fields (T a double or lanes of them: one
// formula for both): the crevice, `crack_depth` deep where the gap between two cells is 0, fading
// out by kCrackWidth, shallower where its noise is low, and the ledge sink it; the relief moves it;
// it stays above a fifth of r0.
template <class T>
inline __attribute__((always_inline)) T new_radius(T r0, T cut, T gap, T crack, T ledge, T relief, double crack_depth) {
  using lanes::larger, lanes::smaller;
  const T zero = T{} + 0.0, one = T{} + 1.0;
  const T t = smaller(gap / kCrackWidth, one);
  const T along = smaller(larger(0.45 + crack, zero), one);
  const T crevice = crack_depth * along * (one - t) * (one - t);
  return larger(cut - (crevice + ledge) + relief, 0.2 * r0);
}

// Relief octave o: its wavelength and RMS amplitude over `extent`, worn by weathering.
struct Octave {
  double wavelength, amplitude;
};
Octave relief_octave(const Params& p, double extent, int o) {
  const double gain = octave_gain(p.hurst);
  // Normalised over every octave there could be, so relief (the RMS of the whole field) means
  // the same at any resolution.
  double amplitude = p.relief * extent * std::sqrt(1 - gain * gain), wavelength = kFirstWavelength * extent;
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
  OctaveNoise relief_noise;   // the octaves the mesh can hold
  OctaveNoise crack_noise;    // along the crevices: 2 · noise at 3 cells an extent
  OctaveNoise bedding_noise;  // the beds' waviness: 0.35 · noise at 2 cells an extent

  DetailPlan(const Mesh& mesh, const Params& params, const std::vector<Plane>& planes)
      : p(params),
        extent(longest_extent(mesh)),
        edge(params.relief > 0 ? mean_edge(mesh) : 0),  // only the relief's band limit reads it
        chip_planes(planes),
        relief_noise(splitmix64(params.seed ^ kRelief), relief_octaves()),
        crack_noise(splitmix64(params.seed ^ kCrackNoise), one_octave(p.cracks > 0, 3 / extent, 2)),
        bedding_noise(splitmix64(params.seed ^ kBedding), one_octave(p.bedding > 0, 2 / extent, 0.35)) {
    Rng rng(params.seed, kSites);
    for (Vec3& s : sites) s = random_direction(rng);
    // An inflated rock is sampled at its first vertices: a coarse level, evenly spread (each
    // step appends its midpoints), so every finer level finds the same. A chipped rock's first
    // vertices are its polytope's corners and its large faces' midpoints, which would miss a
    // face's support: all of them.
    const std::size_t sample =
        p.method == Method::inflate ? std::min(mesh.positions.size(), kSupportSample) : mesh.positions.size();
    if (p.facets > 0) {
      std::vector<Vec3> normals;
      std::vector<double> cuts;
      for (const Vec3& s : sites) {
        normals.push_back(normalize(s + random_direction(rng) * 0.3));
        cuts.push_back(p.facets * extent * kMaxCut * rng.uniform(0.4, 1));
      }
      // Below the surface where the plane's normal meets it (the vertex nearest that ray), not
      // below its farthest point: a cut then takes a broad face off a lumpy rock, not a bump's tip.
      const std::vector<Vec3> candidates(mesh.positions.begin(),
                                         mesh.positions.begin() + static_cast<std::ptrdiff_t>(sample));
      const std::vector<std::size_t> nearest = nearest_points(candidates, normals);
      for (std::size_t i = 0; i < normals.size(); ++i) {
        const double at = nearest[i] < sample ? length(candidates[nearest[i]]) : 0;
        facet_planes.push_back({normals[i], std::max(at - cuts[i], 0.3 * at)});
      }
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
  }

  // A single octave, noise(f·p) · amplitude, when `on`; none otherwise.
  static std::vector<NoiseOctave> one_octave(bool on, double f, double amplitude) {
    if (!on) return {};
    NoiseOctave q{};
    for (int i = 0; i < 3; ++i) q.m[i][i] = static_cast<float>(f);
    q.amplitude = static_cast<float>(amplitude * kRescale);
    return {q};
  }

  // Octave o at the point T^o·p·f_o + shift_o: T the fixed turn, f_o two lattice cells a
  // wavelength, the shifts apart so that no two octaves' lattices meet at the origin.
  std::vector<NoiseOctave> relief_octaves() const {
    std::vector<NoiseOctave> octaves;
    if (!(p.relief > 0) || !(edge > 0)) return octaves;
    double turned[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};  // T^o
    for (int o = 0, n = first_fine_octave(p, extent, edge); o < n; ++o) {
      const Octave octave = relief_octave(p, extent, o);
      const double f = 2 / octave.wavelength, shift = 7.3 * (o + 1);
      NoiseOctave q{};
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) q.m[i][j] = static_cast<float>(turned[i][j] * f);
        q.shift[i] = static_cast<float>((i + 1) * shift);
      }
      q.amplitude = static_cast<float>(octave.amplitude / OctaveNoise::kRms);
      octaves.push_back(q);
      double next[3][3];
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          next[i][j] = kTurn[i][0] * turned[0][j] + kTurn[i][1] * turned[1][j] + kTurn[i][2] * turned[2][j];
      std::copy(&next[0][0], &next[0][0] + 9, &turned[0][0]);
    }
    return octaves;
  }

  double rounding() const { return p.weathering * kRoundWidth * extent; }

  // The radius along u of the smooth minimum of `r` and the planes (those facing u).
  // The facet planes are kFacetPlanes at most.
  double cut_by(const std::vector<Plane>& planes, Vec3 u, double r, double k) const {
    // Which planes cut the ray follows no pattern a branch predictor learns: gathered without
    // branches, the divisions only for those.
    std::array<double, kFacetPlanes + 1> d, c;
    std::size_t n = 0;
    for (const Plane& q : planes) {
      c[n] = dot(u, q.n);
      d[n] = q.d;
      n += static_cast<std::size_t>(c[n] > 1e-9) & static_cast<std::size_t>(q.d < (r + k) * c[n]);
    }
    if (n == 0) return r;
    std::array<double, kFacetPlanes + 1> t;
    t[0] = r;
    for (std::size_t i = 0; i < n; ++i) t[i + 1] = d[i] / c[i];
    return smooth_min_of(t.data(), n + 1, k);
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
    return r + (smooth_min_of(scratch.data(), scratch.size(), rounding()) - exact);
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

  // The deepest crevice, where the gap is 0 (new_radius).
  double crack_depth() const { return p.cracks * kCrackDepth * extent; }

  // Whether the facet planes' cut is the exact minimum along the untouched ray (no polytope to
  // round or scoop first, no weathering to smooth it): then ray_fields makes it in batches.
  bool cuts_in_batches() const { return !facet_planes.empty() && chip_planes.empty() && !(rounding() > 0); }

  double ledge(Vec3 q, double noise) const {
    if (!(p.bedding > 0)) return 0;
    const double s = dot(q, bedding_normal) / layer + noise;
    const double m = std::floor(s), in = s - m;
    const auto hardness = [&](double i) {
      return unit_at(p.seed, kLayer, static_cast<std::uint64_t>(static_cast<std::int64_t>(i)));
    };
    const double recess = hardness(m - 1) + (hardness(m) - hardness(m - 1)) * smoothstep(in / 0.2);
    const double a = std::max(0.0, 1 - in / 0.12), b = std::max(0.0, 1 - (1 - in) / 0.12);
    return p.bedding * kBeddingDepth * extent * (0.6 * (a * a + b * b) + recess);
  }

  // Whether a vertex's radius depends on the polytope (rounded or scooped) or on facets weathered
  // round; otherwise the fields give it alone.
  bool cuts_by_ray() const { return !chip_planes.empty() || (!facet_planes.empty() && !cuts_in_batches()); }

  // The radius along q's ray that the polytope and the facet planes leave (cuts_by_ray()), of
  // those planes the ones `near` it (planes_near).
  double cut_radius(Vec3 q, double r0, const std::vector<Plane>& near, std::vector<double>& scratch) const {
    const Vec3 u = q * (1 / r0);
    const double r = conchoidal(u, chip_rounding(u, r0, scratch));
    return facet_planes.empty() ? r : cut_by(near, u, r, rounding());
  }

  // The facet planes that cut_by could gather for a vertex of points[begin, end): n·u > d / (r + k)
  // somewhere, with r at most the vertex's radius r0 (rounding and scooping only lower it), so
  // n·p > d · r0 / (r0 + k), least at the group's least radius; n·p bounded over a sphere about
  // the centre of the group's box, widened far beyond rounding. The others would be dropped for every
  // vertex of the group, so leaving them out changes no bit.
  std::vector<Plane> planes_near(const std::vector<Vec3>& points, const std::vector<double>& radius, std::size_t begin,
                                 std::size_t end) const {
    Vec3 lo = points[begin], hi = lo;
    double least = 1e300;
    for (std::size_t v = begin; v < end; ++v) {
      lo = {std::min(lo.x, points[v].x), std::min(lo.y, points[v].y), std::min(lo.z, points[v].z)};
      hi = {std::max(hi.x, points[v].x), std::max(hi.y, points[v].y), std::max(hi.z, points[v].z)};
      if (radius[v] > 0) least = std::min(least, radius[v]);
    }
    const Vec3 centre = (lo + hi) * 0.5;
    double reach2 = 0;
    for (std::size_t v = begin; v < end; ++v) {
      const Vec3 d = points[v] - centre;
      reach2 = std::max(reach2, dot(d, d));
    }
    const double reach = std::sqrt(reach2), margin = 1e-9 * (length(centre) + reach);
    const double share = least / (least + rounding()) * (1 - 1e-9);
    std::vector<Plane> near;
    for (const Plane& q : facet_planes)  // unit normals
      if (dot(q.n, centre) + (reach + margin) > q.d * share) near.push_back(q);
    return near;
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
  return {o.wavelength, o.amplitude / kGradientNoiseRms, octave_gain(p.hurst)};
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

// Where the fields alone give every vertex's radius (DetailPlan::cuts_by_ray() false, no
// bedding): new_radius in batches of D's lanes, each point scaled along its ray.
struct FieldRadii {
  std::vector<Vec3>& points;
  const RayFields& rays;
  const std::vector<float>&relief, &crack;
  double crack_depth;

  template <class, class D>
  inline __attribute__((always_inline)) void run() {
    constexpr std::size_t kLanes = lanes::kDoubleLanes<D>;
    using Floats = typename lanes::DoubleLanes<D>::Floats;
    static_assert(sizeof(Vec3) == 3 * sizeof(double));
    const auto doubles = [&](const std::vector<double>& field, std::size_t begin, D otherwise)
        __attribute__((always_inline)) {
      return field.empty() ? otherwise : lanes::load<D>(field.data() + begin);
    };
    const auto floats = [&](const std::vector<float>& field, std::size_t begin) __attribute__((always_inline)) {
      Floats f{};
      if (!field.empty()) std::memcpy(&f, field.data() + begin, sizeof(f));
      return __builtin_convertvector(f, D);
    };
    for (std::size_t begin = 0; begin < points.size(); begin += kLanes) {
      const std::size_t n = std::min(kLanes, points.size() - begin);
      D r0 = D{} + 1.0, cut = r0, gap = r0, dent = D{} + 0.0, rise = dent;  // padding: 1, 1, 1, 0, 0
      if (n == kLanes) {
        r0 = lanes::load<D>(rays.radius.data() + begin);
        cut = doubles(rays.facet_cut, begin, r0);
        gap = doubles(rays.site_gap, begin, D{} + 1.0);
        dent = floats(crack, begin);
        rise = floats(relief, begin);
      } else {
        // Absent fields read as none: no gap's crevice, the radius uncut, no relief.
        const auto value = [](const auto& field, std::size_t v, double otherwise) {
          return field.empty() ? otherwise : static_cast<double>(field[v]);
        };
        for (std::size_t i = 0; i < n; ++i) {
          const std::size_t v = begin + i;
          r0[i] = rays.radius[v];
          cut[i] = value(rays.facet_cut, v, r0[i]);
          gap[i] = value(rays.site_gap, v, 1);
          dent[i] = value(crack, v, 0);
          rise[i] = value(relief, v, 0);
        }
      }
      D scale = new_radius(r0, cut, gap, dent, D{} + 0.0, rise, crack_depth) / r0;
      scale = r0 > 0 ? scale : D{} + 1.0;  // a point at the centre stays there
      if (n < kLanes) {
        for (std::size_t i = 0; i < n; ++i) points[begin + i] = points[begin + i] * static_cast<double>(scale[i]);
        continue;
      }
      // The batch's points as bytes (Vec3 is three doubles, copied whole): three vectors of coordinates.
      D parts[3];
      std::memcpy(parts, points.data() + begin, sizeof(parts));
      parts[0] *= lanes::spread<0>(scale);
      parts[1] *= lanes::spread<1>(scale);
      parts[2] *= lanes::spread<2>(scale);
      std::memcpy(points.data() + begin, parts, sizeof(parts));
    }
  }
};

void add_detail(Mesh& mesh, const Params& params, const std::vector<Plane>& planes) {
  if (!has_detail(params)) return;
  const DetailPlan plan(mesh, params, planes);
  std::vector<Vec3>& points = mesh.positions;
  // Every field over every vertex at once, in batches (rock/octave_noise.hpp, rock/ray_batches.hpp).
  const std::vector<Vec3> sites =
      params.cracks > 0 ? std::vector<Vec3>(plan.sites.begin(), plan.sites.end()) : std::vector<Vec3>();
  const RayFields rays = ray_fields(points, sites, plan.cuts_in_batches() ? plan.facet_planes : std::vector<Plane>());
  const auto field = [&](const OctaveNoise& noise) { return noise.empty() ? std::vector<float>() : noise.sum(points); };
  const std::vector<float> relief = field(plan.relief_noise), bedding = field(plan.bedding_noise);
  // The crevices' noise only where there is a crevice (within kCrackWidth of a cell's border),
  // those vertices gathered without branches.
  std::vector<float> crack;
  if (!plan.crack_noise.empty()) {
    std::vector<std::uint32_t> near(points.size());
    std::size_t n = 0;
    for (std::size_t v = 0; v < points.size(); ++v) {
      near[n] = static_cast<std::uint32_t>(v);
      n += static_cast<std::size_t>(rays.site_gap[v] < kCrackWidth);
    }
    std::vector<Vec3> at(n);
    for (std::size_t i = 0; i < n; ++i) at[i] = points[near[i]];
    const std::vector<float> sums = plan.crack_noise.sum(at);
    crack.assign(points.size(), 0.0f);
    for (std::size_t i = 0; i < n; ++i) crack[near[i]] = sums[i];
  }
  if (!plan.cuts_by_ray() && bedding.empty()) {
    FieldRadii batches{points, rays, relief, crack, plan.crack_depth()};
    lanes::dispatch(Simd::best, batches);
    return;
  }
  const auto at = [](const auto& f, std::size_t v, double otherwise) {
    return f.empty() ? otherwise : static_cast<double>(f[v]);
  };
  // Vertex by vertex, in groups of neighbours (consecutive vertices, as in rock/ray_batches.hpp),
  // each cut only by the facet planes that can reach one of its group.
  constexpr std::size_t kNeighbours = 32;
  std::vector<double> scratch;
  std::vector<Plane> near;
  for (std::size_t v = 0; v < points.size(); ++v) {
    if (v % kNeighbours == 0 && plan.cuts_by_ray() && !plan.facet_planes.empty())
      near = plan.planes_near(points, rays.radius, v, std::min(v + kNeighbours, points.size()));
    const double r0 = rays.radius[v];
    if (!(r0 > 0)) continue;
    const Vec3 q = points[v];
    const double cut = plan.cuts_by_ray() ? plan.cut_radius(q, r0, near, scratch) : at(rays.facet_cut, v, r0);
    const double r = new_radius(r0, cut, at(rays.site_gap, v, 1), at(crack, v, 0), plan.ledge(q, at(bedding, v, 0)),
                                at(relief, v, 0), plan.crack_depth());
    points[v] = q * (r / r0);
  }
}

}  // namespace rock
