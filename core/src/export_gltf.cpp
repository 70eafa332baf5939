// glTF 2.0 export (Khronos glTF 2.0 specification, sections 3 and 4.4 "GLB File Format").
//
// The JSON is built with nlohmann::json and the binary data goes straight from the vertex
// buffer into the one output string: a GLB is written with a single copy of the mesh data.
// (tinygltf's writer copies the buffer four times on the way to a string, which made encoding
// cost several memcpys of the output; tinygltf stays as the independent loader in the tests.)
// Every output must pass the Khronos glTF Validator with no errors and no warnings.
#include <cstring>
#include <nlohmann/json.hpp>
#include <ranges>

#include "rock/collider.hpp"
#include "rock/export.hpp"
#include "rock/generate.hpp"
#include "rock/material.hpp"

namespace rock {
namespace {

using nlohmann::json;

constexpr int kFloat = 5126, kUnsignedShort = 5123, kUnsignedInt = 5125;
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;

std::size_t pad4(std::size_t n) { return (n + 3) & ~std::size_t{3}; }

// Where each block of one mesh lives inside the binary buffer.
struct Layout {
  std::size_t attr_bytes;  // positions, then normals, each this long
  std::size_t index_bytes;
  bool short_indices;
  std::size_t offset = 0;  // of this mesh's blocks in the buffer
  std::size_t total() const { return pad4(2 * attr_bytes + index_bytes); }
};

Layout layout_of(const VertexBuffer& vb) {
  // 65535 is the primitive-restart value of 16-bit indices; stay below it.
  const bool short_indices = vb.vertex_count() < 65535;
  return {vb.positions.size() * sizeof(float), vb.indices.size() * (short_indices ? 2 : 4), short_indices};
}

void write_binary(const VertexBuffer& vb, const Layout& l, char* out) {
  std::memcpy(out, vb.positions.data(), l.attr_bytes);
  std::memcpy(out + l.attr_bytes, vb.normals.data(), l.attr_bytes);
  char* idx = out + 2 * l.attr_bytes;
  if (l.short_indices) {
    for (std::size_t i = 0; i < vb.indices.size(); ++i) {
      const auto v = static_cast<std::uint16_t>(vb.indices[i]);
      std::memcpy(idx + 2 * i, &v, 2);
    }
  } else {
    std::memcpy(idx, vb.indices.data(), l.index_bytes);
  }
  std::memset(idx + l.index_bytes, 0, l.total() - 2 * l.attr_bytes - l.index_bytes);
}

json vec3(Vec3 v) { return json::array({v.x, v.y, v.z}); }

// Every mesh of the file in buffer order: the rock, its further levels, its collider.
std::vector<const VertexBuffer*> parts_of(const VertexBuffer& vb, const ExportInfo& info) {
  std::vector<const VertexBuffer*> parts = {&vb};
  for (const VertexBuffer& lod : info.lods) parts.push_back(&lod);
  if (info.collider) parts.push_back(&*info.collider);
  return parts;
}

std::vector<Layout> layouts_of(const std::vector<const VertexBuffer*>& parts) {
  std::vector<Layout> out;
  std::size_t offset = 0;
  for (const VertexBuffer* vb : parts) {
    out.push_back(layout_of(*vb));
    out.back().offset = offset;
    offset += out.back().total();
  }
  return out;
}

std::size_t total_of(const std::vector<Layout>& layouts) {
  return layouts.empty() ? 0 : layouts.back().offset + layouts.back().total();
}

// The rock's node: its mesh, and as a dynamic rigid body when the physics is known.
json rock_node(const ExportInfo& info) {
  json node = {{"name", "rock-" + info.key.hex()}, {"mesh", 0}};
  if (!info.body) return node;
  const RigidBody& b = *info.body;
  node["extensions"]["OMI_physics_body"]["motion"] = {
      {"type", "dynamic"},
      {"mass", b.mass},
      {"centerOfMass", vec3(b.center_of_mass)},
      {"inertiaDiagonal", b.principal_moments},
      {"inertiaOrientation", b.orientation},
  };
  json tensor = json::array();
  for (const auto& row : b.inertia) tensor.push_back(row);
  node["extras"]["rockd"]["physics"] = {
      {"mass", b.mass},
      {"center_of_mass", vec3(b.center_of_mass)},
      {"inertia", tensor},
      {"principal_moments", b.principal_moments},
      {"principal_axes",
       json::array({vec3(b.principal_axes[0]), vec3(b.principal_axes[1]), vec3(b.principal_axes[2])})},
  };
  return node;
}

json document(const VertexBuffer& vb, const ExportInfo& info, json buffer) {
  json params = json::object();
  for (const auto& [name, value] : info.fields) params[name] = value;
  const MaterialLook look = material_look(info.material);
  const std::vector<const VertexBuffer*> parts = parts_of(vb, info);
  const std::vector<Layout> layouts = layouts_of(parts);
  const std::string name = "rock-" + info.key.hex();
  json accessors = json::array(), views = json::array(), meshes = json::array();
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const VertexBuffer& part = *parts[i];
    const Layout& l = layouts[i];
    const std::size_t view = views.size(), accessor = accessors.size();
    views.push_back({{"buffer", 0}, {"byteOffset", l.offset}, {"byteLength", l.attr_bytes}, {"target", kArrayBuffer}});
    views.push_back({{"buffer", 0},
                     {"byteOffset", l.offset + l.attr_bytes},
                     {"byteLength", l.attr_bytes},
                     {"target", kArrayBuffer}});
    views.push_back({{"buffer", 0},
                     {"byteOffset", l.offset + 2 * l.attr_bytes},
                     {"byteLength", l.index_bytes},
                     {"target", kElementArrayBuffer}});
    accessors.push_back({{"bufferView", view},
                         {"componentType", kFloat},
                         {"count", part.vertex_count()},
                         {"type", "VEC3"},
                         {"min", {part.min[0], part.min[1], part.min[2]}},
                         {"max", {part.max[0], part.max[1], part.max[2]}}});
    accessors.push_back(
        {{"bufferView", view + 1}, {"componentType", kFloat}, {"count", part.vertex_count()}, {"type", "VEC3"}});
    accessors.push_back({{"bufferView", view + 2},
                         {"componentType", l.short_indices ? kUnsignedShort : kUnsignedInt},
                         {"count", part.indices.size()},
                         {"type", "SCALAR"}});
    const bool collider = info.collider && i + 1 == parts.size();
    json primitive = {
        {"attributes", {{"POSITION", accessor}, {"NORMAL", accessor + 1}}}, {"indices", accessor + 2}, {"mode", 4}};
    if (!collider) primitive["material"] = 0;
    meshes.push_back({{"name", collider ? "collider"
                               : i == 0 ? "rock"
                                        : "rock_LOD" + std::to_string(i)},
                      {"primitives", json::array({primitive})}});
  }
  json nodes = json::array({rock_node(info)});
  json used = info.body ? json::array({"OMI_physics_body"}) : json::array();
  json extensions = json::object();
  if (!info.lods.empty()) {
    // MSFT_lod: the rock's node lists the coarser nodes; each level is drawn while the rock covers
    // at least its share of the screen's height (halving with each level, the last one down to 0).
    nodes[0]["name"] = name + "_LOD0";
    json ids = json::array(), coverage = json::array();
    double share = 0.5;
    for (std::size_t n = 1; n <= info.lods.size(); ++n, share /= 2) {
      ids.push_back(nodes.size());
      coverage.push_back(share);
      nodes.push_back({{"name", name + "_LOD" + std::to_string(n)}, {"mesh", n}});
    }
    coverage.push_back(0);
    nodes[0]["extensions"]["MSFT_lod"] = {{"ids", ids}};
    nodes[0]["extras"]["MSFT_screencoverage"] = coverage;
    used.push_back("MSFT_lod");
  }
  if (info.collider) {
    // A child of the rock's body node, so engines take it as that body's shape.
    const std::size_t node = nodes.size();
    nodes.push_back({{"name", name + "-convcolonly"},
                     {"mesh", meshes.size() - 1},
                     {"extensions", {{"OMI_physics_body", {{"collider", {{"shape", 0}}}}}}}});
    nodes[0]["children"] = json::array({node});
    extensions["OMI_physics_shape"]["shapes"] =
        json::array({{{"type", "convex"}, {"convex", {{"mesh", meshes.size() - 1}}}}});
    if (!info.body) used.push_back("OMI_physics_body");
    used.push_back("OMI_physics_shape");
  }
  json doc = json{
      {"asset",
       {{"version", "2.0"},
        {"generator", std::string("rockd ") + kRockdVersion},
        {"extras", {{"rockd", {{"key", info.key.hex()}, {"canonical", info.key.text}, {"params", params}}}}}}},
      {"scene", 0},
      {"scenes", json::array({{{"nodes", {0}}}})},
      {"nodes", nodes},
      {"meshes", meshes},
      {"materials",
       json::array({{{"name", to_string(info.material)},
                     {"pbrMetallicRoughness",
                      {{"baseColorFactor", {look.base_color[0], look.base_color[1], look.base_color[2], 1.0}},
                       {"metallicFactor", look.metallic},
                       {"roughnessFactor", look.roughness}}}}})},
      {"accessors", accessors},
      {"bufferViews", views},
      {"buffers", json::array({std::move(buffer)})},
  };
  if (!used.empty()) doc["extensionsUsed"] = used;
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

ExportInfo export_info(const Params& params) {
  return {canonical_key(params), canonical_fields(params), params.material, std::nullopt, {}, std::nullopt};
}

void write_parts(const VertexBuffer& vb, const ExportInfo& info, char* out) {
  const std::vector<const VertexBuffer*> parts = parts_of(vb, info);
  const std::vector<Layout> layouts = layouts_of(parts);
  for (std::size_t i = 0; i < parts.size(); ++i) write_binary(*parts[i], layouts[i], out + layouts[i].offset);
}

std::string encode_glb(const VertexBuffer& vb, const ExportInfo& info) {
  const std::size_t total = total_of(layouts_of(parts_of(vb, info)));
  std::string text = document(vb, info, {{"byteLength", total}}).dump();
  text.resize(pad4(text.size()), ' ');  // the JSON chunk is padded with spaces
  std::string out;
  out.reserve(12 + 8 + text.size() + 8 + total);
  out.append("glTF", 4);
  append_u32(out, 2);
  append_u32(out, static_cast<std::uint32_t>(12 + 8 + text.size() + 8 + total));
  append_u32(out, static_cast<std::uint32_t>(text.size()));
  out.append("JSON", 4);
  out += text;
  append_u32(out, static_cast<std::uint32_t>(total));
  out.append("BIN\0", 4);
  const std::size_t at = out.size();
  out.resize(at + total);
  write_parts(vb, info, out.data() + at);
  return out;
}

std::string encode_gltf(const VertexBuffer& vb, const ExportInfo& info) {
  const std::size_t total = total_of(layouts_of(parts_of(vb, info)));
  std::string bin(total, '\0');
  write_parts(vb, info, bin.data());
  std::string uri = "data:application/octet-stream;base64,";
  append_base64(uri, bin.data(), bin.size());
  std::string out = document(vb, info, {{"byteLength", total}, {"uri", std::move(uri)}}).dump();
  out += '\n';
  return out;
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

std::string encode_rock(const Mesh& mesh, const Params& params) {
  ExportInfo info = export_info(params);
  info.body = rigid_body(mesh, params.density);
  if (params.format != Format::obj) {
    if (params.lods)
      for (const LodLevel& level : rock_lods(mesh, params, kMaxLod - params.lod) | std::views::drop(1))
        info.lods.push_back(make_vertex_buffer(level.mesh, params.normals, params.mix));
    if (params.collider != ColliderKind::none)
      info.collider =
          make_vertex_buffer(make_collider(mesh, params.collider, params.hull_vertices).mesh, Normals::flat, 0);
  }
  return encode(make_vertex_buffer(mesh, params.normals, params.mix), params.format, info);
}

}  // namespace rock
