// Golden bytes follow the generator version: the same parameters give the same file in every
// build type, with and without sanitizers, on every machine, until kGeneratorVersion says the
// generator changed. A change of bytes under the same version fails here, saying what to do.
#include <gtest/gtest.h>
#include <xxhash.h>

#include <sstream>

#include "rock/canonical_key.hpp"
#include "rock/export.hpp"
#include "rock/generate.hpp"

namespace rock {
namespace {

// The generator version the hashes below were recorded with.
constexpr int kGoldenGeneratorVersion = 9;

struct Golden {
  std::vector<RawParam> raw;
  std::uint64_t hash;  // XXH3-64 of the whole body
};
const Golden kGolden[] = {
    {{{"seed", "42"}}, 0x2674d951b250aa63ull},
    {{{"seed", "7"}, {"base", "cube"}, {"iterations", "5"}, {"movement", "half"}, {"format", "obj"}},
     0x74008c5de52e4450ull},
    {{{"preset", "lumpy"}, {"seed", "123456789012345"}, {"format", "gltf"}, {"normals", "mix"}}, 0x61a23a1df5f1a82aull},
    {{{"preset", "eroded"}, {"seed", "77"}}, 0x9eb717f0e440a05cull},
    {{{"preset", "block"}, {"seed", "3"}}, 0xddae83844bc8ab67ull},
    {{{"preset", "eroded"}, {"seed", "5"}, {"normals", "flat"}, {"format", "obj"}}, 0x5362227ac2347c2dull},
    {{{"method", "chip"}, {"tessellation", "subdivide"}, {"seed", "9"}, {"format", "gltf"}}, 0xa18332ee2e9609b7ull},
    {{{"preset", "menhir"}, {"seed", "11"}}, 0x73020558bba42736ull},
    {{{"preset", "shard"}, {"seed", "12"}, {"format", "obj"}}, 0x25da9db24edcabf3ull},
    {{{"preset", "lumpy"}, {"seed", "14"}, {"lod", "2"}}, 0x5e2e2667cefa1cfull},
    {{{"preset", "eroded"}, {"seed", "15"}, {"lods", "true"}, {"collider", "hull"}}, 0x5b0f424cde450545ull},
    {{{"preset", "slab"}, {"seed", "16"}, {"compress", "meshopt"}, {"lods", "true"}}, 0xb8b98ccbe8683d20ull},
    {{{"shape", "blade"}, {"material", "sandstone"}, {"crease", "30"}, {"seed", "13"}}, 0xd1e387f560f49192ull},
    // UVs and tangents (the maps themselves are rendered; their golden hashes are in render_test).
    {{{"preset", "eroded"}, {"seed", "21"}, {"textures", "512"}, {"compress", "quantize"}}, 0x1bdd5acf30f339ccull},
    {{{"seed", "22"}, {"textures", "1024"}, {"normals", "mix"}}, 0xc3a72f77c2245823ull},
    {{{"preset", "lumpy"}, {"seed", "23"}, {"textures", "256"}, {"lods", "true"}},
     0x494cad1fe15cc3f1ull},  // levels sharing one atlas
    // The importers' layouts: an OMI box, and Godot 3's drawn -convcolonly mesh.
    {{{"preset", "block"}, {"seed", "24"}, {"collider", "box"}}, 0x3156aa9aebd5e2e4ull},
    {{{"preset", "talus"}, {"seed", "25"}, {"collider", "hull"}, {"layout", "godot3"}}, 0x6323b433ed15aac3ull},
};

std::string hex(std::uint64_t h) {
  std::ostringstream s;
  s << "0x" << std::hex << h << "ull";
  return s.str();
}

TEST(Golden, OutputBytesChangeOnlyWithTheGeneratorVersion) {
  const bool version_moved = kGeneratorVersion != kGoldenGeneratorVersion;
  for (const auto& g : kGolden) {
    const auto parsed = parse_params(g.raw);
    ASSERT_TRUE(parsed) << parsed.error().detail;
    const Params& p = parsed.value();
    const std::string bytes = encode_rock(generate(p), p);
    const std::uint64_t h = XXH3_64bits(bytes.data(), bytes.size());
    if (h == g.hash) continue;
    if (version_moved)
      ADD_FAILURE() << "kGeneratorVersion is " << kGeneratorVersion << " but these hashes were made with "
                    << kGoldenGeneratorVersion << ": record " << hex(h) << " for " << canonical_key(p).text
                    << " and set kGoldenGeneratorVersion = " << kGeneratorVersion;
    else
      ADD_FAILURE() << "the bytes of " << canonical_key(p).text << " changed (" << hex(g.hash) << " → " << hex(h)
                    << ") while kGeneratorVersion stayed " << kGeneratorVersion
                    << ". If the change is deliberate, bump kGeneratorVersion in core/include/rock/canonical_key.hpp "
                       "(every key and cached body changes with it), then record the new hashes here.";
  }
  EXPECT_FALSE(version_moved && !HasFailure())
      << "kGeneratorVersion moved but no output changed: set kGoldenGeneratorVersion = " << kGeneratorVersion;
}

}  // namespace
}  // namespace rock
