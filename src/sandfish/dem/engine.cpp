#include "sandfish/dem/engine.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>

#include "sandfish/wall_clock.hpp"

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace sandfish::dem {

namespace {
// Below this many grains the threads cost more than they save.
constexpr std::int64_t kParallelMin = 2000;

// Orders this thread's streaming stores (pack_one) before what follows.
inline void store_fence() {
#if defined(__AVX512F__)
  _mm_sfence();
#endif
}

// The pair kernel takes a slab's pairs kChunk at a time (its buffers, with the
// staged inputs, fit L1; the prefetch runs one chunk ahead).
constexpr int kChunk = 64;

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

// col[k][q] = rec[idx[q] * kStride + k] for the first kFields fields of the
// records of grains idx[0..n): the packed records of eight grains are loaded
// whole and transposed (faster than gathering field by field: docs/benchmark.md).
template <int kFields, int kStride>
inline void stage_columns(const double* rec, const std::uint32_t* idx, int n,
                          double (*col)[kChunk]) {
  static_assert(kFields <= kStride && (kStride == 4 || kStride == 8));
  int q = 0;
#if defined(__AVX512F__)
  for (; q + 8 <= n; q += 8) {
    __m512d r[8], w[8];
    for (int l = 0; l < 8; ++l) {
      const double* p = rec + static_cast<std::size_t>(idx[q + l]) * kStride;
      // A 4-double record fills the low half; the high half is never read.
      if constexpr (kStride == 8)
        r[l] = _mm512_load_pd(p);
      else
        r[l] = _mm512_zextpd256_pd512(_mm256_load_pd(p));
    }
    transpose8(r, w);
    for (int k = 0; k < kFields; ++k) _mm512_store_pd(&col[k][q], w[k]);
  }
#endif
  for (; q < n; ++q)
    for (int k = 0; k < kFields; ++k)
      col[k][q] = rec[static_cast<std::size_t>(idx[q]) * kStride + k];
}
#if defined(__AVX512F__)
#pragma GCC diagnostic pop
#endif
}  // namespace

Engine::Engine(const EngineParams& params, Grains grains) : p_(params), g_(std::move(grains)) {
  invalidate();
}

void Engine::invalidate() {
  apply_pending_kick();
  dirty_ = true;
  regrained_ = true;
  forces_valid_ = false;
  packed_ = false;
  const std::size_t n = g_.size();
  wrench.assign(n, Wrench{});
  refresh_mass();
}

void Engine::refresh_mass() {
  const std::size_t n = g_.size();
  mass.resize(n);
  inv_mass.resize(n);
  inv_inertia.resize(n);
  r_max_ = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = g_.r[i];
    const double m = p_.density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
    mass[i] = m;
    inv_mass[i] = 1.0 / m;
    inv_inertia[i] = 1.0 / (0.4 * m * r * r);
    r_max_ = std::max(r_max_, r);
  }
}

