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
constexpr int kGoldenGeneratorVersion = 7;

struct Golden {
  std::vector<RawParam> raw;
  std::uint64_t hash;  // XXH3-64 of the whole body
};
const Golden kGolden[] = {
    {{{"seed", "42"}}, 0x70ba93d87aa7f30dull},
    {{{"seed", "7"}, {"base", "cube"}, {"iterations", "5"}, {"movement", "half"}, {"format", "obj"}},
     0x13dc19ce4cc49a8full},
    {{{"preset", "lumpy"}, {"seed", "123456789012345"}, {"format", "gltf"}, {"normals", "mix"}}, 0x3c872680e06f785aull},
    {{{"preset", "eroded"}, {"seed", "77"}}, 0x86d36de688932e22ull},
    {{{"preset", "block"}, {"seed", "3"}}, 0x5ba0fbee2382ff5eull},
    {{{"preset", "eroded"}, {"seed", "5"}, {"normals", "flat"}, {"format", "obj"}}, 0xc9f9edf5d74cd038ull},
    {{{"method", "chip"}, {"tessellation", "subdivide"}, {"seed", "9"}, {"format", "gltf"}}, 0x56065210e70dac72ull},
    {{{"preset", "menhir"}, {"seed", "11"}}, 0x65e6b8bf32c8aaaull},
    {{{"preset", "shard"}, {"seed", "12"}, {"format", "obj"}}, 0xf4eee0540d0e4d9aull},
    {{{"preset", "lumpy"}, {"seed", "14"}, {"lod", "2"}}, 0xc12522f6b07aaca8ull},
    {{{"preset", "eroded"}, {"seed", "15"}, {"lods", "true"}, {"collider", "hull"}}, 0xd5510925e8975af5ull},
    {{{"preset", "slab"}, {"seed", "16"}, {"compress", "meshopt"}, {"lods", "true"}}, 0xbf8b09339818752cull},
    {{{"shape", "blade"}, {"material", "sandstone"}, {"crease", "30"}, {"seed", "13"}}, 0xab6b51ca9e582113ull},
    // UVs and tangents (the maps themselves are rendered; their golden hashes are in render_test).
    {{{"preset", "eroded"}, {"seed", "21"}, {"textures", "512"}, {"compress", "quantize"}}, 0x377d4202f6e57652ull},
    {{{"seed", "22"}, {"textures", "1024"}, {"normals", "mix"}}, 0x44a86b31cbc64296ull},
    {{{"preset", "lumpy"}, {"seed", "23"}, {"textures", "256"}, {"lods", "true"}},
     0x63bf4a94f055aeacull},  // levels sharing one atlas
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
