// rock/export.hpp — a vertex buffer in, the bytes of a file out: glTF 2.0 (.glb, .gltf) and OBJ.
//
// Encoders write into memory, never through temporary files, so the server can keep the bytes
// as an immutable shared body and stream them. Every file carries the generator, the canonical
// parameter text and the key: glTF in asset.extras.rockd, OBJ in its header comment.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "rock/canonical_key.hpp"
#include "rock/collider.hpp"
#include "rock/normal_transfer.hpp"
#include "rock/params.hpp"
#include "rock/physics.hpp"
#include "rock/vertex_buffer.hpp"

namespace rock {

// A textured rock's baked maps as PNG files (render/ bakes them; the core only embeds them).
struct TextureMaps {
  int size = 0;
  std::string base_color;  // sRGB
  std::string normal;      // tangent space, +Y up the image (glTF)
  std::string orm;         // R ambient occlusion, G roughness, B metallic
};

struct ExportInfo {
  CanonicalKey key;
  Material material = Material::granite;
  // The rock as a rigid body: glTF carries it on the node as OMI_physics_body (a dynamic body
  // with mass, centre of mass and the inertia's principal moments and orientation) and in the
  // node's extras.rockd.physics with the whole tensor. None: no physics in the file.
  std::optional<RigidBody> body;
  // Further levels of detail (lods=true): LOD1 … as nodes <name>_LOD1 …, listed by MSFT_lod on
  // <name>_LOD0 with screen-coverage hints, for engines that take one file.
  std::vector<VertexBuffer> lods;
  // A collision shape (collider=hull|box), always a child <name>-convcolonly of the rock's root
  // node. layout=gltf: a node without a mesh, so no viewer draws it, that is the body's collider
  // through OMI_physics_body and OMI_physics_shape (convex over this mesh, or `box` with the
  // node's translation and rotation); layout=godot3: a node drawing this mesh, which Godot 3's
  // importer turns into a collision shape by the name's suffix.
  std::optional<VertexBuffer> collider;
  std::optional<OrientedBox> collider_box;  // collider=box: the box itself
  Layout layout = Layout::gltf;
  // quantize: KHR_mesh_quantization (positions as 16-bit, normals as 8-bit normalized integers
  // on a child node that scales them back); meshopt: that, and EXT_meshopt_compression.
  Compress compress = Compress::none;
  // textures > 0: the maps, embedded as PNG images, sampled through TEXCOORD_0 with mip-maps.
  std::optional<TextureMaps> textures;
};
ExportInfo export_info(const Params& params);

// Everything encode() needs but the baked maps: the vertex buffer (with the atlas's UVs and
// tangents when params.textures > 0), the rigid body, levels and collider. A caller that bakes
// renders into vb's atlas, sets info.textures and encodes.
struct PreparedRock {
  VertexBuffer vb;
  ExportInfo info;
  std::optional<UvAtlas> atlas;
  std::vector<double> lod_errors;  // of info.lods, each relative to the longest extent of vb's rock
};
PreparedRock prepare_rock(const Mesh& mesh, const Params& params);

// The body of a file in `format`. The string holds raw bytes (GLB is binary).
// glTF: one mesh, one primitive with POSITION (with min/max), NORMAL and indices (16-bit when
// every index fits), one PBR material, a node and a scene; .gltf embeds the buffer as a data URI.
std::string encode(const VertexBuffer& vb, Format format, const ExportInfo& info);

// The whole last leg for a generated mesh: vertex buffer for params.normals, its rigid body at
// params.density, then params.format. A textured rock encoded here carries its UVs and tangents
// but no maps: baking needs the renderer (encode_textured_rock).
std::string encode_rock(const Mesh& mesh, const Params& params);

// What bakes a textured rock's maps: the renderer, behind this interface so that the core knows
// no GL (render/'s RendererBaker on the caller's thread for rockgen and the tests; rockd's over
// its render pool). The maps of `vb` (a prepared rock's vertex buffer, with `atlas`'s UVs and
// tangents), or nullopt when they could not be made: the baker keeps why. `vb` is shared so that
// a baker may hand it to another thread that outlives the call. `detail`: the finer rock's
// normals at the atlas's texels (rock/normal_transfer.hpp), which the normal map shows; null when
// the mesh is its own finest source.
class TextureBaker {
 public:
  virtual ~TextureBaker() = default;
  virtual std::optional<TextureMaps> bake(const Mesh& mesh, std::shared_ptr<const VertexBuffer> vb,
                                          const UvAtlas& atlas, const Params& params,
                                          std::shared_ptr<const TexelNormals> detail) = 0;
};

// The UV atlas of a textured rock's file (params.textures > 0): a whole inflated rock deep enough
// takes the charts of its smooth level two steps coarser, refined to every triangle, so that its
// levels of detail share them; any other mesh gets its own (rock/uv_atlas.hpp).
UvAtlas file_atlas(const Mesh& mesh, const Params& params);

// What a textured rock's maps are baked over: its vertex buffer (with the atlas's UVs and
// tangents), the atlas, and the finer rock's normals at the atlas's texels (bake_source,
// transfer_normals; null when the mesh is its own finest source).
struct TexturedSurface {
  std::shared_ptr<const VertexBuffer> vb;
  UvAtlas atlas;
  std::shared_ptr<const TexelNormals> detail;
};

// The textured rock's file (params.textures > 0): prepare_rock, the finer rock's normals at its
// atlas's texels (as textured_surface makes them), the baker's maps, encode. The one textured
// pipeline; nullopt when the baker failed.
std::optional<std::string> encode_textured_rock(const Mesh& mesh, const Params& params, TextureBaker& baker);

// The surface of the file encode_textured_rock makes, without the file's levels, body or collider:
// what a preview of a textured rock bakes and draws (render/), so that it shows the file's maps.
// nullopt when params.textures is 0.
std::optional<TexturedSurface> textured_surface(const Mesh& mesh, const Params& params);

std::string encode_glb(const VertexBuffer& vb, const ExportInfo& info);
std::string encode_gltf(const VertexBuffer& vb, const ExportInfo& info);
std::string encode_obj(const VertexBuffer& vb, const ExportInfo& info);

// The collider alone, for a physics engine on the server side (rockd's /rock/collider.json and
// .obj): JSON {"key", "type", "vertices", "triangles", "volume"} on one line, or OBJ with a
// header comment, `v` and `f` lines. Both write each number as its shortest round trip, so the
// two files carry the same points.
std::string encode_collider_json(const Collider& collider, ColliderKind kind, const CanonicalKey& key);
std::string encode_collider_obj(const Collider& collider, ColliderKind kind, const CanonicalKey& key);

}  // namespace rock
