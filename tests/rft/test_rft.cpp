// Resistive force theory: eq. 3 at chosen angles, exact area and depth
// scaling, pure drag on a straight body, no lateral drift for a symmetric
// gait, wave efficiency independent of frequency, the rate law's scaling, and
// the optimum amplitude.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <numbers>

#include "../recording.hpp"
#include "sandfish/body/mesh.hpp"
#include "sandfish/body/segments.hpp"
#include "sandfish/rft/rft.hpp"
#include "sandfish/rft/rft_swimming.hpp"
#include "sandfish/run/runner.hpp"
#include "sandfish/scene/scene.hpp"

using namespace sandfish;
using rft::V2;

namespace {
constexpr double kPi = std::numbers::pi;

rft::SwimConfig paper_config(const std::string& model, double a, double f) {
  rft::SwimConfig c;
  c.body = body::segment_body(
      body::load_mesh(std::string(SANDFISH_SOURCE_DIR) + "/assets/uniform_body.obj", 1e-3, 0.01, 1),
      60, 0.014);
  c.gait = {a, f, 1};
  c.model = model;
  return c;
}
}  // namespace

TEST(RftLaw, EquationThreeAtChosenAngles) {
  const auto& b = rft::kBodyLaw;
  // Broadside (psi = 90 deg): F_perp = C_S sin(atan(gamma)), F_par = 0.
  EXPECT_NEAR(rft::f_perp(b, kPi / 2), 5.57 * std::sin(std::atan(1.93)), 1e-12);
  EXPECT_NEAR(rft::f_par(b, kPi / 2), 0, 1e-12);
  // Axial (psi = 0): F_perp = 0, F_par = C_F + C_L.
  EXPECT_NEAR(rft::f_perp(b, 0), 0, 1e-12);
  EXPECT_NEAR(rft::f_par(b, 0), 2.30 - 1.74, 1e-12);
  // 30 degrees.
  EXPECT_NEAR(rft::f_perp(b, kPi / 6), 5.57 * std::sin(std::atan(1.93 * 0.5)), 1e-12);
  EXPECT_NEAR(rft::f_par(b, kPi / 6), 2.30 * std::cos(kPi / 6) - 1.74 * 0.5, 1e-12);
  // The element force opposes the motion's components, in the element's axes.
  const V2 axis{std::cos(0.3), std::sin(0.3)};
  const double psi = kPi / 6;
  const V2 v{0.1 * std::cos(0.3 + psi), 0.1 * std::sin(0.3 + psi)};
  const V2 f = rft::element_force(b, axis, v, 1.0);
  const double fpar = f[0] * axis[0] + f[1] * axis[1], fperp = -f[0] * axis[1] + f[1] * axis[0];
  EXPECT_NEAR(fpar, -rft::f_par(b, psi), 1e-12);
  EXPECT_NEAR(fperp, -rft::f_perp(b, psi), 1e-12);
  // Speed-independent.
  const V2 f2 = rft::element_force(b, axis, {10 * v[0], 10 * v[1]}, 1.0);
  EXPECT_NEAR(f2[0], f[0], 1e-12);
}

TEST(RftLaw, AreaAndDepthScalingIsExact) {
  rft::Reference ref;
  std::vector<rft::Element> e(1);
  e[0] = {{0, 0}, {0, 0.1}, {1, 0}, ref.body_area, ref.depth, false};
  const double f1 = rft::forces(e, ref, rft::kBodyLaw, rft::kHeadLaw, {0, 0}).total[1];
  EXPECT_NEAR(f1, -5.57 * std::sin(std::atan(1.93)), 1e-12);  // the rod itself, broadside
  e[0].area *= 2;
  e[0].depth *= 3;
  EXPECT_NEAR(rft::forces(e, ref, rft::kBodyLaw, rft::kHeadLaw, {0, 0}).total[1], 6 * f1, 1e-12);
  // The head cap: the large C_S resists motion along the body axis.
  e[0] = {{0, 0}, {0.1, 0}, {1, 0}, ref.head_area, ref.depth, true};
  EXPECT_NEAR(rft::forces(e, ref, rft::kBodyLaw, rft::kHeadLaw, {0, 0}).total[0],
              -19.52 * std::sin(std::atan(0.14)), 1e-12);
}

