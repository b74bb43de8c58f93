// handplan-scaling: planning time and collision checks versus the number of
// obstacles (1 .. 64) and versus the arm (sah_arm3 3-DOF vs sah_tx90 6-DOF on
// the same task), for FIND PATH (pmd) and the full-space baselines (prm, rrtc).
// Writes DIR/scaling.csv (one row per arm, obstacle count and planner),
// DIR/runs.csv (one row per run), DIR/scaling.svg (the plot) and the scenes
// it planned in DIR/scenes/.
//   handplan-scaling --runs N --out DIR [--counts 1,2,...] [--planners a,b,...]
//                    [--arms sah_arm3,sah_tx90] [--clutter-seed S] [--max-checks M]
#include <CLI/CLI.hpp>

#include <fstream>
#include <iostream>

#include "scaling_study.hpp"
#include "json_reader.hpp"

using namespace handplan;

int main(int argc, char** argv) {
  CLI::App app{"Scaling study: time and collision checks vs obstacles and vs the arm"};
  scaling::ScalingOptions opt;
  std::vector<std::string> arms{"sah_arm3", "sah_tx90"};
  std::string config_dir = HANDPLAN_SCALING_CONFIG_DIR;
  app.add_option("--runs", opt.runs, "Seeds 1..N per point")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--out", opt.out_dir, "Output folder")->required();
  app.add_option("--counts", opt.counts, "Obstacles per scene, the table included")
      ->delimiter(',')
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  app.add_option("--planners", opt.planners, "Planners: " + handplan::io::planner_names())->delimiter(',')->capture_default_str();
  app.add_option("--arms", arms, "Arms: sah_arm3 (iros09-scenario1), sah_tx90 (tx90-scenario1)")
      ->delimiter(',')
      ->check(CLI::IsMember({"sah_arm3", "sah_tx90"}))
      ->capture_default_str();
  app.add_option("--clutter-seed", opt.clutter_seed, "Seed of the clutter draw")->capture_default_str();
  app.add_option("--max-checks", opt.max_checks, "Collision-check budget per run")->capture_default_str();
  app.add_option("--config-dir", config_dir, "Where the scenarios are")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  for (const auto& a : scaling::default_arms(config_dir)) {
    if (std::find(arms.begin(), arms.end(), a.robot) != arms.end()) opt.arms.push_back(a);
  }
  try {
    std::vector<scaling::RunRecord> runs;
    const auto rows = scaling::run_scaling(opt, runs, std::cerr);
    std::ofstream csv(opt.out_dir + "/scaling.csv");
    scaling::write_csv(rows, csv);
    std::ofstream runs_csv(opt.out_dir + "/runs.csv");
    scaling::write_runs_csv(runs, runs_csv);
    std::ofstream svg(opt.out_dir + "/scaling.svg");
    scaling::write_svg(rows,
                       "handplan scaling: clutter around the grasp target, " + std::to_string(opt.runs) +
                           " seeds per point, budget " + std::to_string(opt.max_checks) + " checks",
                       svg);
    if (!csv || !runs_csv || !svg) {
      std::cerr << "handplan-scaling: --out: cannot write into '" << opt.out_dir << "'\n";
      return 2;
    }
    scaling::write_csv(rows, std::cout);
  } catch (const io::LoadError& e) {
    std::cerr << "handplan-scaling: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
