// Planning a study: points, seeds, folders, inputs, validation with file
// and line, the change check, and the aggregation of finished runs' numbers
// against values computed here (src/sandfish/study/).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "sandfish/errors.hpp"
#include "sandfish/io/grainfile.hpp"
#include "sandfish/study/aggregate.hpp"
#include "sandfish/study/study.hpp"

using namespace sandfish;
using namespace sandfish::study;
namespace fs = std::filesystem;

namespace {
const std::string kGolden = std::string(SANDFISH_SOURCE_DIR) + "/tests/golden/";

std::string out_dir(const std::string& name) {
  const std::string d = std::string(SANDFISH_TEST_OUT) + "/study/" + name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string two_stage_text(const std::string& out, const std::string& swim_extra = "") {
  return "name: t\noutput: " + out +
         "\nseeds: [3, 5]\nstages:\n"
         "  - name: beds\n    scene: " +
         kGolden +
         "bed.yaml\n"
         "  - name: swims\n    scene: " +
         kGolden +
         "swim.yaml\n"
         "    inputs: {bed.file: beds/bed.h5}\n"
         "    grid: {swimmer.body: [uniform, tapered], swimmer.frequency: [4, 8]}\n"
         "    zip: {swimmer.depth: [0.004, 0.006], swimmer.a_over_lambda: [0.2, 0.3]}\n" +
         swim_extra;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const SceneError& e) {
    return e.what();
  }
  return "(no error)";
}

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}
}  // namespace

TEST(StudyPlan, PointsSeedsFoldersAndInputs) {
  const std::string out = out_dir("plan");
  const Plan p = plan_study(study_from_text(two_stage_text(out), "inline.yaml"));
  // beds: 1 point x 2 seeds; swims: (2 x 2 grid) x 2 zip rows x 2 seeds.
  ASSERT_EQ(p.runs.size(), 2u + 16u);
  const auto& pts = p.study.stages[1].points;
  ASSERT_EQ(pts.size(), 8u);
  EXPECT_EQ(p.runs[0].id, "beds/base/seed3");
  EXPECT_EQ(p.runs[1].id, "beds/base/seed5");
  // The first grid key varies slowest, the zip rows fastest.
  EXPECT_EQ(pts[0].label, "body=uniform,frequency=4,depth=0.004,a_over_lambda=0.2");
  EXPECT_EQ(pts[1].label, "body=uniform,frequency=4,depth=0.006,a_over_lambda=0.3");
  EXPECT_EQ(pts[7].label, "body=tapered,frequency=8,depth=0.006,a_over_lambda=0.3");
  for (const auto& r : p.runs) {
    EXPECT_EQ(r.state, RunState::New);
    EXPECT_NE(r.scene_yaml.find("seed: " + std::to_string(*r.seed)), std::string::npos);
    if (r.stage != 1) continue;
    ASSERT_EQ(r.needs.size(), 1u);
    EXPECT_EQ(p.runs[r.needs[0]].seed, r.seed);  // each swim reads the bed of its seed
    EXPECT_TRUE(r.pending_inputs);
    EXPECT_NE(r.scene_yaml.find("file: " + p.runs[r.needs[0]].dir + "/bed.h5"), std::string::npos);
    EXPECT_EQ(r.kind, "swim");
    // The cost estimate takes the bed's grains (~3,600) from the bed run.
    EXPECT_NEAR(r.est_grains, p.runs[0].est_grains, 1e-9);
    EXPECT_GT(r.est_seconds, 0);
  }
}

