#include "sandfish/contact/body_layer.hpp"

#include <algorithm>
#include <cmath>

#include "sandfish/linalg.hpp"
#include "sandfish/parallel.hpp"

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

BodyContactLayer::BodyContactLayer(const body::SegmentedBody& body, const Material& material)
    : material_(material) {
  for (int s = 0; s < static_cast<int>(body.segments.size()); ++s)
    prisms_.push_back(segment_prism(body, s));
}

BodyContactStats BodyContactLayer::apply(dem::Engine& e, const std::vector<SegmentPose>& poses,
                                         std::vector<SegmentLoad>& loads) {
  return with_law(material_, [&](const auto& law) { return apply_with(law, e, poses, loads); });
}

template <typename Law>
BodyContactStats BodyContactLayer::apply_with(const Law& law, dem::Engine& e,
                                              const std::vector<SegmentPose>& poses,
                                              std::vector<SegmentLoad>& loads) {
  constexpr bool kHistory = Law::kHistory;
  BodyContactStats st;
  const int ns = static_cast<int>(prisms_.size());
  loads.assign(ns, SegmentLoad{});
  hits_.resize(ns);
  seg_overlap_.assign(ns, 0.0);
  if constexpr (kHistory) {
    const double step = static_cast<double>(e.steps());
    if (step != next_step_) committed_.swap(next_);
    next_.clear();
    next_step_ = step;
  }
  // The threads only read the grains, the grid and committed_; each segment
  // writes its own load and contact list. An out-of-date grid (grains
  // invalidated since the force pass) is rebuilt first, here: a query would
  // rebuild it, and its checks may throw, which must not happen in a thread.
  // The grains as the force pass saw them: the engine's packed records (the
  // current state between compute_forces() and finish_step()), not grains(),
  // which would first copy every moving grain back; after a rebuild here the
  // records are out of order until the next force pass, and grains() serves.
  const dem::Grains* rebuilt = nullptr;
  if (!e.grid_current()) {
    const std::array<double, 3> none_lo{1, 1, 1}, none_hi{0, 0, 0};
    e.grains_in_box(none_lo, none_hi, candidates_);
    rebuilt = &e.grains();
  }
  auto sphere_of = [&](std::uint32_t i) -> dem::Engine::Sphere {
    if (!rebuilt) return e.sphere(i);
    const dem::Grains& g = *rebuilt;
    return {g.x[i], g.y[i], g.z[i], g.r[i]};
  };
  auto motion_of = [&](std::uint32_t i) -> dem::Engine::Motion {
    if (!rebuilt) return e.motion(i);
    const dem::Grains& g = *rebuilt;
    return {g.vx[i], g.vy[i], g.vz[i], e.grain_mass(i), g.wx[i], g.wy[i], g.wz[i]};
  };
  const int nt = max_threads();
  if (static_cast<int>(thread_candidates_.size()) < nt) thread_candidates_.resize(nt);
  const History none;
#pragma omp parallel for schedule(dynamic, 1) num_threads(nt) if (nt > 1)
  for (int s = 0; s < ns; ++s) {
    const SegmentPose& p = poses[s];
    std::vector<Hit>& hits = hits_[s];
    hits.clear();
    SegmentLoad& L = loads[s];
    std::vector<std::uint32_t>& candidates = thread_candidates_[thread_num()];
    std::array<double, 3> lo, hi;
    bounds(prisms_[s], p, e.max_radius(), lo, hi);
    e.grains_in_box(lo, hi, candidates);
    for (const std::uint32_t i : candidates) {
      const dem::Engine::Sphere gs = sphere_of(i);
      const double r = gs.r;
      const V3 local = to_local(p, {gs.x, gs.y, gs.z});
      // Most candidates of a segment's box lie clear of it (more, the more the
      // segment is turned): a face plane farther than r, by a margin far
      // beyond rounding, excludes a contact before closest() looks for one.
      if (plane_distance(prisms_[s], local) > r * (1 + 1e-9)) continue;
      const Closest c = closest(prisms_[s], local);
      const double delta = r - c.distance;
      if (delta <= 0) continue;
      const dem::Engine::Motion gm = motion_of(i);  // only for a contact: most need none
      const V3 n = rotate(p, c.normal);             // from the segment towards the grain
      const double a = r - 0.5 * delta;             // grain centre to the contact point
      const V3 P{gs.x - a * n[0], gs.y - a * n[1], gs.z - a * n[2]};
      const V3 w_g{gm.wx, gm.wy, gm.wz};
      const V3 rg{-a * n[0], -a * n[1], -a * n[2]};
      const V3 rs{P[0] - p.pos[0], P[1] - p.pos[1], P[2] - p.pos[2]};
      const V3 wg_r = cross(w_g, rg), ws_r = cross(p.omega, rs);
      const double v[3] = {gm.vx + wg_r[0] - p.vel[0] - ws_r[0],
                           gm.vy + wg_r[1] - p.vel[1] - ws_r[1],
                           gm.vz + wg_r[2] - p.vel[2] - ws_r[2]};
      Hit& h = hits.emplace_back();
      h.i = i;
      double f[3], cpl[3], energy, power;
      const History* old = &none;
      if constexpr (kHistory) {
        h.key = static_cast<std::uint64_t>(s) << 32 | e.grain_id(i);
        const auto it = committed_.find(h.key);
        if (it != committed_.end()) old = &it->second;
      }
      law.force(delta, n[0], n[1], n[2], v[0], v[1], v[2], w_g[0] - p.omega[0], w_g[1] - p.omega[1],
                w_g[2] - p.omega[2], e.grain_mass(i), 0.0, r, old, &h.nu, f[0], f[1], f[2], cpl[0],
                cpl[1], cpl[2], energy, power);
      const V3 F{f[0], f[1], f[2]};
      // On the grain: F at lever rg; on the segment: -F at lever rs.
      V3 tg = cross(rg, F), ts = cross(rs, F);
      // The law's rolling couple: on the grain, and minus it on the segment.
      if constexpr (kHistory)
        for (int d = 0; d < 3; ++d) {
          tg[d] += cpl[d];
          ts[d] += cpl[d];
        }
      for (int d = 0; d < 3; ++d) {
        h.f[d] = F[d];
        h.t[d] = tg[d];
        L.force[d] -= F[d];
        L.torque[d] -= ts[d];
        L.by_face[static_cast<int>(c.kind)][d] -= F[d];
      }
      ++L.contacts;
      seg_overlap_[s] = std::max(seg_overlap_[s], delta / (2 * r));
      // Energy: v is the grain's contact point relative to the segment's, F
      // the force on the grain.
      h.power_in =
          F[0] * (p.vel[0] + ws_r[0]) + F[1] * (p.vel[1] + ws_r[1]) + F[2] * (p.vel[2] + ws_r[2]);
      // The couple's power through the segment's spin.
      h.couple_power =
          kHistory ? cpl[0] * p.omega[0] + cpl[1] * p.omega[1] + cpl[2] * p.omega[2] : 0.0;
      h.dissipation = power;
      h.elastic = energy;
    }
  }
  // Serial, in segment and candidate order: a grain touching two segments
  // gets both forces in the same order whatever the thread count.
  for (int s = 0; s < ns; ++s) {
    for (const Hit& h : hits_[s]) {
      e.add_wrench(h.i, h.f, h.t);
      st.power_in += h.power_in;
      if constexpr (kHistory) {
        st.power_in += h.couple_power;
        next_[h.key] = h.nu;
      }
      st.dissipation += h.dissipation;
      st.elastic += h.elastic;
    }
    st.contacts += loads[s].contacts;
    st.max_overlap = std::max(st.max_overlap, seg_overlap_[s]);
  }
  if constexpr (kHistory) {
    // Contacts that opened release what their springs stored.
    for (const auto& [key, h] : committed_)
      if (!next_.count(key)) st.dissipation += h.energy / material_.dt;
  }
  e.add_external_contacts(st.power_in, st.dissipation, st.elastic);
  return st;
}

