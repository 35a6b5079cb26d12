// A run interrupted (as by Ctrl-C) and resumed from its checkpoint ends
// bit-identical to the same run uninterrupted: every dataset of run.h5
// (outside /h5md and /parameters), the bed file, and every number of the
// summary outside `performance`. One case per kind that steps time: grains
// (a pour), bed (pour, trim, relax; interrupted in the pour and in the
// relax), vacuum, swim (tapered, coupling substeps and an active region:
// the most state) and drag (oscillating).
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>

#include "../recording.hpp"
#include "sandfish/errors.hpp"
#include "sandfish/io/h5.hpp"
#include "sandfish/run/console.hpp"
#include "sandfish/run/runner.hpp"
#include "sandfish/scene/scene.hpp"

using namespace sandfish;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {
const std::string kSrc = SANDFISH_SOURCE_DIR;
const std::string kOut = std::string(SANDFISH_TEST_OUT) + "/resume";

// Every dataset of an HDF5 file outside /h5md and /parameters, as doubles.
std::map<std::string, std::vector<double>> datasets(const std::string& path) {
  io::Handle f = io::open_file(path);
  std::map<std::string, std::vector<double>> out;
  for (const auto& n : io::link_names(f)) {
    if (n.rfind("h5md", 0) == 0 || n.rfind("parameters", 0) == 0) continue;
    const io::Handle obj(H5Oopen(f, n.c_str(), H5P_DEFAULT), H5Oclose);
    if (!obj.valid() || H5Iget_type(obj) != H5I_DATASET) continue;
    const io::Handle type(H5Dget_type(obj), H5Tclose);
    if (H5Tget_class(type) == H5T_STRING) {  // the bed file's scene text
      const std::string text = io::read_string(f, n);
      out[n] = std::vector<double>(text.begin(), text.end());
      continue;
    }
    out[n] = io::read_doubles(f, n);
  }
  return out;
}

json physics(json s) {
  s.erase("performance");
  s.erase("sandfish_version");
  return s;
}

void expect_same_files(const std::string& a, const std::string& b, const std::string& file) {
  const auto A = datasets(a + "/" + file), B = datasets(b + "/" + file);
  ASSERT_EQ(A.size(), B.size()) << file;
  ASSERT_GT(A.size(), 0u) << file;
  for (const auto& [name, va] : A) {
    ASSERT_TRUE(B.count(name)) << file << ": " << name;
    const auto& vb = B.at(name);
    ASSERT_EQ(va.size(), vb.size()) << file << ": " << name;
    EXPECT_EQ(std::memcmp(va.data(), vb.data(), va.size() * sizeof(double)), 0)
        << file << ": " << name << " differs";
  }
}

// Run `s` whole into <case>/whole, and interrupted after each step of
// `stops` then resumed into <case>/resumed; compare.
void check_resume(const std::string& name, const scene::Scene& s,
                  const std::vector<std::uint64_t>& stops) {
  const std::string whole = kOut + "/" + name + "/whole", resumed = kOut + "/" + name + "/resumed";
  fs::remove_all(kOut + "/" + name);
  run::RunOptions opt;
  opt.quiet = true;
  opt.out_dir = whole;
  const json a = run::run_scene(s, opt).summary;
  opt.out_dir = resumed;
  for (const auto stop : stops) {
    opt.interrupt_after_step = stop;
    EXPECT_THROW(run::run_scene(s, opt), Interrupted) << name << " stop " << stop;
    run::reset_interrupt();
    ASSERT_TRUE(fs::exists(resumed + "/checkpoint.h5"));
    ASSERT_FALSE(fs::exists(resumed + "/summary.json"));
    opt.resume = true;
  }
  opt.interrupt_after_step = 0;
  const json b = run::run_scene(s, opt).summary;
  EXPECT_FALSE(fs::exists(resumed + "/checkpoint.h5"));
  EXPECT_EQ(physics(a).dump(1), physics(b).dump(1)) << name;
  expect_same_files(whole, resumed, "run.h5");
  if (fs::exists(whole + "/bed.h5")) expect_same_files(whole, resumed, "bed.h5");
}

const char* kBed = R"(
kind: bed
time: {impact_speed: 0.5, steps_per_contact: 25}
container: {size: [0.04, 0.03, 0.03]}
pour: {diameters: [4.0e-3, 4.5e-3], settle_speed: 0.05, relax_time: 0.005, target_height: 0.02}
output: {thermo_interval: 0.01, observables_interval: 0.001}
)";

