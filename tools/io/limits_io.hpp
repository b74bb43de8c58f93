// Loading a robot's execution limits (config/robots/<robot>_limits.json,
// "handplan-limits/1") into the planner's MotionLimits, in configuration
// order. Host only; throws LoadError naming file, key and expectation;
// unknown keys are errors.
//
//   {"format": "handplan-limits/1", "robot": "sah_arm3", "angle_unit": "deg",
//    "rationale": "why these values",
//    "dofs": {"shoulder": {"velocity": 60, "acceleration": 120, "jerk": 600}, ...}}
//
// Every DOF of the robot must appear, and only those. velocity and
// acceleration are finite and positive; jerk is finite and positive, or the
// string "unlimited" (trapezoidal profiles).
#pragma once

#include <string>

#include "handplan/geometry/robot_model.hpp"
#include "handplan/planner/trajectory.hpp"
#include <nlohmann/json.hpp>

namespace handplan::io {

struct LimitsInfo {
  std::string path;
  std::string robot;
  std::string angle_unit;
  std::string rationale;
};

// The limits file beside a robot file: <dir>/<name>.json -> <dir>/<name>_limits.json.
std::string limits_path_for_robot_file(const std::string& robot_path);

MotionLimits load_limits(const std::string& path, const RobotModel& robot, LimitsInfo* info = nullptr);
// The same from a parsed document (`path` names it in messages).
MotionLimits limits_from_json(const nlohmann::json& doc, const std::string& path, const RobotModel& robot,
                              LimitsInfo* info = nullptr);

}  // namespace handplan::io
