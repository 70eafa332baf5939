// Sphere inflation: Söderlund, "Procedural Modeling of Rocks" (2015), section 3.2; the contract of
// this file is in rock/inflate.hpp.
//
// Subdivision keeps, for every half-edge, its twin (the same edge seen from the neighbouring
// triangle). That makes "one midpoint per edge" (section 4.1: doubled vertices with different
// random values tear holes) an array lookup instead of a hash map, so a step costs O(F) with
// sequential memory access, and the twins of the children follow from the parents' by rule.
//
// That topology (which edge each new vertex halves, and the final triangles) depends only on
// the base solid and the number of steps, never on the seed or on how vertices move; so it is
// made once per (base, iterations) up to kSharedIterations and shared by every rock after it,
// which then only places its vertices.
#include "rock/inflate.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <memory>
#include <mutex>

#include "rock/random.hpp"

namespace rock {
namespace {

// Streams of the counter-based random draws (rock/random.hpp).
enum Stream : std::uint64_t { kBaseY = 1, kBaseZ, kMidpoint };

// twin[3t+i] = 3n+j: edge i of triangle t (from corner i to corner i+1) is edge j of triangle n.
std::vector<std::uint32_t> find_twins(const std::vector<Triangle>& tris) {
  std::vector<std::uint32_t> twin(3 * tris.size(), UINT32_MAX);
  for (std::uint32_t t = 0; t < tris.size(); ++t)
    for (std::uint32_t i = 0; i < 3; ++i)
      for (std::uint32_t n = 0; n < tris.size(); ++n)
        for (std::uint32_t j = 0; j < 3; ++j)
          if (tris[t][i] == tris[n][(j + 1) % 3] && tris[t][(i + 1) % 3] == tris[n][j]) twin[3 * t + i] = 3 * n + j;
  return twin;
}

double lerp(Interval v, double t) { return v.lo + (v.hi - v.lo) * t; }

// Places new vertices (eq. 2–5 with the per-axis vector scaling) for one recursion step.
class MidpointPlacer {
 public:
  MidpointPlacer(const Params& p, int step)
      : p_(p),
        key_(splitmix64(p.seed ^ (kMidpoint * 0xd1b54a32d192ed03ull))),
        // s = 1/step under recursive smoothing (eq. 5); phase 2 grows half as much.
        factor_((p.smoothing ? 1.0 / step : 1.0) * (step <= p.phase1 ? 1.0 : 0.5)) {}

  // Vertex `id` on the edge a–b. It moves along the ray of the midpoint m from radius r to
  // r + M·s·R·strength·w with w = |d ⊙ (1, ry, rz)|, d = m/r. Written as one scale of m,
  // 1 + grow·|m ⊙ (1, ry, rz)| / r², it needs two square roots and one division.
  Vec3 operator()(Vec3 a, Vec3 b, std::uint32_t id) const {
    // One hash gives the three draws R, ry, rz as 21-bit fractions: fine enough for a random
    // factor, identical everywhere, and independent of the order vertices are made in.
    const std::uint64_t h = splitmix64(key_ + id);
    constexpr double kUnit = 0x1.0p-21;
    const double R = lerp(p_.growth, static_cast<double>(h >> 43) * kUnit);
    const double ry = lerp(p_.squash_y, static_cast<double>((h >> 22) & 0x1fffff) * kUnit);
    const double rz = lerp(p_.squash_z, static_cast<double>((h >> 1) & 0x1fffff) * kUnit);

    const Vec3 m = (a + b) * 0.5;
    const double r2 = dot(m, m);
    const double movement = p_.movement == Movement::half ? (1.0 - std::sqrt(r2)) * 0.5 : length(a - b) * p_.k;
    const double scaled = length({m.x, m.y * ry, m.z * rz});  // r · w
    double scale = 1.0 + movement * factor_ * R * scaled / r2;
    // Half-distance movement is negative only for a midpoint outside the unit sphere, which the
    // base distortion (factors ≤ 1) never makes; still, a radius must stay positive.
    if (scale < 0.5) scale = 0.5;
    return m * scale;
  }

