#include "sandfish/study/executor.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "sandfish/errors.hpp"
#include "sandfish/io/atomic.hpp"
#include "sandfish/run/console.hpp"
#include "sandfish/run/runner.hpp"
#include "sandfish/scene/scene.hpp"

namespace sandfish::study {
namespace fs = std::filesystem;

namespace {

std::string hms(double s) {
  const long t = std::lround(std::max(0.0, s));
  if (t >= 3600) return fmt::format("{}h{:02d}m", t / 3600, static_cast<int>(t / 60 % 60));
  if (t >= 60) return fmt::format("{}m{:02d}s", t / 60, static_cast<int>(t % 60));
  return fmt::format("{}s", t);
}

// The last non-empty line of a file (a failed run's error message).
std::string last_line(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return last;
}

std::string capture(const std::string& cmd, int* status = nullptr) {
  std::string out;
  FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return out;
  char buf[4096];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  const int st = ::pclose(p);
  if (status) *status = WIFEXITED(st) ? WEXITSTATUS(st) : 128;
  return out;
}

std::string quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

bool on_path(const std::string& prog) {
  int st = 0;
  capture("command -v " + prog + " >/dev/null", &st);
  return st == 0;
}

}  // namespace

std::string self_exe() {
  std::error_code ec;
  const auto p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("sandfish") : p.string();
}

int local_jobs(const Plan& plan, int requested, int cores) {
  int threads = 1;
  for (const auto& r : plan.runs) threads = std::max(threads, r.threads);
  int jobs = requested > 0 ? requested : plan.study.jobs;
  if (jobs <= 0) jobs = std::max(1, cores / threads);
  if (jobs * threads > cores)
    throw UsageError(fmt::format(
        "{} jobs x {} threads = {} threads on {} cores: runs would wait on each other's cores "
        "(and GOMP's spin-wait makes that far slower); {}",
        jobs, threads, jobs * threads, cores,
        threads <= cores ? fmt::format("use --jobs {}", std::max(1, cores / threads))
                         : fmt::format("use --threads {} (or fewer)", cores)));
  return jobs;
}

void print_plan(const Plan& plan, int jobs, int cores) {
  const Study& st = plan.study;
  std::printf("study '%s' (%s)\n  folder %s\n  seeds:", st.name.c_str(), st.file.c_str(),
              st.output.c_str());
  for (auto s : st.seeds) std::printf(" %llu", static_cast<unsigned long long>(s));
  std::printf("\n");
  double total = 0, left = 0;
  int n_left = 0;
  for (size_t si = 0; si < st.stages.size(); ++si) {
    const Stage& sg = st.stages[si];
    const auto runs = plan.of_stage(static_cast<int>(si));
    std::map<RunState, int> by;
    double cost = 0, grains = 0, steps = 0;
    bool measured = false, by_kind = false;
    std::string kind;
    for (int q : runs) {
      const auto& r = plan.runs[q];
      ++by[r.state];
      grains = std::max(grains, r.est_grains);
      steps = std::max(steps, r.est_steps);
      measured = measured || r.est_measured;
      by_kind = by_kind || r.est_by_kind;
      kind = r.kind;
      total += r.est_seconds;
      if (r.state != RunState::Finished) {
        cost += r.est_seconds;
        left += r.est_seconds;
        ++n_left;
      }
    }
    std::printf(
        "  stage %-12s %-5s %zu point(s) x %s = %zu runs (%d finished, %d partial, %d to run); "
        "~%.3g grains, ~%.3g steps each; %s of runs left (%s)\n",
        sg.name.c_str(), kind.c_str(), sg.points.size(),
        sg.per_seed
            ? fmt::format("{} seeds", (sg.seeds.empty() ? st.seeds : sg.seeds).size()).c_str()
            : "1",
        runs.size(), by[RunState::Finished], by[RunState::Partial], by[RunState::New], grains,
        steps, hms(cost).c_str(),
        measured  ? "scaled by its finished runs"
        : by_kind ? fmt::format("scaled by the study's finished {} runs", kind).c_str()
                  : "rough model");
    for (size_t pi = 0; pi < sg.points.size() && pi < 12; ++pi)
      std::printf("      %s\n", sg.points[pi].describe().c_str());
    if (sg.points.size() > 12) std::printf("      ... %zu more\n", sg.points.size() - 12);
  }
  std::printf(
      "  %d run(s) to do, ~%s of run time (~%s on %d core(s) as %d job(s)); the whole study "
      "~%s\n",
      n_left, hms(left).c_str(), hms(left / std::max(1, jobs)).c_str(), cores, jobs,
      hms(total).c_str());
}

int run_local(Plan& plan, const ExecOptions& opt) {
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int jobs = local_jobs(plan, opt.jobs, cores);
  struct Child {
    int run;
    std::chrono::steady_clock::time_point t0;
  };
  std::map<pid_t, Child> running;
  std::vector<int> todo;
  for (size_t i = 0; i < plan.runs.size(); ++i)
    if (plan.runs[i].state != RunState::Finished && (opt.selected.empty() || opt.selected[i]))
      todo.push_back(static_cast<int>(i));
  std::vector<bool> failed(plan.runs.size(), false);
  int n_failed = 0, done = 0;
  const int total = static_cast<int>(todo.size());
  auto say = [&](const std::string& s) {
    if (!opt.quiet) std::printf("%s\n", s.c_str()), std::fflush(stdout);
  };
  say(fmt::format("running {} run(s), {} at a time", total, jobs));
  while (!todo.empty() || !running.empty()) {
    if (run::interrupted()) {
      for (auto& [pid, c] : running) ::kill(pid, SIGINT);
      for (auto& [pid, c] : running) {
        int st;
        ::waitpid(pid, &st, 0);
      }
      throw Interrupted(fmt::format(
          "study stopped: {} run(s) were running and left their checkpoints; run the same "
          "command to go on where it stopped",
          running.size()));
    }
    // Start what may start: free slots, inputs finished.
    for (auto it = todo.begin(); it != todo.end() && static_cast<int>(running.size()) < jobs;) {
      PlannedRun& r = plan.runs[*it];
      bool blocked = false, lost = false;
      for (int q : r.needs) {
        if (failed[q]) lost = true;
        if (plan.runs[q].state != RunState::Finished) blocked = true;
      }
      if (lost) {
        failed[*it] = true;
        ++n_failed;
        say(fmt::format("  skipped {}: a run it reads failed", r.id));
        it = todo.erase(it);
        continue;
      }
      if (blocked) {
        ++it;
        continue;
      }
      const std::string log = (fs::path(r.dir) / "study-run.log").string();
      const pid_t pid = ::fork();
      if (pid < 0)
        throw IoError(std::string("cannot start a run: fork failed: ") + strerror(errno));
      if (pid == 0) {
        ::setpgid(0, 0);  // Ctrl-C reaches the study, which stops the runs once
        const int fd = ::open(log.c_str(), O_CREAT | O_WRONLY | O_TRUNC, 0644);
        if (fd >= 0) {
          ::dup2(fd, 1);
          ::dup2(fd, 2);
          ::close(fd);
        }
        const std::string t = std::to_string(r.threads);
        ::setenv("OMP_NUM_THREADS", t.c_str(), 1);
        if (jobs > 1) ::setenv("OMP_WAIT_POLICY", "passive", 1);
        ::execl(opt.exe.c_str(), opt.exe.c_str(), "study-run", r.dir.c_str(), "--threads",
                t.c_str(), static_cast<char*>(nullptr));
        std::fprintf(stderr, "error: cannot start %s: %s\n", opt.exe.c_str(), strerror(errno));
        ::_exit(127);
      }
      running[pid] = {*it, std::chrono::steady_clock::now()};
      say(fmt::format("  started  {} ({} thread{})", r.id, r.threads, r.threads > 1 ? "s" : ""));
      it = todo.erase(it);
    }
    if (running.empty() && !todo.empty()) {
      // Nothing runs and nothing may start: a dependency cycle cannot occur
      // (inputs name earlier stages), so this is a run whose input is not
      // in the plan; refuse rather than spin.
      throw UsageError("study: " + plan.runs[todo.front()].id + " waits on a run that never runs");
    }
    int st = 0;
    const pid_t pid = ::waitpid(-1, &st, WNOHANG);
    if (pid <= 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      continue;
    }
    auto c = running.find(pid);
    if (c == running.end()) continue;
    PlannedRun& r = plan.runs[c->second.run];
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - c->second.t0).count();
    running.erase(c);
    ++done;
    const int code = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    r.state = run_state(r.dir);
    if (code == 0 && r.state == RunState::Finished) {
      say(fmt::format("  [{}/{}] {} finished in {}", done, total, r.id, hms(wall)));
      if (opt.on_finished) opt.on_finished(r);
    } else if (code == 130) {
      r.state = RunState::Partial;
      say(fmt::format("  [{}/{}] {} interrupted (checkpoint kept)", done, total, r.id));
    } else {
      failed[c->second.run] = true;
      ++n_failed;
      say(fmt::format("  [{}/{}] {} FAILED (exit {}): {} (log: {}/study-run.log)", done, total,
                      r.id, code, last_line((fs::path(r.dir) / "study-run.log").string()), r.dir));
    }
  }
  return n_failed;
}