// A stage may run some of the study's seeds (one bed per point of a costly
// sweep): its runs read the beds of those seeds; a seed the study does not
// pour is refused at its line, naming the seeds there are.
TEST(StudyPlan, StageSeedsAreASubsetOfTheStudys) {
  const std::string out = out_dir("stage_seeds");
  const Plan p = plan_study(study_from_text(two_stage_text(out, "    seeds: [5]\n"), "s.yaml"));
  ASSERT_EQ(p.runs.size(), 2u + 8u);  // both beds, the 8 swim points in seed 5's bed only
  for (const auto& r : p.runs) {
    if (r.stage != 1) continue;
    EXPECT_EQ(*r.seed, 5u);
    EXPECT_EQ(r.id.substr(r.id.size() - 6), "/seed5");
    ASSERT_EQ(r.needs.size(), 1u);
    EXPECT_EQ(p.runs[r.needs[0]].id, "beds/base/seed5");
  }
  const std::string bad =
      error_of([&] { study_from_text(two_stage_text(out, "    seeds: [3, 4]\n"), "s.yaml"); });
  EXPECT_NE(
      bad.find("s.yaml:12:16: stages[1].seeds: seed 4 is not one of the study's seeds (3, 5)"),
      std::string::npos)
      << bad;
  const std::string twice =
      error_of([&] { study_from_text(two_stage_text(out, "    seeds: [3, 3]\n"), "s.yaml"); });
  EXPECT_NE(twice.find("seed 3 is listed twice"), std::string::npos) << twice;
}

TEST(StudyPlan, ErrorsNameLineAndKey) {
  const std::string out = out_dir("errors");
  auto err = [&](const std::string& extra) {
    return error_of([&] { plan_study(study_from_text(two_stage_text(out, extra), "s.yaml")); });
  };
  // A misspelt scene key, with the nearest one.
  EXPECT_NE(err("    set: {swimmer.frequncy: 3}\n")
                .find("s.yaml:12:11: stages[1].set.swimmer.frequncy: not a scene key; did you mean "
                      "'swimmer.frequency'"),
            std::string::npos)
      << err("    set: {swimmer.frequncy: 3}\n");
  // A value the scene schema refuses, named at the study file's line.
  const std::string bad = err("    set: {time.duration: -1}\n");
  EXPECT_NE(bad.find("s.yaml:12:"), std::string::npos) << bad;
  EXPECT_NE(bad.find("time.duration"), std::string::npos) << bad;
  EXPECT_NE(bad.find("study stage 'swims'"), std::string::npos) << bad;
  // An input from a stage that is not earlier.
  const std::string in = error_of([&] {
    study_from_text("stages:\n  - name: a\n    scene: " + kGolden +
                        "swim.yaml\n    inputs: {bed.file: later/bed.h5}\n",
                    "s.yaml");
  });
  EXPECT_NE(in.find("s.yaml:4:24: stages[0].inputs.bed.file: no earlier stage is named 'later'"),
            std::string::npos)
      << in;
  // A compare of a value no point has.
  const std::string cmp = error_of([&] {
    study_from_text(two_stage_text(out) +
                        "compare:\n  - {stage: swims, key: swimmer.body, a: tapred, b: uniform}\n",
                    "s.yaml");
  });
  EXPECT_NE(cmp.find("no point with swimmer.body = tapred"), std::string::npos) << cmp;
  // Seeds are not a parameter.
  EXPECT_NE(err("    set: {seed: 4}\n").find("the seed of a per_seed stage comes from 'seeds'"),
            std::string::npos);
}

TEST(StudyPlan, ChangedStudyIsRefusedNamingTheKey) {
  const std::string out = out_dir("changed");
  const std::string text = "name: c\noutput: " + out +
                           "\nstages:\n  - name: beds\n    scene: " + kGolden +
                           "bed.yaml\n    set: {pour.relax_time: 0.005}\n";
  Plan p = plan_study(study_from_text(text, "c.yaml"));
  write_plan(p);
  // A finished run: its folder holds a summary.
  write(fs::path(p.runs[0].dir) / "summary.json", "{\"grains\": 1}");
  std::string changed = text;
  changed.replace(changed.find("0.005"), 5, "0.007");
  Plan q = plan_study(study_from_text(changed, "c.yaml"));
  ASSERT_EQ(q.runs[0].state, RunState::Finished);
  const std::string e = error_of([&] { check_unchanged(q, false); });
  EXPECT_NE(e.find("pour.relax_time = 0.005, and the study now gives 0.007"), std::string::npos)
      << e;
  // The same study again is no change; threads and the run name are not
  // changes either.
  Plan same = plan_study(study_from_text(text + "threads: 2\n", "c.yaml"));
  EXPECT_NO_THROW(check_unchanged(same, false));
  // --replace-changed discards the changed run.
  check_unchanged(q, true);
  EXPECT_EQ(q.runs[0].state, RunState::New);
  EXPECT_FALSE(fs::exists(fs::path(p.runs[0].dir) / "summary.json"));
}

