// rock/physics_json.hpp — the rigid body as JSON, written the same way wherever it appears (the
// glTF node's extras, rockd's /rock.json). Header-only, so that only a reader who includes it
// needs nlohmann-json.
#pragma once

#include <nlohmann/json.hpp>

#include "rock/physics.hpp"

namespace rock {

// {"mass", "center_of_mass", "inertia" (the tensor's rows), "principal_moments",
// "principal_axes", "orientation" (x, y, z, w)}: nlohmann's to_json, found by argument lookup.
inline void to_json(nlohmann::json& j, const RigidBody& b) {
  const auto vec = [](Vec3 v) { return nlohmann::json::array({v.x, v.y, v.z}); };
  nlohmann::json tensor = nlohmann::json::array();
  for (const auto& row : b.inertia) tensor.push_back(row);
  j = {{"mass", b.mass},
       {"center_of_mass", vec(b.center_of_mass)},
       {"inertia", tensor},
       {"principal_moments", b.principal_moments},
       {"principal_axes", {vec(b.principal_axes[0]), vec(b.principal_axes[1]), vec(b.principal_axes[2])}},
       {"orientation", b.orientation}};
}

}  // namespace rock
