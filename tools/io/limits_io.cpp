#include "limits_io.hpp"

#include <cmath>
#include <limits>

#include "json_reader.hpp"

namespace handplan::io {

std::string limits_path_for_robot_file(const std::string& robot_path) {
  const std::string ext = ".json";
  const bool has_ext = robot_path.size() > ext.size() &&
                       robot_path.compare(robot_path.size() - ext.size(), ext.size(), ext) == 0;
  const std::string stem = has_ext ? robot_path.substr(0, robot_path.size() - ext.size()) : robot_path;
  return stem + "_limits.json";
}

MotionLimits load_limits(const std::string& path, const RobotModel& robot, LimitsInfo* info_out) {
  return limits_from_json(read_json_file(path), path, robot, info_out);
}

MotionLimits limits_from_json(const nlohmann::json& doc, const std::string& path, const RobotModel& robot,
                              LimitsInfo* info_out) {
  LimitsInfo info;
  info.path = path;
  JsonObject top(doc, path, "");
  if (top.string("format") != "handplan-limits/1") top.fail("format", "\"handplan-limits/1\"");
  info.robot = top.string("robot");
  if (info.robot != robot.name.c_str()) {
    top.fail("robot", std::string("\"") + robot.name.c_str() + "\" (the robot these limits are loaded for), got \"" +
                          info.robot + "\"");
  }
  info.angle_unit = top.string("angle_unit");
  double to_rad = 1.0;
  if (info.angle_unit == "deg") {
    to_rad = M_PI / 180.0;
  } else if (info.angle_unit != "rad") {
    top.fail("angle_unit", "\"deg\" or \"rad\", got \"" + info.angle_unit + "\"");
  }
  info.rationale = top.string("rationale");
  if (info.rationale.empty()) top.fail("rationale", "a non-empty string saying why these values");

  MotionLimits limits;
  limits.dof_count = robot.dof_count;
  JsonObject dofs = top.object("dofs");
  for (auto it = dofs.json().begin(); it != dofs.json().end(); ++it) {
    if (find_dof(robot, it.key().c_str()) < 0) {
      dofs.fail(it.key(), std::string("a DOF name of robot \"") + robot.name.c_str() + "\"; '" + it.key() +
                              "' is not one");
    }
  }
  for (int i = 0; i < robot.dof_count; ++i) {
    const std::string name = robot.dofs[static_cast<std::size_t>(i)].name.c_str();
    if (!dofs.has(name)) dofs.fail(name, "an entry for every DOF of the robot; this one is missing");
    JsonObject d = dofs.object(name);
    const auto positive = [&](const std::string& key) {
      const double x = d.number(key);
      if (!(x > 0.0)) d.fail(key, "a positive number (" + info.angle_unit + " per second^k), got " + std::to_string(x));
      return x * to_rad;
    };
    const auto k = static_cast<std::size_t>(i);
    limits.velocity[k] = positive("velocity");
    limits.acceleration[k] = positive("acceleration");
    const nlohmann::json& jerk = d.at("jerk");
    if (jerk.is_string()) {
      if (jerk.get<std::string>() != "unlimited") d.fail("jerk", "a positive number or \"unlimited\"");
      limits.jerk[k] = std::numeric_limits<double>::infinity();
    } else {
      limits.jerk[k] = positive("jerk");
    }
    d.reject_unknown_keys();
  }
  top.reject_unknown_keys();
  if (validate_limits(limits) != Status::Ok) {
    throw LoadError(path + ": the limits do not form a valid set (validate_limits)");
  }
  if (info_out != nullptr) *info_out = info;
  return limits;
}

}  // namespace handplan::io