// A stage that cannot vary another stage's keys (a rod replaying a swim has
// no swimmer section) picks its input runs with match.<key>: each run reads
// the one swim whose <key>s have its values, and its scene has no such key.
// Leaving one of the swims' keys out matches two swims, which is refused.
TEST(StudyPlan, MatchKeysPickTheInputRun) {
  const std::string out = out_dir("match");
  const std::string drag = out + "/replay.yaml";
  write(drag,
        "kind: drag\ntime: {duration: 0.1}\nbed: {file: none.h5}\n"
        "drag: {motion: replay, kinematics: none.h5}\n");
  auto text = [&](const std::string& grid) {
    return two_stage_text(out) + "  - name: replays\n    scene: " + drag +
           "\n    inputs: {bed.file: beds/bed.h5, drag.kinematics: swims/run.h5}\n    grid: " +
           grid +
           "\n    zip: {match.swimmer.depth: [0.004, 0.006], match.swimmer.a_over_lambda: "
           "[0.2, 0.3]}\n";
  };
  const Plan p = plan_study(study_from_text(
      text("{match.swimmer.body: [uniform, tapered], match.swimmer.frequency: [8]}"), "m.yaml"));
  ASSERT_EQ(p.runs.size(), 2u + 16u + 8u);
  int replays = 0;
  for (const auto& r : p.runs) {
    if (r.stage != 2) continue;
    ++replays;
    ASSERT_EQ(r.needs.size(), 2u);
    const PlannedRun& swim = p.runs[r.needs[1]];
    EXPECT_EQ(swim.seed, r.seed);
    // The same point: the swim's label is the replay's (the match keys' last parts).
    const std::string label = r.id.substr(r.id.find('/') + 1);
    EXPECT_EQ(swim.id, "swims/" + label);
    EXPECT_NE(label.find("frequency=8"), std::string::npos) << label;
    EXPECT_NE(r.scene_yaml.find("kinematics: " + swim.dir + "/run.h5"), std::string::npos)
        << r.scene_yaml;
    EXPECT_EQ(r.scene_yaml.find("swimmer"), std::string::npos) << r.scene_yaml;
  }
  EXPECT_EQ(replays, 8);
  const std::string two = error_of(
      [&] { plan_study(study_from_text(text("{match.swimmer.body: [uniform]}"), "m.yaml")); });
  EXPECT_NE(two.find("matches 2 runs of stage 'swims'"), std::string::npos) << two;
  const std::string typo = error_of(
      [&] { plan_study(study_from_text(text("{match.swimmer.bdy: [uniform]}"), "m.yaml")); });
  EXPECT_NE(typo.find("stages[2].grid.match.swimmer.bdy: not a scene key; did you mean "
                      "'swimmer.body'"),
            std::string::npos)
      << typo;
  // A match key in a stage without inputs has nothing to pick.
  const std::string alone = error_of([&] {
    study_from_text("stages:\n  - name: a\n    scene: " + drag +
                        "\n    grid: {match.swimmer.body: [uniform]}\n",
                    "m.yaml");
  });
  EXPECT_NE(alone.find("m.yaml:4:12: stages[0].grid.match.swimmer.body: a match key picks the "
                       "input run"),
            std::string::npos)
      << alone;
}

