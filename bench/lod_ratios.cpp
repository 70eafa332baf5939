// The levels of detail of 100 seeds × both methods × four resolutions (inflation iterations 4–7,
// chipping subdivisions 2–4 of the eroded preset's polytope): for each level n, the distribution
// of its triangles over level 0's, times 2ⁿ (1 is exactly ½ⁿ), and whether any level repeated the
// one before. Exits 1 if a level is outside ½ⁿ ± 10 % or repeats, so the table is what it says.
//   build/bin/rock_lod_ratios [seeds]     (default 100)
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "rock/generate.hpp"
#include "rock/params.hpp"

namespace {

struct Case {
  std::string label;
  std::vector<rock::RawParam> raw;
};

}  // namespace

int main(int argc, char** argv) {
  const int seeds = argc > 1 ? std::max(1, std::atoi(argv[1])) : 100;
  std::vector<Case> cases;
  for (int it = 4; it <= 7; ++it)
    cases.push_back({"inflate iterations=" + std::to_string(it), {{"iterations", std::to_string(it)}}});
  for (int s = 2; s <= 4; ++s)
    cases.push_back({"chip preset=eroded subdivisions=" + std::to_string(s),
                     {{"preset", "eroded"}, {"subdivisions", std::to_string(s)}}});
  std::printf(
      "| rock (%d seeds) | level 0 triangles | LOD1 ×2: min / median / max | LOD2 ×4 | LOD3 ×8 | LOD4 ×16 | "
      "outside ±10 %% | repeated |\n| --- | --- | --- | --- | --- | --- | --- | --- |\n",
      seeds);
  int bad = 0;
  for (const Case& c : cases) {
    std::vector<double> share[rock::kMaxLod + 1];
    std::size_t outside = 0, repeated = 0, level0 = 0;
    for (int seed = 0; seed < seeds; ++seed) {
      std::vector<rock::RawParam> raw = c.raw;
      raw.emplace_back("seed", std::to_string(seed));
      const auto p = rock::parse_params(raw);
      if (!p) {
        std::fprintf(stderr, "%s: %s\n", c.label.c_str(), p.error().detail.c_str());
        return 2;
      }
      const auto chain = rock::rock_lods(rock::generate(p.value()), p.value(), rock::kMaxLod);
      const double full = static_cast<double>(chain[0].mesh.triangles.size());
      level0 = std::max(level0, chain[0].mesh.triangles.size());
      for (int n = 1; n <= rock::kMaxLod; ++n) {
        const double s = static_cast<double>(chain[n].mesh.triangles.size()) / full * (1 << n);
        share[n].push_back(s);
        outside += s < 0.9 || s > 1.1;
        repeated += chain[n].mesh.triangles.size() == chain[n - 1].mesh.triangles.size();
      }
    }
    std::printf("| %s | %zu |", c.label.c_str(), level0);
    for (int n = 1; n <= rock::kMaxLod; ++n) {
      std::sort(share[n].begin(), share[n].end());
      std::printf(" %.3f / %.3f / %.3f |", share[n].front(), share[n][share[n].size() / 2], share[n].back());
    }
    std::printf(" %zu | %zu |\n", outside, repeated);
    bad += static_cast<int>(outside + repeated);
  }
  return bad == 0 ? 0 : 1;
}
