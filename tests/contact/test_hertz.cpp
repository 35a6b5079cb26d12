// The contact law against closed forms and against an independent,
// high-accuracy integration of  m* x'' = -k x^{3/2} - G_n x' x^{1/2}.
#include <gtest/gtest.h>

#include <tuple>

#include "../support.hpp"
#include "sandfish/contact/hertz.hpp"
#include "sandfish/contact/laws.hpp"

using namespace sandfish;

namespace {
using test::Impact;
using test::reference_impact;

// Gap crossing times by linear interpolation between steps.
struct CrossingClock {
  double prev_gap = 1, t_in = -1, t_out = -1;
  void sample(double gap, double t, double dt) {
    if (prev_gap > 0 && gap <= 0 && t_in < 0) t_in = t - dt * gap / (gap - prev_gap);
    if (prev_gap <= 0 && gap > 0 && t_in >= 0 && t_out < 0) t_out = t - dt * gap / (gap - prev_gap);
    prev_gap = gap;
  }
};

// Head-on grain-grain impact in the engine: two 3.0 mm grains, relative speed v.
Impact engine_pair_impact(double v, double steps_per_contact, contact::LawKind law) {
  const double r = 1.5e-3, m = test::grain_mass(r);
  const double dt = contact::hertz_contact_time(0.5 * m, 2e6, v) / steps_per_contact;
  dem::Grains g;
  const double gap0 = 2 * v * dt;  // touch after about two steps
  g.add(-r - 0.5 * gap0, 0, 0, r);
  g.add(r + 0.5 * gap0, 0, 0, r);
  g.vx = {0.5 * v, -0.5 * v};
  dem::EngineParams p = test::free_space(dt);
  p.law = law;
  dem::Engine e(p, g);
  CrossingClock clock;
  for (int s = 0; s < 100 * steps_per_contact && clock.t_out < 0; ++s) {
    e.step();
    const auto& s2 = e.grains();
    clock.sample(std::abs(s2.x[1] - s2.x[0]) - 2 * r, e.time(), dt);
  }
  for (int s = 0; s < 10; ++s) e.step();
  const auto& s2 = e.grains();
  const double vrel = std::abs(s2.vx[1] - s2.vx[0]);
  return {vrel / v, clock.t_out - clock.t_in};
}

// Head-on grain-floor impact: one 3.0 mm grain, speed v, no gravity.
Impact engine_wall_impact(double v, double steps_per_contact, contact::LawKind law) {
  const double r = 1.5e-3, m = test::grain_mass(r);
  const double dt = contact::hertz_contact_time(m, 2e6, v) / steps_per_contact;
  dem::EngineParams p = test::free_space(dt);
  p.walls = true;
  p.law = law;
  p.box = {0.01, 0.01, 0.01};
  dem::Grains g;
  g.add(0.005, 0.005, r + 2 * v * dt, r);
  g.vz = {-v};
  dem::Engine e(p, g);
  CrossingClock clock;
  for (int s = 0; s < 100 * steps_per_contact && clock.t_out < 0; ++s) {
    e.step();
    clock.sample(e.grains().z[0] - r, e.time(), dt);
  }
  for (int s = 0; s < 10; ++s) e.step();
  return {e.grains().vz[0] / v, clock.t_out - clock.t_in};
}

}  // namespace

TEST(HertzLaw, NormalForceClosedForm) {
  // F = k d^1.5 - G_n v_n d^0.5, v_n > 0 separating.
  EXPECT_DOUBLE_EQ(contact::normal_force(2e6, 15, 1e-5, 0), 2e6 * std::pow(1e-5, 1.5));
  EXPECT_DOUBLE_EQ(contact::normal_force(2e6, 15, 1e-5, -0.1),
                   2e6 * std::pow(1e-5, 1.5) + 15 * 0.1 * std::sqrt(1e-5));
  // Fast separation: the damping would pull; the force is clamped at zero.
  EXPECT_EQ(contact::normal_force(2e6, 15, 1e-6, 1.0), 0.0);
}