// A run folder taken from another study (docs/studies.md): its input is a
// hard link of the file this study plans to read, so it is no change; a
// copy of the same bytes is another file, and is refused naming the key.
TEST(StudyPlan, AnInputHardLinkedIsTheSameInputACopyIsNot) {
  const std::string out = out_dir("same_file");
  const fs::path mine = fs::path(out) / "mine.h5", linked = fs::path(out) / "linked.h5",
                 copied = fs::path(out) / "copied.h5";
  io::GrainFile f;  // a small bed: planning reads its header
  f.format = "sandfish-bed-1";
  f.phase = "bed";
  f.container = {0.35, 0.15, 0.10};
  f.density = 2470;
  for (int i = 0; i < 4; ++i) f.grains.add(0.01 + 0.004 * i, 0.01, 0.0016, 0.0015);
  io::write_grain_file(mine.string(), f);
  fs::create_hard_link(mine, linked);
  fs::copy_file(mine, copied);
  const std::string text = "name: s\noutput: " + out + "/study\nstages:\n  - name: swims\n" +
                           "    scene: " + kGolden +
                           "swim.yaml\n    set: {bed.file: " + mine.string() + "}\n";
  Plan p = plan_study(study_from_text(text, "s.yaml"));
  write_plan(p);
  const fs::path scene = fs::path(p.runs[0].dir) / "scene.yaml";
  std::stringstream ss;
  ss << std::ifstream(scene).rdbuf();
  const std::string planned = ss.str();
  ASSERT_NE(planned.find(mine.string()), std::string::npos);
  write(fs::path(p.runs[0].dir) / "summary.json", "{\"grains\": 1}");
  auto holds = [&](const fs::path& bed) {
    std::string t = planned;
    t.replace(t.find(mine.string()), mine.string().size(), bed.string());
    write(scene, t);
    Plan q = plan_study(study_from_text(text, "s.yaml"));
    EXPECT_EQ(q.runs[0].state, RunState::Finished);
    return error_of([&] { check_unchanged(q, false); });
  };
  EXPECT_EQ(holds(linked), "(no error)");
  const std::string e = holds(copied);
  EXPECT_NE(e.find("bed.file = " + copied.string()), std::string::npos) << e;
}

// A key left out is the key at its schema default: a run another study wrote
// with `time.steps_per_contact: 50` spelled out (or as 5e1) is this run; 25,
// a key without a default, or a section's key set to anything else is not.
TEST(StudyPlan, AKeyLeftOutIsTheKeyAtItsDefault) {
  auto tree = [](const std::string& text) { return scene::parse_yaml(text, "scene.yaml"); };
  const scene::Value bare = tree("kind: swim\nswimmer: {body: uniform}\n");
  auto with_time = [&](const std::string& spc) {
    return tree("kind: swim\nswimmer: {body: uniform}\ntime: {steps_per_contact: " + spc + "}\n");
  };
  auto with_incline = [&](const std::string& deg) {
    return tree("kind: swim\nswimmer: {body: uniform, incline_deg: " + deg + "}\n");
  };
  EXPECT_EQ(first_change(bare, with_time("50")), "");
  EXPECT_EQ(first_change(with_time("5e1"), bare), "");
  EXPECT_EQ(first_change(bare, with_incline("0")), "");
  // A section one tree lacks is named whole (the refusal prints it).
  EXPECT_EQ(first_change(bare, with_time("25")), "time");
  EXPECT_EQ(first_change(with_incline("22"), bare), "swimmer.incline_deg");
  // A key without a default (bed.file), and a whole section one tree lacks.
  EXPECT_EQ(first_change(tree("kind: swim\nbed: {}\n"), tree("kind: swim\nbed: {file: x.h5}\n")),
            "bed.file");
  EXPECT_EQ(first_change(bare, tree("kind: swim\nswimmer: {body: uniform}\nbed: {file: x}\n")),
            "bed");
  // Given on both sides, the default does not enter: 50 against 25 differs.
  EXPECT_EQ(first_change(with_time("50"), with_time("25")), "time.steps_per_contact");
}

// A bed file's contents for a bed run said to have finished: four grains.
io::GrainFile four_grain_bed() {
  io::GrainFile f;
  f.format = "sandfish-bed-1";
  f.phase = "bed";
  f.container = {0.35, 0.15, 0.10};
  f.density = 2470;
  for (int i = 0; i < 4; ++i) f.grains.add(0.01 + 0.004 * i, 0.01, 0.0016, 0.0015);
  return f;
}

