// The active region (docs/physics.md): which grains are integrated, and the
// tracked energy that keeps the account closed when it changes.
#include "sandfish/dem/engine_detail.hpp"

namespace sandfish::dem {
using detail::kParallelMin;
using detail::store_fence;

bool Engine::in_region(const Region& b, std::size_t i) const {
  return g_.x[i] >= b.lo[0] && g_.x[i] <= b.hi[0] && g_.y[i] >= b.lo[1] && g_.y[i] <= b.hi[1] &&
         g_.z[i] >= b.lo[2] && g_.z[i] <= b.hi[2];
}

std::vector<std::uint8_t> Engine::activity_changes() const {
  const std::int64_t n = static_cast<std::int64_t>(g_.size());
  const bool flags = active_.size() == g_.size();
  std::vector<std::uint8_t> changed(n);
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
  for (std::int64_t i = 0; i < n; ++i) {
    const bool was = !flags || active_[i];
    const bool will = !region_ || in_region(*region_, i);  // as mark_active() decides
    changed[i] = was != will;
  }
  return changed;
}

double Engine::tracked_energy(const std::uint8_t* changed) const {
  apply_pending_kick();
  const std::int64_t n = static_cast<std::int64_t>(g_.size());
  auto hertz = [k = p_.k](double d) { return d > 0 ? contact::elastic_energy(k, d) : 0.0; };
  const bool list = nbr_start_.size() == g_.size() + 1;
  const bool hist = list && hist_.size() == nbr_.size();
  const bool flags = active_.size() == g_.size();
  const bool walls = p_.walls && flags;
  // Kinetic, contact and wall energy of the changing grains and of the
  // listed pairs with one, grain by grain, summed over fixed blocks of
  // grains and then block after block: the threads share the blocks, and
  // the sum is the same for any number of them.
  constexpr std::int64_t kBlock = 4096;
  const std::int64_t nb = (n + kBlock - 1) / kBlock;
  std::vector<double> part(nb, 0.0);
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
  for (std::int64_t b = 0; b < nb; ++b) {
    double E = 0;
    for (std::int64_t i = b * kBlock; i < std::min(n, (b + 1) * kBlock); ++i) {
      const bool active = !flags || active_[i];
      if (changed[i] && active) {
        const double m = mass[i], I = 1.0 / inv_inertia[i];
        const double v2 = g_.vx[i] * g_.vx[i] + g_.vy[i] * g_.vy[i] + g_.vz[i] * g_.vz[i];
        const double w2 = g_.wx[i] * g_.wx[i] + g_.wy[i] * g_.wy[i] + g_.wz[i] * g_.wz[i];
        E += 0.5 * m * v2 + 0.5 * I * w2;
      }
      if (list)
        for (std::uint32_t q = nbr_start_[i]; q < nbr_start_[i + 1]; ++q) {
          const std::uint32_t j = nbr_[q];
          if (!changed[i] && !changed[j]) continue;
          const double dx = g_.x[i] - g_.x[j], dy = g_.y[i] - g_.y[j], dz = g_.z[i] - g_.z[j];
          E += hertz(g_.r[i] + g_.r[j] - std::sqrt(dx * dx + dy * dy + dz * dz));
          if (hist) E += hist_[q].energy;  // its springs (laws.hpp)
        }
      if (walls && changed[i] && active) {
        const double r = g_.r[i];
        E += hertz(r - g_.z[i]) + hertz(r - g_.x[i]) + hertz(r - (p_.box[0] - g_.x[i])) +
             hertz(r - g_.y[i]) + hertz(r - (p_.box[1] - g_.y[i]));
      }
    }
    part[b] = E;
  }
  double E = 0;
  for (const double e : part) E += e;
  if (flags && wall_hist_.size() == 5 * near_wall_.size())
    for (std::size_t q = 0; q < near_wall_.size(); ++q)
      if (changed[near_wall_[q]] && active_[near_wall_[q]])
        for (int w = 0; w < 5; ++w) E += wall_hist_[5 * q + w].energy;
  return E;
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
  const std::int64_t sn = static_cast<std::int64_t>(n);
#pragma omp parallel for schedule(static) if (sn >= kParallelMin)
  for (std::int64_t i = 0; i < sn; ++i) {
    if (!in_region(b, i)) {
      active_[i] = 0;
      g_.vx[i] = g_.vy[i] = g_.vz[i] = 0;
      g_.wx[i] = g_.wy[i] = g_.wz[i] = 0;
    }
  }
  for (std::size_t i = 0; i < n; ++i)
    if (active_[i]) active_idx_.push_back(static_cast<std::uint32_t>(i));
}

}  // namespace sandfish::dem
