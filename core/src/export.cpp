// The format-agnostic export pipeline (rock/export.hpp): a mesh and its parameters to the
// vertex buffer, rigid body, levels and collider of a file, then to the format's encoder
// (export_gltf.cpp, export_obj.cpp); for textured rocks, with a baker's maps.
#include "rock/export.hpp"

#include <unordered_map>

#include "rock/collider.hpp"
#include "rock/generate.hpp"
#include "rock/inflate.hpp"
#include "rock/lod.hpp"
#include "rock/physics.hpp"
#include "rock/vertex_buffer.hpp"

namespace rock {
namespace {

// compress=meshopt packs best in strip order; every other file keeps the vertex cache's.
GpuOrder gpu_order(const Params& p) { return p.compress == Compress::meshopt ? GpuOrder::compact : GpuOrder::cache; }

// A textured inflated rock's atlas is made on the rock this many steps coarser and refined.
constexpr int kAtlasSteps = 2;

// Whether `mesh` is the whole inflated rock of `params` (not one of its levels), deep enough that
// its own hierarchy can carry its atlas and its levels: the coarse level has at least two steps
// (the base solid's flat faces lie too far from a rock for its charts to fit it).
bool whole_inflated(const Mesh& mesh, const Params& p) {
  return p.method == Method::inflate && p.iterations >= kAtlasSteps + 2 && mesh.triangles.size() == triangle_count(p);
}

// The levels of a textured whole inflated rock from its hierarchy, over level 0's textured
// vertices: each level triangle takes, at each corner, level 0's vertex of that mesh vertex in
// the chart of the triangle's coarse ancestor (every level refines the atlas's coarse level, so
// no triangle spans two charts). Empty when some corner has none (never expected).
std::vector<BufferLod> hierarchy_buffer_lods(const VertexBuffer& vb, const UvAtlas& atlas, const Mesh& mesh,
                                             int levels) {
  const int size = atlas.texture_size;
  std::unordered_map<std::uint64_t, std::uint32_t> vertex_in_chart;
  for (std::uint32_t v = 0; v < vb.vertex_count(); ++v) {
    const double u = vb.uvs[2 * v] * size, w = vb.uvs[2 * v + 1] * size;
    for (std::uint32_t c = 0; c < atlas.charts.size(); ++c) {
      const auto& r = atlas.charts[c].texels;
      if (u >= r[0] && u <= r[0] + r[2] && w >= r[1] && w <= r[1] + r[3]) {
        vertex_in_chart.try_emplace((std::uint64_t{vb.source[v]} << 32) | c, v);
        break;
      }
    }
  }
  const std::size_t per = std::size_t{1} << (2 * kAtlasSteps);
  std::vector<BufferLod> out;
  for (const HierarchyLevel& level : hierarchy_levels(mesh, levels)) {
    BufferLod lod{{}, level.error};
    lod.indices.reserve(3 * level.triangles.size());
    for (std::size_t t = 0; t < level.triangles.size(); ++t) {
      const std::uint32_t chart = atlas.chart[level.origin[t] * per];
      for (std::uint32_t corner : level.triangles[t]) {
        const auto it = vertex_in_chart.find((std::uint64_t{corner} << 32) | chart);
        if (it == vertex_in_chart.end()) return {};
        lod.indices.push_back(it->second);
      }
    }
    out.push_back(std::move(lod));
  }
  return out;
}

}  // namespace

UvAtlas file_atlas(const Mesh& mesh, const Params& p) {
  const int size = texture_pixels(p.textures);
  if (!whole_inflated(mesh, p)) return make_uv_atlas(mesh, size);
  // Charts of the smooth coarse level, refined to every triangle (rock/uv_atlas.hpp: refine_atlas).
  Mesh coarse;
  coarse.positions = mesh.positions;  // the coarse level's vertices come first
  coarse.triangles = inflation_triangles(p.base, p.iterations - kAtlasSteps);
  return refine_atlas(make_uv_atlas(coarse, size), kAtlasSteps);
}

ExportInfo export_info(const Params& params) {
  ExportInfo info;
  info.key = canonical_key(params);
  info.material = params.material;
  info.compress = params.compress;
  info.layout = params.layout;
  return info;
}

std::string encode(const VertexBuffer& vb, Format format, const ExportInfo& info) {
  switch (format) {
    case Format::glb:
      return encode_glb(vb, info);
    case Format::gltf:
      return encode_gltf(vb, info);
    case Format::obj:
      return encode_obj(vb, info);
  }
  return {};
}

PreparedRock prepare_rock(const Mesh& mesh, const Params& params) {
  PreparedRock out;
  out.info = export_info(params);
  const bool gltf = params.format != Format::obj;  // OBJ carries neither physics, levels nor colliders
  if (gltf && texture_pixels(params.textures) > 0) out.atlas = file_atlas(mesh, params);
  const GpuOrder order = gpu_order(params);
  out.vb = make_vertex_buffer(mesh, params.normals, params.mix, out.atlas ? &*out.atlas : nullptr, order);
  if (!gltf) return out;
  out.info.body = rigid_body(mesh, params.density);
  if (params.lods && out.atlas) {
    // Level 0 is `mesh` itself; the coarser levels are over its textured buffer, so they keep
    // its UVs and share its maps: from the hierarchy where there is one, else simplified.
    const int levels = kMaxLod - params.lod;
    std::vector<BufferLod> chain;
    if (whole_inflated(mesh, params)) {  // iterations ≥ 4: deep enough for every level
      chain = hierarchy_buffer_lods(out.vb, *out.atlas, mesh, levels);
      if (!chain.empty()) chain.insert(chain.begin(), BufferLod{out.vb.indices, 0});
    }
    if (chain.empty()) chain = seam_preserving_lods(out.vb, mesh, levels);
    for (std::size_t i = 1; i < chain.size(); ++i) {
      out.info.lods.push_back(sub_buffer(out.vb, chain[i].indices, order));
      out.lod_errors.push_back(chain[i].error);
    }
  } else if (params.lods) {
    // Level 0 is `mesh` itself; the file carries the coarser ones beside it.
    for (const LodLevel& level : coarser_levels(mesh, params, kMaxLod - params.lod)) {
      out.info.lods.push_back(make_vertex_buffer(level.mesh, params.normals, params.mix, nullptr, order));
      out.lod_errors.push_back(level.error);
    }
  }
  if (params.collider != ColliderKind::none) {
    // Shared corners (smooth normals): a shape is its points, and Godot 3 makes a convex shape of
    // every vertex of the mesh, so a box stays 8 points.
    const Collider c = make_collider(mesh, params.collider, params.hull_vertices);
    out.info.collider_box = c.box;
    if (!c.box) {
      out.info.collider = make_vertex_buffer(c.mesh, Normals::smooth, 0);
    } else if (params.layout == Layout::godot3) {
      // The box in its own frame: the collider node's translation and rotation place it, as they
      // place OMI's box shape.
      const OrientedBox local{{0, 0, 0}, {Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}}, c.box->size};
      out.info.collider = make_vertex_buffer(box_mesh(local), Normals::smooth, 0);
    }
  }
  return out;
}

