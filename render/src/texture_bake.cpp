#include "rock/render/texture_bake.hpp"

#include <chrono>
#include <future>

#include "rock/occlusion.hpp"
#include "rock/render/png.hpp"

namespace rock::render {

BakeParams bake_params(const Params& rock) {
  BakeParams p;
  p.size = texture_pixels(rock.textures);
  p.material = rock.material;
  p.seed = rock.seed;
  p.relief = rock.relief;
  p.hurst = rock.hurst;
  p.weathering = rock.weathering;
  p.rock_size = rock.size;
  return p;
}

void dilate(std::vector<Image*> maps, const std::vector<std::uint8_t>& covered, int size) {
  const std::size_t n = static_cast<std::size_t>(size) * size;
  std::vector<std::uint32_t> queue;
  queue.reserve(n);
  std::vector<std::uint8_t> filled(covered.begin(), covered.end());
  for (std::uint32_t i = 0; i < n; ++i)
    if (filled[i]) queue.push_back(i);
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const std::uint32_t i = queue[head];
    const std::uint32_t x = i % static_cast<std::uint32_t>(size), y = i / static_cast<std::uint32_t>(size);
    const std::uint32_t last = static_cast<std::uint32_t>(size) - 1;
    const std::uint32_t next[4] = {x > 0 ? i - 1 : i, x < last ? i + 1 : i, y > 0 ? i - size : i,
                                   y < last ? i + size : i};
    for (std::uint32_t j : next) {
      if (filled[j]) continue;
      filled[j] = 1;
      for (Image* m : maps)
        for (int c = 0; c < 4; ++c) m->rgba[4 * j + c] = m->rgba[4 * i + c];
      queue.push_back(j);
    }
  }
}

TextureMaps encode_maps(const BakedMaps& maps, BakeTiming* timing) {
  const auto start = std::chrono::steady_clock::now();
  TextureMaps out;
  out.size = maps.base_color.width;
  // Three independent files: the base colour on a second thread meanwhile, the same bytes.
  auto base_color = std::async(std::launch::async, [&] { return encode_png(maps.base_color); });
  out.normal = encode_png(maps.normal);
  out.orm = encode_png(maps.orm);
  out.base_color = base_color.get();
  if (timing)
    timing->encode_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return out;
}

std::optional<TextureMaps> RendererBaker::bake(const Mesh& mesh, std::shared_ptr<const VertexBuffer> vb,
                                               const UvAtlas& atlas, const Params& rock,
                                               std::shared_ptr<const TexelNormals> detail) {
  params = bake_params(rock);
  params.detail = std::move(detail);
  timing = {};
  const BakedMaps baked = renderer_.bake(mesh, *vb, vertex_occlusion(mesh), params, &timing, &error);
  if (!error.empty()) return std::nullopt;
  if (measure_atlas_) {
    charts = atlas.charts.size();
    utilisation = atlas_stats(mesh, atlas).utilisation;
  }
  return encode_maps(baked, &timing);
}

}  // namespace rock::render
