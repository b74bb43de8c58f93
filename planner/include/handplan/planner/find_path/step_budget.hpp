// One call of PmdPlanner::step(): how much work it may still do. Every step of
// FIND PATH does its work in units (a sample, a node's connections, a search,
// a batch of checks) and asks before each unit whether it may run: not once
// the query is cancelled or has spent its total check budget (stop() then
// says which), nor once this call's allowance is spent. A unit is charged the
// checks it made, at least one, so that a call does at most `allowance`
// units of work without a check; a unit is never split.
#pragma once

#include <cstdint>

#include "handplan/config/status.hpp"
#include "handplan/planner/full_space.hpp"
#include "handplan/planner/planning_space.hpp"
#include "handplan/planner/query.hpp"

namespace handplan::find_path {

class StepBudget {
 public:
  // allowance: checks this call may spend (0: no limit).
  StepBudget(const ConfigChecker& checker, const PlanRequest& request, std::int64_t allowance) noexcept
      : checker_(&checker), request_(&request), allowance_(allowance) {}

  // May the next unit run? `stoppable` false: the unit runs whatever the
  // cancel flag and the total budget say (the smoothing of a found path);
  // `opens_step`: a costly unit without a check (a graph search) runs only
  // as the first unit of a call. Remembers the check count for charge().
  bool allows(bool stoppable = true, bool opens_step = false) noexcept {
    if (stoppable) {
      stop_ = poll_stop(*checker_, *request_);
      if (stop_ != Status::Ok) return false;
    }
    if (allowance_ > 0 && (spent_ >= allowance_ || (opens_step && spent_ > 0))) return false;
    checks_before_ = checker_->checks();
    return true;
  }
  // After the unit allows() let run: its checks, at least one.
  void charge() noexcept {
    const std::int64_t checks = checker_->checks() - checks_before_;
    spent_ += checks > 0 ? checks : 1;
  }
  // The checks a unit may still make (0: no limit): a unit that checks a
  // segment pauses inside it when they run out.
  std::int64_t left() const noexcept { return allowance_ > 0 ? allowance_ - spent_ : 0; }
  // Ok, or why the query stops (Cancelled, BudgetExhausted).
  Status stop() const noexcept { return stop_; }

 private:
  const ConfigChecker* checker_;
  const PlanRequest* request_;
  std::int64_t allowance_;
  std::int64_t spent_ = 0;
  std::int64_t checks_before_ = 0;
  Status stop_ = Status::Ok;
};

}  // namespace handplan::find_path
