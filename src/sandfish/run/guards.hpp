#pragma once
// The run's guards on the grains (docs/stability.md): a non-finite state, a
// grain outside the container, an overlap beyond what the Hertz law is meant
// for, and energy created from nothing (the grains' total energy rising with
// no work put in; with a body working on them, more than its work less their
// dissipation). Each failure names the step, time and grain, the likely cause
// and the fix. The guards keep the last state that passed them, which the
// loop writes to checkpoint.h5 before it stops the run.
#include <optional>
#include <string>

#include "sandfish/dem/engine.hpp"
#include "sandfish/scene/scene.hpp"
#include "sandfish/state.hpp"

namespace sandfish::run {

class Guards {
 public:
  explicit Guards(const scene::Scene& s) : s_(s) {}

  // A body puts work in from the account state `base` on: the energy guard
  // then checks the medium's account instead of its total energy.
  void set_work_input(const dem::Ledger& base) { base_ = base; }

  // What failed and why; nullopt when every guard passed (the state is then
  // kept as the last good one).
  struct Failure {
    std::string what;     // short, for the partial file's status
    std::string message;  // the cause and the fix
  };
  std::optional<Failure> check(const dem::Engine& e, const dem::Thermo& th);

  // The last sampled state that passed (empty before any did).
  const dem::Grains& last_good() const { return last_good_; }
  double last_good_time() const { return last_good_time_; }
  std::uint64_t last_good_step() const { return last_good_step_; }

  // Largest contact overlap over the grains' mean diameter, any state checked.
  double max_overlap() const { return max_overlap_; }
  void note_overlap(double o) { max_overlap_ = std::max(max_overlap_, o); }

  // The running state (checkpoints); the last good grains are not kept.
  void save(StateMap& s) const;
  void restore(const StateMap& s);

  static constexpr double kMaxOverlap = 0.10;

 private:
  std::optional<Failure> state_guards(const dem::Engine& e, const dem::Thermo& th) const;
  std::optional<Failure> energy_guards(const dem::Engine& e, const dem::Thermo& th);

  const scene::Scene& s_;
  double max_overlap_ = 0;
  double scale_ = 0, e_min_ = 1e300;  // energy guard
  std::optional<dem::Ledger> base_;   // a body's work input: the account from here
  dem::Grains last_good_;
  double last_good_time_ = 0;
  std::uint64_t last_good_step_ = 0;
};

}  // namespace sandfish::run
