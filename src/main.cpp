// The sandfish command line: run, check, info, schema. Maps library errors
// to exit codes (docs/cli.md): 0 ok, 1 run failure or instability, 64 usage,
// 65 scene error, 74 I/O error, 130 interrupted.
#include <hdf5.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "sandfish/errors.hpp"
#include "sandfish/io/interchange.hpp"
#include "sandfish/run/console.hpp"
#include "sandfish/run/runner.hpp"
#include "sandfish/run/setup.hpp"
#include "sandfish/scene/scene.hpp"
#include "sandfish/scene/schema.hpp"
#include "sandfish/version.hpp"

namespace {
constexpr int kOk = 0, kFailure = 1, kUsage = 64, kSceneError = 65, kIoError = 74,
              kInterrupted = 130;
}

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
      "export", "Write a bed or checkpoint file as a LAMMPS data file (atom_style sphere) or CSV");
  std::string export_in, export_out, export_format = "auto";
  double export_unit = 1;
  exp->add_option("bed", export_in, "A sandfish bed or checkpoint file (HDF5)")->required();
  exp->add_option("out", export_out, "The file to write (.data: LAMMPS, .csv: CSV)")->required();
  exp->add_option("--format", export_format, "lammps-data, csv, or auto (by the extension)")
      ->check(CLI::IsMember({"auto", "lammps-data", "csv"}));
  exp->add_option("--length-unit", export_unit, "Metres per length unit of the output (1)")
      ->check(CLI::PositiveNumber);

  auto* info = app.add_subcommand("info", "Version, build flags and scene kinds");
  auto* schema = app.add_subcommand("schema", "Print the scene reference (Markdown)");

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
      std::printf("scene kinds:\n");
      for (const auto& f : sandfish::scene::scene_schema().fields)
        if (f.key == "kind")
          for (const auto& c : f.choices) std::printf("  %s\n", c.c_str());
      return kOk;
    }
    if (*exp) {
      const auto f = sandfish::io::read_grain_file(export_in);
      std::string fmt = export_format;
      if (fmt == "auto") {
        const std::string ext = std::filesystem::path(export_out).extension().string();
        if (ext == ".data" || ext == ".lmp")
          fmt = "lammps-data";
        else if (ext == ".csv")
          fmt = "csv";
        else
          throw sandfish::UsageError(export_out +
                                     ": name a .data (LAMMPS) or .csv file, or give --format");
      }
      if (fmt == "lammps-data")
        sandfish::io::write_lammps_data(export_out, f, export_unit);
      else
        sandfish::io::write_csv_grains(export_out, f, export_unit);
      std::printf("%zu grains written to %s (%s)\n", f.grains.size(), export_out.c_str(),
                  fmt.c_str());
      return kOk;
    }
    if (*schema) {
      std::cout << sandfish::scene::schema_markdown(sandfish::scene::scene_schema());
      return kOk;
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
