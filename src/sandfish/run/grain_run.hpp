#pragma once
// The kinds with grains: `grains` (the grains evolve for time.duration),
// `bed` (bed_kind.hpp), `swim` (the swimmer in a bed, swim_kind.hpp) and
// `drag` (a kinematic rod in a bed, drag_kind.hpp). One function sets up the
// engine (initial grains, time step, a checkpoint to resume from), the body
// the kind names, and the loop; the kind runs its phases in the loop; one
// function closes the run (the medium's energy balance, the final
// observation, performance, error indicators and the results).
#include "sandfish/run/results.hpp"

namespace sandfish::run {
RunResult run_with_grains(RunContext& ctx);
}  // namespace sandfish::run
