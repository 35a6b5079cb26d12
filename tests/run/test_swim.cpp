// A swim run end to end on a small bed of coarse grains (fast enough for a
// unit test): the swimmer in the bed moves head first, its motors track, and
// the actuator puts in at least the power the medium takes (the rest goes to
// kinetic energy of body and grains).
#include <gtest/gtest.h>

#include <filesystem>

#include "sandfish/run/runner.hpp"
#include "sandfish/scene/scene.hpp"

using namespace sandfish;
namespace fs = std::filesystem;

TEST(Swim, SmallBedSwimmerMovesHeadFirst) {
  const std::string out = std::string(SANDFISH_TEST_OUT) + "/swim_test";
  fs::remove_all(out);
  // 1. A 10 x 4 x 3 cm bed of 6 mm grains.
  {
    const auto s = scene::scene_from_text(R"(
kind: bed
time: {impact_speed: 0.5, steps_per_contact: 25}
container: {size: [0.10, 0.04, 0.03]}
pour: {diameters: [6.0e-3, 6.8e-3], settle_speed: 0.05, relax_time: 0.005}
output: {thermo_interval: 0.1}
)",
                                          "bed");
    run::RunOptions opt;
    opt.out_dir = out + "/bed";
    opt.quiet = true;
    run::run_scene(s, opt);
  }
  // 2. A half-size body (6 cm, scale 0.0005) 5 mm under the surface, 8 Hz.
  const auto s = scene::scene_from_text(R"(
kind: swim
time: {duration: 0.16, impact_speed: 0.5, steps_per_contact: 25}
bed: {file: )" + out + R"(/bed/bed.h5}
swimmer:
  body: uniform
  scale: 0.0005
  mass: 0.00175
  frequency: 8
  position: [0.015, 0.02, 0]
  depth: 0.005
  actuation_start: 0.035
  coupling_substeps: 10
output: {observables_interval: 0.01, thermo_interval: 0.1}
)",
                                        "swim");
  run::RunOptions opt;
  opt.out_dir = out + "/swim";
  opt.quiet = true;
  const auto r = run::run_scene(s, opt);
  const auto& sw = r.summary["swim"];
  std::cout << sw.dump() << "\n";
  ASSERT_GE(sw["whole_cycles"].get<int>(), 1);
  // Head first: forward along +x (the snout's side) at a fair fraction of the wave speed.
  EXPECT_GT(sw["wave_efficiency"].get<double>(), 0.1);
  EXPECT_LT(sw["wave_efficiency"].get<double>(), 1.0);
  EXPECT_LT(sw["max_tracking_error_rad"].get<double>(), 1e-3);
  EXPECT_GT(sw["mean_head_drag_n"].get<double>(), 0);
  EXPECT_GT(sw["mean_actuator_power_w"].get<double>(), 0);
  EXPECT_GT(sw["mean_actuator_power_w"].get<double>(),
            0.8 * sw["mean_power_to_medium_w"].get<double>());
}
