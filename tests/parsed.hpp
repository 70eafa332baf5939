// Parameters from name=value pairs as a request gives them, for tests that need valid Params.
#pragma once

#include <gtest/gtest.h>

#include <vector>

#include "rock/params.hpp"

namespace rock::test {

// parse_params(raw), failing the test (and giving the defaults) when it is refused.
inline Params parsed(std::vector<RawParam> raw) {
  auto p = parse_params(raw);
  EXPECT_TRUE(p) << p.error().detail;
  return p ? p.value() : Params{};
}

}  // namespace rock::test