// --take-from: another study's finished runs that are this study's runs are
// taken as hard links, beds first, so the swims reading them then read the
// same file; a run unfinished there, or of another scene, is not taken.
TEST(StudyPlan, TakesAnotherStudysFinishedRunsAsHardLinks) {
  const std::string root = out_dir("take_finished");
  const std::string a_out = root + "/a", b_out = root + "/b", c_out = root + "/c";
  Plan a = plan_study(study_from_text(two_stage_text(a_out), "a.yaml"));
  write_plan(a);
  const io::GrainFile f = four_grain_bed();
  int finished_swims = 0;
  for (const auto& r : a.runs) {
    if (r.kind == "bed") io::write_grain_file((fs::path(r.dir) / "bed.h5").string(), f);
    // Every bed and the swims of seed 3 finished; seed 5's swims not run.
    if (r.kind == "bed" || *r.seed == 3) {
      write(fs::path(r.dir) / "summary.json", "{\"grains\": 4}");
      if (r.kind != "bed") ++finished_swims;
    }
  }
  ASSERT_EQ(finished_swims, 8);
  // b spells out a default (the same runs); c sets another incline.
  Plan b = plan_study(
      study_from_text(two_stage_text(b_out, "    set: {swimmer.incline_deg: 0}\n"), "b.yaml"));
  const auto taken = take_finished(b, {a_out});
  EXPECT_EQ(taken.size(), 2u + 8u);
  for (const auto& r : b.runs) {
    const bool want = r.kind == "bed" || *r.seed == 3;
    EXPECT_EQ(r.state, want ? RunState::Finished : RunState::New) << r.id;
    if (!want) continue;
    const auto i = static_cast<std::size_t>(&r - b.runs.data());
    EXPECT_TRUE(
        fs::equivalent(fs::path(r.dir) / "summary.json", fs::path(a.runs[i].dir) / "summary.json"))
        << r.id;
  }
  EXPECT_EQ(error_of([&] { check_unchanged(b, false); }), "(no error)");
  write_plan(b);
  Plan b_again = plan_study(
      study_from_text(two_stage_text(b_out, "    set: {swimmer.incline_deg: 0}\n"), "b.yaml"));
  EXPECT_EQ(error_of([&] { check_unchanged(b_again, false); }), "(no error)");
  int b_finished = 0;
  for (const auto& r : b_again.runs) b_finished += r.state == RunState::Finished;
  EXPECT_EQ(b_finished, 10);

  Plan c = plan_study(
      study_from_text(two_stage_text(c_out, "    set: {swimmer.incline_deg: 5}\n"), "c.yaml"));
  EXPECT_EQ(take_finished(c, {a_out}).size(), 2u);  // the beds only
  EXPECT_THROW(take_finished(c, {root + "/nowhere"}), IoError);
}

