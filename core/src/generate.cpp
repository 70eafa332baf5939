#include "rock/generate.hpp"

#include <algorithm>
#include <cassert>

#include "rock/chip.hpp"
#include "rock/detail.hpp"
#include "rock/inflate.hpp"
#include "rock/lod.hpp"
#include "rock/noise.hpp"
#include "rock/normals.hpp"
#include "rock/shape.hpp"

namespace rock {
void roughen(Mesh& mesh, double roughness, std::uint64_t seed) {
  if (roughness <= 0) return;
  const GradientNoise noise(seed);
  const double amplitude = roughness * longest_extent(mesh);
  constexpr double kFrequency = 2.5;  // about three bumps across a unit rock in the first octave
  for (Vec3& p : mesh.positions) {
    const double r = length(p);
    const double n = noise.fbm(p.x * kFrequency + 17.3, p.y * kFrequency + 5.1, p.z * kFrequency + 11.7, 5);
    double grown = r + amplitude * n;
    if (grown < 0.25 * r) grown = 0.25 * r;  // a radius stays positive (rock/inflate.hpp)
    p = p * (grown / r);
  }
}

void scale_to_size(Mesh& mesh, double size) {
  const double extent = longest_extent(mesh);
  if (extent <= 0) return;
  const double s = size / extent;
  for (Vec3& p : mesh.positions) p = p * s;
}

void stand_up(Mesh& mesh) {
  // (x, y, z) → (z, x, y): a rotation (a cyclic permutation), exact, that puts x, where the
  // longest axis lies, up.
  for (Vec3& p : mesh.positions) p = {p.z, p.x, p.y};
}

namespace {
constexpr double kWeatheredCrease = 45;  // degrees

Mesh full_rock(const Params& params) {
  if (params.method == Method::chip) {
    ChipRock rock = chip_rock(params);  // roughened inside: it knows its corners
    Mesh mesh = std::move(rock.mesh);
    add_detail(mesh, params, rock.planes);
    if (params.pose == Pose::standing) stand_up(mesh);
    // Weathering rounds the feature edges away: then the creases are where faces still meet at an angle.
    if (params.weathering > 0) {
      mesh.creases = crease_edges(mesh, kWeatheredCrease);
    } else {
      for (const auto& [a, b] : rock.feature_edges) mesh.creases.push_back({std::min(a, b), std::max(a, b)});
      std::sort(mesh.creases.begin(), mesh.creases.end());
    }
    scale_to_size(mesh, params.size);
    return mesh;
  }
  Mesh mesh = inflate(params);
  roughen(mesh, params.roughness, params.seed);
  if (params.shape != Shape::any) fit_proportions(mesh, draw_proportions(params.shape, params.seed));
  add_detail(mesh, params, {});
  if (params.pose == Pose::standing) stand_up(mesh);
  scale_to_size(mesh, params.size);
  if (params.normals == Normals::smooth) mesh.creases = crease_edges(mesh, params.crease);
  return mesh;
}
}  // namespace

bool levels_from_hierarchy(const Params& params) {
  // Two steps of subdivision give all kMaxLod levels; inflation below three steps is a few
  // hundred triangles, which the simplifier takes.
  return params.method == Method::inflate ? params.iterations >= 3 : params.subdivisions >= 2;
}

std::vector<LodLevel> rock_lods(const Mesh& full, const Params& params, int levels) {
  std::vector<LodLevel> chain{{full, 0}};
  for (LodLevel& level : coarser_levels(full, params, levels)) chain.push_back(std::move(level));
  return chain;
}

std::vector<LodLevel> coarser_levels(const Mesh& full, const Params& params, int levels) {
  // A chipped rock's feature edges do not survive collapses; its simplified faces meet at 30° or more.
  const double crease = params.normals != Normals::smooth ? 180 : params.method == Method::chip ? 30 : params.crease;
  // A subdivided rock is its own hierarchy (rock/lod.hpp); the simplifier takes the rest. The
  // choice depends on the parameters alone, so that lod=n and the chain's level n are the same.
  // The whole rock, not one of its levels: inflation's count is exact, chipping's a bound.
  const bool whole = params.method == Method::inflate
                         ? full.triangles.size() == triangle_count(params)
                         : full.triangles.size() % (std::size_t{1} << (2 * params.subdivisions)) == 0;
  if (levels_from_hierarchy(params) && whole && levels <= kMaxLod)
    return params.method == Method::inflate ? inflated_levels(full, params.base, params.iterations, levels, crease)
                                            : hierarchy_levels_of(full, levels, crease);
  std::vector<LodLevel> chain = lod_chain(full, levels, crease);
  chain.erase(chain.begin());  // level 0, the simplifier's start
  return chain;
}

Mesh generate(const Params& params) {
  assert(!validate(params) && "generate() needs valid Params: call parse_params() or validate() first");
  Mesh mesh = full_rock(params);
  if (params.lod == 0) return mesh;
  return std::move(coarser_levels(mesh, params, params.lod).back().mesh);
}

}  // namespace rock
