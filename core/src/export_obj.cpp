// Wavefront OBJ: `v`, `vn` and `f v//vn` lines (1-based), numbers in shortest round-trip form.
#include <charconv>

#include "rock/export.hpp"

namespace rock {
namespace {
void append_float(std::string& out, float v) {
  char buf[24];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, end);
}
void append_uint(std::string& out, std::uint64_t v) {
  char buf[24];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, end);
}
}  // namespace

std::string encode_obj(const VertexBuffer& vb, const ExportInfo& info) {
  std::string out;
  out.reserve(vb.positions.size() * 22 + vb.indices.size() * 12 + 512);
  out += "# rockd ";
  out += kRockdVersion;
  out += " — procedural rock (Söderlund 2015; the method is in the params below)\n# key: ";
  out += info.key.hex();
  out += "\n# params: ";
  out += info.key.text;
  out += "\no rock-";
  out += info.key.hex();
  out += '\n';
  for (const char* tag : {"v ", "vn "}) {
    const std::vector<float>& data = tag[1] == ' ' ? vb.positions : vb.normals;
    for (std::size_t i = 0; i < data.size(); i += 3) {
      out += tag;
      append_float(out, data[i]);
      out += ' ';
      append_float(out, data[i + 1]);
      out += ' ';
      append_float(out, data[i + 2]);
      out += '\n';
    }
  }
  for (std::size_t i = 0; i < vb.indices.size(); i += 3) {
    out += 'f';
    for (int c = 0; c < 3; ++c) {
      out += ' ';
      append_uint(out, vb.indices[i + c] + std::uint64_t{1});
      out += "//";
      append_uint(out, vb.indices[i + c] + std::uint64_t{1});
    }
    out += '\n';
  }
  return out;
}

}  // namespace rock
