#include "sandfish/run/runner.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "sandfish/errors.hpp"
#include "sandfish/parallel.hpp"
#include "sandfish/run/console.hpp"
#include "sandfish/run/grain_run.hpp"
#include "sandfish/run/results.hpp"
#include "sandfish/run/rft_run.hpp"
#include "sandfish/run/setup.hpp"
#include "sandfish/run/vacuum.hpp"
#include "sandfish/version.hpp"
#include "sandfish/wall_clock.hpp"

namespace sandfish::run {
namespace fs = std::filesystem;

namespace {

// One run per folder: a second run would overwrite the first one's files.
// The lock file is created exclusively, holds "host pid", and is removed
// when the run ends; a lock whose process is gone (same host, no such pid:
// a killed run) is taken over.
class FolderLock {
 public:
  explicit FolderLock(const std::string& dir) : path_(dir + "/run.lock") {
    for (int attempt = 0; attempt < 2; ++attempt) {
      const int fd = ::open(path_.c_str(), O_CREAT | O_EXCL | O_WRONLY, 0644);
      if (fd >= 0) {
        const std::string who = host() + " " + std::to_string(::getpid()) + "\n";
        if (::write(fd, who.data(), who.size()) < 0) { /* the lock holds without its owner */
        }
        ::close(fd);
        return;
      }
      if (errno != EEXIST)
        throw IoError(
            fmt::format("{}: cannot create the lock file: {}", path_, std::strerror(errno)));
      if (attempt == 0 && owner_gone()) fs::remove(path_);
    }
    throw IoError(path_ + ": another run (" + owner() +
                  ") is using this folder; wait for it, or choose another folder with -o DIR");
  }
  ~FolderLock() {
    std::error_code ec;
    fs::remove(path_, ec);
  }
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  static std::string host() {
    char h[256] = {};
    ::gethostname(h, sizeof h - 1);
    return h;
  }
  std::string owner() const {
    std::ifstream f(path_);
    std::string h, pid;
    f >> h >> pid;
    return pid.empty() ? "owner unknown" : "pid " + pid + " on " + h;
  }
  // The lock's process is gone: on this host, and no process has its pid.
  bool owner_gone() const {
    std::ifstream f(path_);
    std::string h;
    long pid = 0;
    if (!(f >> h >> pid) || h != host() || pid <= 0) return false;
    return ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
  }
  std::string path_;
};

// The files a run writes into its folder (log.txt is kept by --resume).
constexpr const char* kOutputs[] = {"summary.json",
                                    "run.h5",
                                    "run.h5.partial",
                                    "run.xmf",
                                    "bed.h5",
                                    "bed.h5.partial",
                                    "bed-off-target.h5",
                                    "checkpoint.h5",
                                    "checkpoint.h5.partial",
                                    "log.txt"};

// A fresh run into a folder holding results: refused without --overwrite
// (nothing is lost by a slip of -o), and with it the old files go first (no
// stale bed.h5 or summary.json beside the new run's).
void clear_folder(const std::string& dir, const RunOptions& opt) {
  // A study archive's run (scripts/study_archive.py) is kept, not replaced:
  // an archived scene's output.dir is that folder.
  if (fs::exists(fs::path(dir) / "ARCHIVED.json"))
    throw UsageError(fmt::format(
        "{} is a run of a study archive (it holds ARCHIVED.json), which a run does not write "
        "into; choose another folder with -o DIR",
        dir));
  if (opt.resume) return;
  std::vector<std::string> found;
  for (const char* f : kOutputs)
    if (fs::exists(fs::path(dir) / f) && std::string(f) != "log.txt") found.emplace_back(f);
  if (found.empty()) return;
  if (!opt.overwrite) {
    std::string list;
    for (const auto& f : found) list += (list.empty() ? "" : ", ") + f;
    throw UsageError(fmt::format(
        "{} holds an earlier run's results ({}); add --overwrite to replace them (they are "
        "removed first), --resume to continue that run, or choose another folder with -o DIR",
        dir, list));
  }
  for (const char* f : kOutputs) {
    std::error_code ec;
    fs::remove(fs::path(dir) / f, ec);
    if (ec) throw IoError(fmt::format("{}/{}: cannot remove: {}", dir, f, ec.message()));
  }
}

}  // namespace

RunResult run_scene(const scene::Scene& s, const RunOptions& opt) {
  const double wall0 = wall_seconds();
  const std::string dir = opt.out_dir.empty() ? s.output.dir : opt.out_dir;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw IoError(dir + ": cannot create the run folder: " + ec.message());
  const FolderLock lock(dir);
  clear_folder(dir, opt);
  check_memory(s, opt.max_memory);
  const int threads = opt.threads > 0 ? opt.threads : s.threads;
  if (threads > 0) set_threads(threads);

  Console con(opt.quiet);
  con.open_log(dir + "/log.txt");
  RunContext ctx{s, opt, con, dir, max_threads(), wall0, std::nullopt};
  con.line(fmt::format("sandfish {} ({}), scene '{}' ({}), kind {}, {} threads", kVersion,
                       kGitVersion, s.name, s.source.empty() ? "inline" : s.source, s.kind,
                       ctx.threads));
  try {
    if (s.kind == "vacuum") return run_vacuum(ctx);
    if (s.kind == "rft") return run_rft(ctx);
    return run_with_grains(ctx);
  } catch (const IoError& e) {
    // A write failed (a full disk): the results are left partial; say what
    // can still be saved.
    if (!fs::exists(dir + "/checkpoint.h5")) throw;
    throw IoError(std::string(e.what()) + "; the last checkpoint is in " + dir +
                  "/checkpoint.h5: free space and run again with --resume");
  }
}

}  // namespace sandfish::run
