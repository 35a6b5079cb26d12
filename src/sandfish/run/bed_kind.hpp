#pragma once
// Kind `bed`: pour and settle, trim to `pour.target_height`, relax, measure
// (volume fraction, coordination, pressure against depth, surface creep) and
// write bed.h5, which any scene loads with `bed: {file: ...}`.
#include <nlohmann/json.hpp>
#include <string>

#include "sandfish/dem/engine.hpp"
#include "sandfish/run/loop.hpp"
#include "sandfish/run/results.hpp"

namespace sandfish::run {

// The medium's energy account of a run from a reference state on.
struct Account {
  dem::Ledger from;  // the state the summary's balance starts at
  double from_time = 0;
  void reset(const dem::Engine& e) {
    from = e.ledger();
    from_time = e.time();
  }
};

// Run the bed's phases in `loop` from `resume_phase` ("" or "pour": from the
// start; "relax": after the trim), fill summary["bed"] and write bed.h5. A
// trim resets `account` (the removed grains leave the medium).
void prepare_bed(RunContext& ctx, Loop& loop, dem::Engine& e, const std::string& resume_phase,
                 nlohmann::json& summary, Account& account);

}  // namespace sandfish::run
