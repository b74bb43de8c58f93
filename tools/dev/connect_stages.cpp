// Developer tool: pmd-connect's stages per run (docs/PLANNER.md, "Raising j").
//   connect_stages SCENARIO... [--runs N] [--stall B] [--max-dimension J] [--summary]
// prints one CSV line per (scenario, seed): status, the stage that connected,
// checks, nodes, and per stage j = 1..H its iterations, its longest stall
// (iterations stalled by the hand in a row before the trees came closer), the
// nodes it added and its trapped extensions by cause (hand, arm, segment), so
// the rule that raises j can be judged on what stopped the trees at each
// stage. --summary: one line per scenario instead, the stage-1 figures per
// extension step of the query (L / rrt_step): quantiles over the seeds.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "handplan/planner/pmd_connect.hpp"
#include "scenario_io.hpp"

using namespace handplan;

int main(int argc, char** argv) {
  CLI::App app{"pmd-connect's trapped extensions per stage and cause"};
  std::vector<std::string> files;
  int runs = 10;
  int stall = -1;
  int max_dimension = -1;
  app.add_option("scenarios", files, "Scenario files")->required();
  app.add_option("--runs", runs, "Seeds 1..N");
  app.add_option("--stall", stall, "planner.connect_stall (default: the scenario's)");
  app.add_option("--max-dimension", max_dimension, "planner.max_dimension (default: the scenario's)");
  bool summary = false;
  app.add_flag("--summary", summary, "one line per scenario: stage-1 quantiles per extension step");
  CLI11_PARSE(app, argc, argv);
  auto planner = std::make_unique<PmdConnectPlanner<>>();
  auto result = std::make_unique<PlanResult>();
  if (summary) {
    std::cout << "scenario,steps,runs,solved,checks_median,stall_per_step_median,stall_per_step_p90,stall_per_step_max,"
                 "hand_failures_per_step_median,hand_failures_per_step_max\n";
  } else {
    std::cout << "scenario,steps,seed,status,dimension,checks,nodes";
    for (int j = 1; j <= kMaxPmdDims; ++j) {
      std::cout << ",iter" << j << ",stall" << j << ",nodes" << j << ",hand" << j << ",arm" << j << ",segment" << j;
    }
    std::cout << "\n";
  }
  auto quantile = [](std::vector<double> v, double q) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5)];
  };
  for (const std::string& file : files) {
    const io::ScenarioFile s = io::load_scenario(file);
    if (planner->init(s.robot.get(), s.scene.get()) != Status::Ok) return 2;
    // The straight start-goal distance in extension steps.
    DofVector xs, xg;
    if (planner->checker().space().from_joints(s.start.q, xs) != Status::Ok ||
        planner->checker().space().from_joints(s.goal.q, xg) != Status::Ok) {
      return 2;
    }
    const double steps = (xg - xs).norm() / s.params.rrt_step;
    std::vector<double> checks, stalls, hands;
    int solved = 0;
    for (int seed = 1; seed <= runs; ++seed) {
      PlanRequest req;
      req.start = s.start.q;
      req.goal = s.goal.q;
      req.params = s.params;
      req.params.seed = static_cast<std::uint64_t>(seed);
      if (stall > 0) req.params.connect_stall = stall;
      if (max_dimension >= 0) req.params.max_dimension = max_dimension;
      planner->plan(req, *result);
      solved += result->solved ? 1 : 0;
      checks.push_back(static_cast<double>(result->collision_checks));
      stalls.push_back(static_cast<double>(planner->longest_stall(1)) / steps);
      hands.push_back(static_cast<double>(planner->failures(1, FailureCause::Hand)) / steps);
      if (summary) continue;
      std::cout << s.name << "," << steps << "," << seed << "," << status_name(result->status) << "," << result->dimension << ","
                << result->collision_checks << "," << result->nodes;
      for (int j = 1; j <= kMaxPmdDims; ++j) {
        const bool used = j <= s.robot->pmd.dims;
        int nodes = 0;
        for (int t = 0; t < 2; ++t) {
          for (int i = 0; i < planner->tree_size(t); ++i) nodes += planner->tree_stage(t, i) == j ? 1 : 0;
        }
        std::cout << "," << planner->stage_iterations(j) << "," << planner->longest_stall(j) << "," << nodes;
        for (FailureCause c : {FailureCause::Hand, FailureCause::Arm, FailureCause::Segment}) {
          std::cout << "," << (used ? planner->failures(j, c) : 0);
        }
      }
      std::cout << "\n";
    }
    if (summary) {
      std::cout << s.name << "," << steps << "," << runs << "," << solved << "," << quantile(checks, 0.5) << ","
                << quantile(stalls, 0.5) << "," << quantile(stalls, 0.9) << "," << quantile(stalls, 1.0) << ","
                << quantile(hands, 0.5) << "," << quantile(hands, 1.0) << "\n";
    }
  }
  return 0;
}
