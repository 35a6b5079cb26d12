// Rod drag end to end (kind `drag`) in a small bed of coarse grains
// (tests/golden/bed.yaml: 14 x 5 x 3.5 cm of 4 mm grains) with a half-size
// square rod (0.8 x 0.8 x 2 cm): the long faces' broadside force exceeds their
// axial force several-fold, and the broadside force grows with depth (paper Fig. 2 and
// the depth experiment; the granular pressure grows with depth).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>

#include "../recording.hpp"
#include "sandfish/errors.hpp"
#include "sandfish/io/h5.hpp"
#include "sandfish/io/h5md.hpp"
#include "sandfish/run/drag_kind.hpp"
#include "sandfish/run/recorded.hpp"
#include "sandfish/run/runner.hpp"
#include "sandfish/scene/scene.hpp"

using namespace sandfish;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {
const std::string kSrc = SANDFISH_SOURCE_DIR;

// A run of the drag scene below with `extra` (YAML lines under drag:) in out/name.
json run_drag(const std::string& out, const std::string& name, const std::string& bed,
              const std::string& extra) {
  const auto s = scene::scene_from_text(fmt::format(R"(
kind: drag
time: {{duration: 0.17, impact_speed: 0.5, steps_per_contact: 25}}
bed: {{file: {}}}
drag:
  scale: 0.0005
  position: [0.05, 0.025, 0]
  start_time: 0.02
  active_margin: 0.02
{}
output: {{observables_interval: 0.01, thermo_interval: 0.1}}
)",
                                                    bed, extra),
                                        "drag");
  run::RunOptions opt;
  opt.quiet = true;
  opt.out_dir = out + "/" + name;
  return run::run_scene(s, opt).summary;
}

// A clean folder `out` with the swim regression test's small bed in it.
std::string fresh_bed(const std::string& out) {
  fs::remove_all(out);
  run::RunOptions opt;
  opt.quiet = true;
  opt.out_dir = out + "/bed";
  run::run_scene(scene::load_scene(kSrc + "/tests/golden/bed.yaml"), opt);
  return out + "/bed/bed.h5";
}

json drag(const std::string& out, const std::string& bed, double angle, double depth) {
  const json sum =
      run_drag(out, fmt::format("drag_{}_{}", angle, depth), bed,
               fmt::format("  speed: 0.1\n  angle_deg: {}\n  depth: {}", angle, depth));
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
  const std::string bed = fresh_bed(out);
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
  // Of the caps' axial force the leading one carries it all: the rear face
  // trails in the rod's wake (measured -0.0007 N of 0.066 N; bound 10 %).
  EXPECT_LT(std::abs(axial["tail_cap_F_axial_n"].get<double>()),
            0.1 * axial["end_caps"]["F_par_n"].get<double>());
  // Deeper, more pressure, more drag.
  EXPECT_GT(deep["drag_n"].get<double>(), 1.3 * broad["drag_n"].get<double>());
}

// Replay (drag.motion: replay): a rod follows a recorded swim's segments.
namespace {
using test::PathPoint;
using test::record;
using test::write_recording;

// A circle of radius R at angular speed W, heading along the tangent.
PathPoint circle(double t, double R, double W) {
  return {{R * std::sin(W * t), -R * std::cos(W * t), 0.01},
          {R * W * std::cos(W * t), R * W * std::sin(W * t), 0},
          W * t,
          W};
}
}  // namespace

// The replayed path between samples against the closed form of a body
// turning on a circle (R = 2 cm, once a second) while its heading yaws about
// the tangent by 0.3 rad at 4 Hz, sampled every 1 ms as a swim is. Cubic
// Hermite with the recorded velocities as slopes errs by at most
// h^4 max|f^(4)| / 384: 2e-12 m in position (bound 1e-10 m) and 3e-10 rad in
// heading (bound 1e-9 rad), O(h^3) in the rates (bounds 1e-6 m/s, 1e-5
// rad/s). Without recorded angular velocities the heading's rate comes from
// central differences, error h^2 max|theta^(3)| / 6 = 7.9e-4 rad/s (bound
// 1.6e-3), and the heading built on those slopes stays within 3e-7 rad.
TEST(DragReplay, TrackFollowsAYawingCircleBetweenSamples) {
  const double R = 0.02, W = 2 * M_PI, a = 0.3, Y = 2 * M_PI * 4, h = 1e-3;
  auto at = [&](double t) {
    PathPoint p = circle(t, R, W);
    p.theta += a * std::sin(Y * t);
    p.omega += a * Y * std::cos(Y * t);
    return p;
  };
  for (bool with_omega : {true, false}) {
    const run::RecordedSwim r = record(0.25, h, 10, 0.002, at, with_omega);
    const run::PlanarTrack tr = run::track_of(r, 0, 9);
    double ec = 0, ev = 0, eth = 0, ew = 0;
    for (int i = 0; i < 2000; ++i) {
      const double t = 0.01 + 0.23 * i / 1999.0;
      const auto q = tr.at(t);
      const PathPoint e = at(t);
      for (int d = 0; d < 3; ++d) {
        ec = std::max(ec, std::abs(q.c[d] - e.c[d]));
        ev = std::max(ev, std::abs(q.v[d] - e.v[d]));
      }
      eth = std::max(eth, std::abs(q.theta - e.theta));
      ew = std::max(ew, std::abs(q.omega - e.omega));
    }
    std::printf(
        "omega recorded %d: |c| %.3g m, |v| %.3g m/s, |theta| %.3g rad, |omega| %.3g "
        "rad/s\n",
        with_omega, ec, ev, eth, ew);
    EXPECT_LT(ec, 1e-10);
    EXPECT_LT(ev, 1e-6);
    EXPECT_LT(eth, with_omega ? 1e-9 : 3e-7);
    EXPECT_LT(ew, with_omega ? 1e-5 : 1.6e-3);
  }
}

