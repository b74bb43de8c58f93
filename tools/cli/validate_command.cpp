// handplan validate SCENARIO RESULT.json: re-check a result's path densely.
#include <iostream>
#include <sstream>
#include <memory>

#include "commands.hpp"
#include "range_options.hpp"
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
    return exit_for_load_error(e);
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
  if (check.refused) {
    std::cerr << "handplan validate: --resolution: " << check.reason << "\n";
    return kExitBadInput;
  }
  if (!check.valid) {
    std::string reason = check.reason;
    if (check.bad_dof >= 0) {
      // In the scenario's unit, as its start and goal are written.
      const double f = 1.0 / io::angle_to_rad(s);
      const DofModel& d = s.robot->dofs[static_cast<std::size_t>(check.bad_dof)];
      std::ostringstream m;
      m << "out of range: " << d.name.c_str() << " = " << check.bad_value * f << " " << s.angle_unit << " (range "
        << d.lower * f << " .. " << d.upper * f << " " << s.angle_unit << ")";
      reason = m.str();
    }
    std::cerr << "handplan validate: invalid: segment " << check.bad_segment << " (waypoint " << check.bad_segment
              << " -> " << check.bad_segment + 1 << ") at t = " << check.bad_t << ": " << reason << "\n";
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
  options::add_real_option(*cmd, "--resolution", opt->resolution, options::RealRange{0.0, 1.0, true, false},
                           "Largest step of any DOF between samples, in normalized units (default: 0.002, scaled by "
                           "the robot's edge resolution against 0.01); refused when the path would need more than "
                           "10^7 samples");
  cmd->callback([opt] { set_exit_code(run_validate(*opt)); });
}

}  // namespace handplan::cli