void Engine::rebuild() {
  apply_pending_kick();
  const std::size_t n = g_.size();
  ++rebuilds_;
  // Energy moved in or out of the account by active-region changes: the
  // tracked energy just before (old list and flags) and after this rebuild,
  // at the same positions. Without grains changed from outside, the old list
  // holds every contact (no grain has moved more than half a skin).
  const bool account = !regrained_ && (region_ || region_at_build_);
  const double e_before = account ? tracked_energy() : 0.0;
  // Grid over the grains' bounding box; cells at least one cutoff wide.
  const double cell = 2.0 * r_max_ + p_.skin;
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (std::size_t i = 0; i < n; ++i) {
    const double c[3] = {g_.x[i], g_.y[i], g_.z[i]};
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], c[d]);
      hi[d] = std::max(hi[d], c[d]);
    }
  }
  int nc[3];
  for (int d = 0; d < 3; ++d) {
    if (n == 0) lo[d] = hi[d] = 0;
    nc[d] = std::max(1, static_cast<int>((hi[d] - lo[d]) / cell) + 1);
  }
  const std::size_t ncell = static_cast<std::size_t>(nc[0]) * nc[1] * nc[2];
  std::vector<std::uint32_t> cell_of(n), count(ncell + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const int ix = std::min(nc[0] - 1, static_cast<int>((g_.x[i] - lo[0]) / cell));
    const int iy = std::min(nc[1] - 1, static_cast<int>((g_.y[i] - lo[1]) / cell));
    const int iz = std::min(nc[2] - 1, static_cast<int>((g_.z[i] - lo[2]) / cell));
    cell_of[i] = (static_cast<std::uint32_t>(ix) * nc[1] + iy) * nc[2] + iz;
    ++count[cell_of[i] + 1];
  }
  for (std::size_t c = 0; c < ncell; ++c) count[c + 1] += count[c];
  // Counting sort by cell (stable: keeps the previous order inside a cell).
  std::vector<std::uint32_t> perm(n), cell_start(count.begin(), count.end());
  {
    std::vector<std::uint32_t> fill(count.begin(), count.end() - 1);
    for (std::size_t i = 0; i < n; ++i) perm[fill[cell_of[i]]++] = static_cast<std::uint32_t>(i);
  }
  grid_cell_ = cell;
  for (int d = 0; d < 3; ++d) {
    grid_lo_[d] = lo[d];
    grid_nc_[d] = nc[d];
  }
  cell_start_ = cell_start;
  // Forces need no permuting: the force pass that follows every rebuild overwrites them.
  g_.permute(perm);
  refresh_mass();
  mark_active();
  // Slabs: one per x cell.
  slab_start_.resize(nc[0] + 1);
  for (int s = 0; s <= nc[0]; ++s)
    slab_start_[s] = cell_start[static_cast<std::size_t>(s) * nc[1] * nc[2]];
  // Half neighbour list, two passes (count, fill).
  std::vector<std::uint32_t> sorted_cell(n);
  for (std::size_t c = 0; c < ncell; ++c)
    for (std::uint32_t i = cell_start[c]; i < cell_start[c + 1]; ++i)
      sorted_cell[i] = static_cast<std::uint32_t>(c);
  // Forward stencil: own cell (j > i) and the 13 cells after it in x-major order.
  std::vector<std::array<int, 3>> stencil;
  for (int dx = 0; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz)
        if (dx > 0 || dy > 0 || (dy == 0 && dz >= 0)) stencil.push_back({dx, dy, dz});
  const double* X = g_.x.data();
  const double* Y = g_.y.data();
  const double* Z = g_.z.data();
  const double* R = g_.r.data();
  const double skin = p_.skin;
  // With an active region only pairs with an active grain are listed, and
  // only grains within a cutoff of the region can have one.
  const std::uint8_t* act = active_.data();
  std::vector<std::uint8_t> near;
  if (region_) {
    near.assign(n, 0);
    const double c = 2 * r_max_ + skin;
    for (std::size_t i = 0; i < n; ++i)
      near[i] = act[i] || (X[i] > region_->lo[0] - c && X[i] < region_->hi[0] + c &&
                           Y[i] > region_->lo[1] - c && Y[i] < region_->hi[1] + c &&
                           Z[i] > region_->lo[2] - c && Z[i] < region_->hi[2] + c);
  }
  const bool all = !region_;
  const std::uint8_t* nr = near.data();
  auto visit = [&](std::uint32_t i, auto&& emit) {
    if (!all && !nr[i]) return;
    const std::uint32_t c = sorted_cell[i];
    const int iz = c % nc[2], iy = (c / nc[2]) % nc[1], ix = c / (nc[2] * nc[1]);
    for (const auto& s : stencil) {
      const int jx = ix + s[0], jy = iy + s[1], jz = iz + s[2];
      if (jx >= nc[0] || jy < 0 || jy >= nc[1] || jz < 0 || jz >= nc[2]) continue;
      const std::uint32_t cj = (static_cast<std::uint32_t>(jx) * nc[1] + jy) * nc[2] + jz;
      std::uint32_t j0 = cell_start[cj];
      if (cj == c) j0 = i + 1;
      for (std::uint32_t j = j0; j < cell_start[cj + 1]; ++j) {
        const double dx = X[i] - X[j], dy = Y[i] - Y[j], dz = Z[i] - Z[j];
        const double cut = R[i] + R[j] + skin;
        if (dx * dx + dy * dy + dz * dz < cut * cut && (all || act[i] || act[j])) emit(j);
      }
    }
  };
  nbr_start_.assign(n + 1, 0);
  const std::int64_t sn = static_cast<std::int64_t>(n);
#pragma omp parallel for schedule(static) if (sn >= kParallelMin)
  for (std::int64_t i = 0; i < sn; ++i) {
    std::uint32_t k = 0;
    visit(static_cast<std::uint32_t>(i), [&k](std::uint32_t) { ++k; });
    nbr_start_[i + 1] = k;
  }
  for (std::size_t i = 0; i < n; ++i) nbr_start_[i + 1] += nbr_start_[i];
  nbr_.resize(nbr_start_[n]);
#pragma omp parallel for schedule(static) if (sn >= kParallelMin)
  for (std::int64_t i = 0; i < sn; ++i) {
    std::uint32_t k = nbr_start_[i];
    visit(static_cast<std::uint32_t>(i), [&](std::uint32_t j) { nbr_[k++] = j; });
  }
  near_wall_.clear();
  for (std::size_t i = 0; i < n; ++i) {
    if (!act[i]) continue;
    const double reach = g_.r[i] + p_.skin;
    if (g_.z[i] < reach || g_.x[i] < reach || p_.box[0] - g_.x[i] < reach || g_.y[i] < reach ||
        p_.box[1] - g_.y[i] < reach)
      near_wall_.push_back(static_cast<std::uint32_t>(i));
  }
  owner_.resize(nbr_.size());
