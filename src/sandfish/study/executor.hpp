#pragma once
// Running a study's runs: on this machine (N concurrent runs x T threads,
// never more threads than cores) or on a Slurm cluster (a job array per
// stage, afterok dependencies between stages). Both start every run the
// same way, `sandfish study-run DIR`, which resumes a run that left a
// checkpoint and keeps one that finished (docs/studies.md).
#include <functional>
#include <string>
#include <vector>

#include "sandfish/study/study.hpp"

namespace sandfish::study {

struct ExecOptions {
  std::string exe;  // the sandfish executable (this one)
  int jobs = 0;     // 0: the study's, else cores / threads
  int threads = 0;  // 0: each stage's
  bool quiet = false;
  std::vector<bool> selected;  // the runs to run (select_runs); empty: all
  // Called after each run that finished (the study's --archive packs it).
  std::function<void(const PlannedRun&)> on_finished;
};

// The plan as a table: stages, points, seeds, runs by state, estimated cost.
void print_plan(const Plan& plan, int jobs, int cores);

// The number of local jobs: `requested` (0: cores / threads), refused
// (UsageError) when jobs x threads exceeds the cores.
int local_jobs(const Plan& plan, int requested, int cores);

// Runs every unfinished run here (of opt.selected where given); returns the number that failed (a
// run whose input failed is not started and counts as failed). Ctrl-C stops the runs (each leaves
// its checkpoint) and throws Interrupted.
int run_local(Plan& plan, const ExecOptions& opt);

// Writes the sbatch scripts under <study>/slurm/ and submits them: one array
// per stage with unfinished runs, each depending (afterok) on the arrays of
// the stages it reads, and an aggregation job after all of them. Returns
// the job ids as "stage=id" lines, also kept in <study>/slurm/jobs.json.
std::string submit_slurm(const Plan& plan, const ExecOptions& opt);

// Run folders by state per stage and, for a Slurm study, the scheduler's
// state of each submitted job (squeue, then scontrol for finished jobs, or
// sacct where accounting is enabled).
void print_status(const Plan& plan);

// One run of a study (the `study-run` subcommand): dir/scene.yaml, resumed
// from dir/checkpoint.h5 if present, skipped if it finished.
void run_one(const std::string& dir, int threads);

// This executable's path (/proc/self/exe).
std::string self_exe();

}  // namespace sandfish::study
