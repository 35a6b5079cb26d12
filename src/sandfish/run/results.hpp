#pragma once
// What every kind's run shares: its folder (locked for the run), console,
// thread count and start time; the summary's header; and writing the
// results, in the one order that never leaves a complete-looking file
// beside a missing one: the summary into run.h5, run.h5 renamed complete,
// the XDMF sidecar, summary.json, then the checkpoint removed.
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sandfish/io/grainfile.hpp"
#include "sandfish/io/h5md.hpp"
#include "sandfish/run/console.hpp"
#include "sandfish/run/runner.hpp"

namespace sandfish::run {

struct RunContext {
  const scene::Scene& s;
  const RunOptions& opt;
  Console& con;
  std::string dir;
  int threads = 1;   // OpenMP threads of the run
  double wall0 = 0;  // s, wall clock at the start
  // A bed file's container, which replaces the scene's (set when loaded).
  std::optional<std::array<double, 3>> container;
  // The scene as this run uses it: the resolved scene, with the container
  // the grains are in.
  scene::Value effective_scene() const;
  io::RunInfo info() const {
    return {scene::to_yaml(effective_scene()), opt.command_line, s.seed, author()};
  }
  // The run's author for /h5md/author: --author, else $SANDFISH_AUTHOR,
  // else the login name, else "unknown".
  std::string author() const;
};

// With --resume, the folder's checkpoint.h5 if there is one, after checking
// that the scene changed only what a resumed run may change (UsageError
// otherwise, naming the key).
std::optional<io::GrainFile> checkpoint_to_resume(RunContext& ctx);

// run.h5: new, or, resuming a whole-state checkpoint of step `resume_step`,
// the interrupted run's partial file continued after that step.
std::unique_ptr<io::H5mdFile> results_file(RunContext& ctx,
                                           std::optional<std::uint64_t> resume_step);

// "scene", "kind" and "sandfish_version".
// The summary's first keys: `name`, `kind`, `sandfish_version` and `scene`
// (the effective scene as a JSON object: numbers as numbers).
nlohmann::json summary_header(const RunContext& ctx);

// Write the results (see above). `snapshots`: the grain snapshot times and
// grain count for the XDMF sidecar (none: no sidecar). Lists the files
// written on the console.
RunResult write_results(RunContext& ctx, io::H5mdFile& h5, const nlohmann::json& summary,
                        const std::vector<double>& snapshots = {}, std::size_t grains = 0);

}  // namespace sandfish::run
