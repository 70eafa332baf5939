// rock_bench: generation and export speed (Google Benchmark). Not a test: run it by hand,
//   build/bin/rock_bench --benchmark_min_time=0.2
// Every case reports ns per output triangle and its time as a ratio to memcpy of the same number
// of output bytes, measured in the same run, since the machines here are shared and noisy.
#include <benchmark/benchmark.h>
#include <meshoptimizer.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <vector>

#include "allocator_tuning.hpp"
#include "rock/collider.hpp"
#include "rock/export.hpp"
#include "rock/generate.hpp"
#include "rock/lod.hpp"
#include "rock/normal_transfer.hpp"
#include "rock/occlusion.hpp"
#include "rock/octave_noise.hpp"
#include "rock/ray_batches.hpp"
#include "rock/render/gl_context.hpp"
#include "rock/render/mesh_renderer.hpp"
#include "rock/render/png.hpp"
#include "rock/render/texture_bake.hpp"
#include "rock/uv_atlas.hpp"
#include "rock/vertex_buffer.hpp"

namespace {

rock::Params icosa(int iterations) {
  rock::Params p;
  p.iterations = p.phase1 = iterations;
  p.seed = 42;
  return p;
}

// Best-of-N seconds to memcpy `bytes` (the floor any producer of those bytes can reach).
double memcpy_seconds(std::size_t bytes) {
  std::vector<char> src(bytes, 1), dst(bytes);
  double best = 1e9;
  for (int rep = 0; rep < 50; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    std::memcpy(dst.data(), src.data(), bytes);
    benchmark::DoNotOptimize(dst.data());
    benchmark::ClobberMemory();
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return best;
}

using Clock = std::chrono::steady_clock;

// `start` is when the timed loop began; its wall time per iteration is compared with memcpy.
void report(benchmark::State& state, Clock::time_point start, std::size_t triangles, std::size_t output_bytes) {
  const double per_iteration =
      std::chrono::duration<double>(Clock::now() - start).count() / static_cast<double>(state.iterations());
  const double floor = memcpy_seconds(output_bytes);
  state.counters["x_memcpy"] = per_iteration / floor;
  state.counters["triangles"] = static_cast<double>(triangles);
  state.counters["ns_per_tri"] =
      benchmark::Counter(static_cast<double>(triangles) * 1e-9,
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["out_bytes"] = static_cast<double>(output_bytes);
  state.counters["memcpy_us"] = floor * 1e6;
}

// Generation + vertex normals: what a cache miss costs before encoding.
void BM_GenerateWithNormals(benchmark::State& state) {
  const rock::Params p = icosa(static_cast<int>(state.range(0)));
  std::size_t tris = 0;
  const std::size_t bytes = rock::encode_rock(rock::generate(p), p).size();
  const auto start = Clock::now();
  for (auto _ : state) {
    rock::Mesh mesh = rock::generate(p);
    auto normals = rock::vertex_normals(mesh);
    benchmark::DoNotOptimize(normals.data());
    tris = mesh.triangles.size();
  }
  report(state, start, tris, bytes);
}
BENCHMARK(BM_GenerateWithNormals)->DenseRange(3, 7)->Unit(benchmark::kMicrosecond);

// The float vertex buffer of a finished mesh: vertex normals and the double → float conversion.
void BM_VertexBuffer(benchmark::State& state) {
  const rock::Params p = icosa(static_cast<int>(state.range(0)));
  const rock::Mesh mesh = rock::generate(p);
  const std::size_t bytes = rock::encode_rock(mesh, p).size();
  const auto start = Clock::now();
  for (auto _ : state) {
    const rock::VertexBuffer vb = rock::make_vertex_buffer(mesh, p.normals, p.mix);
    benchmark::DoNotOptimize(vb.positions.data());
  }
  report(state, start, mesh.triangles.size(), bytes);
}
BENCHMARK(BM_VertexBuffer)->DenseRange(3, 7)->Unit(benchmark::kMicrosecond);

// The vertex cache order of the exported buffer: ACMR (vertex shader runs per triangle; 3 is none
// reused, 0.5 the limit for large meshes) of the generator's own triangle order, of the exported
// buffer (meshopt_optimizeVertexCacheFifo) and, for comparison, of meshopt_optimizeVertexCache
// (Forsyth-style scoring) on the same triangles, under the cache models meshoptimizer's analyser
// has: a 16-entry FIFO, AMD GCN (14 entries, 64-wide waves, 128-primitive groups), NVIDIA
// (32/32/32) and Intel (128-entry FIFO). Smooth normals (shared vertices); the time is that of
// make_vertex_buffer, optimisation included, and forsyth_ms that of the alternative alone.
void BM_VertexCacheOrder(benchmark::State& state) {
  rock::Params p = icosa(static_cast<int>(state.range(0)));
  if (state.range(1)) {
    p.method = rock::Method::chip;
    p.unit = 0.03;
  }
  const rock::Mesh mesh = rock::generate(p);
  const rock::CreasedVertices split = rock::split_at_creases(mesh);
  const std::vector<std::uint32_t>& original = split.corner_vertex;
  const std::size_t n = split.source.size();
  rock::VertexBuffer vb;
  for (auto _ : state) {
    vb = rock::make_vertex_buffer(mesh, rock::Normals::smooth, 0);
    benchmark::DoNotOptimize(vb.indices.data());
  }
  if (vb.vertex_count() != n) state.SkipWithError("the optimised buffer lost or gained vertices");
  // compress=meshopt's order (GpuOrder::compact): what its denser packing costs the cache.
  const rock::VertexBuffer compact =
      rock::make_vertex_buffer(mesh, rock::Normals::smooth, 0, nullptr, rock::GpuOrder::compact);
  std::vector<std::uint32_t> forsyth(original.size());
  const auto t = Clock::now();
  meshopt_optimizeVertexCache(forsyth.data(), original.data(), original.size(), n);
  state.counters["forsyth_ms"] = std::chrono::duration<double, std::milli>(Clock::now() - t).count();
  struct Model {
    const char* name;
    unsigned cache, warp, group;
  };
  for (const Model m : {Model{"fifo16", 16, 0, 0}, {"amd", 14, 64, 128}, {"nv", 32, 32, 32}, {"intel", 128, 0, 0}}) {
    auto acmr = [&](const std::vector<std::uint32_t>& indices) {
      return meshopt_analyzeVertexCache(indices.data(), indices.size(), n, m.cache, m.warp, m.group).acmr;
    };
    const std::string name = m.name;
    if (name == "fifo16") state.counters["acmr_before"] = acmr(original);
    state.counters["acmr_" + name] = acmr(vb.indices);
    state.counters["forsyth_" + name] = acmr(forsyth);
    state.counters["compact_" + name] = acmr(compact.indices);
  }
  state.SetLabel(state.range(1) ? "chip" : "inflate");
  state.counters["triangles"] = static_cast<double>(mesh.triangles.size());
}
BENCHMARK(BM_VertexCacheOrder)->Args({5, 0})->Args({7, 0})->Args({5, 1})->Unit(benchmark::kMicrosecond);

double p50(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

// Runs `work`, appends its wall time in ms to `into`, and hands back what it made.
template <class Work>
auto timed(std::vector<double>& into, Work&& work) {
  const auto t = Clock::now();
  auto made = work();
  into.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t).count());
  return made;
}

// What a game asks for beside the mesh, at icosa iterations range(0): the whole LOD chain (levels
// 1 … 4: coarser_levels, level 0 not copied), the convex hull reduced to 64 vertices, and the rigid body, each as a
// ratio to generating level 0 in the same run.
void BM_GameReady(benchmark::State& state) {
  const rock::Params p = icosa(static_cast<int>(state.range(0)));
  std::vector<double> gen, lods, hull, body;
  std::size_t lod4 = 0;
  for (auto _ : state) {
    const rock::Mesh mesh = timed(gen, [&] { return rock::generate(p); });
    lod4 = timed(lods, [&] { return rock::coarser_levels(mesh, p, rock::kMaxLod); }).back().mesh.triangles.size();
    benchmark::DoNotOptimize(
        timed(hull, [&] { return rock::make_collider(mesh, rock::ColliderKind::hull, 64); }).volume);
    benchmark::DoNotOptimize(timed(body, [&] { return rock::rigid_body(mesh, 2700); }).mass);
  }
  state.counters["generate_ms"] = p50(gen);
  state.counters["lod_chain_ms"] = p50(lods);
  state.counters["hull64_ms"] = p50(hull);
  state.counters["physics_ms"] = p50(body);
  state.counters["x_lods"] = p50(lods) / p50(gen);
  state.counters["lod4_triangles"] = static_cast<double>(lod4);
}
BENCHMARK(BM_GameReady)->Arg(4)->Arg(5)->Arg(7)->Iterations(7)->Unit(benchmark::kMillisecond);

// A chipped rock's chain from its hierarchy (subdivisions range(0)) beside a bare
// meshopt_simplify chain of the same mesh (each level from the one before at ½ of its triangles,
// no checks, no retries, no creases: the floor of any simplifier chain), p50 of 7.
void BM_ChipChain(benchmark::State& state) {
  const std::vector<rock::RawParam> raw{
      {"preset", "eroded"}, {"seed", "3"}, {"subdivisions", std::to_string(state.range(0))}};
  const rock::Params p = rock::parse_params(raw).value();
  const rock::Mesh mesh = rock::generate(p);
  std::vector<double> hierarchy, simplify;
  std::size_t bare_last = 0, ours_last = 0;
  for (auto _ : state) {
    ours_last =
        timed(hierarchy, [&] { return rock::coarser_levels(mesh, p, rock::kMaxLod); }).back().mesh.triangles.size();
    bare_last = timed(simplify, [&] {
      std::vector<float> xyz;
      for (const rock::Vec3& v : mesh.positions) xyz.insert(xyz.end(), {float(v.x), float(v.y), float(v.z)});
      std::vector<unsigned> level;
      for (const rock::Triangle& t : mesh.triangles) level.insert(level.end(), t.begin(), t.end());
      for (int n = 1; n <= rock::kMaxLod; ++n) {
        std::vector<unsigned> next(level.size());
        next.resize(meshopt_simplify(next.data(), level.data(), level.size(), xyz.data(), mesh.positions.size(),
                                     3 * sizeof(float), level.size() / 6 * 3, 1e-2f, 0, nullptr));
        level = std::move(next);
      }
      return level.size() / 3;
    });
  }
  if (bare_last == 0 || ours_last == 0) state.SkipWithError("a chain made no level 4");
  state.counters["triangles"] = static_cast<double>(mesh.triangles.size());
  state.counters["hierarchy_ms"] = p50(hierarchy);
  state.counters["meshopt_ms"] = p50(simplify);
  state.counters["x_meshopt"] = p50(hierarchy) / p50(simplify);
  state.counters["lod4_ours"] = static_cast<double>(ours_last);
  state.counters["lod4_meshopt"] = static_cast<double>(bare_last);
}
BENCHMARK(BM_ChipChain)->Arg(2)->Arg(3)->Iterations(7)->Unit(benchmark::kMillisecond);

// The detail stage's cost (rock/detail.hpp): generation + vertex normals of an icosa rock at
// iterations range(0) without detail, with a boulder's (relief, weathering) and with a talus's
// (facets, cracks, relief), p50 of each in the same run; x_* is each against the plain rock.
void BM_DetailStage(benchmark::State& state) {
  const rock::Params plain = icosa(static_cast<int>(state.range(0)));
  rock::Params boulder = plain, talus = plain;
  boulder.relief = 0.02;
  boulder.weathering = 0.2;
  talus.relief = 0.012;
  talus.hurst = 0.75;
  talus.facets = 0.85;
  talus.cracks = 0.4;
  std::vector<double> t_plain, t_boulder, t_talus;
  const auto with_normals = [](const rock::Params& p) {
    rock::Mesh mesh = rock::generate(p);
    benchmark::DoNotOptimize(rock::vertex_normals(mesh).data());
    return mesh;
  };
  for (auto _ : state) {
    timed(t_plain, [&] { return with_normals(plain); });
    timed(t_boulder, [&] { return with_normals(boulder); });
    timed(t_talus, [&] { return with_normals(talus); });
  }
  state.counters["plain_ms"] = p50(t_plain);
  state.counters["boulder_ms"] = p50(t_boulder);
  state.counters["talus_ms"] = p50(t_talus);
  state.counters["x_boulder"] = p50(t_boulder) / p50(t_plain);
  state.counters["x_talus"] = p50(t_talus) / p50(t_plain);
}
BENCHMARK(BM_DetailStage)->Arg(4)->Arg(5)->Arg(7)->Iterations(7)->Unit(benchmark::kMillisecond);

// The detail stage's cost in each rough preset as it is served (its own iterations or
// subdivisions, seed 3): generation + vertex normals with the preset's detail against the same
// preset with the stage off (relief, facets, cracks, bedding, weathering and conchoidal 0), p50
// of each in the same run.
void BM_DetailStagePresets(benchmark::State& state) {
  const char* names[] = {"boulder", "chunky", "lumpy", "menhir", "block", "slab", "shard", "eroded", "talus"};
  const char* name = names[state.range(0)];
  const rock::Params with = rock::parse_params(std::vector<rock::RawParam>{{"preset", name}, {"seed", "3"}}).value();
  rock::Params bare = with;
  bare.relief = bare.facets = bare.cracks = bare.bedding = bare.weathering = bare.conchoidal = 0;
  if (!rock::has_detail(with) || rock::has_detail(bare))
    state.SkipWithError("the preset's detail is not what it names");
  std::vector<double> t_bare, t_with;
  std::size_t triangles = 0;
  for (auto _ : state) {
    timed(t_bare, [&] { return rock::vertex_normals(rock::generate(bare)); });
    triangles = timed(t_with, [&] {
                  const rock::Mesh mesh = rock::generate(with);
                  benchmark::DoNotOptimize(rock::vertex_normals(mesh).data());
                  return mesh;
                }).triangles.size();
  }
  state.counters["bare_ms"] = p50(t_bare);
  state.counters["with_ms"] = p50(t_with);
  state.counters["x_detail"] = p50(t_with) / p50(t_bare);
  state.counters["triangles"] = static_cast<double>(triangles);
  state.SetLabel(name);
}
BENCHMARK(BM_DetailStagePresets)->DenseRange(0, 8)->Iterations(15)->Unit(benchmark::kMillisecond);

// The detail stage's batches at each width (rock/simd.hpp; range(0): 0 the widest this CPU has,
// 1 AVX2, 2 SSE4.1, 3 SSE2) over the 163,842 vertices of an iterations-7 rock: seven octaves of
// the relief's noise, and the rays' fields (radius, the gap among 24 sites, the cut of 24 planes,
// each taking a cap off the rock); p50 of 7. Each width must give the widest one's bits, or this
// reports an error instead of a time.
void BM_DetailBatches(benchmark::State& state) {
  const rock::Simd widths[] = {rock::Simd::best, rock::Simd::avx2, rock::Simd::sse41, rock::Simd::sse2};
  const rock::Simd simd = widths[state.range(0)];
  const std::vector<rock::Vec3> points = rock::generate(icosa(7)).positions;
  std::vector<rock::NoiseOctave> octaves;
  for (int o = 0; o < 7; ++o) {
    rock::NoiseOctave q{};
    for (int i = 0; i < 3; ++i) q.m[i][i] = static_cast<float>(4 << o);
    q.amplitude = 1.0f / static_cast<float>(1 << o);
    octaves.push_back(q);
  }
  const rock::OctaveNoise noise(1, octaves);
  std::vector<rock::Vec3> sites;
  std::vector<rock::Plane> planes;
  for (int i = 0; i < 24; ++i) {
    const double a = 0.7 * i, b = 1.3 * i + 0.5;  // spread over the sphere; any directions do
    const rock::Vec3 n = rock::normalize({a - 8, b - 15.5, 3.0 - 0.25 * i});
    sites.push_back(n);
    double support = 0;
    for (const rock::Vec3& p : points) support = std::max(support, rock::dot(p, n));
    planes.push_back({n, 0.85 * support});
  }
  std::vector<double> noise_ms, rays_ms;
  for (auto _ : state)
    for (int i = 0; i < 7; ++i) {
      const std::vector<float> sums = timed(noise_ms, [&] { return noise.sum(points, simd); });
      const rock::RayFields rays = timed(rays_ms, [&] { return rock::ray_fields(points, sites, planes, simd); });
      const rock::RayFields widest = rock::ray_fields(points, sites, planes);
      if (sums != noise.sum(points) || rays.radius != widest.radius || rays.site_gap != widest.site_gap ||
          rays.facet_cut != widest.facet_cut)
        state.SkipWithError("a width gave other bits than the widest");
    }
  const double evaluations = 7.0 * static_cast<double>(points.size());
  state.counters["noise_ms"] = p50(noise_ms);
  state.counters["noise_ns_per_eval"] = p50(noise_ms) * 1e6 / evaluations;
  state.counters["rays_ms"] = p50(rays_ms);
  const char* names[] = {"widest", "avx2", "sse4.1", "sse2"};
  state.SetLabel(names[state.range(0)]);
}
BENCHMARK(BM_DetailBatches)->DenseRange(0, 3)->Iterations(1)->Unit(benchmark::kMillisecond);

// The checks every level of detail passes, on level 1 of an icosa rock at iterations range(0)
// (10,240 triangles at 5): what each simplified candidate costs beside meshopt_simplify itself.
void BM_LodChecks(benchmark::State& state) {
  const rock::Params p = icosa(static_cast<int>(state.range(0)));
  const rock::Mesh level1 = rock::rock_lods(rock::generate(p), p, 1).back().mesh;
  std::vector<double> manifold, intersections;
  for (auto _ : state) {
    benchmark::DoNotOptimize(timed(manifold, [&] { return rock::check_closed_manifold(level1); }));
    benchmark::DoNotOptimize(timed(intersections, [&] { return rock::check_no_self_intersections(level1); }));
  }
  state.counters["manifold_ms"] = p50(manifold);
  state.counters["intersections_ms"] = p50(intersections);
  state.counters["intersections_best_ms"] = *std::min_element(intersections.begin(), intersections.end());
  state.counters["triangles"] = static_cast<double>(level1.triangles.size());
}
BENCHMARK(BM_LodChecks)->Arg(5)->Iterations(100)->Unit(benchmark::kMillisecond);

// The hull (64 vertices) and the rigid body alone, warm, at icosa iterations range(0): what a
// collider.json costs once the mesh is cached. BM_GameReady times them after the LOD chain, with
// cold caches.
void BM_HullAndPhysics(benchmark::State& state) {
  const rock::Params p = icosa(static_cast<int>(state.range(0)));
  const rock::Mesh mesh = rock::generate(p);
  std::vector<double> hull, body;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        timed(hull, [&] { return rock::make_collider(mesh, rock::ColliderKind::hull, 64); }).volume);
    benchmark::DoNotOptimize(timed(body, [&] { return rock::rigid_body(mesh, 2700); }).mass);
  }
  state.counters["hull64_ms"] = p50(hull);
  state.counters["physics_ms"] = p50(body);
  state.counters["sum_ms"] = p50(hull) + p50(body);
  // The fastest run of each, for A/B comparisons on a shared machine where the median wanders.
  state.counters["hull64_best_ms"] = *std::min_element(hull.begin(), hull.end());
  state.counters["physics_best_ms"] = *std::min_element(body.begin(), body.end());
  state.counters["triangles"] = static_cast<double>(mesh.triangles.size());
}
BENCHMARK(BM_HullAndPhysics)->Arg(5)->Iterations(300)->Unit(benchmark::kMillisecond);

