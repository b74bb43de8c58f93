// The status codes of every core call. Negative values are errors; each code
// has a human-readable name (status_name). Nothing in the core throws.
#pragma once

namespace handplan {

enum class Status : int {
  Ok = 0,                     // done (a planner: solved)
  // ---- outcomes that are not errors ------------------------------------------
  NoPath = 1,                 // the planner ran to its end without a path
  ArmTubeBlocked = 2,         // FIND PATH: proven that the arm must leave its tube around the start-goal line
  BudgetExhausted = 3,        // the check / iteration budget ran out
  Cancelled = 4,              // the caller cancelled
  InProgress = 5,             // an incremental call has more to do
  // ---- errors: bad input ----------------------------------------------------
  InvalidArgument = -1,       // null pointer, wrong size, NaN, ...
  OutOfRange = -2,            // a joint value outside its range
  NotInPmdMap = -3,           // a hand posture the PMD map cannot reach
  StartInCollision = -4,
  GoalInCollision = -5,
  // ---- errors: capacity ---------------------------------------------------------
  CapacityExhausted = -10,    // a fixed-capacity buffer is full
  // ---- errors: numerics / libraries ---------------------------------------------
  NumericalFailure = -20,
};

constexpr const char* status_name(Status s) noexcept {
  switch (s) {
    case Status::Ok: return "ok";
    case Status::NoPath: return "no_path";
    case Status::ArmTubeBlocked: return "arm_tube_blocked";
    case Status::BudgetExhausted: return "budget_exhausted";
    case Status::Cancelled: return "cancelled";
    case Status::InProgress: return "in_progress";
    case Status::InvalidArgument: return "invalid_argument";
    case Status::OutOfRange: return "out_of_range";
    case Status::NotInPmdMap: return "not_in_pmd_map";
    case Status::StartInCollision: return "start_in_collision";
    case Status::GoalInCollision: return "goal_in_collision";
    case Status::CapacityExhausted: return "capacity_exhausted";
    case Status::NumericalFailure: return "numerical_failure";
  }
  return "unknown_status";
}

constexpr bool is_error(Status s) noexcept { return static_cast<int>(s) < 0; }

}  // namespace handplan
