// Running a planner on a loaded scenario (host side): the planners are large
// fixed-capacity objects, allocated once per process and reused.
#pragma once

#include <string>
#include <vector>

#include "handplan/planner/plan_result.hpp"
#include "planner_names.hpp"
#include "scenario_io.hpp"

namespace handplan::io {

struct PlanRun {
  PlanResult result;
  double time_us = 0.0;          // wall time of plan(), smoothing included
  double cpu_us = 0.0;           // CPU time of the process over the same span (CLOCK_PROCESS_CPUTIME_ID)
  const CollisionWorld* world = nullptr;
  int bad_dof = -1;              // for OutOfRange / NotInPmdMap / InvalidArgument
  bool init_failed = false;      // the planner refused the robot or scene (result.status says why)
  std::string planner;           // what ran, with which parameters (for explain_status)
  PlannerParams params;
};

// Why `planner` cannot plan `s` at all (empty when it can): the PMD planners
// need the hand's PMD model, which an arm-only robot (hand_dofs 0) lacks.
std::string planner_refusal(const ScenarioFile& s, const std::string& planner);

// Plans `s` with `planner` and `params`; the result lives in a static buffer
// per planner (one at a time: not re-entrant).
PlanRun& run_planner(const ScenarioFile& s, const std::string& planner, const PlannerParams& params);

// A message naming what the status means for this scenario (bad DOF, colliding pair).
std::string explain_status(const ScenarioFile& s, const PlanRun& run);

}  // namespace handplan::io
