// handplan bench [SCENARIO...] [--planners a,b,...] [--modes lazy] [--runs N] [--set KEY=VALUE]... [--json]
//                [--plot FILE.svg] [--view-run FILE.html]
// Runs seeds 1..N per scenario, planner and mode in this one process, seed by
// seed with every (planner, mode) in turn, so that the machine's load falls
// on every planner alike. A run
// that fills a buffer (capacity_exhausted) counts as unsolved in its row
// (`capacity_exhausted_runs`); the command then exits 3 after printing every row.
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>

#include <limits>

#include "bench_plot.hpp"
#include "commands.hpp"
#include "json_reader.hpp"
#include "range_options.hpp"
#include "naturalness.hpp"
#include "planner_params_io.hpp"
#include "run_planner.hpp"
#include "view_page.hpp"

namespace handplan::cli {
namespace {

struct BenchOptions {
  std::vector<std::string> scenarios;
  std::vector<std::string> planners{io::default_planner()};
  std::vector<std::string> modes{"lazy"};
  int runs = 20;
  std::vector<std::string> set;  // KEY=VALUE: planner-block keys over every scenario's
  bool json = false;
  std::string plot;      // SVG of the table
  std::string view_run;  // the viewer's page of the first run
};

// The --set overrides as a planner block ("KEY=VALUE", VALUE read as JSON,
// or as a string when it is not JSON); empty when there are none.
nlohmann::json overrides(const std::vector<std::string>& set) {
  nlohmann::json block = nlohmann::json::object();
  for (const std::string& item : set) {
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0) throw io::LoadError("--set: expected KEY=VALUE, got '" + item + "'");
    const std::string value = item.substr(eq + 1);
    nlohmann::json v = nlohmann::json::parse(value, nullptr, false);
    block[item.substr(0, eq)] = v.is_discarded() ? nlohmann::json(value) : v;
  }
  return block;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const auto hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

std::string stem(const std::string& path) {
  std::string base = path.substr(path.rfind('/') == std::string::npos ? 0 : path.rfind('/') + 1);
  if (base.size() > 5 && base.compare(base.size() - 5, 5, ".json") == 0) base.resize(base.size() - 5);
  return base;
}

// The paper's reported figures (Section IV, a 3.0 GHz PC of 2009), for context only.
const char* paper_time(const std::string& scenario) {
  if (scenario == "iros09-scenario1") return "3.2 s";
  if (scenario == "iros09-scenario2") return "6.5 s";
  return "-";
}

int run_bench(BenchOptions opt) {
  if (opt.scenarios.empty()) {
    opt.scenarios = {std::string(HANDPLAN_CLI_CONFIG_DIR) + "/scenarios/iros09-scenario1.json",
                     std::string(HANDPLAN_CLI_CONFIG_DIR) + "/scenarios/iros09-scenario2.json"};
  }
  std::string three_dir;
  if (!opt.view_run.empty()) {
    try {
      three_dir = view::find_three_dir("");
    } catch (const view::ViewError& e) {
      std::cerr << "handplan bench: --view-run: " << e.what() << "\n";
      return kExitBadInput;
    }
  }
  nlohmann::json rows = nlohmann::json::array();
  // The scenario column as wide as the longest name, and a space.
  int name_width = 20;
  for (const auto& file : opt.scenarios) name_width = std::max(name_width, static_cast<int>(stem(file).size()) + 1);
  bool any_capacity = false;  // some run filled a buffer: exit 3 after every row is printed
  if (!opt.json) {
    std::cout << std::left << std::setw(name_width) << "scenario" << std::setw(12) << "planner" << std::setw(6) << "mode"
              << std::right << std::setw(6) << "runs" << std::setw(8) << "success" << std::setw(12) << "median ms"
              << std::setw(12) << "p95 ms" << std::setw(8) << "nodes" << std::setw(10) << "checks" << std::setw(9)
              << "length" << std::setw(8) << "j" << "  paper\n";
  }
  for (const auto& file : opt.scenarios) {
    io::ScenarioFile s;
    try {
      s = io::load_scenario(file);
    } catch (const io::LoadError& e) {
      std::cerr << "handplan bench: " << e.what() << "\n";
      return exit_for_load_error(e);
    }
    try {
      // The same keys, ranges and messages as a scenario's planner block.
      const nlohmann::json set = overrides(opt.set);  // JsonObject keeps a reference
      io::JsonObject block(set, "--set", "planner");
      io::read_planner_block(block, s.params, nullptr,
                             io::PlannerBlockLimits{s.robot->pmd.dims, s.robot->max_edge_resolution, s.robot->name.c_str()});
    } catch (const io::LoadError& e) {
      std::cerr << "handplan bench: " << e.what() << "\n";
      return exit_for_load_error(e);
    }
    // The straight start -> goal motion's naturalness, for reference (whether
    // it is free or not): the measures of a hand moving straight between the
    // scenario's own postures.
    io::Naturalness straight;
    {
      const PlanningSpace space(s.robot.get());
      std::vector<DofVector> line(2);
      if (space.from_joints(s.start.q, line[0]) == Status::Ok && space.from_joints(s.goal.q, line[1]) == Status::Ok) {
        straight = io::path_naturalness(*s.robot, line);
      }
    }
    for (const auto& planner : opt.planners) {
      if (!io::known_planner(planner)) {
        std::cerr << "handplan bench: --planners: expected names from " << io::planner_names() << ", got "
                  << io::printable(planner) << "\n";
        return kExitBadInput;
      }
      if (const std::string refusal = io::planner_refusal(s, planner); !refusal.empty()) {
        std::cerr << "handplan bench: " << file << ": --planners " << planner << ": " << refusal << "\n";
        return kExitBadInput;
      }
    }
    // Seed by seed, every (planner, mode) in turn: a change of the machine's
    // load while the benchmark runs hits every planner alike.
    struct Tally {
      std::string planner, mode;
      std::vector<double> times, nodes, checks, lengths, dims;
      io::NaturalnessTally naturalness;  // hand postures vs the PMD 1-2 plane, and the PMD radius (naturalness.hpp)
      int solved = 0;
      int capacity_runs = 0;  // runs that ended in capacity_exhausted
    };
    std::vector<Tally> tallies;
    for (const auto& planner : opt.planners) {
      for (const auto& mode : opt.modes) {
        tallies.push_back(Tally{});
        tallies.back().planner = planner;
        tallies.back().mode = mode;
      }
    }
    for (int seed = 1; seed <= opt.runs; ++seed) {
      for (Tally& t : tallies) {
        PlannerParams params = s.params;
        params.seed = static_cast<std::uint64_t>(seed);
        io::parse_edge_mode(t.mode, params.mode);  // CLI11 checked the name
        const io::PlanRun& run = io::run_planner(s, t.planner, params);
        if (run.result.status == Status::CapacityExhausted) {
          // A full roadmap is this seed's failure, not the benchmark's: the row
          // counts it (and the exit code says 3), the other runs still count.
          ++t.capacity_runs;
          std::cerr << "\nhandplan bench: " << file << ": " << t.planner << " seed " << seed << ": "
                    << io::explain_status(s, run) << "\n";
        } else if (is_error(run.result.status)) {
          std::cerr << "handplan bench: " << file << ": " << io::explain_status(s, run) << "\n";
          return kExitBadInput;
        }
        if (!opt.view_run.empty() && rows.empty() && seed == 1 && &t == &tallies.front()) {
          // The first run of the benchmark: the first scenario, planner and mode, seed 1.
          view::RunInfo info{t.planner, t.mode, seed, io::reports_dimension(t.planner) ? run.result.dimension : -1,
                             "", false, ""};
          try {
            view::write_page(opt.view_run, view::view_data(view::request_for_run(s, run.result, info)), three_dir);
          } catch (const std::runtime_error& e) {  // ViewError, or LoadError from the limits file
            std::cerr << "handplan bench: --view-run: " << e.what() << "\n";
            return kExitBadInput;
          }
        }
        t.times.push_back(run.time_us);
        t.nodes.push_back(run.result.nodes);
        t.checks.push_back(static_cast<double>(run.result.collision_checks));
        if (run.result.solved) {
          ++t.solved;
          t.lengths.push_back(run.result.path_length);
          t.dims.push_back(run.result.dimension);
          t.naturalness.add(io::path_naturalness(*s.robot, run.result.path.data(), run.result.path.size()));
        }
      }
      std::cerr << "\r" << stem(file) << ": " << seed << "/" << opt.runs << std::flush;
    }
    std::cerr << "\n";
    for (const Tally& t : tallies) {
      const io::NaturalnessTally& naturalness = t.naturalness;
      const bool dimension = !t.dims.empty() && io::reports_dimension(t.planner);
      const double rate = static_cast<double>(t.solved) / opt.runs;
      nlohmann::json row = {{"scenario", stem(file)},
                            {"planner", t.planner},
                            {"mode", t.mode},
                            {"runs", opt.runs},
                            {"success_rate", rate},
                            {"median_us", quantile(t.times, 0.5)},
                            {"p95_us", quantile(t.times, 0.95)},
                            {"median_nodes", quantile(t.nodes, 0.5)},
                            {"median_checks", quantile(t.checks, 0.5)},
                            {"median_path_length", t.lengths.empty() ? nlohmann::json(nullptr) : nlohmann::json(quantile(t.lengths, 0.5))},
                            {"median_dimension", dimension ? nlohmann::json(quantile(t.dims, 0.5)) : nlohmann::json(nullptr)},
                            {"naturalness_mean", naturalness.paths == 0 ? nlohmann::json(nullptr) : nlohmann::json(naturalness.mean())},
                            {"naturalness_max", naturalness.paths == 0 ? nlohmann::json(nullptr) : nlohmann::json(naturalness.max)},
                            {"pmd_radius_mean", naturalness.paths == 0 ? nlohmann::json(nullptr) : nlohmann::json(naturalness.radius_mean())},
                            {"straight_naturalness_mean", straight.mean},
                            {"straight_pmd_radius_mean", straight.radius_mean},
                            {"capacity_exhausted_runs", t.capacity_runs}};
      any_capacity = any_capacity || t.capacity_runs > 0;
      rows.push_back(row);
      if (!opt.json) {
        std::cout << std::left << std::setw(name_width) << stem(file) << std::setw(12) << t.planner << std::setw(6) << t.mode
                  << std::right << std::setw(6) << opt.runs << std::setw(8) << std::fixed << std::setprecision(2) << rate
                  << std::setw(12) << std::setprecision(3) << quantile(t.times, 0.5) / 1000.0 << std::setw(12)
                  << quantile(t.times, 0.95) / 1000.0 << std::setw(8) << std::setprecision(0) << quantile(t.nodes, 0.5)
                  << std::setw(10) << quantile(t.checks, 0.5) << std::setw(9) << std::setprecision(3)
                  << (t.lengths.empty() ? std::nan("") : quantile(t.lengths, 0.5)) << std::setw(8) << std::setprecision(1)
                  << (dimension ? quantile(t.dims, 0.5) : std::nan("")) << "  " << paper_time(stem(file)) << "\n";
      }
    }
  }
  if (opt.json) std::cout << rows.dump(2) << "\n";
  if (!opt.plot.empty()) {
    try {
      io::write_bench_svg_file(rows, "handplan bench: " + std::to_string(opt.runs) + " seeds per planner", opt.plot);
    } catch (const io::LoadError& e) {
      std::cerr << "handplan bench: --plot: " << e.what() << "\n";
      return kExitBadInput;
    }
  }
  return any_capacity ? kExitCapacity : kExitOk;
}

}  // namespace

void add_bench_command(CLI::App& app) {
  auto opt = std::make_shared<BenchOptions>();
  CLI::App* cmd = app.add_subcommand("bench", "Run seeds 1..N per scenario and planner; report medians and p95");
  cmd->add_option("scenarios", opt->scenarios, "Scenario files (default: both paper scenarios)");
  cmd->add_option("--planners", opt->planners,
                  "Planners to run: " + io::planner_names() + " (default " + io::default_planner() + ")")
      ->delimiter(',');
  cmd->add_option("--modes", opt->modes, "Edge modes: paper, lazy")->delimiter(',')->check(CLI::IsMember({"paper", "lazy"}));
  options::add_int_option(*cmd, "--runs", opt->runs, 1, std::numeric_limits<int>::max(), "Seeds 1..N (default 20)");
  cmd->add_option("--set", opt->set, "KEY=VALUE: a planner-block key over every scenario's (repeatable)");
  cmd->add_flag("--json", opt->json, "Print one JSON array of rows on stdout");
  cmd->add_option("--plot", opt->plot, "Also write the table as an SVG plot (median time with p95 whiskers, checks)");
  cmd->add_option("--view-run", opt->view_run,
                  "Also write the viewer's page (handplan view) of the first run: first scenario, planner, mode, seed 1");
  cmd->callback([opt] { set_exit_code(run_bench(*opt)); });
}

}  // namespace handplan::cli
