#include "sandfish/run/drag_kind.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "sandfish/body/mesh.hpp"
#include "sandfish/body/segments.hpp"
#include "sandfish/dem/bed.hpp"
#include "sandfish/errors.hpp"
#include "sandfish/run/recorded.hpp"
#include "sandfish/run/visual.hpp"
#include "sandfish/wall_clock.hpp"

namespace sandfish::run {
using nlohmann::json;

PlanarTrack::At PlanarTrack::at(double time) const {
  const std::size_t m = t.size();
  if (time <= t.front()) return {c.front(), v.front(), theta.front(), omega.front()};
  if (time >= t.back()) return {c.back(), v.back(), theta.back(), omega.back()};
  const std::size_t i =
      static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), time) - t.begin()) - 1;
  const std::size_t j = std::min(i + 1, m - 1);
  const double h = t[j] - t[i], u = (time - t[i]) / h;
  // Cubic Hermite basis and its derivative (per unit u).
  const double h00 = (2 * u - 3) * u * u + 1, h10 = ((u - 2) * u + 1) * u,
               h01 = (3 - 2 * u) * u * u, h11 = (u - 1) * u * u;
  const double d00 = 6 * u * (u - 1), d10 = (3 * u - 4) * u + 1, d01 = -d00, d11 = (3 * u - 2) * u;
  At a{};
  for (int d = 0; d < 3; ++d) {
    a.c[d] = h00 * c[i][d] + h10 * h * v[i][d] + h01 * c[j][d] + h11 * h * v[j][d];
    a.v[d] = (d00 * c[i][d] + d01 * c[j][d]) / h + d10 * v[i][d] + d11 * v[j][d];
  }
  a.theta = h00 * theta[i] + h10 * h * omega[i] + h01 * theta[j] + h11 * h * omega[j];
  a.omega = (d00 * theta[i] + d01 * theta[j]) / h + d10 * omega[i] + d11 * omega[j];
  return a;
}

PlanarTrack track_of(const RecordedSwim& r, std::size_t k0, std::size_t k1) {
  PlanarTrack tr;
  const double w = 1.0 / static_cast<double>(k1 - k0 + 1);
  for (std::size_t i = 0; i < r.ns; ++i) {
    std::array<double, 3> c{0, 0, 0}, v{0, 0, 0};
    double om = 0;
    for (std::size_t k = k0; k <= k1; ++k)
      for (int d = 0; d < 3; ++d) {
        c[d] += w * r.P[(i * r.n + k) * 3 + d];
        v[d] += w * r.V[(i * r.n + k) * 3 + d];
      }
    if (!r.W.empty())
      for (std::size_t k = k0; k <= k1; ++k) om += w * r.W[i * r.n + k];
    const double* a = &r.P[(i * r.n + k0) * 3];
    const double* b = &r.P[(i * r.n + k1) * 3];
    double th = std::atan2(b[1] - a[1], b[0] - a[0]);
    if (i > 0) th += 2 * M_PI * std::round((tr.theta.back() - th) / (2 * M_PI));  // unwrap
    tr.t.push_back(r.T[i]);
    tr.c.push_back(c);
    tr.v.push_back(v);
    tr.theta.push_back(th);
    tr.omega.push_back(om);
  }
  if (r.W.empty())  // the heading's rate by central differences (one-sided at the ends)
    for (std::size_t i = 0; i < r.ns; ++i) {
      const std::size_t a = i ? i - 1 : 0, b = std::min(i + 1, r.ns - 1);
      tr.omega[i] = b > a ? (tr.theta[b] - tr.theta[a]) / (tr.t[b] - tr.t[a]) : 0.0;
    }
  return tr;
}

