#include "sandfish/run/vacuum.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>

#include "sandfish/errors.hpp"
#include "sandfish/io/atomic.hpp"
#include "sandfish/io/h5md.hpp"
#include "sandfish/run/model.hpp"
#include "sandfish/run/swim.hpp"
#include "sandfish/version.hpp"
#include "sandfish/wall_clock.hpp"

namespace sandfish::run {
using nlohmann::json;

RunResult run_vacuum(const scene::Scene& s, const RunOptions& opt, Console& con,
                     const std::string& dir) {
  const TimeStep ts = choose_time_step(s, 0);
  swimmer::Swimmer sw(swimmer_config(s, ts.dt));
  const int n = sw.links();
  const auto& gait = sw.gait();
  con.line(
      fmt::format("Swimmer: {} body, {} segments, {:.4g} kg; lambda = {:.4g} m, A = {:.4g} m, "
                  "f = {:g} Hz; dt = {:.4g} s; solver {}",
                  s.swimmer->body, n, sw.total_mass(), gait.wavelength(), gait.amplitude(),
                  gait.frequency(), ts.dt, s.swimmer->solver));
  io::H5mdFile h5(dir + "/run.h5", {s.resolved_yaml, opt.command_line, s.seed});
  const auto steps = static_cast<std::int64_t>(std::llround(s.time.duration / ts.dt));
  const auto n_obs = std::max<std::int64_t>(1, std::llround(s.output.observables_interval / ts.dt));
  const auto n_thermo = std::max<std::int64_t>(1, std::llround(s.output.thermo_interval / ts.dt));
  const auto c0 = sw.com();
  double worst_track = 0, drift = 0, lmax = 0, work = 0, mb_time = 0;
  const double ke0 = sw.kinetic_energy();
  std::vector<double> tau_sq(n - 1, 0.0);
  std::int64_t tau_samples = 0;

  auto record = [&](std::int64_t step) {
    const double t = sw.time();
    const auto links = sw.links_state();
    std::vector<double> pos(3 * n), heading(n);
    for (int k = 0; k < n; ++k) {
      for (int d = 0; d < 3; ++d) pos[3 * k + d] = links[k].pos[d];
      heading[k] = links[k].heading;
    }
    record_swimmer(h5, sw, step, t);
    const auto tau = sw.joint_torques(), rate = sw.joint_rates();
    std::vector<double> power(n - 1);
    for (int j = 0; j < n - 1; ++j) power[j] = tau[j] * rate[j];
    const hsize_t nj = n - 1, nl = n;
    const std::string g = "/observables/swimmer/";
    h5.append(g + "joint_power", step, t, power.data(), {nj}, "W");
    h5.append(g + "link_position", step, t, pos.data(), {nl, 3}, "m");
    h5.append(g + "link_heading", step, t, heading.data(), {nl}, "rad");
    const auto L = sw.angular_momentum();
    h5.append(g + "angular_momentum", step, t, L.data(), {3}, "kg m2 s-1");
    h5.append(g + "tracking_error", step, t, sw.tracking_error(), "rad");
    h5.append(g + "kinetic_energy", step, t, sw.kinetic_energy(), "J");
  };

  con.line(fmt::format("{:>10} {:>11} {:>12} {:>12} {:>12} {:>12}", "Step", "Time", "KinEng",
                       "ActWork", "COMdrift", "TrackErr"));
  record(0);
  const double loop0 = wall_seconds();
  for (std::int64_t step = 1; step <= steps; ++step) {
    const double t0 = wall_seconds();
    const auto rate0 = sw.joint_rates();
    sw.step();
    mb_time += wall_seconds() - t0;
    const auto tau = sw.joint_torques(), rate = sw.joint_rates();
    for (int j = 0; j < n - 1; ++j) {
      // The motor impulse changes the rate within the step: trapezoid rule.
      work += tau[j] * 0.5 * (rate0[j] + rate[j]) * ts.dt;
      tau_sq[j] += tau[j] * tau[j];
    }
    ++tau_samples;
    const auto tr = sw.tracking();
    worst_track = std::max(worst_track, tr.error);
    if (const auto why = sw.tracking_failure(tr, s.swimmer->max_tracking_error, step);
        !why.empty()) {
      h5.abandon("unstable: tracking error");
      throw InstabilityError(why);
    }
    if (!std::isfinite(sw.kinetic_energy())) {
      h5.abandon("unstable: non-finite state");
      throw InstabilityError(fmt::format(
          "the swimmer's state became non-finite at step {} (t = {:.6g} s); lower the time "
          "step (swimmer.steps_per_cycle or time.dt)",
          step, sw.time()));
    }
    if (step % n_obs == 0) {
      record(step);
      const auto c = sw.com();
      drift = std::max(drift, std::hypot(c[0] - c0[0], c[1] - c0[1]));
      lmax = std::max(lmax, std::abs(sw.angular_momentum()[2]));
    }
    if (step % n_thermo == 0)
      con.line(fmt::format("{:>10} {:>11.5g} {:>12.5g} {:>12.5g} {:>12.4g} {:>12.3g}", step,
                           sw.time(), sw.kinetic_energy(), work, drift, worst_track));
    con.progress(sw.time(), s.time.duration, step);
    if (interrupted()) {
      const std::string why = fmt::format("interrupted at step {} (t = {:.6g} s)", step, sw.time());
      h5.abandon(why);
      con.line("Interrupted: " + why + "; results left as " + h5.partial_path());
      throw Interrupted(why);
    }
  }
  const double loop = wall_seconds() - loop0;
  con.line(
      fmt::format("Loop time of {:.4g} s for {} steps: {:.1f} us per multibody step ({} solver)",
                  loop, steps, steps ? 1e6 * mb_time / steps : 0.0, s.swimmer->solver));
  std::vector<double> tau_rms(n - 1);
  for (int j = 0; j < n - 1; ++j)
    tau_rms[j] = std::sqrt(tau_sq[j] / std::max<std::int64_t>(1, tau_samples));
  const double dke = sw.kinetic_energy() - ke0;
  json summary;
  summary["scene"] = s.name;
  summary["kind"] = s.kind;
  summary["sandfish_version"] = std::string(kVersion) + " (" + kGitVersion + ")";
  summary["time"] = {
      {"dt_s", ts.dt}, {"dt_auto", ts.automatic}, {"steps", steps}, {"simulated_s", sw.time()}};
  summary["performance"] = {{"loop_s", loop},
                            {"multibody_us_per_step", steps ? 1e6 * mb_time / steps : 0.0}};
  summary["swimmer"] = {{"body", s.swimmer->body},
                        {"mesh", s.swimmer->mesh},
                        {"segments", n},
                        {"mass_kg", sw.total_mass()},
                        {"wavelength_m", gait.wavelength()},
                        {"amplitude_m", gait.amplitude()},
                        {"frequency_hz", gait.frequency()},
                        {"solver", s.swimmer->solver},
                        {"torque_rms_n_m", tau_rms},
                        {"actuator_work_j", work},
                        {"kinetic_energy_change_j", dke}};
  summary["error"] = {{"max_tracking_error_rad", worst_track},
                      {"com_drift_m", drift},
                      {"max_angular_momentum_kg_m2_s", lmax},
                      {"energy_balance_residual",
                       std::abs(work - dke) / std::max(1e-300, std::abs(work) + std::abs(dke))},
                      {"guards_fired", json::array()}};
  h5.finish();
  io::write_text_atomic(dir + "/summary.json", summary.dump(2) + "\n");
  con.line(
      fmt::format("Tracking error {:.3g} rad; COM drift {:.3g} m; actuator work {:.4g} J vs "
                  "kinetic energy change {:.4g} J",
                  worst_track, drift, work, dke));
  con.line("Results in " + dir + "/ (run.h5, summary.json, log.txt)");
  return {dir, summary};
}

}  // namespace sandfish::run
