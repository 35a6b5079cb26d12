// The swim regression run (tests/golden/bed.yaml + swim.yaml: about 3,500
// grains of 4 mm, a half-size uniform body, one cycle at 8 Hz), run once
// for the suite:
// - physics: the swimmer moves head first, its motors track, the impulse of
//   the grain forces equals the body's momentum change, actuator work equals
//   the work done on the grains plus the body's energy change, and the mean
//   net in-plane force is small against the head drag;
// - regression: the summary matches tests/golden/swim_summary.json within the
//   tolerances stored there (4 seed-to-seed standard deviations around the
//   mean of a twelve-bed ensemble, tests/golden/ensemble.yaml, written by
//   scripts/golden_swim.py, which explains why).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "sandfish/run/runner.hpp"
#include "sandfish/scene/scene.hpp"

using namespace sandfish;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {
const std::string kSrc = SANDFISH_SOURCE_DIR;

// The regression bed (tests/golden/bed.yaml) in out/bed, then the regression
// swim (tests/golden/swim.yaml, with `sets`) in it, in out/swim: the summary.
json golden_bed_and_swim(const std::string& out, std::vector<std::string> sets = {}) {
  fs::remove_all(out);
  run::RunOptions opt;
  opt.quiet = true;
  opt.out_dir = out + "/bed";
  run::run_scene(scene::load_scene(kSrc + "/tests/golden/bed.yaml"), opt);
  opt.out_dir = out + "/swim";
  sets.push_back("bed.file=" + out + "/bed/bed.h5");
  return run::run_scene(scene::load_scene(kSrc + "/tests/golden/swim.yaml", sets), opt).summary;
}

// The regression run's swim summary.
json run_golden_scenes() {
  json sw = golden_bed_and_swim(std::string(SANDFISH_TEST_OUT) + "/swim_golden")["swim"];
  std::cout << sw.dump(1) << "\n";
  return sw;
}

void check_physics(const json& sw) {
  auto get = [&sw](const char* key) { return sw[key].get<double>(); };
  ASSERT_EQ(sw["whole_cycles"].get<int>(), 1);
  // Head first: forward along +x (the snout's side) at a fair fraction of the wave speed.
  EXPECT_GT(sw["forward_direction"][0].get<double>(), 0.95);
  EXPECT_GT(get("wave_efficiency"), 0.2);
  EXPECT_LT(get("wave_efficiency"), 1.0);
  EXPECT_LT(get("max_tracking_error_rad"), 1e-6);
  EXPECT_GT(get("mean_head_drag_n"), 0);
  // Momentum: joint forces are internal, so the impulse of the in-plane grain
  // forces equals M dv_com. Bullet's joint-space integration is first order
  // (docs/swimmer.md: the vacuum COM drift); measured 4e-5 of the head drag's
  // impulse; bound 1e-3.
  EXPECT_LT(get("momentum_balance_residual"), 1e-3);
  // Over a whole cycle the net force only changes the body's momentum: its
  // mean is small against the head drag (measured 1.4 %, from the body still
  // accelerating in its first cycle; bound 5 %).
  const auto& net = sw["mean_net_force_n"];
  EXPECT_LT(std::hypot(net[0].get<double>(), net[1].get<double>(), net[2].get<double>()),
            0.05 * get("mean_head_drag_n"));
  // Energy of the body: actuator work = work on the grains + change of the
  // body's kinetic energy. The torques and rates come from Bullet's
  // first-order step (vacuum balance 1.0 % -> 0.5 % at 1000 -> 2000 steps per
  // cycle, docs/swimmer.md); this run takes ~16,000 steps per cycle and
  // measured 6e-4; bound 1 %.
  EXPECT_LT(std::abs(get("body_energy_balance_residual")), 0.01);
  // The whole run: actuator work = change of the body's and the grains'
  // energy + dissipation in every contact - active-region exchange. The DEM
  // side adds its first-order error (tests/dem: 0.2-1 % at 50 steps per
  // contact); measured 0.55 % at this run's 25; bound 2 %. Most of the work
  // is dissipated (measured 89 %).
  EXPECT_LT(std::abs(get("energy_balance_residual")), 0.02);
  EXPECT_GT(get("dissipated_share_of_actuator_work"), 0.5);
  EXPECT_LT(get("dissipated_share_of_actuator_work"), 1.0);
  EXPECT_GT(get("mean_actuator_power_w"), 0);
  EXPECT_GT(get("head_power_share"), 0);
  EXPECT_LT(get("head_power_share"), 1);
}

void check_golden(const json& sw) {
  std::ifstream f(kSrc + "/tests/golden/swim_summary.json");
  ASSERT_TRUE(f) << "tests/golden/swim_summary.json missing (scripts/golden_swim.py writes it)";
  const json golden = json::parse(f);
  for (const auto& [key, g] : golden["keys"].items()) {
    ASSERT_TRUE(sw.contains(key)) << key;
    const double v = sw[key].get<double>();
    const double want = g["value"].get<double>(), tol = g["tolerance"].get<double>();
    std::printf("%-34s %12.5g golden %12.5g +- %.3g\n", key.c_str(), v, want, tol);
    EXPECT_NEAR(v, want, tol) << key;
  }
}
}  // namespace