DragRod::DragRod(const scene::Scene& s, dem::Engine& e, Console& con, const StateMap* restore)
    : s_(s), c_(*s.drag) {
  const body::SegmentedBody rod =
      body::segment_body(body::load_mesh(c_.mesh, c_.scale, 0.002, 1.0), 1, 1.0);
  const auto& seg = rod.segments[0];
  reach_ = 0.5 * std::hypot(seg.length, seg.width, seg.height);
  const double deg = M_PI / 180;
  const double h = c_.heading_deg * deg;
  move_ = {std::cos(h), std::sin(h), 0};
  // constant: the axis is at psi from the velocity; oscillate: normal to it.
  const double a = c_.motion == "constant" ? h - c_.angle_deg * deg : h - M_PI / 2;
  axis_ = {std::cos(a), std::sin(a), 0};
  layer_ = std::make_unique<contact::BodyContactLayer>(rod, e.params().material(s.material.mu_bp));
  poses_[0].R = {axis_, contact::V3{-axis_[1], axis_[0], 0}, contact::V3{0, 0, 1}};
  if (c_.motion == "replay") {
    mid_offset_ = 0.5 * (seg.x0 + seg.x1) - seg.com[0];
    load_replay(s, con);
  }
  if (restore) {
    check_active_margin(s, "drag.active_margin", c_.active_margin, e);
    this->restore(*restore);                        // the restored engine has its region
    if (c_.motion == "replay") set_pose(e.time());  // the heading and its rate
    return;
  }
  // The surface as the bed kind measures it (bins of the smallest diameter).
  const dem::BedStats st = dem::measure_bed(e, smallest_diameter(e));
  p0_ = {c_.position[0], c_.position[1], st.surface_height - c_.depth};
  if (c_.motion == "replay") {
    double zmin = track_.c[0][2];
    for (const auto& c : track_.c) zmin = std::min(zmin, c[2]);
    if (zmin - 0.5 * seg.height < 0)
      throw SceneError(s.resolved.at_path("drag.kinematics")->mark, "drag.kinematics",
                       fmt::format("the replayed path's centre comes within {:.3g} m of the "
                                   "floor, less than the rod's half height ({:.3g} m); replay "
                                   "the swim in its own bed",
                                   zmin, 0.5 * seg.height));
  } else if (p0_[2] - 0.5 * seg.height < 0)
    throw SceneError(s.resolved.at_path("drag.depth")->mark, "drag.depth",
                     fmt::format("the rod's bottom would be {:.3g} m below the floor (bed surface "
                                 "at {:.4g} m); use a depth below {:.3g} m",
                                 0.5 * seg.height - p0_[2], st.surface_height,
                                 st.surface_height - 0.5 * seg.height));
  set_pose(e.time());
  const std::size_t removed = remove_overlapping(*layer_, e, poses_);
  const std::string where =
      c_.motion == "replay"
          ? fmt::format(
                "replaying segments {}..{} of {} from its t = {:.4g} s, its centre {:.4g} "
                "m deep at the start",
                link0_, link1_, c_.kinematics, replay_t0_, st.surface_height - poses_[0].pos[2])
          : fmt::format("with its axis {:.4g} m deep", c_.depth);
  con.line(fmt::format(
      "Rod {} ({:.3g} x {:.3g} x {:.3g} m) {} (bed surface at {:.4g} m); {} grains overlapping it "
      "removed, {} left",
      std::filesystem::path(c_.mesh).stem().string(), seg.length, seg.width, seg.height, where,
      st.surface_height, removed, e.grains().size()));
  check_active_margin(s, "drag.active_margin", c_.active_margin, e);
  if (c_.active_margin > 0) e.set_active_region(region_around(poses_, reach_, c_.active_margin));
}

void DragRod::save(StateMap& s) const {
  layer_->save_state(s, "rod.contacts.");
  const auto& p = poses_[0];
  const auto& L = loads_[0];
  std::vector<double> pose, load, samples;
  for (const auto* v : {&p.pos, &p.vel, &L.force, &L.torque})
    pose.insert(pose.end(), v->begin(), v->end());
  for (const auto& f : L.by_face) load.insert(load.end(), f.begin(), f.end());
  for (const auto& [t, q] : samples_)
    for (double x :
         {t, q.long_par, q.long_perp, q.long_z, q.cap_par, q.cap_perp, q.cap_z, q.drag, q.lateral})
      samples.push_back(x);
  s.put("rod.origin", {p0_[0], p0_[1], p0_[2]});
  s.put("rod.pose_and_load", std::move(pose));
  s.put("rod.load_by_face", std::move(load));
  s.put("rod.counters",
        {max_overlap_, static_cast<double>(contacts_), static_cast<double>(L.contacts)});
  s.put("rod.samples", std::move(samples));
  s.put("rod.tail_cap_samples", tail_samples_);
}

