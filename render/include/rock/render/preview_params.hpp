// rock/render/preview_params.hpp — the parameters of a PNG preview, described like the rock's own.
//
// A preview request carries every mesh parameter plus the rows of preview_fields();
// split_preview_params() separates them. Some mesh parameters are read by the preview too: `mix`
// (its flat↔phong shading, thesis 3.4.2, follows the rock's), `material` (what shader=material
// draws), `seed` (a sandstone's bedding plane) and `textures` (a textured rock's preview shows
// its file's maps).
#pragma once

#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "rock/params.hpp"
#include "rock/schema.hpp"

namespace rock::render {

// material: the rock's own material; a material's name: that one, whatever the rock's; green and
// normals: the thesis's modelling view and the normals as colours.
enum class Shader { material, granite, basalt, sandstone, limestone, gem, green, normals };

// The initialisers are the defaults; names, ranges and help are the rows of preview_fields().
struct PreviewParams {
  int width = 512, height = 512;
  double yaw = 35, pitch = 20;  // degrees: around the vertical axis, then up/down
  Shader shader = Shader::material;
  double grain = 4;   // texture repeats per metre: a bigger rock has more grains
  double bump = 0.5;  // strength of the bump mapping, 0 = off
  bool wire = false;
  bool ground = false;
  Rgba background{30 / 255.0f, 34 / 255.0f, 40 / 255.0f, 1.0f};  // 1e2228
  // From the rock's parameters, not rows of their own (they are in the mesh key already).
  double mix = 0.5;
  Material material = Material::granite;
  std::uint64_t seed = 0;
  double relief = 0, hurst = 0.8, weathering = 0, size = 1;  // the finest relief, for the bump
  int textures = 0;  // the rock's textures, in pixels a side: 0 when its file has no maps

  // Whether the preview draws the file's baked maps (MeshRenderer::render_textured) rather than
  // the material itself: a textured rock in its own material, so the preview shows what the
  // file shows. Another material or the green and normals views draw the mesh as ever.
  bool draws_maps() const { return textures > 0 && shader == Shader::material; }

  // The material drawn: the rock's own, or the one `shader` names; nullopt for green/normals.
  std::optional<Material> drawn_material() const;
};

// Every preview parameter, in canonical order (rock/schema.hpp).
std::span<const ParamField<PreviewParams>> preview_fields();

// Moves the preview parameters out of `raw` into the second list; the rest are the rock's.
std::pair<std::vector<RawParam>, std::vector<RawParam>> split_preview_params(std::span<const RawParam> raw);

// Strict parsing with the same errors as parse_params (name, allowed range); mix, material and
// seed are the rock's.
Expected<PreviewParams> parse_preview_params(std::span<const RawParam> raw, const Params& rock);

// "width=512&height=512&…&mix=0.5": the canonical form, appended to the mesh key for the preview key.
std::string preview_canonical_text(const PreviewParams& p);

std::string_view to_string(Shader s);

}  // namespace rock::render
