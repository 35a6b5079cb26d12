#pragma once
// A study's results per point over its seeds: every number of every finished
// run's summary.json as mean, standard deviation, standard error and 95 %
// Student-t interval; summary lists (profiles such as a bed's pressure
// against depth) element by element; the `compare` differences with Welch
// intervals. Written as study.h5, study.csv (one row per point), runs.csv
// (one row per run) and report.md (docs/studies.md).
#include <map>
#include <string>
#include <vector>

#include "sandfish/study/stats.hpp"
#include "sandfish/study/study.hpp"

namespace sandfish::study {

struct PointResult {
  int stage = 0, point = 0;
  std::vector<int> runs;  // finished runs (plan indices)
  std::map<std::string, Estimate> scalars;
  std::map<std::string, std::vector<Estimate>> lists;  // element-wise
};

struct CompareResult {
  Compare cmp;
  int point_a = 0, point_b = 0;  // within the stage
  std::string label;             // the other parameters both points share
  std::map<std::string, Difference> diffs;
};

struct StudyResult {
  std::vector<PointResult> points;
  std::vector<CompareResult> compares;
  // Per run: its summary's numbers (flattened, dotted keys).
  std::map<int, std::map<std::string, double>> run_values;
};

// Every number of a summary.json, flattened to dotted keys; lists of
// numbers go to `lists`. Strings, booleans and the scene are left out.
void flatten(const std::string& json_text, std::map<std::string, double>& scalars,
             std::map<std::string, std::vector<double>>& lists);

// The unit of a summary key from its suffix ("_m_s" -> "m s-1"; H5MD's
// grammar), "" when it has none.
std::string unit_of(const std::string& key);

StudyResult aggregate(const Plan& plan);

// Writes study.h5, study.csv, runs.csv and report.md into the study folder
// (each atomically). Returns report.md's path.
std::string write_results(const Plan& plan, const StudyResult& res);

}  // namespace sandfish::study
