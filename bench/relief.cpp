// rock_relief — relief at 1, 2, 4, 8 and 16 % of the rock's extent and the Hurst exponent
// between them (rock/relief.hpp), for every preset at its finest common resolution
// (iterations=7, or unit=0.02 subdivisions=2 for method=chip: about as many triangles), or for the rock the arguments
// name (name=value …). A markdown table on stdout; bench/RESULTS.md records it.
#include "rock/relief.hpp"

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "rock/generate.hpp"
#include "rock/params.hpp"

namespace {

constexpr double kScales[] = {0.01, 0.02, 0.04, 0.08, 0.16};

int row(const std::string& label, const std::vector<rock::RawParam>& raw) {
  const auto parsed = rock::parse_params(raw);
  if (!parsed) {
    std::fprintf(stderr, "rock_relief: %s: %s\n", parsed.error().param.c_str(), parsed.error().detail.c_str());
    return 1;
  }
  const rock::Mesh mesh = rock::generate(parsed.value());
  const std::vector<double> r = rock::relief_at(mesh, kScales);
  std::printf("| %s | %zu |", label.c_str(), mesh.triangles.size());
  for (double x : r) std::printf(" %.3f |", 100 * x);
  for (std::size_t i = 0; i + 1 < r.size(); ++i) std::printf(" %.2f |", std::log2(r[i + 1] / r[i]));
  std::printf("\n");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::printf("| rock | triangles | 1 %% | 2 %% | 4 %% | 8 %% | 16 %% | H 1–2 | H 2–4 | H 4–8 | H 8–16 |\n");
  std::printf("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
  if (argc > 1) {
    std::vector<rock::RawParam> raw;
    std::string label;
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      const auto eq = a.find('=');
      if (eq == std::string::npos) {
        std::fprintf(stderr, "usage: rock_relief [name=value …]\n");
        return 2;
      }
      raw.emplace_back(a.substr(0, eq), a.substr(eq + 1));
      label += (label.empty() ? "" : " ") + a;
    }
    return row(label, raw);
  }
  int failed = 0;
  for (const rock::Preset& preset : rock::presets()) {
    std::vector<rock::RawParam> raw{{"preset", std::string(preset.name)}};
    bool chip = false;
    for (const auto& [name, value] : rock::preset_settings(preset)) chip |= name == "method" && value == "chip";
    if (chip) {
      raw.emplace_back("unit", "0.02");
      raw.emplace_back("subdivisions", "2");
    } else {
      raw.emplace_back("iterations", "7");
    }
    failed += row(std::string(preset.name), raw);
  }
  return failed == 0 ? 0 : 1;
}
