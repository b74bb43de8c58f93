// The plot of a benchmark table (`handplan bench --plot`,
// `handplan-ompl-bench --plot`): per scenario, one series per planner (and
// edge mode), in two panels on log axes: the median planning time with a
// whisker up to the 95th percentile, and the median collision checks. The
// success rate is written under each group. Rows have `handplan bench
// --json`'s keys: scenario, planner, mode (a string or null), runs,
// success_rate, median_us, p95_us, median_checks.
#pragma once

#include <nlohmann/json.hpp>

#include <ostream>
#include <string>

namespace handplan::io {

void write_bench_svg(const nlohmann::json& rows, const std::string& title, std::ostream& out);

// Writes it to `file`; LoadError when the file cannot be written.
void write_bench_svg_file(const nlohmann::json& rows, const std::string& title, const std::string& file);

}  // namespace handplan::io
