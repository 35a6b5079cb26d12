#include "sandfish/rft/rft_swimming.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace sandfish::rft {

namespace {

// Element positions (no velocities) at gait time t, wave frame.
std::vector<Element> shape_at(const SwimConfig& cfg, const swimmer::Gait& g, double t) {
  const auto P = g.vertices(t);
  const auto& segs = cfg.body.segments;
  const int n = static_cast<int>(segs.size());
  std::vector<Element> els(n + 1);
  double max_area = 0;
  for (int k = 0; k < n; ++k) {
    const auto& s = segs[k];
    const double dx = P[k + 1][0] - P[k][0], dy = P[k + 1][1] - P[k][1];
    const double len = std::hypot(dx, dy);
    const double u = (s.com[0] - s.x0) / s.length;  // COM fraction along the chord
    Element& e = els[k];
    e.axis = {dx / len, dy / len};
    e.pos = {P[k][0] + u * dx, P[k][1] + u * dy};
    e.area = s.height * s.length;  // sagittal area
    e.head = false;
    max_area = std::max({max_area, s.end0.area, s.end1.area});
  }
  // The head: the body's largest transverse section (1.6 x 1.6 cm for both
  // paper bodies, as in the paper's RFT), at the snout tip.
  Element& h = els[n];
  h.axis = els[n - 1].axis;
  h.pos = P[n];
  h.area = max_area;
  h.head = true;
  return els;
}

void set_depths(const SwimConfig& cfg, std::vector<Element>& els, const V2& centre,
                double heading) {
  // Depth grows along the descending body axis for an incline.
  const double s = std::sin(cfg.incline_deg * std::numbers::pi / 180);
  for (auto& e : els) {
    const double along =
        (e.pos[0] - centre[0]) * std::cos(heading) + (e.pos[1] - centre[1]) * std::sin(heading);
    e.depth = std::max(0.0, cfg.depth + along * s);
  }
}

V2 rot(const V2& v, double th) {
  return {v[0] * std::cos(th) - v[1] * std::sin(th), v[0] * std::sin(th) + v[1] * std::cos(th)};
}

V2 com_of(const SwimConfig& cfg, const std::vector<Element>& els) {
  V2 c{0, 0};
  double m = 0;
  for (size_t k = 0; k < cfg.body.segments.size(); ++k) {
    const double mk = cfg.body.segments[k].mass;
    c[0] += mk * els[k].pos[0];
    c[1] += mk * els[k].pos[1];
    m += mk;
  }
  return {c[0] / m, c[1] / m};
}

}  // namespace

std::vector<Element> elements_from(const SwimConfig& cfg, const std::vector<V2>& pos,
                                   const std::vector<V2>& vel, const std::vector<V2>& axis,
                                   double snout_omega) {
  const auto& segs = cfg.body.segments;
  const size_t n = segs.size();
  std::vector<Element> els(n + 1);
  double max_area = 0;
  for (size_t k = 0; k < n; ++k) {
    const auto& s = segs[k];
    els[k] = {pos[k], vel[k], axis[k], s.height * s.length, cfg.depth, false};
    max_area = std::max({max_area, s.end0.area, s.end1.area});
  }
  const double a = segs[n - 1].x1 - segs[n - 1].com[0];
  els[n] = {{pos[n - 1][0] + a * axis[n - 1][0], pos[n - 1][1] + a * axis[n - 1][1]},
            {vel[n - 1][0] - snout_omega * a * axis[n - 1][1],
             vel[n - 1][1] + snout_omega * a * axis[n - 1][0]},
            axis[n - 1],
            max_area,
            cfg.depth,
            true};
  return els;
}

std::vector<Element> shape_elements(const SwimConfig& cfg, const swimmer::Gait& g, double t) {
  const double d = 1e-6 / cfg.gait.frequency;
  auto a = shape_at(cfg, g, t - d), b = shape_at(cfg, g, t + d), e = shape_at(cfg, g, t);
  for (size_t k = 0; k < e.size(); ++k)
    e[k].vel = {(b[k].pos[0] - a[k].pos[0]) / (2 * d), (b[k].pos[1] - a[k].pos[1]) / (2 * d)};
  return e;
}

