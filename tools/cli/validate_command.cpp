// handplan validate SCENARIO RESULT.json: re-check a result's path densely.
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "result_io.hpp"
#include "validate_path.hpp"

namespace handplan::cli {
namespace {

struct ValidateOptions {
  std::string scenario;
  std::string result;
  double resolution = 0.0;  // 0: the robot's default (io::default_validate_resolution)
};

int run_validate(const ValidateOptions& opt) {
  io::ScenarioFile s;
  std::vector<DofVector> path;
  try {
    s = io::load_scenario(opt.scenario);
    path = io::read_result_path(opt.result, s);
  } catch (const io::LoadError& e) {
    std::cerr << "handplan validate: " << e.what() << "\n";
    return kExitBadInput;
  }
  if (path.empty()) {
    std::cerr << "handplan validate: " << opt.result << ": the path is empty\n";
    return kExitNoPath;
  }
  auto ends_match = [&](const DofVector& a, const DofVector& b) { return (a - b).cwiseAbs().maxCoeff() <= 1e-9; };
  if (!ends_match(path.front(), s.start.q) || !ends_match(path.back(), s.goal.q)) {
    std::cerr << "handplan validate: " << opt.result << ": the path does not start at the scenario's start and end at its goal\n";
    return kExitNoPath;
  }
  const double resolution = opt.resolution > 0.0 ? opt.resolution : io::default_validate_resolution(s.robot_info);
  const io::PathCheck check = io::validate_path(*s.robot, *s.scene, path, resolution);
  if (!check.valid) {
    std::cerr << "handplan validate: invalid: segment " << check.bad_segment << " (waypoint " << check.bad_segment
              << " -> " << check.bad_segment + 1 << ") at t = " << check.bad_t << ": " << check.reason << "\n";
    return kExitNoPath;
  }
  std::cout << "valid: " << path.size() << " waypoints, " << check.samples << " samples at resolution "
            << resolution << "\n";
  return kExitOk;
}

}  // namespace

void add_validate_command(CLI::App& app) {
  auto opt = std::make_shared<ValidateOptions>();
  CLI::App* cmd = app.add_subcommand("validate", "Re-check a result's path densely against the scenario");
  cmd->add_option("scenario", opt->scenario, "Scenario file")->required();
  cmd->add_option("result", opt->result, "Result JSON (handplan plan --json, or the firmware's)")->required();
  cmd->add_option("--resolution", opt->resolution,
                  "Largest step of any DOF between samples (normalized units; default: 0.002, scaled by the "
                  "robot's edge resolution against 0.01)")
      ->check(CLI::PositiveNumber);
  cmd->callback([opt] { set_exit_code(run_validate(*opt)); });
}

}  // namespace handplan::cli
