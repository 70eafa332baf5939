// Every row of the tables as a rockgen option: its limits accepted (exit 0), just outside them
// exit 2 with one line naming the parameter. --print-key parses without generating anything.
#include <gtest/gtest.h>

#include <cstdio>

#include "rock/params.hpp"
#include "rock/render/preview_params.hpp"
#include "schema_cases.hpp"

namespace rock {
namespace {

struct Exit {
  int status;
  std::string output;
};

Exit rockgen(const std::string& args) {
  const std::string command = std::string(ROCKGEN_PATH) + " " + args + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return {-1, ""};
  std::string out;
  char buf[512];
  while (std::fgets(buf, sizeof buf, pipe)) out += buf;
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

std::string quoted(const std::string& s) { return "'" + s + "'"; }

TEST(RockgenOptions, EveryMeshRowHoldsItsLimits) {
  for (const auto& f : param_fields()) {
    const std::uint64_t bound = f.bound.empty() ? 0 : find_field(param_fields(), f.bound)->get(Params{}).integer;
    for (const auto& c : testing::limit_cases(f, bound)) {
      const Exit r = rockgen("--print-key --" + std::string(f.name) + "=" + quoted(c.value));
      SCOPED_TRACE(std::string(f.name) + "=" + c.value + ": " + r.output);
      EXPECT_EQ(r.status, c.accepted ? 0 : 2);
      if (!c.accepted) {
        EXPECT_EQ(r.output.rfind("rockgen: " + std::string(f.name) + " ", 0), 0u);
      }
    }
  }
}

TEST(RockgenOptions, EveryPreviewRowHoldsItsLimits) {
  // Preview options need --preview; an invalid value is refused before anything is rendered.
  for (const auto& f : render::preview_fields())
    for (const auto& c : testing::limit_cases(f)) {
      if (c.accepted) continue;
      const Exit r = rockgen("--preview /dev/null --" + std::string(f.name) + "=" + quoted(c.value));
      SCOPED_TRACE(std::string(f.name) + "=" + c.value + ": " + r.output);
      EXPECT_EQ(r.status, 2);
      EXPECT_EQ(r.output.rfind("rockgen: " + std::string(f.name) + " ", 0), 0u);
    }
}

}  // namespace
}  // namespace rock
