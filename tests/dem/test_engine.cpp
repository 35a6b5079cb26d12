// The DEM engine against closed forms and conservation laws: a sphere
// sliding into rolling, oblique impacts (Chung & Ooi 2011), energy with an
// elastic frictionless law, momentum in a free cloud, forces against a
// brute-force O(N^2) evaluation, and bit-identical results across threads.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <stdexcept>

#include "../support.hpp"
#include "sandfish/dem/bed.hpp"
#include "sandfish/dem/engine.hpp"
#include "sandfish/parallel.hpp"

using namespace sandfish;

namespace {

// A 3.0 mm grain resting on the floor at its equilibrium overlap.
dem::Engine grain_on_floor(double vx, double mu, double dt) {
  dem::EngineParams p;
  p.box = {0.1, 0.02, 0.02};
  p.mu_pw = mu;
  p.dt = dt;
  const double r = 1.5e-3, m = test::grain_mass(r);
  const double d_eq = std::pow(m * 9.81 / p.k, 2.0 / 3.0);
  dem::Grains g;
  g.add(0.01, 0.01, r - d_eq, r);
  g.vx = {vx};
  return dem::Engine(p, g);
}

// An oblique impact on the floor, no gravity: returns the grain after rebound.
dem::Grains oblique_impact(double vn, double vt, double mu,
                           contact::LawKind law = contact::LawKind::Paper) {
  const double r = 1.5e-3, m = test::grain_mass(r);
  dem::EngineParams p;
  p.law = law;
  p.gravity = {0, 0, 0};
  p.box = {0.1, 0.02, 0.02};
  p.mu_pw = mu;
  p.dt = contact::hertz_contact_time(m, p.k, vn) / 200;
  dem::Grains g;
  g.add(0.01, 0.01, r + 2 * vn * p.dt, r);
  g.vx = {vt};
  g.vz = {-vn};
  dem::Engine e(p, g);
  while (e.grains().vz[0] < 0 || e.grains().z[0] < r) e.step();
  return e.grains();
}

// 60 grains of 3.0 mm on a lattice in a 2 cm box, velocities uniform in
// +-0.5 m/s (spins in +-spin/2 rad/s about x and z), dt at `spc` steps per
// 1 m/s contact; forces of the initial state computed.
dem::Engine gas_in_box(dem::EngineParams p, double spc, double spin) {
  p.box = {0.02, 0.02, 0.02};
  p.dt = contact::hertz_contact_time(0.5 * test::grain_mass(1.5e-3), p.k, 1.0) / spc;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  dem::PourSpec spec;
  spec.count = 60;
  spec.spacing = 1.4;
  spec.seed = 3;
  dem::Grains g = dem::pour_lattice(spec, p.box);
  for (std::size_t i = 0; i < g.size(); ++i) {
    g.vx[i] = u(rng), g.vy[i] = u(rng), g.vz[i] = u(rng);
    if (spin > 0) g.wx[i] = spin * u(rng), g.wz[i] = spin * u(rng);
  }
  dem::Engine e(p, g);
  e.compute_forces();
  return e;
}

std::uint64_t state_hash(const dem::Grains& g) {
  // FNV-1a over the bits of positions and velocities, in grain-id order.
  std::vector<std::size_t> order(g.size());
  for (std::size_t i = 0; i < g.size(); ++i) order[g.id[i]] = i;
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&h](double x) {
    std::uint64_t b;
    std::memcpy(&b, &x, 8);
    for (int k = 0; k < 8; ++k) h = (h ^ ((b >> (8 * k)) & 0xff)) * 1099511628211ull;
  };
  for (std::size_t i : order)
    for (double x : {g.x[i], g.y[i], g.z[i], g.vx[i], g.vy[i], g.vz[i], g.wx[i], g.wy[i], g.wz[i]})
      mix(x);
  return h;
}

// 4,000 grains (above the engine's threshold for going parallel) on a
// lattice in a 6 x 4 x 5 cm box, about to pour.
dem::Engine pouring_engine() {
  dem::PourSpec spec;
  spec.count = 4000;
  spec.seed = 11;
  dem::EngineParams p;
  p.box = {0.06, 0.04, 0.05};
  p.dt = 5e-6;
  return dem::Engine(p, dem::pour_lattice(spec, p.box));
}

// A small poured bed, stepped `steps` times on `threads` threads.
std::uint64_t poured_hash(int threads, int steps) {
  sandfish::set_threads(threads);
  dem::Engine e = pouring_engine();
  for (int s = 0; s < steps; ++s) e.step();
  sandfish::set_threads(2);
  return state_hash(e.grains());
}

}  // namespace

TEST(Friction, SlidingSphereDeceleratesAtMuGThenRollsAtFiveSevenths) {
  const double v0 = 0.1, mu = 0.1, g = 9.81, dt = 2e-6;
  dem::Engine e = grain_on_floor(v0, mu, dt);
  const double t_slip = 2 * v0 / (7 * mu * g);  // slip ends: v0 - mu g t = (5/2) mu g t
  double v_a = 0, t_a = 0.2 * t_slip, v_b = 0, t_b = 0.8 * t_slip;
  while (e.time() < 2 * t_slip) {
    e.step();
    if (v_a == 0 && e.time() >= t_a) v_a = e.grains().vx[0], t_a = e.time();
    if (v_b == 0 && e.time() >= t_b) v_b = e.grains().vx[0], t_b = e.time();
  }
  const double decel = (v_a - v_b) / (t_b - t_a);
  EXPECT_NEAR(decel / (mu * g), 1.0, 0.005) << "deceleration " << decel;
  EXPECT_NEAR(e.grains().vx[0] / (5.0 / 7.0 * v0), 1.0, 0.002);
  // Rolling without slip: the contact point (-r z) is at rest, so v_x = w_y r.
  EXPECT_NEAR(e.grains().wy[0] * 1.5e-3 / e.grains().vx[0], 1.0, 0.005);
}

