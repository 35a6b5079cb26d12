#pragma once
// Kind `vacuum`: the swimmer alone (no grains, no medium), for checking the
// multibody and the gait: joint angles (actual and prescribed), torques,
// power, link poses and conservation of momentum.
#include <string>

#include "sandfish/run/console.hpp"
#include "sandfish/run/runner.hpp"

namespace sandfish::run {
RunResult run_vacuum(const scene::Scene& s, const RunOptions& opt, Console& con,
                     const std::string& dir);
}  // namespace sandfish::run
