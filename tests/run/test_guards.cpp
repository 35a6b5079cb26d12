// Stability guards and refusals (issue #7): each unstable set-up stops with an
// InstabilityError that names the step, time and grain and the likely cause,
// and leaves a checkpoint; the paper's experimental stiffness runs correctly.
#include <gtest/gtest.h>

#include <filesystem>

#include "../support.hpp"
#include "sandfish/contact/hertz.hpp"
#include "sandfish/errors.hpp"
#include "sandfish/run/runner.hpp"
#include "sandfish/scene/scene.hpp"

using namespace sandfish;
namespace fs = std::filesystem;

namespace {
// Run an inline scene; return the instability message, or "" if it ran through.
std::string instability(const std::string& yaml, const std::string& name) {
  const auto s = scene::scene_from_text(yaml, name);
  run::RunOptions opt;
  opt.out_dir = std::string(SANDFISH_TEST_OUT) + "/guard_" + name;
  fs::remove_all(opt.out_dir);
  opt.quiet = true;
  try {
    run::run_scene(s, opt);
  } catch (const InstabilityError& e) {
    EXPECT_TRUE(fs::exists(opt.out_dir + "/checkpoint.h5")) << name;
    EXPECT_TRUE(fs::exists(opt.out_dir + "/run.h5.partial")) << name;
    EXPECT_FALSE(fs::exists(opt.out_dir + "/run.h5")) << name;
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Guards, GrainTooFastForTheStepNamesTheGrain) {
  // 99 m/s (the largest speed a scene may give) at a step set for 1 m/s
  // impacts: the grain moves 0.66 of its radius per step, which no contact
  // can resolve; the rebuild it brings on stops the run at once.
  const std::string e = instability(R"(
kind: grains
gravity: [0, 0, 0]
time: {duration: 0.001, dt: 1e-5}
container: {size: [0.02, 0.02, 0.02]}
grains:
  positions: [[0.005, 0.01, 0.01], [0.015, 0.01, 0.01]]
  velocities: [[0, 0, 0], [99, 0, 0]]
)",
                                    "fast");
  EXPECT_NE(e.find("grain 1 (radius 0.0015 m)"), std::string::npos) << e;
  EXPECT_NE(e.find("0.66 of the smallest radius per step"), std::string::npos) << e;
  EXPECT_NE(e.find("step "), std::string::npos) << e;
}

TEST(Guards, OverlapBeyondTheHertzRangeIsStopped) {
  // Two grains meeting at 16 m/s overlap by about 12% of a diameter.
  const std::string e = instability(R"(
kind: grains
gravity: [0, 0, 0]
time: {duration: 0.001}
container: {size: [0.02, 0.02, 0.02]}
grains:
  positions: [[0.0084, 0.01, 0.01], [0.0116, 0.01, 0.01]]
  velocities: [[8, 0, 0], [-8, 0, 0]]
output: {observables_interval: 2.4e-6}
)",
                                    "overlap");
  EXPECT_NE(e.find("overlaps by"), std::string::npos) << e;
  EXPECT_NE(e.find("raise impact_speed"), std::string::npos) << e;
}

TEST(Guards, GrainCrossingAWallIsStopped) {
  // A grain below the floor (as a step too long for its speed would leave
  // it) is named with the face it crossed.
  const std::string e = instability(R"(
kind: grains
gravity: [0, 0, 0]
time: {duration: 0.01}
container: {size: [0.02, 0.02, 0.02]}
grains:
  positions: [[0.01, 0.01, -0.004]]
)",
                                    "wall");
  EXPECT_NE(e.find("grain 0 (radius 0.0015 m) at [0.01, 0.01, -0.004] m"), std::string::npos) << e;
  EXPECT_NE(e.find("left the container through the floor"), std::string::npos) << e;
}

TEST(Guards, EnergyGrowthWithoutWorkIsStopped) {
  // Elastic, frictionless grains bouncing between floor and each other at a
  // time step that resolves contacts with ~2.5 steps: Verlet gains energy.
  const std::string e = instability(R"(
kind: grains
time: {duration: 0.5, dt: 4e-5, impact_speed: 0.003, min_steps_per_contact: 2}
material: {G_n: 0, mu_pp: 0, mu_pw: 0}
container: {size: [0.01, 0.01, 0.02]}
grains:
  positions: [[0.005, 0.005, 0.002], [0.005, 0.005, 0.006], [0.005, 0.005, 0.010]]
  velocities: [[0, 0, 0.3], [0, 0, -0.3], [0, 0, 0.2]]
output: {observables_interval: 4e-5}
)",
                                    "energy");
  EXPECT_NE(e.find("total energy rose"), std::string::npos) << e;
}