TEST(Friction, RegularisationLimitIsExactCoulomb) {
  // A sphere sliding on the floor: exact Coulomb friction brings the slip
  // speed s = v_x - w_y r linearly to zero at t_slip = 2 v0 / (7 mu g). The
  // regularisation (contact/hertz.hpp) turns friction viscous below
  // v* = mu F_n dt / (kappa m_t), which the slip reaches dt / kappa before
  // t_slip; from there s decays as exp(-kappa t / dt), so at t_slip it is
  // about v* / e. The residual slip is first order in dt and vanishes with it.
  // (The final rolling speed is no test of the law: angular momentum about
  // the contact point fixes it at 5/7 v0 for any friction law.)
  const double v0 = 0.1, mu = 0.1, g = 9.81, r = 1.5e-3, kappa = 0.1;
  const double t_slip = 2 * v0 / (7 * mu * g);
  std::vector<double> slip;
  for (double dt : {8e-6, 4e-6, 2e-6, 1e-6}) {
    dem::Engine e = grain_on_floor(v0, mu, dt);
    while (e.time() < t_slip - 0.5 * dt) e.step();
    const double s = e.grains().vx[0] - e.grains().wy[0] * r;
    const double v_star = mu * g * dt / (kappa * 2.0 / 7.0);  // F_n = m g, m_t = (2/7) m
    std::cout << "dt " << dt << ": slip at t_slip " << s << " m/s, v*/e " << v_star / std::exp(1)
              << "\n";
    // The slip is below v* by then (measured 0.87-1.13 v*/e: the explicit
    // step's decay, 0.9 per step, is not exactly exp(-kappa), and a part of
    // about 1.5e-6 m/s does not depend on dt).
    EXPECT_LT(s, v_star) << dt;
    EXPECT_GT(s, 0.2 * v_star) << dt;
    slip.push_back(s);
  }
  // First order: differences of successive halvings (which cancel the part
  // that does not depend on dt) halve with dt; measured orders 0.91 and 1.09.
  for (size_t k = 2; k < slip.size(); ++k) {
    const double order = std::log2((slip[k - 2] - slip[k - 1]) / (slip[k - 1] - slip[k]));
    std::cout << "order " << order << "\n";
    EXPECT_NEAR(order, 1.0, 0.2) << k;
  }
}

TEST(ObliqueImpact, GrossSlidingFollowsCoulombImpulse) {
  // Chung & Ooi (2011) test 6 regime of sliding throughout the impact:
  // v_t' = v_t - mu (1 + e) v_n and w' r = (5/2) mu (1 + e) v_n. Either law:
  // Hertz-Mindlin's spring is at its Coulomb cap throughout.
  const double vn = 0.2, vt = 1.0, mu = 0.1, r = 1.5e-3;
  for (const auto law : {contact::LawKind::Paper, contact::LawKind::HertzMindlin}) {
    const auto g = oblique_impact(vn, vt, mu, law);
    const double e = g.vz[0] / vn;
    EXPECT_GT(e, 0.8);
    EXPECT_NEAR(g.vx[0], vt - mu * (1 + e) * vn, 1e-3 * vt);
    EXPECT_NEAR(g.wy[0] * r, 2.5 * mu * (1 + e) * vn, 1e-2 * 2.5 * mu * (1 + e) * vn);
  }
}

TEST(ObliqueImpact, SmallAnglesEndRolling) {
  // Below v_t / v_n = (7/2) mu (1 + e) slip stops during the impact: the grain
  // leaves rolling, v_t' = (5/7) v_t and w' r = v_t'.
  const double vn = 0.2, vt = 0.05, mu = 0.27, r = 1.5e-3;
  const auto g = oblique_impact(vn, vt, mu);
  EXPECT_NEAR(g.vx[0] / (5.0 / 7.0 * vt), 1.0, 0.01);
  EXPECT_NEAR(g.wy[0] * r / g.vx[0], 1.0, 0.01);
}

TEST(Conservation, ElasticFrictionlessGasConservesEnergy) {
  // G_n = 0, mu = 0: total energy (kinetic + gravitational + elastic) is a
  // constant of motion. Velocity Verlet keeps the error bounded, O(dt^2).
  dem::EngineParams p;
  p.G_n = 0;
  p.mu_pp = p.mu_pw = 0;
  dem::Engine e = gas_in_box(p, 50, 0);
  auto energy = [&] {
    const auto t = e.thermo();
    return t.kinetic + t.potential + t.elastic;
  };
  const double e0 = energy();
  double worst = 0;
  std::size_t collisions = 0;
  while (e.time() < 0.3) {
    e.step();
    collisions += e.thermo().contacts;
    worst = std::max(worst, std::abs(energy() - e0) / e0);
  }
  std::cout << "largest relative energy error " << worst << " over " << e.steps() << " steps\n";
  EXPECT_GT(collisions, 1000u);  // steps spent in grain-grain contact: many collisions
  // Measured 5.8e-5 at 50 steps per contact; the bound leaves a factor ~3 for other seeds.
  EXPECT_LT(worst, 2e-4) << "largest relative energy error " << worst;
}

TEST(Conservation, FreeCloudConservesMomentumAndAngularMomentum) {
  dem::EngineParams p = test::free_space(2e-6);
  p.mu_pp = 0.3;
  const test::Cloud c = test::converging_cloud();
  const double scale_p = c.scale_p, scale_l = c.scale_l;
  const dem::Grains& g = c.grains;
  dem::Engine e(p, g);
  const auto t0 = e.thermo();
  for (int s = 0; s < 20000; ++s) e.step();
  const auto t1 = e.thermo();
  EXPECT_LT(t1.kinetic, 0.99 * t0.kinetic);  // collisions happened and dissipated
  for (int d = 0; d < 3; ++d) {
    EXPECT_NEAR(t1.momentum[d], t0.momentum[d], 1e-13 * scale_p) << d;
    EXPECT_NEAR(t1.angular_momentum[d], t0.angular_momentum[d], 1e-12 * scale_l) << d;
  }
}

