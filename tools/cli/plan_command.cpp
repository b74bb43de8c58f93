// handplan plan SCENARIO [--planner NAME] [--mode paper|lazy] [--seed N] [--json] [--out FILE]
#include <cstdint>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>

#include "commands.hpp"
#include "output_file.hpp"
#include "range_options.hpp"
#include "result_io.hpp"
#include "planner_params_io.hpp"
#include "run_planner.hpp"

namespace handplan::cli {
namespace {

struct PlanOptions {
  std::string scenario;
  std::string planner = io::default_planner();
  std::string mode;
  std::int64_t seed = 0;
  bool seed_given = false;
  bool json = false;
  bool no_smoothing = false;
  std::string out;
};

int exit_for(Status st) {
  if (st == Status::Ok) return kExitOk;
  if (st == Status::CapacityExhausted) return kExitCapacity;
  if (is_error(st)) return kExitBadInput;
  return kExitNoPath;
}

void print_summary(const io::ScenarioFile& s, const io::PlanRun& run, const io::ResultMeta& meta) {
  const PlanResult& r = run.result;
  std::cout << "scenario " << s.name << ": " << (r.solved ? "solved" : "not solved") << " (" << status_name(r.status)
            << ") by " << meta.planner << " (" << meta.mode << " edges, seed " << meta.seed << ")\n";
  if (io::reports_dimension(meta.planner)) {
    std::cout << "  dimension j = " << r.dimension << " of " << s.robot->pmd.dims;
    if (r.k_max > 0) std::cout << ", k_max = " << r.k_max << " arm configurations";
    std::cout << (r.box_grown ? ", PMD box grown to hold start/goal" : "") << "\n";
  }
  if (r.status == Status::ArmTubeBlocked) std::cout << "  " << io::explain_status(s, run) << "\n";
  std::cout << "  roadmap: " << r.nodes << " nodes, " << r.edges << " edges; " << r.collision_checks
            << " collision checks; " << std::fixed << std::setprecision(3) << run.time_us / 1000.0 << " ms\n";
  if (r.solved) {
    std::cout << "  path: " << r.path.size() << " waypoints, length " << std::setprecision(4) << r.path_length
              << " (normalized joint units)" << (r.smoothed ? ", shortcut-smoothed" : "") << "\n";
  }
  for (int j = 0; j < r.dims_tried; ++j) {
    const DimensionReport& d = r.per_dim[static_cast<std::size_t>(j)];
    std::cout << "  j=" << d.j << ": " << d.samples << " samples, rejected: range "
              << d.rejected[static_cast<std::size_t>(Rejection::JointRange)] << ", hand self "
              << d.rejected[static_cast<std::size_t>(Rejection::HandSelf)] << ", scene "
              << d.rejected[static_cast<std::size_t>(Rejection::Scene)] << "; +" << d.nodes_added << " nodes, "
              << d.components << " components" << (d.start_goal_connected ? ", start-goal connected" : "") << "\n";
  }
}

int run_plan(const PlanOptions& opt) {
  io::ScenarioFile s;
  try {
    s = io::load_scenario(opt.scenario);
  } catch (const io::LoadError& e) {
    std::cerr << "handplan plan: " << e.what() << "\n";
    return exit_for_load_error(e);
  }
  if (!io::known_planner(opt.planner)) {
    std::cerr << "handplan plan: --planner: expected one of " << io::planner_names() << ", got '" << opt.planner << "'\n";
    return kExitBadInput;
  }
  if (const std::string refusal = io::planner_refusal(s, opt.planner); !refusal.empty()) {
    std::cerr << "handplan plan: " << s.path << ": --planner " << opt.planner << ": " << refusal << "\n";
    return kExitBadInput;
  }
  PlannerParams params = s.params;
  if (!opt.mode.empty()) io::parse_edge_mode(opt.mode, params.mode);  // CLI11 checked the name
  if (opt.seed_given) params.seed = static_cast<std::uint64_t>(opt.seed);
  if (opt.no_smoothing) params.smoothing = false;
  io::PlanRun& run = io::run_planner(s, opt.planner, params);
  io::ResultMeta meta{opt.planner, io::edge_mode_name(params.mode), params.seed, run.time_us};
  const int code = exit_for(run.result.status);
  if (is_error(run.result.status)) {
    std::cerr << "handplan plan: " << s.path << ": " << io::explain_status(s, run) << "\n";
  }
  if (run.world == nullptr) return code;
  const nlohmann::json j = io::result_json(s, *run.world, run.result, meta);
  if (!opt.out.empty()) {
    const std::string problem = io::write_text_file(
        opt.out, j.dump(2) + "\n", {s.path, s.robot_info.path, s.robot_info.geometry_path});
    if (!problem.empty()) {
      std::cerr << "handplan plan: --out: " << problem << "\n";
      return kExitBadInput;
    }
  }
  if (opt.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    print_summary(s, run, meta);
  }
  return code;
}

}  // namespace

void add_plan_command(CLI::App& app) {
  auto opt = std::make_shared<PlanOptions>();
  CLI::App* cmd = app.add_subcommand("plan", "Plan a scenario and print the result (formats: docs/FORMATS.md)");
  cmd->add_option("scenario", opt->scenario, "Scenario file (handplan-scenario/1 JSON)")->required();
  std::string help = "The planner (default " + std::string(io::default_planner()) + "):";
  for (const io::PlannerInfo& p : io::planner_infos()) help += std::string("\n  ") + p.name + ": " + p.summary;
  cmd->add_option("--planner", opt->planner, help)->check(CLI::IsMember(io::planner_name_list()));
  cmd->add_option("--mode", opt->mode, "Edge checking: paper (when added) or lazy (along candidate paths)")
      ->check(CLI::IsMember({"paper", "lazy"}));
  options::add_integer_option(*cmd, "--seed", opt->seed, 0, std::numeric_limits<std::int64_t>::max(),
                              "Random seed (overrides planner.seed)")
      ->each([opt](const std::string&) { opt->seed_given = true; });
  cmd->add_flag("--no-smoothing", opt->no_smoothing, "Return the roadmap path without shortcut smoothing");
  cmd->add_flag("--json", opt->json, "Print only the result JSON on stdout (messages go to stderr)");
  cmd->add_option("--out", opt->out, "Also write the result JSON to this file (not one of the run's inputs)");
  cmd->callback([opt] { set_exit_code(run_plan(*opt)); });
}

}  // namespace handplan::cli