namespace {
// A 665-grain bed of 4 mm grains, prepared once per test that needs it.
std::string small_bed(const std::string& name) {
  run::RunOptions opt;
  opt.quiet = true;
  opt.out_dir = std::string(SANDFISH_TEST_OUT) + "/" + name;
  fs::remove_all(opt.out_dir);
  run::run_scene(scene::scene_from_text(R"(
kind: bed
time: {impact_speed: 0.5, steps_per_contact: 25}
container: {size: [0.05, 0.03, 0.03]}
pour: {diameters: [4.0e-3, 4.5e-3], settle_speed: 0.05, relax_time: 0.005}
)",
                                        "bed"),
                 opt);
  return opt.out_dir + "/bed.h5";
}
}  // namespace

// A settled bed loaded from its file holds elastic energy in its contacts
// from the first step: the guard's first sample must count it (it once saw
// 0 there and took the bed's own elastic energy for a 100 % rise).
TEST(Guards, SettledBedFromItsFileRunsThrough) {
  const std::string bed = small_bed("guard_rest_bed");
  EXPECT_EQ(instability(R"(
kind: grains
time: {duration: 0.001}
bed: {file: )" + bed + R"(}
output: {observables_interval: 1, thermo_interval: 1}
)",
                        "rest"),
            "");
}

TEST(Guards, EnergyGainedBeyondTheBodysWorkIsStopped) {
  // A rod in a small bed (665 grains of 4 mm) made elastic and frictionless,
  // at a time step that resolves contacts with ~1.6 steps: the grains gain
  // energy no work paid for. With a body working on the grains the guard
  // watches the medium's energy account (docs/physics.md, "Energy balance").
  const std::string bed = small_bed("guard_account_bed");
  const std::string e = instability(R"(
kind: drag
time: {duration: 0.1, dt: 1.2e-4, impact_speed: 0.001, min_steps_per_contact: 2}
material: {G_n: 0, mu_pp: 0, mu_pw: 0, mu_bp: 0}
bed: {file: )" + bed + R"(}
drag: {scale: 0.0005, position: [0.02, 0.015, 0], speed: 0.1, depth: 0.012, start_time: 0.01}
output: {observables_interval: 1.2e-4}
)",
                                    "account");
  EXPECT_NE(e.find("more than the body's work on them less their dissipation"), std::string::npos)
      << e;
}

TEST(Guards, TrackingErrorBeyondTheBoundIsStopped) {
  const auto s =
      scene::load_scene(std::string(SANDFISH_SOURCE_DIR) + "/scenes/vacuum_tapered.yaml",
                        {"swimmer.solver=sequential_impulse", "swimmer.solver_iterations=1"});
  run::RunOptions opt;
  opt.out_dir = std::string(SANDFISH_TEST_OUT) + "/guard_tracking";
  opt.quiet = true;
  opt.overwrite = true;
  try {
    run::run_scene(s, opt);
    FAIL() << "no guard fired";
  } catch (const InstabilityError& e) {
    EXPECT_NE(std::string(e.what()).find("from its prescribed angle"), std::string::npos)
        << e.what();
  }
}

TEST(Stiff, PaperExperimentalStiffnessRunsCorrectly) {
  // k = 5.7e9, G_n = 1500 (Table 1, experiment): contacts of ~5 us. dt: auto
  // resolves them; the head-on restitution matches the reference integration.
  const auto s = scene::scene_from_text(R"(
kind: grains
gravity: [0, 0, 0]
time: {duration: 2e-4}
material: {k: 5.7e9, G_n: 1500}
container: {size: [0.02, 0.02, 0.02]}
grains:
  positions: [[0.008497, 0.01, 0.01], [0.011503, 0.01, 0.01]]  # 6 um apart: contact at 60 us
  velocities: [[0.05, 0, 0], [-0.05, 0, 0]]
output: {snapshot_interval: 1e-4}
)",
                                        "stiff");
  run::RunOptions opt;
  opt.out_dir = std::string(SANDFISH_TEST_OUT) + "/stiff";
  fs::remove_all(opt.out_dir);
  opt.quiet = true;
  const auto r = run::run_scene(s, opt);
  const double dt = r.summary["time"]["dt_s"].get<double>();
  const double m = 0.5 * test::grain_mass(1.5e-3);
  EXPECT_NEAR(dt, contact::hertz_contact_time(m, 5.7e9, 1.0) / 50, 1e-12);
  EXPECT_LT(dt, 1.1e-7);  // ~0.1 us: slow but correct
  // Kinetic energy after / before = e^2, against the reference integration
  // (e = 0.8868 at 0.1 m/s for this law; scipy's solve_ivp agrees to 1e-6).
  const double ke0 = 2 * 0.5 * test::grain_mass(1.5e-3) * 0.05 * 0.05;
  const double e = std::sqrt(r.summary["final"]["kinetic_energy_J"].get<double>() / ke0);
  const auto ref = test::reference_impact(m, 5.7e9, 1500, 0.1);
  EXPECT_NEAR(e / ref.restitution, 1.0, 0.01) << e << " vs " << ref.restitution;
}
