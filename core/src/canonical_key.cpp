#include "rock/canonical_key.hpp"

#include <xxhash.h>

#include <charconv>

namespace rock {

std::string format_number(double value) {
  char buf[32];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, value);  // shortest round-trip
  return ec == std::errc() ? std::string(buf, end) : std::string("0");
}

std::vector<std::pair<std::string, std::string>> canonical_fields(const Params& p) {
  auto interval = [](Interval v) { return format_number(v.lo) + "," + format_number(v.hi); };
  std::vector<std::pair<std::string, std::string>> f;
  f.reserve(18);
  f.emplace_back("method", to_string(p.method));
  // Only the parameters of the method in use: the others cannot change the bytes.
  if (p.method == Method::inflate) {
    f.emplace_back("base", to_string(p.base));
    f.emplace_back("iterations", std::to_string(p.iterations));
    f.emplace_back("phase1", std::to_string(p.phase1));
    f.emplace_back("movement", to_string(p.movement));
    if (p.movement == Movement::edge) f.emplace_back("k", format_number(p.k));
    f.emplace_back("smoothing", p.smoothing ? "true" : "false");
    f.emplace_back("growth", interval(p.growth));
    f.emplace_back("squash_y", interval(p.squash_y));
    f.emplace_back("squash_z", interval(p.squash_z));
  } else {
    f.emplace_back("box", format_number(p.box.x) + "," + format_number(p.box.y) + "," + format_number(p.box.z));
    f.emplace_back("unit", format_number(p.unit));
    f.emplace_back("jitter", format_number(p.jitter));
    f.emplace_back("chips", std::to_string(p.chips));
    f.emplace_back("rounds", std::to_string(p.rounds));
    f.emplace_back("chip_depth", format_number(p.chip_depth));
    f.emplace_back("chip_variation", format_number(p.chip_variation));
    f.emplace_back("tessellation", to_string(p.tessellation));
  }
  f.emplace_back("roughness", format_number(p.roughness));
  f.emplace_back("size", format_number(p.size));
  f.emplace_back("normals", to_string(p.normals));
  if (p.normals == Normals::mix) f.emplace_back("mix", format_number(p.mix));
  f.emplace_back("material", to_string(p.material));
  f.emplace_back("seed", std::to_string(p.seed));
  return f;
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
