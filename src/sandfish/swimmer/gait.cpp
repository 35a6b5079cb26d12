#include "sandfish/swimmer/gait.hpp"

#include <cmath>
#include <numbers>

namespace sandfish::swimmer {

double Gait::arc_factor(double a) {
  // Periodic integrand: the trapezoid rule converges spectrally.
  constexpr int n = 4096;
  double s = 0;
  for (int i = 0; i < n; ++i) {
    const double c = 2 * std::numbers::pi * a * std::cos(2 * std::numbers::pi * i / n);
    s += std::sqrt(1 + c * c);
  }
  return s / n;
}

Gait::Gait(const GaitParams& p, double body_length, int segments)
    : p_(p), length_(body_length), n_(segments) {
  lambda_ = body_length / (p.periods * arc_factor(p.a_over_lambda));
  amp_ = p.a_over_lambda * lambda_;
}

double Gait::y(double x, double t) const {
  return amp_ * std::sin(2 * std::numbers::pi * (x / lambda_ + p_.frequency * t));
}

std::vector<std::array<double, 2>> Gait::vertices(double t) const {
  const double h = length_ / n_;
  const double k = 2 * std::numbers::pi / lambda_, ph = 2 * std::numbers::pi * p_.frequency * t;
  std::vector<std::array<double, 2>> P(n_ + 1);
  P[0] = {0, y(0, t)};
  for (int i = 1; i <= n_; ++i) {
    const double x0 = P[i - 1][0], y0 = P[i - 1][1];
    // Solve |(x, y(x)) - P_{i-1}|^2 = h^2 for x > x0 by Newton from the tangent guess.
    const double s0 = amp_ * k * std::cos(k * x0 + ph);
    double x = x0 + h / std::sqrt(1 + s0 * s0);
    for (int it = 0; it < 50; ++it) {
      const double yy = amp_ * std::sin(k * x + ph), dy = amp_ * k * std::cos(k * x + ph);
      const double g = (x - x0) * (x - x0) + (yy - y0) * (yy - y0) - h * h;
      const double dg = 2 * (x - x0) + 2 * (yy - y0) * dy;
      const double step = g / dg;
      x -= step;
      if (std::abs(step) < 1e-15 * lambda_) break;
    }
    P[i] = {x, amp_ * std::sin(k * x + ph)};
  }
  return P;
}

std::vector<double> Gait::segment_angles(double t) const {
  const auto P = vertices(t);
  std::vector<double> th(n_);
  for (int i = 0; i < n_; ++i) th[i] = std::atan2(P[i + 1][1] - P[i][1], P[i + 1][0] - P[i][0]);
  return th;
}

std::vector<double> Gait::joint_angles(double t) const {
  const auto th = segment_angles(t);
  std::vector<double> b(n_ - 1);
  for (int i = 1; i < n_; ++i) b[i - 1] = th[i] - th[i - 1];
  return b;
}

std::vector<double> Gait::joint_rates(double t) const {
  const double d = 1e-6 / p_.frequency;
  const auto a = joint_angles(t + d), b = joint_angles(t - d);
  std::vector<double> r(a.size());
  for (size_t i = 0; i < a.size(); ++i) r[i] = (a[i] - b[i]) / (2 * d);
  return r;
}

}  // namespace sandfish::swimmer
