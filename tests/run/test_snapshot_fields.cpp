// output.snapshot_fields: a grain's contact force and coordination in every
// snapshot. A two-grain column and a lone grain, settled on the floor: each
// grain's contact force carries its weight (m g, up) and the column's two
// grains touch each other once; the lone grain touches no grain.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "sandfish/io/h5.hpp"
#include "sandfish/run/runner.hpp"
#include "sandfish/scene/scene.hpp"

using namespace sandfish;
namespace fs = std::filesystem;

TEST(SnapshotFields, ContactForceCarriesTheWeightAndCoordinationCountsContacts) {
  const std::string out = std::string(SANDFISH_TEST_OUT) + "/snapshot_fields";
  fs::remove_all(out);
  const auto s = scene::scene_from_text(
      "kind: grains\ncontainer: {size: [0.02, 0.02, 0.02]}\n"
      "grains:\n  diameter: 0.003\n"
      "  positions: [[0.01, 0.01, 0.0015], [0.01, 0.01, 0.00449], [0.004, 0.004, 0.0015]]\n"
      "time: {duration: 0.3}\n"
      "output: {snapshot_interval: 0.1, snapshot_fields: [force, coordination]}\n",
      "inline");
  run::RunOptions opt;
  opt.out_dir = out;
  opt.quiet = true;
  run::run_scene(s, opt);
  io::Handle f = io::open_file(out + "/run.h5");
  std::vector<hsize_t> dims;
  const auto F = io::read_doubles(f, "/particles/grains/force/value", &dims);
  ASSERT_EQ(dims.size(), 3u);
  ASSERT_EQ(dims[1], 3u);
  const auto C = io::read_doubles(f, "/particles/grains/coordination/value");
  const std::size_t last = dims[0] - 1;
  const double m = 2470 * 4.0 / 3 * M_PI * std::pow(0.0015, 3), mg = m * 9.81;
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(F[(last * 3 + i) * 3 + 0], 0, 1e-6 * mg);
    EXPECT_NEAR(F[(last * 3 + i) * 3 + 1], 0, 1e-6 * mg);
    EXPECT_NEAR(F[(last * 3 + i) * 3 + 2], mg, 1e-3 * mg) << "grain " << i;
  }
  EXPECT_EQ(C[last * 3 + 0], 1);
  EXPECT_EQ(C[last * 3 + 1], 1);
  EXPECT_EQ(C[last * 3 + 2], 0);
}
