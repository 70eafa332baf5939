// rock/simd.hpp — the widths the core's batches run at (rock/octave_noise.hpp, rock/ray_batches.hpp).
//
// Each batch is one expression over lanes of floats or doubles, compiled for AVX-512, AVX2,
// SSE4.1 and SSE2 and chosen at run time: additions, multiplications, divisions, comparisons
// and selections only, the same operations in the same order on every lane, so every width
// gives the same bits. `best` is the widest this CPU has; the others force a narrower one, for
// the tests that hold them all to the same bits.
#pragma once

namespace rock {

enum class Simd { best, avx2, sse41, sse2 };

}  // namespace rock
