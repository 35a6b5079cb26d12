// Neighbour lists: the cell grid, the counting sort by cell, the half list
// (engine.hpp), and the broad phase for other contact layers.
#include <fmt/format.h>

#include <array>
#include <vector>

#include "sandfish/dem/engine_detail.hpp"
#include "sandfish/errors.hpp"
#include "sandfish/parallel.hpp"

namespace sandfish::dem {
using detail::kParallelMin;
using detail::store_fence;

void Engine::rebuild() {
  apply_pending_kick();
  const std::size_t n = g_.size();
  ++rebuilds_;
  // Energy moved in or out of the account by active-region changes: the
  // tracked energy of the grains whose flag changes and of their listed
  // pairs, just before (old list and flags) and after this rebuild, at the
  // same positions. Without grains changed from outside, the old list holds
  // every contact (no grain has moved more than half a skin).
  const bool account = !regrained_ && (region_ || region_at_build_);
  std::vector<std::uint8_t> changed;
  if (account) changed = activity_changes();
  const double e_before = account ? tracked_energy(changed.data()) : 0.0;
  // Every grain finite, inside the container and slow enough for the step;
  // otherwise the run stops here, naming the grain and the likely cause.
  check_grains();
  // Grid over the grains' bounding box; cells at least one cutoff wide, and
  // wider where the box is so large that the cells would outnumber the
  // grains by far (grains spread through a large container).
  double cell = 2.0 * r_max_ + p_.skin;
  const std::int64_t sn = static_cast<std::int64_t>(n);
  double lx = 1e300, ly = 1e300, lz = 1e300, hx = -1e300, hy = -1e300, hz = -1e300;
  // clang-format off
#pragma omp parallel for if (sn >= kParallelMin) reduction(min : lx, ly, lz) reduction(max : hx, hy, hz)
  // clang-format on
  for (std::int64_t i = 0; i < sn; ++i) {
    lx = std::min(lx, g_.x[i]);
    ly = std::min(ly, g_.y[i]);
    lz = std::min(lz, g_.z[i]);
    hx = std::max(hx, g_.x[i]);
    hy = std::max(hy, g_.y[i]);
    hz = std::max(hz, g_.z[i]);
  }
  double lo[3] = {lx, ly, lz}, hi[3] = {hx, hy, hz};
  if (n == 0)
    for (int d = 0; d < 3; ++d) lo[d] = hi[d] = 0;
  const double max_cells = 8.0 * static_cast<double>(n) + 4096;
  while ((std::floor((hi[0] - lo[0]) / cell) + 1) * (std::floor((hi[1] - lo[1]) / cell) + 1) *
             (std::floor((hi[2] - lo[2]) / cell) + 1) >
         max_cells)
    cell *= 1.25;
  int nc[3];
  for (int d = 0; d < 3; ++d) nc[d] = std::max(1, static_cast<int>((hi[d] - lo[d]) / cell) + 1);
  const std::size_t ncell = static_cast<std::size_t>(nc[0]) * nc[1] * nc[2];
  std::vector<std::uint32_t> cell_of(n), count(ncell + 1, 0);
#pragma omp parallel for schedule(static) if (sn >= kParallelMin)
  for (std::int64_t i = 0; i < sn; ++i) {
    const int ix = std::min(nc[0] - 1, static_cast<int>((g_.x[i] - lo[0]) / cell));
    const int iy = std::min(nc[1] - 1, static_cast<int>((g_.y[i] - lo[1]) / cell));
    const int iz = std::min(nc[2] - 1, static_cast<int>((g_.z[i] - lo[2]) / cell));
    cell_of[i] = (static_cast<std::uint32_t>(ix) * nc[1] + iy) * nc[2] + iz;
  }
  for (std::size_t i = 0; i < n; ++i) ++count[cell_of[i] + 1];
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
  // The contact history by grain id, before the order changes: from the old
  // list, or from a checkpoint; grains changed from outside start afresh.
  Carried carried;
  if (carry_pending_) {
    carried = std::move(*carry_pending_);
    carry_pending_.reset();
  } else if (has_history() && !regrained_) {
    carried = carry_from_list();
  }
  // Forces need no permuting: the force pass that follows every rebuild overwrites them.
  g_.permute(perm);
  if (account) {
    std::vector<std::uint8_t> now(n);
    for (std::size_t i = 0; i < n; ++i) now[i] = changed[perm[i]];
    changed.swap(now);
  }
  refresh_mass();
  mark_active();
  // Slabs: one per x cell.
  slab_start_.resize(nc[0] + 1);
  for (int s = 0; s <= nc[0]; ++s)
    slab_start_[s] = cell_start[static_cast<std::size_t>(s) * nc[1] * nc[2]];
  // Half neighbour list. Each grain's cell as its three indices, filled
  // slab by slab (no division per grain).
  cell_xyz_.resize(n);  // a member: no allocation from rebuild to rebuild
#pragma omp parallel for schedule(static) if (sn >= kParallelMin)
  for (int ix = 0; ix < nc[0]; ++ix)
    for (int iy = 0; iy < nc[1]; ++iy)
      for (int iz = 0; iz < nc[2]; ++iz) {
        const std::size_t c = (static_cast<std::size_t>(ix) * nc[1] + iy) * nc[2] + iz;
        for (std::uint32_t i = cell_start[c]; i < cell_start[c + 1]; ++i)
          cell_xyz_[i] = {static_cast<std::uint32_t>(ix), static_cast<std::uint32_t>(iy),
                          static_cast<std::uint32_t>(iz)};
      }
  // Forward stencil: own cell (j > i) and the 13 cells after it in x-major
  // order. Cells are stored z fastest, so the stencil's cells of one (x, y)
  // column are one run of grains: the own column from i + 1 to the end of the
  // cell above, and four whole columns of three cells, (0, 1), (1, -1),
  // (1, 0), (1, 1). Each run is visited in storage order, which is the order
  // of the 14 cells one by one.
  constexpr int kColumns[5][2] = {{0, 0}, {0, 1}, {1, -1}, {1, 0}, {1, 1}};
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
#pragma omp parallel for schedule(static) if (sn >= kParallelMin)
    for (std::int64_t i = 0; i < sn; ++i)
      near[i] = act[i] || (X[i] > region_->lo[0] - c && X[i] < region_->hi[0] + c &&
                           Y[i] > region_->lo[1] - c && Y[i] < region_->hi[1] + c &&
                           Z[i] > region_->lo[2] - c && Z[i] < region_->hi[2] + c);
  }
  const bool all = !region_;
  // Grain i's partners, appended in ascending order to out from out[cnt]
  // on (out grows as needed); returns the new count. A pair is listed where
  // its distance² is below (r_i + r_j + skin)², computed as
  // fma(dz, dz, fma(dx, dx, dy·dy)) against ((r_i + r_j) + skin)², the
  // contraction GCC makes of dx·dx + dy·dy + dz·dz. With AVX-512 eight
  // candidates are tested at once and the partners compress-stored, the
  // same comparisons on the same values.
  auto visit = [&](std::uint32_t i, std::vector<std::uint32_t>& out, std::size_t cnt) {
    const std::array<std::uint32_t, 3> c = cell_xyz_[i];
    const int ix = static_cast<int>(c[0]), iy = static_cast<int>(c[1]), iz = static_cast<int>(c[2]);
    const int z0 = std::max(iz - 1, 0), z1 = std::min(iz + 1, nc[2] - 1);
    const double xi = X[i], yi = Y[i], zi = Z[i], ri = R[i];
    const bool any = all || act[i];
    for (int k = 0; k < 5; ++k) {
      const int jx = ix + kColumns[k][0], jy = iy + kColumns[k][1];
      if (jx >= nc[0] || jy < 0 || jy >= nc[1]) continue;
      const std::uint32_t column = (static_cast<std::uint32_t>(jx) * nc[1] + jy) * nc[2];
      const std::uint32_t j0 = k == 0 ? i + 1 : cell_start[column + z0];
      const std::uint32_t j1 = cell_start[column + z1 + 1];
      if (j0 >= j1) continue;
      if (out.size() < cnt + (j1 - j0)) out.resize(std::max(2 * out.size(), cnt + (j1 - j0)));
#if defined(__AVX512F__) && defined(__AVX512VL__) && defined(__AVX512BW__)
      const __m512d vx = _mm512_set1_pd(xi), vy = _mm512_set1_pd(yi), vz = _mm512_set1_pd(zi);
      const __m512d vr = _mm512_set1_pd(ri), vs = _mm512_set1_pd(skin);
      const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
      std::uint32_t* o = out.data();
      for (std::uint32_t j = j0; j < j1; j += 8) {
        const __mmask8 m = detail::first_lanes(j1 - j);
        const __m512d dx = _mm512_sub_pd(vx, _mm512_maskz_loadu_pd(m, X + j));
        const __m512d dy = _mm512_sub_pd(vy, _mm512_maskz_loadu_pd(m, Y + j));
        const __m512d dz = _mm512_sub_pd(vz, _mm512_maskz_loadu_pd(m, Z + j));
        const __m512d d2 = _mm512_fmadd_pd(dz, dz, _mm512_fmadd_pd(dx, dx, _mm512_mul_pd(dy, dy)));
        const __m512d cut = _mm512_add_pd(_mm512_add_pd(vr, _mm512_maskz_loadu_pd(m, R + j)), vs);
        __mmask8 hit = _mm512_mask_cmp_pd_mask(m, d2, _mm512_mul_pd(cut, cut), _CMP_LT_OQ);
        if (!any) {
          const __m128i a = _mm_maskz_loadu_epi8(m, act + j);
          hit &= static_cast<__mmask8>(_mm_test_epi8_mask(a, a));
        }
        _mm256_mask_compressstoreu_epi32(
            o + cnt, hit, _mm256_add_epi32(_mm256_set1_epi32(static_cast<int>(j)), lane));
        cnt += static_cast<std::size_t>(__builtin_popcount(hit));
      }
#else
      for (std::uint32_t j = j0; j < j1; ++j) {
        const double dx = xi - X[j], dy = yi - Y[j], dz = zi - Z[j];
        const double cut = ri + R[j] + skin;
        if (dx * dx + dy * dy + dz * dz < cut * cut && (any || act[j])) out[cnt++] = j;
      }
#endif
    }
    return cnt;
  };
  // One distance pass over the grains that can own a pair (all of them, or
  // those near the region), split evenly between the threads: each appends its
  // grains' partners, in grain order, to its own buffer (kept from rebuild to
  // rebuild), and the buffers are then copied into place. The list is the
  // same for any number of threads.
  std::vector<std::uint32_t> owners;
  if (!all) {
    owners.reserve(active_idx_.size());
    for (std::size_t i = 0; i < n; ++i)
      if (near[i]) owners.push_back(static_cast<std::uint32_t>(i));
  }
  const std::int64_t no =
      all ? static_cast<std::int64_t>(n) : static_cast<std::int64_t>(owners.size());
  const std::uint32_t* own = owners.data();
  nbr_start_.assign(n + 1, 0);
  const int nt = no >= kParallelMin ? max_threads() : 1;
  if (static_cast<int>(list_part_.size()) < nt) list_part_.resize(nt);
  std::vector<std::size_t> filled(nt, 0);
  std::vector<std::int64_t> first(nt, -1);
#pragma omp parallel num_threads(nt) if (nt > 1)
  {
    const int t = thread_num();
    std::vector<std::uint32_t>& out = list_part_[t];
    std::size_t cnt = 0;
#pragma omp for schedule(static)
    for (std::int64_t q = 0; q < no; ++q) {
      const std::uint32_t i = all ? static_cast<std::uint32_t>(q) : own[q];
      if (first[t] < 0) first[t] = i;
      const std::size_t k0 = cnt;
      cnt = visit(i, out, cnt);
      nbr_start_[i + 1] = static_cast<std::uint32_t>(cnt - k0);
    }
    filled[t] = cnt;
  }
  for (std::size_t i = 0; i < n; ++i) nbr_start_[i + 1] += nbr_start_[i];
  nbr_.resize(nbr_start_[n]);
  for (int t = 0; t < nt; ++t)
    if (first[t] >= 0)
      std::copy(list_part_[t].begin(), list_part_[t].begin() + filled[t],
                nbr_.begin() + nbr_start_[first[t]]);
  near_wall_.clear();
  for (std::size_t i = 0; i < n; ++i) {
    if (!act[i]) continue;
    const double reach = g_.r[i] + p_.skin;
    if (g_.z[i] < reach || g_.x[i] < reach || p_.box[0] - g_.x[i] < reach || g_.y[i] < reach ||
        p_.box[1] - g_.y[i] < reach)
      near_wall_.push_back(static_cast<std::uint32_t>(i));
  }
  // Each slab's near-wall grains and active grains, for a force pass that
  // sweeps: where slab s starts in near_wall_ and active_idx_ (both in grain order).
  auto by_slab = [&](const std::vector<std::uint32_t>& grains, std::vector<std::uint32_t>& at) {
    at.resize(slab_start_.size());
    for (std::size_t s = 0; s < slab_start_.size(); ++s)
      at[s] = static_cast<std::uint32_t>(
          std::lower_bound(grains.begin(), grains.end(), slab_start_[s]) - grains.begin());
  };
  by_slab(near_wall_, wall_slab_);
  by_slab(active_idx_, active_slab_);
  owner_.resize(nbr_.size());
#pragma omp parallel for schedule(static) if (nt > 1) num_threads(nt)
  for (std::int64_t q = 0; q < no; ++q) {
    const std::uint32_t i = all ? static_cast<std::uint32_t>(q) : own[q];
    for (std::uint32_t k = nbr_start_[i]; k < nbr_start_[i + 1]; ++k) owner_[k] = i;
  }
  if (has_history()) carry_to_list(carried);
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
  if (account) exchanged_ += tracked_energy(changed.data()) - e_before;
}

