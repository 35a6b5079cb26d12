#pragma once
// The sandfish as a Bullet btMultiBody: a fixed base that carries the plane
// of motion, link 0 (the middle segment, N/2) on a planar joint (two
// translations, one rotation), links 1..N-1 on revolute joints about the
// plane normal (the chain branches from link 0 to the snout and to the tail),
// each driven by a joint motor that tracks the gait's angle. The public
// interface indexes segments from the tail (0) to the snout (N-1).
//
// Bullet settings that would distort the physics are overridden: linear and
// angular damping 0 (default 0.04), no sleeping, joint-velocity clamp raised
// from 100 rad/s, motor impulses unbounded. Motors are velocity constraints
// with kp = kd = erp = 1 and target position beta*(t + dt): after the
// constraint solve, Bullet's position update lands each joint on its target.
// Torque = motor impulse / dt. The medium's forces enter once per step
// through add_external(); only the in-plane force and the torque about the
// plane normal reach Bullet (the rest is kept in out_of_plane()).
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "sandfish/body/segments.hpp"
#include "sandfish/defaults.hpp"
#include "sandfish/state.hpp"
#include "sandfish/swimmer/gait.hpp"

namespace sandfish::swimmer {

using V3 = std::array<double, 3>;

struct SwimmerConfig {
  body::SegmentedBody body;
  GaitParams gait;
  double dt = 1e-4;                       // s
  V3 gravity = defaults::gravity;         // world, m/s^2
  double incline_deg = 0;                 // plane tilted about world y; forward points down-slope
  V3 origin{0, 0, 0};                     // world position of the tail tip at t = 0
  double heading_deg = 0;                 // in-plane direction of the wave axis
  double actuation_start = 0;             // s; before it the body holds its t = 0 shape
  std::string solver = defaults::solver;  // "mlcp", "mlcp_bullet" or "sequential_impulse"
  int solver_iterations = defaults::solver_iterations;  // sequential impulse only
};

struct LinkState {
  V3 pos{};        // centre of mass, world, m
  V3 vel{};        // m/s
  V3 axis{};       // body-axis direction (tail to snout), world
  double heading;  // angle of the body axis in the plane, rad
  double omega;    // angular velocity about the plane normal, rad/s
};

class Swimmer {
 public:
  explicit Swimmer(const SwimmerConfig& cfg);
  ~Swimmer();
  Swimmer(const Swimmer&) = delete;
  Swimmer& operator=(const Swimmer&) = delete;

  int links() const { return n_; }
  double time() const { return time_; }
  double dt() const { return cfg_.dt; }
  const SwimmerConfig& config() const { return cfg_; }
  const Gait& gait() const { return gait_; }

  // The medium's force and torque (world frame, about the link's COM) on link k
  // for the coming step.
  void add_external(int k, const V3& force, const V3& torque);
  // Advance by dt.
  void step();

  LinkState link(int k) const;
  std::vector<LinkState> links_state() const;  // all segments, tail to snout
  std::vector<double> joint_angles() const;    // actual, rad (N-1)
  std::vector<double> joint_rates() const;     // rad/s
  std::vector<double> prescribed_angles(double t) const;
  std::vector<double> joint_torques() const;  // last step, N m
  // The joint furthest from its prescribed angle now: joint j (1..N-1, between
  // segments j-1 and j) and |beta_j - beta_j*|.
  struct Tracking {
    double error = 0;  // rad
    int joint = 1;
  };
  Tracking tracking() const;
  double tracking_error() const { return tracking().error; }
  // The guard: an InstabilityError message when the worst joint is beyond
  // `bound` rad, "" otherwise.
  std::string tracking_failure(const Tracking& tr, double bound, std::uint64_t step) const;
  double total_mass() const { return mass_; }
  V3 com() const;
  V3 com_velocity() const;
  V3 momentum() const;
  V3 angular_momentum() const;  // about the COM, kg m^2/s
  double kinetic_energy() const;
  V3 plane_normal() const { return normal_; }
  V3 plane_x() const { return ex_; }  // in-plane axes of the wave frame
  V3 plane_y() const { return ey_; }
  // Out-of-plane force and in-plane torque of the last add_external() calls (recorded only).
  const std::vector<V3>& out_of_plane_force() const { return oop_force_; }

  // The evolving state (checkpoints): clock, every joint's coordinates and
  // rates, the last step's torques. A swimmer made from the same config and
  // given this state continues bit for bit.
  void save_state(StateMap& s, const std::string& prefix) const;
  void restore_state(const StateMap& s, const std::string& prefix);

 private:
  double gait_time(double t) const {
    return t < cfg_.actuation_start ? 0 : t - cfg_.actuation_start;
  }
  // Joint j (between segments j-1 and j) is the revolute joint of the Bullet
  // link of whichever of the two segments is further from the root; its
  // coordinate is +beta_j on the snout side and -beta_j on the tail side.
  int joint_link(int j) const { return j > n_ / 2 ? link_of_[j] : link_of_[j - 1]; }
  double joint_sign(int j) const { return j > n_ / 2 ? 1.0 : -1.0; }
  std::vector<int> link_of_;  // Bullet link index of each segment
  struct Impl;
  std::unique_ptr<Impl> impl_;
  SwimmerConfig cfg_;
  Gait gait_;
  int n_;
  double time_ = 0, mass_ = 0;
  bool stepped_ = false;
  std::vector<double> tau_;  // joint torques of the last step, N m
  V3 normal_{}, ex_{}, ey_{};
  std::vector<V3> oop_force_;
  // links_state() of the current state: each link's world frame walks the
  // chain to the root (O(n^2) for all links), and a coupled step asks for it
  // more than once; cleared by step() and restore_state().
  mutable std::vector<LinkState> links_;
};

}  // namespace sandfish::swimmer