void BodyContactLayer::save_state(StateMap& s, const std::string& prefix) const {
  if (material_.kind == LawKind::Paper) return;
  std::vector<double> v;
  for (const auto& [key, h] : next_) {
    v.push_back(static_cast<double>(key >> 32));
    v.push_back(static_cast<double>(key & 0xffffffffu));
    for (const double x : {h.xi[0], h.xi[1], h.xi[2], h.roll[0], h.roll[1], h.roll[2], h.energy})
      v.push_back(x);
  }
  s.put(prefix + "history", std::move(v));
  s.put(prefix + "history_step", next_step_);
}

void BodyContactLayer::restore_state(const StateMap& s, const std::string& prefix) {
  if (material_.kind == LawKind::Paper) return;
  const auto& v = s.vec(prefix + "history");
  if (v.size() % 9 != 0) throw IoError("checkpoint: state '" + prefix + "history' is malformed");
  committed_.clear();
  next_.clear();
  for (std::size_t e = 0; e < v.size(); e += 9) {
    History h;
    for (int d = 0; d < 3; ++d) {
      h.xi[d] = v[e + 2 + d];
      h.roll[d] = v[e + 5 + d];
    }
    h.energy = v[e + 8];
    next_[static_cast<std::uint64_t>(v[e]) << 32 | static_cast<std::uint64_t>(v[e + 1])] = h;
  }
  next_step_ = s.get(prefix + "history_step");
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
