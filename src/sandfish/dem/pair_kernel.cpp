// The grain-grain pair kernel: the contact law over the half list, slab by
// slab in two colours (engine.hpp), vectorised in chunks.
#include <atomic>
#include <functional>

#include "sandfish/contact/laws.hpp"
#include "sandfish/dem/engine_detail.hpp"
#include "sandfish/parallel.hpp"
#include "sandfish/wall_clock.hpp"

namespace sandfish::dem {
using detail::kParallelMin;
using detail::store_fence;

namespace {
// The pair kernel takes a slab's pairs kChunk at a time (its buffers, with the
// staged inputs, fit L1; the prefetch runs one chunk ahead).
constexpr int kChunk = 64;
// A staged column's length: a chunk and one vector more, for the stores of
// keep_close(), which write eight lanes at the kept count.
constexpr int kCol = kChunk + 8;

#if defined(__AVX512F__)
// GCC 12's AVX-512 intrinsics pass an undefined vector as the unused merge
// source and then warn that it may be used uninitialised.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
// w[k] lane l = r[l] lane k.
inline void transpose8(const __m512d r[8], __m512d w[8]) {
  __m512d t[8], u[8];
  for (int l = 0; l < 8; l += 2) {
    t[l] = _mm512_unpacklo_pd(r[l], r[l + 1]);
    t[l + 1] = _mm512_unpackhi_pd(r[l], r[l + 1]);
  }
  const __m512i i0 = _mm512_set_epi64(13, 12, 5, 4, 9, 8, 1, 0);
  const __m512i i1 = _mm512_set_epi64(15, 14, 7, 6, 11, 10, 3, 2);
  for (int l = 0; l < 8; l += 4)
    for (int h = 0; h < 2; ++h) {
      u[l + h] = _mm512_permutex2var_pd(t[l + h], i0, t[l + h + 2]);
      u[l + h + 2] = _mm512_permutex2var_pd(t[l + h], i1, t[l + h + 2]);
    }
  const __m512i j0 = _mm512_set_epi64(11, 10, 9, 8, 3, 2, 1, 0);
  const __m512i j1 = _mm512_set_epi64(15, 14, 13, 12, 7, 6, 5, 4);
  for (int h = 0; h < 4; ++h) {
    w[h] = _mm512_permutex2var_pd(u[h], j0, u[h + 4]);
    w[h + 4] = _mm512_permutex2var_pd(u[h], j1, u[h + 4]);
  }
}
#endif

#if defined(__AVX__) && !defined(__AVX512F__)
// The four rows a..d become the four columns: a = (a0, b0, c0, d0), ...
inline void transpose4(__m256d& a, __m256d& b, __m256d& c, __m256d& d) {
  const __m256d t0 = _mm256_unpacklo_pd(a, b);  // a0 b0 a2 b2
  const __m256d t1 = _mm256_unpackhi_pd(a, b);  // a1 b1 a3 b3
  const __m256d t2 = _mm256_unpacklo_pd(c, d);  // c0 d0 c2 d2
  const __m256d t3 = _mm256_unpackhi_pd(c, d);  // c1 d1 c3 d3
  a = _mm256_permute2f128_pd(t0, t2, 0x20);
  b = _mm256_permute2f128_pd(t1, t3, 0x20);
  c = _mm256_permute2f128_pd(t0, t2, 0x31);
  d = _mm256_permute2f128_pd(t1, t3, 0x31);
}
#endif

// col[k][q] = rec[idx[q] * kStride + k] for the first kFields fields of the
// records of grains idx[0..n): the packed records of eight grains are loaded
// whole and transposed (faster than gathering field by field: docs/benchmark.md).
template <int kFields, int kStride>
inline void stage_columns(const double* rec, const std::uint32_t* idx, int n, double (*col)[kCol]) {
  static_assert(kFields <= kStride && (kStride == 4 || kStride == 8));
  int q = 0;
#if defined(__AVX512F__)
  // Four doubles of eight records at a time: two records to a vector (the
  // second inserted into its upper half), then two shuffle stages instead of
  // three: 12 shuffles for four fields of eight records, not 24. (A masked
  // broadcast for the second record, a load, measured the same.)
  const __m512i lo = _mm512_set_epi64(13, 9, 12, 8, 5, 1, 4, 0);
  const __m512i hi = _mm512_set_epi64(15, 11, 14, 10, 7, 3, 6, 2);
  for (; q + 8 <= n; q += 8) {
    const double* p[8];
    for (int l = 0; l < 8; ++l) p[l] = rec + static_cast<std::size_t>(idx[q + l]) * kStride;
    for (int h = 0; h < kFields; h += 4) {
      __m512d r[4];
      // r[l] = (record 2 l, record 2 l + 1), fields h .. h + 3.
      for (int l = 0; l < 4; ++l)
        r[l] = _mm512_insertf64x4(_mm512_castpd256_pd512(_mm256_load_pd(p[2 * l] + h)),
                                  _mm256_load_pd(p[2 * l + 1] + h), 1);
      // u0 = (0.0, 2.0, 0.2, 2.2, 1.0, 3.0, 1.2, 3.2) (record.field), u1 the odd
      // fields; v0, v1 the same for records 4..7.
      const __m512d u0 = _mm512_unpacklo_pd(r[0], r[1]), u1 = _mm512_unpackhi_pd(r[0], r[1]);
      const __m512d v0 = _mm512_unpacklo_pd(r[2], r[3]), v1 = _mm512_unpackhi_pd(r[2], r[3]);
      const __m512d w[4] = {_mm512_permutex2var_pd(u0, lo, v0), _mm512_permutex2var_pd(u1, lo, v1),
                            _mm512_permutex2var_pd(u0, hi, v0), _mm512_permutex2var_pd(u1, hi, v1)};
      for (int k = 0; k < 4 && h + k < kFields; ++k) _mm512_store_pd(&col[h + k][q], w[k]);
    }
  }
#elif defined(__AVX__)
  // Four records at a time, each 4-double half transposed on its own.
  for (; q + 4 <= n; q += 4) {
    const double* p[4];
    for (int l = 0; l < 4; ++l) p[l] = rec + static_cast<std::size_t>(idx[q + l]) * kStride;
    for (int h = 0; h < kStride; h += 4) {
      if (h >= kFields) break;
      __m256d a = _mm256_load_pd(p[0] + h), b = _mm256_load_pd(p[1] + h),
              c = _mm256_load_pd(p[2] + h), d = _mm256_load_pd(p[3] + h);
      transpose4(a, b, c, d);
      const __m256d w[4] = {a, b, c, d};
      for (int k = 0; k < 4 && h + k < kFields; ++k) _mm256_store_pd(&col[h + k][q], w[k]);
    }
  }
#endif
  for (; q < n; ++q)
    for (int k = 0; k < kFields; ++k)
      col[k][q] = rec[static_cast<std::size_t>(idx[q]) * kStride + k];
}
#if defined(__AVX512F__)
#pragma GCC diagnostic pop
#endif

#if defined(__AVX512F__) && defined(__AVX512VL__)
// The pairs of a chunk that may touch, before the law (memoryless laws): a
// pair is kept where d^2 < (r_i + r_j)^2 (1 + 1e-9). The law's own test,
// r_i + r_j - sqrt(d^2) > 0, passes only pairs well inside that margin (the
// two d^2 differ by a few ulps at most), and a non-finite distance fails
// both. So every pair the law finds touching is kept, in list order, and the
// law, the motion staging and the scatter run on these alone, with the same
// operations on the same values (about a third of the listed pairs lie
// apart). Of the staged spheres si, sj, the kept pairs' separations go to
// si[0..2] and their radii stay in si[3], sj[3], compressed in place (a
// group's compressed store ends no later than the group); their grains go
// to ki, kj. Returns the count rounded up to whole vectors: the padding lanes
// hold a pair a metre apart, of radius 0, which the law finds apart
// (overlap 0), between two grains of the chunk.
inline int keep_close(double (*si)[kCol], double (*sj)[kCol], const std::uint32_t* oc,
                      const std::uint32_t* nc, int m, std::uint32_t* ki, std::uint32_t* kj) {
  const __m512d slack = _mm512_set1_pd(1 + 1e-9);
  int n = 0;
  for (int q = 0; q < m; q += 8) {
    const __mmask8 valid = detail::first_lanes(m - q);
    __m512d d[3];
    for (int k = 0; k < 3; ++k)
      d[k] = _mm512_sub_pd(_mm512_maskz_load_pd(valid, &si[k][q]),
                           _mm512_maskz_load_pd(valid, &sj[k][q]));
    const __m512d ar = _mm512_maskz_load_pd(valid, &si[3][q]);
    const __m512d br = _mm512_maskz_load_pd(valid, &sj[3][q]);
    const __m512d rs = _mm512_add_pd(ar, br);
    const __m512d d2 =
        _mm512_fmadd_pd(d[2], d[2], _mm512_fmadd_pd(d[1], d[1], _mm512_mul_pd(d[0], d[0])));
    const __mmask8 keep =
        _mm512_mask_cmp_pd_mask(valid, d2, _mm512_mul_pd(_mm512_mul_pd(rs, rs), slack), _CMP_LT_OQ);
    for (int k = 0; k < 3; ++k) _mm512_storeu_pd(&si[k][n], _mm512_maskz_compress_pd(keep, d[k]));
    _mm512_storeu_pd(&si[3][n], _mm512_maskz_compress_pd(keep, ar));
    _mm512_storeu_pd(&sj[3][n], _mm512_maskz_compress_pd(keep, br));
    const __m256i i = _mm256_maskz_loadu_epi32(valid, oc + q);
    const __m256i j = _mm256_maskz_loadu_epi32(valid, nc + q);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(ki + n), _mm256_maskz_compress_epi32(keep, i));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(kj + n), _mm256_maskz_compress_epi32(keep, j));
    n += __builtin_popcount(keep);
  }
  const int n8 = (n + 7) & ~7;
  for (int t = n; t < n8; ++t) {
    si[0][t] = 1;
    si[1][t] = si[2][t] = si[3][t] = sj[3][t] = 0;
    ki[t] = oc[0];
    kj[t] = nc[0];
  }
  return n8;
}
#endif

