// Export (glTF 2.0 and OBJ): round trips through a loader, the metadata, and byte-for-byte determinism.
#include <gtest/gtest.h>
#define TINYGLTF_NO_INCLUDE_STB_IMAGE
#define TINYGLTF_NO_INCLUDE_STB_IMAGE_WRITE
#include <tiny_gltf.h>
#include <xxhash.h>

#include <cstring>
#include <sstream>
#include <thread>

#include "rock/collider.hpp"
#include "rock/export.hpp"
#include "rock/generate.hpp"
#include "rock/noise.hpp"
#include "rock/vertex_buffer.hpp"

namespace rock {
namespace {

Params params(std::vector<RawParam> raw) {
  auto p = parse_params(raw);
  EXPECT_TRUE(p) << p.error().detail;
  return p.value();
}

tinygltf::Model load(const std::string& bytes, bool binary) {
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string err, warn;
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  const bool ok =
      binary ? loader.LoadBinaryFromMemory(&model, &err, &warn, data, static_cast<unsigned>(bytes.size()))
             : loader.LoadASCIIFromString(&model, &err, &warn, bytes.data(), static_cast<unsigned>(bytes.size()), "");
  EXPECT_TRUE(ok) << err;
  EXPECT_EQ(warn, "");
  return model;
}

template <class T>
std::vector<T> read_accessor(const tinygltf::Model& m, int index) {
  const auto& a = m.accessors[index];
  const auto& v = m.bufferViews[a.bufferView];
  const int components = a.type == TINYGLTF_TYPE_VEC3 ? 3 : 1;
  std::vector<T> out(a.count * components);
  std::memcpy(out.data(), m.buffers[v.buffer].data.data() + v.byteOffset + a.byteOffset, out.size() * sizeof(T));
  return out;
}

void expect_round_trip(const std::string& bytes, bool binary, const VertexBuffer& vb, const Params& p) {
  const tinygltf::Model m = load(bytes, binary);
  ASSERT_EQ(m.meshes.size(), 1u);
  const auto& prim = m.meshes[0].primitives[0];
  EXPECT_EQ(read_accessor<float>(m, prim.attributes.at("POSITION")), vb.positions);
  EXPECT_EQ(read_accessor<float>(m, prim.attributes.at("NORMAL")), vb.normals);
  const auto& idx = m.accessors[prim.indices];
  std::vector<std::uint32_t> indices;
  if (idx.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) {
    for (auto i : read_accessor<std::uint16_t>(m, prim.indices)) indices.push_back(i);
  } else {
    indices = read_accessor<std::uint32_t>(m, prim.indices);
  }
  EXPECT_EQ(indices, vb.indices);
  EXPECT_EQ(idx.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, vb.vertex_count() < 65535);
  EXPECT_EQ(m.asset.generator, std::string("rockd ") + kRockdVersion);
  const auto key = canonical_key(p);
  EXPECT_EQ(m.asset.extras.Get("rockd").Get("key").Get<std::string>(), key.hex());
  EXPECT_EQ(m.asset.extras.Get("rockd").Get("canonical").Get<std::string>(), key.text);
  EXPECT_FALSE(m.asset.extras.Get("rockd").Has("params"));  // the canonical text says it once
  ASSERT_EQ(m.materials.size(), 1u);
}

TEST(Export, GlbAndGltfRoundTripThroughTinygltf) {
  for (const char* normals : {"smooth", "flat", "mix"})
    for (const char* iterations : {"0", "3", "6"}) {  // icosa 6: 40,962 shared / 245,760 flat vertices
      const Params p = params({{"seed", "7"}, {"normals", normals}, {"iterations", iterations}});
      const Mesh mesh = generate(p);
      const VertexBuffer vb = make_vertex_buffer(mesh, p.normals, p.mix);
      SCOPED_TRACE(std::string(normals) + " iterations=" + iterations);
      expect_round_trip(encode_glb(vb, export_info(p)), true, vb, p);
      expect_round_trip(encode_gltf(vb, export_info(p)), false, vb, p);
    }
}

// The node is a dynamic rigid body (OMI_physics_body): mass, centre and principal inertia.
TEST(Export, TheNodeCarriesItsRigidBody) {
  const Params p = params({{"preset", "block"}, {"seed", "2"}, {"density", "2500"}});
  const Mesh mesh = generate(p);
  const RigidBody body = rigid_body(mesh, 2500);
  const tinygltf::Model m = load(encode_rock(mesh, p), true);
  // The root carries the body, the render node beneath it the mesh.
  ASSERT_EQ(m.nodes.size(), 2u);
  EXPECT_EQ(m.scenes[0].nodes, std::vector<int>{0});
  EXPECT_EQ(m.nodes[0].mesh, -1);
  EXPECT_EQ(m.nodes[0].children, std::vector<int>{1});
  EXPECT_EQ(m.nodes[1].name, "rock-" + canonical_key(p).hex() + "-mesh");
  EXPECT_EQ(m.nodes[1].mesh, 0);
  ASSERT_TRUE(m.nodes[0].extensions.count("OMI_physics_body"));
  const auto& motion = m.nodes[0].extensions.at("OMI_physics_body").Get("motion");
  EXPECT_EQ(motion.Get("type").Get<std::string>(), "dynamic");
  EXPECT_DOUBLE_EQ(motion.Get("mass").GetNumberAsDouble(), body.mass);
  EXPECT_DOUBLE_EQ(motion.Get("centerOfMass").Get(1).GetNumberAsDouble(), body.center_of_mass.y);
  EXPECT_DOUBLE_EQ(motion.Get("inertiaDiagonal").Get(0).GetNumberAsDouble(), body.principal_moments[0]);
  EXPECT_EQ(motion.Get("inertiaOrientation").ArrayLen(), 4u);
  EXPECT_EQ(m.extensionsUsed, std::vector<std::string>{"OMI_physics_body"});
  EXPECT_DOUBLE_EQ(m.nodes[0].extras.Get("rockd").Get("physics").Get("inertia").Get(2).Get(2).GetNumberAsDouble(),
                   body.inertia[2][2]);
}

// lods=true and collider=hull: one file for engines that take one. The root carries the body;
// beneath it LOD0 lists the coarser nodes (outside the scene) under MSFT_lod, and the collider is
// a node without a mesh, so no viewer draws it, that OMI_physics_shape makes the body's shape.
TEST(Export, GameReadyGlbHasLodNodesAndACollider) {
  const Params p = params({{"seed", "5"}, {"lods", "true"}, {"collider", "hull"}, {"hull_vertices", "32"}});
  const Mesh mesh = generate(p);
  const tinygltf::Model m = load(encode_rock(mesh, p), true);
  const std::string name = "rock-" + canonical_key(p).hex();
  ASSERT_EQ(m.nodes.size(), 7u);  // the root, LOD0 … LOD4 and the collider
  EXPECT_EQ(m.nodes[0].name, name);
  EXPECT_TRUE(m.nodes[0].extensions.count("OMI_physics_body"));
  ASSERT_EQ(m.nodes[0].children.size(), 2u);
  const auto& lod0 = m.nodes[static_cast<std::size_t>(m.nodes[0].children[0])];
  EXPECT_EQ(lod0.name, name + "_LOD0");
  const auto& lod = lod0.extensions.at("MSFT_lod").Get("ids");
  ASSERT_EQ(lod.ArrayLen(), 4u);
  const auto chain = rock_lods(mesh, p, kMaxLod);
  for (int n = 1; n <= 4; ++n) {
    const int id = lod.Get(n - 1).GetNumberAsInt();
    for (const auto& other : m.nodes) EXPECT_EQ(std::count(other.children.begin(), other.children.end(), id), 0);
    const auto& node = m.nodes[static_cast<std::size_t>(id)];
    EXPECT_EQ(node.name, name + "_LOD" + std::to_string(n));
    const auto& indices = m.accessors[static_cast<std::size_t>(m.meshes[node.mesh].primitives[0].indices)];
    EXPECT_EQ(indices.count, 3 * chain[n].mesh.triangles.size());
  }
  EXPECT_EQ(lod0.extras.Get("MSFT_screencoverage").ArrayLen(), 5u);
  const auto& collider = m.nodes[static_cast<std::size_t>(m.nodes[0].children[1])];
  EXPECT_EQ(collider.name, name + "-convcolonly");
  EXPECT_EQ(collider.mesh, -1);  // nothing to draw
  EXPECT_EQ(collider.extensions.at("OMI_physics_body").Get("collider").Get("shape").GetNumberAsInt(), 0);
  const auto& shape = m.extensions.at("OMI_physics_shape").Get("shapes").Get(0);
  EXPECT_EQ(shape.Get("type").Get<std::string>(), "convex");
  const auto& hull = m.meshes[static_cast<std::size_t>(shape.Get("convex").Get("mesh").GetNumberAsInt())];
  EXPECT_EQ(hull.name, name + "-collider");
  EXPECT_EQ(hull.primitives[0].material, -1);  // no material: not for show
  EXPECT_LE(m.accessors[static_cast<std::size_t>(hull.primitives[0].attributes.at("POSITION"))].count, 32u);
  // Without them the file is the root and the rock.
  const Params plain = params({{"seed", "5"}});
  EXPECT_EQ(load(encode_rock(generate(plain), plain), true).nodes.size(), 2u);
}

// collider=box: OMI_physics_shape's box, sized and placed by the collider node's translation and
// rotation, containing every vertex; no mesh at all for it under layout=gltf.
TEST(Export, BoxColliderIsAnOmiBox) {
  const Params p = params({{"preset", "block"}, {"seed", "3"}, {"collider", "box"}});
  const Mesh mesh = generate(p);
  const tinygltf::Model m = load(encode_rock(mesh, p), true);
  ASSERT_EQ(m.meshes.size(), 1u);
  const auto& node = m.nodes[static_cast<std::size_t>(m.nodes[0].children.at(1))];
  const auto& shape = m.extensions.at("OMI_physics_shape").Get("shapes").Get(0);
  ASSERT_EQ(shape.Get("type").Get<std::string>(), "box");
  const auto& size = shape.Get("box").Get("size");
  ASSERT_EQ(node.rotation.size(), 4u);
  ASSERT_EQ(node.translation.size(), 3u);
  const double x = node.rotation[0], y = node.rotation[1], z = node.rotation[2], w = node.rotation[3];
  EXPECT_NEAR(x * x + y * y + z * z + w * w, 1, 1e-12);
  // The box's axes are the columns of the quaternion's rotation matrix.
  const Vec3 axes[3] = {{1 - 2 * (y * y + z * z), 2 * (x * y + z * w), 2 * (x * z - y * w)},
                        {2 * (x * y - z * w), 1 - 2 * (x * x + z * z), 2 * (y * z + x * w)},
                        {2 * (x * z + y * w), 2 * (y * z - x * w), 1 - 2 * (x * x + y * y)}};
  const Vec3 c{node.translation[0], node.translation[1], node.translation[2]};
  for (const Vec3& q : mesh.positions)
    for (int a = 0; a < 3; ++a) EXPECT_LE(std::abs(dot(q - c, axes[a])), 0.5 * size.Get(a).GetNumberAsDouble() + 1e-9);
  // The box is tight: its volume is that of the principal box the collider routes serve.
  EXPECT_NEAR(size.Get(0).GetNumberAsDouble() * size.Get(1).GetNumberAsDouble() * size.Get(2).GetNumberAsDouble(),
              make_collider(mesh, ColliderKind::box, 64).volume, 1e-9);
}

// layout=godot3: Godot 3's import hints instead: the collider node draws its mesh (8 corners for
// a box, placed by the node) so that the -convcolonly suffix makes a convex shape of it; levels
// and compression are refused, naming the parameter.
TEST(Export, Godot3LayoutDrawsTheColliderMeshForItsImporter) {
  const Params p = params({{"seed", "3"}, {"collider", "box"}, {"layout", "godot3"}});
  const tinygltf::Model m = load(encode_rock(generate(p), p), true);
  const auto& node = m.nodes[static_cast<std::size_t>(m.nodes[0].children.at(1))];
  EXPECT_EQ(node.name, "rock-" + canonical_key(p).hex() + "-convcolonly");
  ASSERT_GE(node.mesh, 0);
  EXPECT_EQ(m.accessors[static_cast<std::size_t>(m.meshes[node.mesh].primitives[0].attributes.at("POSITION"))].count,
            8u);
  EXPECT_EQ(node.rotation.size(), 4u);
  for (const RawParam& bad :
       std::vector<RawParam>{{"lods", "true"}, {"compress", "quantize"}, {"compress", "meshopt"}}) {
    const std::vector<RawParam> raw{{"layout", "godot3"}, bad};
    const auto e = parse_params(raw);
    ASSERT_FALSE(e) << bad.second;
    EXPECT_EQ(e.error().param, "layout") << bad.second;
  }
}

// compress=quantize: tinygltf reads 16-bit positions and 8-bit normals on a child node whose
// transform gives back the float positions within one quantization step; compress=meshopt is
// the same data packed (a third of the plain file here), required as an extension.
TEST(Export, QuantizedAndMeshoptFilesRoundTrip) {
  const Params plain = params({{"seed", "6"}});
  const Params quantized = params({{"seed", "6"}, {"compress", "quantize"}});
  const Params packed = params({{"seed", "6"}, {"compress", "meshopt"}});
  const Mesh mesh = generate(plain);
  const VertexBuffer vb = make_vertex_buffer(mesh, plain.normals, plain.mix);
  const std::string none_bytes = encode_rock(mesh, plain), quant_bytes = encode_rock(mesh, quantized),
                    meshopt_bytes = encode_rock(mesh, packed);
  EXPECT_LT(meshopt_bytes.size(), 0.35 * none_bytes.size());
  EXPECT_LT(quant_bytes.size(), 0.75 * none_bytes.size());
  const tinygltf::Model m = load(quant_bytes, true);
  EXPECT_EQ(m.extensionsRequired, std::vector<std::string>{"KHR_mesh_quantization"});
  ASSERT_EQ(m.nodes.size(), 2u);
  ASSERT_EQ(m.nodes[0].children, std::vector<int>{1});
  EXPECT_EQ(m.nodes[0].mesh, -1);  // the body node stays in metres
  EXPECT_TRUE(m.nodes[0].translation.empty() && m.nodes[0].scale.empty());
  const auto& node = m.nodes[1];
  const auto& prim = m.meshes[node.mesh].primitives[0];
  const auto& pos = m.accessors[prim.attributes.at("POSITION")];
  EXPECT_EQ(pos.componentType, TINYGLTF_COMPONENT_TYPE_SHORT);
  EXPECT_TRUE(pos.normalized);
  ASSERT_EQ(pos.count, vb.vertex_count());
  const auto& view = m.bufferViews[pos.bufferView];
  EXPECT_EQ(view.byteStride, 8u);
  const double scale = node.scale[0];
  double worst = 0;
  for (std::size_t v = 0; v < pos.count; ++v)
    for (int a = 0; a < 3; ++a) {
      std::int16_t q;
      std::memcpy(&q, &m.buffers[0].data[view.byteOffset + pos.byteOffset + 8 * v + 2 * a], 2);
      const double back = node.translation[a] + scale * (q / 32767.0);
      worst = std::max(worst, std::abs(back - vb.positions[3 * v + a]));
    }
  EXPECT_LE(worst, scale / 32767.0);
  EXPECT_EQ(m.accessors[prim.attributes.at("NORMAL")].componentType, TINYGLTF_COMPONENT_TYPE_BYTE);
  // The meshopt file names both extensions as required; tinygltf cannot decode it (three.js
  // does, in the gallery's browser test).
  const std::string json = meshopt_bytes.substr(20, meshopt_bytes.find("BIN") - 20);
  EXPECT_NE(json.find("\"extensionsRequired\":[\"KHR_mesh_quantization\",\"EXT_meshopt_compression\"]"),
            std::string::npos);
}

// textures > 0: TEXCOORD_0 and TANGENT come back from tinygltf as the vertex buffer holds them,
// in floats and quantized (16-bit UVs within half a step, 8-bit tangents within one); the maps
// themselves are baked by the renderer (render_test, and the validator on rockgen's files).
TEST(Export, TexturedFilesCarryTheAtlasUvsAndTangents) {
  for (const char* compress : {"none", "quantize"}) {
    const Params p = params({{"seed", "6"}, {"textures", "512"}, {"compress", compress}});
    const Mesh mesh = generate(p);
    const PreparedRock rock = prepare_rock(mesh, p);
    ASSERT_TRUE(rock.atlas);
    const tinygltf::Model m = load(encode(rock.vb, Format::glb, rock.info), true);
    const auto& prim = m.meshes[0].primitives[0];
    const auto& uv = m.accessors[prim.attributes.at("TEXCOORD_0")];
    const auto& tangent = m.accessors[prim.attributes.at("TANGENT")];
    ASSERT_EQ(uv.count, rock.vb.vertex_count());
    ASSERT_EQ(tangent.count, rock.vb.vertex_count());
    const auto& uv_view = m.bufferViews[uv.bufferView];
    const auto& t_view = m.bufferViews[tangent.bufferView];
    const unsigned char* uv_bytes = m.buffers[0].data.data() + uv_view.byteOffset + uv.byteOffset;
    const unsigned char* t_bytes = m.buffers[0].data.data() + t_view.byteOffset + tangent.byteOffset;
    double uv_error = 0, tangent_error = 0;
    for (std::size_t v = 0; v < uv.count; ++v)
      for (int a = 0; a < 4; ++a) {
        if (std::string(compress) == "none") {
          float x;
          if (a < 2) {
            std::memcpy(&x, uv_bytes + 8 * v + 4 * a, 4);
            uv_error = std::max(uv_error, double(std::abs(x - rock.vb.uvs[2 * v + a])));
          }
          std::memcpy(&x, t_bytes + 16 * v + 4 * a, 4);
          tangent_error = std::max(tangent_error, double(std::abs(x - rock.vb.tangents[4 * v + a])));
        } else {
          EXPECT_EQ(uv.componentType, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT);
          EXPECT_TRUE(uv.normalized && tangent.normalized);
          if (a < 2) {
            std::uint16_t q;
            std::memcpy(&q, uv_bytes + 4 * v + 2 * a, 2);
            uv_error = std::max(uv_error, std::abs(q / 65535.0 - rock.vb.uvs[2 * v + a]));
          }
          const auto q = static_cast<std::int8_t>(t_bytes[4 * v + a]);
          tangent_error = std::max(tangent_error, std::abs(q / 127.0 - rock.vb.tangents[4 * v + a]));
        }
      }
    const bool exact = std::string(compress) == "none";
    EXPECT_LE(uv_error, exact ? 0.0 : 0.5 / 65535 + 1e-7) << compress;
    EXPECT_LE(tangent_error, exact ? 0.0 : 1.0 / 127) << compress;
    EXPECT_TRUE(m.images.empty());  // no maps without the renderer
  }
}

// Each material has its own PBR colour and roughness, the preview's mean colour.
TEST(Export, EveryMaterialHasItsOwnPbrFactors) {
  std::vector<std::vector<double>> colours;
  for (const char* material : {"granite", "basalt", "sandstone", "limestone", "gem"}) {
    const Params p = params({{"material", material}, {"iterations", "1"}});
    const tinygltf::Model m = load(encode_rock(generate(p), p), true);
    ASSERT_EQ(m.materials.size(), 1u);
    EXPECT_EQ(m.materials[0].name, std::string(material) + "-" + canonical_key(p).hex());  // many rocks, one project
    EXPECT_EQ(m.meshes[0].name, "rock-" + canonical_key(p).hex());
    colours.push_back(m.materials[0].pbrMetallicRoughness.baseColorFactor);
  }
  for (std::size_t i = 0; i < colours.size(); ++i)
    for (std::size_t j = 0; j < i; ++j) EXPECT_NE(colours[i], colours[j]);
}

TEST(Export, GemPresetGetsAGlossyMaterial) {
  const Params p = params({{"preset", "gem"}});
  const tinygltf::Model m = load(encode_rock(generate(p), p), true);
  EXPECT_LT(m.materials[0].pbrMetallicRoughness.roughnessFactor, 0.2);
  const Params granite = params({});
  EXPECT_GT(load(encode_rock(generate(granite), granite), true).materials[0].pbrMetallicRoughness.roughnessFactor, 0.8);
}

// Six decimals, rounded half away from zero (llround's rule) at exact halves: 1/128 m is
// 7812.5 µm. And large, negative and tiny numbers, and indices written twice per corner.
TEST(Export, ObjNumbersHaveSixDecimalsRoundedHalfAwayFromZero) {
  VertexBuffer vb;
  vb.positions = {1.0f / 128, -1.0f / 128, 3.0f / 128, 1234.5f, -0.0f, 4e-7f, -6e-7f, 0.999999f, 1e-6f};
  vb.normals = {0, 0, 1, 0, 1, 0, 1, 0, 0};
  vb.indices = {0, 1, 2};
  const std::string obj = encode_obj(vb, export_info(params({{"format", "obj"}})));
  EXPECT_NE(obj.find("\nv 0.007813 -0.007813 0.023438\n"), std::string::npos) << obj;
  EXPECT_NE(obj.find("\nv 1234.500000 0.000000 0.000000\n"), std::string::npos) << obj;
  EXPECT_NE(obj.find("\nv -0.000001 0.999999 0.000001\n"), std::string::npos) << obj;
  EXPECT_NE(obj.find("\nvn 0.000000 0.000000 1.000000\n"), std::string::npos) << obj;
  EXPECT_NE(obj.find("\nf 1//1 2//2 3//3\n"), std::string::npos) << obj;
}

TEST(Export, ObjHasHeaderVerticesNormalsAndFaces) {
  const Params p = params({{"seed", "3"}, {"iterations", "2"}, {"format", "obj"}});
  const Mesh mesh = generate(p);
  const VertexBuffer vb = make_vertex_buffer(mesh, p.normals, p.mix);
  const std::string obj = encode_obj(vb, export_info(p));
  std::istringstream in(obj);
  std::string line;
  std::size_t v = 0, vn = 0, f = 0;
  bool key_seen = false;
  std::vector<float> positions;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string tag;
    ls >> tag;
    if (tag == "v") {
      float x, y, z;
      ls >> x >> y >> z;
      positions.insert(positions.end(), {x, y, z});
      ++v;
    } else if (tag == "vn") {
      ++vn;
    } else if (tag == "f") {
      std::string a, b, c;
      ls >> a >> b >> c;
      EXPECT_NE(a.find("//"), std::string::npos);
      ++f;
    } else if (line.rfind("# key: ", 0) == 0) {
      key_seen = line == "# key: " + canonical_key(p).hex();
    }
  }
  EXPECT_TRUE(key_seen);
  EXPECT_EQ(v, vb.vertex_count());
  EXPECT_GE(v, mesh.positions.size());  // split along creases
  EXPECT_EQ(vn, v);
  EXPECT_EQ(f, mesh.triangles.size());
  ASSERT_EQ(positions.size(), vb.positions.size());  // six decimals: within half a micrometre
  for (std::size_t i = 0; i < positions.size(); ++i) EXPECT_NEAR(positions[i], vb.positions[i], 5.1e-7);
}

TEST(Export, VertexBufferNormalsAreUnitAndFlatOnesPerFace) {
  const Params p = params({{"iterations", "3"}});
  const Mesh mesh = generate(p);
  for (Normals n : {Normals::smooth, Normals::flat, Normals::mix}) {
    const VertexBuffer vb = make_vertex_buffer(mesh, n, 0.5);
    EXPECT_EQ(vb.vertex_count(),
              n == Normals::smooth ? split_at_creases(mesh).source.size() : 3 * mesh.triangles.size());
    for (std::size_t i = 0; i < vb.normals.size(); i += 3) {
      const double l = std::sqrt(double(vb.normals[i]) * vb.normals[i] + double(vb.normals[i + 1]) * vb.normals[i + 1] +
                                 double(vb.normals[i + 2]) * vb.normals[i + 2]);
      EXPECT_NEAR(l, 1.0, 1e-5);
    }
  }
}

TEST(Noise, IsZeroAtLatticePointsSmoothAndSeeded) {
  const GradientNoise a(1), b(2);
  EXPECT_EQ(a.at(3, 4, 5), 0.0);
  EXPECT_NE(a.at(0.5, 0.25, 0.75), b.at(0.5, 0.25, 0.75));
  EXPECT_NEAR(a.at(0.5, 0.25, 0.75), a.at(0.5 + 1e-7, 0.25, 0.75), 1e-5);
  double lo = 0, hi = 0;
  for (int i = 0; i < 20000; ++i) {
    const double v = a.fbm(i * 0.0731, i * 0.0177, i * 0.0433, 5);
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  EXPECT_GT(hi, 0.2);
  EXPECT_LT(lo, -0.2);
  EXPECT_LE(hi, 1.0);
  EXPECT_GE(lo, -1.0);
}

TEST(Noise, VolumeTilesInEveryOctave) {
  const GradientNoise n(9);
  for (int octave = 0; octave < 4; ++octave) {
    const int period = 4 << octave;
    EXPECT_NEAR(n.at_periodic(0.3, 0.6, 0.9, period), n.at_periodic(0.3 + period, 0.6, 0.9 - period, period), 1e-12);
  }
  const auto volume = noise_volume_rgba8(9, 16);
  EXPECT_EQ(volume.size(), 16u * 16 * 16 * 4);
}

}  // namespace
}  // namespace rock

