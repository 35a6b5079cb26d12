#include "sandfish/run/rft_run.hpp"

#include <fmt/format.h>

#include <chrono>

#include "sandfish/io/atomic.hpp"
#include "sandfish/io/h5md.hpp"
#include "sandfish/rft/swim.hpp"
#include "sandfish/run/model.hpp"
#include "sandfish/version.hpp"
#include "sandfish/wall_clock.hpp"

namespace sandfish::run {
using nlohmann::json;

RunResult run_rft(const scene::Scene& s, const RunOptions& opt, Console& con,
                  const std::string& dir) {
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
  cfg.body_law = {c.body_law[0], c.body_law[1], c.body_law[2], c.body_law[3]};
  cfg.head_law = {c.head_law[0], c.head_law[1], c.head_law[2], c.head_law[3]};
  const rft::SwimResult r = rft::swim(cfg);
  const double wall = wall_seconds() - t0;

  io::H5mdFile h5(dir + "/run.h5", {s.resolved_yaml, opt.command_line, s.seed});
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
  json summary;
  summary["scene"] = s.name;
  summary["kind"] = s.kind;
  summary["sandfish_version"] = std::string(kVersion) + " (" + kGitVersion + ")";
  summary["rft"] = {{"model", c.model},
                    {"body", w.body},
                    {"a_over_lambda", w.a_over_lambda},
                    {"frequency_hz", w.frequency},
                    {"depth_m", c.depth},
                    {"incline_deg", w.incline_deg},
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
  h5.finish();
  io::write_text_atomic(dir + "/summary.json", summary.dump(2) + "\n");
  con.line(
      fmt::format("RFT ({}): speed {:.4g} m/s, wave efficiency {:.3f}, yaw amplitude {:.2f} deg, "
                  "mean head drag {:.3g} N, mean power {:.3g} W ({:.3g} s)",
                  c.model, r.speed, r.efficiency, r.yaw_amplitude * 180 / 3.141592653589793,
                  r.mean_head_drag, r.mean_power, wall));
  con.line("Results in " + dir + "/ (run.h5, summary.json, log.txt)");
  return {dir, summary};
}

}  // namespace sandfish::run