// GLB encoding of a vertex buffer: the JSON and the container around one copy of the data.
void BM_EncodeGlb(benchmark::State& state) {
  const rock::Params p = icosa(static_cast<int>(state.range(0)));
  const rock::VertexBuffer vb = rock::make_vertex_buffer(rock::generate(p), p.normals, p.mix);
  const rock::ExportInfo info = rock::export_info(p);
  std::size_t bytes = 0;
  const auto start = Clock::now();
  for (auto _ : state) {
    const std::string body = rock::encode_glb(vb, info);
    benchmark::DoNotOptimize(body.data());
    bytes = body.size();
  }
  report(state, start, vb.indices.size() / 3, bytes);
}
BENCHMARK(BM_EncodeGlb)->DenseRange(3, 7)->Unit(benchmark::kMicrosecond);

void BM_EncodeObj(benchmark::State& state) {
  const rock::Params p = icosa(static_cast<int>(state.range(0)));
  const rock::Mesh mesh = rock::generate(p);
  const rock::ExportInfo info = rock::export_info(p);
  const rock::VertexBuffer vb = rock::make_vertex_buffer(mesh, p.normals, p.mix);
  std::size_t bytes = 0;
  const auto start = Clock::now();
  for (auto _ : state) {
    const std::string body = rock::encode(vb, rock::Format::obj, info);
    benchmark::DoNotOptimize(body.data());
    bytes = body.size();
  }
  report(state, start, mesh.triangles.size(), bytes);
}
BENCHMARK(BM_EncodeObj)->Arg(5)->Unit(benchmark::kMicrosecond);

