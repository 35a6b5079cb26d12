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

#include "sandfish/errors.hpp"
#include "sandfish/run/runner.hpp"
#include "sandfish/run/swim_kind.hpp"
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

// The wall check (run/swim_kind.hpp, body_at_wall): a segment's box, turned
// by its pose, against the floor and the four side walls of the container,
// with a clearance. Every case by hand: a 1 cm x 0.4 cm x 0.2 cm segment.
TEST(SwimWalls, BodyAtWallFindsTheSegmentThatReachesAWall) {
  body::Segment g;
  g.x0 = -0.005;
  g.x1 = 0.005;
  g.length = 0.01;
  g.width = 0.004;
  g.height = 0.002;
  const std::array<double, 3> box{0.1, 0.05, 0.04};
  const double clear = 0.001;
  contact::SegmentPose p;
  p.pos = {0.05, 0.025, 0.0021};  // bottom at 1.1 mm: inside
  std::vector<contact::SegmentPose> poses{p, p};
  const std::vector<body::Segment> segs{g, g};
  EXPECT_FALSE(run::body_at_wall(poses, segs, box, clear).has_value());
  // The snout 0.2 mm lower: its bottom at 0.9 mm, within the clearance.
  poses[1].pos[2] = 0.0019;
  auto at = run::body_at_wall(poses, segs, box, clear);
  ASSERT_TRUE(at.has_value());
  EXPECT_EQ(at->wall, "floor");
  EXPECT_NE(at->detail.find("segment 1 of 2 (the snout"), std::string::npos) << at->detail;
  // Pitched 30 degrees about y (as swimmer.incline_deg turns the body), the
  // half-length of 5 mm reaches 2.5 mm down and the half-height of 1 mm
  // 0.87 mm: a centre at 4.4 mm is inside, at 4.3 mm it is not
  // (4.3 - 2.5 - 0.866 < 1 mm).
  const double c = std::cos(M_PI / 6), s = std::sin(M_PI / 6);
  for (auto& q : poses) {
    q.R = {contact::V3{c, 0, -s}, contact::V3{0, 1, 0}, contact::V3{s, 0, c}};
    q.pos[2] = 0.0044;
  }
  EXPECT_FALSE(run::body_at_wall(poses, segs, box, clear).has_value());
  poses[0].pos[2] = 0.0043;
  at = run::body_at_wall(poses, segs, box, clear);
  ASSERT_TRUE(at.has_value());
  EXPECT_NE(at->detail.find("segment 0 of 2 (the tail"), std::string::npos) << at->detail;
  // Side walls: across (y) the half-width 2 mm counts, along (x) the length.
  poses[0].pos[2] = 0.01;
  poses[1].pos = {0.05, 0.05 - 0.0029, 0.01};  // 0.9 mm from y = 0.05 after its 2 mm
  poses[1].R = {contact::V3{1, 0, 0}, contact::V3{0, 1, 0}, contact::V3{0, 0, 1}};
  at = run::body_at_wall(poses, segs, box, clear);
  ASSERT_TRUE(at.has_value());
  EXPECT_EQ(at->wall, "wall at y = 0.05 m");
  poses[1].pos = {0.0059, 0.025, 0.01};  // 0.9 mm from x = 0 after its 5 mm
  at = run::body_at_wall(poses, segs, box, clear);
  ASSERT_TRUE(at.has_value());
  EXPECT_EQ(at->wall, "wall at x = 0");
}

// Placed inclined, the half-size golden body (6 cm) reaches 5 cm below its
// tail at 60 degrees, deeper than the 3.5 cm golden bed: refused before it
// runs, naming the key and the wall.
TEST(SwimWalls, AnInclinedBodyThroughTheFloorIsRefusedAtPlacement) {
  try {
    golden_bed_and_swim(std::string(SANDFISH_TEST_OUT) + "/swim_walls", {"swimmer.incline_deg=60"});
    ADD_FAILURE() << "the inclined body was placed through the floor";
  } catch (const SceneError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("swimmer"), std::string::npos) << w;
    EXPECT_NE(w.find("reaches the container's floor"), std::string::npos) << w;
  }
}
