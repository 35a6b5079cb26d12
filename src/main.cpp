// The sandfish command line: run, check, info, schema. Maps library errors
// to exit codes (docs/cli.md): 0 ok, 1 run failure or instability, 64 usage,
// 65 scene error, 74 I/O error, 130 interrupted.
#include <hdf5.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <thread>

#include "sandfish/dem/engine.hpp"
#include "sandfish/errors.hpp"
#include "sandfish/host.hpp"
#include "sandfish/io/interchange.hpp"
#include "sandfish/io/vtk.hpp"
#include "sandfish/run/console.hpp"
#include "sandfish/run/runner.hpp"
#include "sandfish/run/setup.hpp"
#include "sandfish/scene/scene.hpp"
#include "sandfish/scene/schema.hpp"
#include "sandfish/study/aggregate.hpp"
#include "sandfish/study/executor.hpp"
#include "sandfish/study/study.hpp"
#include "sandfish/version.hpp"

namespace {
constexpr int kOk = 0, kFailure = 1, kUsage = 64, kSceneError = 65, kIoError = 74,
              kInterrupted = 130;

// The figures of a study: scripts/plot_study.py of this source tree, with
// Debian's python3 (matplotlib); a missing script or module is a note, not
// a failure (the numbers are written already).
void plot_study(const std::string& folder, bool quiet) {
  const std::string script = std::string(SANDFISH_SOURCE_DIR) + "/scripts/plot_study.py";
  if (!std::filesystem::exists(script) || !std::filesystem::exists("/usr/bin/python3")) {
    std::printf("figures: skipped (%s or /usr/bin/python3 not found)\n", script.c_str());
    return;
  }
  const std::string cmd =
      "/usr/bin/python3 '" + script + "' '" + folder + "'" + (quiet ? " > /dev/null" : "");
  if (std::system(cmd.c_str()) != 0)
    std::printf("figures: %s failed (the numbers are written; run it again to see why)\n",
                script.c_str());
}

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// scripts/study_archive.py of this source tree (restore or pack), with
// Debian's python3; its exit status.
int study_archive(const std::string& verb, const std::string& from, const std::string& to,
                  bool quiet) {
  const std::string script = std::string(SANDFISH_SOURCE_DIR) + "/scripts/study_archive.py";
  if (!std::filesystem::exists(script) || !std::filesystem::exists("/usr/bin/python3"))
    throw sandfish::UsageError("--archive needs " + script +
                               " and /usr/bin/python3 with h5py (bash scripts/install-deps.sh)");
  const std::string cmd = "/usr/bin/python3 " + shell_quote(script) + " " + verb + " " +
                          shell_quote(from) + " " + shell_quote(to) + (quiet ? " > /dev/null" : "");
  std::fflush(stdout);
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : 128;
}

int run_study(const std::string& path, const std::string& out, const std::string& executor,
              bool dry_run, bool status, bool aggregate_only, bool replace_changed, bool no_plots,
              int jobs, int threads, bool quiet, const std::vector<std::string>& take_from,
              const std::vector<std::string>& only, const std::string& archive) {
  namespace st = sandfish::study;
  st::Study s = st::load_study(path);
  if (!out.empty()) s.output = std::filesystem::absolute(out).lexically_normal().string();
  if (threads > 0) {
    s.threads = threads;
    for (auto& g : s.stages) g.threads = 0;
  }
  if (!archive.empty() && !dry_run && !status && std::filesystem::exists(archive)) {
    // The archive's runs first, so the plan counts them finished (and
    // check_unchanged checks their scenes against the study).
    if (study_archive("restore", archive, s.output, quiet) != 0)
      throw sandfish::IoError(archive + ": restoring the study's archived runs failed (above)");
  }
  st::Plan plan = st::plan_study(s);
  if (dry_run && !archive.empty() && std::filesystem::exists(archive)) {
    // Nothing is restored here; the runs the archive holds count as finished,
    // as they will be once a real call has restored them.
    int archived = 0;
    for (auto& r : plan.runs)
      if (r.state != st::RunState::Finished &&
          std::filesystem::exists(std::filesystem::path(archive) / r.id / "ARCHIVED.json")) {
        r.state = st::RunState::Finished;
        ++archived;
      }
    std::printf(
        "%d run(s) not in the study folder are in the archive %s: counted finished "
        "(a call without --dry-run restores them first)\n",
        archived, archive.c_str());
  }
  if (status) {
    st::print_status(plan);
    return kOk;
  }
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int local = st::local_jobs(plan, jobs, cores);
  const std::vector<bool> selected = st::select_runs(plan, only);
  // What --only picks: its runs by state and their estimated cost.
  const auto print_selection = [&] {
    if (only.empty()) return;
    int n = 0, left = 0;
    double cost = 0;
    for (size_t i = 0; i < plan.runs.size(); ++i) {
      if (!selected[i]) continue;
      ++n;
      if (plan.runs[i].state == st::RunState::Finished) continue;
      ++left;
      cost += plan.runs[i].est_seconds;
      if (!quiet)
        std::printf("  --only: %s (%s)\n", plan.runs[i].id.c_str(),
                    st::state_name(plan.runs[i].state));
    }
    std::printf(
        "--only picks %d of %zu run(s) with what they read: %d to run, ~%.0f min of "
        "run time\n",
        n, plan.runs.size(), left, cost / 60);
  };
  if (dry_run) {
    st::print_plan(plan, local, cores);
    print_selection();
    return kOk;
  }
  if (!only.empty() && executor == "slurm")
    throw sandfish::UsageError(
        "--only runs a part of the study on this machine; with --executor slurm the whole "
        "study is submitted (leave --only out, or run the part here)");
  st::check_unchanged(plan, replace_changed);
  if (!take_from.empty()) {
    // Taken before the plan is printed, so its counts hold them.
    std::vector<std::string> missed;
    const auto taken = st::take_finished(plan, take_from, &missed);
    if (!quiet)
      for (const auto& t : taken) std::printf("took %s\n", t.c_str());
    for (const auto& m : missed) std::printf("%s\n", m.c_str());
    std::printf("took %zu finished run(s) from %zu other study folder(s), as hard links\n",
                taken.size(), take_from.size());
    // Planned again, so the estimates are scaled by the runs taken too (each
    // taken run passed first_change, the comparison check_unchanged makes).
    if (!taken.empty()) plan = st::plan_study(s);
  }
  if (!quiet) st::print_plan(plan, local, cores);
  print_selection();
  st::write_plan(plan);
  int failed = 0, pack_failed = 0;
  if (!aggregate_only) {
    st::ExecOptions opt;
    opt.exe = st::self_exe();
    opt.jobs = local;
    opt.quiet = quiet;
    opt.selected = selected;  // the same runs in the same order after --take-from
    if (!archive.empty())
      opt.on_finished = [&](const st::PlannedRun& r) {
        if (study_archive("pack", s.output, archive, true) != 0) {
          ++pack_failed;
          std::fprintf(stderr, "warning: packing %s into %s failed (its results are in %s)\n",
                       r.id.c_str(), archive.c_str(), r.dir.c_str());
        }
      };
    if (executor == "slurm") {
      std::printf("submitted to Slurm:\n%s", st::submit_slurm(plan, opt).c_str());
      std::printf("follow with: sandfish study %s --status (the last job aggregates)\n",
                  path.c_str());
      return kOk;
    }
    failed = st::run_local(plan, opt);
  }
  const auto res = st::aggregate(plan);
  const std::string report = st::write_results(plan, res);
  std::printf("results: %s (study.h5, study.csv, runs.csv beside it)\n", report.c_str());
  if (!no_plots) plot_study(s.output, quiet);
  // Every finished run in the archive, those finished before this call too.
  if (!archive.empty() && study_archive("pack", s.output, archive, quiet) != 0) ++pack_failed;
  if (pack_failed > 0)
    std::fprintf(stderr,
                 "error: packing the finished runs into %s failed (above); their results are "
                 "in the study folder, and 'scripts/study_archive.py pack %s %s' packs them\n",
                 archive.c_str(), s.output.c_str(), archive.c_str());
  if (failed > 0) {
    std::fprintf(stderr,
                 "error: %d run(s) of the study failed (their logs are named above); "
                 "the results hold the runs that finished\n",
                 failed);
    return kFailure;
  }
  return pack_failed > 0 ? kIoError : kOk;
}
}  // namespace