void DragRod::restore(const StateMap& s) {
  layer_->restore_state(s, "rod.contacts.");
  const auto& o = s.vec("rod.origin", 3);
  p0_ = {o[0], o[1], o[2]};
  auto& p = poses_[0];
  auto& L = loads_[0];
  const double* x = s.vec("rod.pose_and_load", 12).data();
  for (auto* v : {&p.pos, &p.vel, &L.force, &L.torque})
    for (double& c : *v) c = *x++;
  x = s.vec("rod.load_by_face", 15).data();
  for (auto& f : L.by_face)
    for (double& c : f) c = *x++;
  const auto& c = s.vec("rod.counters", 3);
  max_overlap_ = c[0];
  contacts_ = static_cast<int>(c[1]);
  L.contacts = static_cast<int>(c[2]);
  const auto& q = s.vec("rod.samples");
  samples_.clear();
  for (std::size_t i = 0; i + 9 <= q.size(); i += 9)
    samples_.emplace_back(q[i], Parts{q[i + 1], q[i + 2], q[i + 3], q[i + 4], q[i + 5], q[i + 6],
                                      q[i + 7], q[i + 8]});
  // Checkpoints before the tail cap was split out: zeros for its samples.
  tail_samples_ = s.has("rod.tail_cap_samples") ? s.vec("rod.tail_cap_samples")
                                                : std::vector<double>(samples_.size(), 0.0);
}

void DragRod::load_replay(const scene::Scene& s, Console& con) {
  const RecordedSwim r = read_recorded_swim(c_.kinematics, "drag.kinematics", 0, con);
  // The resolved scene holds every key, its default included.
  auto mark = [&](const char* key) { return s.resolved.at_path(key)->mark; };
  const long n = static_cast<long>(r.n);
  const long k0 = c_.first_link < 0 ? n + c_.first_link : c_.first_link;
  const long k1 = c_.last_link < 0 ? n + c_.last_link : c_.last_link;
  if (k0 < 0 || k0 >= n)
    throw SceneError(mark("drag.first_link"), "drag.first_link",
                     fmt::format("{} has segments 0..{}; first_link {} is not one of them (-1 "
                                 "is the snout)",
                                 c_.kinematics, n - 1, c_.first_link));
  if (k1 <= k0 || k1 >= n)
    throw SceneError(mark("drag.last_link"), "drag.last_link",
                     fmt::format("last_link must name a segment of {} (0..{}) beyond first_link "
                                 "(segment {}): the rod's heading is the chord between them",
                                 c_.kinematics, n - 1, k0));
  link0_ = static_cast<std::size_t>(k0);
  link1_ = static_cast<std::size_t>(k1);
  replay_t0_ = c_.replay_from < 0 ? r.actuation_start : c_.replay_from;
  if (r.ns < 2 || replay_t0_ < r.T.front() || replay_t0_ >= r.T.back())
    throw SceneError(mark("drag.replay_from"), "drag.replay_from",
                     fmt::format("{} is recorded from t = {:.4g} to {:.4g} s; start the replay "
                                 "inside that range",
                                 c_.kinematics, r.T.empty() ? 0.0 : r.T.front(),
                                 r.T.empty() ? 0.0 : r.T.back()));
  const double t_end = replay_t0_ + std::max(0.0, s.time.duration - c_.start_time);
  if (t_end > r.T.back() + 1e-9)
    throw SceneError(
        mark("time.duration"), "time.duration",
        fmt::format("the replay would follow {} to its t = {:.4g} s, but it is "
                    "recorded to {:.4g} s; use a duration of at most {:.4g} s "
                    "(start_time + the recording after replay_from)",
                    c_.kinematics, t_end, r.T.back(), c_.start_time + r.T.back() - replay_t0_));
  track_ = track_of(r, link0_, link1_);
  source_head_drag_ = r.D;
}

