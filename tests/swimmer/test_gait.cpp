// The travelling wave: lambda from the arc-length condition, the chain on the
// sine, and the wave travelling from head to tail.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sandfish/swimmer/gait.hpp"

using namespace sandfish::swimmer;

TEST(Gait, WavelengthFromArcLength) {
  Gait g({0.22, 4, 1}, 0.12, 60);
  EXPECT_NEAR(g.wavelength(), 0.0872, 0.0001);  // issue #4: 8.72 cm
  EXPECT_NEAR(g.amplitude(), 0.22 * g.wavelength(), 1e-15);
  // Independent check of E(a): Simpson on 20001 points of a non-periodic window.
  const double a = 0.22;
  const int n = 20000;
  double s = 0;
  for (int i = 0; i <= n; ++i) {
    const double u = double(i) / n,
                 c = 2 * std::numbers::pi * a * std::cos(2 * std::numbers::pi * u);
    s += (i == 0 || i == n ? 1 : (i % 2 ? 4 : 2)) * std::sqrt(1 + c * c);
  }
  EXPECT_NEAR(Gait::arc_factor(a), s / (3 * n), 1e-12);
  // Two periods on the body: half the wavelength.
  Gait g2({0.22, 4, 2}, 0.12, 60);
  EXPECT_NEAR(g2.wavelength(), 0.5 * g.wavelength(), 1e-15);
}

TEST(Gait, ChainLiesOnTheSineAtAnyTime) {
  const double L = 0.12;
  for (int n : {30, 60, 120}) {
    Gait g({0.22, 4, 1}, L, n);
    for (double t : {0.0, 0.037, 0.1, 0.2111}) {
      // Rebuild the chain from joint angles and equal segment lengths.
      const auto th = g.segment_angles(t);
      const auto beta = g.joint_angles(t);
      double ang = th[0], x = 0, y = g.y(0, t), err = 0;
      for (int k = 0; k < n; ++k) {
        if (k > 0) ang += beta[k - 1];
        x += L / n * std::cos(ang);
        y += L / n * std::sin(ang);
        err = std::max(err, std::abs(y - g.y(x, t)));
      }
      EXPECT_LT(err, 1e-12) << "n " << n << " t " << t;
      // The inscribed chain spans slightly more than one wavelength: each chord of
      // length h cuts an arc h (1 + (kappa h)^2 / 24), kappa <= A (2 pi / lambda)^2.
      const double over = x / g.wavelength() - 1;
      const double kh = g.amplitude() * std::pow(2 * std::numbers::pi / g.wavelength(), 2) * L / n;
      EXPECT_GT(over, 0);
      EXPECT_LT(over, kh * kh / 24 * L / g.wavelength()) << n;
    }
  }
}

TEST(Gait, WaveTravelsFromHeadToTail) {
  // The crest's phase 2 pi (x / lambda + f t) constant: x decreases with t.
  Gait g({0.22, 4, 1}, 0.12, 60);
  auto crest = [&](double t) {
    const auto P = g.vertices(t);
    double best = -1e9, xb = 0;
    for (const auto& p : P)
      if (p[1] > best && p[0] > 0.2 * g.wavelength() && p[0] < 0.8 * g.wavelength())
        best = p[1], xb = p[0];
    return xb;
  };
  // 4 Hz: the wave moves f lambda = 0.349 m/s towards the tail.
  const double x0 = crest(0.0), x1 = crest(0.01);
  EXPECT_NEAR((x1 - x0) / 0.01, -4 * g.wavelength(), 0.06 * 4 * g.wavelength());
  // Joint angles are periodic in time with period 1/f.
  const auto a = g.joint_angles(0.03), b = g.joint_angles(0.03 + 0.25);
  for (size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-12);
}

TEST(Gait, RatesAreTimeDerivatives) {
  Gait g({0.22, 4, 1}, 0.12, 60);
  const double t = 0.07, h = 1e-4;
  const auto r = g.joint_rates(t), a = g.joint_angles(t + h), b = g.joint_angles(t - h);
  for (size_t i = 0; i < r.size(); ++i)
    EXPECT_NEAR(r[i], (a[i] - b[i]) / (2 * h), 1e-4 * std::abs(r[i]) + 1e-6);
}
