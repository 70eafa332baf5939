// The parameter tables as JSON (rockd/schema_json.hpp).
#include "rockd/schema_json.hpp"

#include "rock/canonical_key.hpp"
#include "rock/render/preview_params.hpp"

namespace rockd {
namespace {

template <class S>
nlohmann::json field_json(const rock::ParamField<S>& f) {
  nlohmann::json j = {{"name", f.name}, {"type", rock::to_string(f.type)}, {"help", f.help}};
  switch (f.type) {
    case rock::ParamType::integer:
      j["minimum"] = f.min;
      j["maximum"] = f.max;
      break;
    case rock::ParamType::number:
    case rock::ParamType::pair:
    case rock::ParamType::triple:
      j["minimum"] = f.lo;  // of every element
      j["maximum"] = f.hi;
      break;
    case rock::ParamType::enumeration:
      j["values"] = std::vector<std::string>(f.values.begin(), f.values.end());
      break;
    case rock::ParamType::boolean:
    case rock::ParamType::color:
      break;
  }
  j["range"] = rock::range_text(f);
  // A bounded parameter's default and upper limit is another parameter; an input-only one has none.
  if (!f.bound.empty()) j["bound"] = f.bound;
  if (f.stored && f.bound.empty()) j["default"] = value_json(f, f.get(S{}));
  j["default_text"] = rock::default_text(f);
  j["methods"] =
      f.applies == rock::Applies::all ? nlohmann::json{"inflate", "chip"} : nlohmann::json{rock::to_string(f.applies)};
  if (!f.only_when.param.empty()) {
    j["only_when"] = {{"param", f.only_when.param}, {"value", f.only_when.value}};
    if (f.only_when.negated) j["only_when"]["not"] = true;
  }
  j["in_key"] = f.in_key;
  return j;
}

template <class S>
nlohmann::json table_json(std::span<const rock::ParamField<S>> fields) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& f : fields) a.push_back(field_json(f));
  return a;
}

// A preset's settings as typed values, read through the same rows as user input.
nlohmann::json preset_json(const rock::Preset& preset) {
  nlohmann::json settings = nlohmann::json::object();
  for (const auto& [name, text] : rock::preset_settings(preset)) {
    const auto* f = rock::find_field(rock::param_fields(), name);
    const auto v = f ? rock::parse_value(*f, text) : std::nullopt;
    settings[std::string(name)] = v ? value_json(*f, *v) : nlohmann::json(text);
  }
  return {{"name", preset.name}, {"help", preset.help}, {"settings", settings}};
}

}  // namespace

nlohmann::json value_json(const rock::ParamInfo& info, const rock::ParamValue& v) {
  switch (info.type) {
    case rock::ParamType::integer:
      return v.integer;
    case rock::ParamType::number:
      return v.numbers[0];
    case rock::ParamType::pair:
      return {v.numbers[0], v.numbers[1]};
    case rock::ParamType::triple:
      return {v.numbers[0], v.numbers[1], v.numbers[2]};
    case rock::ParamType::boolean:
      return v.index != 0;
    case rock::ParamType::enumeration:
    case rock::ParamType::color:
      return rock::format_value(info, v);
  }
  return nullptr;
}

nlohmann::json rock_params_json(const rock::Params& p) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& f : rock::param_fields())
    if (rock::affects_bytes(f, p)) j[std::string(f.name)] = value_json(f, f.get(p));
  return j;
}

namespace {

// The rows a server's limits narrow, with what it serves of them.
void add_served(nlohmann::json& mesh, const ServedLimits& served) {
  for (auto& row : mesh) {
    if (row["name"] == "textures") {
      nlohmann::json values = nlohmann::json::array();
      for (const auto& v : row["values"])
        if (std::stoi(v.get<std::string>()) <= served.max_texture_pixels) values.push_back(v);
      row["served"] = {{"values", values}};
    } else if (row["name"] == "iterations") {
      // Inflation makes exactly B·4^iterations triangles: the most of each base within the cap.
      nlohmann::json by_base = nlohmann::json::object();
      int most = -1;
      for (const rock::Base base : {rock::Base::tetra, rock::Base::octa, rock::Base::icosa, rock::Base::cube}) {
        rock::Params p;
        p.base = base;
        int n = -1;
        for (int i = row["minimum"].get<int>(); i <= row["maximum"].get<int>(); ++i) {
          p.iterations = p.phase1 = i;
          if (rock::triangle_count(p) <= served.max_triangles) n = i;
        }
        by_base[std::string(rock::to_string(base))] = n;
        most = std::max(most, n);
      }
      row["served"] = {{"maximum", most}, {"maximum_by_base", by_base}};
    }
  }
}

}  // namespace

nlohmann::json params_schema_json(const ServedLimits* served) {
  nlohmann::json presets = nlohmann::json::array();
  for (const auto& p : rock::presets()) presets.push_back(preset_json(p));
  nlohmann::json j = {
      {"generator", rock::kGeneratorVersion},
      {"version", rock::kRockdVersion},
      {"mesh", table_json(rock::param_fields())},
      {"preview", table_json(rock::render::preview_fields())},
      {"presets", presets},
  };
  if (served != nullptr) {
    add_served(j["mesh"], *served);
    j["server"] = {{"max_triangles", served->max_triangles},
                   {"max_lod_triangles", served->max_lod_triangles},
                   {"max_texture_pixels", served->max_texture_pixels}};
  }
  return j;
}

}  // namespace rockd
