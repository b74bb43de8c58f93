// Loading scenario files ("handplan-scenario/1", docs/FORMATS.md) into the core's
// structs: the robot, the scene, start and goal, the planner parameters.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "handplan/geometry/collision_world.hpp"
#include "handplan/planner/params.hpp"
#include "json_reader.hpp"
#include "robot_io.hpp"

namespace handplan::io {

// A configuration as the file gives it (in the file's angle unit) and in
// radians for the core.
struct GivenConfig {
  std::vector<double> arm;   // as written
  std::vector<double> hand;  // as written (13, or none for an arm-only robot)
  DofVector q;               // radians, arm then hand
};

struct ScenarioFile {
  std::string path;
  std::string name;
  std::string robot_ref;     // the "robot" value as written
  std::string angle_unit;    // "deg" or "rad"
  std::unique_ptr<RobotModel> robot;
  RobotInfo robot_info;
  std::unique_ptr<Scene> scene;
  GivenConfig start, goal;
  PlannerParams params;
  bool seed_given = false;
};

ScenarioFile load_scenario(const std::string& path);
// The same from a document already in memory (the Python bindings build one):
// `path` names it in messages, a relative robot path is taken from `base_dir`.
ScenarioFile load_scenario_json(const nlohmann::json& doc, const std::string& path, const std::string& base_dir);

// The same from a parsed document (`path` names it in messages and anchors a
// relative robot path, or `base_dir` does); `load` loads the robot file the
// scenario names.
using RobotLoader = std::function<std::unique_ptr<RobotModel>(const std::string& robot_path, RobotInfo* info)>;
ScenarioFile scenario_from_json(const nlohmann::json& doc, const std::string& path, const RobotLoader& load);
ScenarioFile scenario_from_json(const nlohmann::json& doc, const std::string& path, const RobotLoader& load,
                                const std::string& base_dir);

// The scenario's angle unit: file value -> radians factor.
double angle_to_rad(const ScenarioFile& s);

// Checks a configuration against the DOF ranges; empty string when inside,
// otherwise a message naming the DOF ("start.hand[5] (index_proximal) = ...").
std::string range_violation(const ScenarioFile& s, const GivenConfig& c, const std::string& which);

// Checks the hand posture against the PMD map; empty string when reachable.
std::string pmd_map_violation(const ScenarioFile& s, const GivenConfig& c, const std::string& which);

}  // namespace handplan::io
