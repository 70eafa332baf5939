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
    {{{"seed", "42"}}, 0x99aa283ed01e3a65ull},
    {{{"seed", "7"}, {"base", "cube"}, {"iterations", "5"}, {"movement", "half"}, {"format", "obj"}},
     0x13dc19ce4cc49a8full},
    {{{"preset", "lumpy"}, {"seed", "123456789012345"}, {"format", "gltf"}, {"normals", "mix"}}, 0xaba011a3d7dec86full},
    {{{"preset", "eroded"}, {"seed", "77"}}, 0x35a3f18d52d6a90aull},
    {{{"preset", "block"}, {"seed", "3"}}, 0x925cf34ebf6556f1ull},
    {{{"preset", "eroded"}, {"seed", "5"}, {"normals", "flat"}, {"format", "obj"}}, 0xc9f9edf5d74cd038ull},
    {{{"method", "chip"}, {"tessellation", "subdivide"}, {"seed", "9"}, {"format", "gltf"}}, 0x11b2980c33fe037eull},
    {{{"preset", "menhir"}, {"seed", "11"}}, 0x1a959b650e7044a4ull},
    {{{"preset", "shard"}, {"seed", "12"}, {"format", "obj"}}, 0xf4eee0540d0e4d9aull},
    {{{"preset", "lumpy"}, {"seed", "14"}, {"lod", "2"}}, 0xbe3761d41e55a81ull},
    {{{"preset", "eroded"}, {"seed", "15"}, {"lods", "true"}, {"collider", "hull"}}, 0x5b92962c54c7a9daull},
    {{{"preset", "slab"}, {"seed", "16"}, {"compress", "meshopt"}, {"lods", "true"}}, 0x32b10207ebec43e5ull},
    {{{"shape", "blade"}, {"material", "sandstone"}, {"crease", "30"}, {"seed", "13"}}, 0xa543474d31a818ccull},
    // UVs and tangents (the maps themselves are rendered; their golden hashes are in render_test).
    {{{"preset", "eroded"}, {"seed", "21"}, {"textures", "512"}, {"compress", "quantize"}}, 0xfe899c57862395d4ull},
    {{{"seed", "22"}, {"textures", "1024"}, {"normals", "mix"}}, 0x29d1f820947122e9ull},
    {{{"preset", "lumpy"}, {"seed", "23"}, {"textures", "256"}, {"lods", "true"}},
     0x3b9a23ccab60e5ffull},  // levels sharing one atlas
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