// method=chip: box, chips, segmentation and refined Delaunay tessellation, per output triangle.
void BM_Chip(benchmark::State& state) {
  const char* preset = state.range(0) == 0 ? "block" : "eroded";
  const rock::Params p = rock::parse_params(std::vector<rock::RawParam>{{"preset", preset}, {"seed", "42"}}).value();
  const std::size_t bytes = rock::encode_rock(rock::generate(p), p).size();
  std::size_t tris = 0;
  const auto start = Clock::now();
  for (auto _ : state) {
    rock::Mesh mesh = rock::generate(p);
    benchmark::DoNotOptimize(mesh.positions.data());
    tris = mesh.triangles.size();
  }
  report(state, start, tris, bytes);
  state.SetLabel(preset);
}
BENCHMARK(BM_Chip)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// A 512×512 preview on whatever GL the machine has (llvmpipe here), of an icosa rock at
// iterations range(0) in shader range(1) (rock::render::Shader: 1 granite … 5 gem, 6 green):
// p50 of upload (with the ambient occlusion), draw, readback and PNG encode over 31 frames, the
// total, and the total as a ratio to readback + encode of an empty frame of the same size (the
// floor any preview pays). Also the time to precompute the noise and bump textures at 64³ and
// 128³ (thesis 4.5: 610 ms and 4,307 ms for its noise alone).
void BM_Preview512(benchmark::State& state) {
  std::string error;
  auto context = rock::render::GlContext::create(&error);
  auto renderer = context ? rock::render::MeshRenderer::create(&error, 64) : nullptr;
  if (!renderer) {
    state.SkipWithError(("no GL: " + error).c_str());
    return;
  }
  const double noise64 = renderer->noise_ms();
  const double noise128 = rock::render::MeshRenderer::create(&error, 128)->noise_ms();
  const rock::Mesh mesh = rock::generate(icosa(static_cast<int>(state.range(0))));
  rock::render::PreviewParams view;
  view.shader = static_cast<rock::render::Shader>(state.range(1));
  state.SetLabel(std::string(rock::render::to_string(view.shader)));
  std::vector<double> upload, draw, readback, encode, total, floor;
  for (auto _ : state) {
    for (int frame = 0; frame < 31; ++frame) {
      rock::render::RenderTiming t;
      const auto image = renderer->render(mesh, view, &t);
      const auto e0 = Clock::now();
      const std::string png = rock::render::encode_png(image);
      const double e = std::chrono::duration<double, std::milli>(Clock::now() - e0).count();
      upload.push_back(t.upload_ms);
      draw.push_back(t.draw_ms);
      readback.push_back(t.readback_ms);
      encode.push_back(e);
      total.push_back(t.upload_ms + t.draw_ms + t.readback_ms + e);
      rock::render::RenderTiming empty;
      const auto blank = renderer->render(rock::Mesh{}, view, &empty);
      const auto b0 = Clock::now();
      benchmark::DoNotOptimize(rock::render::encode_png(blank).size());
      floor.push_back(empty.readback_ms + std::chrono::duration<double, std::milli>(Clock::now() - b0).count());
    }
  }
  state.counters["triangles"] = static_cast<double>(mesh.triangles.size());
  state.counters["upload_ms"] = p50(upload);
  state.counters["draw_ms"] = p50(draw);
  state.counters["readback_ms"] = p50(readback);
  state.counters["encode_ms"] = p50(encode);
  state.counters["total_ms"] = p50(total);
  state.counters["x_floor"] = p50(total) / p50(floor);
  state.counters["noise64_ms"] = noise64;
  state.counters["noise128_ms"] = noise128;
}
BENCHMARK(BM_Preview512)
    ->ArgsProduct({{4}, {1, 2, 3, 4, 5, 6}})
    ->Args({6, 1})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

