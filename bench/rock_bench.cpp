// rock_bench: generation and export speed (Google Benchmark). Not a test: run it by hand,
//   build/bin/rock_bench --benchmark_min_time=0.2
// Every case reports ns per output triangle and its time as a ratio to memcpy of the same number
// of output bytes, measured in the same run, since the machines here are shared and noisy.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstring>
#include <vector>

#include "rock/export.hpp"
#include "rock/generate.hpp"
#include "rock/normals.hpp"
#include "allocator_tuning.hpp"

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
  const double per_iteration = std::chrono::duration<double>(Clock::now() - start).count() / static_cast<double>(state.iterations());
  const double floor = memcpy_seconds(output_bytes);
  state.counters["x_memcpy"] = per_iteration / floor;
  state.counters["triangles"] = static_cast<double>(triangles);
  state.counters["ns_per_tri"] = benchmark::Counter(static_cast<double>(triangles) * 1e-9,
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
  std::size_t bytes = 0;
  const auto start = Clock::now();
  for (auto _ : state) {
    const std::string body = rock::encode(rock::make_vertex_buffer(mesh, p.normals, p.mix), rock::Format::obj, info);
    benchmark::DoNotOptimize(body.data());
    bytes = body.size();
  }
  report(state, start, mesh.triangles.size(), bytes);
}
BENCHMARK(BM_EncodeObj)->Arg(5)->Unit(benchmark::kMicrosecond);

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
