#pragma once
// A swim run's recorded segment kinematics and forces (its run.h5, group
// /observables/swimmer), read by the runs that follow a swim's motion:
// rft.kinematics (the empirical laws along it) and drag.kinematics (a rod
// replaying some of its segments' motion).
#include <array>
#include <string>
#include <vector>

#include "sandfish/run/console.hpp"

namespace sandfish::run {

struct RecordedSwim {
  // Per sample i and segment k (tail k = 0 to snout): positions, velocities
  // and grain forces at [(i n + k) 3 + d]; the in-plane angular velocities at
  // [i n + k] (empty in files written before link_omega existed); the times
  // and the head drag at [i].
  std::vector<double> P, V, F, W, T, D;
  std::size_t n = 0, ns = 0;   // segments, samples
  double actuation_start = 0;  // s, the source scene's swimmer.actuation_start
  std::array<double, 2> at(const std::vector<double>& a, std::size_t i, std::size_t k) const {
    return {a[(i * n + k) * 3], a[(i * n + k) * 3 + 1]};
  }
};

// Read `src`, named by the scene key `key` in errors. `segments`: the count
// the caller's body has (0: any). A missing link_omega is noted on `con`.
RecordedSwim read_recorded_swim(const std::string& src, const std::string& key,
                                std::size_t segments, Console& con);

}  // namespace sandfish::run
