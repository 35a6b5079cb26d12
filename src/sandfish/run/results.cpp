#include "sandfish/run/results.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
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

std::string RunContext::author() const {
  if (!opt.author.empty()) return opt.author;
  for (const char* v : {"SANDFISH_AUTHOR", "USER", "LOGNAME"})
    if (const char* a = std::getenv(v); a && *a) return a;
  return "unknown";
}

scene::Value RunContext::effective_scene() const {
  scene::Value v = s.resolved;
  if (container) {
    scene::Value size;
    size.kind = scene::Value::Kind::Seq;
    for (const double x : *container) {
      scene::Value e;
      e.kind = scene::Value::Kind::Scalar;
      e.scalar = fmt::format("{}", x);
      size.seq.push_back(e);
    }
    if (scene::Value* c = v.find("container")) c->set("size", size, SourceMark{});
  }
  return v;
}

namespace {
nlohmann::json to_json(const scene::Value& v) {
  switch (v.kind) {
    case scene::Value::Kind::Map: {
      nlohmann::json j = nlohmann::json::object();
      for (const auto& [k, x] : v.map) j[k] = to_json(x);
      return j;
    }
    case scene::Value::Kind::Seq: {
      nlohmann::json j = nlohmann::json::array();
      for (const auto& x : v.seq) j.push_back(to_json(x));
      return j;
    }
    case scene::Value::Kind::Scalar: {
      if (v.scalar == "true" || v.scalar == "false") return v.scalar == "true";
      char* end = nullptr;
      const double x = std::strtod(v.scalar.c_str(), &end);
      if (!v.scalar.empty() && end && *end == '\0' && std::isfinite(x)) return x;
      return v.scalar;
    }
    default:
      return nullptr;
  }
}
}  // namespace

nlohmann::json summary_header(const RunContext& ctx) {
  const scene::Scene& s = ctx.s;
  nlohmann::json j;
  j["name"] = s.name;
  j["scene"] = to_json(ctx.effective_scene());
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
  std::string xmf;
  if (!snapshots.empty()) {  // the sidecar's views go into run.h5 before it closes
    const io::XdmfLayout layout = io::xdmf_layout(h5.file(), "run.h5", grains, snapshots);
    io::write_xdmf_views(h5.file(), layout);
    xmf = io::xdmf_text(layout);
  }
  h5.finish();
  std::string files = "run.h5";
  if (!xmf.empty()) {
    io::write_text_atomic(dir + "/run.xmf", xmf);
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