void DragRod::set_pose(double t) {
  auto& p = poses_[0];
  if (c_.motion == "replay") {
    const bool moving = t > c_.start_time;
    const PlanarTrack::At a = track_.at(replay_t0_ + std::max(0.0, t - c_.start_time));
    const double ct = std::cos(a.theta), st = std::sin(a.theta);
    axis_ = {ct, st, 0};
    const contact::V3 nrm{-st, ct, 0};
    p.R = {axis_, nrm, contact::V3{0, 0, 1}};
    // The chord's centre is the rod's mid-length: its COM sits mid_offset_
    // along the axis from there (towards the wide end for a wedge).
    const double w = moving ? a.omega : 0.0;
    for (int d = 0; d < 3; ++d) {
      p.pos[d] = a.c[d] - mid_offset_ * axis_[d];
      p.vel[d] = moving ? a.v[d] - w * mid_offset_ * nrm[d] : 0.0;
    }
    p.omega = {0, 0, w};
    move_ = axis_;
    return;
  }
  const double tm = std::max(0.0, t - c_.start_time);
  double x = 0, v = 0;
  if (t > c_.start_time) {
    if (c_.motion == "constant") {
      x = c_.speed * tm;
      v = c_.speed;
    } else {
      const double w = 2 * M_PI * c_.frequency;
      x = c_.amplitude * std::sin(w * tm);
      v = c_.amplitude * w * std::cos(w * tm);
    }
  }
  for (int d = 0; d < 3; ++d) {
    p.pos[d] = p0_[d] + x * move_[d];
    p.vel[d] = v * move_[d];
  }
}

void DragRod::step(dem::Engine* engine) {
  dem::Engine& e = *engine;
  if (c_.active_margin > 0) e.set_active_region(region_around(poses_, reach_, c_.active_margin));
  e.begin_step();
  e.compute_forces();
  const double t1 = wall_seconds();
  // The force pass is at the new time: the rod's pose there.
  set_pose(e.time() + e.params().dt);
  const auto st = layer_->apply(e, poses_, loads_);
  e.times_mutable().body += wall_seconds() - t1;
  contacts_ = st.contacts;
  max_overlap_ = std::max(max_overlap_, st.max_overlap);
  e.finish_step();
  const double t2 = wall_seconds();
  if (e.time() > c_.start_time) {
    samples_.emplace_back(e.time(), parts());
    const auto& f = loads_[0].by_face[static_cast<int>(contact::FaceKind::TailCap)];
    tail_samples_.push_back(-(f[0] * axis_[0] + f[1] * axis_[1] + f[2] * axis_[2]));
  }
  e.times_mutable().measure += wall_seconds() - t2;
}

DragRod::Parts DragRod::parts() const {
  const auto& L = loads_[0];
  const auto& v = poses_[0].vel;
  auto dot = [](const contact::V3& a, const contact::V3& b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  };
  contact::V3 fl{0, 0, 0}, fc{0, 0, 0};
  using FK = contact::FaceKind;
  for (int d = 0; d < 3; ++d) {
    fl[d] =
        L.by_face[static_cast<int>(FK::Side)][d] + L.by_face[static_cast<int>(FK::TopBottom)][d];
    fc[d] = L.by_face[static_cast<int>(FK::TailCap)][d] +
            L.by_face[static_cast<int>(FK::SnoutCap)][d] +
            L.by_face[static_cast<int>(FK::Joint)][d];
  }
  // Axis and in-plane normal oriented along the velocity's components (so the
  // resistive components are positive); at rest, along the nominal motion.
  const contact::V3 nrm{-axis_[1], axis_[0], 0};
  const double va = dot(v, axis_), vn = dot(v, nrm);
  const double sa = va < 0 ? -1 : 1;
  const double sn = vn < 0 || (vn == 0 && dot(move_, nrm) < 0) ? -1 : 1;
  Parts p;
  p.long_par = -sa * dot(fl, axis_);
  p.long_perp = -sn * dot(fl, nrm);
  p.long_z = fl[2];
  p.cap_par = -sa * dot(fc, axis_);
  p.cap_perp = -sn * dot(fc, nrm);
  p.cap_z = fc[2];
  const double speed = std::sqrt(dot(v, v));
  // A replayed head's drag is against its axis, as a swim's head drag.
  p.drag = c_.motion == "replay" ? -dot(L.force, axis_)
           : speed > 0           ? -dot(L.force, v) / speed
                                 : 0.0;
  p.lateral = -dot(L.force, move_);
  return p;
}

