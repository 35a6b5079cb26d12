#include "sandfish/run/vacuum.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <memory>

#include "sandfish/errors.hpp"
#include "sandfish/run/loop.hpp"
#include "sandfish/run/setup.hpp"
#include "sandfish/run/swim_kind.hpp"
#include "sandfish/wall_clock.hpp"

namespace sandfish::run {
using nlohmann::json;

namespace {

// The swimmer stepping alone, with its running measurements: actuator work
// (trapezoid rule over each step), the joints' RMS torque, the worst tracking
// error, the COM's drift and the largest angular momentum.
class VacuumSwimmer : public Body {
 public:
  VacuumSwimmer(const scene::Scene& s, const TimeStep& ts)
      : s_(s), ts_(ts), sw_(swimmer_config(s, ts.dt)), n_(sw_.links()) {
    c0_ = sw_.com();
    ke0_ = sw_.kinetic_energy();
    tau_sq_.assign(n_ - 1, 0.0);
  }
  const swimmer::Swimmer& swimmer() const { return sw_; }

  void step(dem::Engine*) override {
    const double t0 = wall_seconds();
    const auto rate0 = sw_.joint_rates();
    sw_.step();
    ++steps_;
    mb_time_ += wall_seconds() - t0;
    const auto tau = sw_.joint_torques(), rate = sw_.joint_rates();
    // Locals, so that the compiler vectorises this loop as it always has: the
    // sum's roundings depend on it (scripts/hash_outputs.py).
    double work = work_;
    const double dt = ts_.dt;
    std::vector<double>& tau_sq = tau_sq_;
    for (int j = 0; j < n_ - 1; ++j) {
      // The motor impulse changes the rate within the step: trapezoid rule.
      work += tau[j] * 0.5 * (rate0[j] + rate[j]) * dt;
      tau_sq[j] += tau[j] * tau[j];
    }
    work_ = work;
    const auto tr = sw_.tracking();
    worst_track_ = std::max(worst_track_, tr.error);
    if (const auto why = sw_.tracking_failure(tr, s_.swimmer->max_tracking_error, steps_);
        !why.empty())
      throw InstabilityError(why);
    if (!std::isfinite(sw_.kinetic_energy()))
      throw InstabilityError(fmt::format(
          "the swimmer's state became non-finite at step {} (t = {:.6g} s); lower the time "
          "step (swimmer.steps_per_cycle or time.dt)",
          steps_, sw_.time()));
  }

  void record(io::H5mdFile& h5, std::int64_t step, double t) override;
  void save(StateMap& s) const override {
    sw_.save_state(s, "vacuum.mb.");
    s.put("vacuum.counters", {static_cast<double>(steps_), c0_[0], c0_[1], c0_[2], ke0_,
                              worst_track_, drift_, lmax_, work_, mb_time_});
    s.put("vacuum.torque_squared", tau_sq_);
  }
  void restore(const StateMap& s) {
    sw_.restore_state(s, "vacuum.mb.");
    const auto& c = s.vec("vacuum.counters", 10);
    steps_ = static_cast<std::uint64_t>(c[0]);
    c0_ = {c[1], c[2], c[3]};
    ke0_ = c[4], worst_track_ = c[5], drift_ = c[6], lmax_ = c[7], work_ = c[8], mb_time_ = c[9];
    tau_sq_ = s.vec("vacuum.torque_squared", n_ - 1);
  }
  void summarize(json& summary, Console& con) const override;
  double time() const override { return sw_.time(); }
  std::uint64_t steps() const override { return steps_; }
  std::string thermo_header() const override {
    return fmt::format("{:>10} {:>11} {:>12} {:>12} {:>12} {:>12}", "Step", "Time", "KinEng",
                       "ActWork", "COMdrift", "TrackErr");
  }
  std::string thermo_row() const override {
    return fmt::format("{:>10} {:>11.5g} {:>12.5g} {:>12.5g} {:>12.4g} {:>12.3g}", steps_,
                       sw_.time(), sw_.kinetic_energy(), work_, drift_, worst_track_);
  }

