// glTF 2.0 export through tinygltf (Khronos glTF 2.0 specification). The output must pass the
// Khronos glTF Validator with no errors and no warnings; tests/gltf_validator checks that.
#include "rock/export.hpp"

#define TINYGLTF_NO_INCLUDE_STB_IMAGE
#define TINYGLTF_NO_INCLUDE_STB_IMAGE_WRITE
#include <tiny_gltf.h>

#include <cstring>
#include <sstream>

namespace rock {
namespace {

constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;

tinygltf::Value canonical_extras(const ExportInfo& info) {
  tinygltf::Value::Object params;
  for (const auto& [name, value] : info.fields) params[name] = tinygltf::Value(value);
  tinygltf::Value::Object rockd;
  rockd["key"] = tinygltf::Value(info.key.hex());
  rockd["canonical"] = tinygltf::Value(info.key.text);
  rockd["params"] = tinygltf::Value(std::move(params));
  tinygltf::Value::Object extras;
  extras["rockd"] = tinygltf::Value(std::move(rockd));
  return tinygltf::Value(std::move(extras));
}

tinygltf::Model make_model(const VertexBuffer& vb, const ExportInfo& info) {
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = std::string("rockd ") + kRockdVersion;
  model.asset.extras = canonical_extras(info);

  const std::size_t n = vb.vertex_count();
  const bool short_indices = n <= 65535;  // 65535 itself is the primitive-restart value; stay below
  const std::size_t attr_bytes = n * 3 * sizeof(float);
  const std::size_t index_bytes = vb.indices.size() * (short_indices ? 2 : 4);

  tinygltf::Buffer buffer;
  buffer.data.resize(2 * attr_bytes + ((index_bytes + 3) & ~std::size_t{3}));
  unsigned char* out = buffer.data.data();
  std::memcpy(out, vb.positions.data(), attr_bytes);
  std::memcpy(out + attr_bytes, vb.normals.data(), attr_bytes);
  if (short_indices) {
    auto* idx = reinterpret_cast<std::uint16_t*>(out + 2 * attr_bytes);
    for (std::size_t i = 0; i < vb.indices.size(); ++i) idx[i] = static_cast<std::uint16_t>(vb.indices[i]);
  } else {
    std::memcpy(out + 2 * attr_bytes, vb.indices.data(), index_bytes);
  }
  model.buffers.push_back(std::move(buffer));

  auto view = [&](std::size_t offset, std::size_t length, int target) {
    tinygltf::BufferView v;
    v.buffer = 0;
    v.byteOffset = offset;
    v.byteLength = length;
    v.target = target;
    model.bufferViews.push_back(v);
    return static_cast<int>(model.bufferViews.size() - 1);
  };
  auto accessor = [&](int buffer_view, int component, int type, std::size_t count) {
    tinygltf::Accessor a;
    a.bufferView = buffer_view;
    a.componentType = component;
    a.type = type;
    a.count = count;
    model.accessors.push_back(a);
    return static_cast<int>(model.accessors.size() - 1);
  };
  const int pos = accessor(view(0, attr_bytes, kArrayBuffer), TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, n);
  model.accessors[pos].minValues = {vb.min[0], vb.min[1], vb.min[2]};
  model.accessors[pos].maxValues = {vb.max[0], vb.max[1], vb.max[2]};
  const int nrm = accessor(view(attr_bytes, attr_bytes, kArrayBuffer), TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, n);
  const int idx = accessor(view(2 * attr_bytes, index_bytes, kElementArrayBuffer),
                           short_indices ? TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT : TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT,
                           TINYGLTF_TYPE_SCALAR, vb.indices.size());

  tinygltf::Material material;
  const bool gem = info.material == Material::gem;
  material.name = gem ? "gem" : "granite";
  material.pbrMetallicRoughness.baseColorFactor = gem ? std::vector<double>{0.42, 0.55, 0.5, 1.0}
                                                      : std::vector<double>{0.46, 0.45, 0.43, 1.0};
  material.pbrMetallicRoughness.metallicFactor = 0.0;
  material.pbrMetallicRoughness.roughnessFactor = gem ? 0.08 : 0.92;
  model.materials.push_back(material);

  tinygltf::Primitive prim;
  prim.attributes["POSITION"] = pos;
  prim.attributes["NORMAL"] = nrm;
  prim.indices = idx;
  prim.material = 0;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  tinygltf::Mesh mesh;
  mesh.name = "rock";
  mesh.primitives.push_back(prim);
  model.meshes.push_back(mesh);

  tinygltf::Node node;
  node.name = "rock-" + info.key.hex();
  node.mesh = 0;
  model.nodes.push_back(node);
  tinygltf::Scene scene;
  scene.nodes.push_back(0);
  model.scenes.push_back(scene);
  model.defaultScene = 0;
  return model;
}

std::string write(const tinygltf::Model& model, bool binary) {
  std::ostringstream out(std::ios::binary);
  tinygltf::TinyGLTF gltf;
  gltf.WriteGltfSceneToStream(&model, out, /*prettyPrint=*/false, binary);
  return std::move(out).str();
}

}  // namespace

ExportInfo export_info(const Params& params) {
  return {canonical_key(params), canonical_fields(params), params.material};
}

std::string encode_rock(const Mesh& mesh, const Params& params) {
  return encode(make_vertex_buffer(mesh, params.normals, params.mix), params.format, export_info(params));
}

std::string encode_glb(const VertexBuffer& vb, const ExportInfo& info) { return write(make_model(vb, info), true); }
std::string encode_gltf(const VertexBuffer& vb, const ExportInfo& info) { return write(make_model(vb, info), false); }

std::string encode(const VertexBuffer& vb, Format format, const ExportInfo& info) {
  switch (format) {
    case Format::glb: return encode_glb(vb, info);
    case Format::gltf: return encode_gltf(vb, info);
    case Format::obj: return encode_obj(vb, info);
  }
  return {};
}

}  // namespace rock
