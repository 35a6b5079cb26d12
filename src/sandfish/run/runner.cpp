#include "sandfish/run/runner.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <omp.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <numeric>
#include <optional>

#include "sandfish/dem/bed.hpp"
#include "sandfish/errors.hpp"
#include "sandfish/io/atomic.hpp"
#include "sandfish/io/grainfile.hpp"
#include "sandfish/io/h5md.hpp"
#include "sandfish/io/xdmf.hpp"
#include "sandfish/run/console.hpp"
#include "sandfish/run/drag.hpp"
#include "sandfish/run/ledger.hpp"
#include "sandfish/run/model.hpp"
#include "sandfish/run/rft_run.hpp"
#include "sandfish/run/swim.hpp"
#include "sandfish/run/vacuum.hpp"
#include "sandfish/version.hpp"
#include "sandfish/wall_clock.hpp"

namespace sandfish::run {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// A grain-state file (checkpoint or bed) of `g` in the engine's container.
io::GrainFile grain_file(const dem::Engine& e, const dem::Grains& g, double time,
                         std::uint64_t step, const std::string& phase, const std::string& format,
                         const std::string& scene_yaml) {
  io::GrainFile f;
  f.grains = g;
  f.time = time;
  f.step = step;
  f.phase = phase;
  f.format = format;
  f.container = e.params().box;
  f.density = e.params().density;
  f.scene_yaml = scene_yaml;
  return f;
}

// Fraction of the grains slower than `speed`.
double slow_fraction(const dem::Engine& e, double speed) {
  const auto& g = e.grains();
  if (g.size() == 0) return 1;
  std::size_t slow = 0;
  for (std::size_t i = 0; i < g.size(); ++i)
    slow += (g.vx[i] * g.vx[i] + g.vy[i] * g.vy[i] + g.vz[i] * g.vz[i] < speed * speed) ? 1 : 0;
  return static_cast<double>(slow) / g.size();
}

std::int64_t every(double interval, double dt) {
  return std::max<std::int64_t>(1, std::llround(interval / dt));
}

// Records observables, snapshots, thermo lines, checkpoints; watches for
// interrupts and non-finite states. One per run.
class Recorder {
 public:
  Recorder(const scene::Scene& s, Console& con, io::H5mdFile& h5, dem::Engine& e,
           const std::string& dir, double end_time)
      : s_(s), con_(con), h5_(h5), e_(e), dir_(dir), end_(end_time) {
    const double dt = e.params().dt;
    n_obs_ = every(s.output.observables_interval, dt);
    n_thermo_ = every(s.output.thermo_interval, dt);
    n_snap_ = s.output.snapshot_interval > 0 ? every(s.output.snapshot_interval, dt) : 0;
    last_checkpoint_ = wall_seconds();
  }

  void set_end(double t) { end_ = t; }
  void set_phase(const std::string& p) { phase_ = p; }
  // A body puts work in from the account state `base` on: the energy guard
  // then checks the medium's account instead of its total energy.
  void set_work_input(const dem::Ledger& base) { base_ = base; }
  void enable_snapshots(bool on) { snapshots_ = on; }

  void header() {
    con_.line(fmt::format("{:>10} {:>11} {:>12} {:>12} {:>12} {:>10} {:>10} {:>9}", "Step", "Time",
                          "KinEng", "PotEng", "ElastEng", "MaxSpeed", "MaxOvl/d", "Contacts"));
  }

  // After every step.
  void after_step() {
    const auto step = static_cast<std::int64_t>(e_.steps());
    const double t0 = wall_seconds();
    if (step % n_obs_ == 0) observe();
    if (step % n_thermo_ == 0) thermo_line();
    if (snapshots_ && n_snap_ > 0 && step % n_snap_ == 0) snapshot();
    if (s_.output.checkpoint_interval > 0 &&
        t0 - last_checkpoint_ > s_.output.checkpoint_interval) {
      checkpoint();
      last_checkpoint_ = wall_seconds();
    }
    e_.times_mutable().output += wall_seconds() - t0;
    con_.progress(e_.time(), end_, e_.steps());
    if (interrupted()) stop_interrupted();
  }