namespace rock {
namespace {

// The core is reentrant: rocks generated on many threads at once equal the ones made serially.
TEST(Determinism, ConcurrentGenerationGivesTheSameBytes) {
  std::vector<Params> ps;
  for (int s = 0; s < 8; ++s)
    ps.push_back(params({{"seed", std::to_string(s)}, {"iterations", "5"}, {"roughness", "0.1"}}));
  std::vector<std::string> serial;
  for (const auto& p : ps) serial.push_back(encode_rock(generate(p), p));
  std::vector<std::string> parallel(ps.size());
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < ps.size(); ++i)
    threads.emplace_back([&, i] { parallel[i] = encode_rock(generate(ps[i]), ps[i]); });
  for (auto& t : threads) t.join();
  EXPECT_EQ(serial, parallel);
}

// The subdivision every rock of a base and depth shares is made by whichever thread first needs
// it; rocks made at that moment on many threads equal the ones made after it (each test runs in
// its own process, so these are first uses).
TEST(Determinism, RocksMadeWhileTheirSharedSubdivisionIsFirstMadeAgree) {
  std::vector<Params> ps;
  for (int s = 0; s < 8; ++s)
    ps.push_back(params({{"seed", std::to_string(s)}, {"base", s % 2 ? "tetra" : "cube"}, {"iterations", "6"}}));
  std::vector<std::string> parallel(ps.size());
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < ps.size(); ++i)
    threads.emplace_back([&, i] { parallel[i] = encode_rock(generate(ps[i]), ps[i]); });
  for (auto& t : threads) t.join();
  for (std::size_t i = 0; i < ps.size(); ++i) EXPECT_EQ(encode_rock(generate(ps[i]), ps[i]), parallel[i]) << i;
}

}  // namespace
}  // namespace rock

