#pragma once
// One HDF5 file per run in the H5MD 1.1 layout:
//   /h5md                      version [1,1]; author; creator (name, version)
//   /particles/grains/box      dimension 3, boundary none, edges (m)
//   /particles/grains/<elem>   {step, time, value}: position, velocity, ...
//   /particles/grains/radius   time-independent (m)
//   /observables/<name>        {step, time, value}
//   /parameters                scene (resolved YAML), command_line, seed
// Values carry an SI `unit` attribute; time series are chunked, shuffled and
// deflated. The file is written as <name>.partial and renamed to <name> by
// finish(); a run that stops early leaves <name>.partial with the root
// attribute sandfish_status = "partial: ...", never a file that looks whole.
#include <map>
#include <string>
#include <vector>

#include "sandfish/io/h5.hpp"

namespace sandfish::io {

struct RunInfo {
  std::string scene_yaml;    // resolved scene
  std::string command_line;  // argv joined
  std::uint64_t seed = 0;
  std::string author;  // /h5md/author/name: --author, $SANDFISH_AUTHOR, $USER or "unknown"
};

// /h5md of an H5MD 1.1 file: version, author, creator (sandfish and its
// version), the units module (SI). run.h5, bed and checkpoint files.
void write_h5md_header(hid_t file, const std::string& author);

class H5mdFile {
 public:
  H5mdFile(const std::string& final_path, const RunInfo& info);
  // Continue the partial file of an interrupted run (<final>.partial): every
  // time series is cut after the samples of `step` (the checkpoint's) and
  // appends continue from there, so the finished file is the one an
  // uninterrupted run writes. /parameters holds the resumed run's scene.
  H5mdFile(const std::string& final_path, const RunInfo& info, std::int64_t step);
  ~H5mdFile();
  H5mdFile(const H5mdFile&) = delete;
  H5mdFile& operator=(const H5mdFile&) = delete;

  // Append one sample of a time-dependent element at `path` (e.g.
  // "/observables/kinetic_energy" or "/particles/grains/position").
  // `shape` is the shape of one sample ({} for a scalar).
  void append(const std::string& path, std::int64_t step, double time, const double* value,
              const std::vector<hsize_t>& shape, const std::string& unit);
  void append(const std::string& path, std::int64_t step, double time, double value,
              const std::string& unit) {
    append(path, step, time, &value, {}, unit);
  }
  // Number of samples written to an element (0 if none).
  hsize_t samples(const std::string& path) const;
  hid_t file() const { return file_.get(); }
  const std::string& final_path() const { return final_; }
  const std::string& partial_path() const { return partial_; }

  // The run's summary (summary.json's text) as /parameters/summary.
  void write_summary(const std::string& json_text);
  // Mark complete, close and rename to the final name.
  void finish();
  // Mark partial with a reason and close; the file keeps its .partial name.
  void abandon(const std::string& reason) noexcept;
  bool open() const { return file_.valid(); }

 private:
  struct Element {
    Extendable step, time, value;
  };
  std::string final_, partial_;
  Handle file_;
  std::map<std::string, Element> elements_;
};

}  // namespace sandfish::io