  void observe() {
    const dem::Thermo th = e_.thermo();
    check(th);
    max_overlap_ = std::max(max_overlap_, th.max_overlap);
    const auto step = static_cast<std::int64_t>(e_.steps());
    const double t = e_.time();
    auto put = [&](const char* name, double v, const char* unit) {
      h5_.append(std::string("/observables/") + name, step, t, v, unit);
    };
    put("kinetic_energy", th.kinetic, "J");
    put("rotational_energy", th.rotational, "J");
    put("potential_energy", th.potential, "J");
    put("elastic_energy", th.elastic, "J");
    put("total_energy", th.kinetic + th.potential + th.elastic, "J");
    // The energy account's running sums (docs/physics.md, "Energy balance").
    const dem::Ledger led = e_.ledger(th);
    put("dissipated_energy", led.dissipated, "J");
    put("input_work", led.input_work, "J");
    put("region_exchange", led.exchanged, "J");
    put("max_speed", th.max_speed, "m s-1");
    put("max_overlap_over_diameter", th.max_overlap, "");
    put("contacts", static_cast<double>(th.contacts), "");
    put("wall_contacts", static_cast<double>(th.wall_contacts), "");
    h5_.append("/observables/momentum", step, t, th.momentum.data(), {3}, "kg m s-1");
    h5_.append("/observables/angular_momentum", step, t, th.angular_momentum.data(), {3},
               "kg m2 s-1");
  }

  void thermo_line() {
    const dem::Thermo th = e_.thermo();
    check(th);
    max_overlap_ = std::max(max_overlap_, th.max_overlap);
    con_.line(
        fmt::format("{:>10} {:>11.5g} {:>12.5g} {:>12.5g} {:>12.5g} {:>10.4g} {:>10.3g} {:>9}",
                    e_.steps(), e_.time(), th.kinetic, th.potential, th.elastic, th.max_speed,
                    th.max_overlap, th.contacts));
  }

  void snapshot() {
    const auto& g = e_.grains();
    const size_t n = g.size();
    if (snap_n_ == 0) {
      snap_n_ = n;
      std::vector<double> radius(n);
      for (size_t i = 0; i < n; ++i) radius[g.id[i]] = g.r[i];
      io::Handle grp = io::require_group(h5_.file(), "/particles/grains");
      io::write_doubles(grp, "radius", radius, {n}, "m");
      io::Handle box = io::require_group(h5_.file(), "/particles/grains/box");
      io::attr_int(box, "dimension", 3);
      io::attr_strings(box, "boundary", {"none", "none", "none"});
      io::write_doubles(box, "edges", {e_.params().box[0], e_.params().box[1], e_.params().box[2]},
                        {3}, "m");
    }
    if (n != snap_n_) return;  // grain count changed (a trimmed bed): snapshots stop
    std::vector<double> pos(3 * n), vel(3 * n);
    for (size_t i = 0; i < n; ++i) {
      const size_t k = 3 * g.id[i];
      pos[k] = g.x[i];
      pos[k + 1] = g.y[i];
      pos[k + 2] = g.z[i];
      vel[k] = g.vx[i];
      vel[k + 1] = g.vy[i];
      vel[k + 2] = g.vz[i];
    }
    const auto step = static_cast<std::int64_t>(e_.steps());
    h5_.append("/particles/grains/position", step, e_.time(), pos.data(), {n, 3}, "m");
    h5_.append("/particles/grains/velocity", step, e_.time(), vel.data(), {n, 3}, "m s-1");
    snap_times_.push_back(e_.time());
  }

  void checkpoint() {
    io::write_grain_file(dir_ + "/checkpoint.h5",
                         grain_file(e_, e_.grains(), e_.time(), e_.steps(), phase_,
                                    "sandfish-checkpoint-1", s_.resolved_yaml));
    ++checkpoints_;
  }

