// Wavefront OBJ: `v`, `vn` and `f v//vn` lines (1-based). Numbers are written with six decimals
// (a micrometre for positions in metres) by integer arithmetic into one preallocated buffer:
// shortest round-trip float formatting cost about 50 ns a number, nine tenths of the encoder.
#include <charconv>
#include <cmath>
#include <cstring>

#include "rock/export.hpp"

namespace rock {
namespace {

// Writes v with exactly six decimals ("-0.012345"); returns the end. llround of a double product
// is exact IEEE arithmetic, so the text is the same everywhere.
char* put_fixed6(char* out, float v) {
  long long micro = std::llround(static_cast<double>(v) * 1e6);
  if (micro < 0) {
    *out++ = '-';
    micro = -micro;
  }
  const long long whole = micro / 1000000, frac = micro % 1000000;
  out = std::to_chars(out, out + 24, whole).ptr;
  *out++ = '.';
  for (long long d = 100000; d > 0; d /= 10) *out++ = static_cast<char>('0' + frac / d % 10);
  return out;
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
  std::string out(worst, '\0');
  char* p = put_text(out.data(), header);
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
      *p++ = ' ';
      p = std::to_chars(p, p + 10, vb.indices[i + c] + 1u).ptr;
      p = put_text(p, "//");
      p = std::to_chars(p, p + 10, vb.indices[i + c] + 1u).ptr;
    }
    *p++ = '\n';
  }
  out.resize(static_cast<std::size_t>(p - out.data()));
  out.shrink_to_fit();  // the buffer was sized for the longest numbers; callers keep bodies
  return out;
}

}  // namespace rock
