#pragma once
// The one contact law of sandfish (paper eq. 2, Table 1), used for
// grain-grain, grain-wall and grain-body contacts alike.
//
//   F_n = k d^{3/2} - G_n v_n d^{1/2},   clamped at >= 0 (no attraction)
//   F_s = mu F_n, opposite to the tangential slip velocity at the contact point
//
// d is the overlap, v_n the normal relative velocity (> 0 when separating).
// Coulomb friction is discontinuous at zero slip. We regularise it so that it
// can never reverse the slip within one explicit step:
//
//   F_s = -min(mu F_n / |v_s|, c_max) v_s,   c_max = kappa m_t / dt
//
// where m_t = (2/7) m* is the effective tangential mass of two free spheres
// (translation plus rotation) and kappa in (0, 1] (default 0.1). Below the
// slip speed v* = mu F_n dt / (kappa m_t) the force is a viscous damper that
// kills slip within about dt/kappa; above it, it is exact Coulomb friction.
// As dt -> 0, v* -> 0 and the law tends to exact sliding friction (tested in
// tests/contact/test_hertz.cpp and by the rolling-sphere test).
#include <algorithm>
#include <cmath>

namespace sandfish::contact {

// Every caller gives all four (no defaults: the material comes from the scene).
struct LawParams {
  double k;      // kg s^-2 m^-1/2
  double G_n;    // kg m^-1/2 s^-1
  double mu;     // sliding friction coefficient
  double c_max;  // kg/s, cap on the stick-phase damping rate (kappa m_t / dt)
};

// Normal force magnitude for overlap d > 0 and normal relative velocity v_n.
inline double normal_force(double k, double G_n, double d, double v_n) {
  const double sd = std::sqrt(d);
  return std::max(0.0, (k * d - G_n * v_n) * sd);
}

// Force on body A from a contact with overlap d (d <= 0 gives zero force).
//   n   : unit normal pointing from B towards A (the direction A is pushed)
//   v   : velocity of A's contact point minus B's
// Writes the force on A into f and returns F_n. Scalar arguments so that the
// DEM kernel can call it inside a vectorised loop.
inline double contact_force(double k, double G_n, double mu, double c_max, double d, double nx,
                            double ny, double nz, double vx, double vy, double vz, double& fx,
                            double& fy, double& fz) {
  const double v_n = vx * nx + vy * ny + vz * nz;
  const double fn = normal_force(k, G_n, std::max(d, 0.0), v_n);
  const double vt0 = vx - v_n * nx, vt1 = vy - v_n * ny, vt2 = vz - v_n * nz;
  const double vt = std::sqrt(vt0 * vt0 + vt1 * vt1 + vt2 * vt2);
  // Damping rate of the tangential force: exact Coulomb above v*, capped below.
  const double c = (vt * c_max > mu * fn) ? mu * fn / vt : c_max;
  fx = fn * nx - c * vt0;
  fy = fn * ny - c * vt1;
  fz = fn * nz - c * vt2;
  return fn;
}

inline double contact_force(const LawParams& p, double d, const double n[3], const double v[3],
                            double f[3]) {
  return contact_force(p.k, p.G_n, p.mu, p.c_max, d, n[0], n[1], n[2], v[0], v[1], v[2], f[0], f[1],
                       f[2]);
}

// Elastic energy stored in a contact of overlap d >= 0: (2/5) k d^{5/2}.
inline double elastic_energy(double k, double d) { return 0.4 * k * d * d * std::sqrt(d); }

// Power a contact dissipates (damping and friction): the elastic power
// k d^{3/2} v_n less the power f . v its force gives the pair (v the relative
// velocity of the contact points, v_n = v . n > 0 separating, f the force on
// the body that v belongs to). Zero when not touching (d = 0, f = 0).
inline double dissipated_power(double k, double d, double v_n, double f_dot_v) {
  return k * d * std::sqrt(d) * v_n - f_dot_v;
}

// Hertz contact duration for F = k d^{3/2} (G_n = 0) at impact speed v and
// reduced mass m: t_c = 3.21807 (m/k)^{2/5} v^{-1/5}. The viscous term
// shortens it by a few percent at the paper's G_n.
inline double hertz_contact_time(double m_eff, double k, double v) {
  // 2 (5/4)^{2/5} * integral_0^1 (1 - x^{5/2})^{-1/2} dx = 3.2180655
  constexpr double kC = 3.2180655;
  return kC * std::pow(m_eff / k, 0.4) * std::pow(v, -0.2);
}

}  // namespace sandfish::contact
