// rock/strict_number.hpp — the one way parameter text becomes a number, everywhere.
//
// std::from_chars: locale-independent, no leading '+' or spaces, no trailing garbage, overflow
// reported rather than wrapped. from_chars accepts "inf" and "nan", so finiteness is checked.
#pragma once

#include <charconv>
#include <cmath>
#include <string_view>
#include <system_error>

namespace rock {

inline bool parse_strict(std::string_view text, double& out) {
  if (text.empty()) return false;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, out);
  return ec == std::errc() && ptr == end && std::isfinite(out);
}

template <class Int>
bool parse_strict(std::string_view text, Int& out) {
  if (text.empty()) return false;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, out);
  return ec == std::errc() && ptr == end;
}

}  // namespace rock
