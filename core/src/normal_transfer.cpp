// High-to-low normal transfer by central projection (rock/normal_transfer.hpp).
#include "rock/normal_transfer.hpp"

#include <algorithm>
#include <cmath>

#include "rock/normals.hpp"
#include "rock/occlusion.hpp"
#include "rock/topology.hpp"

namespace rock {

namespace {

// The finer rock's parameters and triangles: level 0 of `served` refined while it has at most
// `most` triangles, counting from `level0` (level 0's triangles) for chipping, whose count the
// parameters only bound; inflation's count is exact.
std::pair<Params, std::uint64_t> refined(const Params& served, std::uint64_t level0, std::uint64_t most) {
  Params source = served;
  source.lod = 0;
  source.lods = false;
  const bool chip = served.method == Method::chip;
  int& resolution = chip ? source.subdivisions : source.iterations;
  const int finest = chip ? 4 : 8;  // the schema's ranges
  std::uint64_t triangles = chip ? level0 : triangle_count(source);
  while (resolution < finest && triangles * 4 <= most) {
    ++resolution;
    triangles *= 4;
  }
  return {source, triangles};
}

std::uint64_t most_source_triangles(const Params& served) { return bake_source_limit(texture_pixels(served.textures)); }

}  // namespace

std::uint64_t bake_source_limit(int pixels) {
  const auto side = static_cast<std::uint64_t>(std::max(pixels, 0));
  return std::min<std::uint64_t>(side * side / 2, kMaxBakeSourceTriangles);
}

std::optional<BakeSource> bake_source(const Params& served, std::uint64_t served_triangles) {
  if (texture_pixels(served.textures) == 0) return std::nullopt;
  // A level's triangles are about level 0's over 2^lod.
  const std::uint64_t level0 = served_triangles << std::max(served.lod, 0);
  const auto [source, triangles] = refined(served, level0, most_source_triangles(served));
  if (served.lod == 0 && source.iterations == served.iterations && source.subdivisions == served.subdivisions)
    return std::nullopt;
  return BakeSource{source, triangles};
}

std::uint64_t bake_source_triangles_at_most(const Params& served) {
  if (texture_pixels(served.textures) == 0) return 0;
  Params level0 = served;
  level0.lod = 0;
  if (served.method == Method::inflate)  // exact
    return refined(served, triangle_count(level0), most_source_triangles(served)).second;
  // Refined, it has at most `most`; else it is level 0, within the parameters' bound.
  return std::max(most_source_triangles(served), triangle_count(level0));
}

namespace {

// The source as the walk reads it: positions, triangles, the triangle over each edge, the
// shading normal of each corner and the ambient occlusion of each vertex.
struct Source {
  const Mesh& mesh;
  std::vector<std::uint32_t> over;  // per corner k of triangle t: the triangle across edge k → k+1
  CreasedVertices shading;          // the corners' normals, split at the creases
  std::vector<float> occlusion;     // rock/occlusion.hpp, of the source's own vertices

  explicit Source(const Mesh& m)
      : mesh(m), over(edge_neighbours(m)), shading(split_at_creases(m)), occlusion(vertex_occlusion(m)) {
    for (std::uint32_t& k : over) k = k == UINT32_MAX ? UINT32_MAX : k / 3;
  }

  // The triangle whose cone from the origin holds direction d, walking from `t`, and d's
  // barycentric weights in it (unnormalised, each ≥ 0); false after `steps` without arriving.
  bool locate(Vec3 d, std::uint32_t& t, double w[3], int steps) const {
    for (int step = 0; step < steps; ++step) {
      const Triangle& tri = mesh.triangles[t];
      const Vec3 a = mesh.positions[tri[0]], b = mesh.positions[tri[1]], c = mesh.positions[tri[2]];
      // det(d, b, c) and its turns: d's weights, each the side of d of one edge's plane.
      w[0] = dot(d, cross(b, c));
      w[1] = dot(d, cross(c, a));
      w[2] = dot(d, cross(a, b));
      if (w[0] >= 0 && w[1] >= 0 && w[2] >= 0) return true;
      // Across the edge d lies farthest beyond: edge 0 is a → b (opposite c), 1 is b → c, 2 is c → a.
      const int beyond = w[2] <= w[0] && w[2] <= w[1] ? 0 : w[0] <= w[1] ? 1 : 2;
      const std::uint32_t next = over[3 * std::size_t{t} + beyond];
      if (next == UINT32_MAX) return false;
      t = next;
    }
    return false;
  }

