// Output files: a run of a few grains falling under gravity writes a complete
// H5MD file (read back here through the HDF5 C API), an XDMF sidecar and a
// summary; an interrupted run leaves a checkpoint and a file marked partial.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "sandfish/errors.hpp"
#include "sandfish/io/grainfile.hpp"
#include "sandfish/io/h5.hpp"
#include "sandfish/run/console.hpp"
#include "sandfish/run/runner.hpp"
#include "sandfish/scene/scene.hpp"

namespace fs = std::filesystem;
using namespace sandfish;

namespace {
const char* kScene = R"(
kind: grains
seed: 3
time: {duration: 0.05}
container: {size: [0.02, 0.02, 0.02]}
grains:
  diameter: [3.0e-3, 3.4e-3, 3.0e-3]
  positions: [[0.005, 0.005, 0.004], [0.012, 0.01, 0.008], [0.005, 0.014, 0.012]]
output: {snapshot_interval: 0.01, observables_interval: 0.005, thermo_interval: 0.05}
)";

std::string fresh_dir(const std::string& name) {
  const fs::path d = fs::path(SANDFISH_TEST_OUT) / name;
  fs::remove_all(d);
  return d.string();
}

std::vector<hsize_t> dims_of(hid_t f, const std::string& path) {
  io::Handle ds(H5Dopen2(f, path.c_str(), H5P_DEFAULT), H5Dclose);
  EXPECT_TRUE(ds.valid()) << path;
  io::Handle sp(H5Dget_space(ds), H5Sclose);
  std::vector<hsize_t> d(H5Sget_simple_extent_ndims(sp));
  H5Sget_simple_extent_dims(sp, d.data(), nullptr);
  return d;
}

std::string unit_of(hid_t f, const std::string& path) {
  io::Handle ds(H5Dopen2(f, path.c_str(), H5P_DEFAULT), H5Dclose);
  return io::read_attr_string(ds, "unit");
}
}  // namespace

TEST(H5md, FallingGrainsWriteTheLayout) {
  const auto s = scene::scene_from_text(kScene, "inline");
  run::RunOptions opt;
  opt.out_dir = fresh_dir("h5md_layout");
  opt.quiet = true;
  opt.command_line = "test";
  const auto res = run::run_scene(s, opt);
  const std::string h5 = opt.out_dir + "/run.h5";
  ASSERT_TRUE(fs::exists(h5));
  EXPECT_FALSE(fs::exists(h5 + ".partial"));
  EXPECT_TRUE(fs::exists(opt.out_dir + "/run.xmf"));
  EXPECT_TRUE(fs::exists(opt.out_dir + "/log.txt"));
  EXPECT_FALSE(fs::exists(opt.out_dir + "/checkpoint.h5"));

  io::Handle f = io::open_file(h5);
  EXPECT_EQ(io::read_attr_string(f, "sandfish_status"), "complete");
  {
    io::Handle g = io::open_group(f, "/h5md");
    io::Handle a(H5Aopen(g, "version", H5P_DEFAULT), H5Aclose);
    int v[2] = {0, 0};
    H5Aread(a, H5T_NATIVE_INT, v);
    EXPECT_EQ(v[0], 1);
    EXPECT_EQ(v[1], 1);
    io::Handle c = io::open_group(f, "/h5md/creator");
    EXPECT_EQ(io::read_attr_string(c, "name"), "sandfish");
  }
  // Snapshots at t = 0, 0.01, ..., 0.05: six samples of 3 grains.
  const auto pd = dims_of(f, "/particles/grains/position/value");
  ASSERT_EQ(pd.size(), 3u);
  EXPECT_EQ(pd[0], 6u);
  EXPECT_EQ(pd[1], 3u);
  EXPECT_EQ(pd[2], 3u);
  EXPECT_EQ(dims_of(f, "/particles/grains/position/step")[0], 6u);
  EXPECT_EQ(dims_of(f, "/particles/grains/position/time")[0], 6u);
  EXPECT_EQ(unit_of(f, "/particles/grains/position/value"), "m");
  EXPECT_EQ(unit_of(f, "/particles/grains/velocity/value"), "m s-1");
  EXPECT_EQ(unit_of(f, "/particles/grains/radius"), "m");
  EXPECT_EQ(unit_of(f, "/observables/kinetic_energy/value"), "J");
  EXPECT_EQ(unit_of(f, "/observables/kinetic_energy/time"), "s");
  // Radii in grain-id order, as given in the scene.
  io::Handle grp = io::open_group(f, "/particles/grains");
  const auto r = io::read_doubles(grp, "radius");
  ASSERT_EQ(r.size(), 3u);
  EXPECT_DOUBLE_EQ(r[0], 1.5e-3);
  EXPECT_DOUBLE_EQ(r[1], 1.7e-3);
  // The first snapshot is the initial state: grain 1 starts at (0.012, 0.01, 0.008).
  const auto pos = io::read_doubles(io::open_group(f, "/particles/grains/position"), "value");
  EXPECT_DOUBLE_EQ(pos[3], 0.012);
  EXPECT_DOUBLE_EQ(pos[5], 0.008);
  // Free fall before any contact: grain 2 at z0 - g t^2 / 2 at t = 0.01 (no contact yet:
  // it starts 10.5 mm above the floor and falls 0.5 mm).
  // Velocity Verlet is exact under constant force.
  const auto times = io::read_doubles(io::open_group(f, "/particles/grains/position"), "time");
  ASSERT_EQ(times.size(), 6u);
  EXPECT_NEAR(times[1], 0.01, 2.5e-6);
  const double z = 0.012 - 0.5 * 9.81 * times[1] * times[1];
  EXPECT_NEAR(pos[9 * 1 + 3 * 2 + 2], z, 1e-12);
  // Parameters: the resolved scene and the seed.
  io::Handle par = io::open_group(f, "/parameters");
  EXPECT_EQ(io::read_string(par, "scene"), s.resolved_yaml);
  EXPECT_EQ(io::read_attr_int(par, "seed"), 3);
  // Summary.
  std::ifstream js(opt.out_dir + "/summary.json");
  const auto j = nlohmann::json::parse(js);
  EXPECT_EQ(j["grains"], 3);
  // The run ends on the step nearest to the duration.
  EXPECT_NEAR(j["time"]["simulated_s"].get<double>(), 0.05, 0.5 * j["time"]["dt_s"].get<double>());
  EXPECT_EQ(j, res.summary);
}

