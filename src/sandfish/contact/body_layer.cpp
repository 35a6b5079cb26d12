#include "sandfish/contact/body_layer.hpp"

#include <algorithm>
#include <cmath>

#include "sandfish/contact/hertz.hpp"
#include "sandfish/linalg.hpp"

namespace sandfish::contact {

namespace {
V3 to_world(const SegmentPose& p, const V3& local) {
  V3 w = p.pos;
  for (int a = 0; a < 3; ++a)
    for (int d = 0; d < 3; ++d) w[d] += p.R[a][d] * local[a];
  return w;
}
V3 to_local(const SegmentPose& p, const V3& world) {
  const V3 r{world[0] - p.pos[0], world[1] - p.pos[1], world[2] - p.pos[2]};
  return {r[0] * p.R[0][0] + r[1] * p.R[0][1] + r[2] * p.R[0][2],
          r[0] * p.R[1][0] + r[1] * p.R[1][1] + r[2] * p.R[1][2],
          r[0] * p.R[2][0] + r[1] * p.R[2][1] + r[2] * p.R[2][2]};
}
V3 rotate(const SegmentPose& p, const V3& local) {
  V3 w{0, 0, 0};
  for (int a = 0; a < 3; ++a)
    for (int d = 0; d < 3; ++d) w[d] += p.R[a][d] * local[a];
  return w;
}
using sandfish::cross;

// World bounding box of a prism, grown by `pad`.
void bounds(const Prism& pr, const SegmentPose& p, double pad, std::array<double, 3>& lo,
            std::array<double, 3>& hi) {
  lo = {1e300, 1e300, 1e300};
  hi = {-1e300, -1e300, -1e300};
  for (const auto& v : pr.verts) {
    const V3 w = to_world(p, v);
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], w[d] - pad);
      hi[d] = std::max(hi[d], w[d] + pad);
    }
  }
}
}  // namespace

BodyContactLayer::BodyContactLayer(const body::SegmentedBody& body, double k, double G_n, double mu,
                                   double kappa)
    : k_(k), G_n_(G_n), mu_(mu), kappa_(kappa) {
  for (int s = 0; s < static_cast<int>(body.segments.size()); ++s)
    prisms_.push_back(segment_prism(body, s));
}

BodyContactStats BodyContactLayer::apply(dem::Engine& e, const std::vector<SegmentPose>& poses,
                                         std::vector<SegmentLoad>& loads) {
  BodyContactStats st;
  loads.assign(prisms_.size(), SegmentLoad{});
  auto& g = e.grains_mutable();
  const double kc = kappa_ / e.params().dt * (2.0 / 7.0);
  // Segments in order, candidates in index order: deterministic sums.
  for (size_t s = 0; s < prisms_.size(); ++s) {
    const SegmentPose& p = poses[s];
    std::array<double, 3> lo, hi;
    bounds(prisms_[s], p, e.max_radius(), lo, hi);
    e.grains_in_box(lo, hi, candidates_);
    for (const std::uint32_t i : candidates_) {
      const double r = g.r[i];
      const Closest c = closest(prisms_[s], to_local(p, {g.x[i], g.y[i], g.z[i]}));
      const double delta = r - c.distance;
      if (delta <= 0) continue;
      const V3 n = rotate(p, c.normal);  // from the segment towards the grain
      const double a = r - 0.5 * delta;  // grain centre to the contact point
      const V3 P{g.x[i] - a * n[0], g.y[i] - a * n[1], g.z[i] - a * n[2]};
      const V3 w_g{g.wx[i], g.wy[i], g.wz[i]};
      const V3 rg{-a * n[0], -a * n[1], -a * n[2]};
      const V3 rs{P[0] - p.pos[0], P[1] - p.pos[1], P[2] - p.pos[2]};
      const V3 wg_r = cross(w_g, rg), ws_r = cross(p.omega, rs);
      const double v[3] = {g.vx[i] + wg_r[0] - p.vel[0] - ws_r[0],
                           g.vy[i] + wg_r[1] - p.vel[1] - ws_r[1],
                           g.vz[i] + wg_r[2] - p.vel[2] - ws_r[2]};
      const double nn[3] = {n[0], n[1], n[2]};
      LawParams law{k_, G_n_, mu_, kc * e.grain_mass(i)};
      double f[3];
      contact_force(law, delta, nn, v, f);
      const V3 F{f[0], f[1], f[2]};
      // On the grain: F at lever rg; on the segment: -F at lever rs.
      const V3 tg = cross(rg, F), ts = cross(rs, F);
      e.add_wrench(i, F.data(), tg.data());
      for (int d = 0; d < 3; ++d) {
        loads[s].force[d] -= F[d];
        loads[s].torque[d] -= ts[d];
        loads[s].by_face[static_cast<int>(c.kind)][d] -= F[d];
      }
      ++loads[s].contacts;
      ++st.contacts;
      st.max_overlap = std::max(st.max_overlap, delta / (2 * r));
      // Energy: v is the grain's contact point relative to the segment's, F
      // the force on the grain.
      st.power_in +=
          F[0] * (p.vel[0] + ws_r[0]) + F[1] * (p.vel[1] + ws_r[1]) + F[2] * (p.vel[2] + ws_r[2]);
      st.dissipation += dissipated_power(k_, delta, v[0] * nn[0] + v[1] * nn[1] + v[2] * nn[2],
                                         F[0] * v[0] + F[1] * v[1] + F[2] * v[2]);
      st.elastic += elastic_energy(k_, delta);
    }
  }
  e.add_external_contacts(st.power_in, st.dissipation, st.elastic);
  return st;
}

std::vector<std::uint32_t> BodyContactLayer::overlapping(dem::Engine& e,
                                                         const std::vector<SegmentPose>& poses) {
  std::vector<char> hit(e.grains().size(), 0);
  const auto& g = e.grains();
  for (size_t s = 0; s < prisms_.size(); ++s) {
    std::array<double, 3> lo, hi;
    bounds(prisms_[s], poses[s], e.max_radius(), lo, hi);
    e.grains_in_box(lo, hi, candidates_);
    for (const std::uint32_t i : candidates_)
      if (closest(prisms_[s], to_local(poses[s], {g.x[i], g.y[i], g.z[i]})).distance < g.r[i])
        hit[i] = 1;
  }
  std::vector<std::uint32_t> out;
  for (std::uint32_t i = 0; i < hit.size(); ++i)
    if (hit[i]) out.push_back(i);
  return out;
}

}  // namespace sandfish::contact
