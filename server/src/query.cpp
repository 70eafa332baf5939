#include "rockd/query.hpp"

namespace rockd {
namespace {

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// Percent-decoding (RFC 3986) with '+' as a space, as browsers encode forms. False on a bad
// escape or a decoded control character.
bool decode(std::string_view in, std::string& out) {
  out.clear();
  for (std::size_t i = 0; i < in.size(); ++i) {
    char c = in[i];
    if (c == '%') {
      if (i + 2 >= in.size()) return false;
      const int hi = hex_value(in[i + 1]), lo = hex_value(in[i + 2]);
      if (hi < 0 || lo < 0) return false;
      c = static_cast<char>(hi * 16 + lo);
      i += 2;
    } else if (c == '+') {
      c = ' ';
    }
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) return false;
    out += c;
  }
  return true;
}

}  // namespace

rock::Expected<std::vector<rock::RawParam>> parse_query(std::string_view target) {
  std::vector<rock::RawParam> out;
  const auto q = target.find('?');
  if (q == std::string_view::npos) return out;
  std::string_view rest = target.substr(q + 1);
  if (const auto hash = rest.find('#'); hash != std::string_view::npos) rest = rest.substr(0, hash);
  while (!rest.empty()) {
    const auto amp = rest.find('&');
    const std::string_view item = rest.substr(0, amp);
    rest = amp == std::string_view::npos ? std::string_view{} : rest.substr(amp + 1);
    if (item.empty()) continue;
    const auto eq = item.find('=');
    std::string name, value;
    if (!decode(item.substr(0, eq), name))
      return rock::ParamError{"query", "malformed percent-encoding in a parameter name"};
    if (name.empty())
      return rock::ParamError{
          "query", "a query parameter has no name ('=" +
                       std::string(item.substr(eq == std::string_view::npos ? 0 : eq + 1)).substr(0, 64) + "')"};
    if (name.size() > 64) name.resize(64);
    if (eq == std::string_view::npos) return rock::ParamError{name, name + " needs a value (name=value)"};
    if (!decode(item.substr(eq + 1), value))
      return rock::ParamError{name, name + " has malformed percent-encoding or a control character"};
    out.emplace_back(std::move(name), std::move(value));
  }
  return out;
}

}  // namespace rockd