namespace {
// The paper law summed directly over every pair of the engine's grains
// (O(N^2), in the engine's order of grains): the force on each grain, three
// numbers a grain, and the number of touching pairs.
std::vector<double> direct_pair_forces(const dem::Engine& e, const dem::EngineParams& p,
                                       std::size_t& contacts) {
  const auto& s = e.grains();
  const std::size_t n = s.size();
  std::vector<double> f(3 * n, 0.0);
  contact::LawParams law{p.k, p.G_n, p.mu_pp, 0};
  contacts = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const double d[3] = {s.x[i] - s.x[j], s.y[i] - s.y[j], s.z[i] - s.z[j]};
      const double dist = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      const double delta = s.r[i] + s.r[j] - dist;
      if (delta <= 0) continue;
      ++contacts;
      const double nn[3] = {d[0] / dist, d[1] / dist, d[2] / dist};
      const double ai = s.r[i] - delta / 2, aj = s.r[j] - delta / 2;
      const double w[3] = {ai * s.wx[i] + aj * s.wx[j], ai * s.wy[i] + aj * s.wy[j],
                           ai * s.wz[i] + aj * s.wz[j]};
      const double v[3] = {s.vx[i] - s.vx[j] - (w[1] * nn[2] - w[2] * nn[1]),
                           s.vy[i] - s.vy[j] - (w[2] * nn[0] - w[0] * nn[2]),
                           s.vz[i] - s.vz[j] - (w[0] * nn[1] - w[1] * nn[0])};
      const double mi = e.grain_mass(i), mj = e.grain_mass(j);
      law.c_max = p.kappa / p.dt * (2.0 / 7.0) * mi * mj / (mi + mj);
      double fij[3];
      contact::contact_force(law, delta, nn, v, fij);
      for (int k = 0; k < 3; ++k) {
        f[3 * i + k] += fij[k];
        f[3 * j + k] -= fij[k];
      }
    }
  return f;
}
}  // namespace

TEST(Neighbours, ForcesMatchBruteForce) {
  // A compressed random packing: the engine's cell/Verlet/slab forces equal a
  // direct O(N^2) sum of the same contact law over all pairs.
  dem::EngineParams p = test::free_space(2e-6);
  p.skin = 2e-4;
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(0, 1);
  dem::Grains g;
  for (int i = 0; i < 800; ++i) {
    const double r = u(rng) < 0.5 ? 1.5e-3 : 1.7e-3;
    g.add(0.03 * u(rng), 0.02 * u(rng), 0.02 * u(rng), r);
    g.vx.back() = u(rng) - 0.5, g.wz.back() = 100 * (u(rng) - 0.5);
  }
  dem::Engine e(p, g);
  for (int s = 0; s < 50; ++s) e.step();  // let the list age through rebuilds
  ASSERT_GT(e.rebuilds(), 1u);
  e.compute_forces();
  const std::size_t n = e.grains().size();
  std::size_t contacts = 0;
  const std::vector<double> f = direct_pair_forces(e, p, contacts);
  EXPECT_GT(contacts, 100u);
  EXPECT_EQ(e.thermo().contacts, contacts);
  double fmax = 0;
  for (double x : f) fmax = std::max(fmax, std::abs(x));
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_NEAR(e.wrench_on(i).f[0], f[3 * i], 1e-12 * fmax) << i;
    EXPECT_NEAR(e.wrench_on(i).f[1], f[3 * i + 1], 1e-12 * fmax) << i;
    EXPECT_NEAR(e.wrench_on(i).f[2], f[3 * i + 2], 1e-12 * fmax) << i;
  }
}

TEST(Neighbours, PairsAtTheEdgeOfContactAreTheLawsToDecide) {
  // Isolated pairs whose centres lie (r_i + r_j)(1 + eps) apart, eps from
  // -1e-6 to 1e-6: those a relative 1e-10 or 1e-13 inside contact lie within
  // the margin of the kernel's cut before the law (pair_kernel.cpp,
  // keep_close) and must still count, those as far outside must not. The
  // count and each grain's force equal the law applied pair by pair.
  dem::EngineParams p = test::free_space(2e-6);
  p.skin = 2e-4;
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(0, 1);
  const double eps[6] = {-1e-6, -1e-10, -1e-13, 1e-13, 1e-10, 1e-6};
  dem::Grains g;
  std::size_t planned = 0;
  for (int k = 0; k < 60; ++k) {
    const double ra = u(rng) < 0.5 ? 1.5e-3 : 1.7e-3, rb = u(rng) < 0.5 ? 1.5e-3 : 1.7e-3;
    const double e = eps[k % 6];
    planned += e < 0;
    const double dist = (ra + rb) * (1 + e);
    const double cz = 2 * u(rng) - 1, ph = 2 * M_PI * u(rng), sz = std::sqrt(1 - cz * cz);
    const double n[3] = {sz * std::cos(ph), sz * std::sin(ph), cz};
    const double c[3] = {0.01 + 0.01 * (k % 10), 0.01 + 0.01 * (k / 10), 0.02};
    g.add(c[0] + 0.5 * dist * n[0], c[1] + 0.5 * dist * n[1], c[2] + 0.5 * dist * n[2], ra);
    g.add(c[0] - 0.5 * dist * n[0], c[1] - 0.5 * dist * n[1], c[2] - 0.5 * dist * n[2], rb);
    for (std::size_t i = g.size() - 2; i < g.size(); ++i) {
      g.vx[i] = u(rng) - 0.5, g.vy[i] = u(rng) - 0.5, g.vz[i] = u(rng) - 0.5;
      g.wx[i] = 100 * (u(rng) - 0.5), g.wy[i] = 100 * (u(rng) - 0.5);
      g.wz[i] = 100 * (u(rng) - 0.5);
    }
  }
  dem::Engine e(p, g);
  e.compute_forces();
  std::size_t contacts = 0;
  const std::vector<double> f = direct_pair_forces(e, p, contacts);
  double fmax = 0;
  for (double x : f) fmax = std::max(fmax, std::abs(x));
  ASSERT_EQ(contacts, planned);  // the placement's rounding decides no pair
  EXPECT_EQ(e.thermo().contacts, planned);
  ASSERT_GT(fmax, 0);
  for (std::size_t i = 0; i < e.grains().size(); ++i)
    for (int k = 0; k < 3; ++k) {
      // The pairs a relative 1e-13 inside push, by about 1e-17 N: not zero.
      EXPECT_EQ(e.wrench_on(i).f[k] == 0, f[3 * i + k] == 0) << i << " " << k;
      EXPECT_NEAR(e.wrench_on(i).f[k], f[3 * i + k], 1e-12 * fmax) << i << " " << k;
    }
}

