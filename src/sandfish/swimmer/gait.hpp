#pragma once
// The prescribed travelling wave (paper eq. 1) and the joint angles that make
// a chain of N equal rigid segments follow it.
//
//   y(x, t) = A sin(2 pi (x / lambda + f t))          (travels towards -x: head to tail)
//
// in the wave frame: x along the wave axis, x = 0 at the tail tip, the snout
// towards +x. The body holds `periods` wavelengths; lambda follows from the
// arc-length condition  L = periods * lambda * E(A/lambda),
//   E(a) = int_0^1 sqrt(1 + (2 pi a cos 2 pi u)^2) du,
// e.g. lambda = 8.72 cm for L = 12 cm and A/lambda = 0.22.
//
// Joint angles. At time t the chain's vertices P_0..P_N (segment ends) are
// placed on the curve: P_0 = (0, y(0, t)), and P_k is the point of the curve
// beyond P_{k-1} at straight-line distance L/N from it. Segment k is the chord
// P_k P_{k+1}, at angle theta_k = atan2(dy, dx) to the wave axis, and joint k
// (between segments k-1 and k, k = 1..N-1) has angle
//   beta_k(t) = theta_k(t) - theta_{k-1}(t),
// positive counter-clockwise about the plane normal. The chain of rigid
// segments therefore lies exactly on the sine at every vertex; it spans
// slightly more than `periods` wavelengths (the inscribed polygon is shorter
// than the arc): the discretisation error is O((L/N)^2). Joint rates are
// central differences of beta over 1e-6 of a period. The paper's simpler
// "s/L in place of x/lambda" phase assignment is this curve's first-order
// approximation.
#include <array>
#include <vector>

#include "sandfish/defaults.hpp"

namespace sandfish::swimmer {

struct GaitParams {
  double a_over_lambda = defaults::a_over_lambda;  // A / lambda
  double frequency = defaults::frequency;          // Hz
  double periods = defaults::periods;              // wavelengths along the body
};

class Gait {
 public:
  Gait(const GaitParams& p, double body_length, int segments);
  double wavelength() const { return lambda_; }
  double amplitude() const { return amp_; }
  double frequency() const { return p_.frequency; }
  int segments() const { return n_; }
  // Lateral displacement of the wave at (x, t).
  double y(double x, double t) const;
  // Vertices P_0..P_N of the chain at time t (wave frame).
  std::vector<std::array<double, 2>> vertices(double t) const;
  // Segment angles theta_0..theta_{N-1}.
  std::vector<double> segment_angles(double t) const;
  // Joint angles beta_1..beta_{N-1} (index k-1) and their time derivatives.
  std::vector<double> joint_angles(double t) const;
  std::vector<double> joint_rates(double t) const;

  // E(a) of the arc-length condition.
  static double arc_factor(double a_over_lambda);

 private:
  GaitParams p_;
  double length_, lambda_, amp_;
  int n_;
};

}  // namespace sandfish::swimmer
