#include "sandfish/run/results.hpp"

#include <fmt/format.h>

#include <filesystem>

#include "sandfish/errors.hpp"
#include "sandfish/io/atomic.hpp"
#include "sandfish/io/xdmf.hpp"
#include "sandfish/version.hpp"

namespace sandfish::run {

std::optional<io::GrainFile> checkpoint_to_resume(RunContext& ctx) {
  const std::string ckpt = ctx.dir + "/checkpoint.h5";
  if (!ctx.opt.resume) return std::nullopt;
  if (!std::filesystem::exists(ckpt))
    throw UsageError(std::filesystem::exists(ctx.dir + "/summary.json")
                         ? ctx.dir +
                               " holds a finished run (summary.json, no checkpoint.h5): "
                               "nothing to resume; run without --resume to run it again"
                         : ckpt + " does not exist: nothing to resume; run without --resume");
  io::GrainFile f = io::read_grain_file(ckpt);
  const std::string conflict = scene::resume_conflict(f.scene_yaml, ctx.s);
  if (!conflict.empty())
    throw UsageError(fmt::format(
        "{} was written by a scene that differs at '{}'; a resumed run may change only "
        "time.duration, the pour.settle_* criteria, output.*, threads and name. Restore '{}', "
        "or remove the checkpoint (or run without --resume) to start again",
        ckpt, conflict, conflict));
  const double end = ctx.s.kind == "bed" ? ctx.s.pour->settle_time_max : ctx.s.time.duration;
  if (f.time > end)
    throw UsageError(fmt::format(
        "{} is at t = {:.6g} s, past the scene's end ({} = {:g} s): a resumed run can only go "
        "on; raise {}, or run without --resume",
        ckpt, f.time, ctx.s.kind == "bed" ? "pour.settle_time_max" : "time.duration", end,
        ctx.s.kind == "bed" ? "pour.settle_time_max" : "time.duration"));
  return f;
}

std::unique_ptr<io::H5mdFile> results_file(RunContext& ctx,
                                           std::optional<std::uint64_t> resume_step) {
  const std::string path = ctx.dir + "/run.h5";
  if (resume_step && std::filesystem::exists(path + ".partial"))
    return std::make_unique<io::H5mdFile>(path, ctx.info(),
                                          static_cast<std::int64_t>(*resume_step));
  return std::make_unique<io::H5mdFile>(path, ctx.info());
}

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
  // Bytes that are not UTF-8 (a name from a file name in another encoding)
  // become U+FFFD instead of failing the run at its end.
  const std::string text = summary.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
  h5.write_summary(text);
  h5.finish();
  std::string files = "run.h5";
  if (!snapshots.empty()) {
    io::write_text_atomic(dir + "/run.xmf", io::xdmf_text("run.h5", grains, snapshots));
    files += ", run.xmf";
  }
  io::write_text_atomic(dir + "/summary.json", text + "\n");
  std::error_code ec;
  std::filesystem::remove(dir + "/checkpoint.h5", ec);
  if (ctx.s.kind == "bed") files += ", bed.h5";
  ctx.con.line("Results in " + dir + "/ (" + files + ", summary.json, log.txt)");
  return {dir, summary};
}

}  // namespace sandfish::run
