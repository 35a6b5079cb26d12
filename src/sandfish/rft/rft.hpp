#pragma once
// Resistive force theory for granular media (paper eq. 3, Table 2).
//
// A surface element moving at angle psi to its axis feels, against its motion,
//   F_perp = C_S sin(beta_0),  beta_0 = atan(gamma sin psi)     (normal to the axis)
//   F_par  = C_F cos psi + C_L (1 - sin psi)                    (along the axis)
// with the coefficients measured on a 1.6 x 1.6 x 4 cm square rod at 7.6 cm
// depth: "body" laws from its long faces, "head" laws from its end caps.
// Forces scale with area and depth: a body segment's sagittal area
// (height x length, 1.6 x 0.2 cm) over the rod's (1.6 x 4 cm); the head's end
// cap (1.6 x 1.6 cm) over the rod's cap (1.6 x 1.6 cm); depth over 7.6 cm.
// For the end cap the element's "axis" lies in the cap face (lateral) and its
// "perpendicular" is the body axis, so the head's large C_S resists motion
// along the body axis (docs/rft.md).
#include <array>
#include <vector>

namespace sandfish::rft {

using V2 = std::array<double, 2>;

struct ForceLaw {
  double C_S, C_F, C_L, gamma;  // N, N, N, dimensionless
  // Rate law (s/m): the force at speed |v| is the law's times
  // (1 + rate |v|) / (1 + rate law_speed), so the law holds as given at the
  // speed it was measured at (Reference::law_speed). 0: the paper's
  // rate-independent law (docs/rft.md, 'A rate law').
  double rate = 0;
};

// Table 2, 3 mm particles.
inline constexpr ForceLaw kBodyLaw{5.57, 2.30, -1.74, 1.93};
inline constexpr ForceLaw kHeadLaw{19.52, 1.24, -0.99, 0.14};

struct Reference {
  double body_area = 0.016 * 0.04;   // m^2, the rod's long face (height x length)
  double head_area = 0.016 * 0.016;  // m^2, the rod's end cap
  double depth = 0.076;              // m
  double law_speed = 0.1;            // m/s, the drag speed the laws hold at (ForceLaw::rate)
};

// Eq. 3 magnitudes at angle psi in [0, pi/2] (rad), reference area and depth.
double f_perp(const ForceLaw& law, double psi);
double f_par(const ForceLaw& law, double psi);

// Force (in-plane, N) on an element with unit axis `axis`, moving at velocity
// v, scaled by area/ref_area * depth/ref_depth (forces() also applies the
// laws' rate factors). Zero velocity: zero force.
V2 element_force(const ForceLaw& law, const V2& axis, const V2& v, double scale);

struct Element {
  V2 pos, vel;   // centre position and velocity, m, m/s
  V2 axis;       // unit body-axis direction (tail to snout) at the element
  double area;   // m^2 (sagittal for body elements, cap area for the head)
  double depth;  // m below the surface
  bool head;     // the snout end cap
};

struct Forces {
  std::vector<V2> f;  // per element, N
  V2 total{0, 0};     // N
  double torque = 0;  // N m about `about`
};

Forces forces(const std::vector<Element>& els, const Reference& ref, const ForceLaw& body,
              const ForceLaw& head, const V2& about);

}  // namespace sandfish::rft
