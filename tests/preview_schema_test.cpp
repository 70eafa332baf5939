// The preview's parameter table (rock/render/preview_params.hpp) drives its parsing like the
// rock's own: every row's limits hold, enums name the C++ enums, colours have one text.
#include <gtest/gtest.h>

#include "rock/params.hpp"
#include "rock/render/preview_params.hpp"
#include "schema_cases.hpp"

namespace rock {
namespace {

TEST(Schema, EveryPreviewRowAcceptsItsLimitsAndRejectsJustOutsideNamingItself) {
  for (const auto& f : render::preview_fields())
    for (const auto& c : testing::limit_cases(f)) {
      SCOPED_TRACE(std::string(f.name) + "=" + c.value);
      const std::vector<RawParam> raw = {{std::string(f.name), c.value}};
      const auto p = render::parse_preview_params(raw, Params{});
      EXPECT_EQ(bool(p), c.accepted) << (p ? "" : p.error().detail);
      if (!p && !c.accepted) {
        EXPECT_EQ(p.error().param, f.name);
      }
    }
}

TEST(Schema, PreviewEnumsAndDefaultsPrintAsTheyParse) {
  EXPECT_EQ(render::to_string(render::Shader::normals), "normals");
  EXPECT_EQ(default_text(*find_field(render::preview_fields(), "background")), "1e2228");
}

TEST(Schema, ColoursHaveOneCanonicalText) {
  const auto& f = *find_field(render::preview_fields(), "background");
  EXPECT_EQ(format_value(f, *parse_value(f, "#A0B1C2")), "a0b1c2");
  EXPECT_EQ(format_value(f, *parse_value(f, "a0b1c2ff")), "a0b1c2");
  EXPECT_EQ(format_value(f, *parse_value(f, "00000000")), "transparent");
  EXPECT_EQ(format_value(f, *parse_value(f, "ff000080")), "ff000080");
}

}  // namespace
}  // namespace rock