// --take-from a study archive (scripts/study_archive.py writes the folder it
// packed as {study}): its swims name the archived beds and are taken. From a
// study folder moved elsewhere, the swims name beds where the bed runs were
// written (their output.dir): those runs' files where they lie now are the
// beds taken, so the swims are taken too. Swims whose beds are gone and were
// written by no run found are not taken, and each is named with its input.
TEST(StudyPlan, TakesFromAnArchiveOrAMovedStudyAndNamesARunWhoseInputIsGone) {
  const std::string root = out_dir("take_archive");
  const std::string a_out = root + "/a", arch = root + "/arch", moved = root + "/moved";
  const io::GrainFile f = four_grain_bed();
  const auto finish = [&](const Plan& p, bool swims) {
    for (const auto& r : p.runs) {
      if (r.kind == "bed") io::write_grain_file((fs::path(r.dir) / "bed.h5").string(), f);
      if (r.kind == "bed" || swims) write(fs::path(r.dir) / "summary.json", "{\"grains\": 4}");
    }
  };
  Plan a = plan_study(study_from_text(two_stage_text(a_out), "a.yaml"));
  write_plan(a);
  finish(a, true);
  fs::copy(a_out, moved, fs::copy_options::recursive);
  fs::copy(a_out, arch, fs::copy_options::recursive);
  std::size_t tokens = 0;
  for (const auto& e : fs::recursive_directory_iterator(arch)) {
    if (e.path().filename() != "scene.yaml") continue;
    std::ifstream in(e.path());
    std::stringstream ss;
    ss << in.rdbuf();
    std::string t = ss.str();
    for (auto at = t.find(a_out); at != std::string::npos; at = t.find(a_out, at)) {
      t.replace(at, a_out.size(), "{study}");
      ++tokens;
    }
    write(e.path(), t);
  }
  ASSERT_GE(tokens, 16u);  // every swim's bed.file at least
  fs::remove_all(a_out);

  // The taken swims' scene.yaml then name this study's beds, so the study's
  // later calls find them unchanged, also once the folder they came from is
  // gone.
  const auto b_plan = [&](const std::string& from) {
    return plan_study(
        study_from_text(two_stage_text(root + "/b" + std::to_string(from.size())), "b.yaml"));
  };
  for (const std::string& from : {arch, moved}) {
    Plan b = b_plan(from);
    std::vector<std::string> missed;
    EXPECT_EQ(take_finished(b, {from}, &missed).size(), 2u + 16u) << from;
    EXPECT_TRUE(missed.empty()) << ::testing::PrintToString(missed);
    for (const auto& r : b.runs) EXPECT_EQ(r.state, RunState::Finished) << r.id;
    write_plan(b);
    std::ifstream in(fs::path(b.runs[2].dir) / "scene.yaml");
    std::stringstream ss;
    ss << in.rdbuf();
    EXPECT_NE(ss.str().find("file: " + b.study.output + "/beds/base/seed3/bed.h5"),
              std::string::npos)
        << ss.str();
  }

  // The swims alone, beside beds of this study's own: a's beds are gone.
  Plan c = plan_study(study_from_text(two_stage_text(root + "/c"), "c.yaml"));
  write_plan(c);
  finish(c, false);
  c = plan_study(study_from_text(two_stage_text(root + "/c"), "c.yaml"));
  std::vector<std::string> missed;
  EXPECT_EQ(take_finished(c, {moved + "/swims"}, &missed).size(), 0u);
  ASSERT_EQ(missed.size(), 16u);
  const std::string gone = a_out + "/beds/base/seed3/bed.h5";
  EXPECT_NE(missed[0].find(c.runs[2].id + " not taken from " + moved + "/swims/"),
            std::string::npos)
      << missed[0];
  EXPECT_NE(missed[0].find("bed.file names " + gone + ", which is gone"), std::string::npos)
      << missed[0];
  EXPECT_NE(missed[0].find("study_archive.py restore"), std::string::npos) << missed[0];

  fs::remove_all(arch);
  fs::remove_all(moved);
  for (const std::string& from : {arch, moved}) {
    Plan again = b_plan(from);
    EXPECT_EQ(error_of([&] { check_unchanged(again, false); }), "(no error)") << from;
    int finished = 0;
    for (const auto& r : again.runs) finished += r.state == RunState::Finished;
    EXPECT_EQ(finished, 18) << from;
  }
}

// --only: the runs matching a pattern and the beds they read, and nothing
// else; '*' spans the '/' of a run id; a pattern matching nothing is refused.
TEST(StudyPlan, OnlyPicksTheMatchingRunsAndWhatTheyRead) {
  const std::string out = out_dir("only");
  const Plan p = plan_study(study_from_text(two_stage_text(out), "t.yaml"));
  ASSERT_EQ(p.runs.size(), 2u + 2u * 4u * 2u);
  const auto picked = [&](const std::vector<std::string>& only) {
    std::vector<std::string> ids;
    const auto on = select_runs(p, only);
    for (size_t i = 0; i < p.runs.size(); ++i)
      if (on[i]) ids.push_back(p.runs[i].id);
    return ids;
  };
  EXPECT_EQ(picked({}).size(), p.runs.size());
  // The tapered swim of seed 5 at 8 Hz and 4 mm deep: one run and its bed.
  const auto one = picked({"swims/body=tapered,frequency=8,depth=0.004*/seed5"});
  ASSERT_EQ(one.size(), 2u) << ::testing::PrintToString(one);
  EXPECT_EQ(one[0], "beds/base/seed5");
  // Every tapered swim: 2 frequencies x 2 zipped points x 2 seeds, both beds.
  const auto tapered = picked({"*tapered*"});
  EXPECT_EQ(tapered.size(), 2u + 8u);
  EXPECT_EQ(std::count_if(tapered.begin(), tapered.end(),
                          [](const std::string& id) { return id.rfind("beds/", 0) == 0; }),
            2);
  // Two patterns: their union; a bed alone reads nothing.
  EXPECT_EQ(picked({"beds/base/seed3", "swims/body=uniform*/seed3"}).size(), 1u + 4u);
  try {
    select_runs(p, {"swims/body=wedge*"});
    ADD_FAILURE() << "a pattern matching no run was taken";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("--only 'swims/body=wedge*' matches no run"),
              std::string::npos)
        << e.what();
  }
}

