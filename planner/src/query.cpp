// The shared front door and back end of the planners.
#include <cmath>

#include "handplan/planner/query.hpp"
#include "handplan/planner/smoothing.hpp"

namespace handplan {

Status prepare_query(ConfigChecker& checker, const PlanRequest& request, DofVector& x_start, DofVector& x_goal,
                     int* bad_dof, Contact* contact) noexcept {
  const PlanningSpace& space = checker.space();
  Status st = space.from_joints(request.start, x_start, bad_dof);
  if (st != Status::Ok) return st;
  st = space.from_joints(request.goal, x_goal, bad_dof);
  if (st != Status::Ok) return st;
  if (!checker.valid(x_start, nullptr, contact)) return Status::StartInCollision;
  if (!checker.valid(x_goal, nullptr, contact)) return Status::GoalInCollision;
  return Status::Ok;
}

Status prepare_query_hand_motion(const PlanningSpace& space, const DofVector& x_start, const DofVector& x_goal,
                                 const PlannerParams& params, HandMotion& out, PlanResult& result) noexcept {
  const int a = space.arm_dims();
  const int h = space.hand_dims();
  HandMotionOptions options;
  options.ordering = params.ordering;
  const Status st = prepare_hand_motion(space.robot().pmd, x_start.segment(a, h), x_goal.segment(a, h), options, out);
  if (st != Status::Ok) return st;
  result.box_grown = out.box_grown;
  return Status::Ok;
}

namespace {
struct JointMetric {
  const PlanningSpace* space;
  double operator()(const DofVector& a, const DofVector& b) const noexcept { return space->joint_distance(a, b); }
};
}  // namespace

std::int64_t smoothing_check_budget(const ConfigChecker& checker, const PlannerParams& params,
                                    int* max_attempts) noexcept {
  if (params.max_checks <= 0) return 0;
  const std::int64_t left = params.max_checks - checker.checks();
  if (left <= 0) *max_attempts = 0;  // the budget is spent: return the path unsmoothed
  return left > 0 ? left : 0;
}

void finish_path(ConfigChecker& checker, const PlannerParams& params, Rng& rng, PlanResult& result) noexcept {
  if (params.smoothing && result.path.size() > 2) {
    LocalPlanner<CheckerValidity> local(CheckerValidity{&checker}, params.edge_resolution);
    ShortcutOptions options;
    options.max_attempts = params.smoothing_attempts;
    options.max_checks = smoothing_check_budget(checker, params, &options.max_attempts);
    const ShortcutResult sr = shortcut_path(result.path, local, rng, options);
    result.smoothed = sr.status == Status::Ok && sr.shortcuts > 0;
  }
  measure_path(checker, result);
}

void measure_path(const ConfigChecker& checker, PlanResult& result) noexcept {
  const JointMetric metric{&checker.space()};
  result.path_length = path_length(result.path, metric);
}

}  // namespace handplan