namespace rock {
namespace {

double corner_face_agreement(const Mesh& mesh, const VertexBuffer& vb) {
  double worst = 1;
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const Triangle& t = mesh.triangles[f];
    const Vec3 face =
        normalize(cross(mesh.positions[t[1]] - mesh.positions[t[0]], mesh.positions[t[2]] - mesh.positions[t[0]]));
    for (int c = 0; c < 3; ++c) {
      const float* n = &vb.normals[3 * vb.indices[3 * f + c]];
      worst = std::min(worst, dot(face, Vec3{n[0], n[1], n[2]}));
    }
  }
  return worst;
}

// A chipped rock is sharp along its feature edges and smooth within each (planar) face: every
// corner's normal is its face's normal, so three.js shades a block as a block, not a pillow.
// (Without the detail stage, which makes the faces rough: rock/detail.hpp.)
TEST(Creases, ChippedRocksSplitSmoothNormalsAlongFeatureEdges) {
  for (const char* preset : {"block", "slab", "shard", "eroded"}) {
    const Params p = params({{"preset", preset},
                             {"roughness", "0"},
                             {"relief", "0"},
                             {"facets", "0"},
                             {"cracks", "0"},
                             {"bedding", "0"},
                             {"conchoidal", "0"},
                             {"weathering", "0"},
                             {"seed", "4"}});
    const Mesh mesh = generate(p);
    EXPECT_FALSE(mesh.creases.empty());
    const VertexBuffer vb = make_vertex_buffer(mesh, Normals::smooth, 0);
    EXPECT_GT(vb.vertex_count(), mesh.positions.size()) << preset;
    EXPECT_GT(corner_face_agreement(mesh, vb), 0.99999) << preset;
  }
}

// Without creases the split vertices are the mesh's own, with vertex_normals()' very bits.
TEST(Creases, NoCreasesMeansTheSharedVerticesOfSmoothShading) {
  const Params p = params({{"crease", "180"}, {"seed", "9"}});
  const Mesh mesh = generate(p);
  EXPECT_TRUE(mesh.creases.empty());
  const CreasedVertices split = split_at_creases(mesh);
  const std::vector<Vec3> plain = vertex_normals(mesh);
  ASSERT_EQ(split.source.size(), mesh.positions.size());
  for (std::size_t v = 0; v < plain.size(); ++v) {
    EXPECT_EQ(split.source[v], v);
    EXPECT_EQ(split.normals[v], plain[v]);
  }
}

// A hand-made regular tetrahedron: its faces' normals are 109.5° apart, so with crease=100 every
// edge is a crease and smooth shading is flat shading; with crease=120 none is.
TEST(Creases, ACreaseAngleSplitsExactlyTheSharperEdges) {
  Mesh tet;
  tet.positions = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
  tet.triangles = {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};
  EXPECT_EQ(crease_edges(tet, 120).size(), 0u);
  tet.creases = crease_edges(tet, 100);
  EXPECT_EQ(tet.creases.size(), 6u);
  const VertexBuffer vb = make_vertex_buffer(tet, Normals::smooth, 0);
  EXPECT_EQ(vb.vertex_count(), 12u);
  EXPECT_GT(corner_face_agreement(tet, vb), 0.999999);
  // One crease alone splits nothing: the fan stays connected the other way round.
  tet.creases = {{0, 1}};
  EXPECT_EQ(make_vertex_buffer(tet, Normals::smooth, 0).vertex_count(), 4u);
}

}  // namespace
}  // namespace rock