  Vec3 normal_at(std::uint32_t t, const double w[3]) const {
    const std::uint32_t* c = &shading.corner_vertex[3 * std::size_t{t}];
    const std::vector<Vec3>& n = shading.normals;
    return normalize(n[c[0]] * w[0] + n[c[1]] * w[1] + n[c[2]] * w[2]);
  }

  // The weights are those of the ray's point in the triangle's plane, up to their sum.
  double occlusion_at(std::uint32_t t, const double w[3]) const {
    const Triangle& tri = mesh.triangles[t];
    const double sum = w[0] + w[1] + w[2];
    if (!(sum > 0)) return occlusion[tri[0]];
    return (occlusion[tri[0]] * w[0] + occlusion[tri[1]] * w[1] + occlusion[tri[2]] * w[2]) / sum;
  }
};

}  // namespace

TexelNormals transfer_normals(const Mesh& target, const UvAtlas& atlas, const Mesh& source) {
  TexelNormals out;
  out.size = atlas.texture_size;
  out.source_edge = mean_edge(source);
  const int n = out.size;
  out.normal.assign(std::size_t(n) * n * 4, 0);
  if (source.triangles.empty() || n <= 0) return out;
  const Source walk(source);
  // A texel is done once some triangle visited it: found (w > 0) or missed (w = −1).
  const auto done = [&](std::size_t texel) { return out.normal[4 * texel + 3] != 0; };
  // A walk from anywhere crosses the rock in about √F steps; one from the last texel's triangle, a few.
  const int steps = 64 + 16 * static_cast<int>(std::sqrt(static_cast<double>(source.triangles.size())));
  std::uint32_t at = 0;
  for (std::size_t t = 0; t < target.triangles.size(); ++t) {
    const Triangle& tri = target.triangles[t];
    double x[3], y[3];
    for (int i = 0; i < 3; ++i) {
      x[i] = atlas.corner_uv[3 * t + i][0] * n;
      y[i] = atlas.corner_uv[3 * t + i][1] * n;
    }
    const double area = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]);
    if (!(std::abs(area) > 1e-12)) continue;
    const int x0 = std::max(0, static_cast<int>(std::floor(std::min({x[0], x[1], x[2]}))));
    const int x1 = std::min(n - 1, static_cast<int>(std::floor(std::max({x[0], x[1], x[2]}))));
    const int y0 = std::max(0, static_cast<int>(std::floor(std::min({y[0], y[1], y[2]}))));
    const int y1 = std::min(n - 1, static_cast<int>(std::floor(std::max({y[0], y[1], y[2]}))));
    const Vec3 p0 = target.positions[tri[0]], p1 = target.positions[tri[1]], p2 = target.positions[tri[2]];
    constexpr double kSlack = -1e-6;  // inclusive of the edges: a superset of what GL draws
    for (int py = y0; py <= y1; ++py)
      for (int px = x0; px <= x1; ++px) {
        const std::size_t texel = std::size_t(py) * n + px;
        if (done(texel)) continue;
        const double cx = px + 0.5, cy = py + 0.5;
        const double b1 = ((cx - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (cy - y[0])) / area;
        const double b2 = ((x[1] - x[0]) * (cy - y[0]) - (cx - x[0]) * (y[1] - y[0])) / area;
        const double b0 = 1 - b1 - b2;
        if (b0 < kSlack || b1 < kSlack || b2 < kSlack) continue;
        const Vec3 q = p0 * b0 + p1 * b1 + p2 * b2;
        double w[3];
        std::uint32_t found = at;
        std::int16_t* o = &out.normal[4 * texel];
        if (!walk.locate(q, found, w, steps)) {
          ++out.missed;
          o[3] = -1;
          continue;
        }
        at = found;
        const Vec3 normal = walk.normal_at(found, w);
        // Rounded to nearest (half away from zero), exactly: ±32767 · v is within the int16 range.
        const auto snorm = [](double v) {
          const double s = v * 32767;
          return static_cast<std::int16_t>(s < 0 ? -std::floor(0.5 - s) : std::floor(s + 0.5));
        };
        o[0] = snorm(normal.x);
        o[1] = snorm(normal.y);
        o[2] = snorm(normal.z);
        o[3] = snorm(0.5 + 0.5 * std::clamp(walk.occlusion_at(found, w), 0.0, 1.0));
      }
  }
  return out;
}

}  // namespace rock