// The rocks of the texture benchmarks: 0 an icosa rock at iterations 5, 1 preset=block.
rock::Params textured_rock(std::int64_t which, int pixels) {
  rock::Params p = which == 0
                       ? icosa(5)
                       : rock::parse_params(std::vector<rock::RawParam>{{"preset", "block"}, {"seed", "42"}}).value();
  p.textures = pixels == 1024 ? rock::TextureSize::s1024 : rock::TextureSize::s2048;
  return p;
}

// The UV atlas (rock/uv_atlas.hpp) at 1024²: range(0) 0 is an icosa rock at iterations 5
// (20,480 triangles), 1 is preset=block. Counters: charts and the share of the square used.
void BM_Atlas(benchmark::State& state) {
  const rock::Mesh mesh = rock::generate(textured_rock(state.range(0), 1024));
  rock::UvAtlas atlas;
  for (auto _ : state) {
    atlas = rock::make_uv_atlas(mesh, 1024);
    benchmark::DoNotOptimize(atlas.corner_uv.data());
  }
  state.counters["triangles"] = static_cast<double>(mesh.triangles.size());
  state.counters["charts"] = static_cast<double>(atlas.charts.size());
  state.counters["utilisation"] = rock::atlas_stats(mesh, atlas).utilisation;
  state.SetLabel(state.range(0) == 0 ? "iterations=5" : "preset=block");
}
BENCHMARK(BM_Atlas)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// A GL context and renderer for a benchmark, or the benchmark skipped with GL's reason.
struct BenchGl {
  std::unique_ptr<rock::render::GlContext> context;
  std::unique_ptr<rock::render::MeshRenderer> renderer;
  explicit BenchGl(benchmark::State& state) {
    std::string error;
    context = rock::render::GlContext::create(&error);
    if (context) renderer = rock::render::MeshRenderer::create(&error);
    if (!renderer) state.SkipWithError(("no GL: " + error).c_str());
  }
};