// Contact between grains i and j, if they overlap: the force on i (f), the
// rolling couple on i (c), the unit normal n from j to i, the lever arms a_i,
// a_j and the overlap; the law's history of the pair's list entry (old -> nu).
// The lever arms a = r - delta/2 put both grains' contact point at one place,
// so angular momentum is conserved exactly.
template <typename Law, typename S, typename M>
inline bool pair_contact(const S* sph, const M* mot, const Law& law, std::uint32_t i,
                         std::uint32_t j, const contact::History* old, contact::History* nu,
                         double f[3], double c[3], double n[3], double& ai, double& aj,
                         double& delta) {
  const S& a = sph[i];
  const S& b = sph[j];
  const double dx = a.x - b.x, dy = a.y - b.y, dz = a.z - b.z;
  const double rs = a.r + b.r;
  const double d2 = dx * dx + dy * dy + dz * dz;
  if (d2 >= rs * rs) return false;
  const double dist = std::sqrt(d2);
  delta = rs - dist;
  const double inv = 1.0 / dist;
  n[0] = dx * inv;
  n[1] = dy * inv;
  n[2] = dz * inv;
  ai = a.r - 0.5 * delta;
  aj = b.r - 0.5 * delta;
  const M& u = mot[i];
  const M& w = mot[j];
  // Relative velocity of i's contact point w.r.t. j's: v_i - v_j - (a_i w_i + a_j w_j) x n.
  const double sx = ai * u.wx + aj * w.wx, sy = ai * u.wy + aj * w.wy, sz = ai * u.wz + aj * w.wz;
  const double v[3] = {u.vx - w.vx - (sy * n[2] - sz * n[1]), u.vy - w.vy - (sz * n[0] - sx * n[2]),
                       u.vz - w.vz - (sx * n[1] - sy * n[0])};
  double e, p;
  law.force(delta, n[0], n[1], n[2], v[0], v[1], v[2], u.wx - w.wx, u.wy - w.wy, u.wz - w.wz, u.m,
            w.m, a.r * b.r / rs, old, nu, f[0], f[1], f[2], c[0], c[1], c[2], e, p);
  return true;
}
}  // namespace

