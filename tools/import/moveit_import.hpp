// handplan import-moveit: a MoveIt PlanningScene (collision objects) and a
// MotionPlanRequest (start state, joint goal), both YAML, into a
// handplan-scenario/1 file for a robot file (docs/FORMATS.md,
// "handplan import-moveit"). Keys that change nothing here are ignored with a
// note; anything that would change the geometry or the query and cannot be
// represented is an ImportError naming the file and the entry (exit 2).
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "import_error.hpp"

namespace handplan::import {

struct MoveitImportOptions {
  std::string robot;     // the robot file (handplan-robot/1)
  std::string scene;     // PlanningScene YAML
  std::string request;   // MotionPlanRequest YAML
  std::string output;    // the scenario file to write (its "robot" is relative to it)
  std::string name;      // the scenario's name; empty: the scene file's stem
};

struct MoveitImport {
  nlohmann::json scenario;
  std::vector<std::string> report;   // notes: what was ignored, and why
};

MoveitImport import_moveit(const MoveitImportOptions& options);

}  // namespace handplan::import
