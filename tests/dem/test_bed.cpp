// A small poured and settled bed: interior volume fraction near the paper's
// 0.60, pressure increasing with depth close to the hydrostatic weight of the
// grains above, and a bed file that another scene loads back.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "sandfish/dem/bed.hpp"
#include "sandfish/io/grainfile.hpp"
#include "sandfish/run/runner.hpp"
#include "sandfish/scene/scene.hpp"

using namespace sandfish;
namespace fs = std::filesystem;

TEST(SphereSlab, CapVolumesAddUp) {
  const double r = 1e-3, v = 4.0 / 3.0 * std::numbers::pi * r * r * r;
  EXPECT_NEAR(dem::sphere_slab_volume(0, r, -1, 1), v, 1e-18);
  EXPECT_NEAR(dem::sphere_slab_volume(0, r, -1, 0), 0.5 * v, 1e-18);
  EXPECT_NEAR(dem::sphere_slab_volume(0, r, -0.3e-3, 0.2e-3) +
                  dem::sphere_slab_volume(0, r, 0.2e-3, 2e-3) +
                  dem::sphere_slab_volume(0, r, -2e-3, -0.3e-3),
              v, 1e-18);
}

// The fill measures on a simple cubic lattice of touching spheres filling
// nz layers of a box: the 99th-percentile surface is the top of the top
// layer, so the whole-bed fill is exactly pi/6; the container fraction is
// the grain volume over the box's.
TEST(Bed, FillFractionsOfACubicLattice) {
  const double r = 1e-3, d = 2 * r;
  dem::Grains g;
  const int nx = 10, ny = 6, nz = 5;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k) g.add(r + i * d, r + j * d, r + k * d, r);
  const auto f = dem::fill_fractions(g, {nx * d, ny * d, 3 * nz * d});
  EXPECT_NEAR(f.surface99, nz * d, 1e-15);
  EXPECT_NEAR(f.global, std::numbers::pi / 6, 1e-12);
  EXPECT_NEAR(f.container, std::numbers::pi / 18, 1e-12);
}

TEST(Bed, SmallPouredBedSettlesToPaperPacking) {
  const auto s = scene::scene_from_text(R"(
kind: bed
seed: 4
time: {impact_speed: 0.5, steps_per_contact: 25}
container: {size: [0.04, 0.04, 0.03]}
pour: {settle_speed: 0.02, relax_time: 0.01}
output: {thermo_interval: 0.05}
)",
                                        "inline");
  run::RunOptions opt;
  opt.out_dir = std::string(SANDFISH_TEST_OUT) + "/small_bed";
  fs::remove_all(opt.out_dir);
  opt.quiet = true;
  const auto res = run::run_scene(s, opt);
  const auto& b = res.summary["bed"];
  const double phi = b["volume_fraction_interior"];
  std::cout << "small bed: " << b["grains"] << " grains, interior phi " << phi << ", whole-bed "
            << b["volume_fraction_global"] << ", of the container "
            << b["volume_fraction_container"] << ", coordination " << b["coordination"]
            << ", settled at " << b["settle_time_s"] << " s\n";
  // The whole-bed fill counts the loose surface layer and the wall layers,
  // which the interior leaves out: it is the lower of the two (in this 4 cm
  // box, 12 grains across, by several per cent).
  EXPECT_LT(b["volume_fraction_global"].get<double>(), phi - 0.01);
  // Poured frictional spheres (mu = 0.1) pack near 0.60-0.62 (the paper's 0.60).
  EXPECT_GT(phi, 0.57);
  EXPECT_LT(phi, 0.64);
  // Pressure grows with depth, and sigma_zz is close to the weight of the grains above
  // (phi rho g depth; walls carry part of it, so it may be lower, never much higher).
  const auto depth = b["depth_m"].get<std::vector<double>>();
  const auto szz = b["sigma_zz_pa"].get<std::vector<double>>();
  ASSERT_GE(depth.size(), 4u);
  for (std::size_t k = 2; k + 1 < depth.size(); ++k) {
    const double hydro = phi * 2470 * 9.81 * depth[k];
    EXPECT_GT(szz[k], 0.5 * hydro) << depth[k];
    EXPECT_LT(szz[k], 1.2 * hydro) << depth[k];
  }
  EXPECT_GT(szz[depth.size() - 2], szz[1]);
  // The bed file loads back with the same grains.
  const auto f = io::read_grain_file(opt.out_dir + "/bed.h5");
  EXPECT_EQ(f.grains.size(), b["grains"].get<std::size_t>());
  EXPECT_EQ(f.format, "sandfish-bed-1");
}

TEST(Bed, DifferentSeedsGiveDifferentBedsOfTheSameStatistics) {
  // Two seeds: different grain positions, the same packing within the
  // statistical spread of a ~1,700-grain bed (interior phi +- 0.02, Z +- 0.3).
  std::vector<double> phi, z;
  std::vector<std::vector<double>> xs;
  for (int seed : {5, 6}) {
    const auto s = scene::scene_from_text(R"(
kind: bed
time: {impact_speed: 0.5, steps_per_contact: 25}
container: {size: [0.04, 0.04, 0.03]}
pour: {settle_speed: 0.02, relax_time: 0.01}
output: {thermo_interval: 0.05}
)",
                                          "inline", {"seed=" + std::to_string(seed)});
    run::RunOptions opt;
    opt.out_dir = std::string(SANDFISH_TEST_OUT) + "/seed_bed_" + std::to_string(seed);
    fs::remove_all(opt.out_dir);
    opt.quiet = true;
    const auto res = run::run_scene(s, opt);
    phi.push_back(res.summary["bed"]["volume_fraction_interior"].get<double>());
    z.push_back(res.summary["bed"]["coordination"].get<double>());
    xs.push_back(io::read_grain_file(opt.out_dir + "/bed.h5").grains.x);
  }
  std::cout << "seeds 5, 6: phi " << phi[0] << ", " << phi[1] << "; Z " << z[0] << ", " << z[1]
            << "\n";
  ASSERT_EQ(xs[0].size(), xs[1].size());
  EXPECT_NE(xs[0], xs[1]);
  EXPECT_NEAR(phi[0], phi[1], 0.02);
  EXPECT_NEAR(z[0], z[1], 0.3);
}

TEST(Bed, TrimmedToTargetHeight) {
  // Poured taller than wanted, trimmed to 1.5 cm, settled again: no grain
  // centre above the cut is left, and the written bed and snapshot agree.
  const auto s = scene::scene_from_text(R"(
kind: bed
time: {impact_speed: 0.5, steps_per_contact: 25}
container: {size: [0.025, 0.025, 0.02]}
pour: {settle_speed: 0.05, relax_time: 0.01, target_height: 0.015}
output: {thermo_interval: 0.05}
)",
                                        "inline");
  run::RunOptions opt;
  opt.out_dir = std::string(SANDFISH_TEST_OUT) + "/trimmed_bed";
  fs::remove_all(opt.out_dir);
  opt.quiet = true;
  const auto res = run::run_scene(s, opt);
  EXPECT_GT(res.summary["bed"]["removed_grains"].get<int>(), 0);
  const auto f = io::read_grain_file(opt.out_dir + "/bed.h5");
  EXPECT_EQ(f.grains.size(), res.summary["bed"]["grains"].get<std::size_t>());
  double zmax = 0;
  for (double z : f.grains.z) zmax = std::max(zmax, z);
  EXPECT_LT(zmax, 0.015 + 0.002);  // settled again: a little rearrangement only
}
