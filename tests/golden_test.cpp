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
constexpr int kGoldenGeneratorVersion = 8;

struct Golden {
  std::vector<RawParam> raw;
  std::uint64_t hash;  // XXH3-64 of the whole body
};
const Golden kGolden[] = {
    {{{"seed", "42"}}, 0x9267f3744e60d94aull},
    {{{"seed", "7"}, {"base", "cube"}, {"iterations", "5"}, {"movement", "half"}, {"format", "obj"}},
     0xf62e3ca6fe7f0dabull},
    {{{"preset", "lumpy"}, {"seed", "123456789012345"}, {"format", "gltf"}, {"normals", "mix"}}, 0x4b79e35d4946d14ull},
    {{{"preset", "eroded"}, {"seed", "77"}}, 0x66513d251e9e57aeull},
    {{{"preset", "block"}, {"seed", "3"}}, 0xeab0043b494ce5c3ull},
    {{{"preset", "eroded"}, {"seed", "5"}, {"normals", "flat"}, {"format", "obj"}}, 0x689e6eb3dc50d023ull},
    {{{"method", "chip"}, {"tessellation", "subdivide"}, {"seed", "9"}, {"format", "gltf"}}, 0x117ad9d5b4e950e8ull},
    {{{"preset", "menhir"}, {"seed", "11"}}, 0xe8411adb95a85ff1ull},
    {{{"preset", "shard"}, {"seed", "12"}, {"format", "obj"}}, 0xf03d2b9ba196d189ull},
    {{{"preset", "lumpy"}, {"seed", "14"}, {"lod", "2"}}, 0x30f7ef62f3663e4bull},
    {{{"preset", "eroded"}, {"seed", "15"}, {"lods", "true"}, {"collider", "hull"}}, 0x4458b0c9c29bd2f5ull},
    {{{"preset", "slab"}, {"seed", "16"}, {"compress", "meshopt"}, {"lods", "true"}}, 0xc573ce9034a009aeull},
    {{{"shape", "blade"}, {"material", "sandstone"}, {"crease", "30"}, {"seed", "13"}}, 0xcbe96b291f2dc9b0ull},
    // UVs and tangents (the maps themselves are rendered; their golden hashes are in render_test).
    {{{"preset", "eroded"}, {"seed", "21"}, {"textures", "512"}, {"compress", "quantize"}}, 0x8f6611ffc9b73bf6ull},
    {{{"seed", "22"}, {"textures", "1024"}, {"normals", "mix"}}, 0x77f8aa8deb8b845full},
    {{{"preset", "lumpy"}, {"seed", "23"}, {"textures", "256"}, {"lods", "true"}},
     0xbe0b2c0651ab606bull},  // levels sharing one atlas
    // The importers' layouts: an OMI box, and Godot 3's drawn -convcolonly mesh.
    {{{"preset", "block"}, {"seed", "24"}, {"collider", "box"}}, 0xacce98da0cdad500ull},
    {{{"preset", "talus"}, {"seed", "25"}, {"collider", "hull"}, {"layout", "godot3"}}, 0x78b03b238440c55dull},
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
