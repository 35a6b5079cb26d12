#pragma once
// Kind `rft`: resistive-force-theory swimming (no grains, no multibody).
#include <string>

#include "sandfish/run/console.hpp"
#include "sandfish/run/runner.hpp"

namespace sandfish::run {
RunResult run_rft(const scene::Scene& s, const RunOptions& opt, Console& con,
                  const std::string& dir);
}  // namespace sandfish::run
