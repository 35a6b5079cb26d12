// The 60-link btMultiBody in vacuum: internal motors conserve momentum and
// angular momentum, track the gait, need torques that scale as f^2 (pure
// inertia), and an external force accelerates the centre of mass by F/M.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "sandfish/body/mesh.hpp"
#include "sandfish/body/segments.hpp"
#include "sandfish/swimmer/multibody.hpp"

using namespace sandfish;

namespace {
swimmer::SwimmerConfig config(const std::string& body, double f, double dt) {
  const auto m =
      body::load_mesh(std::string(SANDFISH_SOURCE_DIR) + "/assets/" + body + ".obj", 1e-3, 0.01, 1);
  swimmer::SwimmerConfig c;
  c.body = body::segment_body(m, 60, 0.014);
  c.gait.frequency = f;
  c.dt = dt;
  c.gravity = {0, 0, -9.81};  // normal to the horizontal plane: no in-plane gravity
  return c;
}

double rms(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x * x;
  return std::sqrt(s / v.size());
}

class Vacuum : public ::testing::TestWithParam<std::string> {};
}  // namespace

// The motors are internal: in exact dynamics the COM stays put and the angular
// momentum stays zero. Bullet integrates joint coordinates with the end-of-step
// velocities (semi-implicit Euler), so the COM drifts at first order in dt: the
// test checks the drift is small and halves when dt halves.
TEST_P(Vacuum, CentreOfMassStaysAndAngularMomentumStaysZero) {
  std::vector<double> drifts, lmaxes;
  for (double dt : {1e-4, 5e-5}) {
    swimmer::Swimmer s(config(GetParam(), 4, dt));
    const auto c0 = s.com();
    double drift = 0, lmax = 0;
    const int steps = static_cast<int>(std::lround(0.5 / dt));  // two cycles at 4 Hz
    for (int i = 0; i < steps; ++i) {
      s.step();
      if (i % 10) continue;  // sample every 10 steps: the drift is smooth
      const auto c = s.com();
      drift = std::max(drift, std::hypot(c[0] - c0[0], c[1] - c0[1]));
      lmax = std::max(lmax, std::abs(s.angular_momentum()[2]));
    }
    EXPECT_GT(s.kinetic_energy(), 0);  // it did move
    std::cout << GetParam() << " dt " << dt << ": COM drift " << drift << " m, max |L_z| " << lmax
              << " kg m^2/s\n";
    drifts.push_back(drift);
    lmaxes.push_back(lmax);
  }
  // First order in dt: halving dt halves the drift.
  EXPECT_NEAR(drifts[1] / drifts[0], 0.5, 0.1);
  EXPECT_NEAR(lmaxes[1] / lmaxes[0], 0.5, 0.1);
  // Extrapolated to the coupled runs' dt (2.43 us, docs/physics.md), two cycles
  // drift by less than 2e-4 of the body length (measured 1.0e-4 uniform,
  // 0.8e-4 tapered), against a swimming advance of about 0.7 body lengths, and
  // the angular momentum stays below 1e-4 of the body's scale M (2 pi f A) L.
  const double at_coupled = 2.43e-6 / 5e-5;
  const double lscale = 0.014 * 0.019 * 2 * std::numbers::pi * 4 * 0.12;
  EXPECT_LT(drifts[1] * at_coupled, 2e-4 * 0.12);
  EXPECT_LT(lmaxes[1] * at_coupled, 1e-4 * lscale);
}

TEST_P(Vacuum, MotorsTrackTheGaitAtFourAndSixteenHertz) {
  for (double f : {4.0, 16.0}) {
    const double dt = 1e-4 * 4 / f;  // 2,500 steps per cycle
    swimmer::Swimmer s(config(GetParam(), f, dt));
    double worst = 0;
    for (int i = 0; i < 2500; ++i) {
      s.step();
      worst = std::max(worst, s.tracking_error());
    }
    std::cout << GetParam() << " " << f << " Hz: max tracking error " << worst << " rad\n";
    EXPECT_LT(worst, 1e-3) << f;
  }
}

TEST_P(Vacuum, TorquesScaleAsFrequencySquared) {
  std::vector<double> tau_rms;
  for (double f : {2.0, 4.0}) {
    const double dt = 1e-4 * 4 / f;  // same steps per cycle
    swimmer::Swimmer s(config(GetParam(), f, dt));
    const int per = static_cast<int>(std::lround(1.0 / f / dt));
    std::vector<double> all;
    for (int i = 0; i < 2 * per; ++i) {
      s.step();
      if (i >= per) {  // the second cycle: past the start-up
        const auto t = s.joint_torques();
        all.insert(all.end(), t.begin(), t.end());
      }
    }
    tau_rms.push_back(rms(all));
  }
  EXPECT_NEAR(tau_rms[1] / tau_rms[0], 4.0, 0.02) << tau_rms[0] << " " << tau_rms[1];
}

INSTANTIATE_TEST_SUITE_P(Bodies, Vacuum, ::testing::Values("uniform_body", "tapered_body"));