#pragma omp parallel for schedule(static) if (sn >= kParallelMin)
  for (std::int64_t i = 0; i < sn; ++i)
    for (std::uint32_t k = nbr_start_[i]; k < nbr_start_[i + 1]; ++k)
      owner_[k] = static_cast<std::uint32_t>(i);
  halo_.clear();
  if (region_) {
    std::vector<std::uint8_t> in_halo(n, 0);
    for (std::size_t k = 0; k < nbr_.size(); ++k) {
      if (!act[owner_[k]]) in_halo[owner_[k]] = 1;
      if (!act[nbr_[k]]) in_halo[nbr_[k]] = 1;
    }
    for (std::size_t i = 0; i < n; ++i)
      if (in_halo[i]) halo_.push_back(static_cast<std::uint32_t>(i));
  }
  full_pack_ = true;
  packed_ = false;
  x0_ = g_.x;
  y0_ = g_.y;
  z0_ = g_.z;
  slab_elastic_.assign(nc[0], 0.0);
  slab_overlap_.assign(nc[0], 0.0);
  slab_dissipation_.assign(nc[0], 0.0);
  slab_contacts_.assign(nc[0], 0);
  dirty_ = false;
  regrained_ = false;
  region_at_build_ = region_.has_value();
  build_region_ = region_;
  if (account) exchanged_ += tracked_energy() - e_before;
}

double Engine::tracked_energy() const {
  const std::size_t n = g_.size();
  const Thermo t = thermo();
  double E = t.kinetic + t.potential;
  auto hertz = [k = p_.k](double d) { return d > 0 ? contact::elastic_energy(k, d) : 0.0; };
  if (nbr_start_.size() == n + 1)
    for (std::size_t i = 0; i < n; ++i)
      for (std::uint32_t q = nbr_start_[i]; q < nbr_start_[i + 1]; ++q) {
        const std::uint32_t j = nbr_[q];
        const double dx = g_.x[i] - g_.x[j], dy = g_.y[i] - g_.y[j], dz = g_.z[i] - g_.z[j];
        E += hertz(g_.r[i] + g_.r[j] - std::sqrt(dx * dx + dy * dy + dz * dz));
      }
  if (p_.walls && active_.size() == n)
    for (std::size_t i = 0; i < n; ++i)
      if (active_[i]) {
        const double r = g_.r[i];
        E += hertz(r - g_.z[i]) + hertz(r - g_.x[i]) + hertz(r - (p_.box[0] - g_.x[i])) +
             hertz(r - g_.y[i]) + hertz(r - (p_.box[1] - g_.y[i]));
      }
  return E;
}

void Engine::add_external_contacts(double power_in, double dissipation, double elastic) {
  ext_power_ += power_in;
  ext_dissipation_ += dissipation;
  ext_elastic_ += elastic;
}

Ledger Engine::ledger(const Thermo& t) const {
  Ledger l;
  l.kinetic = t.kinetic;
  l.potential = t.potential;
  l.elastic = t.elastic + ext_elastic_;
  l.dissipated = dissipated_;
  l.input_work = input_work_;
  l.exchanged = exchanged_;
  return l;
}

void Engine::set_active_region(const std::optional<Region>& r) {
  if (r.has_value() != region_.has_value()) dirty_ = true;
  region_ = r;
}

void Engine::mark_active() {
  const std::size_t n = g_.size();
  active_.assign(n, 1);
  active_idx_.clear();
  if (!region_) return;
  const Region& b = *region_;
  for (std::size_t i = 0; i < n; ++i) {
    const bool in = g_.x[i] >= b.lo[0] && g_.x[i] <= b.hi[0] && g_.y[i] >= b.lo[1] &&
                    g_.y[i] <= b.hi[1] && g_.z[i] >= b.lo[2] && g_.z[i] <= b.hi[2];
    if (in) {
      active_idx_.push_back(static_cast<std::uint32_t>(i));
    } else {
      active_[i] = 0;
      g_.vx[i] = g_.vy[i] = g_.vz[i] = 0;
      g_.wx[i] = g_.wy[i] = g_.wz[i] = 0;
    }
  }
}

namespace {
// Contact between grains i and j, if they overlap: the force on i (f), the
// unit normal n from j to i, the lever arms a_i, a_j and the overlap. The
// lever arms a = r - delta/2 put both grains' contact point at one place, so
// angular momentum is conserved exactly.
template <typename S, typename M>
inline bool pair_contact(const S* sph, const M* mot, contact::LawParams& law, double kc,
                         std::uint32_t i, std::uint32_t j, double f[3], double n[3], double& ai,
                         double& aj, double& delta) {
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
  law.c_max = kc * u.m * w.m / (u.m + w.m);
  contact::contact_force(law, delta, n, v, f);
  return true;
}
}  // namespace

