// The format-agnostic export pipeline (rock/export.hpp): a mesh and its parameters to the
// vertex buffer, rigid body, levels and collider of a file, then to the format's encoder
// (export_gltf.cpp, export_obj.cpp); for textured rocks, with a baker's maps.
#include "rock/export.hpp"

#include "rock/collider.hpp"
#include "rock/generate.hpp"
#include "rock/lod.hpp"
#include "rock/physics.hpp"
#include "rock/vertex_buffer.hpp"

namespace rock {

ExportInfo export_info(const Params& params) {
  ExportInfo info;
  info.key = canonical_key(params);
  info.fields = canonical_fields(params);
  info.material = params.material;
  info.compress = params.compress;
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
  if (gltf && texture_pixels(params.textures) > 0) out.atlas = make_uv_atlas(mesh, texture_pixels(params.textures));
  out.vb = make_vertex_buffer(mesh, params.normals, params.mix, out.atlas ? &*out.atlas : nullptr);
  if (!gltf) return out;
  out.info.body = rigid_body(mesh, params.density);
  if (params.lods && out.atlas) {
    // Level 0 is `mesh` itself; the coarser levels are simplified over its textured buffer, so
    // they keep its UVs and share its maps.
    const std::vector<BufferLod> chain = seam_preserving_lods(out.vb, mesh, kMaxLod - params.lod);
    for (std::size_t i = 1; i < chain.size(); ++i) {
      out.info.lods.push_back(sub_buffer(out.vb, chain[i].indices));
      out.lod_errors.push_back(chain[i].error);
    }
  } else if (params.lods) {
    // Level 0 is `mesh` itself; the file carries the coarser ones beside it.
    const std::vector<LodLevel> chain = rock_lods(mesh, params, kMaxLod - params.lod);
    for (std::size_t i = 1; i < chain.size(); ++i) {
      out.info.lods.push_back(make_vertex_buffer(chain[i].mesh, params.normals, params.mix));
      out.lod_errors.push_back(chain[i].error);
    }
  }
  if (params.collider != ColliderKind::none)
    out.info.collider =
        make_vertex_buffer(make_collider(mesh, params.collider, params.hull_vertices).mesh, Normals::flat, 0);
  return out;
}

std::string encode_rock(const Mesh& mesh, const Params& params) {
  const PreparedRock rock = prepare_rock(mesh, params);
  return encode(rock.vb, params.format, rock.info);
}

std::optional<std::string> encode_textured_rock(const Mesh& mesh, const Params& params, TextureBaker& baker) {
  PreparedRock rock = prepare_rock(mesh, params);
  if (!rock.atlas) return encode(rock.vb, params.format, rock.info);  // OBJ has no place for maps
  auto vb = std::make_shared<const VertexBuffer>(std::move(rock.vb));
  auto maps = baker.bake(mesh, vb, *rock.atlas, params);
  if (!maps) return std::nullopt;
  rock.info.textures = std::move(*maps);
  return encode(*vb, params.format, rock.info);
}

}  // namespace rock
