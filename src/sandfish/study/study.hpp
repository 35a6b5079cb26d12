#pragma once
// A study: one base scene per stage, parameters varied over a grid and
// zipped lists, bed seeds, and stages that use earlier stages' outputs
// (docs/studies.md; the file's reference is docs/study-reference.md). This
// header plans the runs: every run is a normal run folder holding the scene
// it runs (scene.yaml), so any of them can be re-run alone.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sandfish/scene/schema.hpp"
#include "sandfish/scene/value.hpp"

namespace sandfish::study {

struct Param {
  std::string key;  // a dotted scene key
  scene::Value value;
  std::string text;  // the value as one line of YAML ("tapered", "[0.02, 0.035, 0]")
};

struct Point {
  std::vector<Param> params;     // empty: the stage's scene as it is
  std::string label;             // folder name: "body=tapered,frequency=2", or "base"
  std::string describe() const;  // "swimmer.body = tapered, swimmer.frequency = 2"
};

struct Input {
  std::string key;    // the scene key it sets (bed.file)
  std::string stage;  // the stage whose run provides it
  std::string file;   // the file in that run's folder (bed.h5)
  SourceMark mark;
};

struct Stage {
  std::string name;
  std::string scene;  // absolute path of the base scene
  scene::Value set;   // scene key -> value, applied to every run
  std::vector<Input> inputs;
  bool per_seed = true;
  std::vector<std::uint64_t> seeds;  // some of the study's; empty: all of them
  int threads = 0;                   // 0: the study's
  std::vector<Point> points;
  SourceMark mark;
};

struct Compare {
  std::string stage, key, a, b;  // points with key = a against those with key = b
  bool paired = false;           // per-seed differences (same beds), else Welch
  std::string name() const { return key + ": " + a + " - " + b; }
  SourceMark mark;
};

struct SlurmCfg {
  std::string partition, time_limit, account, mem_per_cpu, extra;
};

struct Study {
  std::string file;  // absolute path of the study file
  std::string name;
  std::string output;  // absolute path of the study folder
  std::vector<std::uint64_t> seeds;
  int threads = 1, jobs = 0;
  std::vector<Stage> stages;
  std::vector<Compare> compares;
  std::vector<std::string> report_keys;  // summary keys in report.md (empty: per kind)
  SlurmCfg slurm;
  int stage_index(const std::string& name) const;
};

// The study file's schema (docs/study-reference.md is generated from it).
const scene::Field& study_schema();
std::string study_reference_markdown();

// Load and validate a study file; errors name file:line:column and the key.
Study load_study(const std::string& path);
// The same from text (tests); relative paths are taken from `dir`.
Study study_from_text(const std::string& text, const std::string& origin);

enum class RunState { Finished, Partial, New };

struct PlannedRun {
  int stage = 0, point = 0;
  std::optional<std::uint64_t> seed;
  std::string id;               // "swims/body=tapered/seed1", relative to the study folder
  std::string dir;              // absolute
  std::string scene_yaml;       // what dir/scene.yaml holds
  std::vector<int> needs;       // runs whose files it reads
  bool pending_inputs = false;  // an input file does not exist yet (validated when it runs)
  RunState state = RunState::New;
  int threads = 1;
  double est_grains = 0, est_steps = 0, est_seconds = 0;
  bool est_measured = false;  // from finished runs of its stage
  bool est_by_kind = false;   // from the study's finished runs of its kind (its stage has none)
  std::string kind;
};

struct Plan {
  Study study;
  std::vector<PlannedRun> runs;
  std::vector<int> of_stage(int stage) const;
};

// Every run of the study, each scene built and validated (a run whose input
// is not written yet is validated with a stand-in for it), with its state
// on disk and an estimated cost.
Plan plan_study(const Study& s);

// Refuse (SceneError at the study file) a plan whose runs were planned
// differently in the study folder's plan.json: names the first run and key
// that changed. With `replace`, those runs' folders are removed instead.
void check_unchanged(Plan& plan, bool replace);
// Take, as hard links (no disk), the finished runs of other study folders
// that are runs of this plan not yet run: the same scene but for name,
// threads and output (first_change). Runs are taken in plan order, so a
// bed taken first makes the runs reading it the same input as the other
// study's. A folder may be a study archive (scripts/study_archive.py): the
// {study} its scenes write is that folder. An input path naming a file that
// is gone is the same input where a run found wrote it (its output.dir is
// the path's folder) and that run's file, now, is this run's; a run taken so
// gets a scene.yaml of its own naming this study's paths. Returns
// "id <- folder" for each run taken; `missed`, if given, gets a line for
// each run not taken that a finished run would be but that an input file it
// names is gone.
std::vector<std::string> take_finished(Plan& plan, const std::vector<std::string>& from,
                                       std::vector<std::string>* missed = nullptr);
// The runs `--only` picks: those whose id matches one of the glob patterns
// (fnmatch; '*' also matches '/'), and every run they read, transitively.
// All runs when `only` is empty. A pattern that matches no run is refused
// (UsageError), naming it and the form run ids take.
std::vector<bool> select_runs(const Plan& plan, const std::vector<std::string>& only);
// Write plan.json and every run's scene.yaml (atomically).
void write_plan(const Plan& plan);

// The first dotted key at which two scene trees differ ("" when equal): the
// run's name, threads and output are not differences, nor two paths that
// name one existing file (fs::equivalent: a hard link), nor a key one tree
// leaves out and the other gives at the scene schema's default.
std::string first_change(const scene::Value& a, const scene::Value& b,
                         const std::string& path = "");

// Run folder state from its files.
RunState run_state(const std::string& dir);
const char* state_name(RunState s);

}  // namespace sandfish::study