inline void Engine::pack_one(std::int64_t i) {
  const double gx = p_.gravity[0], gy = p_.gravity[1], gz = p_.gravity[2];
  const double m = mass[i];
#if defined(__AVX512F__)
  // Streaming stores: the force pass reads these only after the whole sweep,
  // long after they would have left the cache, so they need not be read first.
  _mm256_stream_pd(&sph_[i].x, _mm256_set_pd(g_.r[i], g_.z[i], g_.y[i], g_.x[i]));
  _mm512_stream_pd(&mot_[i].vx,
                   _mm512_set_pd(0, g_.wz[i], g_.wy[i], g_.wx[i], m, g_.vz[i], g_.vy[i], g_.vx[i]));
  _mm512_stream_pd(wrench[i].f, _mm512_set_pd(0, 0, 0, 0, 0, m * gz, m * gy, m * gx));
#else
  sph_[i] = {g_.x[i], g_.y[i], g_.z[i], g_.r[i]};
  mot_[i] = {g_.vx[i], g_.vy[i], g_.vz[i], m, g_.wx[i], g_.wy[i], g_.wz[i]};
  wrench[i] = Wrench{{m * gx, m * gy, m * gz}, {0, 0, 0}};
#endif
}

void Engine::pack() {
  apply_pending_kick();
  const std::int64_t n = static_cast<std::int64_t>(g_.size());
  const double gx = p_.gravity[0], gy = p_.gravity[1], gz = p_.gravity[2];
  if (!packed_) {
    sph_.resize(n);
    mot_.resize(n);
    if (!region_ || full_pack_) {
#pragma omp parallel if (n >= kParallelMin)
      {
#pragma omp for schedule(static)
        for (std::int64_t i = 0; i < n; ++i) pack_one(i);
        store_fence();
      }
      full_pack_ = false;
      return;
    }
    // Frozen grains do not move: only the active ones and the forces on their
    // frozen neighbours need refreshing.
    const std::int64_t na = static_cast<std::int64_t>(active_idx_.size());
#pragma omp parallel if (na >= kParallelMin)
    {
#pragma omp for schedule(static)
      for (std::int64_t q = 0; q < na; ++q) pack_one(active_idx_[q]);
      store_fence();
    }
  }
  packed_ = false;  // begin_step() packed the moving grains as it moved them
  for (const std::uint32_t i : halo_) {
    wrench[i] = Wrench{{mass[i] * gx, mass[i] * gy, mass[i] * gz}, {0, 0, 0}};
  }
}

void Engine::for_each_contact_impl(
    const std::function<void(std::uint32_t, std::uint32_t, const double*, const double*)>& fn) {
  if (dirty_) rebuild();
  pack();
  contact::LawParams law{p_.k, p_.G_n, p_.mu_pp, 0};
  const double kc = p_.kappa / p_.dt * (2.0 / 7.0);
  for (std::uint32_t i = 0; i + 1 < nbr_start_.size(); ++i)
    for (std::uint32_t k = nbr_start_[i]; k < nbr_start_[i + 1]; ++k) {
      const std::uint32_t j = nbr_[k];
      double f[3], n[3], ai, aj, delta;
      if (!pair_contact(sph_.data(), mot_.data(), law, kc, i, j, f, n, ai, aj, delta)) continue;
      const double l[3] = {g_.x[i] - g_.x[j], g_.y[i] - g_.y[j], g_.z[i] - g_.z[j]};
      fn(i, j, f, l);
    }
  compute_forces();  // restore the force pass of the current state
}

