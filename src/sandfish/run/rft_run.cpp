#include "sandfish/run/rft_run.hpp"

#include <fmt/format.h>

#include <chrono>

#include "sandfish/errors.hpp"
#include "sandfish/io/atomic.hpp"
#include "sandfish/io/h5.hpp"
#include "sandfish/io/h5md.hpp"
#include "sandfish/rft/rft_swimming.hpp"
#include "sandfish/run/recorded.hpp"
#include "sandfish/run/setup.hpp"
#include "sandfish/version.hpp"
#include "sandfish/wall_clock.hpp"

namespace sandfish::run {
using nlohmann::json;

namespace {

// Running sums of the comparison: lateral forces' moments, thrust, head drag.
struct AlongSums {
  double sxy = 0, sxx = 0, syy = 0, sx = 0, sy = 0, thrust_rft = 0, thrust_dem = 0;
  double head_rft = 0, head_dem = 0;
  std::size_t m = 0, samples = 0;
};

// RFT's forces at sample i of the recorded kinematics beside the DEM's, into
// the sums and run.h5.
void along_sample(const RecordedSwim& r, size_t i, const rft::SwimConfig& cfg, const rft::V2& ex,
                  AlongSums& S, io::H5mdFile& h5) {
  const size_t n = r.n;
  std::vector<rft::V2> pos(n), vel(n), axis(n);
  for (size_t k = 0; k < n; ++k) {
    pos[k] = r.at(r.P, i, k);
    vel[k] = r.at(r.V, i, k);
  }
  // Segment axes from the neighbouring centres (one-sided at the ends).
  for (size_t k = 0; k < n; ++k) {
    const auto& a = pos[k == 0 ? 0 : k - 1];
    const auto& b = pos[k + 1 == n ? n - 1 : k + 1];
    const double l = std::hypot(b[0] - a[0], b[1] - a[1]);
    axis[k] = {(b[0] - a[0]) / l, (b[1] - a[1]) / l};
  }
  const auto els = rft::elements_from(cfg, pos, vel, axis, r.W.empty() ? 0.0 : r.W[i * n + n - 1]);
  const rft::Forces R = rft::forces(els, cfg.ref, cfg.body_law, cfg.head_law, pos[n / 2]);
  std::vector<double> fr(2 * (n + 1)), fd(2 * n);
  double tr = 0, td = 0;
  for (size_t k = 0; k < n; ++k) {
    const rft::V2 dem = r.at(r.F, i, k);
    fr[2 * k] = R.f[k][0];
    fr[2 * k + 1] = R.f[k][1];
    fd[2 * k] = dem[0];
    fd[2 * k + 1] = dem[1];
    // Lateral components (normal to the segment's axis).
    const double nx = -axis[k][1], ny = axis[k][0];
    const double x = dem[0] * nx + dem[1] * ny, y = R.f[k][0] * nx + R.f[k][1] * ny;
    S.sx += x, S.sy += y, S.sxx += x * x, S.syy += y * y, S.sxy += x * y, ++S.m;
    tr += R.f[k][0] * ex[0] + R.f[k][1] * ex[1];
    td += dem[0] * ex[0] + dem[1] * ex[1];
  }
  fr[2 * n] = R.f[n][0];
  fr[2 * n + 1] = R.f[n][1];
  // DEM body thrust: the segments' forward force without the head cap's drag.
  S.thrust_rft += tr;
  S.thrust_dem += td + r.D[i];
  S.head_rft += -(R.f[n][0] * axis[n - 1][0] + R.f[n][1] * axis[n - 1][1]);
  S.head_dem += r.D[i];
  ++S.samples;
  const auto step = static_cast<std::int64_t>(i);
  h5.append("/observables/rft_along/segment_force", step, r.T[i], fr.data(), {n + 1, 2}, "N");
  h5.append("/observables/rft_along/dem_segment_force", step, r.T[i], fd.data(), {n, 2}, "N");
}

// RFT forces along a swim run's recorded kinematics, beside its DEM forces.
RunResult rft_along(RunContext& ctx, const rft::SwimConfig& cfg) {
  const double t0 = wall_seconds();
  const std::string& src = ctx.s.rft->kinematics;
  const RecordedSwim r =
      read_recorded_swim(src, "rft.kinematics", cfg.body.segments.size(), ctx.con);
  if (r.W.empty()) ctx.con.line("(the head cap moves with the snout segment's centre)");
  const size_t n = r.n, ns = r.ns;
  // Forward axis: the mean link position's displacement over the window.
  size_t i0 = 0;
  while (i0 < ns && r.T[i0] < r.actuation_start) ++i0;
  if (ns - i0 < 2)
    throw IoError(fmt::format("rft.kinematics: {} has fewer than 2 samples after actuation", src));
  rft::V2 c0{0, 0}, c1{0, 0};
  for (size_t k = 0; k < n; ++k)
    for (int d = 0; d < 2; ++d) {
      c0[d] += r.at(r.P, i0, k)[d] / n;
      c1[d] += r.at(r.P, ns - 1, k)[d] / n;
    }
  const double L = std::hypot(c1[0] - c0[0], c1[1] - c0[1]);
  const rft::V2 ex = L > 0 ? rft::V2{(c1[0] - c0[0]) / L, (c1[1] - c0[1]) / L} : rft::V2{1, 0};
  io::H5mdFile h5(ctx.dir + "/run.h5", ctx.info());
  AlongSums S;
  for (size_t i = i0; i < ns; ++i) along_sample(r, i, cfg, ex, S, h5);
  const double M = static_cast<double>(S.m), ns_ = static_cast<double>(S.samples);
  const double cov = S.sxy / M - S.sx / M * S.sy / M;
  const double vx = S.sxx / M - S.sx / M * S.sx / M, vy = S.syy / M - S.sy / M * S.sy / M;
  json summary = summary_header(ctx);
  summary["rft_along"] = {
      {"kinematics", src},
      {"samples", S.samples},
      {"window_s", {r.T[i0], r.T[ns - 1]}},
      {"depth_m", cfg.depth},
      {"lateral_force_correlation", cov / std::sqrt(vx * vy)},
      {"lateral_force_rms_ratio_rft_over_dem", std::sqrt(S.syy / S.sxx)},
      {"mean_body_thrust_n", {{"rft", S.thrust_rft / ns_}, {"dem", S.thrust_dem / ns_}}},
      {"mean_head_drag_n", {{"rft", S.head_rft / ns_}, {"dem", S.head_dem / ns_}}}};
  summary["performance"] = {{"wall_s", wall_seconds() - t0}};
  ctx.con.line(fmt::format(
      "RFT along {} ({} samples): lateral segment forces correlate {:.3f} with the DEM's (RMS "
      "ratio RFT/DEM {:.3f}); body thrust RFT {:.3g} N vs DEM {:.3g} N; head drag RFT {:.3g} N "
      "vs DEM {:.3g} N",
      src, S.samples, cov / std::sqrt(vx * vy), std::sqrt(S.syy / S.sxx), S.thrust_rft / ns_,
      S.thrust_dem / ns_, S.head_rft / ns_, S.head_dem / ns_));
  return write_results(ctx, h5, summary);
}

}  // namespace

RunResult run_rft(RunContext& ctx) {
  const scene::Scene& s = ctx.s;
  Console& con = ctx.con;
  const double t0 = wall_seconds();
  const auto& w = *s.swimmer;
  const auto& c = *s.rft;
  rft::SwimConfig cfg;
  cfg.body = swimmer_body(s);
  cfg.gait = {w.a_over_lambda, w.frequency, w.periods};
  cfg.model = c.model;
  cfg.depth = c.depth;
  cfg.incline_deg = w.incline_deg;
  cfg.cycles = c.cycles;
  cfg.steps_per_cycle = c.steps_per_cycle;
  cfg.body_law = c.body_law;
  cfg.head_law = c.head_law;
  cfg.ref.law_speed = c.law_speed;
  if (!c.kinematics.empty()) return rft_along(ctx, cfg);
  const rft::SwimResult r = rft::swim(cfg);
  const double wall = wall_seconds() - t0;

  io::H5mdFile h5(ctx.dir + "/run.h5", ctx.info());
  const std::string g = "/observables/rft/";
  const size_t nel = r.segment_force.empty() ? 0 : r.segment_force[0].size();
  for (size_t i = 0; i < r.t.size(); ++i) {
    const auto step = static_cast<std::int64_t>(i);
    const double t = r.t[i];
    const double com[2] = {r.x[i], r.y[i]}, vel[2] = {r.vx[i], r.vy[i]};
    h5.append(g + "com_position", step, t, com, {2}, "m");
    h5.append(g + "com_velocity", step, t, vel, {2}, "m s-1");
    h5.append(g + "heading", step, t, r.heading[i], "rad");
    h5.append(g + "head_drag", step, t, r.head_drag[i], "N");
    h5.append(g + "net_force_x", step, t, r.net_fx[i], "N");
    h5.append(g + "power", step, t, r.power[i], "W");
    std::vector<double> f(2 * nel);
    for (size_t k = 0; k < nel; ++k) {
      f[2 * k] = r.segment_force[i][k][0];
      f[2 * k + 1] = r.segment_force[i][k][1];
    }
    h5.append(g + "segment_force", step, t, f.data(), {nel, 2}, "N");
  }
  json summary = summary_header(ctx);
  summary["rft"] = {{"model", c.model},
                    {"body", w.body},
                    {"a_over_lambda", w.a_over_lambda},
                    {"frequency_hz", w.frequency},
                    {"depth_m", c.depth},
                    {"incline_deg", w.incline_deg},
                    {"rate_s_m", {{"body", c.body_law.rate}, {"head", c.head_law.rate}}},
                    {"law_speed_m_s", c.law_speed},
                    {"wavelength_m", r.wavelength},
                    {"amplitude_m", r.amplitude},
                    {"speed_m_s", r.speed},
                    {"wave_efficiency", r.efficiency},
                    {"yaw_amplitude_deg", r.yaw_amplitude * 180 / 3.141592653589793},
                    {"lateral_drift_m_s", r.lateral_drift},
                    {"mean_head_drag_n", r.mean_head_drag},
                    {"mean_power_w", r.mean_power}};
  summary["performance"] = {{"wall_s", wall}};
  summary["error"] = {{"max_force_balance_residual_n", r.max_residual},
                      {"steps_per_cycle", c.steps_per_cycle}};
  con.line(
      fmt::format("RFT ({}): speed {:.4g} m/s, wave efficiency {:.3f}, yaw amplitude {:.2f} deg, "
                  "mean head drag {:.3g} N, mean power {:.3g} W ({:.3g} s)",
                  c.model, r.speed, r.efficiency, r.yaw_amplitude * 180 / 3.141592653589793,
                  r.mean_head_drag, r.mean_power, wall));
  return write_results(ctx, h5, summary);
}

}  // namespace sandfish::run
