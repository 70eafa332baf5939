// The preview parameter table and its parsing (rock/render/preview_params.hpp).
#include "rock/render/preview_params.hpp"

#include <array>

#include "rock/canonical_key.hpp"

namespace rock::render {
namespace {

constexpr std::string_view kShaders[] = {"material",  "granite", "basalt", "sandstone",
                                         "limestone", "gem",     "green",  "normals"};

using V = PreviewParams;
constexpr std::array kFields = {
    integer<&V::width>("width", 16, 2048, "image width in pixels"),
    integer<&V::height>("height", 16, 2048, "image height in pixels"),
    number<&V::yaw>("yaw", -360, 360, "camera angle around the vertical axis, degrees"),
    number<&V::pitch>("pitch", -90, 90, "camera elevation, degrees"),
    enumeration<&V::shader>("shader", kShaders,
                            "the rock's own material (a textured rock's drawn with its file's maps), a material "
                            "by name, the thesis's green modelling view, or normals as colours"),
    number<&V::grain>("grain", 0.5, 64,
                      "material texture scale: repeats per metre, so a bigger rock has more grains (a "
                      "textured rock's maps keep their own)"),
    number<&V::bump>(
        "bump", 0, 1,
        "bump mapping strength from the noise's analytic gradient (5.1.2); 0 = off (a textured rock's maps "
        "keep their own)"),
    boolean<&V::wire>("wire", "overlay the triangle edges"),
    boolean<&V::ground>("ground", "a ground plane under the rock with a soft contact shadow"),
    color<&V::background>("background", "background colour as hex (a leading '#' is allowed) or transparent"),
};

}  // namespace

std::span<const ParamField<PreviewParams>> preview_fields() { return kFields; }

std::pair<std::vector<RawParam>, std::vector<RawParam>> split_preview_params(std::span<const RawParam> raw) {
  std::pair<std::vector<RawParam>, std::vector<RawParam>> out;
  for (const auto& r : raw) (find_field<V>(kFields, r.first) ? out.second : out.first).push_back(r);
  return out;
}

Expected<PreviewParams> parse_preview_params(std::span<const RawParam> raw, const Params& rock) {
  PreviewParams p;
  p.mix = rock.mix;
  p.material = rock.material;
  p.seed = rock.seed;
  p.relief = rock.relief;
  p.hurst = rock.hurst;
  p.weathering = rock.weathering;
  p.size = rock.size;
  p.textures = texture_pixels(rock.textures);
  for (std::size_t i = 0; i < raw.size(); ++i) {
    const auto& [name, text] = raw[i];
    for (std::size_t j = 0; j < i; ++j)
      if (raw[j].first == name) return ParamError{name, name + " is given more than once"};
    const ParamField<V>* f = find_field<V>(kFields, name);
    if (!f) return ParamError{name.substr(0, 64), "unknown preview parameter '" + name.substr(0, 64) + "'"};
    const auto v = parse_value(*f, text);
    if (!v) return ParamError{name, value_error(*f, text)};
    f->set(p, *v);
  }
  return p;
}

std::string preview_canonical_text(const PreviewParams& p) {
  std::string text;
  for (const auto& f : kFields) text += std::string(f.name) + "=" + format_value(f, f.get(p)) + "&";
  return text + "mix=" + format_number(p.mix);
}

static_assert(static_cast<int>(Shader::gem) - static_cast<int>(Shader::granite) == static_cast<int>(Material::gem),
              "the material shaders follow Material's order");

std::optional<Material> PreviewParams::drawn_material() const {
  switch (shader) {
    case Shader::material:
      return material;
    case Shader::green:
    case Shader::normals:
      return std::nullopt;
    default:  // the material shaders, in Material's order after `material`
      return static_cast<Material>(static_cast<int>(shader) - static_cast<int>(Shader::granite));
  }
}

std::string_view to_string(Shader s) {
  const auto i = static_cast<std::size_t>(s);
  return i < std::size(kShaders) ? kShaders[i] : "?";
}

}  // namespace rock::render