TEST(RftLaw, RateLawScalesFromTheLawsSpeed) {
  // At speed |v| a law with rate c gives (1 + c |v|) / (1 + c v_ref) of its
  // rate-independent force, v_ref = ref.law_speed: exactly the law at v_ref.
  rft::Reference ref;
  auto body = rft::kBodyLaw, head = rft::kHeadLaw;
  body.rate = 2;
  head.rate = 7;
  std::vector<rft::Element> e = {{{0, 0}, {0, 0.1}, {1, 0}, ref.body_area, ref.depth, false},
                                 {{0, 0}, {0.3, 0}, {1, 0}, ref.head_area, ref.depth, true}};
  const double fb = -5.57 * std::sin(std::atan(1.93)), fh = -19.52 * std::sin(std::atan(0.14));
  auto F = rft::forces(e, ref, body, head, {0, 0});
  EXPECT_NEAR(F.f[0][1], fb, 1e-12);  // at the laws' own 0.1 m/s
  EXPECT_NEAR(F.f[1][0], fh * 3.1 / 1.7, 1e-12);
  e[0].vel = {0, 0.025};
  ref.law_speed = 0.05;
  F = rft::forces(e, ref, body, head, {0, 0});
  EXPECT_NEAR(F.f[0][1], fb * 1.05 / 1.1, 1e-12);
  EXPECT_NEAR(F.f[1][0], fh * 3.1 / 1.35, 1e-12);
}

TEST(RftSwim, StraightBodyFeelsPureDrag) {
  // 60 segments 1.6 x 0.2 cm in a line plus the 1.6 x 1.6 cm head, moving along the axis.
  rft::Reference ref;
  std::vector<rft::Element> els;
  for (int k = 0; k < 60; ++k)
    els.push_back({{0.002 * (k + 0.5), 0}, {0.05, 0}, {1, 0}, 0.016 * 0.002, 0.047, false});
  els.push_back({{0.12, 0}, {0.05, 0}, {1, 0}, 0.016 * 0.016, 0.047, true});
  const auto F = rft::forces(els, ref, rft::kBodyLaw, rft::kHeadLaw, {0.06, 0});
  const double depth = 0.047 / 0.076;
  const double body = 60 * (2.30 - 1.74) * (0.016 * 0.002) / ref.body_area * depth;
  const double head = 19.52 * std::sin(std::atan(0.14)) * depth;
  EXPECT_NEAR(F.total[0], -(body + head), 1e-12);
  EXPECT_NEAR(F.total[1], 0, 1e-15);
  EXPECT_NEAR(F.torque, 0, 1e-15);
}

TEST(RftSwim, SymmetricGaitHasNoMeanLateralDrift) {
  const auto r = rft::swim(paper_config("3dof", 0.22, 4));
  EXPECT_LT(r.max_residual, 1e-9);
  EXPECT_GT(r.speed, 0.05);
  // The mean heading stays on course after the start-up: lateral drift over
  // the last cycle is a small fraction of the forward speed.
  EXPECT_LT(std::abs(r.lateral_drift), 0.02 * r.speed) << r.lateral_drift;
}

TEST(RftSwim, EfficiencyDoesNotDependOnFrequency) {
  for (const char* model : {"forward", "3dof"}) {
    const auto a = rft::swim(paper_config(model, 0.22, 2));
    const auto b = rft::swim(paper_config(model, 0.22, 8));
    EXPECT_NEAR(a.efficiency, b.efficiency, 1e-9 * a.efficiency) << model;
    EXPECT_NEAR(b.speed / a.speed, 4.0, 4e-9) << model;  // speed proportional to f
  }
}

TEST(RftSwim, RateLawDependsOnRateTimesFrequency) {
  // Every speed is proportional to f, so with rate laws the efficiency
  // depends on c f and v_ref / f alone: (f, c, v_ref) and (4 f, c / 4,
  // 4 v_ref) swim alike. Unlike the rate-independent laws', the efficiency
  // then changes with f.
  for (const char* model : {"forward", "3dof"}) {
    auto a = paper_config(model, 0.22, 2), b = paper_config(model, 0.22, 8);
    a.body_law.rate = 0.855;
    a.head_law.rate = 7.07;
    b.body_law.rate = 0.855 / 4;
    b.head_law.rate = 7.07 / 4;
    b.ref.law_speed = 4 * a.ref.law_speed;
    const auto ra = rft::swim(a), rb = rft::swim(b);
    EXPECT_NEAR(ra.efficiency, rb.efficiency, 1e-9 * ra.efficiency) << model;
    b = paper_config(model, 0.22, 8);
    b.body_law = a.body_law;
    b.head_law = a.head_law;
    const auto rc = rft::swim(b);
    EXPECT_GT(std::abs(rc.efficiency - ra.efficiency), 1e-3 * ra.efficiency) << model;
    std::cout << model << ": efficiency with body/head rates 0.855/7.07 s/m at 2 Hz "
              << ra.efficiency << ", at 8 Hz " << rc.efficiency << "\n";
  }
}

TEST(RftSwim, SpeedPeaksNearTheAnimalsAmplitude) {
  // Paper: the RFT speed against A/lambda has its optimum near 0.2.
  double best = 0, best_a = 0;
  for (double a = 0.08; a <= 0.42; a += 0.02) {
    const double v = rft::swim(paper_config("forward", a, 4)).speed;
    if (v > best) best = v, best_a = a;
  }
  std::cout << "forward-model optimum A/lambda = " << best_a << " (" << best << " m/s)\n";
  EXPECT_GE(best_a, 0.15);
  EXPECT_LE(best_a, 0.30);
}

