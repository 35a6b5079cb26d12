#pragma once
// Kind `vacuum`: the swimmer alone (no grains, no medium), for checking the
// multibody and the gait: joint angles (actual and prescribed), torques,
// power, link poses and conservation of momentum. The swimmer is the loop's
// only body and keeps its clock.
#include "sandfish/run/results.hpp"

namespace sandfish::run {
RunResult run_vacuum(RunContext& ctx);
}  // namespace sandfish::run