const char* pair_kernel_isa() {
#if defined(__AVX512F__)
  return "AVX-512";
#elif defined(__AVX__) && defined(__FMA__)
  return "AVX2";
#else
  return "generic";
#endif
}

void Engine::for_each_contact_impl(
    const std::function<void(std::uint32_t, std::uint32_t, const double*, const double*)>& fn) {
  if (dirty_) rebuild();
  pack();
  contact::with_law(p_.material(p_.mu_pp), [&](const auto& law) {
    contact::History scratch;
    const contact::History none;
    const bool hist = hist_.size() == nbr_.size();
    for (std::uint32_t i = 0; i + 1 < nbr_start_.size(); ++i)
      for (std::uint32_t k = nbr_start_[i]; k < nbr_start_[i + 1]; ++k) {
        const std::uint32_t j = nbr_[k];
        double f[3], c[3], n[3], ai, aj, delta;
        if (!pair_contact(sph_.data(), mot_.data(), law, i, j, hist ? &hist_[k] : &none, &scratch,
                          f, c, n, ai, aj, delta))
          continue;
        const double l[3] = {sph_[i].x - sph_[j].x, sph_[i].y - sph_[j].y, sph_[i].z - sph_[j].z};
        fn(i, j, f, l);
      }
  });
  compute_forces();  // restore the force pass of the current state
}

