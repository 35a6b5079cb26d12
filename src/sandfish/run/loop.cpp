#include "sandfish/run/loop.hpp"

#include <fmt/format.h>

#include "sandfish/errors.hpp"
#include "sandfish/io/grainfile.hpp"
#include "sandfish/run/ledger.hpp"
#include "sandfish/wall_clock.hpp"

namespace sandfish::run {

std::int64_t every(double interval, double dt) {
  return std::max<std::int64_t>(1, std::llround(interval / dt));
}

Loop::Loop(const scene::Scene& s, Console& con, io::H5mdFile& h5, const std::string& dir,
           dem::Engine* engine, Body* body, double dt, double end_time)
    : s_(s),
      con_(con),
      h5_(h5),
      dir_(dir),
      engine_(engine),
      body_(body),
      dt_(dt),
      end_(end_time),
      guards_(s) {
  n_obs_ = every(s.output.observables_interval, dt);
  n_thermo_ = every(s.output.thermo_interval, dt);
  n_snap_ = s.output.snapshot_interval > 0 ? every(s.output.snapshot_interval, dt) : 0;
  last_checkpoint_ = wall_seconds();
}

void Loop::start(bool fresh, bool snapshot_now) {
  if (engine_) {
    con_.line(fmt::format("{:>10} {:>11} {:>12} {:>12} {:>12} {:>10} {:>10} {:>9}", "Step", "Time",
                          "KinEng", "PotEng", "ElastEng", "MaxSpeed", "MaxOvl/d", "Contacts"));
    if (fresh) {
      observe();
      thermo_line();
      if (snapshot_now) snapshot();
    }
  } else {
    con_.line(body_->thermo_header());
  }
  // (A resumed run's file holds its samples up to the checkpoint already.)
  if (body_ && fresh) body_->record(h5_, static_cast<std::int64_t>(steps()), time());
}

void Loop::run_until(double t_end) {
  target_ = t_end;
  const double t0 = wall_seconds();
  const std::uint64_t s0 = steps();
  try {
    while (time() < t_end - 0.5 * dt_) {
      if (body_) {
        body_->step(engine_);
      } else {
        if (quiet_next(t_end)) engine_->presweep_next();
        engine_->step();
      }
      after_step();
    }
  } catch (const InstabilityError& e) {
    if (guarded_ || !engine_) {  // guard() has written the checkpoint and the step
      h5_.abandon(std::string("unstable: ") + e.what());
      throw;
    }
    // From the engine's own checks (at a rebuild): the same record as a guard's.
    fail(e.what());
  }
  loop_s_ += wall_seconds() - t0;
  loop_steps_ += steps() - s0;
}

bool Loop::reads_after(std::int64_t step) const {
  return step % n_obs_ == 0 || step % n_thermo_ == 0 ||
         (engine_ && snapshots_ && n_snap_ > 0 && step % n_snap_ == 0);
}

bool Loop::checkpoint_due(double now) const {
  return s_.output.checkpoint_interval > 0 &&
         now - last_checkpoint_ > s_.output.checkpoint_interval;
}

bool Loop::quiet_next(double t_end) const {
  // The engine's force pass may move the grains on to the next step
  // (Engine::presweep_next()) when nothing reads them after this step: no
  // observation, thermo line or snapshot, another step to come (with a step
  // to spare against rounding of the clock), and nothing waiting that reads
  // them (a checkpoint, Ctrl-C, an overlap for the guards). What becomes due
  // during the step waits for the next, which is then not quiet.
  const auto next = static_cast<std::int64_t>(steps()) + 1;
  return engine_ && !body_ && !reads_after(next) && time() + 2 * dt_ < t_end - 0.5 * dt_ &&
         !checkpoint_due(wall_seconds()) && !interrupted() &&
         !(interrupt_after_ > 0 && steps() + 1 == interrupt_after_) &&
         engine_->last_max_overlap() <= Guards::kMaxOverlap;
}

void Loop::after_step() {
  const auto step = static_cast<std::int64_t>(steps());
  const double t0 = wall_seconds();
  // Between a force pass that swept the grains and the next step nothing may
  // read them (quiet_next()); what fell due waits for the next step.
  const bool between = engine_ && engine_->preswept();
  if (engine_ && step % n_obs_ == 0) observe();
  // Every step, what costs nothing: an overlap beyond the guard's bound
  // stops the run at once (the guards proper run on observation).
  if (engine_ && !between && engine_->last_max_overlap() > Guards::kMaxOverlap)
    guard(engine_->thermo());
  if (body_ && step % n_obs_ == 0) body_->record(h5_, step, time());
  if (step % n_thermo_ == 0) thermo_line();
  if (engine_ && snapshots_ && n_snap_ > 0 && step % n_snap_ == 0) snapshot();
  if (!between && checkpoint_due(t0)) {
    const double c0 = wall_seconds();
    checkpoint();
    last_checkpoint_ = wall_seconds();
    ++checkpoints_;
    checkpoint_s_ += last_checkpoint_ - c0;
  }
  if (engine_) engine_->times_mutable().output += wall_seconds() - t0;
  con_.progress(time(), end_, steps());
  if (!between && (interrupted() || (interrupt_after_ > 0 && steps() == interrupt_after_)))
    stop_interrupted();
}

void Loop::finish() {
  // The thermo table ends with the last step.
  if (steps() != last_thermo_step_) thermo_line();
  if (!engine_) return;
  observe();
  if (snap_times_.empty() || snap_times_.back() < engine_->time()) {
    snapshots_ = true;
    snapshot();
  }
}

void Loop::first_force_pass() {
  try {
    engine_->compute_forces();
  } catch (const InstabilityError& e) {  // the engine's checks of the grains
    fail(e.what());
  }
}

void Loop::guard(const dem::Thermo& th) {
  if (const auto f = guards_.check(*engine_, th)) fail(f->message, f->what);
}

void Loop::fail(const std::string& message, const std::string& what) {
  // Before any state passed, the current (failing) one is all there is.
  const bool any = guards_.last_good().size() > 0;
  write_checkpoint(any ? guards_.last_good() : engine_->grains(),
                   any ? guards_.last_good_time() : engine_->time(),
                   any ? guards_.last_good_step() : engine_->steps());
  h5_.abandon("unstable: " + (what.empty() ? message : what));
  guarded_ = true;
  throw InstabilityError(
      fmt::format("step {}, t = {:.6g} s: {} (the last state that passed the checks is in "
                  "{}/checkpoint.h5)",
                  engine_->steps(), engine_->time(), message, dir_));
}

void Loop::observe() {
  const dem::Thermo th = engine_->thermo();
  guard(th);
  guards_.note_overlap(th.max_overlap);
  const auto step = static_cast<std::int64_t>(engine_->steps());
  // One sample per step (H5MD: step increases), whoever asks twice.
  if (step == last_observed_) return;
  last_observed_ = step;
  const double t = engine_->time();
  auto put = [&](const char* name, double v, const char* unit) {
    h5_.append(std::string("/observables/") + name, step, t, v, unit);
  };
  put("kinetic_energy", th.kinetic, "J");
  put("rotational_energy", th.rotational, "J");
  put("potential_energy", th.potential, "J");
  put("elastic_energy", th.elastic, "J");
  put("total_energy", th.kinetic + th.potential + th.elastic, "J");
  // The energy account's running sums (docs/physics.md, "Energy balance").
  const dem::Ledger led = engine_->ledger(th);
  put("dissipated_energy", led.dissipated, "J");
  put("input_work", led.input_work, "J");
  put("region_exchange", led.exchanged, "J");
  put("max_speed", th.max_speed, "m s-1");
  put("max_overlap_over_diameter", th.max_overlap, "");
  put("contacts", static_cast<double>(th.contacts), "");
  put("wall_contacts", static_cast<double>(th.wall_contacts), "");
  h5_.append("/observables/momentum", step, t, th.momentum.data(), {3}, "kg m s-1");
  h5_.append("/observables/angular_momentum", step, t, th.angular_momentum.data(), {3},
             "kg m+2 s-1");
}

void Loop::thermo_line() {
  last_thermo_step_ = steps();
  if (!engine_) {
    con_.line(body_->thermo_row());
    return;
  }
  const dem::Thermo th = engine_->thermo();
  guard(th);
  guards_.note_overlap(th.max_overlap);
  con_.line(fmt::format("{:>10} {:>11.5g} {:>12.5g} {:>12.5g} {:>12.5g} {:>10.4g} {:>10.3g} {:>9}",
                        engine_->steps(), engine_->time(), th.kinetic, th.potential, th.elastic,
                        th.max_speed, th.max_overlap, th.contacts));
}

void Loop::snapshot() {
  const auto& g = engine_->grains();
  const size_t n = g.size();
  if (snap_n_ == 0) {
    snap_n_ = n;
    std::vector<double> radius(n);
    for (size_t i = 0; i < n; ++i) radius[g.id[i]] = g.r[i];
    io::Handle grp = io::require_group(h5_.file(), "/particles/grains");
    io::write_doubles(grp, "radius", radius, {n}, "m");
    std::vector<std::int64_t> id(n);  // snapshots are in grain-id order
    for (size_t i = 0; i < n; ++i) id[i] = static_cast<std::int64_t>(i);
    io::write_ints(grp, "id", id, {n});
    io::Handle box = io::require_group(h5_.file(), "/particles/grains/box");
    io::attr_int(box, "dimension", 3);
    io::attr_strings(box, "boundary", {"none", "none", "none"});
    const auto& L = engine_->params().box;
    io::write_doubles(box, "edges", {L[0], L[1], L[2]}, {3}, "m");
  }
  if (n != snap_n_) return;  // grain count changed (a trimmed bed): snapshots stop
  std::vector<double> pos(3 * n), vel(3 * n), spin(3 * n);
  for (size_t i = 0; i < n; ++i) {
    const size_t k = 3 * g.id[i];
    pos[k] = g.x[i];
    pos[k + 1] = g.y[i];
    pos[k + 2] = g.z[i];
    vel[k] = g.vx[i];
    vel[k + 1] = g.vy[i];
    vel[k + 2] = g.vz[i];
    spin[k] = g.wx[i];
    spin[k + 1] = g.wy[i];
    spin[k + 2] = g.wz[i];
  }
  const auto step = static_cast<std::int64_t>(engine_->steps());
  h5_.append("/particles/grains/position", step, engine_->time(), pos.data(), {n, 3}, "m");
  h5_.append("/particles/grains/velocity", step, engine_->time(), vel.data(), {n, 3}, "m s-1");
  h5_.append("/particles/grains/angular_velocity", step, engine_->time(), spin.data(), {n, 3},
             "rad s-1");
  for (const auto& field : s_.output.snapshot_fields) {
    if (field == "force") {  // contact force: the wrench less gravity
      const auto& G = engine_->params().gravity;
      std::vector<double> f(3 * n);
      for (size_t i = 0; i < n; ++i) {
        const auto& w = engine_->wrench_on(static_cast<std::uint32_t>(i));
        const double m = engine_->grain_mass(static_cast<std::uint32_t>(i));
        for (int d = 0; d < 3; ++d) f[3 * g.id[i] + d] = w.f[d] - m * G[d];
      }
      h5_.append("/particles/grains/force", step, engine_->time(), f.data(), {n, 3}, "N");
    } else if (field == "coordination") {
      std::vector<double> c(n, 0.0);
      engine_->for_each_contact(
          [&](std::uint32_t i, std::uint32_t j, const double*, const double*) {
            c[g.id[i]] += 1;
            c[g.id[j]] += 1;
          });
      h5_.append("/particles/grains/coordination", step, engine_->time(), c.data(), {n}, "");
    }
  }
  if (body_) body_->snapshot(h5_, step, engine_->time());
  snap_times_.push_back(engine_->time());
}

io::GrainFile Loop::checkpoint_file(const char* format, double t, std::uint64_t step) const {
  io::GrainFile f;
  f.format = format;
  f.time = t;
  f.step = step;
  f.phase = phase_;
  f.scene_yaml = s_.resolved_yaml;
  f.author = author_;
  if (engine_) {
    f.container = engine_->params().box;
    f.density = engine_->params().density;
  }
  return f;
}

// The last state that passed the guards, grains only: a run that failed a
// guard is not continued as it was, so this is for looking at.
void Loop::write_checkpoint(const dem::Grains& g, double t, std::uint64_t step) {
  io::GrainFile f = checkpoint_file(io::kGrainsCheckpointFormat, t, step);
  f.grains = g;
  io::write_grain_file(dir_ + "/checkpoint.h5", f);
}

void Loop::checkpoint() {
  io::GrainFile f = checkpoint_file(io::kWholeCheckpointFormat, time(), steps());
  if (engine_) {
    f.grains = engine_->grains();
    engine_->save_state(f.state);
  }
  if (body_) body_->save(f.state);
  save(f.state);
  io::write_grain_file(dir_ + "/checkpoint.h5", f);
}

void Loop::save(StateMap& s) const {
  guards_.save(s);
  for (const auto& [k, v] : kind_state_.all()) s.put("kind." + k, v);
  s.put("loop.snapshot_times", snap_times_);
  s.put("loop.counters",
        {static_cast<double>(snap_n_), loop_s_, static_cast<double>(loop_steps_), target_});
  s.put("loop.last_observed", static_cast<double>(last_observed_));
  const auto& a = account_.from;
  s.put("loop.account", {a.kinetic, a.potential, a.elastic, a.dissipated, a.input_work, a.exchanged,
                         account_.from_time});
}

void Loop::restore(const StateMap& s) {
  guards_.restore(s);
  for (const auto& [k, v] : s.all())
    if (k.rfind("kind.", 0) == 0) kind_state_.put(k.substr(5), v);
  snap_times_ = s.vec("loop.snapshot_times");
  const auto& c = s.vec("loop.counters", 4);
  snap_n_ = static_cast<std::size_t>(c[0]);
  loop_s_ = c[1];
  loop_steps_ = static_cast<std::uint64_t>(c[2]);
  resumed_target_ = c[3];
  if (s.has("loop.last_observed"))
    last_observed_ = static_cast<std::int64_t>(s.get("loop.last_observed"));
  const auto& a = s.vec("loop.account", 7);
  account_.from = dem::Ledger{a[0], a[1], a[2], a[3], a[4], a[5]};
  account_.from_time = a[6];
}

void Loop::stop_interrupted() {
  con_.clear_progress();
  checkpoint();  // also without grains: a vacuum run resumes too
  const std::string why = fmt::format("interrupted at step {} (t = {:.6g} s)", steps(), time());
  h5_.abandon(why);
  con_.line("Interrupted: " + why + "; checkpoint written to " + dir_ +
            "/checkpoint.h5 (continue with --resume); results left as " + h5_.partial_path());
  throw Interrupted(why);
}

}  // namespace sandfish::run