// Baking all three maps (texture_bake.hpp) at range(1)² for the rock of BM_Atlas range(0), on
// whatever GL the machine has: p50 over 5 bakes of the draw, readback and dilation (the bake),
// and of the PNG encoding of the three maps, after one bake that warms the shader up.
void BM_Bake(benchmark::State& state) {
  const BenchGl gl(state);
  if (!gl.renderer) return;
  rock::render::MeshRenderer* renderer = gl.renderer.get();
  const int size = static_cast<int>(state.range(1));
  const rock::Params p = textured_rock(state.range(0), size);
  const rock::Mesh mesh = rock::generate(p);
  const rock::PreparedRock rock = rock::prepare_rock(mesh, p);
  const std::vector<float> occlusion = rock::vertex_occlusion(mesh);
  const rock::render::BakeParams bake = rock::render::bake_params(p);
  renderer->bake(mesh, rock.vb, occlusion, bake);
  std::vector<double> draw, readback, dilate, total, encode;
  for (auto _ : state) {
    for (int i = 0; i < 5; ++i) {
      rock::render::BakeTiming t;
      const auto maps = renderer->bake(mesh, rock.vb, occlusion, bake, &t);
      rock::render::encode_maps(maps, &t);
      draw.push_back(t.upload_ms + t.draw_ms);
      readback.push_back(t.readback_ms);
      dilate.push_back(t.dilate_ms);
      total.push_back(t.upload_ms + t.draw_ms + t.readback_ms + t.dilate_ms);
      encode.push_back(t.encode_ms);
    }
  }
  state.counters["draw_ms"] = p50(draw);
  state.counters["readback_ms"] = p50(readback);
  state.counters["dilate_ms"] = p50(dilate);
  state.counters["bake_ms"] = p50(total);
  state.counters["png_ms"] = p50(encode);
  state.SetLabel(std::string(state.range(0) == 0 ? "iterations=5 " : "preset=block ") + std::to_string(size) + "²");
}
BENCHMARK(BM_Bake)->ArgsProduct({{0, 1}, {1024, 2048}})->Iterations(1)->Unit(benchmark::kMillisecond);

