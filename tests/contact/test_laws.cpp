// The Hertz-Mindlin law (contact/laws.hpp) against closed forms: the
// tangential spring's ringing frequency, static friction on a slope below
// atan mu and sliding above it, rolling at (5/7) g sin(theta) without
// rolling resistance; the history carried across neighbour rebuilds; the
// conservation laws and the energy account in a frictional, spinning cloud.
// The head-on and oblique impact tests run over both laws (test_hertz.cpp,
// dem/test_engine.cpp).
#include <gtest/gtest.h>

#include <random>

#include "../support.hpp"
#include "sandfish/contact/laws.hpp"
#include "sandfish/dem/engine.hpp"

using namespace sandfish;

namespace {

constexpr double kR = 1.5e-3, kG = 9.81;

dem::EngineParams mindlin(double mu, double mu_r) {
  dem::EngineParams p;
  p.law = contact::LawKind::HertzMindlin;
  p.mu_pp = p.mu_pw = mu;
  p.rolling_friction = mu_r;
  p.box = {0.1, 0.02, 0.02};
  p.dt = 2e-6;
  return p;
}

// A 3.0 mm grain on the floor at its equilibrium overlap under gravity
// tilted by theta about y (the slope runs down +x).
dem::Engine on_slope(dem::EngineParams p, double theta, double vx = 0) {
  p.gravity = {kG * std::sin(theta), 0, -kG * std::cos(theta)};
  const double m = test::grain_mass(kR);
  const double d_eq = std::pow(m * kG * std::cos(theta) / p.k, 2.0 / 3.0);
  dem::Grains g;
  g.add(0.01, 0.01, kR - d_eq, kR);
  g.vx = {vx};
  return dem::Engine(p, g);
}

double tangential_ratio(double nu) { return 2 * (1 - nu) / (2 - nu); }

}  // namespace

// No damping, a grain at rest on the floor given a small tangential speed
// v0: the contact point's displacement x obeys m_t x'' = -k_t x with
// k_t = r_t (3/2) k d^{1/2} (Mindlin) and m_t = m / (1 + a^2 m / I) (the
// grain's translation and spin about its centre, lever a = r - d), so the
// speed rings as v0 - (v0 m_t / m)(1 - cos w t) with w = sqrt(k_t / m_t).
TEST(HertzMindlin, TangentialSpringRingsAtTheClosedFormFrequency) {
  dem::EngineParams p = mindlin(0.5, 0);
  p.G_n = 0;
  const double v0 = 2e-4, m = test::grain_mass(kR);
  dem::Engine e = on_slope(p, 0, v0);
  const double d = kR - e.grains().z[0];
  const double kt = tangential_ratio(p.poisson) * 1.5 * p.k * std::sqrt(d);
  const double a = kR - d, I = 0.4 * m * kR * kR;
  const double mt = m / (1 + a * a * m / I);
  const double w = std::sqrt(kt / mt), T = 2 * M_PI / w;
  // Sticking throughout: the spring's peak force is below mu m g.
  ASSERT_LT(kt * v0 / w, 0.5 * p.mu_pw * m * kG);
  std::vector<double> v, t;
  while (e.time() < 10.5 * T) {
    e.step();
    v.push_back(e.grains().vx[0]);
    t.push_back(e.time());
  }
  std::vector<double> peaks;
  double lowest = v0;
  for (std::size_t i = 1; i + 1 < v.size(); ++i) {
    lowest = std::min(lowest, v[i]);
    if (v[i] > v[i - 1] && v[i] >= v[i + 1] && v[i] > v0 - 0.2 * v0 * mt / m) peaks.push_back(t[i]);
  }
  ASSERT_GE(peaks.size(), 9u);
  const double T_sim = (peaks.back() - peaks.front()) / (peaks.size() - 1);
  std::printf("period %.6e s (closed form %.6e), lowest speed %.6e (closed form %.6e)\n", T_sim, T,
              lowest, v0 * (1 - 2 * mt / m));
  EXPECT_NEAR(T_sim / T, 1.0, 0.005);
  EXPECT_NEAR(lowest / (v0 * (1 - 2 * mt / m)), 1.0, 0.01);
}

