// The body-grain contact layer: the broad phase finds exactly the grains a
// brute-force scan finds; a grain pressed on a segment face feels the Hertz
// force, equal and opposite on the segment, with torques that conserve
// angular momentum; friction is mu_bp F_n; a grain dropped on a resting
// segment rebounds like the reference head-on impact; and the layer's
// threads change no bit of its results.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>
#include <random>

#include "../support.hpp"
#include "sandfish/body/mesh.hpp"
#include "sandfish/contact/body_layer.hpp"
#include "sandfish/dem/bed.hpp"
#include "sandfish/parallel.hpp"

using namespace sandfish;
using contact::V3;

namespace {
body::SegmentedBody uniform() {
  return body::segment_body(
      body::load_mesh(std::string(SANDFISH_SOURCE_DIR) + "/assets/uniform_body.obj", 1e-3, 0.01, 1),
      60, 0.014);
}

// All 60 segments of a straight body rotated by `yaw` about z, far away
// except segment 30, which sits at `at`.
std::vector<contact::SegmentPose> poses_with(const contact::SegmentPose& s30) {
  std::vector<contact::SegmentPose> p(60);
  for (int k = 0; k < 60; ++k) p[k].pos = {10.0 + k, 10, 10};
  p[30] = s30;
  return p;
}
}  // namespace

TEST(BodyLayer, BroadPhaseMatchesBruteForce) {
  dem::EngineParams prm = test::free_space(2e-6);
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(0, 1);
  dem::PourSpec spec;  // a loose jittered lattice, moving: the list ages through rebuilds
  spec.count = 3000;
  dem::Grains g = dem::pour_lattice(spec, {0.05, 0.03, 0.03});
  for (size_t i = 0; i < g.size(); ++i)
    g.vx[i] = 0.5 * (u(rng) - 0.5), g.vz[i] = 0.5 * (u(rng) - 0.5);
  dem::Engine e(prm, g);
  for (int s = 0; s < 400; ++s) e.step();
  EXPECT_GT(e.rebuilds(), 1u);
  std::vector<std::uint32_t> got;
  for (int trial = 0; trial < 20; ++trial) {
    const std::array<double, 3> lo{0.05 * u(rng), 0.03 * u(rng), 0.04 * u(rng)};
    const std::array<double, 3> hi{lo[0] + 0.01, lo[1] + 0.008, lo[2] + 0.005};
    e.grains_in_box(lo, hi, got);
    std::sort(got.begin(), got.end());
    std::vector<std::uint32_t> want;
    const auto& s = e.grains();
    for (std::uint32_t i = 0; i < s.size(); ++i)
      if (s.x[i] >= lo[0] && s.x[i] <= hi[0] && s.y[i] >= lo[1] && s.y[i] <= hi[1] &&
          s.z[i] >= lo[2] && s.z[i] <= hi[2])
        want.push_back(i);
    EXPECT_EQ(got, want) << trial;
  }
}

TEST(BodyLayer, HertzForceEqualAndOppositeWithTorqueBalance) {
  const auto b = uniform();
  // Segment 30 at (0.05, 0.05, 0.05), turned by 30 degrees about z.
  const double yaw = std::numbers::pi / 6;
  contact::SegmentPose sp;
  sp.pos = {0.05, 0.05, 0.05};
  sp.R = {V3{std::cos(yaw), std::sin(yaw), 0}, V3{-std::sin(yaw), std::cos(yaw), 0}, V3{0, 0, 1}};
  const auto poses = poses_with(sp);
  // A grain beside the segment's +y face, 0.2 mm off its centre along x, overlapping 10 um.
  const double r = 1.5e-3, delta = 1e-5;
  const V3 local{0.0002, 0.008 + r - delta, 0.001};
  dem::Grains g;
  g.add(sp.pos[0] + local[0] * sp.R[0][0] + local[1] * sp.R[1][0],
        sp.pos[1] + local[0] * sp.R[0][1] + local[1] * sp.R[1][1], sp.pos[2] + local[2], r);
  dem::Engine e(test::free_space(2e-6), g);
  contact::BodyContactLayer layer(b, e.params().material(0.27));
  e.compute_forces();
  std::vector<contact::SegmentLoad> loads;
  const auto st = layer.apply(e, poses, loads);
  ASSERT_EQ(st.contacts, 1);
  const double fn = 2e6 * std::pow(delta, 1.5);
  const auto& W = e.wrench_on(0);
  EXPECT_NEAR(W.f[0], fn * sp.R[1][0], 1e-12 * fn);
  EXPECT_NEAR(W.f[1], fn * sp.R[1][1], 1e-12 * fn);
  EXPECT_NEAR(W.f[2], 0, 1e-12 * fn);
  for (int d = 0; d < 3; ++d) EXPECT_NEAR(loads[30].force[d], -W.f[d], 1e-15);
  EXPECT_EQ(loads[30].contacts, 1);
  EXPECT_NEAR(loads[30].by_face[static_cast<int>(contact::FaceKind::Side)][1], loads[30].force[1],
              1e-15);
  // Angular momentum: sum of torques about the origin vanishes.
  const auto& s = e.grains();
  const V3 xg{s.x[0], s.y[0], s.z[0]};
  const V3 Fg{W.f[0], W.f[1], W.f[2]};
  auto cross = [](const V3& a, const V3& c) {
    return V3{a[1] * c[2] - a[2] * c[1], a[2] * c[0] - a[0] * c[2], a[0] * c[1] - a[1] * c[0]};
  };
  const V3 a1 = cross(xg, Fg), a2 = cross(sp.pos, loads[30].force);
  for (int d = 0; d < 3; ++d) EXPECT_NEAR(a1[d] + W.t[d] + a2[d] + loads[30].torque[d], 0, 1e-15);
}

