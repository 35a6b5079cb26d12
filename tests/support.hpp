#pragma once
// Helpers shared by the physics tests.
#include <cmath>
#include <numbers>

#include "sandfish/dem/engine.hpp"

namespace sandfish::test {

inline double grain_mass(double r, double rho = 2470) {
  return rho * 4.0 / 3.0 * std::numbers::pi * r * r * r;
}

// Engine parameters for an isolated test: no walls, no gravity.
inline dem::EngineParams free_space(double dt) {
  dem::EngineParams p;
  p.walls = false;
  p.gravity = {0, 0, 0};
  p.dt = dt;
  return p;
}

}  // namespace sandfish::test