TEST(H5md, InterruptLeavesCheckpointAndPartialFile) {
  const auto s = scene::scene_from_text(kScene, "inline");
  run::RunOptions opt;
  opt.out_dir = fresh_dir("h5md_interrupt");
  opt.quiet = true;
  run::request_interrupt();
  EXPECT_THROW(run::run_scene(s, opt), Interrupted);
  run::reset_interrupt();
  EXPECT_FALSE(fs::exists(opt.out_dir + "/run.h5"));
  ASSERT_TRUE(fs::exists(opt.out_dir + "/run.h5.partial"));
  {
    io::Handle f = io::open_file(opt.out_dir + "/run.h5.partial");
    EXPECT_EQ(io::read_attr_string(f, "sandfish_status").rfind("partial: interrupted", 0), 0u);
  }
  ASSERT_TRUE(fs::exists(opt.out_dir + "/checkpoint.h5"));
  const auto ck = io::read_grain_file(opt.out_dir + "/checkpoint.h5");
  EXPECT_EQ(ck.step, 1u);
  EXPECT_EQ(ck.scene_yaml, s.resolved_yaml);
  // Resuming finishes the run.
  opt.resume = true;
  const auto res = run::run_scene(s, opt);
  EXPECT_TRUE(fs::exists(opt.out_dir + "/run.h5"));
  EXPECT_FALSE(fs::exists(opt.out_dir + "/checkpoint.h5"));
  EXPECT_NEAR(res.summary["time"]["simulated_s"].get<double>(), 0.05,
              0.5 * res.summary["time"]["dt_s"].get<double>());
}

TEST(H5md, ResumedRunMatchesUninterruptedRun) {
  const auto s = scene::scene_from_text(kScene, "inline");
  run::RunOptions a;
  a.out_dir = fresh_dir("h5md_straight");
  a.quiet = true;
  const auto ra = run::run_scene(s, a);
  run::RunOptions b;
  b.out_dir = fresh_dir("h5md_resumed");
  b.quiet = true;
  run::request_interrupt();
  EXPECT_THROW(run::run_scene(s, b), Interrupted);
  run::reset_interrupt();
  b.resume = true;
  const auto rb = run::run_scene(s, b);
  // Same state at the end: checkpoints hold the full state.
  EXPECT_EQ(ra.summary["final"], rb.summary["final"]);
}