// End to end in the small bed: a replay of a straight recording at constant
// speed along the rod's axis is the constant-speed rod (the same poses to
// rounding, so the same drags until the bed's chaos amplifies that), and a replay that
// turns (a circle of R = 3 cm at 0.1 m/s, the heading along it, the rod
// turning 29 degrees) closes the energy account as the constant path does
// (the layer's input work is F . v at the contacts, so velocities that did
// not match the poses' motion would leave a residual; bound 1 %).
TEST(DragReplay, StraightReplayIsTheConstantRodAndATurnConservesEnergy) {
  const std::string out = std::string(SANDFISH_TEST_OUT) + "/drag_replay";
  const std::string bed = fresh_bed(out);
  const json constant =
      run_drag(out, "constant", bed, "  speed: 0.1\n  angle_deg: 0\n  depth: 0.01");
  // Where the constant rod started (its centre; the square rod's COM is mid-length).
  const auto p0 = io::read_doubles(io::open_file(out + "/constant/run.h5").get(),
                                   "/observables/rod/position/value");
  const double x0 = p0[0], y0 = p0[1], z0 = p0[2];
  const run::RecordedSwim straight = record(
      0.16, 1e-3, 10, 0.002,
      [&](double t) {
        return PathPoint{{x0 + 0.1 * t, y0, z0}, {0.1, 0, 0}, 0, 0};
      },
      true);
  write_recording(out + "/straight.h5", straight);
  const json replay = run_drag(out, "replay", bed,
                               fmt::format("  motion: replay\n  kinematics: {}/straight.h5\n"
                                           "  first_link: 0\n  last_link: -1",
                                           out));
  // The same motion to rounding (positions 1e-17 m apart): the drags agree
  // until the bed's chaos amplifies that (measured 1e-7 relative at 0.04 s,
  // 2 % at 0.07 s; bound 1e-4 up to 0.045 s); the window means then differ
  // as two beds' do (measured 4.3 %).
  const auto series = [&](const std::string& run) {
    const io::Handle f = io::open_file(out + "/" + run + "/run.h5");
    return std::pair{io::read_doubles(f.get(), "/observables/rod/drag/time"),
                     io::read_doubles(f.get(), "/observables/rod/drag/value")};
  };
  const auto [tc, fc] = series("constant");
  const auto [tr, fr] = series("replay");
  ASSERT_EQ(tc, tr);
  int compared = 0;
  for (std::size_t i = 0; i < tc.size(); ++i)
    if (tc[i] > 0.0201 && tc[i] < 0.045) {
      EXPECT_GT(fc[i], 0);
      EXPECT_NEAR(fr[i], fc[i], 1e-4 * fc[i]) << "t = " << tc[i];
      ++compared;
    }
  EXPECT_GE(compared, 2);
  const double dc = constant["drag"]["drag_n"].get<double>();
  const double dr = replay["drag"]["drag_n"].get<double>();
  std::printf("constant %.6g N, straight replay %.6g N (%.3g %%); its source head drag %.3g N\n",
              dc, dr, 100 * (dr / dc - 1), replay["drag"]["source_head_drag_n"].get<double>());
  EXPECT_LT(std::abs(dr / dc - 1), 0.15);
  EXPECT_NEAR(replay["drag"]["path_speed_m_s"].get<double>(), 0.1, 1e-9);
  EXPECT_DOUBLE_EQ(replay["drag"]["source_head_drag_n"].get<double>(), 0.25);

  const double R = 0.03, W = 0.1 / R;
  const run::RecordedSwim arc = record(
      0.16, 1e-3, 10, 0.002,
      [&](double t) {
        PathPoint p = circle(t, R, W);
        p.c = {x0 + p.c[0], y0 + R + p.c[1], z0};
        return p;
      },
      true);
  write_recording(out + "/arc.h5", arc);
  const json turn =
      run_drag(out, "turn", bed,
               fmt::format("  motion: replay\n  kinematics: {}/arc.h5\n  first_link: 0", out));
  std::printf("turn: drag %.4g N, energy %s\n", turn["drag"]["drag_n"].get<double>(),
              turn["energy"].dump().c_str());
  EXPECT_GT(turn["energy"]["input_work_j"].get<double>(), 0);
  EXPECT_LT(std::abs(turn["energy"]["residual"].get<double>()), 0.01);
  EXPECT_GT(turn["drag"]["drag_n"].get<double>(), 0.5 * dc);

  // A replay past the recording's end is refused, naming time.duration.
  const std::string too_long = fmt::format(R"(
kind: drag
time: {{duration: 0.5}}
bed: {{file: {}}}
drag: {{motion: replay, kinematics: {}/straight.h5, first_link: 0}}
)",
                                           bed, out);
  run::RunOptions opt;
  opt.quiet = true;
  opt.out_dir = out + "/too_long";
  try {
    run::run_scene(scene::scene_from_text(too_long, "too_long"), opt);
    ADD_FAILURE() << "a replay past the recording ran";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("time.duration"), std::string::npos) << e.what();
  }
}
