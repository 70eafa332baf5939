// Wavefront OBJ: `v`, `vn` and `f v//vn` lines (1-based). Numbers are written with six decimals
// (a micrometre for positions in metres) by integer arithmetic into one preallocated buffer:
// shortest round-trip float formatting cost about 50 ns a number, nine tenths of the encoder.
#include <array>
#include <charconv>
#include <cstring>
#include <memory>

#include "rock/export.hpp"
#include "rock/vertex_buffer.hpp"

namespace rock {
namespace {

// "00" … "99": two digits at a time.
constexpr auto kPairs = [] {
  std::array<char, 200> pairs{};
  for (int i = 0; i < 100; ++i) {
    pairs[static_cast<std::size_t>(2 * i)] = static_cast<char>('0' + i / 10);
    pairs[static_cast<std::size_t>(2 * i + 1)] = static_cast<char>('0' + i % 10);
  }
  return pairs;
}();

char* put_pair(char* out, long long two_digits) {
  std::memcpy(out, kPairs.data() + 2 * two_digits, 2);
  return out + 2;
}

// Writes v with exactly six decimals ("-0.012345"); returns the end. The rounding is
// llround's (half away from zero), done inline: s - trunc(s) is exact for |s| < 2^52, so the
// text is the same as llround's everywhere, without the libm call.
char* put_fixed6(char* out, float v) {
  const double scaled = static_cast<double>(v) * 1e6;
  long long micro = static_cast<long long>(scaled);  // toward zero
  const double rest = scaled - static_cast<double>(micro);
  if (rest >= 0.5)
    ++micro;
  else if (rest <= -0.5)
    --micro;
  if (micro < 0) {
    *out++ = '-';
    micro = -micro;
  }
  const long long whole = micro / 1000000, frac = micro % 1000000;
  out = whole < 10 ? (*out = static_cast<char>('0' + whole), out + 1) : std::to_chars(out, out + 24, whole).ptr;
  *out++ = '.';
  out = put_pair(out, frac / 10000);
  out = put_pair(out, frac / 100 % 100);
  return put_pair(out, frac % 100);
}

char* put_text(char* out, std::string_view text) {
  std::memcpy(out, text.data(), text.size());
  return out + text.size();
}

}  // namespace

std::string encode_obj(const VertexBuffer& vb, const ExportInfo& info) {
  const std::string header =
      "# rockd " + std::string(kRockdVersion) +
      " — procedural rock (Söderlund 2015; the method is in the params below)\n# key: " + info.key.hex() +
      "\n# params: " + info.key.text + "\no rock-" + info.key.hex() + "\n";
  // The most a line can take: "vn " + 3 × (sign, 20 digits, point, 6 decimals, space) and
  // "f" + 3 × (space, two 10-digit indices and "//").
  const std::size_t worst = header.size() + 2 * vb.vertex_count() * (3 + 3 * 29) + vb.indices.size() / 3 * (1 + 3 * 23);
  // Written into an uninitialised buffer (zero-filling the worst case cost more than the
  // copy of the real bytes into the string at the end).
  const std::unique_ptr<char[]> buffer(new char[worst]);
  char* p = put_text(buffer.get(), header);
  for (const std::vector<float>* data : {&vb.positions, &vb.normals}) {
    const std::string_view tag = data == &vb.positions ? "v " : "vn ";
    for (std::size_t i = 0; i < data->size(); i += 3) {
      p = put_text(p, tag);
      p = put_fixed6(p, (*data)[i]);
      *p++ = ' ';
      p = put_fixed6(p, (*data)[i + 1]);
      *p++ = ' ';
      p = put_fixed6(p, (*data)[i + 2]);
      *p++ = '\n';
    }
  }
  for (std::size_t i = 0; i < vb.indices.size(); i += 3) {
    *p++ = 'f';
    for (int c = 0; c < 3; ++c) {
      // "v//vn" with the same index twice: its digits once, then copied.
      char digits[10];
      const std::size_t n =
          static_cast<std::size_t>(std::to_chars(digits, digits + 10, vb.indices[i + c] + 1u).ptr - digits);
      *p++ = ' ';
      p = static_cast<char*>(std::memcpy(p, digits, n)) + n;
      p = put_text(p, "//");
      p = static_cast<char*>(std::memcpy(p, digits, n)) + n;
    }
    *p++ = '\n';
  }
  return std::string(buffer.get(), static_cast<std::size_t>(p - buffer.get()));
}

}  // namespace rock
