#pragma once
// Grain-state files: bed files (written by a `bed` scene, read by any scene
// through `bed: {file: ...}`) and checkpoints share one layout:
//   /grains/{position, velocity, angular_velocity} (N x 3), radius, id (N)
//   root attributes: format, time, step, phase, container (x, y, z), density
//   /scene: the resolved scene that wrote it
//   /h5md and /particles/grains: the same grains as an H5MD 1.1 particles
//   group (hard links to /grains/*, with a box), so H5MD readers open it
//   /state/<name>: a checkpoint's whole state beyond the grains (state.hpp;
//   format sandfish-checkpoint-2), the grains then in the engine's order
// Written to <path>.partial and renamed, so a file is whole or absent.
#include <array>
#include <string>

#include "sandfish/dem/grains.hpp"
#include "sandfish/state.hpp"

namespace sandfish::io {

// The formats: a bed file; a checkpoint of the grains only (the guards'
// last good state, or an older version's); a whole-state checkpoint.
inline constexpr const char* kBedFormat = "sandfish-bed-1";
inline constexpr const char* kGrainsCheckpointFormat = "sandfish-checkpoint-1";
inline constexpr const char* kWholeCheckpointFormat = "sandfish-checkpoint-2";

struct GrainFile {
  dem::Grains grains;
  double time = 0;
  std::uint64_t step = 0;
  std::string phase;   // checkpoints: where the run was; bed files: "bed"
  std::string format;  // "sandfish-bed-1" or "sandfish-checkpoint-1"
  std::array<double, 3> container{0, 0, 0};
  double density = 0;
  std::string scene_yaml;
  StateMap state;      // empty for bed files and grains-only checkpoints
  std::string author;  // /h5md/author/name
  bool whole_state() const { return format == kWholeCheckpointFormat; }
};

// A file's grains may overlap by at most this fraction of a pair's summed
// radii (the guards' bound: a bed at rest overlaps by well under 1 %).
inline constexpr double kMaxFileOverlap = 0.10;

void write_grain_file(const std::string& path, const GrainFile& f);
// Reads and validates (validate()): throws IoError naming the file, dataset
// or attribute and the grain.
GrainFile read_grain_file(const std::string& path);
// Shapes were checked on reading; this checks the values: time >= 0, density
// and container sides > 0, every grain finite with radius > 0 and inside the
// container (the side walls extend upward), ids unique, no two grains
// overlapping by more than kMaxFileOverlap.
void validate(const GrainFile& f, const std::string& path);

}  // namespace sandfish::io