// A whole run of `s` into <kOut>/<name>, to find where its phases are.
json probe_run(const std::string& name, const scene::Scene& s) {
  fs::remove_all(kOut + "/" + name);
  run::RunOptions opt;
  opt.quiet = true;
  opt.out_dir = kOut + "/" + name;
  return run::run_scene(s, opt).summary;
}

// The step at which a bed phase ended (summary bed.<key>, a time in s).
std::uint64_t step_at(const json& sum, const char* key) {
  return static_cast<std::uint64_t>(sum["bed"][key].get<double>() /
                                    sum["time"]["dt_s"].get<double>());
}

// The golden regression bed, made in a folder of the calling test's own:
// ctest runs each test as its own process, two at a time in the serial pass
// (scripts/test-serial.sh), and two processes making one shared bed met at
// its run lock.
std::string golden_bed() {
  const std::string out =
      kOut + "/golden_bed_" + ::testing::UnitTest::GetInstance()->current_test_info()->name();
  if (!fs::exists(out + "/bed.h5")) {
    run::RunOptions opt;
    opt.quiet = true;
    opt.out_dir = out;
    run::run_scene(scene::load_scene(kSrc + "/tests/golden/bed.yaml"), opt);
  }
  return out + "/bed.h5";
}
}  // namespace

TEST(Resume, GrainsPour) {
  const auto s = scene::scene_from_text(R"(
kind: grains
time: {duration: 0.03, impact_speed: 0.5, steps_per_contact: 25}
container: {size: [0.03, 0.03, 0.04]}
pour: {count: 300, diameters: [3.0e-3], fractions: [1.0]}
output: {observables_interval: 0.001, thermo_interval: 0.01, snapshot_interval: 0.005}
)",
                                        "grains");
  check_resume("grains", s, {777, 1500});
}

TEST(Resume, BedInPourAndInRelax) {
  const auto s = scene::scene_from_text(kBed, "bed");
  // Measure where the phases are: the whole run's settle time.
  const json sum = probe_run("bed_probe", s);
  const auto settle = step_at(sum, "settle_time_s");
  const auto total = sum["time"]["steps"].get<std::uint64_t>();
  ASSERT_GT(total, settle + 10);
  check_resume("bed", s, {settle / 2 + 3, settle + (total - settle) / 2});
}

// A bed brought to a target packing: interrupted in the pour, in the anneal
// (the friction lowered step by step) and in the rest.
TEST(Resume, BedInPourAnnealAndRest) {
  const auto s = scene::scene_from_text(R"(
kind: bed
time: {impact_speed: 0.5, steps_per_contact: 25}
container: {size: [0.04, 0.04, 0.03]}
pour: {diameters: [4.0e-3, 4.5e-3], settle_speed: 0.05, settle_quantile: 0.99,
       preparation_friction: 0.5, target_volume_fraction: 0.64, target_tolerance: 0.05,
       anneal_rate: 20, relax_time: 0.1}
output: {thermo_interval: 0.01, observables_interval: 0.001}
)",
                                        "bed_target");
  const json sum = probe_run("bed_target_probe", s);
  const auto settle = step_at(sum, "settle_time_s");
  const auto annealed = step_at(sum, "anneal_end_time_s");
  const auto total = sum["time"]["steps"].get<std::uint64_t>();
  ASSERT_GT(annealed, settle + 20);
  ASSERT_GT(total, annealed + 20);
  check_resume(
      "bed_target", s,
      {settle / 2 + 3, settle + (annealed - settle) / 2 + 1, annealed + (total - annealed) / 2});
}