// A grain that cannot roll (rolling friction 1 > mu) on a slope: held still
// below atan mu, sliding at g (sin theta - mu cos theta) above it.
TEST(HertzMindlin, StaticFrictionHoldsAGrainOnASlopeBelowAtanMu) {
  const double mu = 0.3;
  dem::Engine e = on_slope(mindlin(mu, 1.0), std::atan(0.8 * mu));
  // The start-up transient dies out: the slowest mode, rocking on the
  // rolling spring (period 1.2 ms), decays at about 80 /s.
  while (e.time() < 0.1) e.step();
  const double x0 = e.grains().x[0];
  while (e.time() < 0.2) e.step();
  const double drift = e.grains().x[0] - x0;
  std::printf("drift over 0.1 s at 0.8 atan mu: %.3e m, speed %.3e m/s\n", drift, e.grains().vx[0]);
  // Measured: 1.4e-10 m and 4.4e-9 m/s, the rocking's remains. The springs
  // stretch 5e-8 m; the paper law's regularised friction would let a grain
  // that cannot roll creep at F_t dt / (kappa m_t) = 1.6e-4 m/s, 1.6e-5 m here.
  EXPECT_LT(std::abs(drift), 1e-9);
  EXPECT_LT(std::abs(e.grains().vx[0]), 1e-7);
}

TEST(HertzMindlin, AboveAtanMuTheGrainSlidesAtTheCoulombAcceleration) {
  const double mu = 0.3, theta = std::atan(1.2 * mu);
  dem::Engine e = on_slope(mindlin(mu, 1.0), theta);
  while (e.time() < 0.01) e.step();
  const double v1 = e.grains().vx[0], t1 = e.time();
  while (e.time() < 0.05) e.step();
  const double acc = (e.grains().vx[0] - v1) / (e.time() - t1);
  const double expected = kG * (std::sin(theta) - mu * std::cos(theta));
  std::printf("sliding acceleration %.6f m/s^2 (closed form %.6f); spin speed / speed %.2e\n", acc,
              expected, e.grains().wy[0] * kR / e.grains().vx[0]);
  EXPECT_NEAR(acc / expected, 1.0, 0.01);
  // The rolling spring holds the spin: the grain slides without rolling.
  EXPECT_LT(std::abs(e.grains().wy[0] * kR / e.grains().vx[0]), 0.01);
}

// Without rolling resistance nothing stops a sphere rolling: it rolls down
// any slope at (5/7) g sin(theta), sticking at the contact point.
TEST(HertzMindlin, WithoutRollingResistanceTheGrainRollsAtFiveSevenths) {
  const double mu = 0.3, theta = std::atan(0.8 * mu);
  dem::Engine e = on_slope(mindlin(mu, 0), theta);
  while (e.time() < 0.01) e.step();
  const double v1 = e.grains().vx[0], t1 = e.time();
  while (e.time() < 0.05) e.step();
  const double acc = (e.grains().vx[0] - v1) / (e.time() - t1);
  EXPECT_NEAR(acc / (5.0 / 7.0 * kG * std::sin(theta)), 1.0, 0.005);
  // No slip: the contact point (-a z) is at rest (v = w a, a = r - d).
  const double a = kR - (kR - e.grains().z[0]);
  EXPECT_NEAR(e.grains().wy[0] * a / e.grains().vx[0], 1.0, 1e-3);
}

