// The scaling study (docs/SCENARIOS.md): planning time and collision checks
// versus the number of obstacles and versus the arm. For each arm, one base
// scene (its table) grows by the clutter generator's items around the grasp
// target (tools/scenes/clutter.hpp: the first N-1 items of one seeded draw,
// so the scenes nest), and each planner runs seeds 1..runs on every size.
// Host only.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "run_planner.hpp"

namespace handplan::scaling {

// An arm of the study: its robot and the base scenario the clutter grows from.
struct ArmCase {
  std::string robot;      // "sah_arm3", "sah_tx90"
  std::string base;       // a scenario file for that robot
};

// The arms compared, with comparable tasks: iros09-scenario1 and its TX90
// version (the same table, palm poses and hand postures).
std::vector<ArmCase> default_arms(const std::string& config_dir);

struct ScalingOptions {
  int runs = 5;                                      // seeds 1..runs per point
  std::vector<int> counts{1, 2, 4, 8, 16, 32, 64};   // obstacles in the scene (the table included)
  std::vector<std::string> planners = io::planner_name_list();
  std::vector<ArmCase> arms;
  std::uint64_t clutter_seed = 1;
  std::int64_t max_checks = 300000;                  // per run; a run that spends them fails
  std::string keep = "floor";                        // the base obstacle(s) every scene keeps
  std::string out_dir;                               // scenes/ is written here
};

// One planner run.
struct RunRecord {
  std::string arm;
  int arm_dofs = 0;
  int obstacles = 0;
  std::string planner;
  int seed = 0;
  bool solved = false;
  std::string status;
  double time_us = 0.0;
  std::int64_t checks = 0;
  int nodes = 0;
  double path_length = 0.0;
};

// One point of the study: medians over all runs (failed ones included: they
// stop at max_checks or a full roadmap, and their time counts), path length
// over solved runs only.
struct ScalingRow {
  std::string arm;
  int arm_dofs = 0;
  int obstacles = 0;
  std::string planner;
  int runs = 0;
  int solved = 0;
  double success_rate = 0.0;
  double median_time_us = 0.0;
  double p95_time_us = 0.0;
  double median_checks = 0.0;
  double median_nodes = 0.0;
  double median_path_length = 0.0;  // NaN when nothing was solved
};

// Runs the study; progress goes to `log`.
std::vector<ScalingRow> run_scaling(const ScalingOptions& options, std::vector<RunRecord>& runs, std::ostream& log);

// The CSV columns, in order (the header line).
const std::vector<std::string>& csv_columns();
const std::vector<std::string>& run_csv_columns();
void write_csv(const std::vector<ScalingRow>& rows, std::ostream& out);
void write_runs_csv(const std::vector<RunRecord>& runs, std::ostream& out);

// The plot: three panels (median time, median checks, success rate) against
// the number of obstacles on a log2 axis, one polyline per (planner, arm) in
// each panel, a legend. `title` goes on top.
void write_svg(const std::vector<ScalingRow>& rows, const std::string& title, std::ostream& out);

}  // namespace handplan::scaling