void Engine::pair_forces() {
  const Sphere* sph = sph_.data();
  const Motion* mot = mot_.data();
  static_assert(sizeof(Sphere) == 4 * sizeof(double) && sizeof(Motion) == 8 * sizeof(double));
  const double* S = &sph->x;  // grain i's sphere at S[4 i], its motion at M[8 i]
  const double* M = &mot->vx;
  Wrench* W = wrench.data();
  const std::uint32_t* start = nbr_start_.data();
  const std::uint32_t* nbr = nbr_.data();
  const std::uint32_t* own = owner_.data();
  const double kc = p_.kappa / p_.dt * (2.0 / 7.0);
  const double k = p_.k, G_n = p_.G_n, mu = p_.mu_pp;
  const int nslab = static_cast<int>(slab_start_.size()) - 1;
  // A slab's pairs are processed in chunks: first the contact law for every
  // pair of the chunk (reads only, so it vectorises), then the forces are
  // added to both grains in list order (so the sums do not depend on threads).
  auto slab = [&](int s) {
    double elastic = 0, overlap = 0, dissipation = 0;
    std::size_t contacts = 0;
    // Per pair: the force on i (col 0-2), n x f (3-5), the lever arms a_i, a_j (6, 7).
    alignas(64) double col[8][kChunk];
    alignas(64) double bd[kChunk], bp[kChunk], be[kChunk], bo[kChunk];
    std::uint16_t touch[kChunk];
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
      alignas(64) double si[4][kChunk], sj[4][kChunk], mi[7][kChunk], mj[7][kChunk];
      stage_columns<4, 4>(S, oc, m, si);
      stage_columns<4, 4>(S, nc, m, sj);
      stage_columns<7, 8>(M, oc, m, mi);
      stage_columns<7, 8>(M, nc, m, mj);
#pragma omp simd
      for (int q = 0; q < m; ++q) {
        const double ar = si[3][q], br = sj[3][q];
        const double dx = si[0][q] - sj[0][q], dy = si[1][q] - sj[1][q], dz = si[2][q] - sj[2][q];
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
        const double mass_i = mi[3][q], mass_j = mj[3][q];
        double fx, fy, fz;
        contact::contact_force(k, G_n, mu, kc * mass_i * mass_j / (mass_i + mass_j), delta, nx, ny,
                               nz, vx, vy, vz, fx, fy, fz);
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
        bp[q] = contact::dissipated_power(k, delta, vx * nx + vy * ny + vz * nz,
                                          fx * vx + fy * vy + fz * vz);
        be[q] = contact::elastic_energy(k, delta);
        bo[q] = delta * inv;  // delta / (r_i + r_j) = x / (1 + x), x = delta / dist
      }
      // The touching pairs of the chunk, without a branch per pair (which
      // mispredicts: about a third of the listed pairs do not touch).
      int nt = 0;
      for (int q = 0; q < m; ++q) {
        touch[nt] = static_cast<std::uint16_t>(q);
        nt += bd[q] > 0;
      }
#if defined(__AVX512F__)
      // Each pair's eight numbers as one record, then one vector
      // read-modify-write per grain: W_i -= A_i * rec and W_j -= A_j * rec with
      // A_i = (-1, -1, -1, a_i, a_i, a_i, 0, 0), A_j = (1, 1, 1, a_j, a_j, a_j, 0, 0):
      // the same roundings as the scalar sums (f exact times 1, the torque one FMA).
      alignas(64) double rec[kChunk][8];
      int q8 = 0;
      for (; q8 + 8 <= m; q8 += 8) {
        __m512d r[8], w[8];
        for (int l = 0; l < 8; ++l) r[l] = _mm512_load_pd(&col[l][q8]);
        transpose8(r, w);
        for (int l = 0; l < 8; ++l) _mm512_store_pd(rec[q8 + l], w[l]);
      }
      for (; q8 < m; ++q8)
        for (int l = 0; l < 8; ++l) rec[q8][l] = col[l][q8];
      const __m512d minus = _mm512_set1_pd(-1.0), plus = _mm512_set1_pd(1.0);
      constexpr __mmask8 kTorque = 0x38, kUsed = 0x3f;
      for (int t = 0; t < nt; ++t) {
        const int q = touch[t];
        const __m512d R = _mm512_load_pd(rec[q]);
        const __m512d Ai = _mm512_maskz_mov_pd(
            kUsed, _mm512_mask_blend_pd(kTorque, minus, _mm512_set1_pd(rec[q][6])));
        const __m512d Aj = _mm512_maskz_mov_pd(
            kUsed, _mm512_mask_blend_pd(kTorque, plus, _mm512_set1_pd(rec[q][7])));
        double* wi = W[oc[q]].f;
        _mm512_store_pd(wi, _mm512_fnmadd_pd(Ai, R, _mm512_load_pd(wi)));
        double* wj = W[nc[q]].f;
        _mm512_store_pd(wj, _mm512_fnmadd_pd(Aj, R, _mm512_load_pd(wj)));
        elastic += be[q];
        dissipation += bp[q];
        overlap = std::max(overlap, bo[q]);
      }
#else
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
        elastic += be[q];
        dissipation += bp[q];
        overlap = std::max(overlap, bo[q]);
      }
#endif
      contacts += nt;
    }
    slab_elastic_[s] = elastic;
    slab_dissipation_[s] = dissipation;
    slab_overlap_[s] = overlap / (1 + overlap);  // x / (1 + x) increases with x
    slab_contacts_[s] = contacts;
  };
  for (int colour = 0; colour < 2; ++colour) {
#pragma omp parallel for schedule(dynamic, \
                                  1) if (static_cast <std::int64_t>(g_.size()) >= kParallelMin)
    for (int s = colour; s < nslab; s += 2) slab(s);
  }
}

