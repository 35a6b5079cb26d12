// Scene files: every bad scene gets its precise error; good scenes, `base:`
// and `--set` resolve to the expected values; the reference page matches
// the schema.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "sandfish/errors.hpp"
#include "sandfish/io/grainfile.hpp"
#include "sandfish/run/setup.hpp"
#include "sandfish/scene/scene.hpp"
#include "sandfish/scene/schema.hpp"

namespace fs = std::filesystem;
using namespace sandfish;

namespace {
const std::string kSrc = SANDFISH_SOURCE_DIR;

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size()))
    s.replace(p, from.size(), to);
  return s;
}

// The error a scene produces when loaded and checked as `sandfish check` does.
std::string error_of(const std::string& path, const std::vector<std::string>& sets = {}) {
  try {
    scene::Scene s = scene::load_scene(path, sets);
    run::choose_time_step(s, run::smallest_radius(s));
  } catch (const SceneError& e) {
    return e.what();
  }
  return "(no error)";
}
}  // namespace

TEST(BadScenes, EachGetsItsExactError) {
  const fs::path dir = fs::path(kSrc) / "tests/scenes/bad";
  int n = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string path = entry.path().string();
    std::ifstream in(path);
    std::string first;
    std::getline(in, first);
    ASSERT_EQ(first.rfind("# expect: ", 0), 0u) << path << " lacks an '# expect:' first line";
    std::string want = replace_all(first.substr(10), "{file}", path);
    want = replace_all(want, "{dir}", dir.string());
    EXPECT_EQ(error_of(path), want) << path;
    ++n;
  }
  EXPECT_GE(n, 15);
}

TEST(GoodScenes, BaseMergesParentAndChildWins) {
  const auto s = scene::load_scene(kSrc + "/tests/scenes/good/base_child.yaml");
  EXPECT_EQ(s.seed, 9u);                       // child
  EXPECT_DOUBLE_EQ(s.time.duration, 0.02);     // child
  EXPECT_DOUBLE_EQ(s.time.impact_speed, 0.5);  // parent
  EXPECT_DOUBLE_EQ(s.container[0], 0.02);      // parent
  EXPECT_DOUBLE_EQ(s.material.density, 2470);  // default
  EXPECT_DOUBLE_EQ(s.material.k, 2e6);
  EXPECT_DOUBLE_EQ(s.material.G_n, 15);
  EXPECT_DOUBLE_EQ(s.material.mu_pp, 0.10);
  EXPECT_DOUBLE_EQ(s.material.mu_bp, 0.27);
  EXPECT_EQ(s.name, "base_child");
  ASSERT_TRUE(s.grains);
  EXPECT_EQ(s.grains->positions.size(), 1u);
  EXPECT_FALSE(s.pour);
  EXPECT_FALSE(s.time.dt);  // auto
}

TEST(GoodScenes, SetOverridesPassValidation) {
  const std::string p = kSrc + "/tests/scenes/good/base_child.yaml";
  const auto s = scene::load_scene(p, {"material.k=5e6", "gravity=[0, 0, -1]", "time.dt=1e-6"});
  EXPECT_DOUBLE_EQ(s.material.k, 5e6);
  EXPECT_DOUBLE_EQ(s.gravity[2], -1);
  ASSERT_TRUE(s.time.dt);
  EXPECT_DOUBLE_EQ(*s.time.dt, 1e-6);
  EXPECT_EQ(error_of(p, {"material.kk=1"}),
            "--set material.kk=1: material.kk: unknown key; did you mean 'k'? (valid keys in "
            "'material': density, k, G_n, mu_pp, mu_pw, mu_bp, slip_kappa, contact_law, "
            "poisson_ratio, rolling_friction)");
  EXPECT_EQ(
      error_of(p, {"material.k=-1"}),
      "--set material.k=-1: material.k: must be >= 1 and <= 1e+11, got -1 (from hydrogel beads "
      "to diamond spheres of millimetres)");
  EXPECT_EQ(error_of(p, {"material.k"}), "--set material.k: expected --set key.path=value");
  // A null override removes a section: the grains go, so the scene has no source.
  EXPECT_NE(error_of(p, {"grains="}).find("needs exactly one grain source"), std::string::npos);
}

TEST(GoodScenes, BaseCycleIsRefused) {
  const fs::path dir = fs::path(SANDFISH_TEST_OUT) / "cycle";
  fs::create_directories(dir);
  std::ofstream(dir / "a.yaml") << "base: b.yaml\nkind: grains\n";
  std::ofstream(dir / "b.yaml") << "base: a.yaml\n";
  const std::string e = error_of((dir / "a.yaml").string());
  EXPECT_NE(e.find("'base:' chain loops back"), std::string::npos) << e;
}

