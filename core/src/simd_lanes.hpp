// simd_lanes.hpp (core-internal) — the lanes of rock/simd.hpp: GCC's vector types, their traits,
// and the dispatch that compiles one batch body for each instruction set.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <utility>

#include "rock/simd.hpp"

namespace rock::lanes {

using F4 = float __attribute__((vector_size(16)));
using F8 = float __attribute__((vector_size(32)));
using F16 = float __attribute__((vector_size(64)));
using D2 = double __attribute__((vector_size(16)));
using D4 = double __attribute__((vector_size(32)));
using D8 = double __attribute__((vector_size(64)));

// Per float lane type: its integers (what a comparison gives) and its width.
template <class F>
struct Lanes;
template <>
struct Lanes<float> {
  using I = std::int32_t;
  using U = std::uint32_t;
  static constexpr int n = 1;
};
template <>
struct Lanes<F4> {
  using I = std::int32_t __attribute__((vector_size(16)));
  using U = std::uint32_t __attribute__((vector_size(16)));
  static constexpr int n = 4;
};
template <>
struct Lanes<F8> {
  using I = std::int32_t __attribute__((vector_size(32)));
  using U = std::uint32_t __attribute__((vector_size(32)));
  static constexpr int n = 8;
};
template <>
struct Lanes<F16> {
  using I = std::int32_t __attribute__((vector_size(64)));
  using U = std::uint32_t __attribute__((vector_size(64)));
  static constexpr int n = 16;
};
// The lanes of a double vector (or 1 for a double).
template <class D>
constexpr std::size_t kDoubleLanes = sizeof(D) / sizeof(double);

// Per double lane type: as many floats.
template <class D>
struct DoubleLanes;
template <>
struct DoubleLanes<D2> {
  using Floats = float __attribute__((vector_size(8)));
};
template <>
struct DoubleLanes<D4> {
  using Floats = F4;
};
template <>
struct DoubleLanes<D8> {
  using Floats = F8;
};

// A batch's points as coordinates are three vectors (x0 y0 z0 x1 …); part K of them takes lane
// (K·n + j) / 3 of s in its lane j: each coordinate its own point's value.
template <std::size_t K, class D, std::size_t... J>
inline __attribute__((always_inline)) D spread(D s, std::index_sequence<J...>) {
  return __builtin_shufflevector(s, s, ((K * sizeof...(J) + J) / 3)...);
}
template <std::size_t K, class D>
inline __attribute__((always_inline)) D spread(D s) {
  return spread<K>(s, std::make_index_sequence<kDoubleLanes<D>>());
}

// Lane by lane: the larger and the smaller (b where a equals it: std::max's and std::min's
// choices), for lanes of doubles or plain doubles.
template <class D>
inline __attribute__((always_inline)) D larger(D a, D b) {
  return a < b ? b : a;
}
template <class D>
inline __attribute__((always_inline)) D smaller(D a, D b) {
  return b < a ? b : a;
}

// Lanes from memory, unaligned.
template <class D>
inline __attribute__((always_inline)) D load(const double* p) {
  D v;
  std::memcpy(&v, p, sizeof(D));
  return v;
}

// The square root of each lane (exact, so the same bits as std::sqrt), written lane by lane for
// the vectoriser: an intrinsic's target would not inline into a body before its dispatch.
template <class D>
inline __attribute__((always_inline)) D root(D v) {
  for (std::size_t i = 0; i < kDoubleLanes<D>; ++i) v[i] = __builtin_sqrt(v[i]);
  return v;
}

// body.template run<F, D>() with F and D the float and double lanes of the widest instruction set
// the CPU has and `simd` allows. run must be always_inline, so that it is compiled for that set.
template <class Body>
__attribute__((target("avx512f,avx512dq,avx512bw,avx512vl"))) void run_avx512(Body& body) {
  body.template run<F16, D8>();
}
template <class Body>
__attribute__((target("avx2"))) void run_avx2(Body& body) {
  body.template run<F8, D4>();
}
template <class Body>
__attribute__((target("sse4.1"))) void run_sse41(Body& body) {
  body.template run<F4, D2>();
}
template <class Body>
void run_sse2(Body& body) {
  body.template run<F4, D2>();
}
template <class Body>
void dispatch(Simd simd, Body& body) {
  if (simd == Simd::best && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
      __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512vl"))
    run_avx512(body);
  else if ((simd == Simd::best || simd == Simd::avx2) && __builtin_cpu_supports("avx2"))
    run_avx2(body);
  else if (simd != Simd::sse2 && __builtin_cpu_supports("sse4.1"))
    run_sse41(body);
  else
    run_sse2(body);
}

}  // namespace rock::lanes
