// The engine: construction, the grains' masses, the energy account, thermo and
// checkpoint state. The step itself is split by concern: neighbours.cpp,
// active_region.cpp, integrator.cpp (packing, kicks, drift), pair_kernel.cpp,
// walls.cpp.
#include <numbers>

#include "sandfish/dem/engine_detail.hpp"

namespace sandfish::dem {
using detail::kParallelMin;
using detail::store_fence;

Engine::Engine(const EngineParams& params, Grains grains) : p_(params), g_(std::move(grains)) {
  invalidate();
}

void Engine::invalidate() {
  apply_pending_kick();
  dirty_ = true;
  regrained_ = true;
  forces_valid_ = false;
  packed_ = false;
  rec_valid_ = false;
  const std::size_t n = g_.size();
  wrench.assign(n, Wrench{});
  refresh_mass();
  double top = p_.box[2];
  for (std::size_t i = 0; i < n; ++i)
    if (std::isfinite(g_.z[i])) top = std::max(top, g_.z[i]);
  height_limit_ = 10 * top;
}

void Engine::refresh_mass() {
  const std::size_t n = g_.size();
  mass.resize(n);
  inv_mass.resize(n);
  inv_inertia.resize(n);
  double r_max = 0, r_min = n ? 1e300 : 0;
  const std::int64_t sn = static_cast<std::int64_t>(n);
  // clang-format off
#pragma omp parallel for if (sn >= kParallelMin) reduction(max : r_max) reduction(min : r_min)
  // clang-format on
  for (std::int64_t i = 0; i < sn; ++i) {
    const double r = g_.r[i];
    const double m = p_.density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
    mass[i] = m;
    inv_mass[i] = 1.0 / m;
    inv_inertia[i] = 1.0 / (0.4 * m * r * r);
    r_max = std::max(r_max, r);
    r_min = std::min(r_min, r);
  }
  r_max_ = r_max;
  r_min_ = r_min;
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
  if (has_history()) {
    // What the next rebuild carries: nothing when grains were changed from outside.
    const Carried c = regrained_ ? Carried{} : carry_from_list();
    s.put("engine.history_pairs", c.pairs);
    s.put("engine.history_walls", c.walls);
  }
}

void Engine::restore_state(const StateMap& s) {
  sync_soa();
  rec_valid_ = false;  // g_ is set below: the records are made from it
  const std::size_t n = g_.size();
  const std::optional<Region> now = region_from(s.vec("engine.region"));
  if (has_history())
    carry_pending_ = Carried{s.vec("engine.history_pairs"), s.vec("engine.history_walls")};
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