// One test, not two: ctest runs each test in its own process, and the run
// is the expensive part.
TEST(SwimRegression, PhysicsAndGoldenSummary) {
  const json sw = run_golden_scenes();
  {
    SCOPED_TRACE("physics");
    check_physics(sw);
  }
  {
    SCOPED_TRACE("golden summary");
    check_golden(sw);
  }
}

// The paths the regression run leaves out, in one run: the tapered body (its
// head is the last sixth of the segments), the multibody coupled every 10
// DEM steps with the loads averaged over them, and an active region 2 cm
// around the body. The same physics checks hold.
TEST(SwimPaths, TaperedSubstepsAndActiveRegion) {
  const json sum = golden_bed_and_swim(
      std::string(SANDFISH_TEST_OUT) + "/swim_paths",
      {"swimmer.body=tapered", "swimmer.coupling_substeps=10", "swimmer.active_margin=0.02"});
  const json& sw = sum["swim"];
  std::cout << sw.dump(1) << "\n";
  EXPECT_EQ(sw["coupling_substeps"].get<int>(), 10);
  EXPECT_EQ(sw["active_margin_m"].get<double>(), 0.02);
  EXPECT_LT(sum["active_grains_at_end"].get<double>(), sum["grains"].get<double>());
  auto get = [&sw](const char* key) { return sw[key].get<double>(); };
  ASSERT_EQ(sw["whole_cycles"].get<int>(), 1);
  EXPECT_GT(sw["forward_direction"][0].get<double>(), 0.95);  // head first
  EXPECT_GT(get("wave_efficiency"), 0.2);
  EXPECT_LT(get("max_tracking_error_rad"), 1e-6);
  // The tapered head (the last sixth of the segments) meets the drag and a
  // part of the power; the body does the rest.
  EXPECT_GT(get("mean_head_drag_n"), 0);
  EXPECT_GT(get("head_power_share"), 0);
  EXPECT_LT(get("head_power_share"), 1);
  // With substeps the multibody feels each load averaged over 10 DEM steps and
  // one multibody step late, and the grains feel segments that move with
  // extrapolated velocities in between: the balances close less well than in
  // the regression run (substeps 1: 4e-5, 1.4 %, 0.55 %). Measured here
  // 2.7e-3, 6.6 % and 2.5 % (the medium's own account 1.7 %, with the
  // region's exchange); bounds about twice that.
  EXPECT_LT(get("momentum_balance_residual"), 6e-3);
  const auto& net = sw["mean_net_force_n"];
  EXPECT_LT(std::hypot(net[0].get<double>(), net[1].get<double>(), net[2].get<double>()),
            0.12 * get("mean_head_drag_n"));
  EXPECT_LT(std::abs(get("body_energy_balance_residual")), 0.02);  // measured 0.8 %
  EXPECT_LT(std::abs(get("energy_balance_residual")), 0.05);
  EXPECT_GT(get("dissipated_share_of_actuator_work"), 0.5);
  EXPECT_LT(get("dissipated_share_of_actuator_work"), 1.0);
}