std::string submit_slurm(const Plan& plan, const ExecOptions& opt) {
  if (!on_path("sbatch"))
    throw UsageError(
        "sbatch not found: the Slurm executor submits through the cluster's sbatch (on this "
        "machine: bash scripts/slurm-local.sh start, then export SLURM_CONF as it prints)");
  const Study& st = plan.study;
  const fs::path dir = fs::path(st.output) / "slurm";
  fs::create_directories(dir);
  std::map<int, std::string> stage_job;  // stage -> job id submitted now
  std::string lines;
  nlohmann::json jobs = nlohmann::json::object();
  const fs::path jobs_file = dir / "jobs.json";
  if (fs::exists(jobs_file)) {
    std::ifstream in(jobs_file);
    try {
      jobs = nlohmann::json::parse(in);
    } catch (const std::exception&) {
      jobs = nlohmann::json::object();
    }
  }
  nlohmann::json now = nlohmann::json::object();
  auto sbatch = [&](const std::string& args, const fs::path& script) {
    int status = 0;
    const std::string out =
        capture("sbatch --parsable " + args + " " + quote(script.string()), &status);
    std::string id = out.substr(0, out.find_first_of(";\n"));
    if (status != 0 || id.empty() || id.find_first_not_of("0123456789") != std::string::npos)
      throw IoError("sbatch " + script.string() + " failed: " + out);
    return id;
  };
  std::string common;
  if (!st.slurm.partition.empty()) common += " --partition=" + quote(st.slurm.partition);
  if (!st.slurm.time_limit.empty()) common += " --time=" + quote(st.slurm.time_limit);
  if (!st.slurm.account.empty()) common += " --account=" + quote(st.slurm.account);
  if (!st.slurm.mem_per_cpu.empty()) common += " --mem-per-cpu=" + quote(st.slurm.mem_per_cpu);
  std::vector<std::string> all;
  for (size_t si = 0; si < st.stages.size(); ++si) {
    std::vector<int> runs;
    int threads = 1;
    for (int q : plan.of_stage(static_cast<int>(si)))
      if (plan.runs[q].state != RunState::Finished) {
        runs.push_back(q);
        threads = std::max(threads, plan.runs[q].threads);
      }
    if (runs.empty()) continue;
    const std::string name = st.stages[si].name;
    std::string list;
    for (int q : runs) list += plan.runs[q].dir + "\n";
    io::write_text_atomic((dir / (name + ".runs")).string(), list);
    const fs::path script = dir / (name + ".sbatch");
    io::write_text_atomic(
        script.string(),
        fmt::format("#!/bin/bash\n"
                    "# Stage '{}' of study '{}': one array task per run (written by sandfish "
                    "study --executor slurm).\n"
                    "#SBATCH --job-name=sf-{}-{}\n"
                    "#SBATCH --array=0-{}\n"
                    "#SBATCH --cpus-per-task={}\n"
                    "#SBATCH --output={}/{}-%a.out\n"
                    "set -euo pipefail\n"
                    "export OMP_NUM_THREADS={} OMP_WAIT_POLICY=passive\n"
                    "run=$(sed -n \"$((SLURM_ARRAY_TASK_ID + 1))p\" {})\n"
                    "exec {} study-run \"$run\" --threads {}\n",
                    name, st.name, st.name, name, runs.size() - 1, threads, dir.string(), name,
                    threads, quote((dir / (name + ".runs")).string()), quote(opt.exe), threads));
    std::vector<std::string> deps;
    for (const auto& in : st.stages[si].inputs) {
      const auto it = stage_job.find(st.stage_index(in.stage));
      if (it != stage_job.end()) deps.push_back(it->second);
    }
    std::string args = common;
    if (!deps.empty()) {
      std::string d;
      for (const auto& x : deps) d += ":" + x;
      args += " --dependency=afterok" + d;
    }
    if (!st.slurm.extra.empty()) args += " " + st.slurm.extra;
    const std::string id = sbatch(args, script);
    stage_job[static_cast<int>(si)] = id;
    now[name] = id;
    all.push_back(id);
    lines += fmt::format("{}={} ({} array tasks)\n", name, id, runs.size());
  }
  if (!all.empty()) {
    const fs::path script = dir / "aggregate.sbatch";
    io::write_text_atomic(
        script.string(),
        fmt::format("#!/bin/bash\n# Aggregates study '{}' once its stages' jobs have ended.\n"
                    "#SBATCH --job-name=sf-{}-aggregate\n#SBATCH --cpus-per-task=1\n"
                    "#SBATCH --output={}/aggregate.out\n"
                    "exec {} study {} -o {} --aggregate-only -q\n",
                    st.name, st.name, dir.string(), quote(opt.exe), quote(st.file),
                    quote(st.output)));
    std::string d;
    for (const auto& x : all) d += ":" + x;
    const std::string id = sbatch(common + " --dependency=afterany" + d, script);
    now["aggregate"] = id;
    lines += fmt::format("aggregate={}\n", id);
  }
  jobs["submissions"].push_back(now);
  io::write_text_atomic(jobs_file.string(), jobs.dump(2) + "\n");
  return lines;
}

