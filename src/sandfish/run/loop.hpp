#pragma once
// The one step loop of every kind that steps time: grains, bed, vacuum, swim
// and drag. It owns the stepping, the observation schedule (observables,
// thermo lines, snapshots), the guards, checkpoints, interrupts and progress.
// A kind supplies what moves besides the grains (a Body: the swimmer in a
// bed, a kinematic rod, the swimmer alone in vacuum) and its measurements;
// it writes no loop of its own.
//
// One iteration:
//   body ? body->step(engine) : engine->step()
//   every observables_interval: grain observables + guards, body->record()
//   every thermo_interval: a thermo line (and the guards)
//   every snapshot_interval: grain positions and velocities
//   every checkpoint_interval of wall time: checkpoint.h5
//   progress; on Ctrl-C: checkpoint, results left partial, Interrupted
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sandfish/dem/engine.hpp"
#include "sandfish/io/grainfile.hpp"
#include "sandfish/io/h5md.hpp"
#include "sandfish/run/console.hpp"
#include "sandfish/run/guards.hpp"
#include "sandfish/scene/scene.hpp"
#include "sandfish/state.hpp"

namespace sandfish::run {

// What moves besides the grains, and what it measures.
class Body {
 public:
  virtual ~Body() = default;
  // One coupled step; `e` is null in a run without grains (vacuum), where the
  // body keeps the clock (time(), steps()).
  virtual void step(dem::Engine* e) = 0;
  // The body's series at an observation step.
  virtual void record(io::H5mdFile& h5, std::int64_t step, double t) = 0;
  // The body at a grain snapshot (run/visual.hpp: its particle group and
  // its surface for ParaView); none by default.
  virtual void snapshot(io::H5mdFile&, std::int64_t, double) {}
  // Its part of the summary, and its closing console lines.
  virtual void summarize(nlohmann::json& summary, Console& con) const = 0;
  // Its evolving state, for checkpoints (a kind restores it when it builds
  // the body from a checkpoint).
  virtual void save(StateMap& s) const = 0;
  // The clock of a run without grains.
  virtual double time() const { return 0; }
  virtual std::uint64_t steps() const { return 0; }
  // The thermo table of a run without grains.
  virtual std::string thermo_header() const { return {}; }
  virtual std::string thermo_row() const { return {}; }
};

// The medium's energy account of a run from a reference state on.
struct Account {
  dem::Ledger from;  // the state the summary's balance starts at
  double from_time = 0;
  void reset(const dem::Engine& e) {
    from = e.ledger();
    from_time = e.time();
  }
};

class Loop {
 public:
  // `engine` or `body` may be null (not both). `end_time` is for progress.
  Loop(const scene::Scene& s, Console& con, io::H5mdFile& h5, const std::string& dir,
       dem::Engine* engine, Body* body, double dt, double end_time);

  void set_end(double t) { end_ = t; }
  void set_author(std::string a) { author_ = std::move(a); }  // for checkpoints' /h5md
  // The force pass of the initial state; the engine's checks of the grains
  // (engine.hpp, check_grains) fail the run as a guard does.
  void first_force_pass();
  // Where the run is, stored in checkpoints ("run", or a bed's "pour" / "relax").
  void set_phase(const std::string& p) { phase_ = p; }
  void enable_snapshots(bool on) { snapshots_ = on; }
  // Stop as on Ctrl-C right after this step (0: never).
  void interrupt_after(std::uint64_t step) { interrupt_after_ = step; }
  // A body works on the grains from the account state `base` on.
  void set_work_input(const dem::Ledger& base) { guards_.set_work_input(base); }

  // The thermo header and, for a fresh run, the first observation, thermo
  // line and (with `snapshot`) snapshot, and the body's first record.
  void start(bool fresh, bool snapshot);
  // Step until the clock reaches t_end (to half a step).
  void run_until(double t_end);
  // A thermo line for the last step if it has none, the last observation and,
  // if the last step has none, a snapshot.
  void finish();

  double time() const { return engine_ ? engine_->time() : body_->time(); }
  std::uint64_t steps() const { return engine_ ? engine_->steps() : body_->steps(); }
  // checkpoint.h5: the grains and the whole state beyond them (engine,
  // body, loop), from which --resume continues bit for bit.
  void checkpoint();
  // The loop's own state (guards, snapshots, account, the current target).
  void save(StateMap& s) const;
  void restore(const StateMap& s);
  // After a restore: the time the interrupted run_until() was heading for
  // (a kind's phases continue towards it before planning further).
  std::optional<double> take_resumed_target() {
    auto t = resumed_target_;
    resumed_target_.reset();
    return t;
  }
  // A kind's own running values (a bed's fall time, settle time, ...),
  // checkpointed with the loop.
  StateMap& kind_state() { return kind_state_; }
  Account& account() { return account_; }
  const Account& account() const { return account_; }
  // Leave the results partial with a reason (a kind's own failure).
  void abandon(const std::string& why) { h5_.abandon(why); }
  // Wall seconds inside run_until() so far, and the steps taken there.
  double loop_seconds() const { return loop_s_; }
  // Periodic checkpoints written, and their wall time (part of the output phase).
  std::uint64_t checkpoints() const { return checkpoints_; }
  double checkpoint_seconds() const { return checkpoint_s_; }
  std::uint64_t loop_steps() const { return loop_steps_; }

  double max_overlap() const { return guards_.max_overlap(); }
  const std::vector<double>& snapshot_times() const { return snap_times_; }
  std::size_t snapshot_grains() const { return snap_n_; }

 private:
  void after_step();
  // Whether anything reads the grains after `step`, and whether nothing will
  // after the next one (the engine may then sweep in its force pass).
  bool reads_after(std::int64_t step) const;
  bool checkpoint_due(double now) const;
  bool quiet_next(double t_end) const;
  void observe();
  void thermo_line();
  void snapshot();
  void guard(const dem::Thermo& th);
  [[noreturn]] void stop_interrupted();
  void write_checkpoint(const dem::Grains& g, double t, std::uint64_t step);
  // Stops the run as unstable: the last good state to checkpoint.h5,
  // run.h5.partial marked with `what` (or the message), InstabilityError.
  [[noreturn]] void fail(const std::string& message, const std::string& what = "");
  bool guarded_ = false;
  std::int64_t last_observed_ = -1;  // the step of the last observation
  std::string author_;
  std::uint64_t checkpoints_ = 0;
  double checkpoint_s_ = 0;  // fail() has run: the error carries its record
  io::GrainFile checkpoint_file(const char* format, double t, std::uint64_t step) const;

  const scene::Scene& s_;
  Console& con_;
  io::H5mdFile& h5_;
  std::string dir_;
  dem::Engine* engine_;
  Body* body_;
  double dt_, end_;
  std::string phase_ = "run";
  std::int64_t n_obs_, n_thermo_, n_snap_;
  double last_checkpoint_;
  bool snapshots_ = true;
  Guards guards_;
  std::vector<double> snap_times_;
  std::size_t snap_n_ = 0;
  double loop_s_ = 0;
  std::uint64_t loop_steps_ = 0;
  double target_ = 0;  // the current run_until()'s end
  std::uint64_t interrupt_after_ = 0;
  std::uint64_t last_thermo_step_ = ~std::uint64_t{0};  // the step of the last thermo line
  std::optional<double> resumed_target_;
  Account account_;
  StateMap kind_state_;
};

// Steps of `interval` at `dt` (at least 1).
std::int64_t every(double interval, double dt);

}  // namespace sandfish::run