 private:
  const Params& p_;
  std::uint64_t key_;
  double factor_;
};

// What subdividing a base solid `iterations` times makes, apart from positions: for the i-th new
// vertex (vertex base_vertices + i), the two ends of the edge it halves, step by step; where each
// step's vertices end; and the final triangles.
struct Subdivision {
  std::vector<std::array<std::uint32_t, 2>> ends;
  std::vector<std::size_t> made_by;  // made_by[s]: new vertices after step s (made_by[0] = 0)
  std::vector<Triangle> triangles;
};

Subdivision subdivide(const Mesh& base, int iterations) {
  Subdivision out;
  out.triangles = base.triangles;
  out.made_by.push_back(0);
  const auto base_vertices = static_cast<std::uint32_t>(base.positions.size());
  std::vector<std::uint32_t> twin = find_twins(out.triangles);
  std::vector<std::uint32_t> mid;
  std::vector<Triangle> next_tris;
  std::vector<std::uint32_t> next_twin;
  out.ends.reserve((out.triangles.size() * 3 / 2) * ((std::size_t{1} << (2 * iterations)) - 1) / 3);
  for (int s = 1; s <= iterations; ++s) {
    const bool last = s == iterations;  // the last step needs no twins for a next one
    const std::size_t F = out.triangles.size();
    mid.assign(3 * F, 0);
    next_tris.resize(4 * F);
    next_twin.resize(last ? 0 : 12 * F);
    for (std::uint32_t t = 0; t < F; ++t) {
      const Triangle& tri = out.triangles[t];
      std::uint32_t m[3];
      for (std::uint32_t i = 0; i < 3; ++i) {
        const std::uint32_t h = 3 * t + i, tw = twin[h];
        if (tw / 3 < t) {
          m[i] = mid[tw];  // the neighbour already made this edge's midpoint
        } else {
          m[i] = base_vertices + static_cast<std::uint32_t>(out.ends.size());
          out.ends.push_back({tri[i], tri[(i + 1) % 3]});
        }
        mid[h] = m[i];
      }
      // Children: corner child i = (corner i, m[i], m[i-1]); child 3 = the centre (m0, m1, m2).
      const std::uint32_t c = 4 * t;
      next_tris[c + 0] = {tri[0], m[0], m[2]};
      next_tris[c + 1] = {m[0], tri[1], m[1]};
      next_tris[c + 2] = {m[2], m[1], tri[2]};
      next_tris[c + 3] = {m[0], m[1], m[2]};
      if (last) continue;
      // Parent edge i splits into a first half (child i, edge i) and a second half
      // (child i+1, edge i); the first half of an edge is the twin of the second half of its
      // twin edge, and vice versa. Inner edges pair child i's edge i+1 with the centre's edge i+2.
      for (std::uint32_t i = 0; i < 3; ++i) {
        const std::uint32_t tw = twin[3 * t + i], n = tw / 3, j = tw % 3;
        const std::uint32_t first = 3 * (c + i) + i, second = 3 * (c + (i + 1) % 3) + i;
        next_twin[first] = 3 * (4 * n + (j + 1) % 3) + j;
        next_twin[second] = 3 * (4 * n + j) + j;
        const std::uint32_t inner = 3 * (c + i) + (i + 1) % 3, centre = 3 * (c + 3) + (i + 2) % 3;
        next_twin[inner] = centre;
        next_twin[centre] = inner;
      }
    }
    out.made_by.push_back(out.ends.size());
    out.triangles.swap(next_tris);
    twin.swap(next_twin);
  }
  return out;
}

// Shared subdivisions, made on first use (thread-safe) and kept for the process: up to 6 steps,
// all four bases, 3.7 MiB at most (icosa at 6 steps: 81,920 triangles, 40,950 new vertices, 1.3 MB).
// Deeper ones are made per rock (nothing here): they are large, and the rest of such a rock's
// work dwarfs them.
constexpr int kSharedIterations = 6;

const Subdivision* shared_subdivision(Base base, int iterations) {
  if (iterations > kSharedIterations) return nullptr;
  struct Slot {
    std::once_flag made;
    std::unique_ptr<const Subdivision> value;
  };
  static Slot slots[4][kSharedIterations + 1];
  Slot& slot = slots[static_cast<int>(base)][iterations];
  std::call_once(slot.made,
                 [&] { slot.value = std::make_unique<const Subdivision>(subdivide(base_solid(base), iterations)); });
  return slot.value.get();
}

// The subdivision of `base` by `steps`: shared, or made here into `own`.
const Subdivision& subdivision_of(Base base, int steps, Subdivision& own) {
  if (const Subdivision* shared = shared_subdivision(base, steps)) return *shared;
  own = subdivide(base_solid(base), steps);
  return own;
}

}  // namespace

std::vector<Triangle> inflation_triangles(Base base, int steps) {
  Subdivision own;
  return subdivision_of(base, steps, own).triangles;
}

std::vector<std::array<std::uint32_t, 3>> inflation_midpoints(Base base, int step) {
  Subdivision own;
  const Subdivision& sub = subdivision_of(base, step, own);
  const auto base_vertices = static_cast<std::uint32_t>(base_solid(base).positions.size());
  std::vector<std::array<std::uint32_t, 3>> out;
  for (std::size_t i = sub.made_by[step - 1]; i < sub.made_by[step]; ++i)
    out.push_back({sub.ends[i][0], sub.ends[i][1], base_vertices + static_cast<std::uint32_t>(i)});
  return out;
}

Mesh inflate(const Params& p) {
  Mesh mesh = base_solid(p.base);
  for (std::uint32_t v = 0; v < mesh.positions.size(); ++v) {
    Vec3& q = mesh.positions[v];
    q.y *= p.squash_y.lo + (p.squash_y.hi - p.squash_y.lo) * unit_at(p.seed, kBaseY, v);
    q.z *= p.squash_z.lo + (p.squash_z.hi - p.squash_z.lo) * unit_at(p.seed, kBaseZ, v);
  }
  const int steps = std::max(p.iterations, 0);  // Params from validate() have 0 … 8
  const Subdivision* shared = shared_subdivision(p.base, steps);
  Subdivision own;  // a deeper rock's own, whose triangles it then takes instead of copying
  if (!shared) own = subdivide(mesh, steps);
  const Subdivision& sub = shared ? *shared : own;
  const std::size_t base_vertices = mesh.positions.size();
  mesh.positions.resize(base_vertices + sub.ends.size());
  Vec3* out = mesh.positions.data();
  // One tight loop per step over its new vertices; a step reads only vertices made before it.
  for (int s = 1; s <= steps; ++s) {
    const MidpointPlacer place(p, s);
    for (std::size_t i = sub.made_by[s - 1]; i < sub.made_by[s]; ++i) {
      const auto id = static_cast<std::uint32_t>(base_vertices + i);
      out[id] = place(out[sub.ends[i][0]], out[sub.ends[i][1]], id);
    }
  }
  assert(sub.triangles.size() == mesh.triangles.size() << (2 * steps));
  mesh.triangles = shared ? shared->triangles : std::move(own.triangles);
  return mesh;
}

}  // namespace rock
