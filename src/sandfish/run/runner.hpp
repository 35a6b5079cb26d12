#pragma once
// Runs a scene: builds only the parts it names, steps them in a timed loop,
// records outputs and writes the run folder:
//   run.h5 (H5MD), run.xmf (ParaView), summary.json, log.txt
//   bed.h5 (kind bed), checkpoint.h5 (long or interrupted runs)
#include <nlohmann/json.hpp>
#include <string>

#include "sandfish/scene/scene.hpp"

namespace sandfish::run {

struct RunOptions {
  std::string out_dir;       // overrides output.dir when non-empty
  int threads = 0;           // overrides the scene's threads when > 0
  bool resume = false;       // continue from <dir>/checkpoint.h5 if present
  bool quiet = false;        // no console output (tests)
  std::string command_line;  // stored in the outputs
  // Stop as Ctrl-C would, right after this step (0: never): tests of
  // --resume, and a user's way to cut a run at a known point.
  std::uint64_t interrupt_after_step = 0;
  // A folder that holds an earlier run's results is refused unless this is
  // set; then those files are removed first.
  bool overwrite = false;
  // Refuse a run whose memory estimate exceeds this many bytes (0: three
  // quarters of the machine's memory).
  double max_memory = 0;
  std::string author;  // /h5md/author/name (empty: $SANDFISH_AUTHOR, $USER)
};

struct RunResult {
  std::string out_dir;
  nlohmann::json summary;
};

// Throws SceneError, InstabilityError, IoError or Interrupted.
RunResult run_scene(const scene::Scene& scene, const RunOptions& options);

}  // namespace sandfish::run