void DragRod::record(io::H5mdFile& h5, std::int64_t step, double t) {
  const std::string g = "/observables/rod/";
  const auto& p = poses_[0];
  h5.append(g + "position", step, t, p.pos.data(), {3}, "m");
  h5.append(g + "velocity", step, t, p.vel.data(), {3}, "m s-1");
  const auto& L = loads_[0];
  h5.append(g + "force", step, t, L.force.data(), {3}, "N");
  const Parts q = parts();
  const double lp[3] = {q.long_par, q.long_perp, q.long_z};
  const double cp[3] = {q.cap_par, q.cap_perp, q.cap_z};
  h5.append(g + "long_faces_par_perp_z", step, t, lp, {3}, "N");
  h5.append(g + "end_caps_par_perp_z", step, t, cp, {3}, "N");
  h5.append(g + "drag", step, t, q.drag, "N");
  h5.append(g + "lateral_force", step, t, q.lateral, "N");
  h5.append(g + "contacts", step, t, static_cast<double>(contacts_), "");
}

json DragRod::summary() const {
  json j;
  j["rod"] = c_.rod;
  j["mesh"] = c_.mesh;  // the rod's mesh: rod_<rod>.obj, or drag.mesh where given
  j["motion"] = c_.motion;
  j["depth_m"] = c_.depth;
  j["max_overlap_over_diameter"] = max_overlap_;
  j["active_margin_m"] = c_.active_margin;
  if (samples_.empty()) return j;
  if (c_.motion == "constant")
    constant_summary(j);
  else if (c_.motion == "replay")
    replay_summary(j);
  else
    oscillation_summary(j);
  return j;
}

// The window from average_from of the moving time to the end: the mean
// resistive components, the drag's mean and RMS deviation, and the tail
// cap's mean, into j. Returns the window's start.
double DragRod::window_means(json& j) const {
  const double t_end = samples_.back().first;
  const double from = c_.start_time + c_.average_from * (t_end - c_.start_time);
  Parts m;
  double d2 = 0, tail = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < samples_.size(); ++i) {
    const auto& [t, p] = samples_[i];
    if (t < from) continue;
    m.long_par += p.long_par;
    m.long_perp += p.long_perp;
    m.long_z += p.long_z;
    m.cap_par += p.cap_par;
    m.cap_perp += p.cap_perp;
    m.cap_z += p.cap_z;
    m.drag += p.drag;
    d2 += p.drag * p.drag;
    tail += tail_samples_[i];
    ++n;
  }
  const double inv = n ? 1.0 / n : 0.0;
  j["window_s"] = {from, t_end};
  j["long_faces"] = {
      {"F_par_n", m.long_par * inv}, {"F_perp_n", m.long_perp * inv}, {"F_lift_n", m.long_z * inv}};
  j["end_caps"] = {
      {"F_par_n", m.cap_par * inv}, {"F_perp_n", m.cap_perp * inv}, {"F_lift_n", m.cap_z * inv}};
  j["drag_n"] = m.drag * inv;
  j["drag_std_n"] = n ? std::sqrt(std::max(0.0, d2 * inv - m.drag * m.drag * inv * inv)) : 0.0;
  j["tail_cap_F_axial_n"] = tail * inv;
  return from;
}

// Constant speed: the window's means, and the path's speed and length.
void DragRod::constant_summary(json& j) const {
  j["speed_m_s"] = c_.speed;
  j["angle_deg"] = c_.angle_deg;
  j["distance_m"] = c_.speed * (samples_.back().first - c_.start_time);
  window_means(j);
}

// Replay: the window's means, the drag against the rod's axis; beside them
// the source swim's head drag over the same stretch of its time (its
// samples' mean), and where the window lies in the swim's time.
void DragRod::replay_summary(json& j) const {
  const double from = window_means(j), t_end = samples_.back().first;
  const double a = replay_t0_ + (from - c_.start_time), b = replay_t0_ + (t_end - c_.start_time);
  j["kinematics"] = c_.kinematics;
  j["links"] = {link0_, link1_};
  j["replay_window_s"] = {a, b};
  double sum = 0;
  std::size_t k = 0;
  for (std::size_t i = 0; i < track_.t.size(); ++i)
    if (track_.t[i] >= a && track_.t[i] <= b) sum += source_head_drag_[i], ++k;
  if (k) j["source_head_drag_n"] = sum / static_cast<double>(k);
  const PlanarTrack::At pa = track_.at(a), pb = track_.at(b);
  j["path_speed_m_s"] = b > a ? std::hypot(pb.c[0] - pa.c[0], pb.c[1] - pa.c[1]) / (b - a) : 0.0;
}

