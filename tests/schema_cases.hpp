// tests/schema_cases.hpp — the limits of every row, as text a user could send.
//
// For each parameter of a table: its minimum and maximum (accepted), just outside them
// (rejected), every enum value (accepted) and a word that is none of them (rejected). Tests of
// the parser, of rockd over HTTP and of rockgen's options all walk the same cases.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "rock/canonical_key.hpp"
#include "rock/schema.hpp"

namespace rock::testing {

struct LimitCase {
  std::string value;
  bool accepted;
};

// A number a little outside `x`, away from the range (shortest text that still parses outside).
inline std::string outside(double x, double direction) {
  return format_number(x + direction * std::max(1e-9, std::abs(x) * 1e-9));
}

// `bound_value`: the value of a bounded row's bound under the defaults (phase1 ≤ iterations).
inline std::vector<LimitCase> limit_cases(const ParamInfo& f, std::uint64_t bound_value = 0) {
  std::vector<LimitCase> c;
  auto repeat = [](const std::string& v, int n) {
    std::string s = v;
    for (int i = 1; i < n; ++i) s += "," + v;
    return s;
  };
  switch (f.type) {
    case ParamType::integer: {
      const std::uint64_t max = f.bound.empty() ? f.max : bound_value;
      c.push_back({std::to_string(f.min), true});
      c.push_back({std::to_string(max), true});
      c.push_back({f.min == 0 ? "-1" : std::to_string(f.min - 1), false});
      c.push_back({max == UINT64_MAX ? "18446744073709551616" : std::to_string(max + 1), false});
      c.push_back({"1.5", false});
      break;
    }
    case ParamType::number:
    case ParamType::pair:
    case ParamType::triple: {
      const int n = f.type == ParamType::number ? 1 : f.type == ParamType::pair ? 2 : 3;
      c.push_back({repeat(format_number(f.lo), n), true});
      c.push_back({repeat(format_number(f.hi), n), true});
      c.push_back({repeat(outside(f.lo, -1), n), false});
      c.push_back({repeat(outside(f.hi, +1), n), false});
      c.push_back({repeat("nan", n), false});
      if (n > 1) c.push_back({repeat(format_number(f.lo), n - 1), false});                // one number short
      if (n == 2) c.push_back({format_number(f.hi) + "," + format_number(f.lo), false});  // lo > hi
      break;
    }
    case ParamType::enumeration:
      for (auto v : f.values) c.push_back({std::string(v), true});
      c.push_back({"none-of-these", false});
      break;
    case ParamType::boolean:
      c.push_back({"true", true});
      c.push_back({"false", true});
      c.push_back({"yes", false});
      break;
    case ParamType::color:
      c.push_back({"transparent", true});
      c.push_back({"a0b1c2", true});
      c.push_back({"a0b1c2d3", true});
      c.push_back({"a0b1c", false});
      c.push_back({"red", false});
      break;
  }
  return c;
}

}  // namespace rock::testing
