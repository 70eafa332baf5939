// Parsing, checking and printing of parameter values by type (rock/schema.hpp).
#include "rock/schema.hpp"

#include <charconv>

#include "rock/strict_number.hpp"

namespace rock {
namespace {

std::string shortest(double value) {
  char buf[32];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, value);  // shortest round-trip
  return ec == std::errc() ? std::string(buf, end) : std::string("0");
}

// Splits "a,b,c" into exactly `n` numbers.
bool numbers(std::string_view text, int n, double* out) {
  for (int i = 0; i < n; ++i) {
    const auto comma = text.find(',');
    const bool last = i == n - 1;
    if (last != (comma == std::string_view::npos)) return false;
    if (!parse_strict(text.substr(0, comma), out[i])) return false;
    out[i] += 0.0;  // folds -0 into +0, so "-0" and "0" have one canonical key
    text = last ? std::string_view{} : text.substr(comma + 1);
  }
  return true;
}

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

bool colour(std::string_view text, ParamValue& v) {
  if (text == "transparent") return true;  // all zero
  if (!text.empty() && text[0] == '#') text.remove_prefix(1);
  if (text.size() != 6 && text.size() != 8) return false;
  v.numbers[3] = 1;
  for (std::size_t i = 0; i < text.size(); i += 2) {
    const int hi = hex_digit(text[i]), lo = hex_digit(text[i + 1]);
    if (hi < 0 || lo < 0) return false;
    v.numbers[i / 2] = static_cast<float>(hi * 16 + lo) / 255.0f;
  }
  return true;
}

int channel(double c) { return static_cast<int>(c * 255.0 + 0.5); }

}  // namespace

std::string_view to_string(ParamType type) {
  switch (type) {
    case ParamType::integer:
      return "integer";
    case ParamType::number:
      return "number";
    case ParamType::pair:
      return "pair";
    case ParamType::triple:
      return "triple";
    case ParamType::enumeration:
      return "enum";
    case ParamType::boolean:
      return "boolean";
    case ParamType::color:
      return "color";
  }
  return "?";
}

std::string_view to_string(Applies applies) {
  switch (applies) {
    case Applies::all:
      return "all";
    case Applies::inflate:
      return "inflate";
    case Applies::chip:
      return "chip";
  }
  return "?";
}

std::optional<ParamValue> parse_value(const ParamInfo& info, std::string_view text) {
  ParamValue v;
  switch (info.type) {
    case ParamType::integer:
      if (!text.empty() && text[0] == '-') {  // "-0" is 0, as it is for numbers; any other sign is out of range
        std::int64_t negative = 1;
        if (!parse_strict(text, negative) || negative != 0) return std::nullopt;
      } else if (!parse_strict(text, v.integer)) {
        return std::nullopt;
      }
      break;
    case ParamType::number:
      if (!numbers(text, 1, v.numbers)) return std::nullopt;
      break;
    case ParamType::pair:
      if (!numbers(text, 2, v.numbers)) return std::nullopt;
      break;
    case ParamType::triple:
      if (!numbers(text, 3, v.numbers)) return std::nullopt;
      break;
    case ParamType::enumeration: {
      bool found = false;
      for (std::size_t i = 0; i < info.values.size() && !found; ++i)
        if (info.values[i] == text) {
          v.index = static_cast<int>(i);
          found = true;
        }
      if (!found) return std::nullopt;
      break;
    }
    case ParamType::boolean:
      if (text != "true" && text != "false") return std::nullopt;
      v.index = text == "true";
      break;
    case ParamType::color:
      if (!colour(text, v)) return std::nullopt;
      break;
  }
  if (!in_range(info, v)) return std::nullopt;
  return v;
}

bool in_range(const ParamInfo& info, const ParamValue& v) {
  auto within = [&](double x) { return x >= info.lo && x <= info.hi; };  // false for NaN
  switch (info.type) {
    case ParamType::integer:
      return v.integer >= info.min && v.integer <= info.max;
    case ParamType::number:
      return within(v.numbers[0]);
    case ParamType::pair:
      return within(v.numbers[0]) && within(v.numbers[1]) && v.numbers[0] <= v.numbers[1];
    case ParamType::triple:
      return within(v.numbers[0]) && within(v.numbers[1]) && within(v.numbers[2]);
    case ParamType::enumeration:
      return v.index >= 0 && static_cast<std::size_t>(v.index) < info.values.size();
    case ParamType::boolean:
      return v.index == 0 || v.index == 1;
    case ParamType::color:
      for (double c : v.numbers)
        if (!(c >= 0 && c <= 1)) return false;
      return true;
  }
  return false;
}

std::string format_value(const ParamInfo& info, const ParamValue& v) {
  switch (info.type) {
    case ParamType::integer:
      return std::to_string(v.integer);
    case ParamType::number:
      return shortest(v.numbers[0]);
    case ParamType::pair:
      return shortest(v.numbers[0]) + "," + shortest(v.numbers[1]);
    case ParamType::triple:
      return shortest(v.numbers[0]) + "," + shortest(v.numbers[1]) + "," + shortest(v.numbers[2]);
    case ParamType::enumeration:
      return in_range(info, v) ? std::string(info.values[static_cast<std::size_t>(v.index)]) : std::string("?");
    case ParamType::boolean:
      return v.index ? "true" : "false";
    case ParamType::color: {
      const int channels = channel(v.numbers[3]) == 255 ? 3 : 4;
      bool zero = true;
      std::string hex;
      for (int i = 0; i < channels; ++i) {
        const int c = channel(v.numbers[i]);
        zero &= c == 0;
        hex += "0123456789abcdef"[(c >> 4) & 15];
        hex += "0123456789abcdef"[c & 15];
      }
      return zero && channels == 4 ? "transparent" : hex;
    }
  }
  return "?";
}

std::string range_text(const ParamInfo& info) {
  const std::string span = shortest(info.lo) + " … " + shortest(info.hi);
  switch (info.type) {
    case ParamType::integer:
      return std::to_string(info.min) + " … " +
             (info.bound.empty() ? std::to_string(info.max) : std::string(info.bound));
    case ParamType::number:
      return span;
    case ParamType::pair:
      return "lo,hi within " + span;
    case ParamType::triple:
      return "x,y,z each within " + span;
    case ParamType::enumeration: {
      std::string s;
      for (auto v : info.values) s += (s.empty() ? "" : "|") + std::string(v);
      return s;
    }
    case ParamType::boolean:
      return "true|false";
    case ParamType::color:
      return "rrggbb|rrggbbaa|transparent";
  }
  return "?";
}

std::string value_error(const ParamInfo& info, std::string_view got) {
  const char* what = "";
  switch (info.type) {
    case ParamType::integer:
      what = "an integer in ";
      break;
    case ParamType::number:
      what = "a number in ";
      break;
    case ParamType::pair:
      what = "two numbers with lo ≤ hi as ";
      break;
    case ParamType::triple:
      what = "three numbers as ";
      break;
    case ParamType::enumeration:
    case ParamType::boolean:
    case ParamType::color:
      what = "one of ";
      break;
  }
  std::string detail = std::string(info.name) + " must be " + what + range_text(info) + ", got '";
  detail += got.substr(0, 64);
  detail += got.size() > 64 ? "…'" : "'";
  return detail;
}

}  // namespace rock
