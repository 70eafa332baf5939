// rockd/schema_json.hpp — the parameter tables as JSON: GET /params.json and /rock.json's params.
//
// Everything here is read off the rows (rock/schema.hpp); there is no second list of names.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>

#include "rock/params.hpp"
#include "rock/schema.hpp"

namespace rockd {

// A value as typed JSON: integers and numbers as numbers, pairs and triples as arrays, enums
// and colours as strings, booleans as booleans.
nlohmann::json value_json(const rock::ParamInfo& info, const rock::ParamValue& value);

// The parameters that can change the bytes of these Params, typed, in canonical order.
nlohmann::json rock_params_json(const rock::Params& params);

// What one server makes within the types' limits (--max-triangles, --max-lod-triangles, the
// textures its memory plan bakes).
struct ServedLimits {
  std::uint64_t max_triangles = 0;
  std::uint64_t max_lod_triangles = 0;
  int max_texture_pixels = 0;
};

// GET /params.json: every mesh and preview parameter (type, limits or values, default,
// methods, condition, whether it enters the key), the presets with their values, and the
// generator version. With `served` (a running server's), also that server's own limits: a
// "server" object, and on the rows they narrow a "served" object (textures: the sizes it bakes;
// iterations: the most it makes of each base). Without it (--print-params, the docs), the types'.
nlohmann::json params_schema_json(const ServedLimits* served = nullptr);

}  // namespace rockd
