#include "sandfish/rft/rft.hpp"

#include <cmath>

namespace sandfish::rft {

double f_perp(const ForceLaw& law, double psi) {
  return law.C_S * std::sin(std::atan(law.gamma * std::sin(psi)));
}

double f_par(const ForceLaw& law, double psi) {
  return law.C_F * std::cos(psi) + law.C_L * (1 - std::sin(psi));
}

V2 element_force(const ForceLaw& law, const V2& a, const V2& v, double scale) {
  const double speed = std::hypot(v[0], v[1]);
  if (speed == 0) return {0, 0};
  const double vpar = v[0] * a[0] + v[1] * a[1];                   // along the axis
  const double vperp = -v[0] * a[1] + v[1] * a[0];                 // along the normal (-a_y, a_x)
  const double psi = std::atan2(std::abs(vperp), std::abs(vpar));  // in [0, pi/2]
  const double fpar = -std::copysign(f_par(law, psi), vpar) * scale;
  const double fperp = -std::copysign(f_perp(law, psi), vperp) * scale;
  return {fpar * a[0] - fperp * a[1], fpar * a[1] + fperp * a[0]};
}

namespace {
// The rate law's factor at speed |v| (ForceLaw::rate); exactly 1 for rate 0.
double rate_factor(const ForceLaw& law, const Reference& ref, const V2& v) {
  if (law.rate == 0) return 1;
  return (1 + law.rate * std::hypot(v[0], v[1])) / (1 + law.rate * ref.law_speed);
}
}  // namespace

Forces forces(const std::vector<Element>& els, const Reference& ref, const ForceLaw& body,
              const ForceLaw& head, const V2& about) {
  Forces out;
  out.f.resize(els.size());
  for (size_t i = 0; i < els.size(); ++i) {
    const Element& e = els[i];
    V2 f;
    if (e.head) {
      // The cap's own axis is lateral: its "perpendicular" is the body axis.
      const V2 lateral{-e.axis[1], e.axis[0]};
      f = element_force(
          head, lateral, e.vel,
          e.area / ref.head_area * e.depth / ref.depth * rate_factor(head, ref, e.vel));
    } else {
      f = element_force(
          body, e.axis, e.vel,
          e.area / ref.body_area * e.depth / ref.depth * rate_factor(body, ref, e.vel));
    }
    out.f[i] = f;
    out.total[0] += f[0];
    out.total[1] += f[1];
    out.torque += (e.pos[0] - about[0]) * f[1] - (e.pos[1] - about[1]) * f[0];
  }
  return out;
}

}  // namespace sandfish::rft