void Engine::wall_forces() {
  // Only grains that were within a skin of a wall at the last rebuild can touch one.
  const std::int64_t n = static_cast<std::int64_t>(near_wall_.size());
  const double L[3] = {p_.box[0], p_.box[1], p_.box[2]};
  const double kc = p_.kappa / p_.dt * (2.0 / 7.0);
  const contact::LawParams base{p_.k, p_.G_n, p_.mu_pw, 0};
  double elastic = 0, overlap = 0, dissipation = 0;
  std::size_t contacts = 0;
#pragma omp parallel for schedule(static) if (n >= kParallelMin) \
    reduction(+ : elastic, contacts, dissipation) reduction(max : overlap)
  for (std::int64_t q = 0; q < n; ++q) {
    const std::uint32_t i = near_wall_[q];
    // Grains near walls lie scattered through memory: fetch ahead.
    if (q + 16 < n) {
      const std::uint32_t a = near_wall_[q + 16];
      __builtin_prefetch(&sph_[a], 0, 2);
      __builtin_prefetch(&mot_[a], 0, 2);
      __builtin_prefetch(&wrench[a], 1, 2);
    }
    const Sphere& s = sph_[i];
    const double r = s.r;
    // Five planes: floor (normal +z), x = 0 (+x), x = Lx (-x), y = 0 (+y), y = Ly (-y).
    const double gap[5] = {s.z, s.x, L[0] - s.x, s.y, L[1] - s.y};
    if (std::min({gap[0], gap[1], gap[2], gap[3], gap[4]}) >= r) continue;
    static constexpr int axis[5] = {2, 0, 0, 1, 1};
    static constexpr double sign[5] = {1, 1, -1, 1, -1};
    const Motion& m = mot_[i];
    for (int w = 0; w < 5; ++w) {
      const double delta = r - gap[w];
      if (delta <= 0) continue;
      double nrm[3] = {0, 0, 0};
      nrm[axis[w]] = sign[w];
      const double a = r - delta;  // centre to contact point on the wall plane
      // Contact point velocity: v + w x (-a n).
      const double v[3] = {m.vx - a * (m.wy * nrm[2] - m.wz * nrm[1]),
                           m.vy - a * (m.wz * nrm[0] - m.wx * nrm[2]),
                           m.vz - a * (m.wx * nrm[1] - m.wy * nrm[0])};
      contact::LawParams law = base;
      law.c_max = kc * m.m;
      double f[3];
      contact::contact_force(law, delta, nrm, v, f);
      Wrench& W = wrench[i];
      for (int d = 0; d < 3; ++d) W.f[d] += f[d];
      // Torque (-a n) x f.
      W.t[0] -= a * (nrm[1] * f[2] - nrm[2] * f[1]);
      W.t[1] -= a * (nrm[2] * f[0] - nrm[0] * f[2]);
      W.t[2] -= a * (nrm[0] * f[1] - nrm[1] * f[0]);
      elastic += contact::elastic_energy(p_.k, delta);
      dissipation +=
          contact::dissipated_power(p_.k, delta, v[0] * nrm[0] + v[1] * nrm[1] + v[2] * nrm[2],
                                    f[0] * v[0] + f[1] * v[1] + f[2] * v[2]);
      overlap = std::max(overlap, delta / (2 * r));
      ++contacts;
    }
  }
  wall_elastic_ = elastic;
  wall_dissipation_ = dissipation;
  wall_overlap_ = overlap;
  wall_contacts_ = contacts;
}

inline void Engine::half_kick(std::int64_t i, double h) {
  const double im = inv_mass[i], ii = inv_inertia[i];
  const Wrench& w = wrench[i];
  g_.vx[i] += h * w.f[0] * im;
  g_.vy[i] += h * w.f[1] * im;
  g_.vz[i] += h * w.f[2] * im;
  g_.wx[i] += h * w.t[0] * ii;
  g_.wy[i] += h * w.t[1] * ii;
  g_.wz[i] += h * w.t[2] * ii;
}

void Engine::begin_step() {
  // Velocity Verlet needs F(t) for the first half-kick.
  if (!forces_valid_) compute_forces();
  const double t0 = wall_seconds();
  const std::int64_t n = static_cast<std::int64_t>(g_.size());
  const double h = 0.5 * p_.dt, dt = p_.dt;
  double maxd2 = 0;
  // Only active grains move (all grains without a region).
  const bool all = !region_;
  const std::int64_t na = all ? n : static_cast<std::int64_t>(active_idx_.size());
  const std::uint32_t* idx = active_idx_.data();
  // The force pass's packed copies are written here, while the grain is in
  // cache, unless a rebuild is due anyway or the frozen grains' copies are stale.
  const bool fuse = !dirty_ && !full_pack_ && sph_.size() == g_.size();
  // The last step's second half-kick, if deferred, then this step's first.
  const bool pending = kick_pending_;
  kick_pending_ = false;
#pragma omp parallel if (na >= kParallelMin) reduction(max : maxd2)
  {
#pragma omp for schedule(static)
    for (std::int64_t q = 0; q < na; ++q) {
      const std::int64_t i = all ? q : idx[q];
      if (pending) half_kick(i, h);
      half_kick(i, h);
      g_.x[i] += dt * g_.vx[i];
      g_.y[i] += dt * g_.vy[i];
      g_.z[i] += dt * g_.vz[i];
      if (!dirty_) {
        const double dx = g_.x[i] - x0_[i], dy = g_.y[i] - y0_[i], dz = g_.z[i] - z0_[i];
        maxd2 = std::max(maxd2, dx * dx + dy * dy + dz * dz);
      }
      if (fuse) pack_one(i);
    }
    if (fuse) store_fence();
  }
  packed_ = fuse;
  const double t1 = wall_seconds();
  times_.integrate += t1 - t0;
  if (dirty_ || maxd2 > 0.25 * p_.skin * p_.skin) {
    rebuild();
    times_.neighbor += wall_seconds() - t1;
  }
}

void Engine::compute_forces() {
  if (dirty_) rebuild();
  const double t0 = wall_seconds();
  pack();  // also sets the wrenches to the weight
  pair_forces();
  const double t1 = wall_seconds();
  times_.pair += t1 - t0;
  wall_elastic_ = wall_dissipation_ = 0;
  if (p_.walls) wall_forces();
  ext_power_ = ext_dissipation_ = ext_elastic_ = 0;
  times_.wall += wall_seconds() - t1;
  forces_valid_ = true;
}

