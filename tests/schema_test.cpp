// The parameter tables (rock/schema.hpp) drive parsing and validation: every row's limits hold,
// and a Params filled by hand is checked as strictly as one parsed from text.
#include <gtest/gtest.h>

#include "rock/params.hpp"
#include "schema_cases.hpp"

namespace rock {
namespace {

std::uint64_t bound_default(const ParamInfo& f) {
  if (f.bound.empty()) return 0;
  return find_field(param_fields(), f.bound)->get(Params{}).integer;
}

TEST(Schema, EveryMeshRowAcceptsItsLimitsAndRejectsJustOutsideNamingItself) {
  for (const auto& f : param_fields())
    for (const auto& c : testing::limit_cases(f, bound_default(f))) {
      SCOPED_TRACE(std::string(f.name) + "=" + c.value);
      const std::vector<RawParam> raw = {{std::string(f.name), c.value}};
      const auto p = parse_params(raw);
      EXPECT_EQ(bool(p), c.accepted) << (p ? "" : p.error().detail);
      if (p || c.accepted) continue;
      EXPECT_EQ(p.error().param, f.name);
      EXPECT_NE(p.error().detail.find(range_text(f)), std::string::npos) << p.error().detail;
    }
}

// A value as the row stores it, then pushed outside the row's range.
ParamValue out_of_range(const ParamInfo& f, const ParamValue& valid) {
  ParamValue v = valid;
  switch (f.type) {
    case ParamType::integer:
      v.integer = f.max == UINT64_MAX ? f.max : f.max + 1;
      break;
    case ParamType::number:
    case ParamType::pair:
    case ParamType::triple:
      v.numbers[f.type == ParamType::number ? 0 : 1] = f.hi * 2 + 1;
      break;
    case ParamType::enumeration:
      v.index = static_cast<int>(f.values.size());
      break;
    case ParamType::boolean:
      v.index = 2;
      break;
    case ParamType::color:
      v.numbers[0] = 2;
      break;
  }
  return v;
}

TEST(Schema, ValidateRejectsEveryOutOfRangeFieldOfAHandFilledParams) {
  EXPECT_FALSE(validate(Params{}));  // the defaults are valid
  for (const auto& f : param_fields()) {
    if (!f.stored || f.type == ParamType::boolean) continue;            // a bool cannot hold a third value
    if (f.type == ParamType::integer && f.max == UINT64_MAX) continue;  // every seed is valid
    Params p;
    f.set(p, out_of_range(f, f.get(p)));
    const auto e = validate(p);
    ASSERT_TRUE(e) << f.name;
    EXPECT_EQ(e->param, f.name);
  }
  Params nan;
  nan.k = std::nan("");
  ASSERT_TRUE(validate(nan));
  EXPECT_EQ(validate(nan)->param, "k");
  Params reversed;
  reversed.growth = {1.5, 0.5};
  ASSERT_TRUE(validate(reversed));
  EXPECT_EQ(validate(reversed)->param, "growth");
  Params over_bound;
  over_bound.iterations = 2;
  over_bound.phase1 = 3;
  ASSERT_TRUE(validate(over_bound));
  EXPECT_EQ(validate(over_bound)->param, "phase1");
}

TEST(Schema, EnumRowsNameTheCppEnumsInOrder) {
  for (const auto& f : param_fields()) {
    if (f.type != ParamType::enumeration || !f.stored) continue;
    for (std::size_t i = 0; i < f.values.size(); ++i) {
      Params p;
      ParamValue v;
      v.index = static_cast<int>(i);
      f.set(p, v);
      EXPECT_EQ(format_value(f, f.get(p)), f.values[i]) << f.name;
    }
  }
  EXPECT_EQ(to_string(Base::cube), "cube");
  EXPECT_EQ(to_string(Tessellation::sharpest), "sharpest");
}

TEST(Schema, DefaultsPrintAsTheyParse) {
  for (const auto& f : param_fields()) {
    if (!f.stored || !f.bound.empty()) continue;
    const auto v = parse_value(f, default_text(f));
    ASSERT_TRUE(v) << f.name << " default " << default_text(f);
    EXPECT_EQ(format_value(f, *v), default_text(f)) << f.name;
  }
  EXPECT_EQ(default_text(*find_field(param_fields(), "phase1")), "iterations");
  EXPECT_EQ(default_text(*find_field(param_fields(), "preset")), "none");
}

TEST(Schema, PresetSettingsAreRowsWithValidValues) {
  for (const Preset& preset : presets()) {
    for (const auto& [name, value] : preset_settings(preset)) {
      const auto* f = find_field(param_fields(), name);
      ASSERT_TRUE(f) << preset.name << ": " << name;
      EXPECT_TRUE(parse_value(*f, value)) << preset.name << ": " << name << "=" << value;
    }
  }
}

}  // namespace
}  // namespace rock