TEST(HertzLaw, FrictionIsCoulombAboveTheRegularisationSpeed) {
  contact::LawParams p{2e6, 15, 0.27, 1e3};
  const double n[3] = {0, 0, 1}, v[3] = {0.5, 0, -0.01};
  double f[3];
  const double fn = contact::contact_force(p, 1e-5, n, v, f);
  EXPECT_NEAR(f[0], -0.27 * fn, 1e-15);  // opposite to slip, magnitude mu F_n
  EXPECT_EQ(f[1], 0.0);
  EXPECT_DOUBLE_EQ(f[2], fn);
  // Below v* = mu F_n / c_max the force is the capped damper -c_max v_s.
  const double slow[3] = {0.1 * 0.27 * fn / 1e3, 0, 0};
  contact::contact_force(p, 1e-5, n, slow, f);
  EXPECT_NEAR(f[0], -1e3 * slow[0], 1e-18);
  EXPECT_LT(std::abs(f[0]), 0.27 * fn);
}

TEST(HertzLaw, ContactTimeClosedFormMatchesUndampedReference) {
  const double m = 0.5 * test::grain_mass(1.5e-3);
  for (double v : {0.01, 0.1, 1.0}) {
    const auto ref = reference_impact(m, 2e6, 0, v);
    EXPECT_NEAR(ref.restitution, 1.0, 1e-6);
    EXPECT_NEAR(ref.duration / contact::hertz_contact_time(m, 2e6, v), 1.0, 1e-4) << v;
  }
}

TEST(HertzLaw, PaperRestitutionAtTenthMetrePerSecond) {
  // Issue #3 / Table 1: two 3.0 mm grains at 0.1 m/s, e ~ 0.87 (paper quotes 0.88).
  const auto ref = reference_impact(0.5 * test::grain_mass(1.5e-3), 2e6, 15, 0.1);
  EXPECT_NEAR(ref.restitution, 0.87, 0.01);
}

namespace sandfish::contact {
void PrintTo(LawKind k, std::ostream* os) {
  *os << (k == LawKind::Paper ? "paper" : "hertz_mindlin");
}
}  // namespace sandfish::contact

// Both laws share the normal force, so head-on impacts (no tangential
// motion) must match the reference under either.
class HeadOnImpact : public ::testing::TestWithParam<std::tuple<bool, double, contact::LawKind>> {};

TEST_P(HeadOnImpact, MatchesReferenceWithinOnePercent) {
  const auto [wall, v, law] = GetParam();
  const double m = wall ? test::grain_mass(1.5e-3) : 0.5 * test::grain_mass(1.5e-3);
  const auto ref = reference_impact(m, 2e6, 15, v);
  // The default dt rule: 50 steps per contact at the fastest impact (1 m/s);
  // slower impacts last longer and so get more steps.
  const double steps =
      50 * contact::hertz_contact_time(m, 2e6, v) / contact::hertz_contact_time(m, 2e6, 1.0);
  const auto sim = wall ? engine_wall_impact(v, steps, law) : engine_pair_impact(v, steps, law);
  std::cout << (wall ? "wall" : "pair") << " v=" << v << " e_ref=" << ref.restitution
            << " e_sim=" << sim.restitution << " t_ref=" << ref.duration
            << " t_sim=" << sim.duration << "\n";
  EXPECT_NEAR(sim.restitution / ref.restitution, 1.0, 0.01)
      << "e_sim " << sim.restitution << " e_ref " << ref.restitution;
  EXPECT_NEAR(sim.duration / ref.duration, 1.0, 0.01)
      << "t_sim " << sim.duration << " t_ref " << ref.duration;
}

INSTANTIATE_TEST_SUITE_P(
    Speeds, HeadOnImpact,
    ::testing::Combine(::testing::Bool(), ::testing::Values(0.01, 0.1, 1.0),
                       ::testing::Values(contact::LawKind::Paper, contact::LawKind::HertzMindlin)),
    [](const auto& info) {
      return std::string(std::get<0>(info.param) ? "wall_" : "pair_") +
             std::to_string(static_cast<int>(std::get<1>(info.param) * 100)) + "cm_s" +
             (std::get<2>(info.param) == contact::LawKind::Paper ? "" : "_mindlin");
    });