TEST(Walls, ForcesAndTorquesMatchADirectSum) {
  // Grains on a grid that fills a box, apart from one another, the outer
  // layers pushed into the walls by up to 50 um or held clear of them by up
  // to 50 um (within the skin): faces, edges and corners, moving and
  // spinning. The engine's wall forces and torques (a block of grains at a
  // time, walls.cpp's walls_of) equal the law applied wall by wall here.
  dem::EngineParams p = test::free_space(2e-6);
  p.walls = true;
  p.skin = 2e-4;
  const double s = 3.6e-3, r_max = 1.7e-3;
  const int K[3] = {7, 5, 6};
  p.box = {2 * r_max + (K[0] - 1) * s, 2 * r_max + (K[1] - 1) * s, 1.0};
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  dem::Grains g;
  for (int a = 0; a < K[0]; ++a)
    for (int b = 0; b < K[1]; ++b)
      for (int c = 0; c < K[2]; ++c) {
        const double r = u(rng) < 0.5 ? 1.5e-3 : r_max;
        auto d = [&] { return 5e-5 * (2 * u(rng) - 1); };  // > 0: into the wall
        double x = r_max + a * s, y = r_max + b * s, z = r_max + c * s;
        if (a == 0) x = r - d();
        if (a == K[0] - 1) x = p.box[0] - r + d();
        if (b == 0) y = r - d();
        if (b == K[1] - 1) y = p.box[1] - r + d();
        if (c == 0) z = r - d();
        g.add(x, y, z, r);
        g.vx.back() = 0.2 * (u(rng) - 0.5), g.vy.back() = 0.2 * (u(rng) - 0.5);
        g.vz.back() = 0.2 * (u(rng) - 0.5);
        g.wx.back() = 100 * (u(rng) - 0.5), g.wy.back() = 100 * (u(rng) - 0.5);
        g.wz.back() = 100 * (u(rng) - 0.5);
      }
  dem::Engine e(p, g);
  e.compute_forces();
  const auto& G = e.grains();
  const double kc = p.kappa / p.dt * (2.0 / 7.0);
  std::size_t contacts = 0, edges = 0;
  double elastic = 0, fmax = 0;
  std::vector<std::array<double, 6>> want(G.size());
  for (std::size_t i = 0; i < G.size(); ++i) {
    const double r = G.r[i], m = e.grain_mass(i);
    const double gap[5] = {G.z[i], G.x[i], p.box[0] - G.x[i], G.y[i], p.box[1] - G.y[i]};
    const double nrm[5][3] = {{0, 0, 1}, {1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}};
    const double w[3] = {G.wx[i], G.wy[i], G.wz[i]};
    int touching = 0;
    for (int k = 0; k < 5; ++k) {
      const double delta = r - gap[k];
      if (delta <= 0) continue;
      const double* n = nrm[k];
      const double a = r - delta;
      // The contact point's velocity v + w x (-a n).
      const double v[3] = {G.vx[i] - a * (w[1] * n[2] - w[2] * n[1]),
                           G.vy[i] - a * (w[2] * n[0] - w[0] * n[2]),
                           G.vz[i] - a * (w[0] * n[1] - w[1] * n[0])};
      contact::LawParams law{p.k, p.G_n, p.mu_pw, kc * m};
      double f[3];
      contact::contact_force(law, delta, n, v, f);
      for (int d = 0; d < 3; ++d) want[i][d] += f[d];
      want[i][3] -= a * (n[1] * f[2] - n[2] * f[1]);
      want[i][4] -= a * (n[2] * f[0] - n[0] * f[2]);
      want[i][5] -= a * (n[0] * f[1] - n[1] * f[0]);
      elastic += 0.4 * p.k * std::pow(delta, 2.5);
      ++contacts, ++touching;
    }
    edges += touching >= 2;
    for (int d = 0; d < 3; ++d) fmax = std::max(fmax, std::abs(want[i][d]));
  }
  ASSERT_EQ(e.thermo().contacts, 0u);  // no grain touches another
  EXPECT_GT(contacts, 50u);
  EXPECT_GT(edges, 5u);  // grains on two or three walls
  EXPECT_EQ(e.thermo().wall_contacts, contacts);
  EXPECT_NEAR(e.thermo().elastic, elastic, 1e-12 * elastic);
  for (std::size_t i = 0; i < G.size(); ++i)
    for (int d = 0; d < 3; ++d) {
      EXPECT_NEAR(e.wrench_on(i).f[d], want[i][d], 1e-12 * fmax) << i << " " << d;
      EXPECT_NEAR(e.wrench_on(i).t[d], want[i][3 + d], 1e-12 * fmax * r_max) << i << " " << d;
    }
}