void print_status(const Plan& plan) {
  const Study& st = plan.study;
  std::printf("study '%s' in %s\n", st.name.c_str(), st.output.c_str());
  for (size_t si = 0; si < st.stages.size(); ++si) {
    std::map<RunState, int> by;
    std::vector<std::string> partial;
    for (int q : plan.of_stage(static_cast<int>(si))) {
      const auto s = run_state(plan.runs[q].dir);
      ++by[s];
      if (s == RunState::Partial) partial.push_back(plan.runs[q].id);
    }
    std::printf("  stage %-12s %d finished, %d partial or running, %d to run\n",
                st.stages[si].name.c_str(), by[RunState::Finished], by[RunState::Partial],
                by[RunState::New]);
    for (const auto& p : partial) std::printf("      partial: %s\n", p.c_str());
  }
  const fs::path jobs_file = fs::path(st.output) / "slurm" / "jobs.json";
  if (!fs::exists(jobs_file)) return;
  nlohmann::json jobs;
  try {
    std::ifstream in(jobs_file);
    jobs = nlohmann::json::parse(in);
  } catch (const std::exception&) {
    return;
  }
  if (!jobs.contains("submissions") || jobs["submissions"].empty()) return;
  const auto& last = jobs["submissions"].back();
  std::printf("  Slurm jobs of the last submission:\n");
  for (auto it = last.begin(); it != last.end(); ++it) {
    const std::string id = it.value().get<std::string>();
    // Running and pending tasks from squeue; ended ones from sacct where
    // accounting is on, else from scontrol (kept for MinJobAge).
    int status = 0;
    std::map<std::string, int> states;
    const std::string q = capture("squeue -h -r -j " + id + " -o %T", &status);
    if (status == 0) {
      std::istringstream in(q);
      for (std::string s; in >> s;) ++states[s];
    }
    const std::string sa = capture("sacct -n -P -X -j " + id + " -o State", &status);
    if (status == 0) {
      std::istringstream in(sa);
      for (std::string s; std::getline(in, s);)
        if (!s.empty() && s != "RUNNING" && s != "PENDING") ++states[s.substr(0, s.find(' '))];
    } else {
      const std::string sc = capture("scontrol -o show job " + id, &status);
      std::istringstream in(sc);
      for (std::string line; std::getline(in, line);) {
        const auto p = line.find("JobState=");
        if (p == std::string::npos) continue;
        const std::string s = line.substr(p + 9, line.find(' ', p) - p - 9);
        if (s != "RUNNING" && s != "PENDING") ++states[s];
      }
    }
    std::string text;
    for (const auto& [s, n] : states)
      text += fmt::format("{}{} {}", text.empty() ? "" : ", ", n, s);
    std::printf("    %-12s job %-8s %s\n", it.key().c_str(), id.c_str(),
                text.empty() ? "(no longer known to the scheduler)" : text.c_str());
  }
}

void run_one(const std::string& dir, int threads) {
  const fs::path d(dir);
  if (run_state(dir) == RunState::Finished) {
    std::printf("%s: finished earlier; kept\n", dir.c_str());
    return;
  }
  const scene::Scene s = scene::load_scene((d / "scene.yaml").string());
  run::RunOptions opt;
  opt.out_dir = dir;
  opt.threads = threads;
  opt.quiet = true;
  opt.resume = fs::exists(d / "checkpoint.h5");
  opt.overwrite = !opt.resume;
  opt.command_line = self_exe() + " study-run " + dir;
  run::run_scene(s, opt);
}

}  // namespace sandfish::study
