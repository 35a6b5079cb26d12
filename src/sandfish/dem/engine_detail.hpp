#pragma once
// Private to the engine's files (dem/*.cpp): what its kernels share.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "sandfish/dem/engine.hpp"

#if defined(__AVX__)
#include <immintrin.h>
#endif

namespace sandfish::dem::detail {

// Below this many grains the threads cost more than they save.
constexpr std::int64_t kParallelMin = 2000;

// a * b + c, rounded once where the target has FMA (as GCC contracts the
// expression there) and twice elsewhere. The kick and drift of both sweeps
// (integrator.cpp) are spelled with it, so that they round alike whatever
// the compiler does with each loop (contracted in one, vectorised without
// FMA in another, they once differed in the last bit).
inline double mul_add(double a, double b, double c) {
#if defined(__FMA__)
  return std::fma(a, b, c);
#else
  return a * b + c;
#endif
}

// Orders this thread's streaming stores (pack_one) before what follows.
inline void store_fence() {
#if defined(__AVX512F__)
  _mm_sfence();
#endif
}

#if defined(__AVX512F__)
// The first min(left, 8) lanes of an eight-lane vector: the mask of a loop's
// last, partial vector.
inline __mmask8 first_lanes(std::int64_t left) {
  return left >= 8 ? 0xFF : static_cast<__mmask8>((1u << left) - 1);
}
#endif

}  // namespace sandfish::dem::detail