 private:
  const scene::Scene& s_;
  TimeStep ts_;
  swimmer::Swimmer sw_;
  int n_;
  std::uint64_t steps_ = 0;
  swimmer::V3 c0_;
  double ke0_ = 0, worst_track_ = 0, drift_ = 0, lmax_ = 0, work_ = 0, mb_time_ = 0;
  std::vector<double> tau_sq_;
};

void VacuumSwimmer::record(io::H5mdFile& h5, std::int64_t step, double t) {
  const auto links = sw_.links_state();
  std::vector<double> pos(3 * n_), heading(n_);
  for (int k = 0; k < n_; ++k) {
    for (int d = 0; d < 3; ++d) pos[3 * k + d] = links[k].pos[d];
    heading[k] = links[k].heading;
  }
  record_swimmer(h5, sw_, step, t);
  const auto tau = sw_.joint_torques(), rate = sw_.joint_rates();
  std::vector<double> power(n_ - 1);
  for (int j = 0; j < n_ - 1; ++j) power[j] = tau[j] * rate[j];
  const hsize_t nj = n_ - 1, nl = n_;
  const std::string g = "/observables/swimmer/";
  h5.append(g + "joint_power", step, t, power.data(), {nj}, "W");
  h5.append(g + "link_position", step, t, pos.data(), {nl, 3}, "m");
  h5.append(g + "link_heading", step, t, heading.data(), {nl}, "rad");
  const auto L = sw_.angular_momentum();
  h5.append(g + "angular_momentum", step, t, L.data(), {3}, "kg m+2 s-1");
  h5.append(g + "tracking_error", step, t, sw_.tracking_error(), "rad");
  h5.append(g + "kinetic_energy", step, t, sw_.kinetic_energy(), "J");
  if (step == 0) return;  // the drift and momentum bounds are over the steps
  const auto c = sw_.com();
  drift_ = std::max(drift_, std::hypot(c[0] - c0_[0], c[1] - c0_[1]));
  lmax_ = std::max(lmax_, std::abs(L[2]));
}

void VacuumSwimmer::summarize(json& summary, Console& con) const {
  const auto steps = static_cast<std::int64_t>(steps_);
  std::vector<double> tau_rms(n_ - 1);
  for (int j = 0; j < n_ - 1; ++j)
    tau_rms[j] = std::sqrt(tau_sq_[j] / std::max<std::int64_t>(1, steps));
  const double dke = sw_.kinetic_energy() - ke0_;
  const auto& gait = sw_.gait();
  summary["time"] = {
      {"dt_s", ts_.dt}, {"dt_auto", ts_.automatic}, {"steps", steps}, {"simulated_s", sw_.time()}};
  summary["performance"]["multibody_us_per_step"] = steps ? 1e6 * mb_time_ / steps : 0.0;
  summary["swimmer"] = {{"body", s_.swimmer->body},
                        {"mesh", s_.swimmer->mesh},
                        {"segments", n_},
                        {"mass_kg", sw_.total_mass()},
                        {"wavelength_m", gait.wavelength()},
                        {"amplitude_m", gait.amplitude()},
                        {"frequency_hz", gait.frequency()},
                        {"solver", s_.swimmer->solver},
                        {"torque_rms_n_m", tau_rms},
                        {"actuator_work_j", work_},
                        {"kinetic_energy_change_j", dke}};
  summary["error"] = {{"max_tracking_error_rad", worst_track_},
                      {"com_drift_m", drift_},
                      {"max_angular_momentum_kg_m2_s", lmax_},
                      {"energy_balance_residual",
                       std::abs(work_ - dke) / std::max(1e-300, std::abs(work_) + std::abs(dke))},
                      {"guards_fired", json::array()}};
  con.line(fmt::format("{:.1f} us per multibody step ({} solver)",
                       steps ? 1e6 * mb_time_ / steps : 0.0, s_.swimmer->solver));
  con.line(
      fmt::format("Tracking error {:.3g} rad; COM drift {:.3g} m; actuator work {:.4g} J vs "
                  "kinetic energy change {:.4g} J",
                  worst_track_, drift_, work_, dke));
}

}  // namespace

RunResult run_vacuum(RunContext& ctx) {
  const scene::Scene& s = ctx.s;
  const TimeStep ts = choose_time_step(s, 0);
  VacuumSwimmer body(s, ts);
  const auto& sw = body.swimmer();
  const auto& gait = sw.gait();
  ctx.con.line(
      fmt::format("Swimmer: {} body, {} segments, {:.4g} kg; lambda = {:.4g} m, A = {:.4g} m, "
                  "f = {:g} Hz; dt = {:.4g} s; solver {}",
                  s.swimmer->body, sw.links(), sw.total_mass(), gait.wavelength(), gait.amplitude(),
                  gait.frequency(), ts.dt, s.swimmer->solver));
  // A checkpoint: the swimmer, its sums and the loop where they were; the
  // partial run.h5 continued after the checkpoint's step.
  const std::optional<io::GrainFile> ckpt = checkpoint_to_resume(ctx);
  if (ckpt && !ckpt->whole_state())
    throw UsageError(ctx.dir +
                     "/checkpoint.h5 is not a whole-state checkpoint; run without --resume");
  if (ckpt) body.restore(ckpt->state);
  const std::unique_ptr<io::H5mdFile> h5 =
      results_file(ctx, ckpt ? std::optional<std::uint64_t>(ckpt->step) : std::nullopt);
  Loop loop(s, ctx.con, *h5, ctx.dir, nullptr, &body, ts.dt, s.time.duration);
  loop.interrupt_after(ctx.opt.interrupt_after_step);
  loop.set_author(ctx.author());
  if (ckpt) {
    loop.restore(ckpt->state);
    ctx.con.line(fmt::format("Resuming from {}/checkpoint.h5 at step {} (t = {:.6g} s)", ctx.dir,
                             ckpt->step, ckpt->time));
  }
  loop.start(!ckpt, false);
  loop.run_until(s.time.duration);
  loop.finish();
  json summary = summary_header(ctx);
  summary["performance"] = {{"loop_s", loop.loop_seconds()}};
  body.summarize(summary, ctx.con);
  ctx.con.line(
      fmt::format("Loop time of {:.4g} s for {} steps", loop.loop_seconds(), loop.loop_steps()));
  return write_results(ctx, *h5, summary);
}

}  // namespace sandfish::run
