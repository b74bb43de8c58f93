// One run of one planner on one scenario with one seed, as handplan-ompl-bench
// records it, for handplan's planners (run in this process) and OMPL's (run
// in a child process, the record sent back through a pipe as JSON).
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

namespace handplan::ompl_bench {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct RunRecord {
  std::string planner;          // pmd, prm, rrtc, ompl-prm, ompl-lazyprm, ompl-rrtconnect, ompl-kpiece
  std::uint64_t seed = 0;
  bool solved = false;
  std::string status;           // handplan's status name, or OMPL's PlannerStatus text
  int status_enum = 0;          // index into OMPL's PlannerStatus list (the log's status enum)
  double time_us = 0.0;         // wall time of the query
  double cpu_us = 0.0;          // CPU time of the process over the query, every thread
  double main_cpu_us = 0.0;     // CPU time of the thread that ran the query
  double setup_us = kNaN;        // OMPL: SimpleSetup::setup() (part of time_us)
  double simplify_us = kNaN;     // OMPL: the shortcutting (part of time_us)
  std::int64_t checks = 0;      // configuration validity checks
  double nodes = 0.0;           // roadmap / tree vertices
  double path_length = kNaN;     // normalized joint units (path_length, docs/FORMATS.md)
  double dimension = kNaN;       // pmd: the j that solved it
  double naturalness_mean = kNaN;
  double naturalness_max = kNaN;
  double pmd_radius_mean = kNaN;  // naturalness.hpp's PMD radius, averaged along the path
  std::map<std::string, std::string> settings;  // OMPL: the planner's and the space's parameters
  std::string error;            // a child that failed (crashed, timed out, threw)
};

inline nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
inline double number_or_nan(const nlohmann::json& j) { return j.is_number() ? j.get<double>() : kNaN; }

inline nlohmann::json to_json(const RunRecord& r) {
  return {{"planner", r.planner},
          {"seed", r.seed},
          {"solved", r.solved},
          {"status", r.status},
          {"status_enum", r.status_enum},
          {"time_us", r.time_us},
          {"cpu_us", r.cpu_us},
          {"main_cpu_us", r.main_cpu_us},
          {"setup_us", number_or_null(r.setup_us)},
          {"simplify_us", number_or_null(r.simplify_us)},
          {"checks", r.checks},
          {"nodes", r.nodes},
          {"path_length", number_or_null(r.path_length)},
          {"dimension", number_or_null(r.dimension)},
          {"naturalness_mean", number_or_null(r.naturalness_mean)},
          {"naturalness_max", number_or_null(r.naturalness_max)},
          {"pmd_radius_mean", number_or_null(r.pmd_radius_mean)},
          {"settings", r.settings},
          {"error", r.error}};
}

inline RunRecord record_from_json(const nlohmann::json& j) {
  RunRecord r;
  r.planner = j.at("planner").get<std::string>();
  r.seed = j.at("seed").get<std::uint64_t>();
  r.solved = j.at("solved").get<bool>();
  r.status = j.at("status").get<std::string>();
  r.status_enum = j.at("status_enum").get<int>();
  r.time_us = j.at("time_us").get<double>();
  r.cpu_us = j.at("cpu_us").get<double>();
  r.main_cpu_us = j.at("main_cpu_us").get<double>();
  r.setup_us = number_or_nan(j.at("setup_us"));
  r.simplify_us = number_or_nan(j.at("simplify_us"));
  r.checks = j.at("checks").get<std::int64_t>();
  r.nodes = j.at("nodes").get<double>();
  r.path_length = number_or_nan(j.at("path_length"));
  r.dimension = number_or_nan(j.at("dimension"));
  r.naturalness_mean = number_or_nan(j.at("naturalness_mean"));
  r.naturalness_max = number_or_nan(j.at("naturalness_max"));
  r.pmd_radius_mean = number_or_nan(j.at("pmd_radius_mean"));
  r.settings = j.at("settings").get<std::map<std::string, std::string>>();
  r.error = j.at("error").get<std::string>();
  return r;
}

}  // namespace handplan::ompl_bench
