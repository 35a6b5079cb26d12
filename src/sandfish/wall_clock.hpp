#pragma once
// Wall-clock seconds on a monotonic clock, for phase timers and run times.
#include <chrono>

namespace sandfish {
inline double wall_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace sandfish
