// Grain-wall contacts: the floor and four side walls, the same law with the
// wall as an infinite mass.
#include "sandfish/contact/laws.hpp"
#include "sandfish/dem/engine_detail.hpp"

namespace sandfish::dem {

// Wall w of near_wall_[q] keeps its history in wall_hist_[5 q + w]. The
// force pass calls it slab by slab (pair_kernel.cpp). Not inlined: so it
// stays one compiled body, which rounds as the separate wall pass that
// called it until 2026-12-25 did (inlined into the pass, the compiler may
// contract its sums into other FMAs).
template <typename Law>
__attribute__((noinline)) void Engine::wall_one(const Law& law, std::int64_t q) {
  constexpr bool kHistory = Law::kHistory;
  const contact::History* hold = wall_hist_.data();
  contact::History* hnew = wall_hist_next_.data();
  const double L[3] = {p_.box[0], p_.box[1], p_.box[2]};
  double elastic = 0, overlap = 0, dissipation = 0;
  std::size_t contacts = 0;
  const std::uint32_t i = near_wall_[q];
  const Sphere& s = sph_[i];
  const double r = s.r;
  // Five planes: floor (normal +z), x = 0 (+x), x = Lx (-x), y = 0 (+y), y = Ly (-y).
  const double gap[5] = {s.z, s.x, L[0] - s.x, s.y, L[1] - s.y};
  if (std::min({gap[0], gap[1], gap[2], gap[3], gap[4]}) >= r) {
    if constexpr (kHistory)
      for (int w = 0; w < 5; ++w) {
        dissipation += hold[5 * q + w].energy / p_.dt;  // opened: its springs' energy released
        hnew[5 * q + w] = contact::History{};
      }
    wall_sums_[q] = {elastic, overlap, dissipation, contacts};
    return;
  }
  static constexpr int axis[5] = {2, 0, 0, 1, 1};
  static constexpr double sign[5] = {1, 1, -1, 1, -1};
  const Motion& m = mot_[i];
  for (int w = 0; w < 5; ++w) {
    const double delta = r - gap[w];
    if (delta <= 0) {
      if constexpr (kHistory) {
        dissipation += hold[5 * q + w].energy / p_.dt;
        hnew[5 * q + w] = contact::History{};
      }
      continue;
    }
    double nrm[3] = {0, 0, 0};
    nrm[axis[w]] = sign[w];
    const double a = r - delta;  // centre to contact point on the wall plane
    // Contact point velocity: v + w x (-a n).
    const double v[3] = {m.vx - a * (m.wy * nrm[2] - m.wz * nrm[1]),
                         m.vy - a * (m.wz * nrm[0] - m.wx * nrm[2]),
                         m.vz - a * (m.wx * nrm[1] - m.wy * nrm[0])};
    double f[3], c[3], e, p;
    law.force(delta, nrm[0], nrm[1], nrm[2], v[0], v[1], v[2], m.wx, m.wy, m.wz, m.m, 0.0, r,
              kHistory ? hold + 5 * q + w : nullptr, kHistory ? hnew + 5 * q + w : nullptr, f[0],
              f[1], f[2], c[0], c[1], c[2], e, p);
    Wrench& W = wrench[i];
    for (int d = 0; d < 3; ++d) W.f[d] += f[d];
    // Torque (-a n) x f, plus the law's rolling couple.
    W.t[0] -= a * (nrm[1] * f[2] - nrm[2] * f[1]);
    W.t[1] -= a * (nrm[2] * f[0] - nrm[0] * f[2]);
    W.t[2] -= a * (nrm[0] * f[1] - nrm[1] * f[0]);
    if constexpr (kHistory)
      for (int d = 0; d < 3; ++d) W.t[d] += c[d];
    elastic += e;
    dissipation += p;
    overlap = std::max(overlap, delta / (2 * r));
    ++contacts;
  }
  wall_sums_[q] = {elastic, overlap, dissipation, contacts};
}

void Engine::sum_walls() {
  double elastic = 0, overlap = 0, dissipation = 0;
  std::size_t contacts = 0;
  for (const WallSums& w : wall_sums_) {
    elastic += w.elastic;
    overlap = std::max(overlap, w.overlap);
    dissipation += w.dissipation;
    contacts += w.contacts;
  }
  wall_elastic_ = elastic;
  wall_dissipation_ = dissipation;
  wall_overlap_ = overlap;
  wall_contacts_ = contacts;
}

template void Engine::wall_one(const contact::PaperLaw&, std::int64_t);
template void Engine::wall_one(const contact::HertzMindlin&, std::int64_t);

}  // namespace sandfish::dem
