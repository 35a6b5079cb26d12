#pragma once
// Helpers shared by the physics tests.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "sandfish/contact/hertz.hpp"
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

struct Impact {
  double restitution, duration;
};

// Reference head-on impact: classical RK4 on the overlap x of
// m* x'' = -k x^{3/2} - G_n x' x^{1/2} with ~2e5 steps per contact, the force
// clamped at >= 0 as in the law. Contact ends when x returns to 0.
inline Impact reference_impact(double m, double k, double G_n, double v) {
  const double tc = contact::hertz_contact_time(m, k, v);
  const double h = tc / 2e5;
  auto acc = [&](double x, double u) {
    if (x <= 0) return 0.0;
    return -std::max(0.0, k * x * std::sqrt(x) + G_n * u * std::sqrt(x)) / m;
  };
  double x = 0, u = v, t = 0;
  while (true) {
    const double k1x = u, k1u = acc(x, u);
    const double k2x = u + 0.5 * h * k1u, k2u = acc(x + 0.5 * h * k1x, u + 0.5 * h * k1u);
    const double k3x = u + 0.5 * h * k2u, k3u = acc(x + 0.5 * h * k2x, u + 0.5 * h * k2u);
    const double k4x = u + h * k3u, k4u = acc(x + h * k3x, u + h * k3u);
    const double xn = x + h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    const double un = u + h / 6 * (k1u + 2 * k2u + 2 * k3u + k4u);
    if (t > 0.1 * tc && xn <= 0) {
      const double frac = x / (x - xn);  // linear interpolation of the crossing
      return {-(u + frac * (un - u)) / v, t + frac * h};
    }
    x = xn;
    u = un;
    t += h;
  }
}

}  // namespace sandfish::test