void Engine::check_grains() const {
  const std::size_t n = g_.size();
  const double* X = g_.x.data();
  const double* Y = g_.y.data();
  const double* Z = g_.z.data();
  auto where = [&](std::size_t i) {
    const double v = std::sqrt(g_.vx[i] * g_.vx[i] + g_.vy[i] * g_.vy[i] + g_.vz[i] * g_.vz[i]);
    return fmt::format("grain {} (radius {:.3g} m) at [{:.4g}, {:.4g}, {:.4g}] m, speed {:.3g} m/s",
                       g_.id[i], g_.r[i], X[i], Y[i], Z[i], v);
  };
  const double L[3] = {p_.box[0], p_.box[1], p_.box[2]};
  // A grain may move at most this far per step (a fifth of the smallest
  // radius): faster, its contacts are not resolved and it can pass through
  // a grain or a wall.
  const double r_min = r_min_;
  const double v_max = 0.2 * r_min / p_.dt;
  // The threads look for a grain that fails; only then does the loop below
  // run, one grain after another, to name the first.
  const std::int64_t sn = static_cast<std::int64_t>(n);
  bool bad = false;
#pragma omp parallel for schedule(static) if (sn >= kParallelMin) reduction(|| : bad)
  for (std::int64_t i = 0; i < sn; ++i) {
    const double v2 = g_.vx[i] * g_.vx[i] + g_.vy[i] * g_.vy[i] + g_.vz[i] * g_.vz[i];
    const double w2 = g_.wx[i] * g_.wx[i] + g_.wy[i] * g_.wy[i] + g_.wz[i] * g_.wz[i];
    const double r = g_.r[i];
    bad = bad || !std::isfinite(X[i] + Y[i] + Z[i] + v2 + w2 + r) || v2 > v_max * v_max ||
          (p_.walls && (Z[i] > height_limit_ || Z[i] < -r || X[i] < -r || X[i] > L[0] + r ||
                        Y[i] < -r || Y[i] > L[1] + r));
  }
  if (!bad) return;
  for (std::size_t i = 0; i < n; ++i) {
    const double v2 = g_.vx[i] * g_.vx[i] + g_.vy[i] * g_.vy[i] + g_.vz[i] * g_.vz[i];
    const double w2 = g_.wx[i] * g_.wx[i] + g_.wy[i] * g_.wy[i] + g_.wz[i] * g_.wz[i];
    if (!std::isfinite(X[i] + Y[i] + Z[i] + v2 + w2 + g_.r[i]))
      throw InstabilityError(fmt::format(
          "{} has a non-finite position, velocity or spin: the integration blew up (a time "
          "step too long for the contact stiffness, a huge initial overlap or speed) or the "
          "input held a NaN; lower time.dt or use dt: auto, and check the grains' input",
          where(i)));
    if (p_.walls) {
      const double r = g_.r[i];
      if (Z[i] > height_limit_)
        throw InstabilityError(fmt::format(
            "{} left the container through the open top: it rose above {:.3g} m, ten times "
            "the container's height and the initial pile's; something gave it far more energy "
            "than the bed can (two grains at one position or a large initial overlap, an "
            "initial speed, or an unstable time step)",
            where(i), height_limit_));
      const bool floor = Z[i] < -r;
      if (floor || X[i] < -r || X[i] > L[0] + r || Y[i] < -r || Y[i] > L[1] + r)
        throw InstabilityError(fmt::format(
            "{} left the container through {}: it crossed the wall within a few steps, so it "
            "moves too fast for the time step (or started outside the container); raise "
            "time.impact_speed above its speed or lower time.dt, and check the container size "
            "against the grains",
            where(i), floor ? "the floor" : "a side wall"));
    }
    if (v2 > v_max * v_max)
      throw InstabilityError(fmt::format(
          "{} moves {:.2g} of the smallest radius per step (at most 0.2 resolves its "
          "contacts): a speed far beyond the time step's (an initial speed, two grains at one "
          "position or a large initial overlap, or an unstable step); raise time.impact_speed "
          "to at least that speed or lower time.dt",
          where(i), std::sqrt(v2) * p_.dt / r_min));
  }
}