// RFT along given kinematics (rft.kinematics): elements built from segment
// centres, velocities and axes give the same forces as the gait's own
// elements, so DEM and RFT forces are compared on the same footing.
TEST(RftAlong, ElementsFromKinematicsMatchTheGaitsElements) {
  const auto cfg = paper_config("forward", 0.22, 4);
  const swimmer::Gait g(cfg.gait, cfg.body.length, static_cast<int>(cfg.body.segments.size()));
  const double t = 0.037;
  auto ref = rft::shape_elements(cfg, g, t);
  for (auto& e : ref) e.depth = cfg.depth;  // horizontal body: one depth
  const size_t n = cfg.body.segments.size();
  std::vector<rft::V2> pos(n), vel(n), axis(n);
  for (size_t k = 0; k < n; ++k) {
    pos[k] = ref[k].pos;
    vel[k] = ref[k].vel;
    axis[k] = ref[k].axis;
  }
  // The snout segment's angular velocity, by central differences of its axis angle.
  const double d = 1e-7;
  auto angle = [&](double tt) {
    const auto e = rft::shape_elements(cfg, g, tt);
    return std::atan2(e[n - 1].axis[1], e[n - 1].axis[0]);
  };
  const double omega = (angle(t + d) - angle(t - d)) / (2 * d);
  const auto els = rft::elements_from(cfg, pos, vel, axis, omega);
  ASSERT_EQ(els.size(), ref.size());
  const rft::V2 about{0, 0};
  const auto a = rft::forces(ref, cfg.ref, cfg.body_law, cfg.head_law, about);
  const auto b = rft::forces(els, cfg.ref, cfg.body_law, cfg.head_law, about);
  for (size_t k = 0; k < n; ++k) {
    EXPECT_NEAR(b.f[k][0], a.f[k][0], 1e-12);
    EXPECT_NEAR(b.f[k][1], a.f[k][1], 1e-12);
  }
  // The head cap: at the snout tip, moving with it (v + omega x r).
  EXPECT_NEAR(els[n].pos[0], ref[n].pos[0], 1e-9);
  EXPECT_NEAR(els[n].pos[1], ref[n].pos[1], 1e-9);
  EXPECT_NEAR(els[n].vel[0], ref[n].vel[0], 1e-6);
  EXPECT_NEAR(els[n].vel[1], ref[n].vel[1], 1e-6);
  EXPECT_NEAR(b.f[n][0], a.f[n][0], 1e-6);
  EXPECT_NEAR(b.f[n][1], a.f[n][1], 1e-6);
}

// End to end (kind rft with rft.kinematics): a uniform body recorded moving
// straight along its axis at 0.1 m/s. Every long face then slides along the
// axis (psi = 0: F_par = C_F + C_L = 0.56 N per 4 cm rod) and the snout cap
// advances face-on (the cap's psi = 90 degrees: C_S sin(atan(gamma)) =
// 19.52 sin(atan 0.14) = 2.7065 N), both at the axis depth 4.7 cm over the
// laws' 7.6 cm: body drag 0.56 x (12 cm / 4 cm) x 47/76 = 1.0389 N (thrust
// -1.0389 N), head drag 2.7065 x 47/76 = 1.6737 N. The recording's own head
// drag (0.7 N) comes back as the DEM's.
TEST(RftAlong, StraightRecordingGivesTheLawsAtZeroAngle) {
  const std::string out = std::string(SANDFISH_TEST_OUT) + "/rft_along_straight";
  std::filesystem::remove_all(out);
  std::filesystem::create_directories(out);
  const auto rec = test::record(
      0.1, 1e-3, 60, 0.002,
      [](double t) {
        return test::PathPoint{{0.1 + 0.1 * t, 0.075, 0.05}, {0.1, 0, 0}, 0, 0};
      },
      true, 0.7);
  test::write_recording(out + "/swim.h5", rec);
  const auto s = scene::scene_from_text(
      "kind: rft\nswimmer: {body: uniform}\nrft: {kinematics: " + out + "/swim.h5}\n", "rft");
  run::RunOptions opt;
  opt.quiet = true;
  opt.out_dir = out + "/run";
  const auto sum = run::run_scene(s, opt).summary["rft_along"];
  std::cout << sum.dump() << "\n";
  const double scale = 0.047 / 0.076;
  EXPECT_NEAR(sum["mean_head_drag_n"]["rft"].get<double>(),
              19.52 * std::sin(std::atan(0.14)) * scale, 1e-9);
  EXPECT_NEAR(sum["mean_body_thrust_n"]["rft"].get<double>(), -(2.30 - 1.74) * 3 * scale, 1e-9);
  EXPECT_NEAR(sum["mean_head_drag_n"]["dem"].get<double>(), 0.7, 1e-12);
  EXPECT_EQ(sum["samples"].get<int>(), 101);
}