void Engine::apply_pending_kick() const {
  if (!kick_pending_) return;
  // Logically const: the state is the same velocity-Verlet step either way.
  auto* self = const_cast<Engine*>(this);
  self->kick_pending_ = false;
  const double t0 = wall_seconds();
  const std::int64_t n = static_cast<std::int64_t>(g_.size());
  const double h = 0.5 * p_.dt;
  const bool all = !region_;
  const std::int64_t na = all ? n : static_cast<std::int64_t>(active_idx_.size());
  const std::uint32_t* idx = active_idx_.data();
#pragma omp parallel for schedule(static) if (na >= kParallelMin)
  for (std::int64_t q = 0; q < na; ++q) self->half_kick(all ? q : idx[q], h);
  self->times_.integrate += wall_seconds() - t0;
}

void Engine::finish_step() {
  // The second half-kick is deferred: the next begin_step() applies it in the
  // same sweep as its own (the same two roundings, one pass over memory), and
  // anything that reads the grains before then gets it first (apply_pending_kick()).
  kick_pending_ = true;
  // The energy account: the powers of this step's force pass over the step.
  double diss = wall_dissipation_ + ext_dissipation_;
  for (const double d : slab_dissipation_) diss += d;
  dissipated_ += p_.dt * diss;
  input_work_ += p_.dt * ext_power_;
  time_ += p_.dt;
  ++steps_;
}

void Engine::step() {
  begin_step();
  compute_forces();
  finish_step();
}

void Engine::grains_in_box(const std::array<double, 3>& lo, const std::array<double, 3>& hi,
                           std::vector<std::uint32_t>& out) {
  if (dirty_) rebuild();
  out.clear();
  if (g_.size() == 0) return;
  // Grains sit in the cell of their position at the last rebuild and have moved
  // less than half a skin since.
  int c0[3], c1[3];
  for (int d = 0; d < 3; ++d) {
    c0[d] = std::max(
        0, static_cast<int>(std::floor((lo[d] - 0.5 * p_.skin - grid_lo_[d]) / grid_cell_)));
    c1[d] =
        std::min(grid_nc_[d] - 1,
                 static_cast<int>(std::floor((hi[d] + 0.5 * p_.skin - grid_lo_[d]) / grid_cell_)));
    if (c1[d] < c0[d]) return;
  }
  for (int ix = c0[0]; ix <= c1[0]; ++ix)
    for (int iy = c0[1]; iy <= c1[1]; ++iy)
      for (int iz = c0[2]; iz <= c1[2]; ++iz) {
        const std::size_t c = (static_cast<std::size_t>(ix) * grid_nc_[1] + iy) * grid_nc_[2] + iz;
        for (std::uint32_t i = cell_start_[c]; i < cell_start_[c + 1]; ++i)
          if (g_.x[i] >= lo[0] && g_.x[i] <= hi[0] && g_.y[i] >= lo[1] && g_.y[i] <= hi[1] &&
              g_.z[i] >= lo[2] && g_.z[i] <= hi[2])
            out.push_back(i);
      }
}

Thermo Engine::thermo() const {
  apply_pending_kick();
  Thermo t;
  const std::size_t n = g_.size();
  for (std::size_t i = 0; i < n; ++i) {
    const double m = mass[i], I = 1.0 / inv_inertia[i];
    const double v2 = g_.vx[i] * g_.vx[i] + g_.vy[i] * g_.vy[i] + g_.vz[i] * g_.vz[i];
    const double w2 = g_.wx[i] * g_.wx[i] + g_.wy[i] * g_.wy[i] + g_.wz[i] * g_.wz[i];
    t.kinetic += 0.5 * m * v2 + 0.5 * I * w2;
    t.rotational += 0.5 * I * w2;
    t.potential -=
        m * (p_.gravity[0] * g_.x[i] + p_.gravity[1] * g_.y[i] + p_.gravity[2] * g_.z[i]);
    t.max_speed = std::max(t.max_speed, std::sqrt(v2));
    const double p[3] = {m * g_.vx[i], m * g_.vy[i], m * g_.vz[i]};
    const double x[3] = {g_.x[i], g_.y[i], g_.z[i]};
    for (int d = 0; d < 3; ++d) t.momentum[d] += p[d];
    t.angular_momentum[0] += x[1] * p[2] - x[2] * p[1] + I * g_.wx[i];
    t.angular_momentum[1] += x[2] * p[0] - x[0] * p[2] + I * g_.wy[i];
    t.angular_momentum[2] += x[0] * p[1] - x[1] * p[0] + I * g_.wz[i];
  }
  for (std::size_t s = 0; s < slab_elastic_.size(); ++s) {
    t.elastic += slab_elastic_[s];
    t.max_overlap = std::max(t.max_overlap, slab_overlap_[s]);
    t.contacts += slab_contacts_[s];
  }
  t.elastic += wall_elastic_;
  t.max_overlap = std::max(t.max_overlap, wall_overlap_);
  t.wall_contacts = wall_contacts_;
  return t;
}