std::string encode_rock(const Mesh& mesh, const Params& params) {
  const PreparedRock rock = prepare_rock(mesh, params);
  return encode(rock.vb, params.format, rock.info);
}

namespace {
// The finer rock's normals at the atlas's texels; null when the mesh is its own finest source.
std::shared_ptr<const TexelNormals> finer_normals(const Mesh& mesh, const Params& params, const UvAtlas& atlas) {
  const std::optional<BakeSource> source = bake_source(params, mesh.triangles.size());
  if (!source) return nullptr;
  return std::make_shared<const TexelNormals>(transfer_normals(mesh, atlas, generate(source->params)));
}
}  // namespace

std::optional<std::string> encode_textured_rock(const Mesh& mesh, const Params& params, TextureBaker& baker) {
  PreparedRock rock = prepare_rock(mesh, params);
  if (!rock.atlas) return encode(rock.vb, params.format, rock.info);  // OBJ has no place for maps
  auto vb = std::make_shared<const VertexBuffer>(std::move(rock.vb));
  auto maps = baker.bake(mesh, vb, *rock.atlas, params, finer_normals(mesh, params, *rock.atlas));
  if (!maps) return std::nullopt;
  rock.info.textures = std::move(*maps);
  return encode(*vb, params.format, rock.info);
}

std::optional<TexturedSurface> textured_surface(const Mesh& mesh, const Params& params) {
  if (texture_pixels(params.textures) == 0) return std::nullopt;
  // The file's own vertex buffer: the same atlas, normals and order, so the same maps.
  TexturedSurface out{nullptr, file_atlas(mesh, params), nullptr};
  out.vb = std::make_shared<const VertexBuffer>(
      make_vertex_buffer(mesh, params.normals, params.mix, &out.atlas, gpu_order(params)));
  out.detail = finer_normals(mesh, params, out.atlas);
  return out;
}

}  // namespace rock
