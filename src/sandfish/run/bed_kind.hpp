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

// Run the bed's phases in `loop` from `resume_phase` ("" or "pour": from the
// start; "relax": after the trim), fill summary["bed"] and write bed.h5. A
// trim resets the loop's account (the removed grains leave the medium). A
// run resumed from a checkpoint continues the phase it was in towards the
// same times (the loop's resumed target, the fall time in its kind state).
void prepare_bed(RunContext& ctx, Loop& loop, dem::Engine& e, const std::string& resume_phase,
                 nlohmann::json& summary);

}  // namespace sandfish::run