// The high-to-low bake (rock/normal_transfer.hpp) beside today's analytic one, p50 of 5 in the
// same run, for 1024² maps of the served rocks below: the served rock's generation, the finer
// source's, the transfer, and the bake with and without the source's normals (draw, readback,
// dilation). Case 0: seed=104 iterations=4 (a 5,120-triangle rock from its 327,680-triangle
// self at iterations 7); 1: preset=boulder lod=2 (level 2 from level 0, subdivided twice more);
// 2: preset=talus iterations=4.
void BM_HighToLow(benchmark::State& state) {
  const BenchGl gl(state);
  if (!gl.renderer) return;
  rock::render::MeshRenderer* renderer = gl.renderer.get();
  const char* cases[] = {"seed=104 iterations=4", "preset=boulder lod=2", "preset=talus iterations=4"};
  std::vector<rock::RawParam> raw{{"textures", "1024"}};
  std::string text = cases[state.range(0)];
  for (std::size_t start = 0; start < text.size();) {
    const std::size_t end = std::min(text.find(' ', start), text.size()), eq = text.find('=', start);
    raw.emplace_back(text.substr(start, eq - start), text.substr(eq + 1, end - eq - 1));
    start = end + 1;
  }
  const rock::Params p = rock::parse_params(raw).value();
  const rock::Params source_params = rock::bake_source(p, rock::generate(p).triangles.size())->params;
  rock::Mesh mesh, source;
  std::vector<double> served_ms, source_ms, transfer_ms, bake_ms, analytic_ms;
  for (auto _ : state) {
    for (int i = 0; i < 5; ++i) {
      mesh = timed(served_ms, [&] { return rock::generate(p); });
      source = timed(source_ms, [&] { return rock::generate(source_params); });
      const rock::PreparedRock rock = rock::prepare_rock(mesh, p);
      const std::vector<float> occlusion = rock::vertex_occlusion(mesh);
      rock::render::BakeParams bake = rock::render::bake_params(p);
      renderer->bake(mesh, rock.vb, occlusion, bake);  // warm
      rock::render::BakeTiming t;
      renderer->bake(mesh, rock.vb, occlusion, bake, &t);
      analytic_ms.push_back(t.upload_ms + t.draw_ms + t.readback_ms + t.dilate_ms);
      bake.detail = std::make_shared<const rock::TexelNormals>(
          timed(transfer_ms, [&] { return rock::transfer_normals(mesh, *rock.atlas, source); }));
      renderer->bake(mesh, rock.vb, occlusion, bake, &t);
      bake_ms.push_back(t.upload_ms + t.draw_ms + t.readback_ms + t.dilate_ms);
      if (bake.detail->missed != 0) state.SkipWithError("the transfer missed texels");
    }
  }
  state.counters["served_tris"] = static_cast<double>(mesh.triangles.size());
  state.counters["source_tris"] = static_cast<double>(source.triangles.size());
  state.counters["served_ms"] = p50(served_ms);
  state.counters["source_ms"] = p50(source_ms);
  state.counters["transfer_ms"] = p50(transfer_ms);
  state.counters["bake_ms"] = p50(bake_ms);
  state.counters["analytic_bake_ms"] = p50(analytic_ms);
  state.counters["added_ms"] = p50(source_ms) + p50(transfer_ms) + p50(bake_ms) - p50(analytic_ms);
  state.SetLabel(cases[state.range(0)]);
}
BENCHMARK(BM_HighToLow)->DenseRange(0, 2)->Iterations(1)->Unit(benchmark::kMillisecond);