namespace {
constexpr int kCarried = 7;  // xi (3), roll (3), energy
bool touching(const contact::History& h) {
  return h.energy != 0 || h.xi[0] != 0 || h.xi[1] != 0 || h.xi[2] != 0 || h.roll[0] != 0 ||
         h.roll[1] != 0 || h.roll[2] != 0;
}
// h as seen from the other grain of the pair: the tangential displacement
// changes sign, the rolling one does not (both n and the relative spin do).
void put(std::vector<double>& v, const contact::History& h, double sign) {
  for (int d = 0; d < 3; ++d) v.push_back(sign * h.xi[d]);
  for (int d = 0; d < 3; ++d) v.push_back(h.roll[d]);
  v.push_back(h.energy);
}
contact::History get(const double* v, double sign) {
  contact::History h;
  for (int d = 0; d < 3; ++d) {
    h.xi[d] = sign * v[d];
    h.roll[d] = v[3 + d];
  }
  h.energy = v[6];
  return h;
}
}  // namespace

Engine::Carried Engine::carry_from_list() const {
  Carried c;
  if (hist_.size() == nbr_.size() && owner_.size() == nbr_.size())
    for (std::size_t k = 0; k < nbr_.size(); ++k) {
      if (!touching(hist_[k])) continue;
      const std::uint32_t I = g_.id[owner_[k]], J = g_.id[nbr_[k]];
      c.pairs.push_back(std::min(I, J));
      c.pairs.push_back(std::max(I, J));
      put(c.pairs, hist_[k], I < J ? 1.0 : -1.0);
    }
  if (wall_hist_.size() == 5 * near_wall_.size())
    for (std::size_t q = 0; q < near_wall_.size(); ++q)
      for (int w = 0; w < 5; ++w) {
        if (!touching(wall_hist_[5 * q + w])) continue;
        c.walls.push_back(g_.id[near_wall_[q]]);
        c.walls.push_back(w);
        put(c.walls, wall_hist_[5 * q + w], 1.0);
      }
  return c;
}