TEST(Resume, Vacuum) {
  const auto s = scene::load_scene(kSrc + "/scenes/vacuum_tapered.yaml", {"time.duration=0.1"});
  check_resume("vacuum", s, {437});
}

TEST(Resume, SwimTaperedSubstepsActiveRegion) {
  const auto s = scene::load_scene(
      kSrc + "/tests/golden/swim.yaml",
      {"bed.file=" + golden_bed(), "swimmer.body=tapered", "swimmer.coupling_substeps=10",
       "swimmer.active_margin=0.02", "swimmer.frequency=25", "time.duration=0.061"});
  // In the held phase, then mid-cycle between two multibody steps.
  check_resume("swim", s, {1203, 5007});
}

TEST(Resume, DragOscillating) {
  const auto s = scene::load_scene(
      kSrc + "/scenes/drag_oscillate.yaml",
      {"bed.file=" + golden_bed(), "drag.scale=0.0005", "drag.position=[0.05,0.025,0]",
       "drag.depth=0.015", "drag.amplitude=0.004", "drag.frequency=25", "time.duration=0.05",
       "time.impact_speed=0.5", "time.steps_per_contact=25", "drag.active_margin=0.02"});
  check_resume("drag", s, {4400});  // while the rod moves (from t = 0.02 s)
}

// A replaying rod's heading and turning rate are recomputed from the
// recording on resume (the checkpoint holds its pose and samples): a rod
// circling and yawing (R = 3 cm at 0.1 m/s, yaw 0.2 rad at 25 Hz on top).
TEST(Resume, DragReplayTurning) {
  const std::string dir = std::string(SANDFISH_TEST_OUT) + "/resume_replay_src";
  std::filesystem::create_directories(dir);
  const double R = 0.03, W = 0.1 / R, Y = 2 * M_PI * 25;
  test::write_recording(
      dir + "/arc.h5",
      test::record(
          0.05, 1e-3, 10, 0.002,
          [&](double t) {
            return test::PathPoint{
                {0.05 + R * std::sin(W * t), 0.025 + R - R * std::cos(W * t), 0.02},
                {R * W * std::cos(W * t), R * W * std::sin(W * t), 0},
                W * t + 0.2 * std::sin(Y * t),
                W + 0.2 * Y * std::cos(Y * t)};
          },
          true));
  const auto s = scene::scene_from_text(fmt::format(R"(
kind: drag
time: {{duration: 0.05, impact_speed: 0.5, steps_per_contact: 25}}
bed: {{file: {}}}
drag: {{scale: 0.0005, motion: replay, kinematics: {}/arc.h5, first_link: 0, start_time: 0.02,
        active_margin: 0.02}}
output: {{observables_interval: 0.001, thermo_interval: 0.01}}
)",
                                                    golden_bed(), dir),
                                        "drag_replay");
  check_resume("drag_replay", s, {4400});
}

// The Hertz-Mindlin law's contact history (contact/laws.hpp) is state too:
// grain-grain and grain-wall springs in a pouring bed (carried across
// rebuilds by grain id, and through the checkpoint), and grain-body springs
// with rolling resistance in a swim.
TEST(Resume, HertzMindlinHistoryInAGrainsPourAndASwim) {
  const auto g = scene::scene_from_text(R"(
kind: grains
time: {duration: 0.03, impact_speed: 0.5, steps_per_contact: 25}
material: {contact_law: hertz_mindlin, rolling_friction: 0.1}
container: {size: [0.03, 0.03, 0.04]}
pour: {count: 300, diameters: [3.0e-3], fractions: [1.0]}
output: {observables_interval: 0.001, thermo_interval: 0.01, snapshot_interval: 0.005}
)",
                                        "grains");
  check_resume("grains_mindlin", g, {1111, 2500});
  const auto s = scene::load_scene(
      kSrc + "/tests/golden/swim.yaml",
      {"bed.file=" + golden_bed(), "material.contact_law=hertz_mindlin",
       "material.rolling_friction=0.1", "swimmer.coupling_substeps=10",
       "swimmer.active_margin=0.02", "swimmer.frequency=25", "time.duration=0.061"});
  check_resume("swim_mindlin", s, {5007});
}

