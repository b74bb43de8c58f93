// The planners' shared front door (query checks) and back end (smoothing,
// path length): used by FIND PATH and the full-space baselines alike.
#pragma once

#include <atomic>
#include <limits>

#include "handplan/planner/hand_motion.hpp"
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

// HAND MOTION steps 1-3 for the planners of the PMD subspaces: the subspaces
// through the hands of x_start and x_goal (planning coordinates, as
// prepare_query gives them) in params.ordering; result.box_grown says whether
// W^H grew to hold them. The errors of prepare_hand_motion.
Status prepare_query_hand_motion(const PlanningSpace& space, const DofVector& x_start, const DofVector& x_goal,
                                 const PlannerParams& params, HandMotion& out, PlanResult& result) noexcept;

// An edge_resolution every planner accepts for this robot: positive, finite
// and no coarser than the robot's max_edge_resolution (when it has one).
inline bool edge_resolution_allowed(double resolution, const RobotModel& robot) noexcept {
  return resolution > 0.0 && resolution <= std::numeric_limits<double>::max() &&
         (robot.max_edge_resolution <= 0.0 || resolution <= robot.max_edge_resolution);
}

// An extension's new configuration checked in its segment's first batch
// (ConfigChecker::valid_lead) instead of on its own: set `pending`, then
// check the segment with its end first (begin_segment with check_end, not
// check_from). The first batch decides the end as valid() would (`valid`,
// `why`, `contact`) and sets `decided`; a segment blocked before any check
// leaves it pending.
struct LeadCheck {
  bool pending = false;
  bool decided = false;
  bool valid = false;
  Rejection why = Rejection::None;
  Contact contact;
};

// Validity functor for the local planner: one counted check per state. With
// `lead` set and pending, its next batch is valid_lead's.
struct CheckerValidity {
  ConfigChecker* checker;
  LeadCheck* lead = nullptr;
  bool operator()(const DofVector& x) const noexcept { return checker->valid(x); }
  BatchVerdict batch(const DofVector* xs, int n) const noexcept {
    if (lead == nullptr || !lead->pending) return checker->valid_batch(xs, n);
    lead->pending = false;
    lead->decided = true;
    BatchVerdict rest;
    lead->valid = checker->valid_lead(xs, n, &lead->why, &lead->contact, &rest);
    if (lead->valid) return rest;
    BatchVerdict v;
    v.first_invalid = 0;
    v.evaluated = rest.evaluated;
    return v;
  }
};

// Fills result.path_length (docs/FORMATS.md's metric: normalized joint units over
// the arm joints and the 13 hand DOF).
void measure_path(const ConfigChecker& checker, PlanResult& result) noexcept;

// What is left of params.max_checks for smoothing (0: no limit); sets
// *max_attempts to 0 when nothing is left.
std::int64_t smoothing_check_budget(const ConfigChecker& checker, const PlannerParams& params,
                                    int* max_attempts) noexcept;

// Shortcut-smooths `path` (planning coordinates) and fills result.path_length.
// The smoothing's checks count against params.max_checks: once the budget is
// spent it stops and keeps the path as it stands.
void finish_path(ConfigChecker& checker, const PlannerParams& params, Rng& rng, PlanResult& result) noexcept;

}  // namespace handplan
