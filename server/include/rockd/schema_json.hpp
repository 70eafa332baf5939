// rockd/schema_json.hpp — the parameter tables as JSON: GET /params.json and /rock.json's params.
//
// Everything here is read off the rows (rock/schema.hpp); there is no second list of names.
#pragma once

#include <nlohmann/json.hpp>

#include "rock/params.hpp"
#include "rock/schema.hpp"

namespace rockd {

// A value as typed JSON: integers and numbers as numbers, pairs and triples as arrays, enums
// and colours as strings, booleans as booleans.
nlohmann::json value_json(const rock::ParamInfo& info, const rock::ParamValue& value);

// The parameters that can change the bytes of these Params, typed, in canonical order.
nlohmann::json rock_params_json(const rock::Params& params);

// GET /params.json: every mesh and preview parameter (type, limits or values, default,
// methods, condition, whether it enters the key), the presets with their values, and the
// generator version.
nlohmann::json params_schema_json();

}  // namespace rockd
