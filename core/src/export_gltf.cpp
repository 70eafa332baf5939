// glTF 2.0 export (Khronos glTF 2.0 specification, sections 3 and 4.4 "GLB File Format").
//
// The JSON is built with nlohmann::json and the binary data goes straight from the vertex
// buffer into the one output string: a GLB is written with a single copy of the mesh data.
// (tinygltf's writer copies the buffer four times on the way to a string, which made encoding
// cost several memcpys of the output; tinygltf stays as the independent loader in the tests.)
// Every output must pass the Khronos glTF Validator with no errors and no warnings.
#include <cstring>
#include <nlohmann/json.hpp>

#include "rock/export.hpp"
#include "rock/material.hpp"

namespace rock {
namespace {

using nlohmann::json;

constexpr int kFloat = 5126, kUnsignedShort = 5123, kUnsignedInt = 5125;
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;

std::size_t pad4(std::size_t n) { return (n + 3) & ~std::size_t{3}; }

// Where each block lives inside the binary buffer.
struct Layout {
  std::size_t attr_bytes;  // positions, then normals, each this long
  std::size_t index_bytes;
  bool short_indices;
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

json document(const VertexBuffer& vb, const Layout& l, const ExportInfo& info, json buffer) {
  json params = json::object();
  for (const auto& [name, value] : info.fields) params[name] = value;
  const MaterialLook look = material_look(info.material);
  json doc = json{
      {"asset",
       {{"version", "2.0"},
        {"generator", std::string("rockd ") + kRockdVersion},
        {"extras", {{"rockd", {{"key", info.key.hex()}, {"canonical", info.key.text}, {"params", params}}}}}}},
      {"scene", 0},
      {"scenes", json::array({{{"nodes", {0}}}})},
      {"nodes", json::array({rock_node(info)})},
      {"meshes", json::array({{{"name", "rock"},
                               {"primitives", json::array({{{"attributes", {{"POSITION", 0}, {"NORMAL", 1}}},
                                                            {"indices", 2},
                                                            {"material", 0},
                                                            {"mode", 4}}})}}})},
      {"materials",
       json::array({{{"name", to_string(info.material)},
                     {"pbrMetallicRoughness",
                      {{"baseColorFactor", {look.base_color[0], look.base_color[1], look.base_color[2], 1.0}},
                       {"metallicFactor", look.metallic},
                       {"roughnessFactor", look.roughness}}}}})},
      {"accessors", json::array({
                        {{"bufferView", 0},
                         {"componentType", kFloat},
                         {"count", vb.vertex_count()},
                         {"type", "VEC3"},
                         {"min", {vb.min[0], vb.min[1], vb.min[2]}},
                         {"max", {vb.max[0], vb.max[1], vb.max[2]}}},
                        {{"bufferView", 1}, {"componentType", kFloat}, {"count", vb.vertex_count()}, {"type", "VEC3"}},
                        {{"bufferView", 2},
                         {"componentType", l.short_indices ? kUnsignedShort : kUnsignedInt},
                         {"count", vb.indices.size()},
                         {"type", "SCALAR"}},
                    })},
      {"bufferViews",
       json::array({
           {{"buffer", 0}, {"byteOffset", 0}, {"byteLength", l.attr_bytes}, {"target", kArrayBuffer}},
           {{"buffer", 0}, {"byteOffset", l.attr_bytes}, {"byteLength", l.attr_bytes}, {"target", kArrayBuffer}},
           {{"buffer", 0},
            {"byteOffset", 2 * l.attr_bytes},
            {"byteLength", l.index_bytes},
            {"target", kElementArrayBuffer}},
       })},
      {"buffers", json::array({std::move(buffer)})},
  };
  if (info.body) doc["extensionsUsed"] = json::array({"OMI_physics_body"});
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
  return {canonical_key(params), canonical_fields(params), params.material, std::nullopt};
}

std::string encode_glb(const VertexBuffer& vb, const ExportInfo& info) {
  const Layout l = layout_of(vb);
  std::string text = document(vb, l, info, {{"byteLength", l.total()}}).dump();
  text.resize(pad4(text.size()), ' ');  // the JSON chunk is padded with spaces
  std::string out;
  out.reserve(12 + 8 + text.size() + 8 + l.total());
  out.append("glTF", 4);
  append_u32(out, 2);
  append_u32(out, static_cast<std::uint32_t>(12 + 8 + text.size() + 8 + l.total()));
  append_u32(out, static_cast<std::uint32_t>(text.size()));
  out.append("JSON", 4);
  out += text;
  append_u32(out, static_cast<std::uint32_t>(l.total()));
  out.append("BIN\0", 4);
  const std::size_t at = out.size();
  out.resize(at + l.total());
  write_binary(vb, l, out.data() + at);
  return out;
}

std::string encode_gltf(const VertexBuffer& vb, const ExportInfo& info) {
  const Layout l = layout_of(vb);
  std::string bin(l.total(), '\0');
  write_binary(vb, l, bin.data());
  std::string uri = "data:application/octet-stream;base64,";
  append_base64(uri, bin.data(), bin.size());
  std::string out = document(vb, l, info, {{"byteLength", l.total()}, {"uri", std::move(uri)}}).dump();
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
  return encode(make_vertex_buffer(mesh, params.normals, params.mix), params.format, info);
}

}  // namespace rock