namespace {
std::vector<double> region_values(const std::optional<Region>& r) {
  if (!r) return {};
  return {r->lo[0], r->lo[1], r->lo[2], r->hi[0], r->hi[1], r->hi[2]};
}
std::optional<Region> region_from(const std::vector<double>& v) {
  if (v.size() != 6) return std::nullopt;
  return Region{{v[0], v[1], v[2]}, {v[3], v[4], v[5]}};
}
}  // namespace

void Engine::save_state(StateMap& s) const {
  apply_pending_kick();  // the grains' velocities are those of time()
  const std::size_t n = g_.size();
  s.put("engine.time", time_);
  s.put("engine.steps", static_cast<double>(steps_));
  s.put("engine.rebuilds", static_cast<double>(rebuilds_));
  s.put("engine.dirty", dirty_ || regrained_ ? 1.0 : 0.0);
  s.put("engine.forces_valid", forces_valid_ ? 1.0 : 0.0);
  s.put("engine.region", region_values(region_));
  s.put("engine.region_at_build", region_values(build_region_));
  std::vector<double> p0(3 * n), w(6 * n);
  for (std::size_t i = 0; i < n && x0_.size() == n; ++i) {
    p0[3 * i] = x0_[i];
    p0[3 * i + 1] = y0_[i];
    p0[3 * i + 2] = z0_[i];
  }
  for (std::size_t i = 0; i < n && wrench.size() == n; ++i)
    for (int d = 0; d < 3; ++d) {
      w[6 * i + d] = wrench[i].f[d];
      w[6 * i + 3 + d] = wrench[i].t[d];
    }
  s.put("engine.position_at_build", std::move(p0));
  s.put("engine.wrench", std::move(w));
  s.put("engine.slab_elastic", slab_elastic_);
  s.put("engine.slab_overlap", slab_overlap_);
  s.put("engine.slab_dissipation", slab_dissipation_);
  s.put("engine.slab_contacts", std::vector<double>(slab_contacts_.begin(), slab_contacts_.end()));
  s.put("engine.wall",
        {wall_elastic_, wall_overlap_, wall_dissipation_, static_cast<double>(wall_contacts_)});
  s.put("engine.external", {ext_power_, ext_dissipation_, ext_elastic_});
  s.put("engine.account", {dissipated_, input_work_, exchanged_});
}

void Engine::restore_state(const StateMap& s) {
  const std::size_t n = g_.size();
  const std::optional<Region> now = region_from(s.vec("engine.region"));
  if (s.get("engine.dirty") == 0) {
    // Rebuild at the last build's positions and region: the same grid, the
    // same (identity) sort, the same list, flags, halo and near-wall set.
    const auto& p0 = s.vec("engine.position_at_build", 3 * n);
    const Grains at = g_;
    for (std::size_t i = 0; i < n; ++i) {
      g_.x[i] = p0[3 * i];
      g_.y[i] = p0[3 * i + 1];
      g_.z[i] = p0[3 * i + 2];
    }
    region_ = region_from(s.vec("engine.region_at_build"));
    regrained_ = true;  // no energy-account entry for this rebuild
    rebuild();
    if (g_.id != at.id)
      throw IoError(
          "checkpoint: the grains are not in the order of their last neighbour build (a "
          "checkpoint of another version?); run without --resume");
    g_.x = at.x;
    g_.y = at.y;
    g_.z = at.z;
    g_.vx = at.vx, g_.vy = at.vy, g_.vz = at.vz;
    g_.wx = at.wx, g_.wy = at.wy, g_.wz = at.wz;
  }
  region_ = now;
  time_ = s.get("engine.time");
  steps_ = static_cast<std::uint64_t>(s.get("engine.steps"));
  rebuilds_ = static_cast<std::uint64_t>(s.get("engine.rebuilds"));
  forces_valid_ = s.get("engine.forces_valid") != 0;
  kick_pending_ = false;
  const auto& w = s.vec("engine.wrench", 6 * n);
  wrench.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d) {
      wrench[i].f[d] = w[6 * i + d];
      wrench[i].t[d] = w[6 * i + 3 + d];
    }
  if (!dirty_) {
    const std::size_t ns = slab_elastic_.size();
    slab_elastic_ = s.vec("engine.slab_elastic", ns);
    slab_overlap_ = s.vec("engine.slab_overlap", ns);
    slab_dissipation_ = s.vec("engine.slab_dissipation", ns);
    const auto& c = s.vec("engine.slab_contacts", ns);
    slab_contacts_.assign(c.begin(), c.end());
  }
  const auto& wl = s.vec("engine.wall", 4);
  wall_elastic_ = wl[0], wall_overlap_ = wl[1], wall_dissipation_ = wl[2];
  wall_contacts_ = static_cast<std::size_t>(wl[3]);
  const auto& ex = s.vec("engine.external", 3);
  ext_power_ = ex[0], ext_dissipation_ = ex[1], ext_elastic_ = ex[2];
  const auto& ac = s.vec("engine.account", 3);
  dissipated_ = ac[0], input_work_ = ac[1], exchanged_ = ac[2];
}

}  // namespace sandfish::dem