// The whole textured pipeline as rockgen and rockd run it (encode_textured_rock: atlas, source,
// transfer, bake, PNG, GLB) for seed=range(0)… at 1024², p50 of 5 warm runs, with the baker's
// own parts.
void BM_TexturedRock(benchmark::State& state) {
  const BenchGl gl(state);
  if (!gl.renderer) return;
  rock::render::MeshRenderer* renderer = gl.renderer.get();
  std::vector<double> total, draw, png;
  rock::render::RendererBaker baker(*renderer);
  for (auto _ : state)
    for (int i = 0; i < 6; ++i) {
      const std::vector<rock::RawParam> raw{{"seed", std::to_string(200 + i)}, {"textures", "1024"}};
      const rock::Params p = rock::parse_params(raw).value();
      const auto t = Clock::now();
      benchmark::DoNotOptimize(rock::encode_textured_rock(rock::generate(p), p, baker));
      if (i == 0) continue;  // warms the shaders up
      total.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t).count());
      draw.push_back(baker.timing.upload_ms + baker.timing.draw_ms + baker.timing.readback_ms + baker.timing.dilate_ms);
      png.push_back(baker.timing.encode_ms);
    }
  state.counters["total_ms"] = p50(total);
  state.counters["bake_ms"] = p50(draw);
  state.counters["png_ms"] = p50(png);
}
BENCHMARK(BM_TexturedRock)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  // The same allocator settings as rockd (server/main.cpp): freed blocks stay in the heap instead
  // of going back to the kernel, so a steady stream of rocks does not page-fault every buffer in
  // anew (on the VMs here a page fault costs more than generating the triangles in it).
  rock_tune_allocator();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
}
