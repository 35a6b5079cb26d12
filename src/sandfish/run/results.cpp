#include "sandfish/run/results.hpp"

#include <filesystem>

#include "sandfish/io/atomic.hpp"
#include "sandfish/io/xdmf.hpp"
#include "sandfish/version.hpp"

namespace sandfish::run {

nlohmann::json summary_header(const scene::Scene& s) {
  nlohmann::json j;
  j["scene"] = s.name;
  j["kind"] = s.kind;
  j["sandfish_version"] = std::string(kVersion) + " (" + kGitVersion + ")";
  return j;
}

RunResult write_results(RunContext& ctx, io::H5mdFile& h5, const nlohmann::json& summary,
                        const std::vector<double>& snapshots, std::size_t grains) {
  const std::string& dir = ctx.dir;
  h5.write_summary(summary.dump(2));
  h5.finish();
  std::string files = "run.h5";
  if (!snapshots.empty()) {
    io::write_text_atomic(dir + "/run.xmf", io::xdmf_text("run.h5", grains, snapshots));
    files += ", run.xmf";
  }
  io::write_text_atomic(dir + "/summary.json", summary.dump(2) + "\n");
  std::error_code ec;
  std::filesystem::remove(dir + "/checkpoint.h5", ec);
  if (ctx.s.kind == "bed") files += ", bed.h5";
  ctx.con.line("Results in " + dir + "/ (" + files + ", summary.json, log.txt)");
  return {dir, summary};
}

}  // namespace sandfish::run
