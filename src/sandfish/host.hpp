#pragma once
// The machine a run ran on, for its performance record: a wall time means
// little without the CPU it was measured on.
#include <fstream>
#include <istream>
#include <string>
#include <thread>

namespace sandfish {
// The first "model name" of a /proc/cpuinfo text ("unknown" where there is none).
inline std::string cpu_model(std::istream& f) {
  for (std::string line; std::getline(f, line);)
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon == std::string::npos) break;
      const auto b = line.find_first_not_of(" \t", colon + 1);
      return b == std::string::npos ? "unknown" : line.substr(b);
    }
  return "unknown";
}

// This machine's CPU model name ("unknown" without /proc/cpuinfo).
inline std::string host_cpu() {
  std::ifstream f("/proc/cpuinfo");
  return cpu_model(f);
}

inline unsigned host_logical_cpus() { return std::thread::hardware_concurrency(); }
}  // namespace sandfish
