// The result of one plan as `handplan plan --json` prints it (DESIGN.md §3 and
// tools/io/result_io.cpp: the same keys, values and waypoint conversion), for
// an embedded scenario, written with the heap-free JsonWriter. The host tests
// check it against the CLI's own writer key by key.
#pragma once

#include <cstdint>

#include "embedded_scenario.hpp"
#include "handplan/geometry/collision_world.hpp"
#include "handplan/planner/plan_result.hpp"
#include "json_writer.hpp"

namespace handplan::board {

struct PlanJsonMeta {
  const char* planner = "pmd";
  const char* mode = "lazy";
  std::uint64_t seed = 1;
  double time_us = 0.0;
};

// Writes the members of the result object (the caller opens and closes it, so
// that it can add members of its own): scenario, planner, mode, seed, solved,
// status, dimension, nodes, edges, collision_checks, time_us, path_length,
// k_max, box_grown, smoothed, path, diagnostics.
void write_plan_members(JsonWriter& w, const embedded::ScenarioInfo& scenario, const CollisionWorld& world,
                        const PlanResult& result, const PlanJsonMeta& meta) noexcept;

}  // namespace handplan::board
