// rock/canonical_key.hpp — the canonical text and 64-bit key of a rock's parameters.
//
// After presets and defaults are applied, the parameters that change the mesh form a text in a
// fixed field order with shortest round-trip numbers and the generator version, e.g.
//   rock/2?method=inflate&base=icosa&iterations=4&…&seed=42
// Parameters that cannot change the bytes are left out (k under movement=half, mix unless
// normals=mix, the body format), so equal meaning gives an equal key. The key is XXH3-64 of the
// text: the cache key, the ETag and the name in Content-Disposition. Bump kGeneratorVersion
// whenever the same parameters would produce different bytes.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "rock/params.hpp"

namespace rock {

// 3: shape, chip boxes by seed, creases, materials, physics, GPU order; 4: textures; 5: the FIFO
// vertex cache order, hulls of more than 1,024 points from support points; 6: atlas charts cut
// where that packs denser and label votes within 60°, rigid-body sums in two lanes without a
// division per triangle; 7: the detail stage (relief, facets, cracks, bedding, weathering), pose,
// presets re-tuned with it; 8: the glTF layout for importers (a root node with the body, the
// render levels and the collider beneath it; layout=godot3), box colliders as OMI boxes; 9: the
// normal map baked high to low, from the rock subdivided finer (rock/normal_transfer.hpp); 10:
// the occlusion map from that finer rock too; 11: the detail stage's noise hashed and evaluated
// in batches (rock/octave_noise.hpp), facet supports found among a coarse level's vertices, the
// mean edge of large meshes from a sample
inline constexpr int kGeneratorVersion = 11;
inline constexpr const char* kRockdVersion = "0.1.0";

// Whether a parameter can change the bytes of these Params: in the key, of the method in use,
// and with its condition met (k only under movement=edge, mix only under normals=mix).
bool affects_bytes(const ParamField<Params>& field, const Params& params);

// The canonical (name, value) pairs, in table order; a valid query string when joined.
std::vector<std::pair<std::string, std::string>> canonical_fields(const Params& params);

struct CanonicalKey {
  std::string text;         // "rock/2?…"
  std::uint64_t hash = 0;   // XXH3-64 of text
  std::string hex() const;  // 16 lowercase hex digits
};
CanonicalKey canonical_key(const Params& params);

// XXH3-64 of any text: for keys that extend the rock's (previews).
std::uint64_t hash_text(std::string_view text);
std::string hex16(std::uint64_t value);

// Shortest text that reads back to exactly the same double ("0.2", "1e-05").
std::string format_number(double value);

}  // namespace rock
