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
constexpr int kGoldenGeneratorVersion = 3;

struct Golden {
  std::vector<RawParam> raw;
  std::uint64_t hash;  // XXH3-64 of the whole body
};
const Golden kGolden[] = {
    {{{"seed", "42"}}, 0x5f5737a95c844365ull},
    {{{"seed", "7"}, {"base", "cube"}, {"iterations", "5"}, {"movement", "half"}, {"format", "obj"}},
     0xcd58276eaec4f50bull},
    {{{"preset", "lumpy"}, {"seed", "123456789012345"}, {"format", "gltf"}, {"normals", "mix"}}, 0xfdfa83318192c9a0ull},
    {{{"preset", "eroded"}, {"seed", "77"}}, 0xb97c4c0b2d0bd600ull},
    {{{"preset", "block"}, {"seed", "3"}}, 0xd0fc431ce68e0ca1ull},
    {{{"preset", "eroded"}, {"seed", "5"}, {"normals", "flat"}, {"format", "obj"}}, 0x51f69b9817bb9e92ull},
    {{{"method", "chip"}, {"tessellation", "subdivide"}, {"seed", "9"}, {"format", "gltf"}}, 0xca4437b0ee0a6b37ull},
    {{{"preset", "menhir"}, {"seed", "11"}}, 0x60eaa0445a9e458bull},
    {{{"preset", "shard"}, {"seed", "12"}, {"format", "obj"}}, 0x7a1cf74392989969ull},
    {{{"preset", "lumpy"}, {"seed", "14"}, {"lod", "2"}}, 0xdbcdc1a14bbf8bcfull},
    {{{"preset", "eroded"}, {"seed", "15"}, {"lods", "true"}, {"collider", "hull"}}, 0x23f15cba58af18fbull},
    {{{"preset", "slab"}, {"seed", "16"}, {"compress", "meshopt"}, {"lods", "true"}}, 0x440b02d6cd834bacull},
    {{{"shape", "blade"}, {"material", "sandstone"}, {"crease", "30"}, {"seed", "13"}}, 0xa41b7df661a8065bull},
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