TEST(Determinism, BitIdenticalRunToRunAndAcrossThreadCounts) {
  const auto a = poured_hash(1, 1500);
  EXPECT_EQ(a, poured_hash(1, 1500));
  EXPECT_EQ(a, poured_hash(2, 1500));
  // Three threads on two cores: three runs of slabs, whose boundaries the
  // threads cross in another order.
  EXPECT_EQ(a, poured_hash(3, 1500));
}

// The energy diagnostics too: the elastic energy and the dissipation of the
// grain-wall contacts are summed in list order, not by a thread reduction
// (they once differed between 1 and 2 threads at 4e-16 relative).
TEST(Determinism, EnergyAccountIsBitIdenticalAcrossThreadCounts) {
  auto account = [](int threads) {
    sandfish::set_threads(threads);
    // One layer of 5,000 grains on a 25 cm floor: every grain near a wall,
    // above the count at which the wall loop goes parallel.
    dem::PourSpec spec;
    spec.count = 5000;
    spec.seed = 4;
    dem::EngineParams p;
    p.box = {0.25, 0.25, 0.02};
    p.dt = 5e-6;
    dem::Engine e(p, dem::pour_lattice(spec, p.box));
    for (int s = 0; s < 1500; ++s) e.step();
    sandfish::set_threads(2);
    const dem::Ledger l = e.ledger();
    return std::array<double, 3>{l.elastic, l.dissipated, e.thermo().elastic};
  };
  const auto one = account(1), two = account(2);
  EXPECT_GT(one[1], 0);  // the pour's grains have hit the floor and each other
  for (int k = 0; k < 3; ++k) EXPECT_EQ(std::memcmp(&one[k], &two[k], sizeof(double)), 0) << k;
}

// With an active region the neighbour list is built by the threads sharing
// the grains near the region, and the energy the region's changes move in or
// out of the account is summed over fixed blocks of grains: the trajectory
// and that exchange are the same bits on 1 and 2 threads. The region covers
// more grains than the count at which those loops go parallel.
TEST(Determinism, ActiveRegionIsBitIdenticalAcrossThreadCounts) {
  struct Result {
    std::uint64_t hash;
    double exchanged;
    std::uint64_t rebuilds;
    std::size_t active;
  };
  auto run = [](int threads) {
    sandfish::set_threads(threads);
    dem::Engine e = pouring_engine();
    for (int s = 0; s < 3000; ++s) {
      const double x0 = 0.005 + 2.0 * s / 3000 * 0.01;
      e.set_active_region(dem::Region{{x0, -1, -1}, {x0 + 0.035, 1, 1}});
      e.step();
    }
    sandfish::set_threads(2);
    return Result{state_hash(e.grains()), e.ledger().exchanged, e.rebuilds(), e.active_count()};
  };
  const Result one = run(1), two = run(2);
  EXPECT_GT(one.rebuilds, 3u);  // the list was rebuilt as the region slid
  EXPECT_GT(one.active, 2000u);
  EXPECT_NE(one.exchanged, 0.0);
  EXPECT_EQ(one.hash, two.hash);
  EXPECT_EQ(one.rebuilds, two.rebuilds);
  EXPECT_EQ(std::memcmp(&one.exchanged, &two.exchanged, sizeof(double)), 0);
}

// finish_step() defers its half-kick to the next begin_step()'s sweep; a
// read of the grains applies it at once. Reading every step (the kick in its
// own pass each time) and never reading must give the same bits, through the
// pour's rebuilds.
TEST(Determinism, DeferredHalfKickIsInvisible) {
  const auto reference = poured_hash(2, 1500);
  dem::Engine e = pouring_engine();
  double kinetic = 0;
  for (int s = 0; s < 1500; ++s) {
    e.step();
    kinetic += e.thermo().kinetic;  // reads the velocities of time()
  }
  EXPECT_GT(kinetic, 0);
  EXPECT_EQ(state_hash(e.grains()), reference);
}

namespace {

// 4,096 grains on a cubic lattice 2 % closer than their diameter, with random
// velocities: every grain in contact from the first step, then spreading
// (rebuilds) and falling.
dem::Engine squeezed_engine(contact::LawKind law = contact::LawKind::Paper) {
  const double r = 1.5e-3, a = 0.98 * 2 * r;
  dem::EngineParams p;
  p.law = law;
  p.box = {0.06, 0.06, 0.06};
  p.dt = 2e-6;
  dem::Grains g;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  for (int i = 0; i < 16; ++i)
    for (int j = 0; j < 16; ++j)
      for (int k = 0; k < 16; ++k) {
        g.add(0.005 + i * a, 0.005 + j * a, r + k * a, r);
        g.vx.back() = u(rng), g.vy.back() = u(rng), g.vz.back() = u(rng);
      }
  return dem::Engine(p, g);
}

// The squeezed lattice stepped n times on `threads` threads, with
// compute_forces() (runs == nullptr) or with a task alongside that counts
// its runs.
std::uint64_t squeezed_hash(int threads, int n, int* runs) {
  sandfish::set_threads(threads);
  dem::Engine e = squeezed_engine();
  double work = 0;
  for (int s = 0; s < n; ++s) {
    e.begin_step();
    if (!runs) {
      e.compute_forces();
    } else {
      e.compute_forces([&] {
        ++*runs;
        for (int k = 1; k <= 20000; ++k) work += 1.0 / k;  // long enough to overlap
      });
    }
    e.finish_step();
  }
  EXPECT_GT(e.thermo().contacts, 1000u);
  EXPECT_GE(work, 0);
  sandfish::set_threads(2);
  return state_hash(e.grains());
}

}  // namespace

