// handplan-sweep: the large random sweep (sweep.hpp, docs/FUZZING.md).
// Exit 0: every returned path valid; 1: some path invalid (printed); 2: bad
// arguments or a robot that does not load.
#include <CLI/CLI.hpp>

#include <iostream>
#include <limits>

#include "json_reader.hpp"
#include "run_planner.hpp"
#include "output_file.hpp"
#include "range_options.hpp"
#include "sweep.hpp"

int main(int argc, char** argv) {
  namespace options = handplan::options;
  handplan::sweep::SweepOptions opt;
  opt.config_dir = HANDPLAN_SWEEP_CONFIG_DIR;
  bool json = false;
  CLI::App app{"handplan-sweep: random scenes and queries, every planner, every path validated densely"};
  options::add_integer_option(app, "--queries", opt.queries, 1, 100'000'000, "start-goal queries (default 1000)");
  options::add_unsigned_option(app, "--seed", opt.seed, "the sweep's seed (default 1)");
  app.add_option("--robots", opt.robots, "robot names, in turn by blocks of 32 scenes (default sah_arm3,sah_tx90)")->delimiter(',');
  app.add_option("--planners", opt.planners, "planners (default: all of them)")->delimiter(',');
  options::add_integer_option(app, "--max-checks", opt.max_checks, 1, std::numeric_limits<std::int64_t>::max(),
                              "each run's collision-check budget (default 3000)");
  options::add_int_option(app, "--queries-per-scene", opt.queries_per_scene, 1, 1000, "queries per scene (default 4)");
  options::add_int_option(app, "--max-obstacles", opt.max_obstacles, 0, 64, "obstacles per scene at most (default 64)");
  options::add_real_option(app, "--time-limit", opt.time_limit_s, options::RealRange{0.0, 1e7, false, false},
                           "stop starting queries after this many seconds; 0 = none (default)");
  app.add_flag("--json", json, "print the report as JSON");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  for (const auto& p : opt.planners) {
    if (!handplan::io::known_planner(p)) {
      std::cerr << "handplan-sweep: --planners: unknown planner " << handplan::io::printable(p) << "\n";
      return 2;
    }
  }
  handplan::sweep::SweepReport report;
  try {
    report = handplan::sweep::run_sweep(opt, &std::cerr);
  } catch (const handplan::io::LoadError& e) {
    std::cerr << "handplan-sweep: " << e.what() << "\n";
    return 2;
  }
  if (json) {
    std::cout << handplan::sweep::report_json(opt, report) << "\n";
  } else {
    handplan::sweep::print_report(opt, report, std::cout);
  }
  if (!handplan::io::flush_stdout()) return 2;
  return report.invalid.empty() ? 0 : 1;
}