void Engine::carry_to_list(const Carried& c) {
  hist_.assign(nbr_.size(), contact::History{});
  hist_next_.assign(nbr_.size(), contact::History{});
  wall_hist_.assign(5 * near_wall_.size(), contact::History{});
  wall_hist_next_.assign(5 * near_wall_.size(), contact::History{});
  const std::size_t n = g_.size();
  if (n == 0 || (c.pairs.empty() && c.walls.empty())) return;
  std::uint32_t top = 0;
  for (const std::uint32_t id : g_.id) top = std::max(top, id);
  // The carried pairs as a CSR table over the lower id.
  constexpr std::size_t kRec = 2 + kCarried;
  const std::size_t np = c.pairs.size() / kRec;
  std::vector<std::uint32_t> start(top + 2, 0), entry(np);
  for (std::size_t e = 0; e < np; ++e) {
    const double lo = c.pairs[e * kRec];
    if (lo >= 0 && lo <= top) ++start[static_cast<std::uint32_t>(lo) + 1];
  }
  for (std::uint32_t i = 0; i <= top; ++i) start[i + 1] += start[i];
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t e = 0; e < np; ++e) {
      const double lo = c.pairs[e * kRec];
      if (lo >= 0 && lo <= top)
        entry[fill[static_cast<std::uint32_t>(lo)]++] = static_cast<std::uint32_t>(e);
    }
  }
  for (std::size_t k = 0; k < nbr_.size() && np > 0; ++k) {
    const std::uint32_t I = g_.id[owner_[k]], J = g_.id[nbr_[k]];
    const std::uint32_t lo = std::min(I, J), hi = std::max(I, J);
    for (std::uint32_t e = start[lo]; e < start[lo + 1]; ++e) {
      const double* rec = &c.pairs[entry[e] * kRec];
      if (rec[1] != hi) continue;
      hist_[k] = get(rec + 2, I < J ? 1.0 : -1.0);
      break;
    }
  }
  const std::size_t nw = c.walls.size() / kRec;
  if (nw == 0) return;
  std::vector<std::int64_t> slot(top + 1, -1);
  for (std::size_t q = 0; q < near_wall_.size(); ++q) slot[g_.id[near_wall_[q]]] = q;
  for (std::size_t e = 0; e < nw; ++e) {
    const double* rec = &c.walls[e * kRec];
    if (!(rec[0] >= 0 && rec[0] <= top && rec[1] >= 0 && rec[1] < 5)) continue;
    const std::int64_t q = slot[static_cast<std::uint32_t>(rec[0])];
    if (q >= 0) wall_hist_[5 * q + static_cast<int>(rec[1])] = get(rec + 2, 1.0);
  }
}

