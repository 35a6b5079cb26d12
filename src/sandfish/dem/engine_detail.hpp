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

// Orders this thread's streaming stores (pack_one) before what follows.
inline void store_fence() {
#if defined(__AVX512F__)
  _mm_sfence();
#endif
}

}  // namespace sandfish::dem::detail
