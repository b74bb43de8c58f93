// The planners' shared front door (query checks) and back end (smoothing,
// path length): used by FIND PATH and the full-space baselines alike.
#pragma once

#include <atomic>

#include "handplan/planner/local_planner.hpp"
#include "handplan/planner/params.hpp"
#include "handplan/planner/plan_result.hpp"
#include "handplan/planner/planning_space.hpp"
#include "handplan/planner/rng.hpp"

namespace handplan {

// The query: start and goal in joint values (rad, arm then 13 hand DOF).
struct PlanRequest {
  DofVector start;
  DofVector goal;
  PlannerParams params;
  const std::atomic<bool>* cancel = nullptr;  // polled between samples; may be null
};

// Checks start and goal and converts them to planning coordinates; the shared
// front door of every planner. Returns Ok, InvalidArgument (size, NaN),
// OutOfRange, NotInPmdMap, StartInCollision, GoalInCollision; *bad_dof names
// the offending DOF for the first four.
Status prepare_query(ConfigChecker& checker, const PlanRequest& request, DofVector& x_start, DofVector& x_goal,
                     int* bad_dof, Contact* contact) noexcept;

// Validity functor for the local planner: one counted check per state.
struct CheckerValidity {
  ConfigChecker* checker;
  bool operator()(const DofVector& x) const noexcept { return checker->valid(x); }
  BatchVerdict batch(const DofVector* xs, int n) const noexcept { return checker->valid_batch(xs, n); }
};

// Fills result.path_length (docs/FORMATS.md's metric: normalized joint units over
// the arm joints and the 13 hand DOF).
void measure_path(const ConfigChecker& checker, PlanResult& result) noexcept;

// Shortcut-smooths `path` (planning coordinates) and fills result.path_length.
void finish_path(ConfigChecker& checker, const PlannerParams& params, Rng& rng, PlanResult& result) noexcept;

}  // namespace handplan
