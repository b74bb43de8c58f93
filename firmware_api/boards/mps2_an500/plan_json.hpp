// The result of one plan as `handplan plan --json` prints it (docs/FORMATS.md and
// tools/io/result_io.cpp: the same keys, values and waypoint conversion), for
// an embedded scenario, written with the heap-free JsonWriter. It takes what
// the C firmware API reports (handplan_get_plan_info, handplan_get_path), and
// the planner's own PlanResult where the caller has it (the host tests): only
// then box_grown, smoothed and the diagnostics, which the C API does not
// expose, are printed too. The host tests check it against the CLI's writer.
#pragma once

#include <cstdint>

#include "embedded_scenario.hpp"
#include "handplan/geometry/collision_world.hpp"
#include "handplan/planner/plan_result.hpp"
#include "json_writer.hpp"

namespace handplan::board {

struct PlanSummary {
  bool solved = false;
  Status status = Status::InvalidArgument;
  int dimension = 0;
  int nodes = 0;
  int edges = 0;
  std::int64_t collision_checks = 0;
  double path_length = 0.0;
  int k_max = 0;
  // The planner's whole result and the world naming its contacts; null when
  // the plan ran behind the C API.
  const PlanResult* full = nullptr;
  const CollisionWorld* world = nullptr;
};

// A path in joint values (rad): waypoint i at q_rad[i * dof_count].
struct PathView {
  const double* q_rad = nullptr;
  int waypoints = 0;
  int dof_count = 0;
};

struct PlanJsonMeta {
  const char* planner = "pmd-connect";
  const char* mode = "lazy";
  std::uint64_t seed = 1;
  double time_us = 0.0;
};

// The summary of a planner's own result.
PlanSummary summary_of(const PlanResult& result, const CollisionWorld& world) noexcept;

// Writes the members of the result object (the caller opens and closes it, so
// that it can add members of its own): scenario, planner, mode, seed, solved,
// status, dimension, nodes, edges, collision_checks, time_us, path_length,
// k_max, [box_grown, smoothed,] path[, diagnostics]. The first and last
// waypoints are the scenario's start and goal as written; the others are
// q * from_rad, as the CLI computes them.
void write_plan_members(JsonWriter& w, const embedded::ScenarioInfo& scenario, const PlanSummary& summary,
                        const PathView& path, const PlanJsonMeta& meta) noexcept;

}  // namespace handplan::board