TEST(BodyLayer, SlidingGrainFeelsBodyFriction) {
  const auto b = uniform();
  contact::SegmentPose sp;
  sp.pos = {0.05, 0.05, 0.05};
  const auto poses = poses_with(sp);
  const double r = 1.5e-3, delta = 1e-5;
  dem::Grains g;
  g.add(0.05, 0.05, 0.05 + 0.008 + r - delta, r);  // on the top face
  g.vy = {0.1};                                    // sliding across it
  dem::Engine e(test::free_space(2e-6), g);
  contact::BodyContactLayer layer(b, e.params().material(0.27));
  e.compute_forces();
  std::vector<contact::SegmentLoad> loads;
  layer.apply(e, poses, loads);
  const double fn = 2e6 * std::pow(delta, 1.5);
  EXPECT_NEAR(e.wrench_on(0).f[2], fn, 1e-12 * fn);
  EXPECT_NEAR(e.wrench_on(0).f[1], -0.27 * fn, 1e-12 * fn);
  EXPECT_NEAR(loads[30].by_face[static_cast<int>(contact::FaceKind::TopBottom)][1], 0.27 * fn,
              1e-12 * fn);
}

TEST(BodyLayer, GrainDroppedOnRestingSegmentReboundsLikeTheReference) {
  const auto b = uniform();
  contact::SegmentPose sp;
  sp.pos = {0.05, 0.05, 0.05};
  const auto poses = poses_with(sp);
  const double r = 1.5e-3, v = 0.1, m = test::grain_mass(r);
  const double dt = contact::hertz_contact_time(m, 2e6, v) / 200;
  dem::Grains g;
  g.add(0.05, 0.05, 0.05 + 0.008 + r + 2 * v * dt, r);
  g.vz = {-v};
  dem::Engine e(test::free_space(dt), g);
  contact::BodyContactLayer layer(b, e.params().material(0.27));
  std::vector<contact::SegmentLoad> loads;
  e.compute_forces();
  layer.apply(e, poses, loads);
  for (int s = 0; s < 2000 && !(e.grains().vz[0] > 0 && e.grains().z[0] > 0.05 + 0.008 + r); ++s) {
    e.begin_step();
    e.compute_forces();
    layer.apply(e, poses, loads);
    e.finish_step();
  }
  const auto ref = test::reference_impact(m, 2e6, 15, v);  // the segment as a wall: m* = m
  EXPECT_NEAR(e.grains().vz[0] / v / ref.restitution, 1.0, 0.005);
}

// The layer runs its segments on all threads and applies their contacts in
// segment order: the grains' wrenches, the segments' loads and the energy
// sums must be the same bits on 1 and 2 threads, for the law without memory
// and the one with (whose contact history carries from step to step). A
// straight 60-segment body lies through a lattice of 4,000 grains and moves
// and turns for four steps; most grains it touches touch two segments.
namespace {
std::vector<double> layer_bits(int threads, contact::LawKind law) {
  sandfish::set_threads(threads);
  const auto b = uniform();
  dem::EngineParams prm = test::free_space(2e-6);
  prm.law = law;
  dem::PourSpec spec;
  spec.count = 4000;
  spec.seed = 3;
  dem::Engine e(prm, dem::pour_lattice(spec, {b.length + 0.02, 0.04, 0.03}));
  contact::BodyContactLayer layer(b, e.params().material(0.27));
  std::vector<contact::SegmentPose> poses(b.segments.size());
  const double seg = b.length / b.segments.size();
  std::vector<contact::SegmentLoad> loads;
  contact::BodyContactStats st;
  for (int step = 0; step < 4; ++step) {
    for (size_t k = 0; k < poses.size(); ++k) {
      const double yaw = 0.02 * step;
      poses[k].pos = {0.01 + (k + 0.5) * seg * std::cos(yaw),
                      0.02 + (k + 0.5) * seg * std::sin(yaw), 0.012};
      poses[k].R = {V3{std::cos(yaw), std::sin(yaw), 0}, V3{-std::sin(yaw), std::cos(yaw), 0},
                    V3{0, 0, 1}};
      poses[k].vel = {0.05, 0.3, -0.1};
      poses[k].omega = {0, 0, 2.0};
    }
    e.begin_step();
    e.compute_forces();
    st = layer.apply(e, poses, loads);
    if (step < 3) e.finish_step();
  }
  sandfish::set_threads(2);
  EXPECT_GT(st.contacts, 300);
  std::vector<double> out{static_cast<double>(st.contacts), st.max_overlap, st.power_in,
                          st.dissipation, st.elastic};
  for (const auto& L : loads) {
    out.insert(out.end(), L.force.begin(), L.force.end());
    out.insert(out.end(), L.torque.begin(), L.torque.end());
    for (const auto& f : L.by_face) out.insert(out.end(), f.begin(), f.end());
  }
  for (std::uint32_t i = 0; i < e.grains().size(); ++i) {
    const auto& w = e.wrench_on(i);
    out.insert(out.end(), {w.f[0], w.f[1], w.f[2], w.t[0], w.t[1], w.t[2]});
  }
  return out;
}
}  // namespace

TEST(BodyLayer, BitIdenticalAcrossThreadCounts) {
  for (const auto law : {contact::LawKind::Paper, contact::LawKind::HertzMindlin}) {
    const auto one = layer_bits(1, law), two = layer_bits(2, law);
    ASSERT_EQ(one.size(), two.size());
    EXPECT_EQ(std::memcmp(one.data(), two.data(), one.size() * sizeof(double)), 0)
        << "law " << static_cast<int>(law);
  }
}
