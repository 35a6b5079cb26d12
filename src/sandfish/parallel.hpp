#pragma once
// The thread count of the OpenMP kernels, in one place, so that a build
// without OpenMP (SANDFISH_OPENMP=OFF) compiles and runs serially.
#ifdef _OPENMP
#include <omp.h>
#endif

namespace sandfish {

// Use n threads in the kernels from now on (ignored without OpenMP).
inline void set_threads(int n) {
#ifdef _OPENMP
  omp_set_num_threads(n);
#else
  (void)n;
#endif
}

// Threads the next parallel region will use (1 without OpenMP).
inline int max_threads() {
#ifdef _OPENMP
  return omp_get_max_threads();
#else
  return 1;
#endif
}

// The calling thread's number within its parallel region (0 outside one and
// without OpenMP).
inline int thread_num() {
#ifdef _OPENMP
  return omp_get_thread_num();
#else
  return 0;
#endif
}

// Threads in the calling thread's team (1 outside a parallel region and
// without OpenMP).
inline int team_size() {
#ifdef _OPENMP
  return omp_get_num_threads();
#else
  return 1;
#endif
}

}  // namespace sandfish