TEST(Multibody, ExternalForceAcceleratesCentreOfMassByFOverM) {
  // The body holds its shape (actuation starts later) and turns under the
  // off-centre force; its COM accelerates by F / M regardless.
  auto c = config("tapered_body", 4, 1e-4);
  c.actuation_start = 1.0;
  swimmer::Swimmer s(c);
  const swimmer::V3 f{0.02, -0.01, 0.5};  // the 0.5 N normal part must not reach Bullet
  const int steps = 500;
  // The torque of the in-plane force about the COM, integrated over the steps
  // (at the start and end of each: trapezoid rule), is the angular momentum
  // the body gains: dL/dt = ((p_30 - c) x f)_z.
  auto torque = [&] {
    const auto p = s.link(30).pos, c = s.com();
    return (p[0] - c[0]) * f[1] - (p[1] - c[1]) * f[0];
  };
  double L_expected = 0;
  for (int i = 0; i < steps; ++i) {
    const double t0 = torque();
    s.add_external(30, f, {0, 0, 0});
    s.step();
    L_expected += 0.5 * (t0 + torque()) * 1e-4;
  }
  const auto v = s.com_velocity();
  const double T = steps * 1e-4, M = s.total_mass();
  EXPECT_NEAR(v[0] / (f[0] / M * T), 1.0, 1e-5);
  EXPECT_NEAR(v[1] / (f[1] / M * T), 1.0, 1e-5);
  EXPECT_NEAR(v[2], 0, 1e-12);
  EXPECT_NEAR(M, 0.014, 1e-15);
  EXPECT_NEAR(s.out_of_plane_force()[30][2], 0.5, 1e-15);
  // It turned by the torque of the force about the COM (segment 30 is not at
  // the COM). Bullet's first-order step: measured relative error printed; bound 1e-3.
  const double L = s.angular_momentum()[2];
  std::cout << "L_z " << L << " expected " << L_expected << " relative error "
            << (L - L_expected) / L_expected << "\n";
  EXPECT_GT(std::abs(L_expected), 1e-9);
  EXPECT_NEAR(L / L_expected, 1.0, 1e-3);
}

TEST(Multibody, InclinedPlaneSlidesTheBodyAtGSinTheta) {
  // The plane tilted by 22 degrees (the paper's entry angle): held in shape
  // and free in the plane, the body's COM accelerates down the slope at
  // g sin(22 deg) and stays in the plane (the planar joint carries the rest).
  auto c = config("uniform_body", 4, 1e-4);
  c.incline_deg = 22;
  c.actuation_start = 1.0;
  swimmer::Swimmer s(c);
  const auto c0 = s.com();
  const int steps = 500;
  for (int i = 0; i < steps; ++i) s.step();
  const double T = steps * 1e-4, g = 9.81, th = 22 * std::numbers::pi / 180;
  const auto v = s.com_velocity(), c1 = s.com();
  const auto ex = s.plane_x(), n = s.plane_normal();
  const double along = v[0] * ex[0] + v[1] * ex[1] + v[2] * ex[2];
  EXPECT_NEAR(along / (g * std::sin(th) * T), 1.0, 1e-6);  // forward points down-slope
  const double off = (c1[0] - c0[0]) * n[0] + (c1[1] - c0[1]) * n[1] + (c1[2] - c0[2]) * n[2];
  EXPECT_NEAR(off, 0, 1e-12);
}

// The default motors (one multibody per row, no body B, the MLCP matrix from
// the Jacobians' non-zero entries) against Bullet's own btMultiBodyJointMotor
// and MLCP solver (`mlcp_bullet`): the same numbers bit for bit, step by
// step, for both bodies, under external forces and torques that vary along
// the body and in time, through the hold and the start of the gait.
TEST(Multibody, DefaultMotorsAreBulletsMotorsBitForBit) {
  for (const std::string body : {"uniform_body", "tapered_body"}) {
    auto c = config(body, 4, 1e-4);
    c.actuation_start = 0.005;
    swimmer::Swimmer ours(c);
    c.solver = "mlcp_bullet";
    swimmer::Swimmer bullet(c);
    for (int i = 0; i < 300; ++i) {
      for (int k = 0; k < 60; k += 7) {
        const double a = std::sin(0.01 * i + k);
        const swimmer::V3 f{0.01 * a, 0.02 * std::cos(0.03 * i * k), 0.1};
        const swimmer::V3 t{0, 0, 1e-4 * a};
        ours.add_external(k, f, t);
        bullet.add_external(k, f, t);
      }
      ours.step();
      bullet.step();
      const auto qa = ours.joint_angles(), qb = bullet.joint_angles();
      const auto wa = ours.joint_rates(), wb = bullet.joint_rates();
      const auto ta = ours.joint_torques(), tb = bullet.joint_torques();
      const auto ca = ours.com(), cb = bullet.com();
      ASSERT_EQ(qa, qb) << body << " step " << i;
      ASSERT_EQ(wa, wb) << body << " step " << i;
      ASSERT_EQ(ta, tb) << body << " step " << i;
      ASSERT_EQ(ca, cb) << body << " step " << i;
    }
    // The motors did work: the body bent and the torques are not zero.
    double tmax = 0;
    for (double x : ours.joint_torques()) tmax = std::max(tmax, std::abs(x));
    EXPECT_GT(tmax, 1e-6) << body;
    EXPECT_GT(ours.kinetic_energy(), 0) << body;
  }
}
