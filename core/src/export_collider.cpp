// The collider alone as JSON or OBJ (rock/export.hpp).
#include <nlohmann/json.hpp>

#include "rock/collider.hpp"
#include "rock/export.hpp"

namespace rock {

std::string encode_collider_json(const Collider& collider, ColliderKind kind, const CanonicalKey& key) {
  nlohmann::json vertices = nlohmann::json::array(), triangles = nlohmann::json::array();
  for (const Vec3& v : collider.mesh.positions) vertices.push_back({v.x, v.y, v.z});
  for (const Triangle& t : collider.mesh.triangles) triangles.push_back({t[0], t[1], t[2]});
  return nlohmann::json{{"key", key.hex()},
                        {"type", to_string(kind)},
                        {"vertices", vertices},
                        {"triangles", triangles},
                        {"volume", collider.volume}}
             .dump() +
         "\n";
}

std::string encode_collider_obj(const Collider& collider, ColliderKind kind, const CanonicalKey& key) {
  std::string text = "# rockd " + std::string(kRockdVersion) + " collider=" + std::string(to_string(kind)) +
                     "\n# key: " + key.hex() + "\n# volume: " + format_number(collider.volume) + " m3\n";
  for (const Vec3& v : collider.mesh.positions)
    text += "v " + format_number(v.x) + " " + format_number(v.y) + " " + format_number(v.z) + "\n";
  for (const Triangle& t : collider.mesh.triangles)
    text += "f " + std::to_string(t[0] + 1) + " " + std::to_string(t[1] + 1) + " " + std::to_string(t[2] + 1) + "\n";
  return text;
}

}  // namespace rock
