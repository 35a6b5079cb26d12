// Grain-wall contacts: the floor and four side walls, the same law with the
// wall as an infinite mass.
#include "sandfish/contact/laws.hpp"
#include "sandfish/dem/engine_detail.hpp"

namespace sandfish::dem {
namespace {

// The five planes: the floor (normal +z), x = 0 (+x), x = Lx (-x), y = 0
// (+y) and y = Ly (-y); each one's normal as its axis and sign.
constexpr int kAxis[5] = {2, 0, 0, 1, 1};
constexpr double kSign[5] = {1, 1, -1, 1, -1};

// A grain's distance from each of the five planes.
std::array<double, 5> wall_gaps(const Engine::Sphere& s, const std::array<double, 3>& box) {
  return {s.z, s.x, box[0] - s.x, s.y, box[1] - s.y};
}

}  // namespace

// Wall w of near_wall_[q] keeps its history in wall_hist_[5 q + w]. The
// force pass calls it, through walls_of(), for a law with memory. Not
// inlined: so it stays one compiled body, which rounds as the separate wall
// pass that called it until 2026-12-25 did (inlined into the pass, the
// compiler may contract its sums into other FMAs).
template <typename Law>
__attribute__((noinline)) void Engine::wall_one(const Law& law, std::int64_t q) {
  constexpr bool kHistory = Law::kHistory;
  const contact::History* hold = wall_hist_.data();
  contact::History* hnew = wall_hist_next_.data();
  double elastic = 0, overlap = 0, dissipation = 0;
  std::size_t contacts = 0;
  const std::uint32_t i = near_wall_[q];
  const Sphere& s = sph_[i];
  const double r = s.r;
  const std::array<double, 5> gap = wall_gaps(s, p_.box);
  if (std::min({gap[0], gap[1], gap[2], gap[3], gap[4]}) >= r) {
    if constexpr (kHistory)
      for (int w = 0; w < 5; ++w) {
        dissipation += hold[5 * q + w].energy / p_.dt;  // opened: its springs' energy released
        hnew[5 * q + w] = contact::History{};
      }
    wall_sums_[q] = {elastic, overlap, dissipation, contacts};
    return;
  }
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
    nrm[kAxis[w]] = kSign[w];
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

// The wall contacts of near-wall grains near_wall_[q0 .. q1 - 1], as
// wall_one() for each in turn: the same operations on the same values, so
// the same forces to the bit. A law without memory takes a block of grains
// at a time: their touching walls listed (grain by grain, in wall order),
// the law evaluated for the list in a vectorised loop (wall_one() is one
// contact at a time, a dependent chain of square roots and divisions), then
// the forces added to each grain's wrench and the energies to its sums in
// list order. The normals are per contact, loaded as wall_one()'s are (its
// loop over the walls is not unrolled), so every expression contracts to
// the same FMAs. One difference in rounding: wall_one() fused a grain's
// second wall energy into its sum (an FMA, for grains on an edge); here each
// energy is rounded, then added.
template <typename Law>
__attribute__((noinline)) void Engine::walls_of(const Law& law, std::uint32_t q0,
                                                std::uint32_t q1) {
  if constexpr (Law::kHistory) {
    for (std::uint32_t q = q0; q < q1; ++q) wall_one(law, q);
  } else {
    constexpr int kBlock = 32, kMax = 5 * kBlock;
    // Per contact: its grain in the block, overlap, normal, radius, the
    // grain's motion; then the law's force, energy and power.
    alignas(64) double D[kMax], N[3][kMax], R[kMax], V[7][kMax], F[3][kMax], A[kMax], E[kMax],
        P[kMax];
    std::uint8_t of[kMax];
    for (std::uint32_t c0 = q0; c0 < q1; c0 += kBlock) {
      const int m = static_cast<int>(std::min<std::uint32_t>(kBlock, q1 - c0));
      int nc = 0;
      for (int g = 0; g < m; ++g) {
        const std::uint32_t i = near_wall_[c0 + g];
        const Sphere& s = sph_[i];
        const Motion& v = mot_[i];
        const std::array<double, 5> gap = wall_gaps(s, p_.box);
        for (int w = 0; w < 5; ++w) {
          const double delta = s.r - gap[w];
          if (delta <= 0) continue;  // as wall_one(): a NaN goes on, to the guards
          D[nc] = delta;
          N[0][nc] = N[1][nc] = N[2][nc] = 0;
          N[kAxis[w]][nc] = kSign[w];
          R[nc] = s.r;
          V[0][nc] = v.vx, V[1][nc] = v.vy, V[2][nc] = v.vz, V[3][nc] = v.m;
          V[4][nc] = v.wx, V[5][nc] = v.wy, V[6][nc] = v.wz;
          of[nc++] = static_cast<std::uint8_t>(g);
        }
      }
#pragma omp simd
      for (int c = 0; c < nc; ++c) {
        const double r = R[c], delta = D[c];
        const double n0 = N[0][c], n1 = N[1][c], n2 = N[2][c];
        const double a = r - delta;  // centre to contact point on the wall plane
        // Contact point velocity: v + w x (-a n).
        const double u0 = V[0][c] - a * (V[5][c] * n2 - V[6][c] * n1);
        const double u1 = V[1][c] - a * (V[6][c] * n0 - V[4][c] * n2);
        const double u2 = V[2][c] - a * (V[4][c] * n1 - V[5][c] * n0);
        double fx, fy, fz, cx, cy, cz, e, p;
        law.force(delta, n0, n1, n2, u0, u1, u2, V[4][c], V[5][c], V[6][c], V[3][c], 0.0, r,
                  nullptr, nullptr, fx, fy, fz, cx, cy, cz, e, p);
        F[0][c] = fx, F[1][c] = fy, F[2][c] = fz;
        A[c] = a, E[c] = e, P[c] = p;
      }
      WallSums sums[kBlock] = {};
      for (int c = 0; c < nc; ++c) {
        const int g = of[c];
        Wrench& W = wrench[near_wall_[c0 + g]];
        const double nrm[3] = {N[0][c], N[1][c], N[2][c]};
        const double f[3] = {F[0][c], F[1][c], F[2][c]};
        const double a = A[c];
        for (int d = 0; d < 3; ++d) W.f[d] += f[d];
        // Torque (-a n) x f.
        W.t[0] -= a * (nrm[1] * f[2] - nrm[2] * f[1]);
        W.t[1] -= a * (nrm[2] * f[0] - nrm[0] * f[2]);
        W.t[2] -= a * (nrm[0] * f[1] - nrm[1] * f[0]);
        WallSums& S = sums[g];
        S.elastic += E[c];
        S.dissipation += P[c];
        S.overlap = std::max(S.overlap, D[c] / (2 * R[c]));
        ++S.contacts;
      }
      for (int g = 0; g < m; ++g) wall_sums_[c0 + g] = sums[g];
    }
  }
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

template void Engine::walls_of(const contact::PaperLaw&, std::uint32_t, std::uint32_t);
template void Engine::walls_of(const contact::HertzMindlin&, std::uint32_t, std::uint32_t);

}  // namespace sandfish::dem