void Engine::grains_in_box(const std::array<double, 3>& lo, const std::array<double, 3>& hi,
                           std::vector<std::uint32_t>& out) {
  run_due_sweep();  // the grains of this step, not of the last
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
  // Cells are stored z fastest: the box's cells of one (x, y) column are one
  // run of grains. The positions are the records' while g_ lags them (between
  // the sweep and a reader's sync_soa()).
  auto scan = [&](auto&& pos) {
    for (int ix = c0[0]; ix <= c1[0]; ++ix)
      for (int iy = c0[1]; iy <= c1[1]; ++iy) {
        const std::size_t column = (static_cast<std::size_t>(ix) * grid_nc_[1] + iy) * grid_nc_[2];
        const std::uint32_t i1 = cell_start_[column + c1[2] + 1];
        for (std::uint32_t i = cell_start_[column + c0[2]]; i < i1; ++i) {
          const double x = pos(i, 0), y = pos(i, 1), z = pos(i, 2);
          if (x >= lo[0] && x <= hi[0] && y >= lo[1] && y <= hi[1] && z >= lo[2] && z <= hi[2])
            out.push_back(i);
        }
      }
  };
  if (soa_stale_) {
    const Sphere* S = sph_.data();
    scan([S](std::uint32_t i, int d) { return d == 0 ? S[i].x : d == 1 ? S[i].y : S[i].z; });
  } else {
    const double* P[3] = {g_.x.data(), g_.y.data(), g_.z.data()};
    scan([&P](std::uint32_t i, int d) { return P[d][i]; });
  }
}

}  // namespace sandfish::dem
