#include "rock/render/preview_params.hpp"

#include <array>
#include <charconv>
#include <cmath>

#include "rock/canonical_key.hpp"
#include "rock/strict_number.hpp"

namespace rock::render {
namespace {

constexpr std::array kSpecs = {
    PreviewParamSpec{"width", "integer", "16 … 2048", "512", "image width in pixels"},
    PreviewParamSpec{"height", "integer", "16 … 2048", "512", "image height in pixels"},
    PreviewParamSpec{"yaw", "number", "-360 … 360", "35", "camera angle around the vertical axis, degrees"},
    PreviewParamSpec{"pitch", "number", "-90 … 90", "20", "camera elevation, degrees"},
    PreviewParamSpec{"shader", "enum", "granite|green|normals", "granite", "granite 3D texture (3.4.3), the thesis's green modelling view, or normals as colours"},
    PreviewParamSpec{"grain", "number", "0.5 … 64", "4", "granite texture scale: repeats across the rock"},
    PreviewParamSpec{"wire", "boolean", "true|false", "false", "overlay the triangle edges"},
    PreviewParamSpec{"background", "color", "rrggbb|rrggbbaa|transparent", "1e2228", "background colour (hex) or transparent"},
};

ParamError error(std::string_view name, std::string_view got) {
  for (const auto& s : kSpecs)
    if (s.name == name) {
      std::string what = s.type == "enum" || s.type == "boolean" || s.type == "color" ? "one of " : "a number in ";
      if (s.type == "integer") what = "an integer in ";
      return {std::string(name), std::string(name) + " must be " + what + std::string(s.range) + ", got '" +
                                     std::string(got.substr(0, 64)) + "'"};
    }
  return {std::string(name), "unknown preview parameter"};
}

bool number(std::string_view t, double lo, double hi, double& out) { return parse_strict(t, out) && out >= lo && out <= hi; }
bool integer(std::string_view t, int lo, int hi, int& out) { return parse_strict(t, out) && out >= lo && out <= hi; }

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

bool colour(std::string_view t, PreviewParams& p) {
  if (t == "transparent") {
    p.background[0] = p.background[1] = p.background[2] = p.background[3] = 0;
    p.background_text = "transparent";
    return true;
  }
  if (!t.empty() && t[0] == '#') t.remove_prefix(1);
  if (t.size() != 6 && t.size() != 8) return false;
  std::string canonical;
  for (std::size_t i = 0; i < t.size(); i += 2) {
    const int hi = hex_digit(t[i]), lo = hex_digit(t[i + 1]);
    if (hi < 0 || lo < 0) return false;
    p.background[i / 2] = static_cast<float>(hi * 16 + lo) / 255.0f;
    canonical += "0123456789abcdef"[hi];
    canonical += "0123456789abcdef"[lo];
  }
  if (t.size() == 6) p.background[3] = 1;
  p.background_text = canonical;
  return true;
}

}  // namespace

std::span<const PreviewParamSpec> preview_param_specs() { return kSpecs; }

std::pair<std::vector<RawParam>, std::vector<RawParam>> split_preview_params(std::span<const RawParam> raw) {
  std::pair<std::vector<RawParam>, std::vector<RawParam>> out;
  for (const auto& r : raw) {
    bool preview = r.first == "mix";
    for (const auto& s : kSpecs) preview |= s.name == r.first;
    if (preview) out.second.push_back(r);
    if (!preview || r.first == "mix") out.first.push_back(r);
  }
  return out;
}

Expected<PreviewParams> parse_preview_params(std::span<const RawParam> raw) {
  PreviewParams p;
  for (std::size_t i = 0; i < raw.size(); ++i) {
    const auto& [name, v] = raw[i];
    for (std::size_t j = 0; j < i; ++j)
      if (raw[j].first == name) return ParamError{name, name + " is given more than once"};
    bool ok = true;
    if (name == "width") ok = integer(v, 16, 2048, p.width);
    else if (name == "height") ok = integer(v, 16, 2048, p.height);
    else if (name == "yaw") ok = number(v, -360, 360, p.yaw);
    else if (name == "pitch") ok = number(v, -90, 90, p.pitch);
    else if (name == "grain") ok = number(v, 0.5, 64, p.grain);
    else if (name == "mix") ok = number(v, 0, 1, p.mix);  // its error comes from parse_params
    else if (name == "wire") {
      ok = v == "true" || v == "false";
      p.wire = v == "true";
    }
    else if (name == "shader") {
      ok = v == "granite" || v == "green" || v == "normals";
      p.shader = v == "green" ? Shader::green : v == "normals" ? Shader::normals : Shader::granite;
    } else if (name == "background") ok = colour(v, p);
    else return ParamError{name, "unknown preview parameter '" + name.substr(0, 64) + "'"};
    if (!ok) return error(name, v);
  }
  p.yaw += 0.0;
  p.pitch += 0.0;
  return p;
}

std::string preview_canonical_text(const PreviewParams& p) {
  return "width=" + std::to_string(p.width) + "&height=" + std::to_string(p.height) + "&yaw=" + format_number(p.yaw) +
         "&pitch=" + format_number(p.pitch) + "&shader=" + std::string(to_string(p.shader)) + "&grain=" +
         format_number(p.grain) + "&mix=" + format_number(p.mix) + "&wire=" + (p.wire ? "true" : "false") +
         "&background=" + p.background_text;
}

std::string_view to_string(Shader s) {
  switch (s) {
    case Shader::granite: return "granite";
    case Shader::green: return "green";
    case Shader::normals: return "normals";
  }
  return "?";
}

}  // namespace rock::render
