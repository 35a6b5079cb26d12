// A `vacuum` scene run end to end: the outputs hold the swimmer's time series
// with the right shapes and units, and actuator work equals the change of
// kinetic energy (no medium, no in-plane gravity) to first order in dt.
#include <gtest/gtest.h>

#include <filesystem>

#include "sandfish/io/h5.hpp"
#include "sandfish/run/runner.hpp"
#include "sandfish/scene/scene.hpp"

using namespace sandfish;

TEST(VacuumScene, WritesSwimmerSeriesAndBalancesEnergy) {
  std::vector<double> residual;
  for (int spc : {1000, 2000}) {
    const auto s =
        scene::load_scene(std::string(SANDFISH_SOURCE_DIR) + "/scenes/vacuum_tapered.yaml",
                          {"time.duration=0.25", "swimmer.steps_per_cycle=" + std::to_string(spc)});
    run::RunOptions opt;
    opt.out_dir = std::string(SANDFISH_TEST_OUT) + "/vacuum_" + std::to_string(spc);
    std::filesystem::remove_all(opt.out_dir);
    opt.quiet = true;
    const auto r = run::run_scene(s, opt);
    residual.push_back(r.summary["error"]["energy_balance_residual"].get<double>());
    EXPECT_LT(r.summary["error"]["max_tracking_error_rad"].get<double>(), 1e-3);
    io::Handle f = io::open_file(opt.out_dir + "/run.h5");
    std::vector<hsize_t> dims;
    io::Handle g = io::open_group(f, "/observables/swimmer/joint_torque");
    io::read_doubles(g, "value", &dims);
    ASSERT_EQ(dims.size(), 2u);
    EXPECT_EQ(dims[1], 59u);
    EXPECT_EQ(dims[0], 251u);  // t = 0, 0.001, ..., 0.25
    io::Handle lp = io::open_group(f, "/observables/swimmer/link_position");
    io::read_doubles(lp, "value", &dims);
    EXPECT_EQ(dims[1], 60u);
    EXPECT_EQ(dims[2], 3u);
  }
  std::cout << "energy balance residual " << residual[0] << " -> " << residual[1] << "\n";
  EXPECT_LT(residual[1], 0.02);
  EXPECT_LT(residual[1], 0.7 * residual[0]);  // converges with dt
}
