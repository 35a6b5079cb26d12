// What the benchmark host is, in the figures docs/benchmark.md compares hosts
// by (scripts/host_probe.sh compiles and runs this; see there). Each probe
// runs `rounds` times, interleaved, and prints its median and range:
//   copy        memcpy of 256 MiB, on 1 thread and on every thread at once:
//               GB/s of traffic (bytes read + bytes written)
//   chase       a dependent random walk over 64 MiB of 64-byte lines: ns per
//               load (the latency of a miss the prefetchers cannot foresee)
//   fma         8 independent chains of 512-bit (or 256-bit) multiply-adds:
//               on 1 thread, then on every thread at once; the ratio of the
//               second's per-thread rate to the first's is about 1 where each
//               thread has a core of its own, about 0.5 where two share one
//   rmw         a load-add-store chain through one 64-byte line (what the
//               pair kernel's force scatter does per contact): ns per
//               update, 512-bit and 256-bit
#include <immintrin.h>
#include <omp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

static int cmp(const void* a, const void* b) {
  const double x = *(const double*)a, y = *(const double*)b;
  return (x > y) - (x < y);
}

#define MAX_ROUNDS 64

static void report(const char* what, const char* unit, double* v, int n) {
  qsort(v, n, sizeof(double), cmp);
  const double med = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  printf("%-34s %9.2f %-8s (%.2f to %.2f, %d rounds)\n", what, med, unit, v[0], v[n - 1], n);
}

static const size_t kCopy = (size_t)256 << 20;

// GB/s of traffic of one memcpy of kCopy bytes per thread.
static double copy_rate(char** src, char** dst, int threads) {
  double t0 = 0, t1 = 0;
#pragma omp parallel num_threads(threads)
  {
    const int me = omp_get_thread_num();
#pragma omp barrier
#pragma omp single
    t0 = now();
    memcpy(dst[me], src[me], kCopy);
#pragma omp barrier
#pragma omp single
    t1 = now();
  }
  return 2.0 * kCopy * threads / (t1 - t0) / 1e9;
}

// ns per dependent load of a random cyclic walk over n 64-byte lines.
static double chase(const uint64_t* next, long steps) {
  uint64_t i = 0;
  const double t0 = now();
  for (long s = 0; s < steps; ++s) i = next[i * 8];
  const double t = now() - t0;
  if (i == UINT64_MAX) printf("unreachable\n");
  return 1e9 * t / steps;
}

// Vector multiply-adds per ns (G/s) per thread: each of `threads` threads runs
// the same 8 chains, so the per-thread rate is one thread's count over the wall time.
static double fma_rate(int threads, long iters) {
  double t0 = 0, t1 = 0, sink = 0;
#pragma omp parallel num_threads(threads) reduction(+ : sink)
  {
#if defined(__AVX512F__)
    __m512d a[8];
    for (int k = 0; k < 8; ++k) a[k] = _mm512_set1_pd(1.0 + k * 1e-9);
    const __m512d b = _mm512_set1_pd(0.999999999), c = _mm512_set1_pd(1e-9);
#else
    __m256d a[8];
    for (int k = 0; k < 8; ++k) a[k] = _mm256_set1_pd(1.0 + k * 1e-9);
    const __m256d b = _mm256_set1_pd(0.999999999), c = _mm256_set1_pd(1e-9);
#endif
#pragma omp barrier
#pragma omp single
    t0 = now();
    for (long n = 0; n < iters; ++n)
      for (int k = 0; k < 8; ++k)
#if defined(__AVX512F__)
        a[k] = _mm512_fmadd_pd(a[k], b, c);
#else
        a[k] = _mm256_fmadd_pd(a[k], b, c);
#endif
#pragma omp barrier
#pragma omp single
    t1 = now();
    double s[8];
    for (int k = 0; k < 8; ++k) {
#if defined(__AVX512F__)
      s[k] = _mm512_reduce_add_pd(a[k]);
#else
      _mm256_storeu_pd(s, a[k]);
#endif
    }
    sink += s[0];
  }
  if (sink == -1) printf("unreachable\n");
  return 8.0 * iters / (t1 - t0) / 1e9;
}