void DragRod::oscillation_summary(json& j) const {
  const double t_end = samples_.back().first;
  // Oscillation: each half-cycle between velocity reversals; the steady force
  // is the mean lateral force over the half-cycle's second half, and the rise
  // fraction the part of the half-cycle before the force first reaches 90 % of
  // it (paper Fig. 8: about 1/5 at A = 1.59 cm).
  j["amplitude_m"] = c_.amplitude;
  j["frequency_hz"] = c_.frequency;
  const double half = 0.5 / c_.frequency;
  // Velocity reversals at t = start + (k + 1/2) half ... with x = A sin: v = 0 at quarter cycles.
  std::vector<double> rise, steady;
  for (int k = 0;; ++k) {
    const double a = c_.start_time + (0.5 + k) * half, b = a + half;
    if (b > t_end + 1e-12) break;
    double sum = 0;
    std::size_t n = 0;
    for (const auto& [t, p] : samples_)
      if (t >= a + 0.5 * half && t <= b) sum += p.lateral, ++n;
    if (n == 0) continue;
    const double level = sum / n;
    double t90 = b;
    for (const auto& [t, p] : samples_)
      if (t >= a && t <= b && std::abs(p.lateral) >= 0.9 * std::abs(level) &&
          p.lateral * level > 0) {
        t90 = t;
        break;
      }
    steady.push_back(std::abs(level));
    rise.push_back((t90 - a) / half);
  }
  j["half_cycles"] = rise.size();
  j["steady_lateral_force_n"] = steady;
  j["rise_fraction_of_half_cycle"] = rise;
  if (!rise.empty()) {
    double m = 0;
    for (double r : rise) m += r;
    j["mean_rise_fraction"] = m / rise.size();
  }
}

void DragRod::summarize(json& summary, Console& con) const {
  const json dj = this->summary();
  summary["drag"] = dj;
  summary["error"]["max_body_overlap_over_diameter"] = dj["max_overlap_over_diameter"];
  if (dj.contains("drag_n"))
    con.line(fmt::format(
        "Drag: {:.4g} N (std {:.3g}); long faces F_par {:.4g} N, F_perp {:.4g} N; end caps "
        "F_par {:.4g} N, F_perp {:.4g} N, of which the tail cap {:.4g} N against the axis (mean "
        "over t = {:.3g}..{:.3g} s)",
        dj["drag_n"].get<double>(), dj["drag_std_n"].get<double>(),
        dj["long_faces"]["F_par_n"].get<double>(), dj["long_faces"]["F_perp_n"].get<double>(),
        dj["end_caps"]["F_par_n"].get<double>(), dj["end_caps"]["F_perp_n"].get<double>(),
        dj["tail_cap_F_axial_n"].get<double>(), dj["window_s"][0].get<double>(),
        dj["window_s"][1].get<double>()));
  if (dj.contains("source_head_drag_n"))
    con.line(
        fmt::format("Replay: the swim's head drag over the same stretch of its motion, "
                    "t = {:.3g}..{:.3g} s: {:.4g} N; the path's mean speed {:.4g} m/s",
                    dj["replay_window_s"][0].get<double>(), dj["replay_window_s"][1].get<double>(),
                    dj["source_head_drag_n"].get<double>(), dj["path_speed_m_s"].get<double>()));
  if (dj.contains("mean_rise_fraction"))
    con.line(fmt::format(
        "Oscillation: {} half-cycles, force reaches 90 % of its steady value after {:.3f} of a "
        "half-cycle on average",
        dj["half_cycles"].get<int>(), dj["mean_rise_fraction"].get<double>()));
}

void DragRod::snapshot(io::H5mdFile& h5, std::int64_t step, double t) {
  record_body(h5, "rod", layer_->prisms(), poses_, loads_, step, t);
}

}  // namespace sandfish::run
