#include "rock/canonical_key.hpp"

#include <xxhash.h>

#include <charconv>

namespace rock {

std::string format_number(double value) {
  char buf[32];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, value);  // shortest round-trip
  return ec == std::errc() ? std::string(buf, end) : std::string("0");
}

// The rows in table order that can change the bytes: in the key, of the method in use, and
// with their condition (k under movement=edge, mix under normals=mix) met.
bool affects_bytes(const ParamField<Params>& f, const Params& p) {
  if (!f.in_key) return false;
  if (f.applies == Applies::inflate && p.method != Method::inflate) return false;
  if (f.applies == Applies::chip && p.method != Method::chip) return false;
  if (f.only_when.param.empty()) return true;
  const ParamField<Params>* c = find_field(param_fields(), f.only_when.param);
  return c && f.only_when.met_by(format_value(*c, c->get(p)));
}

std::vector<std::pair<std::string, std::string>> canonical_fields(const Params& p) {
  std::vector<std::pair<std::string, std::string>> out;
  out.reserve(param_fields().size());
  for (const auto& f : param_fields())
    if (affects_bytes(f, p)) out.emplace_back(f.name, format_value(f, f.get(p)));
  return out;
}

CanonicalKey canonical_key(const Params& p) {
  CanonicalKey key;
  key.text = "rock/" + std::to_string(kGeneratorVersion) + "?";
  bool first = true;
  for (const auto& [name, value] : canonical_fields(p)) {
    if (!first) key.text += '&';
    first = false;
    key.text += name;
    key.text += '=';
    key.text += value;
  }
  key.hash = hash_text(key.text);
  return key;
}

std::uint64_t hash_text(std::string_view text) { return XXH3_64bits(text.data(), text.size()); }

std::string hex16(std::uint64_t value) {
  std::string out(16, '0');
  for (int i = 15; i >= 0; --i, value >>= 4) out[static_cast<std::size_t>(i)] = "0123456789abcdef"[value & 15];
  return out;
}

std::string CanonicalKey::hex() const { return hex16(hash); }

}  // namespace rock
