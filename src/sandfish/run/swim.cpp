#include "sandfish/run/swim.hpp"

#include <fmt/format.h>

#include <cmath>

#include "sandfish/dem/bed.hpp"
#include "sandfish/errors.hpp"
#include "sandfish/run/model.hpp"
#include "sandfish/wall_clock.hpp"

namespace sandfish::run {
using nlohmann::json;

namespace {
contact::V3 cross(const contact::V3& a, const contact::V3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
}  // namespace

SwimCoupling::SwimCoupling(const scene::Scene& s, dem::Engine& e, Console& con) : s_(s) {
  const auto& w = *s.swimmer;
  substeps_ = w.coupling_substeps;
  swimmer::SwimmerConfig cfg = swimmer_config(s, e.params().dt * substeps_);
  // Height of the body axis: the top surface `depth` below the bed surface.
  if (w.depth) {
    const dem::BedStats st = dem::measure_bed(e, 2 * 1.5e-3);
    double h = 0;
    for (const auto& seg : cfg.body.segments) h = std::max(h, seg.height);
    cfg.origin[2] = st.surface_height - *w.depth - 0.5 * h;
    con.line(fmt::format("Bed surface at {:.4g} m; body axis at {:.4g} m (top {:.4g} m deep)",
                         st.surface_height, cfg.origin[2], *w.depth));
  }
  layer_ = std::make_unique<contact::BodyContactLayer>(cfg.body, s.material.k, s.material.G_n,
                                                       s.material.mu_bp, s.material.slip_kappa);
  sw_ = std::make_unique<swimmer::Swimmer>(cfg);
  refresh_poses();
  // Remove the grains inside the body.
  const auto inside = layer_->overlapping(e, poses_);
  std::vector<char> keep(e.grains().size(), 1);
  for (auto i : inside) keep[i] = 0;
  auto& g = e.grains_mutable();
  g.filter(keep);
  g.renumber();
  e.invalidate();
  con.line(
      fmt::format("Swimmer placed: {} grains overlapping it removed, {} left; multibody "
                  "every {} DEM steps",
                  inside.size(), g.size(), substeps_));
  acc_.assign(sw_->links(), contact::SegmentLoad{});
  loads_ = acc_;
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

void SwimCoupling::step(dem::Engine& e) {
  const double dt = e.params().dt;
  e.begin_step();
  const double t0 = wall_seconds();
  if (count_ == 0) {
    // The multibody takes one step with the loads averaged over the last substeps.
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
  } else {
    extrapolate(dt);
  }
  count_ = (count_ + 1) % substeps_;
  auto& times = e.times_mutable();
  times.external += wall_seconds() - t0;
  e.compute_forces();
  const double t1 = wall_seconds();
  const auto st = layer_->apply(e, poses_, loads_);
  times.external += wall_seconds() - t1;
  contacts_ = st.contacts;
  max_overlap_ = std::max(max_overlap_, st.max_overlap);
  for (size_t k = 0; k < loads_.size(); ++k)
    for (int d = 0; d < 3; ++d) {
      acc_[k].force[d] += loads_[k].force[d];
      acc_[k].torque[d] += loads_[k].torque[d];
    }
  e.finish_step();
  ++steps_;
  // Measurements after actuation: cycle boundaries, head drag, power.
  const double ta = s_.swimmer->actuation_start, f = s_.swimmer->frequency;
  const double t = e.time();
  if (t >= ta) {
    // Half a step of tolerance: the run's last step lands on the last boundary.
    const int cycle = static_cast<int>(std::floor((t - ta) * f + 0.5 * dt * f));
    if (static_cast<int>(cycle_marks_.size()) <= cycle) {
      const auto c = sw_->com();
      cycle_marks_.push_back({t, c[0], c[1], c[2]});
    }
    double pm = 0;
    for (size_t k = 0; k < loads_.size(); ++k) {
      const auto& p = poses_[k];
      pm += -(loads_[k].force[0] * p.vel[0] + loads_[k].force[1] * p.vel[1] +
              loads_[k].force[2] * p.vel[2]);
    }
    // Head drag (DESIGN.md section 4): against the snout's axis, the snout end
    // cap for the uniform body, the whole tapered head (the last sixth) otherwise.
    const auto& hp = poses_.back();
    contact::V3 hf{0, 0, 0};
    if (s_.swimmer->body == "uniform") {
      hf = loads_.back().by_face[static_cast<int>(contact::FaceKind::SnoutCap)];
    } else {
      const size_t n = loads_.size();
      for (size_t k = n - n / 6; k < n; ++k)
        for (int d = 0; d < 3; ++d) hf[d] += loads_[k].force[d];
    }
    head_drag_sum_ += -(hf[0] * hp.R[0][0] + hf[1] * hp.R[0][1] + hf[2] * hp.R[0][2]);
    act_power_sum_ += act_power_;
    med_power_sum_ += pm;
    ++sums_;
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
  std::vector<double> pos(3 * n), force(3 * n), torque(3 * n);
  for (int k = 0; k < n; ++k)
    for (int d = 0; d < 3; ++d) {
      pos[3 * k + d] = poses_[k].pos[d];
      force[3 * k + d] = loads_[k].force[d];
      torque[3 * k + d] = loads_[k].torque[d];
    }
  const hsize_t nl = n;
  h5.append(g + "link_position", step, t, pos.data(), {nl, 3}, "m");
  h5.append(g + "segment_force", step, t, force.data(), {nl, 3}, "N");
  h5.append(g + "segment_torque", step, t, torque.data(), {nl, 3}, "N m");
  h5.append(g + "body_contacts", step, t, static_cast<double>(contacts_), "");
}

json SwimCoupling::summary() const {
  json j;
  const auto& gait = sw_->gait();
  const double f = s_.swimmer->frequency, vw = f * gait.wavelength();
  j["body"] = s_.swimmer->body;
  j["wavelength_m"] = gait.wavelength();
  j["wave_speed_m_s"] = vw;
  j["coupling_substeps"] = substeps_;
  const int cycles = static_cast<int>(cycle_marks_.size()) - 1;
  j["whole_cycles"] = std::max(0, cycles);
  if (cycles >= 1) {
    const auto& a = cycle_marks_.front();
    const auto& b = cycle_marks_.back();
    const double T = b[0] - a[0];
    const double v = std::hypot(b[1] - a[1], b[2] - a[2], b[3] - a[3]) / T;
    j["mean_forward_speed_m_s"] = v;
    j["wave_efficiency"] = v / vw;
  }
  if (sums_ > 0) {
    j["mean_head_drag_n"] = head_drag_sum_ / sums_;
    j["mean_actuator_power_w"] = act_power_sum_ / sums_;
    j["mean_power_to_medium_w"] = med_power_sum_ / sums_;
  }
  j["max_tracking_error_rad"] = max_track_;
  j["max_body_overlap_over_diameter"] = max_overlap_;
  return j;
}

}  // namespace sandfish::run
