#pragma once
// Swimming speed from resistive force theory, for a segmented body following
// the gait (docs/rft.md).
//
// forward: the paper's thrust-drag balance. The body moves straight along
//   the wave axis at constant speed U; U solves <F_x(U)> = 0 averaged over a
//   cycle (bisection).
// 3dof: at every instant the in-plane velocity V of the centre of mass and
//   the rotation rate Omega solve F_x = F_y = T_z = 0 (inertia is
//   neglected: quasi-static), and the pose is integrated: recoil and yaw
//   emerge.
// With the paper's rate-independent laws (ForceLaw::rate = 0) the wave
// efficiency does not depend on the frequency; a rate law makes it.
#include <string>
#include <vector>

#include "sandfish/body/segments.hpp"
#include "sandfish/defaults.hpp"
#include "sandfish/rft/rft.hpp"
#include "sandfish/swimmer/gait.hpp"

namespace sandfish::rft {

struct SwimConfig {
  body::SegmentedBody body;
  swimmer::GaitParams gait;
  std::string model = defaults::rft_model;  // "forward" or "3dof"
  double depth = defaults::rft_depth;       // m, depth of the body axis at its centre
  double incline_deg = 0;  // the body axis descends at this angle (depth varies along it)
  int cycles = defaults::rft_cycles;
  int steps_per_cycle = defaults::rft_steps_per_cycle;
  Reference ref;
  ForceLaw body_law = kBodyLaw, head_law = kHeadLaw;
};

struct SwimResult {
  double wavelength = 0, amplitude = 0;
  double speed = 0;           // mean forward speed over the last cycle (3dof) or U (forward), m/s
  double efficiency = 0;      // speed / (f lambda)
  double yaw_amplitude = 0;   // rad, half peak-to-peak of the body heading (3dof)
  double lateral_drift = 0;   // m/s, mean lateral velocity over the last cycle (3dof)
  double mean_head_drag = 0;  // N, against the motion, last cycle
  double mean_power = 0;      // W, power delivered to the medium, last cycle
  double max_residual = 0;    // N, largest |F_x| + |F_y| + |T_z / L| left by the 3dof solve
  // Time series (3dof: every step; forward: one cycle at the solved U).
  std::vector<double> t, x, y, heading, vx, vy, head_drag, net_fx, power;
  std::vector<std::vector<V2>> segment_force;  // per step, per segment (+ head last)
};

SwimResult swim(const SwimConfig& cfg);

// Elements (segments, then the head cap) of the body at gait time t in the
// wave frame, with velocities from the shape change alone.
std::vector<Element> shape_elements(const SwimConfig& cfg, const swimmer::Gait& g, double t);

// Elements (segments, then the head cap) from given segment kinematics: each
// segment's centre of mass, velocity and unit axis (tail to snout) in the
// plane, all at cfg.depth. The head cap sits at the snout end of the last
// segment and moves with it: v + omega x r, omega the last segment's angular
// velocity about the plane normal (0 when not known).
std::vector<Element> elements_from(const SwimConfig& cfg, const std::vector<V2>& pos,
                                   const std::vector<V2>& vel, const std::vector<V2>& axis,
                                   double snout_omega = 0);

}  // namespace sandfish::rft