  [[noreturn]] void stop_interrupted() {
    con_.clear_progress();
    checkpoint();
    const std::string why =
        fmt::format("interrupted at step {} (t = {:.6g} s)", e_.steps(), e_.time());
    h5_.abandon(why);
    con_.line("Interrupted: " + why + "; checkpoint written to " + dir_ +
              "/checkpoint.h5 (continue with --resume); results left as " + h5_.partial_path());
    throw Interrupted(why);
  }

  // Guards (docs/stability.md): each stops the run with an InstabilityError
  // naming the step, time and grain, the likely cause and the fix, after
  // writing the last state that passed them to checkpoint.h5.
  void check(const dem::Thermo& th) {
    const auto& g = e_.grains();
    auto fail = [&](const std::string& what, const std::string& msg) {
      write_last_good();
      h5_.abandon("unstable: " + what);
      throw InstabilityError(
          fmt::format("step {}, t = {:.6g} s: {} (the last state that passed "
                      "the checks is in {}/checkpoint.h5)",
                      e_.steps(), e_.time(), msg, dir_));
    };
    if (!std::isfinite(th.kinetic) || !std::isfinite(th.potential)) {
      size_t bad = 0;
      for (size_t i = 0; i < g.size(); ++i)
        if (!std::isfinite(g.x[i] + g.y[i] + g.z[i] + g.vx[i] * g.vx[i] + g.vy[i] * g.vy[i] +
                           g.vz[i] * g.vz[i])) {
          bad = i;
          break;
        }
      fail("non-finite state",
           fmt::format("grain {} has a non-finite position, velocity or kinetic energy: a "
                       "time step too large for the contact stiffness, or an extreme initial "
                       "speed; lower time.dt or use dt: auto, and check the initial velocities",
                       g.id[bad]));
    }
    const auto& L = e_.params().box;
    if (e_.params().walls)
      for (size_t i = 0; i < g.size(); ++i) {
        const double r = g.r[i];
        if (g.x[i] < -r || g.x[i] > L[0] + r || g.y[i] < -r || g.y[i] > L[1] + r || g.z[i] < -r)
          fail(
              "grain left the container",
              fmt::format("grain {} left the container through a wall (at [{:.4g}, {:.4g}, {:.4g}] "
                          "m, velocity [{:.3g}, {:.3g}, {:.3g}] m/s): it crossed the wall within a "
                          "few steps, so the time step is far too large for its speed; raise "
                          "time.impact_speed to at least its speed or lower time.dt",
                          g.id[i], g.x[i], g.y[i], g.z[i], g.vx[i], g.vy[i], g.vz[i]));
      }
    if (th.max_overlap > kMaxOverlap)
      fail("overlap",
           fmt::format("a contact overlaps by {:.1f}% of the grains' mean diameter, beyond the "
                       "{:.0f}% the Hertz law is meant for: impacts are faster than "
                       "time.impact_speed = {:g} m/s or the stiffness is too low; raise "
                       "impact_speed (smaller dt) or k",
                       100 * th.max_overlap, 100 * kMaxOverlap, s_.time.impact_speed));
    // Energy: the law only dissipates, so with no work input the total energy
    // may not rise by more than 1% of the largest kinetic + elastic energy seen.
    const double E = th.kinetic + th.potential + th.elastic;
    scale_ = std::max(scale_, th.kinetic + th.elastic);
    e_min_ = std::min(e_min_, E);
    if (!base_ && E - e_min_ > 0.01 * scale_ + 1e-15)
      fail("energy growth",
           fmt::format(
               "the total energy rose by {:.3g} J since its minimum ({:.1f}% of the motion's "
               "energy scale {:.3g} J) with no work put in: the integration is unstable; "
               "lower time.dt or raise time.steps_per_contact",
               E - e_min_, 100 * (E - e_min_) / scale_, scale_));
    // With a body working on the grains: the grains may not gain more than its
    // work less their dissipation (the account's first-order error runs this
    // way, 0.2-2 % at 25-50 steps per contact: bound 10 %).
    if (base_) {
      const MediumBalance b = medium_balance(*base_, e_.ledger(th));
      const double created = -b.misfit();
      const double scale = std::max({std::abs(b.input_work), std::abs(b.dissipated), scale_});
      if (created > 0.1 * scale + 1e-15)
        fail("energy growth",
             fmt::format("the grains gained {:.3g} J more than the body's work on them less "
                         "their dissipation ({:.1f}% of the energy scale {:.3g} J): the "
                         "integration is unstable; lower time.dt or raise "
                         "time.steps_per_contact",
                         created, 100 * created / scale, scale));
    }
    last_good_ = g;
    last_good_time_ = e_.time();
    last_good_step_ = e_.steps();
  }

