// Rod drag end to end (kind `drag`) in a small bed of coarse grains
// (tests/golden/bed.yaml: 14 x 5 x 3.5 cm of 4 mm grains) with a half-size
// square rod (0.8 x 0.8 x 2 cm): the long faces' broadside force exceeds their
// axial force several-fold, and the broadside force grows with depth (paper Fig. 2 and
// the depth experiment; the granular pressure grows with depth).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "sandfish/run/runner.hpp"
#include "sandfish/scene/scene.hpp"

using namespace sandfish;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {
const std::string kSrc = SANDFISH_SOURCE_DIR;

json drag(const std::string& out, const std::string& bed, double angle, double depth) {
  const auto s = scene::scene_from_text(fmt::format(R"(
kind: drag
time: {{duration: 0.17, impact_speed: 0.5, steps_per_contact: 25}}
bed: {{file: {}}}
drag:
  scale: 0.0005
  position: [0.05, 0.025, 0]
  speed: 0.1
  angle_deg: {}
  depth: {}
  start_time: 0.02
  active_margin: 0.02
output: {{observables_interval: 0.01, thermo_interval: 0.1}}
)",
                                                    bed, angle, depth),
                                        "drag");
  run::RunOptions opt;
  opt.quiet = true;
  opt.out_dir = fmt::format("{}/drag_{}_{}", out, angle, depth);
  const json sum = run::run_scene(s, opt).summary;
  json d = sum["drag"];
  std::printf("energy: %s\n", sum["energy"].dump().c_str());
  // The rod's work goes into the medium's energy and its dissipation: the
  // account closes to the integrator's first-order error (measured 0.24-0.32 %
  // at this run's 25 steps per contact; bound 1 %).
  EXPECT_GT(sum["energy"]["input_work_j"].get<double>(), 0);
  EXPECT_LT(std::abs(sum["energy"]["residual"].get<double>()), 0.01);
  std::printf(
      "psi %g deg, depth %g m: drag %.4g N (long faces perp %.4g, par %.4g; caps par %.4g)\n",
      angle, depth, d["drag_n"].get<double>(), d["long_faces"]["F_perp_n"].get<double>(),
      d["long_faces"]["F_par_n"].get<double>(), d["end_caps"]["F_par_n"].get<double>());
  return d;
}
}  // namespace

TEST(Drag, BroadsideExceedsAxialAndGrowsWithDepth) {
  const std::string out = std::string(SANDFISH_TEST_OUT) + "/drag";
  fs::remove_all(out);
  run::RunOptions opt;
  opt.quiet = true;
  opt.out_dir = out + "/bed";
  run::run_scene(scene::load_scene(kSrc + "/tests/golden/bed.yaml"), opt);
  const std::string bed = out + "/bed/bed.h5";
  const json broad = drag(out, bed, 90, 0.010);
  const json axial = drag(out, bed, 0, 0.010);
  const json deep = drag(out, bed, 90, 0.020);
  // The long faces' laws (paper eq. 3, body): pushed broadside they resist
  // several-fold more than rubbed along their length (Table 2: C_S / C_F =
  // 5.57 / 2.30 at the extremes). Measured 6.5x here; bound 3x.
  EXPECT_GT(broad["long_faces"]["F_perp_n"].get<double>(),
            3 * axial["long_faces"]["F_par_n"].get<double>());
  // Broadside the long faces carry the force, along the axis mostly the caps:
  // measured 0.16 N against 0.11 N for this short rod (caps 0.64 cm^2 of its
  // 1.6 cm^2 broadside area; the head law is the stronger one).
  EXPECT_GT(broad["drag_n"].get<double>(), axial["drag_n"].get<double>());
  EXPECT_GT(axial["end_caps"]["F_par_n"].get<double>(),
            axial["long_faces"]["F_par_n"].get<double>());
  // Deeper, more pressure, more drag.
  EXPECT_GT(deep["drag_n"].get<double>(), 1.3 * broad["drag_n"].get<double>());
}