// The history survives neighbour rebuilds, which re-sort the grains: with no
// skin the list is rebuilt at every step and the grain is still held; a
// tetrahedron of grains (three on the floor, one on top) stands still, where
// the paper's regularised friction lets it creep.
TEST(HertzMindlin, HistorySurvivesRebuildsEveryStep) {
  const double mu = 0.3;
  auto tetrahedron = [&](dem::EngineParams p) {
    p.box = {0.02, 0.02, 0.02};
    p.skin = 0;  // a rebuild whenever anything moves
    dem::Grains g;
    const double c[2] = {0.01, 0.01}, s = 2 * kR;  // touching base grains
    for (int k = 0; k < 3; ++k) {
      const double phi = 2 * M_PI * k / 3;
      g.add(c[0] + s / std::sqrt(3.0) * std::cos(phi), c[1] + s / std::sqrt(3.0) * std::sin(phi),
            kR, kR);
    }
    g.add(c[0], c[1], kR + s * std::sqrt(2.0 / 3.0), kR);
    return dem::Engine(p, g);
  };
  auto top_sink = [&](dem::Engine e) {
    while (e.time() < 0.1) e.step();
    auto top = [&] {
      const auto& g = e.grains();
      for (std::size_t i = 0; i < g.size(); ++i)
        if (g.id[i] == 3) return g.z[i];
      return 0.0;
    };
    const double z0 = top();
    const std::uint64_t r0 = e.rebuilds(), s0 = e.steps();
    while (e.time() < 0.2) e.step();
    if (e.params().law == contact::LawKind::HertzMindlin) {
      EXPECT_GT(e.rebuilds() - r0, (e.steps() - s0) / 2);  // rebuilt at most steps
    }
    return (z0 - top()) / (e.time() - 0.1);
  };
  dem::EngineParams paper;
  paper.mu_pp = paper.mu_pw = mu;
  const double hm = top_sink(tetrahedron(mindlin(mu, 0.3))), pl = top_sink(tetrahedron(paper));
  std::printf("top grain sinks at %.3e m/s (hertz_mindlin), %.3e m/s (paper law)\n", hm, pl);
  // Measured: 8e-10 m/s (the rocking's remains) against 8e-3 m/s.
  EXPECT_LT(std::abs(hm), 1e-8);
  EXPECT_GT(pl, 1e4 * std::max(std::abs(hm), 1e-12));
}

// A converging, spinning frictional cloud in free space with rolling
// resistance: momentum and angular momentum are conserved to rounding (equal
// and opposite forces at one contact point, equal and opposite couples), and
// the energy account closes: what the cloud loses the contacts dissipated.
TEST(HertzMindlin, FreeCloudConservesMomentaAndClosesTheAccount) {
  dem::EngineParams p = test::free_space(2e-6);
  p.law = contact::LawKind::HertzMindlin;
  p.mu_pp = 0.3;
  p.rolling_friction = 0.1;
  const test::Cloud c = test::converging_cloud();
  const double scale_p = c.scale_p, scale_l = c.scale_l;
  const dem::Grains& g = c.grains;
  dem::Engine e(p, g);
  const auto t0 = e.thermo();
  const dem::Ledger a = e.ledger();
  for (int s = 0; s < 20000; ++s) e.step();
  const auto t1 = e.thermo();
  const dem::Ledger b = e.ledger();
  EXPECT_LT(t1.kinetic, 0.9 * t0.kinetic);
  for (int d = 0; d < 3; ++d) {
    EXPECT_NEAR(t1.momentum[d], t0.momentum[d], 1e-13 * scale_p) << d;
    EXPECT_NEAR(t1.angular_momentum[d], t0.angular_momentum[d], 1e-12 * scale_l) << d;
  }
  const double lost = a.energy() - b.energy(), diss = b.dissipated - a.dissipated;
  std::printf("energy lost %.6e J, dissipated %.6e J (residual %.2e of it)\n", lost, diss,
              (lost - diss) / diss);
  EXPECT_GT(diss, 0);
  EXPECT_NEAR(lost / diss, 1.0, 0.02);
}