  void write_last_good() {
    // Before any state passed, the current (failing) one is all there is.
    const bool any = last_good_.size() > 0;
    io::write_grain_file(
        dir_ + "/checkpoint.h5",
        grain_file(e_, any ? last_good_ : e_.grains(), any ? last_good_time_ : e_.time(),
                   any ? last_good_step_ : e_.steps(), phase_, "sandfish-checkpoint-1",
                   s_.resolved_yaml));
  }

  double max_overlap() const { return max_overlap_; }
  const std::vector<double>& snapshot_times() const { return snap_times_; }
  size_t snapshot_grains() const { return snap_n_; }
  int checkpoints() const { return checkpoints_; }

  static constexpr double kMaxOverlap = 0.10;

 private:
  const scene::Scene& s_;
  Console& con_;
  io::H5mdFile& h5_;
  dem::Engine& e_;
  std::string dir_;
  double end_;
  std::string phase_ = "run";
  std::int64_t n_obs_, n_thermo_, n_snap_;
  double last_checkpoint_;
  bool snapshots_ = true;
  double max_overlap_ = 0;
  std::vector<double> snap_times_;
  size_t snap_n_ = 0;
  double scale_ = 0, e_min_ = 1e300;  // energy guard
  std::optional<dem::Ledger> base_;   // a body's work input: the account from here
  dem::Grains last_good_;             // the last sampled state that passed the guards
  double last_good_time_ = 0;
  std::uint64_t last_good_step_ = 0;
  int checkpoints_ = 0;
};

void advance_until(dem::Engine& e, Recorder& rec, double t_end) {
  const double dt = e.params().dt;
  while (e.time() < t_end - 0.5 * dt) {
    e.step();
    rec.after_step();
  }
}

json phase_json(const dem::PhaseTimes& t) {
  return {{"neighbor", t.neighbor},   {"pair", t.pair},         {"wall", t.wall},
          {"integrate", t.integrate}, {"external", t.external}, {"output", t.output}};
}

void closing_summary(Console& con, const dem::Engine& e, double loop, int threads,
                     std::uint64_t steps) {
  const double n = static_cast<double>(e.grains().size());
  const double ps = loop > 0 ? n * steps / loop : 0;
  con.line(fmt::format("Loop time of {:.4g} s on {} threads for {} steps with {} grains", loop,
                       threads, steps, e.grains().size()));
  if (e.active_region())
    con.line(
        fmt::format("Active region: {} of {} grains integrated at the end (grain-steps below "
                    "count every grain)",
                    e.active_count(), e.grains().size()));
  con.line(
      fmt::format("Performance: {:.4g} steps/s, {:.4g} grain-steps/s, {:.4g} ns/grain-step, "
                  "{} neighbour rebuilds",
                  loop > 0 ? steps / loop : 0.0, ps, ps > 0 ? 1e9 / ps : 0.0, e.rebuilds()));
  const auto& t = e.times();
  const double total = std::max(1e-12, t.total());
  con.line("Phase       time (s)   %total");
  auto row = [&](const char* name, double v) {
    con.line(fmt::format("{:<10} {:>9.4g}  {:>6.2f}", name, v, 100 * v / total));
  };
  row("Neighbour", t.neighbor);
  row("Pair", t.pair);
  row("Wall", t.wall);
  row("Integrate", t.integrate);
  row("External", t.external);
  row("Output", t.output);
}

}  // namespace