namespace {
scene::Scene small_grains(double duration) {
  return scene::scene_from_text(fmt::format(R"(
kind: grains
time: {{duration: {}, impact_speed: 0.5, steps_per_contact: 25}}
container: {{size: [0.02, 0.02, 0.03]}}
pour: {{count: 40, diameters: [3.0e-3], fractions: [1.0]}}
output: {{observables_interval: 0.001, thermo_interval: 0.01}}
)",
                                            duration),
                                "grains");
}
std::string hostname() {
  char h[256] = {};
  ::gethostname(h, sizeof h - 1);
  return h;
}
}  // namespace

TEST(ResumeRefusals, NoCheckpointFinishedRunOrAStopBeforeTheCheckpoint) {
  const std::string dir = kOut + "/refusals";
  fs::remove_all(dir);
  run::RunOptions opt;
  opt.quiet = true;
  opt.out_dir = dir;
  opt.resume = true;
  // Nothing to resume: refused, not silently started from t = 0.
  EXPECT_THROW(run::run_scene(small_grains(0.01), opt), UsageError);
  // A finished run: refused, naming it.
  opt.resume = false;
  opt.overwrite = true;  // the refused resume left its log
  run::run_scene(small_grains(0.01), opt);
  opt.resume = true;
  try {
    run::run_scene(small_grains(0.01), opt);
    ADD_FAILURE() << "resumed a finished run";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("finished run"), std::string::npos) << e.what();
  }
  // A checkpoint past the new end: refused, naming time.duration.
  opt.resume = false;
  opt.interrupt_after_step = 1000;
  EXPECT_THROW(run::run_scene(small_grains(0.02), opt), Interrupted);
  opt.interrupt_after_step = 0;
  opt.resume = true;
  try {
    run::run_scene(small_grains(0.001), opt);
    ADD_FAILURE() << "resumed past the end";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("time.duration"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(run::run_scene(small_grains(0.02), opt));  // a longer run goes on
}

TEST(ResumeRefusals, LockOfADeadProcessIsTakenOverALiveOneIsNot) {
  const std::string dir = kOut + "/lock";
  fs::remove_all(dir);
  fs::create_directories(dir);
  // A pid that is certainly gone: a child that has exited and been reaped.
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);
  std::ofstream(dir + "/run.lock") << hostname() << " " << child << "\n";
  run::RunOptions opt;
  opt.quiet = true;
  opt.out_dir = dir;
  EXPECT_NO_THROW(run::run_scene(small_grains(0.002), opt));
  EXPECT_FALSE(fs::exists(dir + "/run.lock"));
  // This process is alive: its lock holds.
  std::ofstream(dir + "/run.lock") << hostname() << " " << ::getpid() << "\n";
  EXPECT_THROW(run::run_scene(small_grains(0.002), opt), IoError);
  fs::remove(dir + "/run.lock");
}

TEST(Results, NameThatIsNotUtf8StillWritesTheSummary) {
  // A Latin-1 name (0xE9): the summary is written, the byte replaced, and
  // the run's results are not lost at its end.
  const std::string dir = kOut + "/latin1";
  fs::remove_all(dir);
  auto s = small_grains(0.002);
  s.name = "caf\xe9";
  run::RunOptions opt;
  opt.quiet = true;
  opt.out_dir = dir;
  ASSERT_NO_THROW(run::run_scene(s, opt));
  std::ifstream f(dir + "/summary.json");
  const json j = json::parse(f);
  EXPECT_EQ(j["name"].get<std::string>(), "caf\xef\xbf\xbd");  // U+FFFD
  EXPECT_TRUE(fs::exists(dir + "/run.h5"));
}
