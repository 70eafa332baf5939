// glTF 2.0 export (Khronos glTF 2.0 specification, sections 3 and 4.4 "GLB File Format").
//
// The JSON is built with nlohmann::json and the binary data is the vertex buffers' own bytes
// (or their quantized and meshopt-compressed forms) appended to the one output string.
// (tinygltf's writer copies the buffer four times on the way to a string, which made encoding
// cost several memcpys of the output; tinygltf stays as the independent loader in the tests.)
// Every output must pass the Khronos glTF Validator with no errors and no warnings.
#include <meshoptimizer.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>

#include "rock/collider.hpp"
#include "rock/export.hpp"
#include "rock/generate.hpp"
#include "rock/material.hpp"
#include "rock/physics_json.hpp"
#include "rock/vertex_buffer.hpp"

namespace rock {
namespace {

using nlohmann::json;

constexpr int kByte = 5120, kShort = 5122, kFloat = 5126, kUnsignedShort = 5123, kUnsignedInt = 5125;
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;

std::size_t pad4(std::size_t n) { return (n + 3) & ~std::size_t{3}; }

json vec3(Vec3 v) { return json::array({v.x, v.y, v.z}); }

// One bufferView's bytes, as the accessor reads them: a view of the vertex buffer's own floats,
// or of `owned` where they had to be converted (quantized, 16-bit indices). No copy of float
// data: on a one-shot run every fresh buffer is page faults, which cost more than the copy.
struct Block {
  std::vector<char> owned;  // a vector keeps its storage when moved, so `bytes` stays valid
  std::string_view bytes;
  std::size_t stride = 0;  // for vertex attributes
  std::size_t count = 0;   // elements (vertices or indices)
  bool indices = false;
  // EXT_meshopt_compression's OCTAHEDRAL filter: `bytes` hold the filter's encoding, which the
  // decoder turns into the 8-bit normalized vectors the accessor reads.
  bool octahedral = false;
  void own(std::size_t size) {
    owned.resize(size);
    bytes = {owned.data(), owned.size()};
  }
  Block() = default;
  Block(Block&&) = default;  // a copy would view the original's storage
  Block& operator=(Block&&) = default;
  Block(const Block&) = delete;
  Block& operator=(const Block&) = delete;
};

// A mesh of the file in its stored form: positions and normals as floats, or (compress ≠ none)
// as KHR_mesh_quantization's normalized shorts and bytes, padded to 4-byte strides, with the
// node transform that maps them back to metres.
struct Part {
  Block positions, normals, uvs, tangents, indices;
  int position_type = kFloat, normal_type = kFloat, uv_type = kFloat, tangent_type = kFloat, index_type = kUnsignedInt;
  bool textured = false;  // TEXCOORD_0 and TANGENT
  bool quantized = false;
  double min[3] = {0, 0, 0}, max[3] = {0, 0, 0};  // POSITION bounds, in the stored values
  Vec3 translation;
  double scale = 1;
  std::size_t first_view = 0;  // of its blocks, in the order of blocks()
  // Its blocks in buffer order; the attributes first, the indices last.
  std::vector<const Block*> blocks() const {
    if (textured) return {&positions, &normals, &uvs, &tangents, &indices};
    return {&positions, &normals, &indices};
  }
};

// The attributes as the vertex buffer holds them: floats, referenced, not copied.
void float_attributes(Part& part, const VertexBuffer& vb) {
  part.positions.bytes = {reinterpret_cast<const char*>(vb.positions.data()), vb.positions.size() * sizeof(float)};
  part.normals.bytes = {reinterpret_cast<const char*>(vb.normals.data()), vb.normals.size() * sizeof(float)};
  part.uvs.bytes = {reinterpret_cast<const char*>(vb.uvs.data()), vb.uvs.size() * sizeof(float)};
  part.tangents.bytes = {reinterpret_cast<const char*>(vb.tangents.data()), vb.tangents.size() * sizeof(float)};
  part.positions.stride = part.normals.stride = 12;
  part.uvs.stride = 8;
  part.tangents.stride = 16;
  for (int a = 0; a < 3; ++a) {
    part.min[a] = vb.min[a];
    part.max[a] = vb.max[a];
  }
}

// Unit vectors (normals: 3 components; tangents: 4, with their sign) in 4-byte strides: 8-bit
// normalized integers, or with `octahedral` the OCTAHEDRAL filter's 8-bit encoding, two
// coordinates on the octahedron instead of three on the sphere, which meshoptimizer's codec packs
// to about half (gltfpack's choice for normals and tangents; compress=meshopt).
void unit_vector_block(Block& block, const float* data, std::size_t n, std::size_t components, bool octahedral) {
  block.stride = 4;
  block.own(4 * n);  // zeroed: a normal's fourth byte stays 0
  if (!octahedral) {
    for (std::size_t v = 0; v < n; ++v)
      for (std::size_t a = 0; a < components; ++a)
        block.owned[4 * v + a] = static_cast<char>(
            static_cast<std::int8_t>(std::clamp(std::llround(data[components * v + a] * 127.0), -127LL, 127LL)));
    return;
  }
  std::vector<float> vectors(4 * n, 0.0f);
  for (std::size_t v = 0; v < n; ++v)
    for (std::size_t a = 0; a < components; ++a) vectors[4 * v + a] = data[components * v + a];
  meshopt_encodeFilterOct(block.owned.data(), n, 4, 8, vectors.data());
  block.octahedral = true;
}

// The attributes as normalized integers (KHR_mesh_quantization); `octahedral`: normals and
// tangents in the OCTAHEDRAL filter's encoding (compress=meshopt), made once, not over the others.
void quantized_attributes(Part& part, const VertexBuffer& vb, bool octahedral) {
  const std::size_t n = vb.vertex_count();
  // Positions: (p − centre) / half the longest side, as 16-bit normalized integers. One scale
  // for all axes, so normals need no correction for the node's transform.
  part.quantized = true;
  part.position_type = kShort;
  part.normal_type = kByte;
  part.translation = {0.5 * (double(vb.min[0]) + vb.max[0]), 0.5 * (double(vb.min[1]) + vb.max[1]),
                      0.5 * (double(vb.min[2]) + vb.max[2])};
  const double centre[3] = {part.translation.x, part.translation.y, part.translation.z};
  part.scale = 0;
  for (int a = 0; a < 3; ++a) part.scale = std::max(part.scale, 0.5 * (double(vb.max[a]) - vb.min[a]));
  if (part.scale <= 0) part.scale = 1;
  part.positions.stride = 8;
  part.positions.own(8 * n);
  for (int a = 0; a < 3; ++a) {
    part.min[a] = 32767;
    part.max[a] = -32767;
  }
  for (std::size_t v = 0; v < n; ++v) {
    std::int16_t q[4] = {0, 0, 0, 0};
    for (int a = 0; a < 3; ++a) {
      const double x = (vb.positions[3 * v + a] - centre[a]) / part.scale * 32767;
      q[a] = static_cast<std::int16_t>(std::clamp(std::llround(x), -32767LL, 32767LL));
      part.min[a] = std::min(part.min[a], double(q[a]));
      part.max[a] = std::max(part.max[a], double(q[a]));
    }
    std::memcpy(&part.positions.owned[8 * v], q, 8);
  }
  unit_vector_block(part.normals, vb.normals.data(), n, 3, octahedral);
  if (part.textured) {  // UVs as 16-bit unsigned, tangents as 8-bit signed normalized integers
    part.uv_type = kUnsignedShort;
    part.tangent_type = kByte;
    part.uvs.stride = 4;
    part.uvs.own(4 * n);
    for (std::size_t v = 0; v < n; ++v) {
      const std::uint16_t uv[2] = {
          static_cast<std::uint16_t>(std::clamp(std::llround(vb.uvs[2 * v] * 65535.0), 0LL, 65535LL)),
          static_cast<std::uint16_t>(std::clamp(std::llround(vb.uvs[2 * v + 1] * 65535.0), 0LL, 65535LL))};
      std::memcpy(&part.uvs.owned[4 * v], uv, 4);
    }
    unit_vector_block(part.tangents, vb.tangents.data(), n, 4, octahedral);
  }
}

// The indices: 16-bit where every vertex number fits, else the buffer's own 32-bit ones.
void index_block(Part& part, const VertexBuffer& vb) {
  const std::size_t n = vb.vertex_count();
  // 65535 is the primitive-restart value of 16-bit indices; stay below it.
  const bool short_indices = n < 65535;
  part.index_type = short_indices ? kUnsignedShort : kUnsignedInt;
  part.indices.indices = true;
  part.indices.count = vb.indices.size();
  part.indices.stride = short_indices ? 2 : 4;
  if (short_indices) {
    part.indices.own(2 * vb.indices.size());
    for (std::size_t i = 0; i < vb.indices.size(); ++i) {
      const auto v = static_cast<std::uint16_t>(vb.indices[i]);
      std::memcpy(&part.indices.owned[2 * i], &v, 2);
    }
  } else {
    part.indices.bytes = {reinterpret_cast<const char*>(vb.indices.data()), vb.indices.size() * 4};
  }
}

Part encode_part(const VertexBuffer& vb, Compress compress) {
  Part part;
  const std::size_t n = vb.vertex_count();
  part.textured = !vb.uvs.empty();
  for (Block* b : {&part.positions, &part.normals, &part.uvs, &part.tangents}) b->count = n;
  if (compress != Compress::none)
    quantized_attributes(part, vb, compress == Compress::meshopt);
  else
    float_attributes(part, vb);
  index_block(part, vb);
  return part;
}

// Every mesh of the file in buffer order: the rock, its further levels, its collider. The
// collider stays in floats: its containment of every vertex is exact only there.
std::vector<Part> parts_of(const VertexBuffer& vb, const ExportInfo& info) {
  std::vector<Part> parts;
  parts.push_back(encode_part(vb, info.compress));
  for (const VertexBuffer& lod : info.lods) parts.push_back(encode_part(lod, info.compress));
  if (info.collider) parts.push_back(encode_part(*info.collider, Compress::none));
  std::size_t view = 0;
  for (Part& part : parts) {
    part.first_view = view;
    view += part.blocks().size();
  }
  return parts;
}

// The binary buffer and the bufferViews over it. With compress=meshopt each view's bytes are
// meshoptimizer's codec (EXT_meshopt_compression) in buffer 0, and the views themselves point
// into buffer 1, a fallback buffer with no data of its own that decoders fill in.
struct Binary {
  std::string bytes;     // empty when the caller writes the blocks itself (with_data = false)
  std::size_t size = 0;  // of the binary buffer
  json views = json::array();
  std::size_t fallback_bytes = 0;
};

// The PNG maps of a textured rock, in the order of their images: base colour, normal, ORM.
std::vector<std::string_view> images_of(const ExportInfo& info) {
  if (!info.textures) return {};
  return {info.textures->base_color, info.textures->normal, info.textures->orm};
}

// Every block in buffer order, each padded to 4 bytes, then the images: what a GLB's BIN chunk holds.
void append_blocks(const std::vector<Part>& parts, const ExportInfo& info, std::string& out) {
  for (const Part& part : parts)
    for (const Block* b : part.blocks()) {
      out += b->bytes;
      out.resize(pad4(out.size()), '\0');
    }
  for (std::string_view image : images_of(info)) {
    out += image;
    out.resize(pad4(out.size()), '\0');
  }
}

// The views and, with `with_data` or under meshopt (whose sizes are known only once packed),
// the bytes. Without, a GLB writes the blocks straight into its output: one copy fewer.
// Images follow the meshes as plain views of buffer 0 (PNG is compressed already).
// A block as EXT_meshopt_compression stores it: meshoptimizer's index or vertex codec.
std::string meshopt_packed(const Block& b) {
  std::string packed;
  if (b.indices) {
    std::vector<unsigned int> indices(b.count);
    for (std::size_t i = 0; i < b.count; ++i) {
      if (b.stride == 2) {
        std::uint16_t v;
        std::memcpy(&v, &b.bytes[2 * i], 2);
        indices[i] = v;
      } else {
        std::memcpy(&indices[i], &b.bytes[4 * i], 4);
      }
    }
    // Version 1 of the index codec (decoders since meshoptimizer 0.14, every EXT_meshopt_compression
    // reader): about a quarter smaller. The setting is the library's global, set once.
    static const bool version_set = (meshopt_encodeIndexVersion(1), true);
    (void)version_set;
    packed.resize(meshopt_encodeIndexBufferBound(b.count, b.count));
    packed.resize(meshopt_encodeIndexBuffer(reinterpret_cast<unsigned char*>(packed.data()), packed.size(),
                                            indices.data(), indices.size()));
  } else {
    packed.resize(meshopt_encodeVertexBufferBound(b.count, b.stride));
    packed.resize(meshopt_encodeVertexBuffer(reinterpret_cast<unsigned char*>(packed.data()), packed.size(),
                                             b.bytes.data(), b.count, b.stride));
  }
  return packed;
}

Binary binary_of(const std::vector<Part>& parts, const ExportInfo& info, bool with_data = true) {
  Binary out;
  const bool meshopt = info.compress == Compress::meshopt;
  const std::vector<std::string_view> images = images_of(info);
  std::size_t total = 0;
  for (const Part& part : parts)
    for (const Block* b : part.blocks()) total += pad4(b->bytes.size());
  for (std::string_view image : images) total += pad4(image.size());
  auto image_views = [&](std::size_t& offset) {
    for (std::string_view image : images) {
      out.views.push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", image.size()}});
      offset = pad4(offset + image.size());
    }
  };
  if (!meshopt && !with_data) {
    for (const Part& part : parts)
      for (const Block* b : part.blocks()) {
        json view = {{"buffer", 0},
                     {"byteOffset", out.size},
                     {"byteLength", b->bytes.size()},
                     {"target", b->indices ? kElementArrayBuffer : kArrayBuffer}};
        if (part.quantized && !b->indices) view["byteStride"] = b->stride;
        out.size = pad4(out.size + b->bytes.size());
        out.views.push_back(std::move(view));
      }
    image_views(out.size);
    return out;
  }
  if (!meshopt) out.bytes.reserve(total);
  for (const Part& part : parts)
    for (const Block* b : part.blocks()) {
      json view = {{"buffer", meshopt ? 1 : 0},
                   {"byteLength", b->bytes.size()},
                   {"target", b->indices ? kElementArrayBuffer : kArrayBuffer}};
      if (part.quantized && !b->indices) view["byteStride"] = b->stride;
      if (meshopt) {
        view["byteOffset"] = out.fallback_bytes;
        out.fallback_bytes = pad4(out.fallback_bytes + b->bytes.size());
        const std::string packed = meshopt_packed(*b);
        view["extensions"]["EXT_meshopt_compression"] = {{"buffer", 0},
                                                         {"byteOffset", out.bytes.size()},
                                                         {"byteLength", packed.size()},
                                                         {"byteStride", b->stride},
                                                         {"count", b->count},
                                                         {"mode", b->indices ? "TRIANGLES" : "ATTRIBUTES"}};
        if (b->octahedral) view["extensions"]["EXT_meshopt_compression"]["filter"] = "OCTAHEDRAL";
        out.bytes += packed;
      } else {
        view["byteOffset"] = out.bytes.size();
        out.bytes += b->bytes;
      }
      out.bytes.resize(pad4(out.bytes.size()), '\0');
      out.views.push_back(std::move(view));
    }
  std::size_t offset = out.bytes.size();
  image_views(offset);
  for (std::string_view image : images) {
    out.bytes += image;
    out.bytes.resize(pad4(out.bytes.size()), '\0');
  }
  out.size = out.bytes.size();
  return out;
}

// The rock's root node: the rigid body when the physics is known (OMI_physics_body's motion),
// the render levels and the collider beneath it, so that whatever an engine does with a level
// never takes the body or its shape along.
json root_node(const ExportInfo& info) {
  json node = {{"name", "rock-" + info.key.hex()}, {"children", json::array()}};
  if (!info.body) return node;
  const RigidBody& b = *info.body;
  node["extensions"]["OMI_physics_body"]["motion"] = {
      {"type", "dynamic"},
      {"mass", b.mass},
      {"centerOfMass", vec3(b.center_of_mass)},
      {"inertiaDiagonal", b.principal_moments},
      {"inertiaOrientation", b.orientation},
  };
  // The whole body, but its orientation: OMI's inertiaOrientation above already says it.
  json physics = b;
  physics.erase("orientation");
  node["extras"]["rockd"]["physics"] = std::move(physics);
  return node;
}

// The unit quaternion (x, y, z, w) of the rotation taking the x, y, z axes to `axes`
// (orthonormal, right-handed): Shepperd's method, from the largest of the four candidates.
json rotation(const std::array<Vec3, 3>& axes) {
  const double m00 = axes[0].x, m01 = axes[1].x, m02 = axes[2].x;
  const double m10 = axes[0].y, m11 = axes[1].y, m12 = axes[2].y;
  const double m20 = axes[0].z, m21 = axes[1].z, m22 = axes[2].z;
  const double trace = m00 + m11 + m22;
  double q[4];  // x, y, z, w
  if (trace > 0) {
    const double s = 2 * std::sqrt(trace + 1);
    q[0] = (m21 - m12) / s, q[1] = (m02 - m20) / s, q[2] = (m10 - m01) / s, q[3] = 0.25 * s;
  } else if (m00 > m11 && m00 > m22) {
    const double s = 2 * std::sqrt(1 + m00 - m11 - m22);
    q[0] = 0.25 * s, q[1] = (m01 + m10) / s, q[2] = (m02 + m20) / s, q[3] = (m21 - m12) / s;
  } else if (m11 > m22) {
    const double s = 2 * std::sqrt(1 + m11 - m00 - m22);
    q[0] = (m01 + m10) / s, q[1] = 0.25 * s, q[2] = (m12 + m21) / s, q[3] = (m02 - m20) / s;
  } else {
    const double s = 2 * std::sqrt(1 + m22 - m00 - m11);
    q[0] = (m02 + m20) / s, q[1] = (m12 + m21) / s, q[2] = 0.25 * s, q[3] = (m10 - m01) / s;
  }
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  return {q[0] / n, q[1] / n, q[2] / n, q[3] / n};
}

// Without textures the material's mean colour and roughness as factors; with them the baked maps
// (textures 0, 1, 2: base colour, tangent-space normal, occlusion/roughness/metallic), the
// factors then 1 so that the maps alone decide.
json material(const ExportInfo& info, const MaterialLook& look) {
  // Named after the rock's key, so that many rocks can live in one project (Godot keeps one
  // material file per name).
  json m = {{"name", std::string(to_string(info.material)) + "-" + info.key.hex()}};
  if (!info.textures) {
    m["pbrMetallicRoughness"] = {{"baseColorFactor", {look.base_color[0], look.base_color[1], look.base_color[2], 1.0}},
                                 {"metallicFactor", look.metallic},
                                 {"roughnessFactor", look.roughness}};
    return m;
  }
  m["pbrMetallicRoughness"] = {{"baseColorTexture", {{"index", 0}}},
                               {"metallicRoughnessTexture", {{"index", 2}}},
                               {"metallicFactor", 1.0},
                               {"roughnessFactor", 1.0}};
  m["normalTexture"] = {{"index", 1}};
  m["occlusionTexture"] = {{"index", 2}};
  return m;
}

// The accessors of every part and the meshes over them: the rock, its levels, the collider last.
struct MeshTables {
  json accessors = json::array(), meshes = json::array();
};

MeshTables mesh_tables(const std::vector<Part>& parts, const ExportInfo& info) {
  MeshTables t;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const Part& part = parts[i];
    const std::size_t view = part.first_view, accessor = t.accessors.size();
    json position = {{"bufferView", view},
                     {"componentType", part.position_type},
                     {"count", part.positions.count},
                     {"type", "VEC3"},
                     {"min", part.min},
                     {"max", part.max}};
    json normal = {
        {"bufferView", view + 1}, {"componentType", part.normal_type}, {"count", part.normals.count}, {"type", "VEC3"}};
    if (part.quantized) position["normalized"] = normal["normalized"] = true;
    t.accessors.push_back(std::move(position));
    t.accessors.push_back(std::move(normal));
    json attributes = {{"POSITION", accessor}, {"NORMAL", accessor + 1}};
    if (part.textured) {
      json uv = {
          {"bufferView", view + 2}, {"componentType", part.uv_type}, {"count", part.uvs.count}, {"type", "VEC2"}};
      json tangent = {{"bufferView", view + 3},
                      {"componentType", part.tangent_type},
                      {"count", part.tangents.count},
                      {"type", "VEC4"}};
      if (part.quantized) uv["normalized"] = tangent["normalized"] = true;
      attributes["TEXCOORD_0"] = t.accessors.size();
      t.accessors.push_back(std::move(uv));
      attributes["TANGENT"] = t.accessors.size();
      t.accessors.push_back(std::move(tangent));
    }
    const std::size_t indices = t.accessors.size();
    t.accessors.push_back({{"bufferView", view + part.blocks().size() - 1},
                           {"componentType", part.index_type},
                           {"count", part.indices.count},
                           {"type", "SCALAR"}});
    const bool collider = info.collider && i + 1 == parts.size();
    json primitive = {{"attributes", std::move(attributes)}, {"indices", indices}, {"mode", 4}};
    if (!collider) primitive["material"] = 0;
    const std::string rock = "rock-" + info.key.hex();
    t.meshes.push_back({{"name", collider ? rock + "-collider"
                                 : i == 0 ? rock
                                          : rock + "_LOD" + std::to_string(i)},
                        {"primitives", json::array({primitive})}});
  }
  return t;
}

// The scene's nodes (the layout of rock/export.hpp's ExportInfo): the root, the render node
// (<name>_LOD0 with MSFT_lod over the coarser levels, else <name>-mesh), the coarser levels outside
// the scene as MSFT_lod asks, and the collider; the extensions they use are added to `used`.
json scene_nodes(const std::vector<Part>& parts, const ExportInfo& info, std::size_t mesh_count, json& used,
                 json& extensions) {
  const std::string name = "rock-" + info.key.hex();
  // A quantized mesh carries the transform back to metres on its own node, so that the root, the
  // rigid body, stays in metres.
  auto mesh_node = [&](const std::string& node_name, std::size_t mesh) {
    json node = {{"name", node_name}};
    const Part& part = parts[mesh];
    if (part.quantized) {
      node["translation"] = vec3(part.translation);
      node["scale"] = {part.scale, part.scale, part.scale};
    }
    node["mesh"] = mesh;
    return node;
  };
  json nodes = json::array({root_node(info)});
  nodes[0]["children"].push_back(1);
  nodes.push_back(mesh_node(info.lods.empty() ? name + "-mesh" : name + "_LOD0", 0));
  if (!info.lods.empty()) {
    // MSFT_lod on LOD0 lists the coarser nodes, which stay out of the scene: a reader without the
    // extension draws LOD0 alone. Each level is drawn while the rock covers at least its share of
    // the screen's height (halving with each level, the last one down to 0).
    json ids = json::array(), coverage = json::array();
    double share = 0.5;
    for (std::size_t n = 1; n <= info.lods.size(); ++n, share /= 2) {
      ids.push_back(nodes.size());
      coverage.push_back(share);
      nodes.push_back(mesh_node(name + "_LOD" + std::to_string(n), n));
    }
    coverage.push_back(0);
    nodes[1]["extensions"]["MSFT_lod"] = {{"ids", ids}};
    nodes[1]["extras"]["MSFT_screencoverage"] = coverage;
    used.push_back("MSFT_lod");
  }
  if (info.collider || info.collider_box) {
    // The body's shape, a child of the root. Under layout=gltf it has no mesh, so that no viewer
    // draws it; under layout=godot3 it draws its mesh, which Godot 3 turns into a collision shape
    // by the -convcolonly suffix and then does not draw.
    json node = {{"name", name + "-convcolonly"}};
    json shape;
    if (info.collider_box) {
      const OrientedBox& box = *info.collider_box;
      node["translation"] = vec3(box.center);
      node["rotation"] = rotation(box.axes);
      shape = {{"type", "box"}, {"box", {{"size", vec3(box.size)}}}};
    } else {
      shape = {{"type", "convex"}, {"convex", {{"mesh", mesh_count - 1}}}};
    }
    if (info.layout == Layout::godot3) node["mesh"] = mesh_count - 1;
    node["extensions"]["OMI_physics_body"] = {{"collider", {{"shape", 0}}}};
    extensions["OMI_physics_shape"]["shapes"] = json::array({shape});
    nodes[0]["children"].push_back(nodes.size());
    nodes.push_back(std::move(node));
    if (!info.body) used.push_back("OMI_physics_body");
    used.push_back("OMI_physics_shape");
  }
  return nodes;
}

// The baked maps as images over the last three buffer views, mip-mapped, clamped at the atlas
// border (the dilation fills every texel).
void add_textures(json& doc, const std::string& name) {
  const std::size_t first_view = doc["bufferViews"].size() - 3;
  const char* names[3] = {"baseColor", "normal", "occlusionRoughnessMetallic"};
  for (std::size_t i = 0; i < 3; ++i) {
    doc["images"].push_back(
        {{"name", name + "-" + names[i]}, {"bufferView", first_view + i}, {"mimeType", "image/png"}});
    doc["textures"].push_back({{"sampler", 0}, {"source", i}});
  }
  doc["samplers"] = json::array({{{"magFilter", 9729}, {"minFilter", 9987}, {"wrapS", 33071}, {"wrapT", 33071}}});
}

json document(const std::vector<Part>& parts, const ExportInfo& info, Binary& binary, json buffer) {
  MeshTables tables = mesh_tables(parts, info);
  json used = info.body ? json::array({"OMI_physics_body"}) : json::array();
  json required = json::array(), extensions = json::object();
  json nodes = scene_nodes(parts, info, tables.meshes.size(), used, extensions);
  if (info.compress != Compress::none) {
    used.push_back("KHR_mesh_quantization");
    required.push_back("KHR_mesh_quantization");
  }
  json buffers = json::array({std::move(buffer)});
  if (info.compress == Compress::meshopt) {
    used.push_back("EXT_meshopt_compression");
    required.push_back("EXT_meshopt_compression");
    buffers.push_back(
        {{"byteLength", binary.fallback_bytes}, {"extensions", {{"EXT_meshopt_compression", {{"fallback", true}}}}}});
  }
  json doc = json{
      {"asset",
       {{"version", "2.0"},
        {"generator", std::string("rockd ") + kRockdVersion},
        // The key and the canonical parameters, a query string that asks rockd for this file again
        // (its pairs are every parameter that shapes the bytes; no second copy as an object).
        {"extras", {{"rockd", {{"key", info.key.hex()}, {"canonical", info.key.text}}}}}}},
      {"scene", 0},
      {"scenes", json::array({{{"nodes", {0}}}})},
      {"nodes", nodes},
      {"meshes", std::move(tables.meshes)},
      {"materials", json::array({material(info, material_look(info.material))})},
      {"accessors", std::move(tables.accessors)},
      {"bufferViews", std::move(binary.views)},
      {"buffers", buffers},
  };
  if (info.textures) add_textures(doc, "rock-" + info.key.hex());
  if (!used.empty()) doc["extensionsUsed"] = used;
  if (!required.empty()) doc["extensionsRequired"] = required;
  if (!extensions.empty()) doc["extensions"] = extensions;
  return doc;
}

void append_u32(std::string& out, std::uint32_t v) {
  const char b[4] = {char(v & 0xff), char((v >> 8) & 0xff), char((v >> 16) & 0xff), char(v >> 24)};
  out.append(b, 4);
}

// RFC 4648 base64, for the data URI of a .gltf.
void append_base64(std::string& out, const char* data, std::size_t n) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* p = reinterpret_cast<const unsigned char*>(data);
  std::size_t at = out.size();
  out.resize(at + (n + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < n; i += 3) {
    const std::uint32_t v = (p[i] << 16) | (p[i + 1] << 8) | p[i + 2];
    out[at++] = kAlphabet[v >> 18];
    out[at++] = kAlphabet[(v >> 12) & 63];
    out[at++] = kAlphabet[(v >> 6) & 63];
    out[at++] = kAlphabet[v & 63];
  }
  if (i < n) {
    const std::uint32_t v = (p[i] << 16) | (i + 1 < n ? p[i + 1] << 8 : 0);
    out[at++] = kAlphabet[v >> 18];
    out[at++] = kAlphabet[(v >> 12) & 63];
    out[at++] = i + 1 < n ? kAlphabet[(v >> 6) & 63] : '=';
    out[at++] = '=';
  }
}

}  // namespace