TEST(GoodScenes, ResolvedSceneRoundTrips) {
  // The resolved YAML stored in outputs loads back to the same scene.
  const auto s = scene::load_scene(kSrc + "/tests/scenes/good/base_child.yaml");
  const auto again = scene::scene_from_text(s.resolved_yaml, "resolved");
  EXPECT_EQ(again.resolved_yaml, s.resolved_yaml);
}

TEST(GoodScenes, ShippedScenesAreValid) {
  // Swimming and drag scenes load a bed (RFT-along and replay scenes a swim run) that
  // another scene writes under runs/, absent on a fresh clone: those scenes
  // are validated with the file pointed at a small bed this test writes, so
  // every other key of every shipped scene is still checked.
  const fs::path dir = fs::path(SANDFISH_TEST_OUT) / "shipped";
  fs::create_directories(dir);
  const std::string bed = (dir / "bed.h5").string();
  io::GrainFile f;
  f.format = "sandfish-bed-1";
  f.phase = "bed";
  f.container = {0.35, 0.15, 0.10};
  f.density = 2470;
  for (int i = 0; i < 4; ++i)
    f.grains.add(0.01 + 0.004 * i, 0.01, 0.0016, 0.0015 + 0.0002 * (i % 2));
  io::write_grain_file(bed, f);
  int n = 0, files = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(kSrc) / "scenes")) {
    if (entry.path().extension() != ".yaml") continue;
    ++files;
    // Each input under runs/ in turn (a replay reads a bed and a swim run).
    std::vector<std::string> sets;
    std::string e = error_of(entry.path().string());
    for (bool more = true; more;) {
      more = false;
      for (const char* key : {"bed.file", "rft.kinematics", "drag.kinematics"})
        if (e.find(std::string(key) + ": file '../runs/") != std::string::npos) {
          sets.push_back(std::string(key) + "=" + bed);
          e = error_of(entry.path().string(), sets);
          more = true;
        }
    }
    EXPECT_EQ(e, "(no error)") << entry.path();
    ++n;
  }
  EXPECT_EQ(n, files);
  EXPECT_GE(files, 17);
}

TEST(Schema, ReferencePageMatchesSchema) {
  std::ifstream in(kSrc + "/docs/scene-reference.md");
  ASSERT_TRUE(in) << "docs/scene-reference.md is missing; run `sandfish schema > "
                     "docs/scene-reference.md`";
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), scene::schema_markdown(scene::scene_schema()))
      << "docs/scene-reference.md is out of date: run `build/sandfish schema > "
         "docs/scene-reference.md`";
}

TEST(Schema, EveryFieldIsDocumentedWithDefaultOrRequired) {
  std::function<void(const scene::Field&, const std::string&)> walk = [&](const scene::Field& f,
                                                                          const std::string& p) {
    for (const auto& c : f.fields) {
      const std::string cp = p.empty() ? c.key : p + "." + c.key;
      EXPECT_FALSE(c.doc.empty()) << cp << " has no documentation";
      if (c.type == scene::Type::Map)
        walk(c, cp);
      else
        EXPECT_TRUE(c.required || !c.def.empty() || c.type == scene::Type::Path ||
                    c.type == scene::Type::OutPath)
            << cp;
    }
  };
  walk(scene::scene_schema(), "");
}

TEST(Schema, NearestSuggestsCloseWordsOnly) {
  EXPECT_EQ(scene::nearest("swimer", {"swimmer", "seed"}), "swimmer");
  EXPECT_EQ(scene::nearest("xyzzy", {"swimmer", "seed"}), "");
}

// A checkpoint may be continued with new stop criteria and output settings,
// never with different physics.
TEST(Resume, OnlyStopCriteriaAndOutputMayChange) {
  const std::string scene = kSrc + "/scenes/bed_paper.yaml";
  const std::string old_yaml = scene::load_scene(scene).resolved_yaml;
  EXPECT_EQ(scene::resume_conflict(old_yaml, scene::load_scene(scene)), "");
  EXPECT_EQ(scene::resume_conflict(
                old_yaml, scene::load_scene(scene, {"pour.settle_quantile=0.999",
                                                    "output.thermo_interval=0.1", "threads=1"})),
            "");
  EXPECT_EQ(scene::resume_conflict(old_yaml, scene::load_scene(scene, {"material.k=3e6"})),
            "material.k");
  // The same number written another way (an older version printed 0.10) is no change.
  EXPECT_EQ(scene::resume_conflict(old_yaml, scene::load_scene(scene, {"material.mu_pp=0.100"})),
            "");
  EXPECT_EQ(scene::resume_conflict(old_yaml, scene::load_scene(scene, {"seed=2"})), "seed");
  EXPECT_EQ(
      scene::resume_conflict(old_yaml, scene::load_scene(scene, {"container.size=[0.3,0.15,0.1]"})),
      "container.size");
}

