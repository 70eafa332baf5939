// rock/render/preview_params.hpp — the parameters of a PNG preview, described like the rock's own.
//
// A preview request carries every mesh parameter plus the rows of preview_fields();
// split_preview_params() separates them. `mix` is a mesh parameter (the weight of normals=mix)
// that the preview also reads: its flat↔phong shading (thesis 3.4.2) follows the rock's mix.
#pragma once

#include <span>
#include <string>
#include <utility>
#include <vector>

#include "rock/params.hpp"
#include "rock/schema.hpp"

namespace rock::render {

enum class Shader { granite, green, normals };

// The initialisers are the defaults; names, ranges and help are the rows of preview_fields().
struct PreviewParams {
  int width = 512, height = 512;
  double yaw = 35, pitch = 20;  // degrees: around the vertical axis, then up/down
  Shader shader = Shader::granite;
  double grain = 4;
  bool wire = false;
  Rgba background{30 / 255.0f, 34 / 255.0f, 40 / 255.0f, 1.0f};  // 1e2228
  double mix = 0.5;                                              // from the rock's parameters, not a row of its own
};

// Every preview parameter, in canonical order (rock/schema.hpp).
std::span<const ParamField<PreviewParams>> preview_fields();

// Moves the preview parameters out of `raw` into the second list; the rest are the rock's.
std::pair<std::vector<RawParam>, std::vector<RawParam>> split_preview_params(std::span<const RawParam> raw);

// Strict parsing with the same errors as parse_params (name, allowed range); `mix` is the rock's.
Expected<PreviewParams> parse_preview_params(std::span<const RawParam> raw, double mix);

// "width=512&height=512&…&mix=0.5": the canonical form, appended to the mesh key for the preview key.
std::string preview_canonical_text(const PreviewParams& p);

std::string_view to_string(Shader s);

}  // namespace rock::render