int main(int argc, char** argv) {
  // HDF5 closes what is still open at exit; a file whose writes failed (a
  // full disk) cannot be closed and its handler crashes there. Every file is
  // closed explicitly (a failed one is left marked partial), so skip it.
  H5dont_atexit();
  // sandfish reports every HDF5 failure itself, naming the file (io/h5.cpp).
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  CLI::App app{"sandfish: the sandfish lizard swimming through a DEM granular bed"};
  app.require_subcommand(1);
  std::string scene_path, out_dir;
  std::vector<std::string> sets;
  int threads = 0;
  bool resume = false, quiet = false;

  auto* run = app.add_subcommand("run", "Run a scene and write its results");
  run->add_option("scene", scene_path, "Scene file (YAML)")->required();
  run->add_option("-o,--output", out_dir, "Run folder (overrides output.dir)");
  run->add_option("--set", sets, "Override a scene key: --set key.path=value (repeatable)");
  run->add_option("--threads", threads, "Worker threads (overrides the scene's threads)")
      ->check(CLI::Range(1, 1024));
  run->add_flag("--resume", resume, "Continue from <run folder>/checkpoint.h5 if present");
  run->add_flag("-q,--quiet", quiet, "Print nothing (log.txt is still written)");
  bool overwrite = false;
  run->add_flag("--overwrite", overwrite,
                "Replace the results of an earlier run in the folder (they are removed first)");
  double max_memory_gb = 0;
  run->add_option("--max-memory", max_memory_gb,
                  "Refuse a run estimated to need more memory, in GB (default: three quarters "
                  "of this machine's)")
      ->check(CLI::PositiveNumber);
  std::string author;
  run->add_option("--author", author,
                  "The author recorded in run.h5 (/h5md/author; default $SANDFISH_AUTHOR or the "
                  "login name)");
  std::uint64_t stop_after = 0;
  run->add_option("--stop-after-step", stop_after,
                  "Stop as Ctrl-C does right after step N: checkpoint, results left partial "
                  "(continue with --resume)");

  auto* check = app.add_subcommand("check", "Validate a scene and print it resolved");
  check->add_option("scene", scene_path, "Scene file (YAML)")->required();
  check->add_option("--set", sets, "Override a scene key: --set key.path=value (repeatable)");

  auto* exp = app.add_subcommand(
      "export",
      "Write a bed or checkpoint file as a LAMMPS data file (atom_style sphere) or CSV, or a "
      "run's snapshots (run.h5) as VTK files (OUT.pvd)");
  std::string export_in, export_out, export_format = "auto";
  double export_unit = 1;
  exp->add_option("bed", export_in, "A sandfish bed or checkpoint file, or a run's run.h5")
      ->required();
  exp->add_option("out", export_out,
                  "The file to write (.data: LAMMPS, .csv: CSV, .pvd: VTK series of run.h5)")
      ->required();
  exp->add_option("--format", export_format, "lammps-data, csv, vtk, or auto (by the extension)")
      ->check(CLI::IsMember({"auto", "lammps-data", "csv", "vtk"}));
  exp->add_option("--length-unit", export_unit, "Metres per length unit of the output (1)")
      ->check(CLI::PositiveNumber);

  auto* info = app.add_subcommand("info", "Version, build flags and scene kinds");
  auto* schema = app.add_subcommand("schema", "Print the scene reference (Markdown)");
  bool schema_study = false;
  schema->add_flag("--study", schema_study, "Print the study file reference instead");

  auto* study = app.add_subcommand(
      "study", "Plan, run and aggregate a study: parameter points x seeds, in stages");
  std::string study_path, executor = "local";
  bool dry_run = false, status = false, aggregate_only = false, replace_changed = false,
       no_plots = false;
  int jobs = 0;
  std::vector<std::string> take_from;
  study->add_option("study", study_path, "Study file (YAML; docs/study-reference.md)")->required();
  study->add_option("-o,--output", out_dir, "The study folder (overrides the study's output)");
  study->add_option("--executor", executor, "local (this machine) or slurm (sbatch job arrays)")
      ->check(CLI::IsMember({"local", "slurm"}));
  study->add_flag("--dry-run", dry_run, "Print the plan and its estimated cost; run nothing");
  study->add_flag("--status", status,
                  "Print each stage's runs by state and the Slurm jobs' states");
  study->add_flag("--aggregate-only", aggregate_only,
                  "Aggregate the finished runs (study.h5, study.csv, report.md); run nothing");
  study->add_flag("--replace-changed", replace_changed,
                  "Discard the results of runs whose scene the study has changed, and run them "
                  "again");
  study->add_flag("--no-plots", no_plots, "Skip the figures (scripts/plot_study.py)");
  study->add_option("--take-from", take_from,
                    "Another study's folder: its finished runs that are runs of this study (the "
                    "same scene but for name, threads and output) are taken as hard links, not "
                    "run again (repeatable)");
  std::string archive;
  study->add_option("--archive", archive,
                    "A study archive (scripts/study_archive.py): its runs are restored into the "
                    "study folder first, and every run is packed into it as it finishes");
  std::vector<std::string> only;
  study
      ->add_option("--only", only,
                   "Run only the runs whose id matches this glob (e.g. 'swims/body=tapered*'), "
                   "and the runs they read (repeatable); the rest wait for a later call")
      ->allow_extra_args(false);
  study->add_option("--jobs", jobs, "Runs at once on this machine (default: cores / threads)")
      ->check(CLI::Range(1, 1024));
  study->add_option("--threads", threads, "Threads per run (overrides the study's)")
      ->check(CLI::Range(1, 1024));
  study->add_flag("-q,--quiet", quiet, "Print only the plan's totals and the result files");

  auto* study_run = app.add_subcommand(
      "study-run", "Run one run folder of a study (DIR/scene.yaml; resumes from its checkpoint)");
  std::string run_dir;
  study_run->add_option("dir", run_dir, "The run folder")->required();
  study_run->add_option("--threads", threads, "Worker threads")->check(CLI::Range(1, 1024));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? kOk : kUsage;
  }

  std::string cmdline;
  for (int i = 0; i < argc; ++i) cmdline += (i ? " " : "") + std::string(argv[i]);

  try {
    if (*info) {
      std::printf("sandfish %s (%s)\nbuild: %s, %s, C++20, OpenMP, Bullet double precision\n",
                  sandfish::kVersion, sandfish::kGitVersion, sandfish::kBuildType,
                  sandfish::kCompiler);
      std::printf("pair kernel: %s\nhost: %s, %u logical CPUs\n", sandfish::dem::pair_kernel_isa(),
                  sandfish::host_cpu().c_str(), sandfish::host_logical_cpus());
      std::printf("scene kinds:\n");
      for (const auto& f : sandfish::scene::scene_schema().fields)
        if (f.key == "kind")
          for (const auto& c : f.choices) std::printf("  %s\n", c.c_str());
      return kOk;
    }
    if (*exp) {
      std::string fmt = export_format;
      if (fmt == "auto") {
        const std::string ext = std::filesystem::path(export_out).extension().string();
        if (ext == ".data" || ext == ".lmp")
          fmt = "lammps-data";
        else if (ext == ".csv")
          fmt = "csv";
        else if (ext == ".pvd")
          fmt = "vtk";
        else
          throw sandfish::UsageError(
              export_out + ": name a .data (LAMMPS), .csv or .pvd (VTK) file, or give --format");
      }
      if (fmt == "vtk") {
        const auto v = sandfish::io::export_vtk(export_in, export_out);
        std::printf("%zu snapshots of %zu grains and %zu bodies written to %s (files in %s_vtk/)\n",
                    v.snapshots, v.grains, v.bodies.size(), export_out.c_str(),
                    (std::filesystem::path(export_out).parent_path() /
                     std::filesystem::path(export_out).stem())
                        .string()
                        .c_str());
        return kOk;
      }
      const auto f = sandfish::io::read_grain_file(export_in);
      if (fmt == "lammps-data")
        sandfish::io::write_lammps_data(export_out, f, export_unit);
      else
        sandfish::io::write_csv_grains(export_out, f, export_unit);
      std::printf("%zu grains written to %s (%s)\n", f.grains.size(), export_out.c_str(),
                  fmt.c_str());
      return kOk;
    }
    if (*schema) {
      std::cout << (schema_study
                        ? sandfish::study::study_reference_markdown()
                        : sandfish::scene::schema_markdown(sandfish::scene::scene_schema()));
      return kOk;
    }
    if (*study_run) {
      sandfish::run::install_signal_handlers();
      sandfish::study::run_one(run_dir, threads);
      return kOk;
    }
    if (*study) {
      sandfish::run::install_signal_handlers();
      return run_study(study_path, out_dir, executor, dry_run, status, aggregate_only,
                       replace_changed, no_plots, jobs, threads, quiet, take_from, only, archive);
    }
    const sandfish::scene::Scene scene = sandfish::scene::load_scene(scene_path, sets);
    if (*check) {
      const auto ts = sandfish::run::choose_time_step(scene, sandfish::run::smallest_radius(scene));
      std::printf("# %s: valid (kind %s)\n", scene_path.c_str(), scene.kind.c_str());
      if (ts.contact_time > 0)
        std::printf("# dt = %.4g s (%s), %.1f steps per shortest contact\n", ts.dt,
                    ts.automatic ? "auto" : "set", ts.steps_per_contact);
      else
        std::printf("# dt = %.4g s (%s)\n", ts.dt, ts.automatic ? "auto" : "set");
      std::printf("%s", scene.resolved_yaml.c_str());
      if (scene.swimmer) {  // load and check the body mesh too
        const auto body = sandfish::run::swimmer_body(scene);
        std::printf("# body: %s, %zu segments, %.4g m long, %.4g kg\n", scene.swimmer->mesh.c_str(),
                    body.segments.size(), body.length, body.mass);
      }
      return kOk;
    }
    sandfish::run::install_signal_handlers();
    sandfish::run::RunOptions opt;
    opt.out_dir = out_dir;
    opt.threads = threads;
    opt.resume = resume;
    opt.quiet = quiet;
    opt.interrupt_after_step = stop_after;
    opt.overwrite = overwrite;
    opt.author = author;
    opt.max_memory = max_memory_gb * 1e9;
    opt.command_line = cmdline;
    sandfish::run::run_scene(scene, opt);
    return kOk;
  } catch (const sandfish::SceneError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kSceneError;
  } catch (const sandfish::UsageError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kUsage;
  } catch (const sandfish::IoError& e) {
    std::fprintf(stderr, "I/O error: %s\n", e.what());
    return kIoError;
  } catch (const sandfish::Interrupted& e) {
    std::fprintf(stderr, "interrupted: %s\n", e.what());
    return kInterrupted;
  } catch (const sandfish::InstabilityError& e) {
    std::fprintf(stderr, "instability: %s\n", e.what());
    return kFailure;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr,
                 "error: out of memory (scene %s): the run needs more memory than this machine "
                 "has; use fewer grains, or lower --max-memory so the estimate refuses it first\n",
                 scene_path.c_str());
    return kFailure;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kFailure;
  }
}
