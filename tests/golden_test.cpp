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
constexpr int kGoldenGeneratorVersion = 11;

struct Golden {
  std::vector<RawParam> raw;
  std::uint64_t hash;  // XXH3-64 of the whole body
};
const Golden kGolden[] = {
    {{{"seed", "42"}}, 0x25ddfaa022fbc589ull},
    {{{"seed", "7"}, {"base", "cube"}, {"iterations", "5"}, {"movement", "half"}, {"format", "obj"}},
     0xff8894930c58b5bfull},
    {{{"preset", "lumpy"}, {"seed", "123456789012345"}, {"format", "gltf"}, {"normals", "mix"}}, 0x33e36dfe0247d129ull},
    {{{"preset", "eroded"}, {"seed", "77"}}, 0xe1e97b63ca1f362aull},
    {{{"preset", "block"}, {"seed", "3"}}, 0x5622f21bf2be70c7ull},
    {{{"preset", "eroded"}, {"seed", "5"}, {"normals", "flat"}, {"format", "obj"}}, 0xf3d7e156d555618dull},
    {{{"method", "chip"}, {"tessellation", "subdivide"}, {"seed", "9"}, {"format", "gltf"}}, 0xde004de5c20061b3ull},
    {{{"preset", "menhir"}, {"seed", "11"}}, 0x35aeb5370d023b89ull},
    {{{"preset", "shard"}, {"seed", "12"}, {"format", "obj"}}, 0xe912c583b3e64f4ull},
    {{{"preset", "lumpy"}, {"seed", "14"}, {"lod", "2"}}, 0x5ab5cbc62305a248ull},
    {{{"preset", "eroded"}, {"seed", "15"}, {"lods", "true"}, {"collider", "hull"}}, 0xdffe7c203defbf3ull},
    {{{"preset", "slab"}, {"seed", "16"}, {"compress", "meshopt"}, {"lods", "true"}}, 0x97d66ef27433cebcull},
    {{{"shape", "blade"}, {"material", "sandstone"}, {"crease", "30"}, {"seed", "13"}}, 0xa16918ad499a5366ull},
    // UVs and tangents (the maps themselves are rendered; their golden hashes are in render_test).
    {{{"preset", "eroded"}, {"seed", "21"}, {"textures", "512"}, {"compress", "quantize"}}, 0xc18693ae981f8c37ull},
    {{{"seed", "22"}, {"textures", "1024"}, {"normals", "mix"}}, 0x7100891842e1d7b6ull},
    {{{"preset", "lumpy"}, {"seed", "23"}, {"textures", "256"}, {"lods", "true"}},
     0x2abe7df0fb6f6aeaull},  // levels sharing one atlas
    // The importers' layouts: an OMI box, and Godot 3's drawn -convcolonly mesh.
    {{{"preset", "block"}, {"seed", "24"}, {"collider", "box"}}, 0x3aee6f7474ee579bull},
    {{{"preset", "talus"}, {"seed", "25"}, {"collider", "hull"}, {"layout", "godot3"}}, 0x99c356ed80a9362bull},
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
