#pragma once
// Kind `rft`: resistive-force-theory swimming (no grains, no multibody).
#include <string>

#include "sandfish/run/results.hpp"

namespace sandfish::run {
RunResult run_rft(RunContext& ctx);
}  // namespace sandfish::run
