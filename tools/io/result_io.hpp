// The CLI's result JSON (docs/FORMATS.md): solved, status, dimension, nodes,
// edges, collision_checks, time_us, path_length, path (waypoints in the
// scenario's angle unit; first and last exactly the scenario's start and goal
// as given), plus diagnostics.
#pragma once

#include <nlohmann/json.hpp>

#include <string>

#include "handplan/planner/plan_result.hpp"
#include "scenario_io.hpp"

namespace handplan::io {

struct ResultMeta {
  std::string planner = "pmd";   // a name of planner_names.hpp's planner_infos()
  std::string mode = "lazy";
  std::uint64_t seed = 1;
  double time_us = 0.0;
};

// Waypoints (planning coordinates) as the result's "path": {"arm": [...],
// "hand": [...]} in the scenario's angle unit, the first and the last exactly
// the scenario's start and goal as written; no "hand" for an arm-only robot.
nlohmann::json path_json(const ScenarioFile& s, const DofVector* waypoints, std::size_t count);

// The result JSON of a planner run.
nlohmann::json result_json(const ScenarioFile& s, const CollisionWorld& world, const PlanResult& result,
                           const ResultMeta& meta);

// A path read back from a result file: joint values (rad) per waypoint.
std::vector<DofVector> read_result_path(const std::string& path, const ScenarioFile& s);
// The same from a parsed document (`file` names it in messages).
std::vector<DofVector> result_path_from_json(const nlohmann::json& doc, const std::string& file, const ScenarioFile& s);

}  // namespace handplan::io
