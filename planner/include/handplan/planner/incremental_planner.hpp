// The protocol of the incremental planners, FIND PATH (pmd_planner.hpp) and
// pmd-connect (pmd_connect.hpp), which a controller spreads over its cycles:
// begin(request, result) checks the query and sets it up; each
// step(result, check_budget) works until about `check_budget` collision checks
// more have been spent (0: no limit) and returns InProgress, or the final
// status (also in result.status). A planner derives from
// IncrementalPlanner<itself> for plan(), the whole query at once.
#pragma once

#include "handplan/config/status.hpp"
#include "handplan/planner/plan_result.hpp"
#include "handplan/planner/query.hpp"

namespace handplan {

template <class Planner>
class IncrementalPlanner {
 public:
  // begin(), then step() without a limit until the query is done.
  Status plan(const PlanRequest& request, PlanResult& result) noexcept {
    Planner& planner = static_cast<Planner&>(*this);
    Status st = planner.begin(request, result);
    while (st == Status::InProgress) st = planner.step(result, 0);
    return st;
  }
};

}  // namespace handplan