// The cost estimates: a stage with finished runs is scaled by what they took
// against the model; a stage of the same kind with none, by the study's
// finished runs of that kind; a stage of another kind keeps the model.
TEST(StudyPlan, EstimatesScaleByTheStagesFinishedRunsThenByTheKinds) {
  const std::string out = out_dir("estimates");
  const std::string text = two_stage_text(out) + "  - name: more\n    scene: " + kGolden +
                           "swim.yaml\n    inputs: {bed.file: beds/bed.h5}\n";
  const Plan model = plan_study(study_from_text(text, "t.yaml"));
  ASSERT_EQ(model.runs.size(), 2u + 16u + 2u);
  for (const auto& r : model.runs) {
    ASSERT_GT(r.est_seconds, 0) << r.id;
    EXPECT_FALSE(r.est_measured || r.est_by_kind) << r.id;
  }
  // Two swims of stage `swims` finished, in 3 and 5 times the model's seconds.
  const auto swims = model.of_stage(1);
  const double m0 = model.runs[swims[0]].est_seconds, m1 = model.runs[swims[1]].est_seconds;
  for (int k : {0, 1})
    write(fs::path(model.runs[swims[k]].dir) / "summary.json",
          "{\"performance\": {\"wall_s\": " + std::to_string(k == 0 ? 3 * m0 : 5 * m1) + "}}");
  const double ratio = (3 * m0 + 5 * m1) / (m0 + m1);
  const Plan p = plan_study(study_from_text(text, "t.yaml"));
  for (size_t i = 0; i < p.runs.size(); ++i) {
    const auto& r = p.runs[i];
    const double scale = r.est_seconds / model.runs[i].est_seconds;
    if (r.stage == 0) {  // the beds: another kind, the model
      EXPECT_FALSE(r.est_measured || r.est_by_kind) << r.id;
      EXPECT_DOUBLE_EQ(scale, 1.0) << r.id;
    } else if (r.stage == 1) {
      EXPECT_TRUE(r.est_measured) << r.id;
      EXPECT_NEAR(scale, ratio, 1e-5 * ratio) << r.id;  // to_string's six decimals
    } else {
      EXPECT_TRUE(r.est_by_kind && !r.est_measured) << r.id;
      EXPECT_NEAR(scale, ratio, 1e-5 * ratio) << r.id;
    }
  }
  EXPECT_GT(ratio, 3.0);
  EXPECT_LT(ratio, 5.0);
}

