// rock/render/preview_params.hpp — the parameters of a PNG preview, parsed like the rock's own.
//
// A preview request carries every mesh parameter plus these; split_preview_params() separates
// them (`mix` goes to both: it is also the mesh's normals=mix weight).
#pragma once

#include <span>
#include <string>
#include <utility>
#include <vector>

#include "rock/params.hpp"

namespace rock::render {

enum class Shader { granite, green, normals };

struct PreviewParams {
  int width = 512, height = 512;  // 16 … 2048
  double yaw = 35, pitch = 20;    // degrees: around the vertical axis, then up/down (−90 … 90)
  Shader shader = Shader::granite;
  double grain = 4;               // 0.5 … 64: granite texture repeats per rock size
  double mix = 0.5;               // flat (0) ↔ phong (1)
  bool wire = false;              // overlay triangle edges
  float background[4] = {0.118f, 0.133f, 0.157f, 1.0f};
  std::string background_text = "1e2228";  // canonical: 6 or 8 lowercase hex digits, or "transparent"
};

struct PreviewParamSpec {
  std::string_view name, type, range, default_text, help;
};
std::span<const PreviewParamSpec> preview_param_specs();

// Moves the preview parameters out of `raw` into the second list (`mix` is copied, not moved).
std::pair<std::vector<RawParam>, std::vector<RawParam>> split_preview_params(std::span<const RawParam> raw);

// Strict parsing with the same errors as parse_params (name, allowed range).
Expected<PreviewParams> parse_preview_params(std::span<const RawParam> raw);

// "width=512&height=512&…": the canonical form, appended to the mesh key for the preview key.
std::string preview_canonical_text(const PreviewParams& p);

std::string_view to_string(Shader s);

}  // namespace rock::render