TEST(BadScenes, TimeStepsThatCannotRunAreRefused) {
  // A zero, vanishing or enormous step, or one no run could take in a
  // lifetime, is refused before the run with the keys that set it.
  const std::string p = kSrc + "/scenes/falling_grains.yaml";
  auto has = [](const std::string& e, const char* what) {
    return e.find(what) != std::string::npos;
  };
  EXPECT_TRUE(has(error_of(p, {"time.dt=0"}), "time.dt: the time step is 0 s"));
  EXPECT_TRUE(has(error_of(p, {"time.dt=1e-300"}), "steps of 1e-300 s"));
  // (Each key's own range refuses 1e300 and 1e-300 first: these stay inside.)
  EXPECT_TRUE(has(error_of(p, {"time.duration=1e5", "time.dt=1e-6"}), "shorten time.duration"));
  EXPECT_TRUE(has(error_of(p, {"time.impact_speed=1e-300"}), "longer than the whole run"));
  EXPECT_TRUE(has(error_of(p, {"time.impact_speed=1e-300"}), "time.impact_speed"));
  EXPECT_EQ(error_of(p), "(no error)");
}

TEST(GoodScenes, RunNamesMakeOneSafeFolder) {
  // The default folder is runs/<name> with the name as one path component.
  auto dir = [](const std::string& name) {
    return scene::scene_from_text(
               "kind: grains\nname: \"" + name + "\"\ngrains: {positions: [[0.01, 0.01, 0.01]]}\n",
               "inline")
        .output.dir;
  };
  EXPECT_EQ(dir("plain-name_1.5"), "runs/plain-name_1.5");
  EXPECT_EQ(dir("../../x"), "runs/.._.._x");
  EXPECT_EQ(dir("a/b c"), "runs/a_b_c");
  EXPECT_EQ(dir(".."), "runs/scene");
}

TEST(GoodScenes, AnArchivedRunsStudyFolderReadsAsTheArchive) {
  // scripts/study_archive.py writes the packed study's folder as {study}.
  // In the committed archive the scene's bed.file is then the archived bed.
  const std::string root = kSrc + "/results/swim_paper_settings";
  const std::string run = root +
                          "/swims/steps_per_contact=25,coupling_substeps=1,"
                          "active_margin=0.02/seed1";
  ASSERT_TRUE(fs::exists(run + "/ARCHIVED.json")) << run;
  const auto s = scene::load_scene(run + "/scene.yaml");
  ASSERT_TRUE(s.bed);
  EXPECT_EQ(s.bed->file, root + "/beds/base/seed1/bed.h5");
  EXPECT_TRUE(fs::is_regular_file(s.bed->file));
  EXPECT_EQ(s.output.dir, run);
  // Another archive: the nearest folder above with an index.json.
  const fs::path other = fs::path(SANDFISH_TEST_OUT) / "archive_token";
  fs::remove_all(other);
  fs::create_directories(other / "outer" / "inner" / "swims" / "a");
  std::ofstream(other / "outer" / "index.json") << "{}\n";
  std::ofstream(other / "outer" / "inner" / "index.json") << "{}\n";
  const fs::path here = other / "outer" / "inner" / "swims" / "a";
  std::ofstream(here / "ARCHIVED.json") << "{}\n";
  fs::copy_file(run + "/scene.yaml", here / "scene.yaml");
  fs::create_directories(other / "outer" / "inner" / "beds" / "base" / "seed1");
  fs::create_symlink(root + "/beds/base/seed1/bed.h5",
                     other / "outer" / "inner" / "beds" / "base" / "seed1" / "bed.h5");
  const auto t = scene::load_scene((here / "scene.yaml").string());
  EXPECT_EQ(t.bed->file, (other / "outer" / "inner").string() + "/beds/base/seed1/bed.h5");
  // Without ARCHIVED.json beside it, the scene is in no archive: refused at
  // the first value holding the token, with the key and the way out.
  fs::remove(here / "ARCHIVED.json");
  const std::string e = error_of((here / "scene.yaml").string());
  EXPECT_EQ(e.rfind((here / "scene.yaml").string() + ":8:9: bed.file: '{study}' stands for", 0), 0u)
      << e;
  EXPECT_NE(e.find("study_archive.py restore ARCHIVE FOLDER"), std::string::npos) << e;
}
