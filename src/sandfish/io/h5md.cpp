#include "sandfish/io/h5md.hpp"

#include <filesystem>

#include "sandfish/errors.hpp"
#include "sandfish/version.hpp"

namespace sandfish::io {

void write_h5md_header(hid_t file, const std::string& author) {
  Handle h5md = require_group(file, "/h5md");
  attr_ints(h5md, "version", {1, 1});
  attr_string(require_group(file, "/h5md/author"), "name", author.empty() ? "unknown" : author);
  Handle creator = require_group(file, "/h5md/creator");
  attr_string(creator, "name", "sandfish");
  attr_string(creator, "version", std::string(kVersion) + " (" + kGitVersion + ")");
  Handle units = require_group(file, "/h5md/modules/units");
  attr_ints(units, "version", {1, 0});
  attr_string(units, "system", "SI");
}

H5mdFile::H5mdFile(const std::string& final_path, const RunInfo& info)
    : final_(final_path), partial_(final_path + ".partial") {
  std::filesystem::remove(final_);  // an old complete file must not survive a new run
  file_ = create_file(partial_);
  attr_string(file_, "sandfish_status", "partial: running");
  write_h5md_header(file_, info.author);
  Handle params = require_group(file_, "/parameters");
  write_string(params, "scene", info.scene_yaml);
  write_string(params, "command_line", info.command_line);
  attr_int(params, "seed", static_cast<std::int64_t>(info.seed));
}

H5mdFile::H5mdFile(const std::string& final_path, const RunInfo& info, std::int64_t step)
    : final_(final_path), partial_(final_path + ".partial") {
  std::filesystem::remove(final_);
  file_ = open_file(partial_, true);
  attr_string(file_, "sandfish_status", "partial: running");
  {
    Handle params = require_group(file_, "/parameters");
    for (const char* name : {"scene", "command_line", "summary"})
      if (exists(file_, std::string("/parameters/") + name)) H5Ldelete(params, name, H5P_DEFAULT);
    write_string(params, "scene", info.scene_yaml);
    write_string(params, "command_line", info.command_line);
  }
  // Every group holding step, time and value is a time series.
  for (const auto& g : link_names(file_)) {
    const std::string p = "/" + g;
    if (!exists(file_, p + "/step") || !exists(file_, p + "/time") || !exists(file_, p + "/value"))
      continue;
    Handle grp = open_group(file_, p);
    const auto steps = read_ints(grp, "step");
    hsize_t keep = 0;
    while (keep < steps.size() && steps[keep] <= step) ++keep;
    elements_.emplace(p, Element{Extendable::reopen(grp, "step", H5T_NATIVE_INT64, keep),
                                 Extendable::reopen(grp, "time", H5T_NATIVE_DOUBLE, keep),
                                 Extendable::reopen(grp, "value", H5T_NATIVE_DOUBLE, keep)});
  }
}

void H5mdFile::write_summary(const std::string& json_text) {
  Handle params = require_group(file_, "/parameters");
  write_string(params, "summary", json_text);
}

H5mdFile::~H5mdFile() {
  if (file_.valid()) abandon("not finished (the run stopped before writing its results)");
}

void H5mdFile::append(const std::string& path, std::int64_t step, double time, const double* value,
                      const std::vector<hsize_t>& shape, const std::string& unit) {
  auto it = elements_.find(path);
  if (it == elements_.end()) {
    Handle g = require_group(file_, path);
    Element e{Extendable(g, "step", H5T_NATIVE_INT64, {}),
              Extendable(g, "time", H5T_NATIVE_DOUBLE, {}),
              Extendable(g, "value", H5T_NATIVE_DOUBLE, shape)};
    attr_string(e.time.id(), "unit", "s");
    if (!unit.empty()) attr_string(e.value.id(), "unit", unit);
    it = elements_.emplace(path, std::move(e)).first;
  }
  it->second.step.append(&step);
  it->second.time.append(&time);
  it->second.value.append(value);
}

hsize_t H5mdFile::samples(const std::string& path) const {
  auto it = elements_.find(path);
  return it == elements_.end() ? 0 : it->second.value.size();
}

void H5mdFile::finish() {
  // Everything out first, then the mark: a file whose data did not reach
  // the disk stays run.h5.partial, never marked complete.
  elements_.clear();
  if (H5Fflush(file_, H5F_SCOPE_GLOBAL) < 0) {
    const std::string why = system_reason();
    abandon("the data could not be written out" + why);
    throw IoError(partial_ + ": HDF5: cannot write the file out" + why + "; it is left partial");
  }
  attr_string(file_, "sandfish_status", "complete");
  flush_and_close(file_, partial_);
  std::error_code ec;
  std::filesystem::rename(partial_, final_, ec);
  if (ec) throw IoError(partial_ + ": cannot rename to " + final_ + ": " + ec.message());
}

void H5mdFile::abandon(const std::string& reason) noexcept {
  if (!file_.valid()) return;
  // Best effort (called on the way out of failures, a full disk among them).
  try {
    attr_string(file_, "sandfish_status", "partial: " + reason);
  } catch (const std::exception&) {
  }
  elements_.clear();
  file_.close();
}

}  // namespace sandfish::io