SwimResult swim(const SwimConfig& cfg) {
  const int n = static_cast<int>(cfg.body.segments.size());
  swimmer::Gait g(cfg.gait, cfg.body.length, n);
  SwimResult r;
  r.wavelength = g.wavelength();
  r.amplitude = g.amplitude();
  const double f = cfg.gait.frequency, T = 1 / f, dt = T / cfg.steps_per_cycle;
  const double vw = f * g.wavelength();

  if (cfg.model == "forward") {
    // The shape over one cycle does not depend on U: compute it once.
    std::vector<std::vector<Element>> cycle(cfg.steps_per_cycle);
    std::vector<V2> centre(cfg.steps_per_cycle);
    for (int i = 0; i < cfg.steps_per_cycle; ++i) {
      cycle[i] = shape_elements(cfg, g, (i + 0.5) * dt);
      centre[i] = com_of(cfg, cycle[i]);
      set_depths(cfg, cycle[i], centre[i], 0);
    }
    // <F_x>(U) over one cycle; decreasing in U (more drag, less thrust).
    auto mean_fx = [&](double U, bool record) {
      double sum = 0;
      for (int i = 0; i < cfg.steps_per_cycle; ++i) {
        const double t = (i + 0.5) * dt;
        auto els = cycle[i];
        const V2 c = centre[i];
        for (auto& e : els) e.vel[0] += U;
        const Forces F = forces(els, cfg.ref, cfg.body_law, cfg.head_law, c);
        sum += F.total[0];
        if (record) {
          double power = 0;
          for (size_t k = 0; k < els.size(); ++k)
            power -= F.f[k][0] * els[k].vel[0] + F.f[k][1] * els[k].vel[1];
          r.t.push_back(t);
          r.vx.push_back(U);
          r.vy.push_back(0);
          r.x.push_back(c[0] + U * t);
          r.y.push_back(c[1]);
          r.heading.push_back(0);
          r.head_drag.push_back(-F.f[n][0]);
          r.net_fx.push_back(F.total[0]);
          r.power.push_back(power);
          r.segment_force.push_back(F.f);
        }
      }
      return sum / cfg.steps_per_cycle;
    };
    double lo = -vw, hi = 2 * vw;
    for (int it = 0; it < 80; ++it) {
      const double mid = 0.5 * (lo + hi);
      (mean_fx(mid, false) > 0 ? lo : hi) = mid;
    }
    r.speed = 0.5 * (lo + hi);
    mean_fx(r.speed, true);
  } else {
    // Pose of the wave frame: the body's COM at p (lab), wave axis at angle th.
    V2 p{0, 0};
    double th = 0;
    V2 guess{0.5 * vw, 0};
    double wguess = 0;
    const int steps = cfg.cycles * cfg.steps_per_cycle;
    for (int i = 0; i <= steps; ++i) {
      const double t = i * dt;
      const auto shape = shape_elements(cfg, g, t);
      const V2 c0 = com_of(cfg, shape);
      // Deformation velocity relative to the COM, rotated into the lab.
      V2 cdot{0, 0};
      double m = 0;
      for (int k = 0; k < n; ++k) {
        cdot[0] += cfg.body.segments[k].mass * shape[k].vel[0];
        cdot[1] += cfg.body.segments[k].mass * shape[k].vel[1];
        m += cfg.body.segments[k].mass;
      }
      cdot = {cdot[0] / m, cdot[1] / m};
      auto lab = [&](const V2& V, double W) {
        std::vector<Element> els = shape;
        for (auto& e : els) {
          const V2 rel = rot({e.pos[0] - c0[0], e.pos[1] - c0[1]}, th);
          const V2 dv = rot({e.vel[0] - cdot[0], e.vel[1] - cdot[1]}, th);
          e.pos = {p[0] + rel[0], p[1] + rel[1]};
          e.vel = {V[0] + dv[0] - W * rel[1], V[1] + dv[1] + W * rel[0]};
          e.axis = rot(e.axis, th);
        }
        set_depths(cfg, els, p, th);
        return els;
      };
      auto residual = [&](const V2& V, double W, std::array<double, 3>& out) {
        const auto els = lab(V, W);
        const Forces F = forces(els, cfg.ref, cfg.body_law, cfg.head_law, p);
        out = {F.total[0], F.total[1], F.torque / cfg.body.length};
        return F;
      };
      // Newton with a finite-difference Jacobian, from the last solution.
      V2 V = guess;
      double W = wguess;
      std::array<double, 3> res;
      for (int it = 0; it < 50; ++it) {
        residual(V, W, res);
        const double norm = std::abs(res[0]) + std::abs(res[1]) + std::abs(res[2]);
        if (norm < 1e-12) break;
        Eigen::Matrix3d J;
        const double h[3] = {1e-7 * vw, 1e-7 * vw, 1e-7 * vw / cfg.body.length};
        for (int c = 0; c < 3; ++c) {
          V2 Vp = V;
          double Wp = W;
          if (c < 2)
            Vp[c] += h[c];
          else
            Wp += h[c];
          std::array<double, 3> rp;
          residual(Vp, Wp, rp);
          for (int row = 0; row < 3; ++row) J(row, c) = (rp[row] - res[row]) / h[c];
        }
        // Solve J d = -res (LU with partial pivoting).
        const Eigen::PartialPivLU<Eigen::Matrix3d> lu(J);
        if (std::abs(lu.determinant()) < 1e-300) break;
        const Eigen::Vector3d d = lu.solve(-Eigen::Vector3d(res[0], res[1], res[2]));
        // Backtracking: accept the largest step 2^-m that reduces the residual.
        const double n0 = norm;
        double lam = 1;
        for (int m = 0; m < 30; ++m, lam *= 0.5) {
          std::array<double, 3> rt;
          residual({V[0] + lam * d[0], V[1] + lam * d[1]}, W + lam * d[2], rt);
          if (std::abs(rt[0]) + std::abs(rt[1]) + std::abs(rt[2]) < n0) break;
        }
        V[0] += lam * d[0];
        V[1] += lam * d[1];
        W += lam * d[2];
      }
      r.max_residual =
          std::max(r.max_residual, std::abs(res[0]) + std::abs(res[1]) + std::abs(res[2]));
      guess = V;
      wguess = W;
      const auto els = lab(V, W);
      const Forces F = forces(els, cfg.ref, cfg.body_law, cfg.head_law, p);
      double power = 0;
      for (size_t k = 0; k < els.size(); ++k)
        power -= F.f[k][0] * els[k].vel[0] + F.f[k][1] * els[k].vel[1];
      r.t.push_back(t);
      r.x.push_back(p[0]);
      r.y.push_back(p[1]);
      r.heading.push_back(th);
      r.vx.push_back(V[0]);
      r.vy.push_back(V[1]);
      // Head drag: against the head's motion along the body's mean direction (+x).
      r.head_drag.push_back(-F.f[n][0]);
      r.net_fx.push_back(F.total[0]);
      r.power.push_back(power);
      r.segment_force.push_back(F.f);
      // Explicit step of the pose (midpoint would need a second solve).
      p[0] += V[0] * dt;
      p[1] += V[1] * dt;
      th += W * dt;
    }
    // Last cycle: mean velocity, its direction, yaw.
    const int a = steps - cfg.steps_per_cycle, b = steps;
    const double dx = r.x[b] - r.x[a], dy = r.y[b] - r.y[a];
    r.speed = std::hypot(dx, dy) / T;
    const double dir = std::atan2(dy, dx);
    double vy_mean = 0, hmin = 1e9, hmax = -1e9;
    for (int i = a; i < b; ++i) {
      vy_mean += -std::sin(dir) * r.vx[i] + std::cos(dir) * r.vy[i];
      hmin = std::min(hmin, r.heading[i]);
      hmax = std::max(hmax, r.heading[i]);
    }
    r.lateral_drift = vy_mean / cfg.steps_per_cycle;
    r.yaw_amplitude = 0.5 * (hmax - hmin);
  }
  const size_t a = r.t.size() - cfg.steps_per_cycle;
  for (size_t i = a; i < r.t.size(); ++i) {
    r.mean_head_drag += r.head_drag[i] / cfg.steps_per_cycle;
    r.mean_power += r.power[i] / cfg.steps_per_cycle;
  }
  r.efficiency = r.speed / vw;
  return r;
}

}  // namespace sandfish::rft