RunResult run_scene(const scene::Scene& s, const RunOptions& opt) {
  const double wall0 = wall_seconds();
  const std::string dir = opt.out_dir.empty() ? s.output.dir : opt.out_dir;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw IoError(dir + ": cannot create the run folder: " + ec.message());
  // One run per folder: a second run would overwrite the first one's files.
  const std::string lock = dir + "/run.lock";
  {
    const int fd = ::open(lock.c_str(), O_CREAT | O_EXCL | O_WRONLY, 0644);
    if (fd < 0)
      throw IoError(lock +
                    ": another run is using this folder (if none is, a crashed run left "
                    "this file: remove it), or choose another folder with -o DIR");
    const std::string pid = std::to_string(::getpid()) + "\n";
    if (::write(fd, pid.data(), pid.size()) < 0) { /* the lock holds without the pid */
    }
    ::close(fd);
  }
  struct Unlock {
    std::string path;
    ~Unlock() { std::filesystem::remove(path); }
  } unlock{lock};
  const int threads = opt.threads > 0 ? opt.threads : s.threads;
  if (threads > 0) omp_set_num_threads(threads);
  const int nthreads = omp_get_max_threads();

  Console con(opt.quiet);
  if (!opt.resume) fs::remove(dir + "/log.txt", ec);
  con.open_log(dir + "/log.txt");
  con.line(fmt::format("sandfish {} ({}), scene '{}' ({}), kind {}, {} threads", kVersion,
                       kGitVersion, s.name, s.source.empty() ? "inline" : s.source, s.kind,
                       nthreads));

  if (s.kind == "vacuum") return run_vacuum(s, opt, con, dir);
  if (s.kind == "rft") return run_rft(s, opt, con, dir);

  // Grains and time step.
  std::array<double, 3> box{};
  dem::Grains grains = initial_grains(s, box);
  const double rmin = smallest_radius(s);
  const TimeStep ts = choose_time_step(s, rmin);
  dem::EngineParams params = engine_params(s, ts.dt);
  params.box = box;
  con.line(
      fmt::format("{} grains; dt = {:.4g} s ({}), {:.1f} steps per shortest contact "
                  "({:.4g} s at {:g} m/s)",
                  grains.size(), ts.dt, ts.automatic ? "auto" : "set", ts.steps_per_contact,
                  ts.contact_time, s.time.impact_speed));

  // Resume from a checkpoint of the same scene.
  std::string resume_phase;
  double resume_time = 0;
  std::uint64_t resume_step = 0;
  const std::string ckpt = dir + "/checkpoint.h5";
  if (opt.resume && fs::exists(ckpt)) {
    io::GrainFile f = io::read_grain_file(ckpt);
    const std::string conflict = scene::resume_conflict(f.scene_yaml, s);
    if (!conflict.empty())
      throw UsageError(fmt::format(
          "{} was written by a scene that differs at '{}'; a resumed run may change only "
          "time.duration, the pour.settle_* criteria, output.*, threads and name. Restore "
          "'{}', or remove the checkpoint (or run without --resume) to start again",
          ckpt, conflict, conflict));
    grains = std::move(f.grains);
    resume_phase = f.phase;
    resume_time = f.time;
    resume_step = f.step;
    con.line(fmt::format("Resuming from {} at step {} (t = {:.6g} s, phase {})", ckpt, f.step,
                         f.time, f.phase));
    const std::string old = dir + "/run.h5.partial";
    if (fs::exists(old))
      fs::rename(old, fmt::format("{}/run.before-step-{}.h5.partial", dir, f.step), ec);
  }

  dem::Engine engine(params, std::move(grains));
  engine.set_clock(resume_time, resume_step);
  std::unique_ptr<SwimCoupling> swim;
  if (s.kind == "swim") {
    if (opt.resume) throw UsageError("--resume is not supported for swim scenes yet");
    swim = std::make_unique<SwimCoupling>(s, engine, con);
  }
  std::unique_ptr<DragRod> rod;
  if (s.kind == "drag") {
    if (opt.resume) throw UsageError("--resume is not supported for drag scenes yet");
    rod = std::make_unique<DragRod>(s, engine, con);
  }
  io::RunInfo info{s.resolved_yaml, opt.command_line, s.seed};
  io::H5mdFile h5(dir + "/run.h5", info);
  const double end = s.kind == "bed" ? s.pour->settle_time_max : s.time.duration;
  Recorder rec(s, con, h5, engine, dir, end);
  // The force pass of the initial state: its elastic energy is part of the
  // first observation (a bed loaded from its file holds it from step 0), and
  // the first half-kick needs it anyway.
  engine.compute_forces();
  rec.header();
  if (resume_phase.empty()) {
    rec.observe();
    rec.thermo_line();
    if (s.kind != "bed") rec.snapshot();  // a bed's snapshot is the finished bed
  }
  if (s.kind == "bed") rec.enable_snapshots(false);

  json summary;
  summary["scene"] = s.name;
  summary["kind"] = s.kind;
  summary["sandfish_version"] = std::string(kVersion) + " (" + kGitVersion + ")";
  const double loop0 = wall_seconds();
  const std::uint64_t step0 = engine.steps();
  // The medium's energy account from here (after a bed's trim: from there);
  // the force pass above gave the current state's elastic energy.
  dem::Ledger ledger0 = engine.ledger();
  double ledger_from = engine.time();

  // A body driven through the grains (swimmer or rod) for time.duration,
  // recording its series every output.observables_interval.
  auto drive = [&](auto& body) {
    rec.set_work_input(ledger0);  // the body puts work in: guard the account
    const auto n_obs = every(s.output.observables_interval, ts.dt);
    body.record(h5, static_cast<std::int64_t>(engine.steps()), engine.time());
    while (engine.time() < s.time.duration - 0.5 * ts.dt) {
      body.step(engine);
      rec.after_step();
      if (static_cast<std::int64_t>(engine.steps()) % n_obs == 0)
        body.record(h5, static_cast<std::int64_t>(engine.steps()), engine.time());
    }
  };
  if (s.kind == "grains") {
    advance_until(engine, rec, s.time.duration);
  } else if (s.kind == "swim") {
    drive(*swim);
    summary["swim"] = swim->summary();
    const auto& sj = summary["swim"];
    if (sj.contains("mean_forward_speed_m_s")) {
      con.line(fmt::format(
          "Swimming: {:.4g} m/s over {} cycles, wave efficiency {:.3f}, head drag "
          "{:.3g} N, actuator power {:.3g} W ({:.3g} J per cycle), power to the medium {:.3g} W, "
          "head share {:.2f}",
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
  } else if (s.kind == "drag") {
    drive(*rod);
    summary["drag"] = rod->summary();
    const auto& dj = summary["drag"];
    if (dj.contains("drag_n"))
      con.line(fmt::format(
          "Drag: {:.4g} N (std {:.3g}); long faces F_par {:.4g} N, F_perp {:.4g} N; end caps "
          "F_par {:.4g} N, F_perp {:.4g} N (mean over t = {:.3g}..{:.3g} s)",
          dj["drag_n"].get<double>(), dj["drag_std_n"].get<double>(),
          dj["long_faces"]["F_par_n"].get<double>(), dj["long_faces"]["F_perp_n"].get<double>(),
          dj["end_caps"]["F_par_n"].get<double>(), dj["end_caps"]["F_perp_n"].get<double>(),
          dj["window_s"][0].get<double>(), dj["window_s"][1].get<double>()));
    if (dj.contains("mean_rise_fraction"))
      con.line(
          fmt::format("Oscillation: {} half-cycles, force reaches 90 % of its steady value "
                      "after {:.3f} of a half-cycle on average",
                      dj["half_cycles"].get<int>(), dj["mean_rise_fraction"].get<double>()));
  } else if (s.kind == "bed") {
    const auto& p = *s.pour;
    // Phase 1: pour and settle. Grains start at rest on the lattice, so
    // "settled" is only tested after they could have fallen to the floor.
    double ztop = 0;
    for (double z : engine.grains().z) ztop = std::max(ztop, z);
    const double g = std::sqrt(s.gravity[0] * s.gravity[0] + s.gravity[1] * s.gravity[1] +
                               s.gravity[2] * s.gravity[2]);
    const double t_fall = g > 0 ? std::sqrt(2 * ztop / g) : 0;
    const double check_dt = 1e-3;
    if (resume_phase.empty() || resume_phase == "pour") {
      rec.set_phase("pour");
      bool settled = false;
      while (!settled) {
        if (engine.time() >= p.settle_time_max) {
          rec.checkpoint();
          h5.abandon("bed did not settle");
          throw InstabilityError(fmt::format(
              "the bed did not settle within pour.settle_time_max = {:g} s (fastest grain "
              "{:.3g} m/s, threshold pour.settle_speed = {:g} m/s for a fraction "
              "pour.settle_quantile = {:g}); raise settle_time_max or settle_speed, or lower "
              "settle_quantile, then continue from {}/checkpoint.h5 with --resume",
              p.settle_time_max, engine.thermo().max_speed, p.settle_speed, p.settle_quantile,
              dir));
        }
        advance_until(engine, rec, engine.time() + check_dt);
        settled = engine.time() > t_fall + 0.02 &&
                  slow_fraction(engine, p.settle_speed) >= p.settle_quantile;
      }
      con.line(
          fmt::format("Settled at t = {:.4g} s ({:.4g} of the grains below {:g} m/s; "
                      "fastest {:.3g} m/s)",
                      engine.time(), slow_fraction(engine, p.settle_speed), p.settle_speed,
                      engine.thermo().max_speed));
      summary["bed"]["settle_time_s"] = engine.time();
      // Phase 2: trim to the target height and settle again.
      if (p.target_height) {
        const auto& gr = engine.grains();
        std::vector<char> keep(gr.size());
        size_t removed = 0;
        for (size_t i = 0; i < gr.size(); ++i) {
          keep[i] = gr.z[i] <= *p.target_height;
          removed += keep[i] ? 0 : 1;
        }
        auto& kept = engine.grains_mutable();
        kept.filter(keep);
        kept.renumber();  // snapshots index grains by id
        engine.invalidate();
        con.line(fmt::format("Removed {} grains above {:g} m", removed, *p.target_height));
        summary["bed"]["removed_grains"] = removed;
        engine.compute_forces();  // the trimmed bed's elastic energy
        ledger0 = engine.ledger();
        ledger_from = engine.time();
      }
    }
    rec.set_phase("relax");
    advance_until(engine, rec, engine.time() + p.relax_time);
    // Creep: mean vertical velocity of the top layer (one mean diameter).
    const dem::BedStats st = dem::measure_bed(engine, 2 * rmin);
    const auto& gr = engine.grains();
    double creep = 0;
    size_t ntop = 0;
    for (size_t i = 0; i < gr.size(); ++i)
      if (gr.z[i] > st.surface_height - 4 * rmin) {
        creep += gr.vz[i];
        ++ntop;
      }
    creep = ntop ? creep / ntop : 0;
    const dem::Thermo th = engine.thermo();
    json& b = summary["bed"];
    b["grains"] = gr.size();
    b["surface_height_m"] = st.surface_height;
    b["volume_fraction_interior"] = st.volume_fraction;
    b["coordination"] = st.coordination;
    b["coordination_nonrattler"] = st.coordination_nonrattler;
    b["max_speed_m_s"] = th.max_speed;
    b["surface_creep_m_s"] = creep;
    b["fraction_below_settle_speed"] = slow_fraction(engine, p.settle_speed);
    b["depth_m"] = st.depth;
    b["pressure_pa"] = st.pressure;
    b["sigma_zz_pa"] = st.sigma_zz;
    b["volume_fraction_profile"] = st.phi_profile;
    con.line(
        fmt::format("Bed: {} grains, surface at {:.4g} m, interior volume fraction {:.4f}, "
                    "coordination {:.3f} ({:.3f} without rattlers), surface creep {:.3g} m/s",
                    gr.size(), st.surface_height, st.volume_fraction, st.coordination,
                    st.coordination_nonrattler, creep));
    for (size_t k = 0; k < st.depth.size(); k += std::max<size_t>(1, st.depth.size() / 8))
      con.line(
          fmt::format("  depth {:7.4f} m  pressure {:8.2f} Pa  sigma_zz {:8.2f} Pa  phi {:.3f}",
                      st.depth[k], st.pressure[k], st.sigma_zz[k], st.phi_profile[k]));
    io::write_grain_file(dir + "/bed.h5", grain_file(engine, gr, engine.time(), engine.steps(),
                                                     "bed", "sandfish-bed-1", s.resolved_yaml));
    con.line("Bed file written to " + dir + "/bed.h5");
  }
  const double loop = wall_seconds() - loop0;
  const std::uint64_t steps = engine.steps() - step0;
  // Energy balance of the medium over the run (a resumed run: since the resume).
  summary["energy"] = medium_balance(ledger0, engine.ledger()).json();
  summary["energy"]["from_time_s"] = ledger_from;

  // Final state.
  rec.observe();
  if (rec.snapshot_times().empty() || rec.snapshot_times().back() < engine.time()) {
    rec.enable_snapshots(true);
    rec.snapshot();
  }
  closing_summary(con, engine, loop, nthreads, steps);

  const dem::Thermo th = engine.thermo();
  const double n = static_cast<double>(engine.grains().size());
  summary["grains"] = engine.grains().size();
  summary["active_grains_at_end"] = engine.active_count();
  summary["time"] = {{"dt_s", ts.dt},
                     {"dt_auto", ts.automatic},
                     {"shortest_contact_s", ts.contact_time},
                     {"steps", engine.steps()},
                     {"simulated_s", engine.time()}};
  summary["performance"] = {
      {"wall_s", wall_seconds() - wall0},
      {"loop_s", loop},
      {"threads", nthreads},
      {"steps_per_s", loop > 0 ? steps / loop : 0},
      {"grain_steps_per_s", loop > 0 ? n * steps / loop : 0},
      {"ns_per_grain_step", steps > 0 && n > 0 ? 1e9 * loop / (n * steps) : 0},
      {"neighbor_rebuilds", engine.rebuilds()},
      {"phases_s", phase_json(engine.times())}};
  summary["error"] = {{"max_overlap_over_diameter", rec.max_overlap()},
                      {"steps_per_contact", ts.steps_per_contact},
                      {"energy_balance_residual", summary["energy"]["residual"]},
                      {"guards_fired", json::array()}};
  summary["final"] = {{"kinetic_energy_J", th.kinetic},
                      {"potential_energy_J", th.potential},
                      {"elastic_energy_J", th.elastic},
                      {"max_speed_m_s", th.max_speed},
                      {"contacts", th.contacts}};

  if (summary.contains("swim")) {
    // The swim run's own error indicators beside the bed's.
    const json& sw = summary["swim"];
    json& e = summary["error"];
    e["max_body_overlap_over_diameter"] = sw["max_body_overlap_over_diameter"];
    e["max_tracking_error_rad"] = sw["max_tracking_error_rad"];
    // The whole run's balance (body and grains) over the measured cycles.
    for (const char* k :
         {"energy_balance_residual", "body_energy_balance_residual", "momentum_balance_residual"})
      if (sw.contains(k)) e[k] = sw[k];
  }
  if (summary.contains("drag"))
    summary["error"]["max_body_overlap_over_diameter"] =
        summary["drag"]["max_overlap_over_diameter"];

  // Results: summary and sidecar first, then the HDF5 file is renamed complete.
  h5.write_summary(summary.dump(2));
  h5.finish();
  if (!rec.snapshot_times().empty())
    io::write_text_atomic(dir + "/run.xmf",
                          io::xdmf_text("run.h5", rec.snapshot_grains(), rec.snapshot_times()));
  io::write_text_atomic(dir + "/summary.json", summary.dump(2) + "\n");
  fs::remove(ckpt, ec);
  con.line("Results in " + dir + "/ (run.h5, run.xmf, summary.json, log.txt)");
  return {dir, summary};
}

}  // namespace sandfish::run
