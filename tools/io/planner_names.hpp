// The planners' names, the values of the result file's `planner` key
// (docs/FORMATS.md) and of `dimension` (null for the full-space planners).
// The planners themselves run in tools/planning/run_planner.
#pragma once

#include <string>
#include <vector>

namespace handplan::io {

// The planners the tools run, in one place: every --planner / --planners
// option, the result JSON and the benchmarks take their names from here.
struct PlannerInfo {
  const char* name;
  const char* summary;      // for --help texts
  bool reports_dimension;   // its result's `dimension` is a PMD dimension j
};
const std::vector<PlannerInfo>& planner_infos();
std::vector<std::string> planner_name_list();
bool known_planner(const std::string& name);
// The names, comma-separated ("pmd, pmd-connect, prm, rrtc").
std::string planner_names();
// The same names as a list.
std::vector<std::string> planner_list();
// Does this planner's result carry a PMD dimension j?
bool reports_dimension(const std::string& planner);
// The default of `handplan plan`, `handplan bench`, the controller (docs/PLANNER.md).
const char* default_planner();

}  // namespace handplan::io
