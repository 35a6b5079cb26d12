// Velocity Verlet: the packed copies the force kernels read, the half-kicks
// (the second deferred into the next sweep) and the drift.
#include <exception>
#include <stdexcept>

#include "sandfish/dem/engine_detail.hpp"
#include "sandfish/parallel.hpp"
#include "sandfish/wall_clock.hpp"

namespace sandfish::dem {
using detail::kParallelMin;
using detail::mul_add;
using detail::store_fence;

// How many grains ahead the sweep of an active region prefetches (16 and 32
// measured alike, docs/benchmark.md).
constexpr std::int64_t kSweepAhead = 16;

inline void Engine::pack_one(std::int64_t i) {
  const double gx = p_.gravity[0], gy = p_.gravity[1], gz = p_.gravity[2];
  const double m = mass[i];
#if defined(__AVX512F__)
  // Streaming stores for the sphere and motion copies: the force pass reads
  // them only after the whole sweep, long after they would have left the
  // cache, so they need not be read first. The wrench, which the force pass
  // reads and writes, takes an ordinary full-line store: measured faster
  // (docs/benchmark.md, 'This host'; 19.0 -> 12.5 ns per grain-step for the
  // sweep on 1 thread, 9.8 -> 8.0 on 2), with the pair phase unchanged.
  _mm256_stream_pd(&sph_[i].x, _mm256_set_pd(g_.r[i], g_.z[i], g_.y[i], g_.x[i]));
  _mm512_stream_pd(&mot_[i].vx,
                   _mm512_set_pd(0, g_.wz[i], g_.wy[i], g_.wx[i], m, g_.vz[i], g_.vy[i], g_.vx[i]));
  _mm512_store_pd(wrench[i].f, _mm512_set_pd(0, 0, 0, 0, 0, m * gz, m * gy, m * gx));
#else
  sph_[i] = {g_.x[i], g_.y[i], g_.z[i], g_.r[i]};
  mot_[i] = {g_.vx[i], g_.vy[i], g_.vz[i], m, g_.wx[i], g_.wy[i], g_.wz[i]};
  wrench[i] = Wrench{{m * gx, m * gy, m * gz}, {0, 0, 0}};
#endif
}

void Engine::pack() {
  refuse_if_preswept();  // the records hold the next step's state
  run_due_sweep();       // a caller other than compute_forces(), which takes it into the pass
  const std::int64_t n = static_cast<std::int64_t>(g_.size());
  const double gx = p_.gravity[0], gy = p_.gravity[1], gz = p_.gravity[2];
  if (!packed_) {
    apply_pending_kick();  // and g_ brought up to date: the records are made from it
    rec_valid_ = true;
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
  // The frozen grains that share a pair with an active one start from their
  // weight too (each grain its own wrench: any split gives the same bits).
  const std::int64_t nh = static_cast<std::int64_t>(halo_.size());
  const std::uint32_t* halo = halo_.data();
#pragma omp parallel for schedule(static) if (nh >= kParallelMin)
  for (std::int64_t q = 0; q < nh; ++q) {
    const std::uint32_t i = halo[q];
    wrench[i] = Wrench{{mass[i] * gx, mass[i] * gy, mass[i] * gz}, {0, 0, 0}};
  }
}

inline void Engine::half_kick(std::int64_t i, double h) {
  const double im = inv_mass[i], ii = inv_inertia[i];
  const Wrench& w = wrench[i];
  g_.vx[i] = mul_add(h * w.f[0], im, g_.vx[i]);
  g_.vy[i] = mul_add(h * w.f[1], im, g_.vy[i]);
  g_.vz[i] = mul_add(h * w.f[2], im, g_.vz[i]);
  g_.wx[i] = mul_add(h * w.t[0], ii, g_.wx[i]);
  g_.wy[i] = mul_add(h * w.t[1], ii, g_.wy[i]);
  g_.wz[i] = mul_add(h * w.t[2], ii, g_.wz[i]);
}

// Grain i's squared displacement since the last rebuild, at (x, y, z); a
// non-finite position counts as infinitely far, so that it forces a rebuild,
// whose checks stop the run.
inline double Engine::moved2(std::int64_t i, double x, double y, double z) const {
  const double dx = x - x0_[i], dy = y - y0_[i], dz = z - z0_[i];
  const double d2 = dx * dx + dy * dy + dz * dz;
  return d2 == d2 ? d2 : HUGE_VAL;
}

// One compiled body for begin_step()'s sweep and the force pass that sweeps
// (pair_kernel.cpp): not inlined, so that both round alike by construction.
__attribute__((noinline)) double Engine::sweep_records(std::int64_t q0, std::int64_t q1,
                                                       bool pending, const std::uint32_t* idx) {
  const double h = 0.5 * p_.dt, dt = p_.dt;
  const double gx = p_.gravity[0], gy = p_.gravity[1], gz = p_.gravity[2];
  double maxd2 = 0;
  for (std::int64_t q = q0; q < q1; ++q) {
    const std::int64_t i = idx ? idx[q] : q;
    if (idx && q + kSweepAhead < q1) {
      // The active grains lie in short runs (about 2,250 of 18 grains in a
      // paper swim), too short for the hardware prefetchers: fetch the lines
      // of the grain kSweepAhead places on (docs/benchmark.md).
      const std::uint32_t j = idx[q + kSweepAhead];
      __builtin_prefetch(&sph_[j], 1, 3);
      __builtin_prefetch(&mot_[j], 1, 3);
      __builtin_prefetch(&wrench[j], 1, 3);
      __builtin_prefetch(&x0_[j], 0, 3);
      __builtin_prefetch(&y0_[j], 0, 3);
      __builtin_prefetch(&z0_[j], 0, 3);
      __builtin_prefetch(&inv_mass[j], 0, 3);
      __builtin_prefetch(&inv_inertia[j], 0, 3);
    }
    const double im = inv_mass[i], ii = inv_inertia[i];
    Wrench& w = wrench[i];
    Motion& v = mot_[i];
    Sphere& x = sph_[i];
    for (int k = pending ? 0 : 1; k < 2; ++k) {
      v.vx = mul_add(h * w.f[0], im, v.vx);
      v.vy = mul_add(h * w.f[1], im, v.vy);
      v.vz = mul_add(h * w.f[2], im, v.vz);
      v.wx = mul_add(h * w.t[0], ii, v.wx);
      v.wy = mul_add(h * w.t[1], ii, v.wy);
      v.wz = mul_add(h * w.t[2], ii, v.wz);
    }
    x.x = mul_add(dt, v.vx, x.x);
    x.y = mul_add(dt, v.vy, x.y);
    x.z = mul_add(dt, v.vz, x.z);
    maxd2 = std::max(maxd2, moved2(i, x.x, x.y, x.z));
    const double m = v.m;
    w = Wrench{{m * gx, m * gy, m * gz}, {0, 0, 0}};
  }
  return maxd2;
}

void Engine::begin_step() {
  if (preswept_) {
    // The last force pass swept the grains already (presweep_next()).
    preswept_ = false;
    const double t1 = wall_seconds();
    if (dirty_ || presweep_maxd2_ > 0.25 * p_.skin * p_.skin) {
      rebuild();
      times_.neighbor += wall_seconds() - t1;
    }
    return;
  }
  // Velocity Verlet needs F(t) for the first half-kick (a pass that sweeps,
  // if asked for, is the next one: this step's).
  if (!forces_valid_) {
    const bool ask = presweep_next_;
    presweep_next_ = false;
    compute_forces();
    presweep_next_ = ask;
  }
  // The sweep is left to the force pass, slab by slab just before the pairs
  // that read it, when it would be done in the records (below) and the pass
  // is not asked to do the next step's too (presweep_next()): the same
  // operations on the same values. If the drift then calls for a rebuild,
  // the pass is done again after it (compute_forces()).
  if (sweep_in_records() && rec_valid_ && !presweep_next_ && slab_start_.size() > 1) {
    sweep_due_ = true;
    sweep_pending_ = kick_pending_;
    kick_pending_ = false;
    packed_ = true;  // the pass's sweep packs the moving grains as it moves them
    return;
  }
  sweep_now();
}

void Engine::run_due_sweep() const {
  if (!sweep_due_) return;
  // Logically const: the step's sweep, as begin_step() would have done it.
  auto* self = const_cast<Engine*>(this);
  sweep_due_ = false;
  self->kick_pending_ = sweep_pending_;
  self->sweep_now();
}

void Engine::sweep_now() {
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
  const bool fuse = sweep_in_records();
  // The last step's second half-kick, if deferred, then this step's first.
  const bool pending = kick_pending_;
  kick_pending_ = false;
  if (fuse && rec_valid_) {
    // The records hold every grain's state: kick and drift the active grains
    // there, read and written in place (motion and wrench one line each,
    // sphere half a line), and leave g_ to sync_soa(). The same operations on
    // the same values as below, so the same bits. (424 -> about 360 bytes a
    // grain-step: docs/benchmark.md.) Each thread its share, as a static
    // schedule would cut it.
#pragma omp parallel if (na >= kParallelMin) reduction(max : maxd2)
    {
      const std::int64_t nt = team_size(), t = thread_num();
      maxd2 = std::max(maxd2,
                       sweep_records(na * t / nt, na * (t + 1) / nt, pending, all ? nullptr : idx));
    }
    soa_stale_ = true;
  } else {
    sync_soa();
#pragma omp parallel if (na >= kParallelMin) reduction(max : maxd2)
    {
#pragma omp for schedule(static)
      for (std::int64_t q = 0; q < na; ++q) {
        const std::int64_t i = all ? q : idx[q];
        if (pending) half_kick(i, h);
        half_kick(i, h);
        g_.x[i] = mul_add(dt, g_.vx[i], g_.x[i]);
        g_.y[i] = mul_add(dt, g_.vy[i], g_.y[i]);
        g_.z[i] = mul_add(dt, g_.vz[i], g_.z[i]);
        if (!dirty_) maxd2 = std::max(maxd2, moved2(i, g_.x[i], g_.y[i], g_.z[i]));
        if (fuse) pack_one(i);
      }
      if (fuse) store_fence();
    }
    if (fuse) rec_valid_ = true;  // the moving grains repacked, the frozen ones unchanged
  }
  packed_ = fuse;  // either way the records now hold the moved grains
  const double t1 = wall_seconds();
  times_.integrate += t1 - t0;
  if (dirty_ || maxd2 > 0.25 * p_.skin * p_.skin) {
    rebuild();
    times_.neighbor += wall_seconds() - t1;
  }
}

void Engine::compute_forces() { compute_forces(std::function<void()>{}); }

double Engine::compute_forces(const std::function<void()>& alongside) {
  if (dirty_) rebuild();
  // What the task throws is kept, and rethrown once the pass is complete.
  std::exception_ptr failed;
  double task_s = 0;
  std::function<void()> task;  // only when there is one: the plain pass builds nothing
  if (alongside)
    task = [&] {
      const double t0 = wall_seconds();
      try {
        alongside();
      } catch (...) {
        failed = std::current_exception();
      }
      task_s = wall_seconds() - t0;
    };
  double t0 = wall_seconds();
  bool task_in_pass = true;  // t1 - t0 holds the task's time (not the pass done again)
  // This step's sweep in this pass (begin_step() left it): taken before
  // pack(), which would otherwise do it first.
  const bool sweep_first = sweep_due_;
  sweep_due_ = false;
  pack();  // also sets the wrenches to the weight
  // The next step's sweep in this pass (presweep_next()): every grain's
  // records current, no deferred kick, no region, no task.
  const bool presweep = presweep_next_ && !task && !region_ && rec_valid_ && !kick_pending_ &&
                        sweep_in_records() && !sweep_first;
  presweep_next_ = false;
  // The pass's per-slab sums (their count changes at a rebuild), and the
  // wall contacts, which it adds slab by slab once a slab's pairs are done.
  auto prepare = [&] {
    const std::size_t ns = slab_start_.empty() ? 0 : slab_start_.size() - 1;
    wall_sums_.resize(p_.walls ? near_wall_.size() : 0);
    slab_maxd2_.assign(ns, 0.0);
    slab_wall_s_.assign(ns, 0.0);
    slab_sweep_s_.assign(ns, 0.0);
  };
  // Thread-seconds, as the pass's share of wall time on its team.
  const double share = 1.0 / pass_threads();
  auto in_pass = [&](const std::vector<double>& slab_s) {
    double sum = 0;
    for (const double x : slab_s) sum += x;
    return sum * share;
  };
  prepare();
  pair_forces(task ? &task : nullptr, presweep, sweep_first);
  double t1 = wall_seconds();
  // The pass's wall contacts and sweep, moved to their phases.
  double inside = in_pass(slab_wall_s_);
  times_.wall += inside;
  if (sweep_first) {
    // The records now hold the moved grains (g_ lags them), as after
    // begin_step()'s own sweep.
    soa_stale_ = true;
    double maxd2 = 0;
    for (const double d2 : slab_maxd2_) maxd2 = std::max(maxd2, d2);
    const double sweep_s = in_pass(slab_sweep_s_);
    times_.integrate += sweep_s;
    inside += sweep_s;
    if (maxd2 > 0.25 * p_.skin * p_.skin) {
      // A grain moved beyond half a skin: the pass may have missed a contact.
      // Rebuild, as begin_step() would have after the sweep, and do the pass
      // again (its task has run; its wall contacts are done again too).
      times_.pair += t1 - t0 - task_s - inside;
      rebuild();
      t0 = wall_seconds();
      times_.neighbor += t0 - t1;
      task_in_pass = false;
      pack();
      prepare();
      pair_forces(nullptr, false, false);
      t1 = wall_seconds();
      inside = in_pass(slab_wall_s_);
      times_.wall += inside;
    }
  }
  if (presweep) {
    presweep_maxd2_ = 0;
    for (const double d2 : slab_maxd2_) presweep_maxd2_ = std::max(presweep_maxd2_, d2);
    const double sweep_s = in_pass(slab_sweep_s_);
    times_.integrate += sweep_s;
    inside += sweep_s;
  }
  sum_walls();  // zero without walls
  times_.pair += t1 - t0 - (task_in_pass ? task_s : 0) - inside;
  ext_power_ = ext_dissipation_ = ext_elastic_ = 0;
  if (presweep) {
    // The grains are now between this step and the next (preswept()): the
    // records hold their new state, g_ lags, the next begin_step() only
    // checks for a rebuild, and finish_step() defers no kick.
    preswept_ = true;
    soa_stale_ = true;
    packed_ = true;
    forces_valid_ = false;
  } else {
    forces_valid_ = true;
  }
  if (failed) std::rethrow_exception(failed);
  return task_s;
}

void Engine::refuse_if_preswept() const {
  if (preswept_)
    throw std::logic_error(
        "the grains were read, or their forces computed, between a force pass that swept them "
        "and the next step (Engine::presweep_next)");
}

void Engine::sync_soa() const {
  refuse_if_preswept();
  run_due_sweep();
  if (!soa_stale_) return;
  // Logically const: g_ catches up with the records, the state is the same.
  auto* self = const_cast<Engine*>(this);
  soa_stale_ = false;
  const double t0 = wall_seconds();
  const std::int64_t n = static_cast<std::int64_t>(g_.size());
  // The grains the sweeps moved: the active ones of the last rebuild (a change
  // of region since then takes the other path until the next one).
  const bool all = !region_at_build_;
  const std::int64_t na = all ? n : static_cast<std::int64_t>(active_idx_.size());
  const std::uint32_t* idx = active_idx_.data();
  Grains& g = self->g_;
#pragma omp parallel for schedule(static) if (na >= kParallelMin)
  for (std::int64_t q = 0; q < na; ++q) {
    const std::int64_t i = all ? q : idx[q];
    const Sphere& x = sph_[i];
    const Motion& v = mot_[i];
    g.x[i] = x.x, g.y[i] = x.y, g.z[i] = x.z;
    g.vx[i] = v.vx, g.vy[i] = v.vy, g.vz[i] = v.vz;
    g.wx[i] = v.wx, g.wy[i] = v.wy, g.wz[i] = v.wz;
  }
  self->times_.integrate += wall_seconds() - t0;
}

void Engine::apply_pending_kick() const {
  sync_soa();
  if (!kick_pending_) return;
  // Logically const: the state is the same velocity-Verlet step either way.
  auto* self = const_cast<Engine*>(this);
  self->kick_pending_ = false;
  rec_valid_ = false;  // the records lack this kick: the next sweep repacks them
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
  kick_pending_ = !preswept_;
  // The energy account: the powers of this step's force pass over the step.
  double diss = wall_dissipation_ + ext_dissipation_;
  for (const double d : slab_dissipation_) diss += d;
  dissipated_ += p_.dt * diss;
  input_work_ += p_.dt * ext_power_;
  if (has_history()) {  // this pass's contact history becomes the committed one
    hist_.swap(hist_next_);
    wall_hist_.swap(wall_hist_next_);
  }
  time_ += p_.dt;
  ++steps_;
}

void Engine::step() {
  begin_step();
  compute_forces();
  finish_step();
}

}  // namespace sandfish::dem