// ns per load-add-store through one line, `wide` 512 or 256 bits at a time.
static double rmw(double* w, long iters, int wide) {
  const double t0 = now();
  if (wide == 512) {
#if defined(__AVX512F__)
    const __m512d a = _mm512_set1_pd(1e-12);
    for (long n = 0; n < iters; ++n) {
      __asm__ volatile("" ::: "memory");
      _mm512_store_pd(w, _mm512_add_pd(_mm512_load_pd(w), a));
    }
#endif
  } else {
    const __m256d a = _mm256_set1_pd(1e-12);
    for (long n = 0; n < iters; ++n) {
      __asm__ volatile("" ::: "memory");
      _mm256_store_pd(w, _mm256_add_pd(_mm256_load_pd(w), a));
      _mm256_store_pd(w + 4, _mm256_add_pd(_mm256_load_pd(w + 4), a));
    }
  }
  return 1e9 * (now() - t0) / iters;
}

int main(int argc, char** argv) {
  const int rounds = argc > 1 ? atoi(argv[1]) : 5;
  if (rounds < 1 || rounds > MAX_ROUNDS) {
    fprintf(stderr, "usage: host_probe [ROUNDS, 1 to %d]\n", MAX_ROUNDS);
    return 2;
  }
  const int nt = omp_get_max_threads();
  char *src[64], *dst[64];
  if (nt > 64) return 2;
  for (int t = 0; t < nt; ++t) {
    src[t] = aligned_alloc(4096, kCopy);
    dst[t] = aligned_alloc(4096, kCopy);
    if (!src[t] || !dst[t]) {
      fprintf(stderr, "host_probe: out of memory\n");
      return 1;
    }
  }
#pragma omp parallel num_threads(nt)
  {  // each thread touches its own buffers first (their pages on its node)
    const int me = omp_get_thread_num();
    memset(src[me], 1, kCopy);
    memset(dst[me], 0, kCopy);
  }
  // A random cyclic permutation of the lines (Sattolo's algorithm).
  const size_t lines = ((size_t)64 << 20) / 64;
  uint64_t* next = aligned_alloc(64, lines * 64);
  uint64_t* perm = malloc(lines * sizeof(uint64_t));
  for (size_t i = 0; i < lines; ++i) perm[i] = i;
  uint64_t x = 88172645463325252ull;
  for (size_t i = lines - 1; i > 0; --i) {
    x ^= x << 13, x ^= x >> 7, x ^= x << 17;
    const size_t j = x % i;
    const uint64_t t = perm[i];
    perm[i] = perm[j];
    perm[j] = t;
  }
  for (size_t i = 0; i < lines; ++i) next[perm[i] * 8] = perm[(i + 1) % lines];
  free(perm);
  double* line = aligned_alloc(64, 64);
  memset(line, 0, 64);

  double c1[MAX_ROUNDS], cn[MAX_ROUNDS], ch[MAX_ROUNDS], f1[MAX_ROUNDS], fn[MAX_ROUNDS],
      fr[MAX_ROUNDS], r256[MAX_ROUNDS];
#if defined(__AVX512F__)
  double r512[MAX_ROUNDS];
#endif
  const long fma_iters = 100000000L, rmw_iters = 50000000L, chase_steps = 20000000L;
  for (int r = 0; r < rounds; ++r) {
    c1[r] = copy_rate(src, dst, 1);
    cn[r] = copy_rate(src, dst, nt);
    ch[r] = chase(next, chase_steps);
    f1[r] = fma_rate(1, fma_iters);
    fn[r] = fma_rate(nt, fma_iters);
    fr[r] = fn[r] / f1[r];
#if defined(__AVX512F__)
    r512[r] = rmw(line, rmw_iters, 512);
#endif
    r256[r] = rmw(line, rmw_iters, 256);
  }
  char what[64];
  report("copy, 1 thread", "GB/s", c1, rounds);
  snprintf(what, sizeof what, "copy, %d threads", nt);
  report(what, "GB/s", cn, rounds);
  report("random load over 64 MiB", "ns", ch, rounds);
#if defined(__AVX512F__)
  const char* reg = "512-bit";
#else
  const char* reg = "256-bit";
#endif
  snprintf(what, sizeof what, "%s FMA, 1 thread", reg);
  report(what, "G/s", f1, rounds);
  snprintf(what, sizeof what, "%s FMA, %d threads, per thread", reg, nt);
  report(what, "G/s", fn, rounds);
  report("  per-thread rate over 1 thread's", "", fr, rounds);
#if defined(__AVX512F__)
  report("load-add-store chain, 512-bit", "ns", r512, rounds);
#endif
  report("load-add-store chain, 2 x 256-bit", "ns", r256, rounds);
  return 0;
}