// compute_forces(alongside), the pass the swim overlaps with the multibody:
// the task runs once per pass on one of the team's threads while the others
// take the grain pairs, and the grains come out bit for bit as with the plain
// pass, at 1 and 2 threads. A task that throws has its exception rethrown
// after the pass, with the pass's forces all computed.
TEST(Determinism, ForcePassWithATaskAlongsideIsBitIdentical) {
  const auto reference = squeezed_hash(2, 400, nullptr);
  for (int threads : {1, 2, 3}) {
    int runs = 0;
    EXPECT_EQ(squeezed_hash(threads, 400, &runs), reference) << threads << " threads";
    EXPECT_EQ(runs, 400) << threads;
  }
  for (int threads : {1, 2}) {
    sandfish::set_threads(threads);
    dem::Engine f = squeezed_engine(), h = squeezed_engine();
    f.begin_step();
    h.begin_step();
    EXPECT_THROW(f.compute_forces([] { throw std::runtime_error("from the task"); }),
                 std::runtime_error);
    h.compute_forces();
    sandfish::set_threads(2);
    for (std::uint32_t i = 0; i < h.grains().size(); ++i)
      ASSERT_EQ(std::memcmp(&f.wrench_on(i), &h.wrench_on(i), 6 * sizeof(double)), 0)
          << "grain " << i << ", " << threads << " threads";  // f and t; not the padding
    EXPECT_GT(h.thermo().contacts, 1000u);
  }
}

// A force pass that also does the next step's sweep, slab by slab
// (Engine::presweep_next(), which the run loop asks for on the steps after
// which nothing reads the grains), moves every grain to the same bits as the
// plain steps, with floor contacts, rebuilds and either law (the history of
// Hertz-Mindlin too), on 1 to 3 threads; and the energy account is the same
// bits. Reading the grains between such a pass and the next step is refused.
TEST(Determinism, ForcePassThatSweepsIsBitIdentical) {
  struct Result {
    std::uint64_t hash;
    double dissipated, elastic, kinetic;
    std::uint64_t rebuilds;
  };
  auto run = [](contact::LawKind law, int threads, bool sweep) {
    sandfish::set_threads(threads);
    dem::Engine e = squeezed_engine(law);
    double kinetic = 0;
    for (int s = 1; s <= 600; ++s) {
      const bool read = s % 50 == 0;  // as the loop's observations
      if (sweep && !read) e.presweep_next();
      e.step();
      EXPECT_EQ(e.preswept(), sweep && !read) << s;
      if (read) kinetic += e.thermo().kinetic;
    }
    sandfish::set_threads(2);
    const dem::Ledger l = e.ledger();
    return Result{state_hash(e.grains()), l.dissipated, l.elastic, kinetic, e.rebuilds()};
  };
  for (const auto law : {contact::LawKind::Paper, contact::LawKind::HertzMindlin}) {
    const Result plain = run(law, 1, false);
    EXPECT_GT(plain.rebuilds, 2u);
    EXPECT_GT(plain.dissipated, 0);
    for (int threads : {1, 2, 3}) {
      const Result swept = run(law, threads, true);
      EXPECT_EQ(swept.hash, plain.hash) << threads << " threads";
      EXPECT_EQ(swept.rebuilds, plain.rebuilds);
      for (const auto& [a, b] : {std::pair{swept.dissipated, plain.dissipated},
                                 {swept.elastic, plain.elastic},
                                 {swept.kinetic, plain.kinetic}})
        EXPECT_EQ(std::memcmp(&a, &b, sizeof(double)), 0) << threads << " threads";
    }
  }
  dem::Engine e = squeezed_engine();
  e.step();
  e.presweep_next();
  e.step();
  EXPECT_THROW(e.grains(), std::logic_error);
  EXPECT_THROW(e.thermo(), std::logic_error);
  EXPECT_THROW(e.compute_forces(), std::logic_error);
  e.step();  // the next step's pass, plain: readable again
  EXPECT_GT(e.thermo().contacts, 1000u);
}

// begin_step() leaves its sweep to the force pass, which sweeps each slab
// just before the pairs that read it, and does the pass again after a
// rebuild when the drift calls for one. That moves every grain to the same
// bits as begin_step()'s own sweep (which runs when something reads the
// grains in between), with and without an active region and a task
// alongside (run once a step, also in a step that rebuilds), for either law,
// on 1 to 3 threads; the rebuilds and the energy account are the same too.
TEST(Determinism, SweepInTheForcePassIsBitIdentical) {
  struct Result {
    std::uint64_t hash;
    double dissipated, exchanged;
    std::uint64_t rebuilds;
  };
  auto run = [](contact::LawKind law, int threads, bool region, bool task, bool read) {
    sandfish::set_threads(threads);
    dem::Engine e = squeezed_engine(law);
    if (region) e.set_active_region(dem::Region{{-1, -1, -1}, {0.03, 1, 1}});
    int runs = 0;
    for (int s = 1; s <= 600; ++s) {
      e.begin_step();
      if (read) EXPECT_GT(e.grains().size(), 0u);  // begin_step()'s own sweep, now
      if (task)
        e.compute_forces([&] { ++runs; });
      else
        e.compute_forces();
      e.finish_step();
    }
    EXPECT_EQ(runs, task ? 600 : 0);
    sandfish::set_threads(2);
    const dem::Ledger l = e.ledger();
    return Result{state_hash(e.grains()), l.dissipated, l.exchanged, e.rebuilds()};
  };
  for (const auto law : {contact::LawKind::Paper, contact::LawKind::HertzMindlin})
    for (const bool region : {false, true}) {
      const Result own = run(law, 1, region, false, true);
      EXPECT_GT(own.rebuilds, 2u);
      EXPECT_GT(own.dissipated, 0);
      for (int threads : {1, 2, 3})
        for (const bool task : {false, true}) {
          const Result in = run(law, threads, region, task, false);
          EXPECT_EQ(in.hash, own.hash) << threads << " threads, region " << region;
          EXPECT_EQ(in.rebuilds, own.rebuilds);
          EXPECT_EQ(std::memcmp(&in.dissipated, &own.dissipated, sizeof(double)), 0);
          EXPECT_EQ(std::memcmp(&in.exchanged, &own.exchanged, sizeof(double)), 0);
        }
    }
}

