// The large random sweep (docs/FUZZING.md, "The random sweep"): random scenes
// -- every obstacle kind, random sizes and poses, 0 to kMaxObstacles of them
// -- around each robot, random valid starts and goals (inside the ranges, on
// the PMD map, free for the planners' padded check), every planner under a
// check budget, and every returned path validated densely and independently
// (tools/planning/validate_path, the robot's default resolution). A path the
// validator rejects is a planner bug; so is any crash or sanitizer report.
// Deterministic per seed. Host only.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <map>
#include <string>
#include <vector>

namespace handplan::sweep {

struct SweepOptions {
  std::int64_t queries = 1000;              // start-goal queries in all (each run by every planner)
  std::uint64_t seed = 1;
  std::vector<std::string> robots{"sah_arm3", "sah_tx90"};  // names in config/robots/, in turn by blocks of 32 scenes
  std::vector<std::string> planners;        // empty: all_planners()
  std::int64_t max_checks = 3000;           // each run's planner.max_checks
  int queries_per_scene = 4;
  int max_obstacles = 64;                   // kMaxObstacles at most
  double time_limit_s = 0.0;                // 0: none; else stop before a query that would start past it
  std::string config_dir;                   // the source tree's config/
};

// One invalid path, to reproduce it.
struct InvalidPath {
  std::string robot;
  std::string planner;
  std::int64_t query = 0;
  std::string reason;
};

struct SweepReport {
  std::int64_t queries = 0;                 // queries run (fewer than asked when the time limit hit)
  std::int64_t scenes = 0;
  std::int64_t scenes_without_query = 0;    // no valid start or goal found in 200 draws
  std::int64_t runs = 0;
  std::int64_t paths_validated = 0;
  std::int64_t validation_samples = 0;
  std::map<std::string, std::map<std::string, std::int64_t>> outcomes;  // planner -> status -> runs
  std::vector<InvalidPath> invalid;
  bool time_limit_hit = false;
  double seconds = 0.0;
};

// Every planner io::run_planner knows, by name.
std::vector<std::string> all_planners();

// Runs the sweep; throws io::LoadError for a robot that does not load.
SweepReport run_sweep(const SweepOptions& options, std::ostream* progress);

// The outcome table (text) and the report as JSON.
void print_report(const SweepOptions& options, const SweepReport& report, std::ostream& out);
std::string report_json(const SweepOptions& options, const SweepReport& report);

}  // namespace handplan::sweep
