#pragma once
// Helpers shared by the physics tests.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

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

// 100 grains of 3.0 and 3.4 mm on a lattice 0.2-0.4 mm apart, converging
// with spin: many frictional, damped collisions in free space. scale_p and
// scale_l: the cloud's momentum and angular-momentum scales.
struct Cloud {
  dem::Grains grains;
  double scale_p = 0, scale_l = 0;
};
inline Cloud converging_cloud() {
  Cloud c;
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-1, 1);
  dem::Grains& g = c.grains;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 4; ++k)
        g.add(3.6e-3 * i, 3.6e-3 * j, 3.6e-3 * k, i % 2 ? 1.5e-3 : 1.7e-3);
  for (std::size_t i = 0; i < g.size(); ++i) {
    g.vx[i] = -20 * (g.x[i] - 7.2e-3) + 0.2 * u(rng);
    g.vy[i] = -20 * (g.y[i] - 7.2e-3) + 0.2 * u(rng);
    g.vz[i] = -20 * (g.z[i] - 5.4e-3) + 0.2 * u(rng);
    g.wx[i] = 100 * u(rng);
    g.wz[i] = 100 * u(rng);
    const double m = grain_mass(g.r[i]);
    c.scale_p += m * 0.3;
    c.scale_l += m * 0.3 * 0.02;
  }
  return c;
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
