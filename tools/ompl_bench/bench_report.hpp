// What handplan-ompl-bench makes of its runs: one summary row per (scenario,
// planner) with `handplan bench --json`'s keys (docs/FORMATS.md) plus a few, the
// printed table, a CSV of every run, and a benchmark log in OMPL's format
// (ompl::tools::Benchmark::saveResultsToStream's layout, as
// ompl_benchmark_statistics.py reads it into a database for Planner Arena).
#pragma once

#include <cmath>
#include <iosfwd>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "run_record.hpp"

namespace handplan::ompl_bench {

// The runs of one planner on one scenario.
struct PlannerRuns {
  std::string planner;
  std::vector<RunRecord> runs;
};

struct ScenarioRuns {
  std::string scenario;   // the file's name without .json
  std::vector<PlannerRuns> planners;
  // The straight start -> goal motion's naturalness (free or not), as `handplan bench` reports it.
  double straight_naturalness_mean = std::nan("");
  double straight_pmd_radius_mean = std::nan("");
};

// The q-quantile (linear between order statistics) of v; NaN when empty.
double quantile(std::vector<double> v, double q);

// One row: scenario, planner, mode (handplan's edge mode; null for OMPL's),
// runs, success_rate, median_us, p95_us, median_nodes, median_checks,
// median_path_length, median_dimension, naturalness_mean, naturalness_max
// (as `handplan bench --json`), and median_cpu_us, median_thread_cpu_us,
// pmd_time_ratio / pmd_cpu_ratio / pmd_checks_ratio (handplan-PMD's median
// wall time, CPU time, checks over this planner's; null without a pmd row).
nlohmann::json summary_rows(const ScenarioRuns& scenario);

// The table of summary rows, with the ratios.
void print_table(std::ostream& out, const nlohmann::json& rows, bool header);

// One CSV row per run (all scenarios), with a header.
void write_csv(const std::string& path, const std::vector<ScenarioRuns>& all);

struct LogMeta {
  std::string ompl_version;
  std::vector<std::string> status_names;  // OMPL's PlannerStatus texts
  std::string host;
  std::string start_time;                 // ISO 8601
  std::string setup;                      // free text: the method
  std::string cpu_info;
  std::uint64_t first_seed = 1;
  double time_limit_s = 0.0;
  double memory_limit_mb = 0.0;
  int runs = 0;
  double total_s = 0.0;
};

// One experiment (one scenario) in OMPL's benchmark log format.
void write_benchmark_log(const std::string& path, const ScenarioRuns& scenario, const LogMeta& meta);

}  // namespace handplan::ompl_bench