std::string encode_glb(const VertexBuffer& vb, const ExportInfo& info) {
  const std::vector<Part> parts = parts_of(vb, info);
  Binary binary = binary_of(parts, info, false);
  const std::size_t bin = binary.size;
  const std::string packed = std::move(binary.bytes);  // empty unless meshopt
  std::string text = document(parts, info, binary, {{"byteLength", bin}}).dump();
  text.resize(pad4(text.size()), ' ');  // the JSON chunk is padded with spaces
  std::string out;
  out.reserve(12 + 8 + text.size() + 8 + bin);
  out.append("glTF", 4);
  append_u32(out, 2);
  append_u32(out, static_cast<std::uint32_t>(12 + 8 + text.size() + 8 + bin));
  append_u32(out, static_cast<std::uint32_t>(text.size()));
  out.append("JSON", 4);
  out += text;
  append_u32(out, static_cast<std::uint32_t>(bin));
  out.append("BIN\0", 4);
  if (info.compress == Compress::meshopt)
    out += packed;
  else
    append_blocks(parts, info, out);
  return out;
}

std::string encode_gltf(const VertexBuffer& vb, const ExportInfo& info) {
  const std::vector<Part> parts = parts_of(vb, info);
  Binary binary = binary_of(parts, info);
  std::string uri = "data:application/octet-stream;base64,";
  append_base64(uri, binary.bytes.data(), binary.bytes.size());
  const std::size_t length = binary.bytes.size();
  std::string out = document(parts, info, binary, {{"byteLength", length}, {"uri", std::move(uri)}}).dump();
  out += '\n';
  return out;
}

}  // namespace rock
