// What the cursors of FIND PATH's steps share: advance(budget), which runs the
// step's units while the call's budget allows (step_budget.hpp). A cursor
// derives from UnitCursor<itself> and has a private unit(ctx, inputs...) that
// does one unit of work and returns InProgress to go on, Ok when the step is
// done, or an error; advance() returns the same, InProgress also when paused
// (budget.stop() then says whether for good). The hand set (2a), the layers
// (2b), the connection (2c) and the arm-tube proof work this way; the search
// (2d, search.hpp) has an advance of its own, because its A* unit only opens a
// step and its lazy check pauses inside an edge.
#pragma once

#include "handplan/config/status.hpp"
#include "handplan/planner/find_path/context.hpp"
#include "handplan/planner/find_path/step_budget.hpp"

namespace handplan::find_path {

template <class Step>
class UnitCursor {
 public:
  // `inputs`: what the step reads beyond the context (the layers: the hand set S).
  template <class Map, class... Inputs>
  Status advance(StepBudget& budget, Context<Map>& ctx, Inputs&... inputs) noexcept {
    Step& step = static_cast<Step&>(*this);
    while (budget.allows()) {
      const Status st = step.unit(ctx, inputs...);
      budget.charge();
      if (st != Status::InProgress) return st;
    }
    return Status::InProgress;
  }
};

}  // namespace handplan::find_path
