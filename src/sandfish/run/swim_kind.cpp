#include "sandfish/run/swim_kind.hpp"

#include <fmt/format.h>

#include <cmath>

#include "sandfish/dem/bed.hpp"
#include "sandfish/errors.hpp"
#include "sandfish/linalg.hpp"
#include "sandfish/run/ledger.hpp"
#include "sandfish/run/placement.hpp"
#include "sandfish/run/setup.hpp"
#include "sandfish/run/visual.hpp"
#include "sandfish/wall_clock.hpp"

namespace sandfish::run {
using nlohmann::json;

using sandfish::cross;

std::optional<WallReach> body_at_wall(const std::vector<contact::SegmentPose>& poses,
                                      const std::vector<body::Segment>& segments,
                                      const std::array<double, 3>& box, double clearance) {
  for (size_t k = 0; k < poses.size() && k < segments.size(); ++k) {
    const auto& p = poses[k];
    const auto& g = segments[k];
    // The segment's box about its centre of mass, in world axes: R[a] is its
    // axis a (along, across, up) in the world.
    const double half[3] = {std::max(g.x1 - g.com[0], g.com[0] - g.x0), 0.5 * g.width,
                            0.5 * g.height};
    double ext[3] = {0, 0, 0};
    for (int d = 0; d < 3; ++d)
      for (int a = 0; a < 3; ++a) ext[d] += std::abs(p.R[a][d]) * half[a];
    // Named only when a wall is reached: this runs at every multibody step.
    const auto who = [&] {
      return fmt::format("segment {} of {} ({}; 0 is the tail)", k, poses.size(),
                         k == 0                  ? "the tail"
                         : k + 1 == poses.size() ? "the snout"
                                                 : "the body");
    };
    const auto low = [&](int d) { return p.pos[d] - ext[d]; };
    const auto high = [&](int d) { return p.pos[d] + ext[d]; };
    if (low(2) < clearance)
      return WallReach{"floor", fmt::format("{} reaches z = {:.4g} m, within {:.3g} m of the floor",
                                            who(), low(2), clearance)};
    const char* axis[2] = {"x", "y"};
    for (int d = 0; d < 2; ++d) {
      if (low(d) < clearance)
        return WallReach{fmt::format("wall at {} = 0", axis[d]),
                         fmt::format("{} reaches {} = {:.4g} m, within {:.3g} m of the wall", who(),
                                     axis[d], low(d), clearance)};
      if (high(d) > box[d] - clearance)
        return WallReach{fmt::format("wall at {} = {:g} m", axis[d], box[d]),
                         fmt::format("{} reaches {} = {:.4g} m, within {:.3g} m of the wall", who(),
                                     axis[d], high(d), clearance)};
    }
  }
  return std::nullopt;
}

SwimCoupling::SwimCoupling(const scene::Scene& s, dem::Engine& e, Console& con,
                           const StateMap* restore)
    : s_(s) {
  const auto& w = *s.swimmer;
  substeps_ = w.coupling_substeps;
  swimmer::SwimmerConfig cfg = swimmer_config(s, e.params().dt * substeps_);
  if (restore) {
    const auto& o = restore->vec("swim.origin", 3);
    cfg.origin = {o[0], o[1], o[2]};
  } else if (w.depth) {
    // Height of the body axis: the top surface `depth` below the bed surface.
    // The surface as the bed kind measures it (bins of the smallest diameter).
    const dem::BedStats st = dem::measure_bed(e, smallest_diameter(e));
    double h = 0;
    for (const auto& seg : cfg.body.segments) h = std::max(h, seg.height);
    cfg.origin[2] = st.surface_height - *w.depth - 0.5 * h;
    // The body must fit between the floor and the surface (with a grain
    // radius of clearance below: a body on the floor has no grains under it).
    const double floor_gap = cfg.origin[2] - 0.5 * h;
    if (floor_gap < e.max_radius())
      throw SceneError(s.resolved.at_path("swimmer.depth")->mark, "swimmer.depth",
                       fmt::format("{:g} m puts the body's bottom at z = {:.3g} m, less than a "
                                   "grain radius above the floor (bed surface at {:.4g} m, body "
                                   "{:.3g} m tall); the deepest placement is {:.4g} m",
                                   *w.depth, floor_gap, st.surface_height, h,
                                   st.surface_height - h - e.max_radius()));
    con.line(fmt::format("Bed surface at {:.4g} m; body axis at {:.4g} m (top {:.4g} m deep)",
                         st.surface_height, cfg.origin[2], *w.depth));
  }
  layer_ =
      std::make_unique<contact::BodyContactLayer>(cfg.body, e.params().material(s.material.mu_bp));
  sw_ = std::make_unique<swimmer::Swimmer>(cfg);
  segments_ = cfg.body.segments;
  origin_ = cfg.origin;
  acc_.assign(sw_->links(), contact::SegmentLoad{});
  loads_ = acc_;
  if (restore) {
    this->restore(*restore);
  } else {
    refresh_poses();
    // Inclined (swimmer.incline_deg), the snout lies below the tail by
    // L sin(incline); the check above sees only the body's height.
    if (const auto at = body_at_wall(poses_, segments_, e.params().box, e.max_radius()))
      throw SceneError(s.resolved.at_path("swimmer")->mark, "swimmer",
                       fmt::format("the body as placed reaches the container's {}: {} (the body "
                                   "meets only grains, and needs a grain radius of them between "
                                   "it and every wall); place it higher (swimmer.depth), away "
                                   "from the walls (swimmer.position), or less inclined "
                                   "(swimmer.incline_deg)",
                                   at->wall, at->detail));
    const std::size_t removed = remove_overlapping(*layer_, e, poses_);
    con.line(
        fmt::format("Swimmer placed: {} grains overlapping it removed, {} left; multibody "
                    "every {} DEM steps",
                    removed, e.grains().size(), substeps_));
  }
  // Active region: the body's contacts must reach active grains only.
  margin_ = w.active_margin;
  for (const auto& seg : cfg.body.segments) {
    reach_ = std::max(reach_, 0.5 * std::hypot(seg.length, seg.width, seg.height));
    seg_mass_.push_back(seg.mass);
    seg_izz_.push_back(seg.Izz);
  }
  snout_cap_offset_ = cfg.body.segments.back().x1 - cfg.body.segments.back().com[0];
  check_active_margin(s, "swimmer.active_margin", margin_, e);
  if (margin_ > 0 && !restore) {  // a restored engine has its region
    update_region(e);
    e.invalidate();
    con.line(fmt::format("Active region: {:g} m around the body", margin_));
  }
}

namespace {
// Poses and loads as flat arrays: per segment pos, R (3 x 3), vel, omega;
// force, torque, force by face (5 x 3), contacts.
std::vector<double> flat(const std::vector<contact::SegmentPose>& poses) {
  std::vector<double> v;
  for (const auto& p : poses) {
    v.insert(v.end(), p.pos.begin(), p.pos.end());
    for (const auto& c : p.R) v.insert(v.end(), c.begin(), c.end());
    v.insert(v.end(), p.vel.begin(), p.vel.end());
    v.insert(v.end(), p.omega.begin(), p.omega.end());
  }
  return v;
}
void unflat(const std::vector<double>& v, std::vector<contact::SegmentPose>& poses) {
  const double* x = v.data();
  auto take = [&x](contact::V3& a) {
    for (double& c : a) c = *x++;
  };
  for (auto& p : poses) {
    take(p.pos);
    for (auto& c : p.R) take(c);
    take(p.vel);
    take(p.omega);
  }
}
std::vector<double> flat(const std::vector<contact::SegmentLoad>& loads) {
  std::vector<double> v;
  for (const auto& L : loads) {
    v.insert(v.end(), L.force.begin(), L.force.end());
    v.insert(v.end(), L.torque.begin(), L.torque.end());
    for (const auto& f : L.by_face) v.insert(v.end(), f.begin(), f.end());
    v.push_back(L.contacts);
  }
  return v;
}
void unflat(const std::vector<double>& v, std::vector<contact::SegmentLoad>& loads) {
  const double* x = v.data();
  auto take = [&x](contact::V3& a) {
    for (double& c : a) c = *x++;
  };
  for (auto& L : loads) {
    take(L.force);
    take(L.torque);
    for (auto& f : L.by_face) take(f);
    L.contacts = static_cast<int>(*x++);
  }
}
constexpr std::size_t kPose = 18, kLoad = 22, kMark = 22, kSample = 7;
}  // namespace

void SwimCoupling::save(StateMap& s) const {
  sw_->save_state(s, "swim.mb.");
  layer_->save_state(s, "swim.contacts.");
  s.put("swim.origin", {origin_[0], origin_[1], origin_[2]});
  s.put("swim.poses", flat(poses_));
  s.put("swim.loads", flat(loads_));
  s.put("swim.accumulated", flat(acc_));
  s.put("swim.counters", {static_cast<double>(count_), static_cast<double>(steps_), max_overlap_,
                          max_track_, static_cast<double>(contacts_), act_power_});
  auto sums = [](const Sums& u) {
    return std::vector<double>{u.actuator_work,     u.medium_work,    u.head_work,
                               u.head_drag_impulse, u.net_impulse[0], u.net_impulse[1],
                               u.net_impulse[2]};
  };
  s.put("swim.sums", sums(acc_sum_));
  std::vector<double> m, q;
  for (const auto& k : marks_) {
    const auto& L = k.medium;
    for (double x :
         {k.t, k.body_energy, L.kinetic, L.potential, L.elastic, L.dissipated, L.input_work,
          L.exchanged, k.com[0], k.com[1], k.com[2], k.com_vel[0], k.com_vel[1], k.com_vel[2]})
      m.push_back(x);
    const auto u = sums(k.sums);
    m.insert(m.end(), u.begin(), u.end());
    m.push_back(0);  // spare
  }
  for (const auto& a : samples_)
    for (double x : {a.t, a.v[0], a.v[1], a.v[2], a.axis[0], a.axis[1], a.axis[2]}) q.push_back(x);
  s.put("swim.marks", std::move(m));
  s.put("swim.samples", std::move(q));
}

void SwimCoupling::restore(const StateMap& s) {
  const std::size_t n = sw_->links();
  sw_->restore_state(s, "swim.mb.");
  layer_->restore_state(s, "swim.contacts.");
  poses_.resize(n);
  unflat(s.vec("swim.poses", kPose * n), poses_);
  unflat(s.vec("swim.loads", kLoad * n), loads_);
  unflat(s.vec("swim.accumulated", kLoad * n), acc_);
  const auto& c = s.vec("swim.counters", 6);
  count_ = static_cast<int>(c[0]);
  steps_ = static_cast<std::uint64_t>(c[1]);
  max_overlap_ = c[2], max_track_ = c[3];
  contacts_ = static_cast<int>(c[4]);
  act_power_ = c[5];
  auto sums = [](const double* u) { return Sums{u[0], u[1], u[2], u[3], {u[4], u[5], u[6]}}; };
  acc_sum_ = sums(s.vec("swim.sums", 7).data());
  const auto& m = s.vec("swim.marks");
  marks_.clear();
  for (std::size_t i = 0; i + kMark <= m.size(); i += kMark) {
    const double* x = m.data() + i;
    Mark k;
    k.t = x[0], k.body_energy = x[1];
    k.medium = dem::Ledger{x[2], x[3], x[4], x[5], x[6], x[7]};
    k.com = {x[8], x[9], x[10]};
    k.com_vel = {x[11], x[12], x[13]};
    k.sums = sums(x + 14);
    marks_.push_back(k);
  }
  const auto& q = s.vec("swim.samples");
  samples_.clear();
  for (std::size_t i = 0; i + kSample <= q.size(); i += kSample) {
    const double* x = q.data() + i;
    samples_.push_back(Sample{x[0], {x[1], x[2], x[3]}, {x[4], x[5], x[6]}});
  }
}

void SwimCoupling::update_region(dem::Engine& e) const {
  if (margin_ > 0) e.set_active_region(region_around(poses_, reach_, margin_));
}

void SwimCoupling::refresh_poses() {
  const auto links = sw_->links_state();
  const auto n = sw_->plane_normal();
  poses_.resize(links.size());
  for (size_t k = 0; k < links.size(); ++k) {
    auto& p = poses_[k];
    p.pos = links[k].pos;
    p.R = {links[k].axis, cross(n, links[k].axis), n};
    p.vel = links[k].vel;
    p.omega = {links[k].omega * n[0], links[k].omega * n[1], links[k].omega * n[2]};
  }
}

void SwimCoupling::extrapolate(double dt) {
  const auto n = sw_->plane_normal();
  for (auto& p : poses_) {
    for (int d = 0; d < 3; ++d) p.pos[d] += p.vel[d] * dt;
    const double a = (p.omega[0] * n[0] + p.omega[1] * n[1] + p.omega[2] * n[2]) * dt;
    const contact::V3 x = p.R[0], y = p.R[1];
    for (int d = 0; d < 3; ++d) {
      p.R[0][d] = x[d] * std::cos(a) + y[d] * std::sin(a);
      p.R[1][d] = y[d] * std::cos(a) - x[d] * std::sin(a);
    }
  }
}

void SwimCoupling::check_inside(const dem::Engine& e) const {
  const auto at = body_at_wall(poses_, segments_, e.params().box, e.max_radius());
  if (!at) return;
  const double inc = s_.swimmer->incline_deg;
  throw InstabilityError(fmt::format(
      "the body reached the container's {} at t = {:.4g} s: {}. The body meets only grains, "
      "never the walls, so it would go on through the {}; the run stops here. Keep it inside "
      "the bed for the whole run: start it higher or farther from the wall (swimmer.depth, "
      "swimmer.position), swim fewer cycles (time.duration), or use a larger bed{}",
      at->wall, e.time(), at->detail, at->wall,
      inc != 0 ? fmt::format(" (inclined by {:g} deg, the body sinks {:.2g} m for every metre "
                             "it swims)",
                             inc, std::sin(std::abs(inc) * M_PI / 180))
               : std::string()));
}

void SwimCoupling::step(dem::Engine* engine) {
  dem::Engine& e = *engine;
  const double dt = e.params().dt;
  update_region(e);
  e.begin_step();
  const bool stepped = count_ == 0;
  auto& times = e.times_mutable();
  if (stepped) {
    // The multibody takes one step with the loads averaged over the last
    // substeps. It needs neither the grains nor their forces, so it runs on
    // one thread of the grain-pair pass while the others compute the pairs
    // (Engine::compute_forces(alongside)); the body layer below needs both.
    times.multibody += e.compute_forces([&] {
      for (int k = 0; k < sw_->links(); ++k) {
        const double inv = 1.0 / substeps_;
        const auto& a = acc_[k];
        sw_->add_external(k, {a.force[0] * inv, a.force[1] * inv, a.force[2] * inv},
                          {a.torque[0] * inv, a.torque[1] * inv, a.torque[2] * inv});
      }
      sw_->step();
      acc_.assign(sw_->links(), contact::SegmentLoad{});
      refresh_poses();
      // Torques and rates change only when the multibody steps.
      const auto tau = sw_->joint_torques(), rate = sw_->joint_rates();
      act_power_ = 0;
      for (size_t j = 0; j < tau.size(); ++j) act_power_ += tau[j] * rate[j];
      const auto tr = sw_->tracking();
      max_track_ = std::max(max_track_, tr.error);
      if (const auto why = sw_->tracking_failure(tr, s_.swimmer->max_tracking_error, e.steps());
          !why.empty())
        throw InstabilityError(why);
    });
    check_inside(e);
  } else {
    const double t0 = wall_seconds();
    extrapolate(dt);
    times.multibody += wall_seconds() - t0;
    e.compute_forces();
  }
  count_ = (count_ + 1) % substeps_;
  const double t1 = wall_seconds();
  const auto st = layer_->apply(e, poses_, loads_);
  times.body += wall_seconds() - t1;
  contacts_ = st.contacts;
  max_overlap_ = std::max(max_overlap_, st.max_overlap);
  for (size_t k = 0; k < loads_.size(); ++k)
    for (int d = 0; d < 3; ++d) {
      acc_[k].force[d] += loads_[k].force[d];
      acc_[k].torque[d] += loads_[k].torque[d];
    }
  e.finish_step();
  ++steps_;
  const double t2 = wall_seconds();
  measure(e, stepped);
  times.measure += wall_seconds() - t2;
}

// Power and forces of the current step (DESIGN.md section 4).
void SwimCoupling::instant(Instant& m) const {
  const size_t n = loads_.size();
  m = Instant{};
  m.segment_power.assign(n, 0);
  for (size_t k = 0; k < n; ++k) {
    const auto& p = poses_[k];
    const auto& L = loads_[k];
    // Power the segment delivers to the grains: -(F . v + T . omega).
    m.segment_power[k] =
        -(L.force[0] * p.vel[0] + L.force[1] * p.vel[1] + L.force[2] * p.vel[2] +
          L.torque[0] * p.omega[0] + L.torque[1] * p.omega[1] + L.torque[2] * p.omega[2]);
    m.medium_power += m.segment_power[k];
    for (int d = 0; d < 3; ++d) m.net_force[d] += L.force[d];
  }
  // The in-plane part of the net force (the part that reaches Bullet).
  const auto nrm = sw_->plane_normal();
  const double fn = m.net_force[0] * nrm[0] + m.net_force[1] * nrm[1] + m.net_force[2] * nrm[2];
  for (int d = 0; d < 3; ++d) m.net_force[d] -= fn * nrm[d];
  // Head (DESIGN.md section 4): the snout end cap for the uniform body, the
  // whole tapered head (the last sixth of the segments) otherwise. Head drag
  // is the force against the snout's axis.
  const auto& hp = poses_.back();
  contact::V3 hf{0, 0, 0};
  if (s_.swimmer->body == "uniform") {
    hf = loads_.back().by_face[static_cast<int>(contact::FaceKind::SnoutCap)];
    // Velocity of the cap's centre: v + omega x (a x_axis), a = COM to cap.
    const double a = snout_cap_offset_;
    const contact::V3 r{a * hp.R[0][0], a * hp.R[0][1], a * hp.R[0][2]};
    const contact::V3 w = cross(hp.omega, r);
    m.head_power =
        -(hf[0] * (hp.vel[0] + w[0]) + hf[1] * (hp.vel[1] + w[1]) + hf[2] * (hp.vel[2] + w[2]));
  } else {
    for (size_t k = n - n / 6; k < n; ++k) {
      for (int d = 0; d < 3; ++d) hf[d] += loads_[k].force[d];
      m.head_power += m.segment_power[k];
    }
  }
  m.head_drag = -(hf[0] * hp.R[0][0] + hf[1] * hp.R[0][1] + hf[2] * hp.R[0][2]);
}

double SwimCoupling::body_energy() const {
  // Kinetic energy of the segments plus their potential energy in gravity.
  double E = 0;
  const auto& g = s_.gravity;
  for (size_t k = 0; k < poses_.size(); ++k) {
    const auto& p = poses_[k];
    const double v2 = p.vel[0] * p.vel[0] + p.vel[1] * p.vel[1] + p.vel[2] * p.vel[2];
    const double w2 = p.omega[0] * p.omega[0] + p.omega[1] * p.omega[1] + p.omega[2] * p.omega[2];
    E += 0.5 * seg_mass_[k] * v2 + 0.5 * seg_izz_[k] * w2 -
         seg_mass_[k] * (g[0] * p.pos[0] + g[1] * p.pos[1] + g[2] * p.pos[2]);
  }
  return E;
}

void SwimCoupling::measure(const dem::Engine& e, bool stepped) {
  const double ta = s_.swimmer->actuation_start, f = s_.swimmer->frequency;
  const double t = e.time(), dt = e.params().dt;
  if (t < ta) return;
  Instant m;
  instant(m);
  // Running integrals since actuation (the summary differences them between
  // cycle boundaries, so its means are over whole cycles).
  acc_sum_.actuator_work += act_power_ * dt;
  acc_sum_.medium_work += m.medium_power * dt;
  acc_sum_.head_work += m.head_power * dt;
  acc_sum_.head_drag_impulse += m.head_drag * dt;
  for (int d = 0; d < 3; ++d) acc_sum_.net_impulse[d] += m.net_force[d] * dt;
  // Half a step of tolerance: the run's last step lands on the last boundary.
  const int cycle = static_cast<int>(std::floor((t - ta) * f + 0.5 * dt * f));
  if (static_cast<int>(marks_.size()) <= cycle) {
    Mark k;
    k.t = t;
    k.com = sw_->com();
    k.com_vel = sw_->com_velocity();
    k.sums = acc_sum_;
    k.body_energy = body_energy();
    k.medium = e.ledger();
    marks_.push_back(k);
  }
  if (stepped) {
    Sample q;
    q.t = t;
    q.v = sw_->com_velocity();
    const auto &a = poses_.front().pos, &b = poses_.back().pos;
    q.axis = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    samples_.push_back(q);
  }
}

void record_swimmer(io::H5mdFile& h5, const swimmer::Swimmer& sw, std::int64_t step, double t) {
  const std::string g = "/observables/swimmer/";
  const auto c = sw.com(), v = sw.com_velocity();
  h5.append(g + "com_position", step, t, c.data(), {3}, "m");
  h5.append(g + "com_velocity", step, t, v.data(), {3}, "m s-1");
  const auto beta = sw.joint_angles(), target = sw.prescribed_angles(sw.time()),
             tau = sw.joint_torques();
  const hsize_t nj = beta.size();
  h5.append(g + "joint_angle", step, t, beta.data(), {nj}, "rad");
  h5.append(g + "joint_angle_prescribed", step, t, target.data(), {nj}, "rad");
  h5.append(g + "joint_torque", step, t, tau.data(), {nj}, "N m");
}

void SwimCoupling::record(io::H5mdFile& h5, std::int64_t step, double t) {
  record_swimmer(h5, *sw_, step, t);
  const int n = sw_->links();
  const std::string g = "/observables/swimmer/";
  std::vector<double> pos(3 * n), vel(3 * n), force(3 * n), torque(3 * n);
  for (int k = 0; k < n; ++k)
    for (int d = 0; d < 3; ++d) {
      pos[3 * k + d] = poses_[k].pos[d];
      vel[3 * k + d] = poses_[k].vel[d];
      force[3 * k + d] = loads_[k].force[d];
      torque[3 * k + d] = loads_[k].torque[d];
    }
  const hsize_t nl = n;
  h5.append(g + "link_position", step, t, pos.data(), {nl, 3}, "m");
  h5.append(g + "link_velocity", step, t, vel.data(), {nl, 3}, "m s-1");
  std::vector<double> om(n);
  const auto nrm = sw_->plane_normal();
  for (int k = 0; k < n; ++k)
    om[k] = poses_[k].omega[0] * nrm[0] + poses_[k].omega[1] * nrm[1] + poses_[k].omega[2] * nrm[2];
  h5.append(g + "link_omega", step, t, om.data(), {nl}, "rad s-1");
  h5.append(g + "segment_force", step, t, force.data(), {nl, 3}, "N");
  h5.append(g + "segment_torque", step, t, torque.data(), {nl, 3}, "N m");
  Instant m;
  instant(m);
  h5.append(g + "segment_power", step, t, m.segment_power.data(), {nl}, "W");
  const auto tau = sw_->joint_torques(), rate = sw_->joint_rates();
  std::vector<double> jp(tau.size());
  for (size_t k = 0; k < tau.size(); ++k) jp[k] = tau[k] * rate[k];
  h5.append(g + "joint_power", step, t, jp.data(), {static_cast<hsize_t>(jp.size())}, "W");
  h5.append(g + "net_force", step, t, m.net_force.data(), {3}, "N");
  h5.append(g + "head_drag", step, t, m.head_drag, "N");
  h5.append(g + "head_power", step, t, m.head_power, "W");
  h5.append(g + "medium_power", step, t, m.medium_power, "W");
  h5.append(g + "actuator_power", step, t, act_power_, "W");
  h5.append(g + "body_contacts", step, t, static_cast<double>(contacts_), "");
}

json SwimCoupling::summary() const {
  json j;
  const auto& gait = sw_->gait();
  const double f = s_.swimmer->frequency, vw = f * gait.wavelength();
  j["body"] = s_.swimmer->body;
  j["body_mass_kg"] = sw_->total_mass();
  j["wavelength_m"] = gait.wavelength();
  j["wave_speed_m_s"] = vw;
  j["coupling_substeps"] = substeps_;
  j["active_margin_m"] = margin_;
  j["max_tracking_error_rad"] = max_track_;
  j["max_body_overlap_over_diameter"] = max_overlap_;
  const int cycles = static_cast<int>(marks_.size()) - 1;
  j["whole_cycles"] = std::max(0, cycles);
  if (cycles < 1) return j;
  // Everything below is over whole cycles, from the first boundary to the last.
  const Mark& a = marks_.front();
  const Mark& b = marks_.back();
  const double T = b.t - a.t;
  const contact::V3 dx{b.com[0] - a.com[0], b.com[1] - a.com[1], b.com[2] - a.com[2]};
  const double dist = std::hypot(dx[0], dx[1], dx[2]);
  const double v = dist / T;
  j["mean_forward_speed_m_s"] = v;
  j["wave_efficiency"] = v / vw;
  // Forward axis: the displacement over the whole cycles; lateral = normal x forward.
  const auto nrm = sw_->plane_normal();
  const contact::V3 ex{dx[0] / dist, dx[1] / dist, dx[2] / dist};
  const contact::V3 ey = cross(nrm, ex);
  j["forward_direction"] = {ex[0], ex[1], ex[2]};
  oscillation_summary(j, a, b, ex, ey, v);
  force_summary(j, a, b, ex);
  power_summary(j, a, b, cycles, v);
  return j;
}

// Forward-speed oscillation: Fourier series of the COM's forward velocity
// over the whole cycles (harmonics of f up to kHarmonics f; the rest is grain
// noise); the yaw's largest excursion from its mean.
void SwimCoupling::oscillation_summary(json& j, const Mark& a, const Mark& b, const contact::V3& ex,
                                       const contact::V3& ey, double v) const {
  const double f = s_.swimmer->frequency;
  constexpr int kHarmonics = 10;
  std::vector<double> vt, tt;
  std::vector<double> yaw;
  for (const auto& q : samples_) {
    if (q.t < a.t || q.t > b.t) continue;
    tt.push_back(q.t - a.t);
    vt.push_back(q.v[0] * ex[0] + q.v[1] * ex[1] + q.v[2] * ex[2]);
    yaw.push_back(std::atan2(q.axis[0] * ey[0] + q.axis[1] * ey[1] + q.axis[2] * ey[2],
                             q.axis[0] * ex[0] + q.axis[1] * ex[1] + q.axis[2] * ex[2]));
  }
  if (vt.size() < 4 * kHarmonics) return;
  const double M = static_cast<double>(vt.size());
  double mean = 0;
  for (double x : vt) mean += x;
  mean /= M;
  std::array<double, kHarmonics + 1> ca{}, sa{};
  int dominant = 1;
  double best = -1;
  for (int h = 1; h <= kHarmonics; ++h) {
    for (size_t i = 0; i < vt.size(); ++i) {
      const double ph = 2 * M_PI * h * f * tt[i];
      ca[h] += 2.0 / M * vt[i] * std::cos(ph);
      sa[h] += 2.0 / M * vt[i] * std::sin(ph);
    }
    const double amp = std::hypot(ca[h], sa[h]);
    if (amp > best) best = amp, dominant = h;
  }
  double lo = 1e300, hi = -1e300;
  for (int i = 0; i < 1000; ++i) {
    const double ph = 2 * M_PI * i / 1000.0;
    double x = mean;
    for (int h = 1; h <= kHarmonics; ++h) x += ca[h] * std::cos(h * ph) + sa[h] * std::sin(h * ph);
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
  j["speed_oscillation_p2p_over_mean"] = (hi - lo) / v;
  j["speed_oscillation_dominant_frequency_over_f"] = dominant;
  double ymean = 0;
  for (double x : yaw) ymean += x;
  ymean /= static_cast<double>(yaw.size());
  double ymax = 0;
  for (double x : yaw) ymax = std::max(ymax, std::abs(x - ymean));
  j["max_yaw_deg"] = ymax * 180 / M_PI;
}

// Head drag and net force over the whole cycles, and the body's momentum
// balance: joint forces are internal, so the impulse of the in-plane grain
// forces and gravity equals the change of M v_com (relative to the head
// drag's impulse).
void SwimCoupling::force_summary(json& j, const Mark& a, const Mark& b,
                                 const contact::V3& ex) const {
  const double T = b.t - a.t, mass = sw_->total_mass();
  const auto nrm = sw_->plane_normal();
  j["mean_head_drag_n"] = (b.sums.head_drag_impulse - a.sums.head_drag_impulse) / T;
  const contact::V3 net{(b.sums.net_impulse[0] - a.sums.net_impulse[0]) / T,
                        (b.sums.net_impulse[1] - a.sums.net_impulse[1]) / T,
                        (b.sums.net_impulse[2] - a.sums.net_impulse[2]) / T};
  j["mean_net_force_n"] = {net[0], net[1], net[2]};
  j["mean_net_forward_force_n"] = net[0] * ex[0] + net[1] * ex[1] + net[2] * ex[2];
  // Gravity's in-plane part (an inclined plane) adds M g_plane T.
  const double gn = s_.gravity[0] * nrm[0] + s_.gravity[1] * nrm[1] + s_.gravity[2] * nrm[2];
  double r2 = 0;
  for (int d = 0; d < 3; ++d) {
    const double imp =
        b.sums.net_impulse[d] - a.sums.net_impulse[d] + mass * (s_.gravity[d] - gn * nrm[d]) * T;
    const double dp = mass * (b.com_vel[d] - a.com_vel[d]);
    r2 += (imp - dp) * (imp - dp);
  }
  const double drag_impulse = b.sums.head_drag_impulse - a.sums.head_drag_impulse;
  j["momentum_balance_residual"] = drag_impulse != 0 ? std::sqrt(r2) / std::abs(drag_impulse) : 0.0;
}

// Power both ways, the head's share, cost of transport and the body's energy
// balance: actuator work = work on the grains + change of the body's kinetic
// and potential energy; then the whole run's balance.
void SwimCoupling::power_summary(json& j, const Mark& a, const Mark& b, int cycles,
                                 double v) const {
  const double T = b.t - a.t, mass = sw_->total_mass();
  const double W_act = b.sums.actuator_work - a.sums.actuator_work;
  const double W_med = b.sums.medium_work - a.sums.medium_work;
  const double W_head = b.sums.head_work - a.sums.head_work;
  const double dE = b.body_energy - a.body_energy;
  const double P = W_act / T;
  j["mean_actuator_power_w"] = P;
  j["mean_power_to_medium_w"] = W_med / T;
  j["power_relative_difference"] = W_act != 0 ? (W_act - W_med) / W_act : 0.0;
  j["head_power_share"] = W_med != 0 ? W_head / W_med : 0.0;
  j["work_per_cycle_j"] = W_act / cycles;
  j["cost_of_transport_j_per_kg_m"] = P / (mass * v);
  const double g = std::hypot(s_.gravity[0], s_.gravity[1], s_.gravity[2]);
  j["cost_of_transport_dimensionless"] = g > 0 ? P / (mass * g * v) : 0.0;
  j["body_energy_change_j"] = dE;
  j["body_energy_balance_residual"] = W_act != 0 ? (W_act - W_med - dE) / W_act : 0.0;
  energy_summary(j, a, b, W_act);
}

// The whole run's energy balance over the measured cycles: actuator work =
// change of the body's energy + change of the grains' kinetic, potential and
// elastic energy (body contacts included) + dissipation in every contact -
// energy moved in by active-region changes.
void SwimCoupling::energy_summary(json& j, const Mark& a, const Mark& b, double W_act) const {
  const MediumBalance m = medium_balance(a.medium, b.medium);
  j["medium_energy_balance"] = m.json();
  const double rest = b.body_energy - a.body_energy + m.energy_change + m.dissipated - m.exchanged;
  j["dissipated_j"] = m.dissipated;
  j["dissipated_share_of_actuator_work"] = W_act != 0 ? m.dissipated / W_act : 0.0;
  j["energy_balance_residual"] = W_act != 0 ? (W_act - rest) / W_act : 0.0;
}

void SwimCoupling::summarize(json& summary, Console& con) const {
  const json sj = this->summary();
  summary["swim"] = sj;
  // The swim run's own error indicators beside the bed's, and the whole
  // run's balance (body and grains) over the measured cycles.
  json& e = summary["error"];
  e["max_body_overlap_over_diameter"] = sj["max_body_overlap_over_diameter"];
  e["max_tracking_error_rad"] = sj["max_tracking_error_rad"];
  for (const char* k :
       {"energy_balance_residual", "body_energy_balance_residual", "momentum_balance_residual"})
    if (sj.contains(k)) e[k] = sj[k];
  if (!sj.contains("mean_forward_speed_m_s")) return;
  con.line(fmt::format(
      "Swimming: {:.4g} m/s over {} cycles, wave efficiency {:.3f}, head drag {:.3g} N, actuator "
      "power {:.3g} W ({:.3g} J per cycle), power to the medium {:.3g} W, head share {:.2f}",
      sj["mean_forward_speed_m_s"].get<double>(), sj["whole_cycles"].get<int>(),
      sj["wave_efficiency"].get<double>(), sj["mean_head_drag_n"].get<double>(),
      sj["mean_actuator_power_w"].get<double>(), sj["work_per_cycle_j"].get<double>(),
      sj["mean_power_to_medium_w"].get<double>(), sj["head_power_share"].get<double>()));
  if (sj.contains("max_yaw_deg"))
    con.line(fmt::format(
        "  speed oscillation {:.2f} peak-to-peak over mean at {} f; yaw {:.3g} deg; cost of "
        "transport {:.3g} J/(kg m); energy balance residual {:.2e}",
        sj["speed_oscillation_p2p_over_mean"].get<double>(),
        sj["speed_oscillation_dominant_frequency_over_f"].get<int>(),
        sj["max_yaw_deg"].get<double>(), sj["cost_of_transport_j_per_kg_m"].get<double>(),
        sj["energy_balance_residual"].get<double>()));
}

void SwimCoupling::snapshot(io::H5mdFile& h5, std::int64_t step, double t) {
  record_body(h5, "swimmer", layer_->prisms(), poses_, loads_, step, t);
}

}  // namespace sandfish::run