int Engine::pass_threads() const {
  return static_cast<std::int64_t>(g_.size()) >= kParallelMin ? max_threads() : 1;
}

void Engine::pair_forces(const std::function<void()>* alongside, bool presweep, bool sweep_first) {
  contact::with_law(p_.material(p_.mu_pp), [&](const auto& law) {
    const std::decay_t<decltype(law)> wall_law(p_.material(p_.mu_pw));
    pair_forces_with(law, wall_law, alongside, presweep, sweep_first);
  });
}

template <typename Law>
void Engine::pair_forces_with(const Law& law, const Law& wall_law,
                              const std::function<void()>* alongside, bool presweep,
                              bool sweep_first) {
  constexpr bool kHistory = Law::kHistory;
  static_assert(sizeof(Sphere) == 4 * sizeof(double) && sizeof(Motion) == 8 * sizeof(double));
  const std::uint32_t* start = nbr_start_.data();
  const int nslab = static_cast<int>(slab_start_.size()) - 1;
  // A slab's pairs are processed in chunks: first the contact law for every
  // pair of the chunk (reads only, so it vectorises), then the forces are
  // added to both grains in list order (so the sums do not depend on threads).
  auto slab = [&](int s) {
    // The arrays as the slab's own locals: a vector store may alias any
    // memory (the intrinsics' types), so a pointer captured from outside is
    // loaded again after each store, in the scatter and the prefetch loop.
    const Sphere* const sph = sph_.data();
    const Motion* const mot = mot_.data();
    const double* const S = &sph->x;  // grain i's sphere at S[4 i], its motion at M[8 i]
    const double* const M = &mot->vx;
    Wrench* const W = wrench.data();
    const std::uint32_t* const nbr = nbr_.data();
    const std::uint32_t* const own = owner_.data();
    const contact::History* const hold = hist_.data();
    contact::History* const hnew = hist_next_.data();
    double elastic = 0, overlap = 0, dissipation = 0;
    std::size_t contacts = 0;
    // Per pair: the force on i (col 0-2), n x f (3-5), the lever arms a_i, a_j
    // (6, 7); the law's rolling couple on i (rc, laws with history).
    alignas(64) double col[8][kChunk];
    alignas(64) double rc[kHistory ? 3 : 1][kChunk];
    alignas(64) double bd[kChunk], bp[kChunk], be[kChunk], bo[kChunk];
    alignas(32) std::int32_t touch[kCol];
    const std::uint32_t p0 = start[slab_start_[s]], p1 = start[slab_start_[s + 1]];
    for (std::uint32_t c0 = p0; c0 < p1; c0 += kChunk) {
      const int m = static_cast<int>(std::min<std::uint32_t>(kChunk, p1 - c0));
      // Partners' data for the next chunk, into L2 while this one computes:
      // the hardware prefetchers miss these first touches.
      for (std::uint32_t q = c0 + kChunk; q < std::min(p1, c0 + 2 * kChunk); ++q) {
        const std::uint32_t j = nbr[q];
        __builtin_prefetch(&sph[j], 0, 2);
        __builtin_prefetch(&mot[j], 0, 2);
        __builtin_prefetch(&W[j], 1, 2);
      }
      const std::uint32_t* oc = own + c0;
      const std::uint32_t* nc = nbr + c0;
      alignas(64) double si[4][kCol], sj[4][kCol], mi[7][kCol], mj[7][kCol];
      stage_columns<4, 4>(S, oc, m, si);
      stage_columns<4, 4>(S, nc, m, sj);
      int mk = m;  // the pairs the law runs on: all, or those that may touch
#if defined(__AVX512F__) && defined(__AVX512VL__)
      constexpr bool kCut = !kHistory;  // keep_close() gives the separations
      alignas(64) std::uint32_t ki[kCol], kj[kCol];
      if constexpr (kCut) {
        mk = keep_close(si, sj, oc, nc, m, ki, kj);
        oc = ki;
        nc = kj;
      }
#else
      constexpr bool kCut = false;
#endif
      stage_columns<7, 8>(M, oc, mk, mi);
      stage_columns<7, 8>(M, nc, mk, mj);
#pragma omp simd
      for (int q = 0; q < mk; ++q) {
        const double ar = si[3][q], br = sj[3][q];
        const double dx = kCut ? si[0][q] : si[0][q] - sj[0][q],
                     dy = kCut ? si[1][q] : si[1][q] - sj[1][q],
                     dz = kCut ? si[2][q] : si[2][q] - sj[2][q];
        const double dist = std::sqrt(dx * dx + dy * dy + dz * dz);
        const double rs = ar + br;
        const double delta = std::max(0.0, rs - dist);  // 0: not touching
        const double inv = 1.0 / dist;
        const double nx = dx * inv, ny = dy * inv, nz = dz * inv;
        const double ai = ar - 0.5 * delta, aj = br - 0.5 * delta;
        // Relative velocity of i's contact point w.r.t. j's: v_i - v_j - (a_i w_i + a_j w_j) x n.
        const double sx = ai * mi[4][q] + aj * mj[4][q], sy = ai * mi[5][q] + aj * mj[5][q],
                     sz = ai * mi[6][q] + aj * mj[6][q];
        const double vx = mi[0][q] - mj[0][q] - (sy * nz - sz * ny);
        const double vy = mi[1][q] - mj[1][q] - (sz * nx - sx * nz);
        const double vz = mi[2][q] - mj[2][q] - (sx * ny - sy * nx);
        double fx, fy, fz, cx, cy, cz, e, p;
        law.force(delta, nx, ny, nz, vx, vy, vz, mi[4][q] - mj[4][q], mi[5][q] - mj[5][q],
                  mi[6][q] - mj[6][q], mi[3][q], mj[3][q], ar * br / rs,
                  kHistory ? hold + c0 + q : nullptr, kHistory ? hnew + c0 + q : nullptr, fx, fy,
                  fz, cx, cy, cz, e, p);
        if constexpr (kHistory) {
          rc[0][q] = cx;
          rc[1][q] = cy;
          rc[2][q] = cz;
        }
        col[0][q] = fx;
        col[1][q] = fy;
        col[2][q] = fz;
        // n x f; the torque on i is -a_i n x f, on j -a_j n x f.
        col[3][q] = ny * fz - nz * fy;
        col[4][q] = nz * fx - nx * fz;
        col[5][q] = nx * fy - ny * fx;
        bd[q] = delta;
        col[6][q] = ai;
        col[7][q] = aj;
        bp[q] = p;
        be[q] = e;
        bo[q] = delta * inv;  // delta / (r_i + r_j) = x / (1 + x), x = delta / dist
      }
      // The touching pairs of the chunk, without a branch per pair (which
      // mispredicts where pairs lie apart).
      int nt = 0;
#if defined(__AVX512F__) && defined(__AVX512VL__)
      // Eight at a time: the lanes with an overlap, compressed.
      for (int q = 0; q < mk; q += 8) {
        const __mmask8 valid = detail::first_lanes(mk - q);
        const __mmask8 on = _mm512_mask_cmp_pd_mask(valid, _mm512_maskz_load_pd(valid, bd + q),
                                                    _mm512_setzero_pd(), _CMP_GT_OQ);
        const __m256i lanes =
            _mm256_add_epi32(_mm256_set1_epi32(q), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(touch + nt),
                            _mm256_maskz_compress_epi32(on, lanes));
        nt += __builtin_popcount(on);
      }
#else
      for (int q = 0; q < mk; ++q) {
        touch[nt] = q;
        nt += bd[q] > 0;
      }
#endif
      if constexpr (kHistory) {
        // A pair that opened this pass releases its springs' energy (bp).
        for (int q = 0; q < mk; ++q)
          if (!(bd[q] > 0)) dissipation += bp[q];
      }
#if defined(__AVX512F__)
      if constexpr (!kHistory) {
        // Each pair's eight numbers as one record, then one vector
        // read-modify-write per grain: W_i -= A_i * rec and W_j -= A_j * rec with
        // A_i = (-1, -1, -1, a_i, a_i, a_i, 0, 0), A_j = (1, 1, 1, a_j, a_j, a_j, 0, 0):
        // the same roundings as the scalar sums (f exact times 1, the torque one FMA).
        alignas(64) double rec[kChunk][8];
        int q8 = 0;
        for (; q8 + 8 <= mk; q8 += 8) {
          __m512d r[8], w[8];
          for (int l = 0; l < 8; ++l) r[l] = _mm512_load_pd(&col[l][q8]);
          transpose8(r, w);
          for (int l = 0; l < 8; ++l) _mm512_store_pd(rec[q8 + l], w[l]);
        }
        for (; q8 < mk; ++q8)
          for (int l = 0; l < 8; ++l) rec[q8][l] = col[l][q8];
        const __m512d minus = _mm512_set1_pd(-1.0), plus = _mm512_set1_pd(1.0);
        constexpr __mmask8 kTorque = 0x38, kUsed = 0x3f;
        // Grain i's wrench is held in a register while its pairs follow one
        // another (a list is grouped by its first grain, and j > i: no pair
        // after i's adds to i). Through memory, each of its adds had waited
        // for the store of the one before (docs/benchmark.md). It is still
        // stored after every add, so memory holds it when i changes; the load
        // for a new i is taken from a line never written where i is the same,
        // so it waits on no store. The same adds in the same order.
        alignas(64) static const double kUnread[8] = {};
        __m512d acc = _mm512_setzero_pd();
        std::uint32_t held = ~0u;
        for (int t = 0; t < nt; ++t) {
          const int q = touch[t];
          const __m512d R = _mm512_load_pd(rec[q]);
          const __m512d Ai = _mm512_maskz_mov_pd(
              kUsed, _mm512_mask_blend_pd(kTorque, minus, _mm512_set1_pd(rec[q][6])));
          const __m512d Aj = _mm512_maskz_mov_pd(
              kUsed, _mm512_mask_blend_pd(kTorque, plus, _mm512_set1_pd(rec[q][7])));
          const std::uint32_t i = oc[q];
          double* wi = W[i].f;
          // Select the address by a mask, not a branch (which mispredicts).
          const std::uintptr_t same = -static_cast<std::uintptr_t>(i == held);
          const double* from =
              reinterpret_cast<const double*>((same & reinterpret_cast<std::uintptr_t>(kUnread)) |
                                              (~same & reinterpret_cast<std::uintptr_t>(wi)));
          acc = _mm512_mask_mov_pd(_mm512_load_pd(from), static_cast<__mmask8>(same), acc);
          acc = _mm512_fnmadd_pd(Ai, R, acc);
          _mm512_store_pd(wi, acc);
          held = i;
          double* wj = W[nc[q]].f;
          _mm512_store_pd(wj, _mm512_fnmadd_pd(Aj, R, _mm512_load_pd(wj)));
          elastic += be[q];
          dissipation += bp[q];
          overlap = std::max(overlap, bo[q]);
        }
      } else
#elif defined(__AVX__) && defined(__FMA__)
      if constexpr (!kHistory) {
        // As the AVX-512 path, in two 256-bit halves: the record's (f, n x f_x)
        // and (n x f_y, n x f_z, a_i, a_j) against the wrench's (f, t_x) and
        // (t_y, t_z, pad): W -= A * rec with A_i = (-1, -1, -1, a_i | a_i, a_i, 0, 0),
        // A_j = (1, 1, 1, a_j | a_j, a_j, 0, 0); the scalar sums' roundings.
        alignas(64) double rec[kChunk][8];
        int q4 = 0;
        for (; q4 + 4 <= mk; q4 += 4)
          for (int h = 0; h < 8; h += 4) {
            __m256d a = _mm256_load_pd(&col[h][q4]), b = _mm256_load_pd(&col[h + 1][q4]),
                    c = _mm256_load_pd(&col[h + 2][q4]), d = _mm256_load_pd(&col[h + 3][q4]);
            transpose4(a, b, c, d);
            _mm256_store_pd(rec[q4] + h, a);
            _mm256_store_pd(rec[q4 + 1] + h, b);
            _mm256_store_pd(rec[q4 + 2] + h, c);
            _mm256_store_pd(rec[q4 + 3] + h, d);
          }
        for (; q4 < mk; ++q4)
          for (int l = 0; l < 8; ++l) rec[q4][l] = col[l][q4];
        const __m256d minus = _mm256_set1_pd(-1.0), plus = _mm256_set1_pd(1.0),
                      zero = _mm256_setzero_pd();
        for (int t = 0; t < nt; ++t) {
          const int q = touch[t];
          const __m256d lo = _mm256_load_pd(rec[q]), hi = _mm256_load_pd(rec[q] + 4);
          const __m256d ai = _mm256_set1_pd(rec[q][6]), aj = _mm256_set1_pd(rec[q][7]);
          double* wi = W[oc[q]].f;
          _mm256_store_pd(
              wi, _mm256_fnmadd_pd(_mm256_blend_pd(minus, ai, 0x8), lo, _mm256_load_pd(wi)));
          _mm256_store_pd(
              wi + 4, _mm256_fnmadd_pd(_mm256_blend_pd(zero, ai, 0x3), hi, _mm256_load_pd(wi + 4)));
          double* wj = W[nc[q]].f;
          _mm256_store_pd(wj,
                          _mm256_fnmadd_pd(_mm256_blend_pd(plus, aj, 0x8), lo, _mm256_load_pd(wj)));
          _mm256_store_pd(
              wj + 4, _mm256_fnmadd_pd(_mm256_blend_pd(zero, aj, 0x3), hi, _mm256_load_pd(wj + 4)));
          elastic += be[q];
          dissipation += bp[q];
          overlap = std::max(overlap, bo[q]);
        }
      } else
#endif
      {
        for (int t = 0; t < nt; ++t) {
          const int q = touch[t];
          Wrench& wi = W[oc[q]];
          Wrench& wj = W[nc[q]];
          for (int d = 0; d < 3; ++d) {
            wi.f[d] += col[d][q];
            wi.t[d] -= col[6][q] * col[3 + d][q];
            wj.f[d] -= col[d][q];
            wj.t[d] -= col[7][q] * col[3 + d][q];
          }
          if constexpr (kHistory)
            for (int d = 0; d < 3; ++d) {
              wi.t[d] += rc[d][q];
              wj.t[d] -= rc[d][q];
            }
          elastic += be[q];
          dissipation += bp[q];
          overlap = std::max(overlap, bo[q]);
        }
      }
      contacts += nt;
    }
    slab_elastic_[s] = elastic;
    slab_dissipation_[s] = dissipation;
    slab_overlap_[s] = overlap / (1 + overlap);  // x / (1 + x) increases with x
    slab_contacts_[s] = contacts;
  };
  // The order of the slabs. Slab s's pairs add to the grains of slabs s and
  // s + 1, so every grain receives its contributions in the same order as in
  // a pass of two colours (every even slab, then every odd one) whenever each
  // odd slab o runs after the even slabs o - 1 and o + 1; and two slabs that
  // share a grain then never run at once (even and even, or odd and odd,
  // share none). So the threads take even slabs, and whoever completes the
  // second of an odd slab's two even neighbours runs it at once, while the
  // grains of both are still in its cache. On one thread this is the wave
  // 0, 2, 1, 4, 3, 6, 5, ...: by colour, each slab's records had been read
  // twice per pass, half a pass apart (docs/benchmark.md).
  //
  // The even slabs are cut into one contiguous run per thread holding about as
  // many listed pairs as the others. A thread takes the even slabs of its own
  // run in order, then those of the other runs from their ends backwards: the
  // thread that runs the task joins late, and the others take over the end of
  // its run, next to their own. Runs rather than one shared counter: a thread
  // then computes the forces of the grains its share of the next sweep
  // (integrator.cpp, a static schedule over the same grains in the same order)
  // moves, and finds their records in its own cache (measured 7.5 -> 3.5 ns
  // per grain-step for that sweep on 2 threads: docs/benchmark.md).
  const int runs = pass_threads();
  const bool threads = runs > 1;
  const int nev = (nslab + 1) / 2;  // even slab 2 k, k in [0, nev)
  std::vector<int> cut(runs + 1);   // run r: even slabs 2 k, k in [cut[r], cut[r + 1])
  {
    auto weight = [&](int k) {  // the listed pairs of slabs 2 k and 2 k + 1, + 1
      const int s1 = std::min(nslab, 2 * k + 2);
      return 1.0 + start[slab_start_[s1]] - start[slab_start_[2 * k]];
    };
    double total = 0;
    for (int k = 0; k < nev; ++k) total += weight(k);
    int k = 0;
    double w = 0;
    cut[0] = 0;
    for (int r = 1; r < runs; ++r) {
      while (k < nev && w < total * r / runs) w += weight(k++);
      cut[r] = k;
    }
    cut[runs] = nev;
  }
  std::vector<std::atomic<unsigned char>> taken(nev), wait(nslab / 2);
  for (auto& x : taken) x.store(0, std::memory_order_relaxed);
  // Odd slab 2 k + 1 waits for slab 2 k and, where there is one, 2 k + 2.
  for (int k = 0; k < nslab / 2; ++k)
    wait[k].store(2 * k + 2 < nslab ? 2 : 1, std::memory_order_relaxed);
  // A slab whose grains have every pair contribution of the pass: after the
  // slab itself, if odd, or slab 0; after the odd slab before it, if even.
  // Nothing in the pass reads them again, so the pass adds their wall
  // contacts at once, while their records are in this core's cache (each
  // grain's order is a wall pass's: after every pair), and a pass that
  // sweeps moves them to the next step (presweep_next()).
  const bool walls = p_.walls;
  auto complete = [&](int s) {
    if (!walls && !presweep) return;
    const double t0 = wall_seconds();
    if (walls) walls_of(wall_law, wall_slab_[s], wall_slab_[s + 1]);
    const double t1 = wall_seconds();
    slab_wall_s_[s] = t1 - t0;
    if (!presweep) return;
    slab_maxd2_[s] = sweep_records(slab_start_[s], slab_start_[s + 1], true);
    slab_sweep_s_[s] = wall_seconds() - t1;
  };
  // This step's sweep of slab s, just before the pairs that read it (with
  // sweep_first): its active grains (every grain without a region) kicked,
  // drifted and their wrenches set to the weight. Even slab 2 k sweeps slabs
  // 2 k and 2 k + 1 before its pairs. Then every slab is swept once, before
  // any pair reads or adds to it: slab 2 k's pairs read 2 k and 2 k + 1, odd
  // slab 2 k + 1's read 2 k + 1 and 2 k + 2 and run after both even
  // neighbours; and no pair of another slab reads the two meanwhile.
  const bool all = !region_;
  const bool pending = sweep_pending_;
  auto sweep = [&](int s) {
    const double t0 = wall_seconds();
    slab_maxd2_[s] =
        all ? sweep_records(slab_start_[s], slab_start_[s + 1], pending)
            : sweep_records(active_slab_[s], active_slab_[s + 1], pending, active_idx_.data());
    slab_sweep_s_[s] = wall_seconds() - t0;
  };
  auto odd = [&](int s) {
    slab(s);
    complete(s);
    if (s + 1 < nslab) complete(s + 1);
  };
  auto even = [&](int k) {
    if (taken[k].exchange(1, std::memory_order_relaxed)) return;
    if (sweep_first) {
      sweep(2 * k);
      if (2 * k + 1 < nslab) sweep(2 * k + 1);
    }
    slab(2 * k);
    if (k == 0) complete(0);
    // The neighbour that completes an odd slab's wait runs it; acq_rel: it
    // then sees the other neighbour's sums.
    if (k > 0 && wait[k - 1].fetch_sub(1, std::memory_order_acq_rel) == 1) odd(2 * k - 1);
    if (k < nslab / 2 && wait[k].fetch_sub(1, std::memory_order_acq_rel) == 1) odd(2 * k + 1);
  };
  auto work = [&](int t) {
    for (int k = cut[t]; k < cut[t + 1]; ++k) even(k);
    for (int q = 1; q < runs; ++q) {
      const int r = (t + q) % runs;
      for (int k = cut[r + 1] - 1; k >= cut[r]; --k) even(k);
    }
  };
  if (threads) {
#pragma omp parallel
    {
      if (alongside) {
#pragma omp single nowait
        (*alongside)();
      }
      work(thread_num() % runs);
    }
  } else {
    if (alongside) (*alongside)();
    work(0);
  }
}

}  // namespace sandfish::dem
