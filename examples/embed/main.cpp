// embed — a rock from rockd's core inside another program, byte-identical to rockgen's.
//
//   embed seed=7 preset=boulder -o rock.glb      (the format follows the extension)
//   embed method=chip seed=3 format=obj -o -     ('-' is stdout)
//
// The whole API a game server needs: parse_params() checks every value against the schema,
// generate() makes the mesh, encode_rock() the file; canonical_key() names it for a cache.
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "rock/canonical_key.hpp"
#include "rock/export.hpp"
#include "rock/generate.hpp"
#include "rock/params.hpp"

int main(int argc, char** argv) {
  std::vector<rock::RawParam> raw;
  std::string output;
  bool has_format = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-o" && i + 1 < argc) {
      output = argv[++i];
      continue;
    }
    const auto eq = arg.find('=');
    if (eq == std::string::npos) {
      std::fprintf(stderr, "usage: embed name=value… -o FILE\n");
      return 2;
    }
    raw.emplace_back(arg.substr(0, eq), arg.substr(eq + 1));
    has_format |= raw.back().first == "format";
  }
  if (output.empty()) {
    std::fprintf(stderr, "usage: embed name=value… -o FILE\n");
    return 2;
  }
  const auto dot = output.rfind('.');
  if (!has_format && output != "-" && dot != std::string::npos) raw.emplace_back("format", output.substr(dot + 1));

  const auto params = rock::parse_params(raw);
  if (!params) {
    std::fprintf(stderr, "embed: %s\n", params.error().detail.c_str());
    return 2;
  }
  const std::string body = rock::encode_rock(rock::generate(params.value()), params.value());
  if (output == "-") {
    std::cout.write(body.data(), static_cast<std::streamsize>(body.size()));
  } else {
    std::ofstream(output, std::ios::binary).write(body.data(), static_cast<std::streamsize>(body.size()));
  }
  std::fprintf(stderr, "embed: %zu bytes, key %s\n", body.size(), rock::canonical_key(params.value()).hex().c_str());
  return 0;
}