// An active region that holds every grain changes nothing, bit for bit, while
// grains pour (many rebuilds, every code path of the region).
TEST(ActiveRegion, CoveringEveryGrainIsBitIdentical) {
  const auto reference = poured_hash(2, 1500);
  dem::Engine e = pouring_engine();
  e.set_active_region(dem::Region{{-1, -1, -1}, {1, 1, 1}});
  for (int s = 0; s < 1500; ++s) e.step();
  EXPECT_EQ(e.active_count(), e.grains().size());
  EXPECT_EQ(state_hash(e.grains()), reference);
}

// Frozen grains do not move; active ones do, and feel the frozen ones as
// immovable spheres: a grain resting on a frozen grain settles at the Hertz
// equilibrium overlap k d^{3/2} = m g (closed form).
TEST(ActiveRegion, FrozenGrainsHoldStillAndCarryActiveOnes) {
  dem::EngineParams p;
  p.walls = false;
  p.dt = 2e-6;
  const double r = 1.5e-3, m = test::grain_mass(r);
  dem::Grains g;
  g.add(0.0, 0.0, 0.0, r);           // frozen support
  g.add(0.0, 0.0, 2 * r + 1e-4, r);  // active, dropped from 0.1 mm
  dem::Engine e(p, g);
  e.set_active_region(dem::Region{{-0.01, -0.01, r}, {0.01, 0.01, 0.01}});
  for (int s = 0; s < 100000; ++s) e.step();  // 0.2 s: the bounce has died out
  EXPECT_EQ(e.active_count(), 1u);
  const auto& q = e.grains();
  const std::size_t lo = q.id[0] == 0 ? 0 : 1, hi = 1 - lo;
  EXPECT_EQ(q.z[lo], 0.0);
  EXPECT_EQ(q.vz[lo], 0.0);
  const double d_eq = std::pow(m * 9.81 / p.k, 2.0 / 3.0);
  const double d = 2 * r - (q.z[hi] - q.z[lo]);
  std::printf("overlap on a frozen grain %.6e m, closed form %.6e m\n", d, d_eq);
  EXPECT_NEAR(d / d_eq, 1.0, 1e-3);
}

// A region over part of a poured bed: grains outside keep their positions
// exactly and have zero velocity; the step lists only pairs with an active grain.
TEST(ActiveRegion, GrainsOutsideAreFrozen) {
  dem::Engine e = pouring_engine();
  for (int s = 0; s < 500; ++s) e.step();
  e.set_active_region(dem::Region{{0.0, 0.0, 0.0}, {0.03, 0.04, 1.0}});
  e.invalidate();
  e.step();
  std::vector<std::array<double, 3>> frozen(e.grains().size(), {0, 0, -1});
  std::size_t nfrozen = 0;
  for (std::size_t i = 0; i < e.grains().size(); ++i)
    if (e.grains().x[i] > 0.03) {
      frozen[e.grains().id[i]] = {e.grains().x[i], e.grains().y[i], e.grains().z[i]};
      ++nfrozen;
    }
  const std::size_t active = e.active_count();
  EXPECT_GT(nfrozen, 1000u);
  EXPECT_EQ(active + nfrozen, e.grains().size());
  for (int s = 0; s < 1000; ++s) e.step();
  // Grains that stayed frozen throughout kept their place; none outside moves.
  const auto& g = e.grains();
  std::size_t kept = 0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const auto& f = frozen[g.id[i]];
    if (f[2] < 0 || g.x[i] <= 0.03) continue;
    EXPECT_EQ(g.x[i], f[0]);
    EXPECT_EQ(g.z[i], f[2]);
    EXPECT_EQ(g.vz[i], 0.0);
    ++kept;
  }
  EXPECT_GT(kept, 1000u);
}

// The energy account (dem::Ledger): input work = change of kinetic +
// potential + elastic energy + dissipation - active-region exchange.
namespace {

// Relative misfit of the account between two ledger states, no input work.
double ledger_residual(const dem::Ledger& a, const dem::Ledger& b) {
  const double dE = b.energy() - a.energy(), D = b.dissipated - a.dissipated;
  const double X = b.exchanged - a.exchanged;
  return (b.input_work - a.input_work - dE - D + X) / std::max(std::abs(D), std::abs(dE));
}

// A damped, frictional cloud of 60 grains bouncing in a 2 cm box for 0.1 s at
// `spc` steps per 1 m/s contact; returns the ledger residual.
double cloud_residual(double spc, double* dissipated = nullptr) {
  dem::EngineParams p;
  p.mu_pp = p.mu_pw = 0.3;
  dem::Engine e = gas_in_box(p, spc, 200);
  const dem::Ledger a = e.ledger();
  while (e.time() < 0.1) e.step();
  const dem::Ledger b = e.ledger();
  if (dissipated) *dissipated = (b.dissipated - a.dissipated) / a.energy();
  return ledger_residual(a, b);
}

}  // namespace

