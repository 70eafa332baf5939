// Parameters: strict parsing, presets, validation and the canonical key.
#include "rock/params.hpp"

#include <gtest/gtest.h>

#include "rock/canonical_key.hpp"

namespace rock {
namespace {

Expected<Params> parse(std::vector<RawParam> raw) { return parse_params(raw); }

TEST(Params, DefaultsAreTheContractsDefaults) {
  const auto p = parse({});
  ASSERT_TRUE(p);
  const Params& v = p.value();
  EXPECT_EQ(v.seed, 0u);
  EXPECT_EQ(v.method, Method::inflate);
  EXPECT_EQ(v.base, Base::icosa);
  EXPECT_EQ(v.iterations, 4);
  EXPECT_EQ(v.phase1, 4);
  EXPECT_EQ(v.movement, Movement::edge);
  EXPECT_EQ(v.k, 0.2);
  EXPECT_TRUE(v.smoothing);
  EXPECT_EQ(v.growth, (Interval{0.5, 1}));
  EXPECT_EQ(v.squash_y, (Interval{0.333, 0.667}));
  EXPECT_EQ(v.squash_z, (Interval{0.5, 1}));
  EXPECT_EQ(v.roughness, 0);
  EXPECT_EQ(v.size, 1);
  EXPECT_EQ(v.format, Format::glb);
  EXPECT_EQ(v.normals, Normals::smooth);
  EXPECT_EQ(v.mix, 0.5);
}

TEST(Params, ParsesEveryKindOfValue) {
  const auto p = parse({{"seed", "18446744073709551615"},
                        {"iterations", "6"},
                        {"phase1", "2"},
                        {"movement", "half"},
                        {"smoothing", "false"},
                        {"growth", "0,2"},
                        {"squash_y", "0.05,1"},
                        {"size", "1e3"},
                        {"format", "obj"},
                        {"normals", "mix"},
                        {"mix", "0.25"},
                        {"base", "cube"}});
  ASSERT_TRUE(p) << p.error().detail;
  EXPECT_EQ(p.value().seed, 18446744073709551615ull);
  EXPECT_EQ(p.value().phase1, 2);
  EXPECT_EQ(p.value().size, 1000);
  EXPECT_EQ(p.value().base, Base::cube);
  EXPECT_FALSE(p.value().smoothing);
}

struct BadInput {
  std::vector<RawParam> raw;
  const char* param;
};

TEST(Params, EveryMalformedOrOutOfRangeValueNamesItsParameter) {
  const BadInput cases[] = {
      {{{"seed", "-1"}}, "seed"},
      {{{"seed", "18446744073709551616"}}, "seed"},  // 2^64 overflows
      {{{"seed", "1.5"}}, "seed"},
      {{{"seed", ""}}, "seed"},
      {{{"seed", " 1"}}, "seed"},
      {{{"seed", "+1"}}, "seed"},
      {{{"seed", "0x10"}}, "seed"},
      {{{"iterations", "9"}}, "iterations"},
      {{{"iterations", "-1"}}, "iterations"},
      {{{"iterations", "4x"}}, "iterations"},
      {{{"iterations", "4.0"}}, "iterations"},
      {{{"iterations", "99999999999999999999"}}, "iterations"},
      {{{"phase1", "5"}}, "phase1"},  // more than iterations (4)
      {{{"iterations", "2"}, {"phase1", "3"}}, "phase1"},
      {{{"k", "1.01"}}, "k"},
      {{{"k", "nan"}}, "k"},
      {{{"k", "inf"}}, "k"},
      {{{"k", "-0.1"}}, "k"},
      {{{"growth", "1"}}, "growth"},
      {{{"growth", "1,0.5"}}, "growth"},
      {{{"growth", "0,2.5"}}, "growth"},
      {{{"growth", "0,1,2"}}, "growth"},
      {{{"growth", ",1"}}, "growth"},
      {{{"squash_y", "0.01,0.5"}}, "squash_y"},
      {{{"squash_z", "0.5,1.5"}}, "squash_z"},
      {{{"roughness", "0.3"}}, "roughness"},
      {{{"size", "0"}}, "size"},
      {{{"size", "1001"}}, "size"},
      {{{"size", "1e400"}}, "size"},
      {{{"mix", "2"}}, "mix"},
      {{{"base", "dodeca"}}, "base"},
      {{{"base", "ICOSA"}}, "base"},
      {{{"movement", "fast"}}, "movement"},
      {{{"smoothing", "yes"}}, "smoothing"},
      {{{"format", "stl"}}, "format"},
      {{{"normals", "phong"}}, "normals"},
      {{{"method", "voxel"}}, "method"},
      {{{"preset", "granite"}}, "preset"},
      {{{"colour", "red"}}, "colour"},
      {{{"seed", "1"}, {"seed", "1"}}, "seed"},
  };
  for (const auto& c : cases) {
    const auto p = parse(c.raw);
    SCOPED_TRACE(c.raw.back().first + "=" + c.raw.back().second);
    ASSERT_FALSE(p);
    EXPECT_EQ(p.error().param, c.param);
    EXPECT_NE(p.error().detail.find(c.param), std::string::npos) << p.error().detail;
  }
}

TEST(Params, ErrorsStateTheAllowedRange) {
  const auto p = parse({{"iterations", "12"}});
  ASSERT_FALSE(p);
  EXPECT_EQ(p.error().detail, "iterations must be an integer in 0 … 8, got '12'");
}

TEST(Params, PresetsFillDefaultsAndExplicitValuesWin) {
  const auto boulder = parse({{"preset", "boulder"}});
  ASSERT_TRUE(boulder);
  EXPECT_EQ(boulder.value().iterations, 5);
  EXPECT_EQ(boulder.value().relief, 0.02);
  EXPECT_EQ(boulder.value().base, Base::icosa);
  EXPECT_EQ(boulder.value().movement, Movement::edge);
  const auto chunky = parse({{"iterations", "5"}, {"preset", "chunky"}});
  ASSERT_TRUE(chunky);
  EXPECT_EQ(chunky.value().iterations, 5);
  EXPECT_EQ(chunky.value().phase1, 2);
  EXPECT_EQ(chunky.value().growth, (Interval{0.2, 1.6}));
  // A preset's phase1 follows a smaller explicit iterations; it is the user's call otherwise.
  const auto small = parse({{"preset", "chunky"}, {"iterations", "1"}});
  ASSERT_TRUE(small);
  EXPECT_EQ(small.value().phase1, 1);
  EXPECT_EQ(parse({{"preset", "gem"}}).value().material, Material::gem);
  for (const Preset& preset : presets()) {
    const auto p = parse({{"preset", std::string(preset.name)}});
    ASSERT_TRUE(p) << preset.name;
    const bool chip =
        preset.name == "block" || preset.name == "slab" || preset.name == "shard" || preset.name == "eroded";
    EXPECT_EQ(p.value().method, chip ? Method::chip : Method::inflate) << preset.name;
  }
}

TEST(Params, EveryParameterIsListedOnce) {
  std::vector<std::string_view> names;
  for (const auto& f : param_fields()) names.push_back(f.name);
  for (const char* required : {"seed", "preset", "method", "base", "iterations", "phase1", "movement", "k", "smoothing",
                               "growth", "squash_y", "squash_z", "roughness", "size", "format", "normals", "mix"})
    EXPECT_EQ(std::count(names.begin(), names.end(), required), 1) << required;
}

std::string key_of(std::vector<RawParam> raw) {
  const auto p = parse(std::move(raw));
  EXPECT_TRUE(p) << p.error().detail;
  return canonical_key(p.value()).hex();
}

TEST(CanonicalKey, EqualMeaningGivesAnEqualKey) {
  EXPECT_EQ(key_of({{"iterations", "4"}}), key_of({{"iterations", "04"}}));
  EXPECT_EQ(key_of({}), key_of({{"iterations", "4"}, {"base", "icosa"}, {"seed", "0"}, {"k", "0.20"}}));
  EXPECT_EQ(key_of({{"size", "1"}}), key_of({{"size", "1.000"}}));
  EXPECT_EQ(key_of({{"roughness", "-0"}}), key_of({{"roughness", "0"}}));
  EXPECT_EQ(key_of({{"movement", "half"}, {"k", "0.9"}}), key_of({{"movement", "half"}}));  // k is unused
  EXPECT_EQ(key_of({{"normals", "flat"}, {"mix", "0.1"}}), key_of({{"normals", "flat"}}));  // so is mix
  EXPECT_EQ(key_of({{"format", "obj"}}), key_of({{"format", "glb"}}));  // the format is not the rock
  EXPECT_EQ(
      key_of({{"preset", "boulder"}}),
      key_of(
          {{"base", "icosa"}, {"movement", "edge"}, {"iterations", "5"}, {"relief", "0.02"}, {"weathering", "0.2"}}));
  EXPECT_EQ(key_of({{"hurst", "0.6"}}), key_of({}));  // no relief, no exponent
}

TEST(CanonicalKey, DifferentMeaningGivesADifferentKey) {
  EXPECT_NE(key_of({{"seed", "1"}}), key_of({{"seed", "2"}}));
  EXPECT_NE(key_of({{"k", "0.2"}}), key_of({{"k", "0.21"}}));
  EXPECT_NE(key_of({{"normals", "mix"}, {"mix", "0.1"}}), key_of({{"normals", "mix"}}));
  EXPECT_NE(key_of({{"size", "2"}}), key_of({}));
  EXPECT_NE(key_of({{"relief", "0.01"}, {"hurst", "0.6"}}), key_of({{"relief", "0.01"}}));
}

TEST(CanonicalKey, TextIsVersionedFixedOrderShortestNumbers) {
  const auto key = canonical_key(parse({{"seed", "42"}, {"k", "0.1"}}).value());
  EXPECT_EQ(key.text,
            "rock/11?method=inflate&shape=any&base=icosa&iterations=4&phase1=4&movement=edge&k=0.1&smoothing=true"
            "&growth=0.5,1&squash_y=0.333,0.667&squash_z=0.5,1&roughness=0&relief=0&facets=0&cracks=0&bedding=0"
            "&weathering=0&pose=lying&size=1&normals=smooth&crease=180&material=granite&lod=0&lods=false"
            "&collider=none&compress=none&layout=gltf&textures=0&density=2700&seed=42");
  EXPECT_EQ(key.hex().size(), 16u);
  EXPECT_EQ(key.hex().find_first_not_of("0123456789abcdef"), std::string::npos);
}

}  // namespace
}  // namespace rock
