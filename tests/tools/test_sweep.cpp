// The random sweep (tools/sweep): a few queries of it, every path valid, the
// report adding up, the same seed giving the same outcomes.
#include <doctest/doctest.h>

#include "sweep.hpp"
#include "test_support.hpp"

namespace sweep_test {

TEST_CASE("handplan-sweep: every returned path is valid, the counts add up, and a seed repeats") {
  handplan::sweep::SweepOptions opt;
  opt.config_dir = handplan::test::source_dir() + "/config";
  opt.queries = handplan::test::sweep_count(6);
  opt.seed = handplan::test::sweep_seed(3);
  opt.max_checks = 1500;
  const auto report = handplan::sweep::run_sweep(opt, nullptr);
  CHECK(report.queries == opt.queries);
  CHECK(report.invalid.empty());
  const auto planners = handplan::sweep::all_planners();
  CHECK(report.runs == report.queries * static_cast<std::int64_t>(planners.size()));
  std::int64_t counted = 0, solved = 0;
  for (const auto& [planner, statuses] : report.outcomes) {
    for (const auto& [status, n] : statuses) {
      counted += n;
      if (status == "ok") solved += n;
    }
  }
  CHECK(counted == report.runs);
  CHECK(solved == report.paths_validated);
  const auto again = handplan::sweep::run_sweep(opt, nullptr);
  CHECK(again.outcomes == report.outcomes);
  CHECK(again.validation_samples == report.validation_samples);
}

}  // namespace sweep_test