// Aggregation of hand-written summaries: the mean, the interval with
// t_{0.975,3} = 3.1824463 (four seeds) and Welch's difference, computed here.
TEST(StudyAggregate, MeansIntervalsAndDifferences) {
  const std::string out = out_dir("aggregate");
  const std::string text = "name: a\noutput: " + out +
                           "\nseeds: [1, 2, 3, 4]\nstages:\n  - name: s\n    scene: " + kGolden +
                           "bed.yaml\n    grid: {pour.relax_time: [0.005, 0.01]}\n"
                           "compare:\n  - {stage: s, key: pour.relax_time, a: 0.01, b: 0.005}\n";
  Plan p = plan_study(study_from_text(text, "a.yaml"));
  ASSERT_EQ(p.runs.size(), 8u);
  const double xa[] = {1, 2, 3, 4}, xb[] = {2, 4, 4, 6};
  for (const auto& r : p.runs) {
    const double v = (r.point == 0 ? xa : xb)[*r.seed - 1];
    write(fs::path(r.dir) / "summary.json", "{\"bed\": {\"speed_m_s\": " + std::to_string(v) +
                                                ", \"profile\": [1, " + std::to_string(v) +
                                                "]}, \"name\": \"x\"}");
  }
  const Plan again = plan_study(study_from_text(text, "a.yaml"));
  const StudyResult res = aggregate(again);
  ASSERT_EQ(res.points.size(), 2u);
  const Estimate& a = res.points[0].scalars.at("bed.speed_m_s");
  EXPECT_EQ(a.n, 4);
  EXPECT_DOUBLE_EQ(a.mean, 2.5);
  EXPECT_NEAR(a.hi - a.mean, 3.1824463 * std::sqrt(5.0 / 3.0) / 2, 1e-6);
  const Estimate& b = res.points[1].scalars.at("bed.speed_m_s");
  EXPECT_DOUBLE_EQ(b.mean, 4);
  EXPECT_NEAR(b.sd, std::sqrt(8.0 / 3.0), 1e-12);
  // The list is aggregated element by element.
  EXPECT_DOUBLE_EQ(res.points[1].lists.at("bed.profile")[1].mean, 4);
  EXPECT_DOUBLE_EQ(res.points[1].lists.at("bed.profile")[0].sd, 0);
  // 0.01 - 0.005: b's values minus a's; Welch's df with equal n is
  // (va + vb)^2 / ((va^2 + vb^2) / 3), va = (5/3)/4, vb = (8/3)/4.
  ASSERT_EQ(res.compares.size(), 1u);
  const Difference& d = res.compares[0].diffs.at("bed.speed_m_s");
  EXPECT_DOUBLE_EQ(d.diff, 1.5);
  const double va = 5.0 / 12, vb = 8.0 / 12;
  EXPECT_NEAR(d.df, (va + vb) * (va + vb) / ((va * va + vb * vb) / 3), 1e-12);
  EXPECT_NEAR(d.relative, 1.5 / 2.5, 1e-15);
  EXPECT_EQ(unit_of("bed.speed_m_s"), "m s-1");
  EXPECT_EQ(unit_of("swim.cost_of_transport_j_per_kg_m"), "J kg-1 m-1");
  EXPECT_EQ(unit_of("swim.wave_efficiency"), "");
  // The files: study.h5, study.csv (2 points), runs.csv (8 runs), report.md.
  write_results(again, res);
  for (const char* f : {"study.h5", "study.csv", "runs.csv", "report.md"})
    EXPECT_TRUE(fs::exists(fs::path(out) / f)) << f;
  std::ifstream csv(fs::path(out) / "runs.csv");
  int lines = 0;
  for (std::string l; std::getline(csv, l);) ++lines;
  EXPECT_EQ(lines, 9);
}

TEST(StudyPlan, ReferencePageMatchesSchema) {
  std::ifstream in(std::string(SANDFISH_SOURCE_DIR) + "/docs/study-reference.md");
  ASSERT_TRUE(in) << "docs/study-reference.md is missing; run `build/sandfish schema --study > "
                     "docs/study-reference.md`";
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), study_reference_markdown())
      << "docs/study-reference.md is out of date: run `build/sandfish schema --study > "
         "docs/study-reference.md`";
}

// Every shipped study plans: its scenes load, its keys exist and every run's
// scene validates (runs reading a bed not yet poured included).
TEST(StudyPlan, ShippedStudiesPlan) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(fs::path(SANDFISH_SOURCE_DIR) / "scenes/studies")) {
    if (e.path().extension() != ".yaml") continue;
    ++n;
    Study s = load_study(e.path().string());
    s.output = out_dir("shipped-" + e.path().stem().string());
    Plan p;
    EXPECT_NO_THROW(p = plan_study(s)) << e.path();
    EXPECT_GE(p.runs.size(), 2u) << e.path();
    for (const auto& r : p.runs) EXPECT_GT(r.est_seconds, 0) << r.id;
  }
  EXPECT_GE(n, 7);
}