// Head-on impact of two 3.0 mm grains at 0.1 m/s: the dissipation the
// account integrates equals the kinetic energy an independent RK4
// integration of the contact law loses, (1 - e^2) m* v^2 / 2.
TEST(EnergyLedger, HeadOnImpactDissipatesWhatTheReferenceLoses) {
  const double r = 1.5e-3, m = test::grain_mass(r), v = 0.1;
  dem::EngineParams p = test::free_space(contact::hertz_contact_time(0.5 * m, 2e6, v) / 200);
  dem::Grains g;
  g.add(0.0, 0.0, 0.0, r);
  g.add(2 * r + 1e-7, 0.0, 0.0, r);
  g.vx = {0.5 * v, -0.5 * v};
  dem::Engine e(p, g);
  const test::Impact ref = test::reference_impact(0.5 * m, p.k, p.G_n, v);
  const double lost = (1 - ref.restitution * ref.restitution) * 0.25 * m * v * v;
  while (e.time() < 3 * ref.duration) e.step();
  const dem::Ledger l = e.ledger();
  std::printf("dissipated %.6e J, reference loses %.6e J\n", l.dissipated, lost);
  EXPECT_NEAR(l.dissipated / lost, 1.0, 0.01);
}

// A frictional, damped, spinning cloud: the account closes to a residual
// that is first order in dt (the force pass sees the half-step velocity, and
// the regularised friction's stick phase spans a fixed number of steps).
// Measured: 2.0, 1.2, 0.67, 0.35, 0.18 % at 25, 50, 100, 200, 400 steps per
// contact (observed order 0.72, 0.84, 0.94, 0.93: it tends to 1).
TEST(EnergyLedger, FrictionalCloudClosesAtFirstOrderInDt) {
  double share = 0;
  const double r100 = cloud_residual(100, &share), r200 = cloud_residual(200);
  std::printf("residual %.3e at 100 and %.3e at 200 steps per contact; dissipated %.2f of E0\n",
              r100, r200, share);
  EXPECT_GT(share, 0.05);  // collisions dissipated a good part of the energy
  EXPECT_LT(std::abs(r100), 0.01);
  const double order = std::log2(r100 / r200);
  EXPECT_GT(order, 0.8);
  EXPECT_LT(order, 1.2);
}

// At one rebuild, at the same positions, the exchange is exactly the energy
// the new flags move: the change of kinetic + potential + elastic energy
// between the force passes just before and just after it. Three rebuilds of
// a pouring cloud: freezing all but a band of it (its kinetic energy and the
// contacts among frozen grains go), moving the band (grains frozen both
// times, beside grains that change, own some of the pairs that come and
// go), and thawing everything (the contacts come back, the grains at rest).
// The exchange is summed over the changing grains and their pairs only, the
// energies over every grain and contact (engine.cpp, pair_kernel.cpp).
TEST(EnergyLedger, ExchangeAtARebuildIsTheEnergyTheNewFlagsMove) {
  dem::Engine e = pouring_engine();
  for (int s = 0; s < 12000; ++s) e.step();  // falling onto the floor and each other
  ASSERT_GT(e.thermo().contacts, 500u);
  std::vector<std::uint32_t> none;
  auto rebuild_here = [&](const std::optional<dem::Region>& r) {
    const dem::Ledger a = e.ledger();
    const std::uint64_t builds = e.rebuilds();
    // A change of the region's presence marks the list out of date; a
    // region replaced through none rebuilds with the old one's flags.
    e.set_active_region(std::nullopt);
    e.set_active_region(r);
    e.grains_in_box({0, 0, 0}, {0, 0, 0}, none);  // rebuilds at these positions
    EXPECT_EQ(e.rebuilds(), builds + 1);
    e.compute_forces();
    const dem::Ledger b = e.ledger();
    const double X = b.exchanged - a.exchanged, dE = b.energy() - a.energy();
    // The potential energy cancels between the two sums but for their
    // rounding, about 1e-16 of its size for each grain.
    const double tol = 4000 * 1e-16 * (std::abs(a.potential) + a.kinetic + a.elastic);
    std::printf("exchange %.6e J, energy change %.6e J (tolerance %.1e)\n", X, dE, tol);
    EXPECT_NEAR(X, dE, tol);
    return X;
  };
  EXPECT_LT(rebuild_here(dem::Region{{0.02, -1, -1}, {0.04, 1, 1}}), 0);
  EXPECT_NE(rebuild_here(dem::Region{{0.03, -1, -1}, {0.05, 1, 1}}), 0);
  EXPECT_GT(rebuild_here(std::nullopt), 0);
}

// An active region sliding over a pouring bed: grains it leaves behind are
// frozen (their kinetic energy and the elastic energy of contacts among
// frozen grains leave the account) and grains it reaches are thawed; with
// that exchange counted the account still closes.
TEST(EnergyLedger, ActiveRegionExchangeKeepsTheAccountClosed) {
  dem::Engine e = pouring_engine();
  for (int s = 0; s < 6000; ++s) e.step();  // falling onto the floor and each other
  const dem::Ledger a = e.ledger();
  for (int s = 0; s < 6000; ++s) {
    const double x0 = 0.01 + 2.0 * s / 6000 * 0.01;
    e.set_active_region(dem::Region{{x0, -1, -1}, {x0 + 0.025, 1, 1}});
    e.step();
  }
  const dem::Ledger b = e.ledger();
  const double res = ledger_residual(a, b), X = b.exchanged - a.exchanged;
  std::printf("exchanged %.3e J, dissipated %.3e J, energy change %.3e J, residual %.2e\n", X,
              b.dissipated - a.dissipated, b.energy() - a.energy(), res);
  EXPECT_LT(X, 0);  // freezing removes energy
  const double scale =
      std::max(std::abs(b.dissipated - a.dissipated), std::abs(b.energy() - a.energy()));
  EXPECT_GT(std::abs(X), 0.05 * scale);  // a term the account would miss
  EXPECT_LT(std::abs(res), 5e-3);
}
