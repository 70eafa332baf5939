// rock/render/texture_bake.hpp — the rock's material baked into its UV atlas as glTF PBR maps.
//
// MeshRenderer::bake draws every triangle of a textured vertex buffer (rock/vertex_buffer.hpp, with an
// atlas from rock/uv_atlas.hpp) at its UVs with the preview's own material functions
// (shaders/materials.glsl) evaluated at the surface point in object space, into three maps at
// once: base colour (sRGB), the bumped normal in tangent space, and occlusion/roughness/metallic.
// Texels no triangle covers are then filled from the nearest covered one (dilate), so that the
// chart borders do not bleed the clear colour into coarser mip levels. What a triangle covers is
// GL's rule: the texel centres inside it.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "rock/export.hpp"
#include "rock/normal_transfer.hpp"
#include "rock/params.hpp"
#include "rock/render/mesh_renderer.hpp"
#include "rock/render/preview_params.hpp"

namespace rock::render {

struct BakeParams {
  int size = 1024;  // texels per side
  Material material = Material::granite;
  std::uint64_t seed = 0;                // a sandstone's bedding, the variant: as in the preview
  double grain = PreviewParams{}.grain;  // the preview's defaults, so the GLB looks like the preview
  double bump = PreviewParams{}.bump;
  double relief = 0, hurst = 0.8, weathering = 0, rock_size = 1;  // the finest relief, for the normal map
  // A finer rock's normals at the atlas's texels (rock/normal_transfer.hpp): the surface the
  // normal map shows, in place of the drawn mesh's own; null when the mesh is its own source.
  std::shared_ptr<const TexelNormals> detail;
};

// A textured rock's bake: its texture size, material and seed, the preview's grain and bump.
BakeParams bake_params(const Params& rock);

struct BakeTiming {
  double upload_ms = 0, draw_ms = 0, readback_ms = 0, dilate_ms = 0, encode_ms = 0;
};

struct BakedMaps {
  Image base_color, normal, orm;      // size × size RGBA, the image's first row (v = 0) first
  std::vector<std::uint8_t> covered;  // per texel: 1 where a triangle covers its centre
};

// Fills every texel of `maps` whose `covered` is 0 with the texel values of the nearest covered
// texel (breadth first over edge neighbours, so "nearest" in steps). Without any covered texel
// the maps stay as they are.
void dilate(std::vector<Image*> maps, const std::vector<std::uint8_t>& covered, int size);

// The three maps as PNG files (RGB; the level of compression is the previews').
TextureMaps encode_maps(const BakedMaps& maps, BakeTiming* timing = nullptr);

// The baker of one renderer on the caller's thread (rockgen, the tests): the mesh's occlusion,
// the bake, the PNG maps. After a bake: `error` (GL's, empty when it succeeded), `timing`, and
// the atlas's charts and utilisation when `measure_atlas` is set.
class RendererBaker final : public TextureBaker {
 public:
  explicit RendererBaker(MeshRenderer& renderer, bool measure_atlas = false)
      : renderer_(renderer), measure_atlas_(measure_atlas) {}
  std::optional<TextureMaps> bake(const Mesh& mesh, std::shared_ptr<const VertexBuffer> vb, const UvAtlas& atlas,
                                  const Params& params, std::shared_ptr<const TexelNormals> detail) override;

  std::string error;
  BakeTiming timing;
  BakeParams params;
  std::size_t charts = 0;
  double utilisation = 0;

 private:
  MeshRenderer& renderer_;
  bool measure_atlas_;
};

}  // namespace rock::render
