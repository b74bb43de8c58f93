// The C structs of handplan_firmware.h into the core's types, each checked
// before anything is written: the configuration, the scene's obstacles, the
// execution limits, a plan request and its start. Internal to the library.
#pragma once

#include "handplan/config/status.hpp"
#include "handplan/firmware_bindings.hpp"
#include "handplan/geometry/robot_model.hpp"
#include "handplan/geometry/collision_world.hpp"
#include "handplan/handplan_firmware.h"
#include "handplan/handplan_status.h"
#include "handplan/planner/trajectory.hpp"

namespace handplan::firmware {

inline handplan_status to_c(Status s) noexcept { return static_cast<handplan_status>(static_cast<int>(s)); }

// Why `cfg` cannot start a context: sizes, ranges, the planner, the
// capacities (above the build's: CapacityExhausted). Ok if it can.
Status validate_config(const handplan_config& cfg) noexcept;

// The configuration's execution limits for `dofs` DOF (no jerk limit when
// max_jerk is NULL), then validate_limits' verdict on them.
Status convert_limits(const handplan_config& cfg, int dofs, MotionLimits& out) noexcept;

// Why a C obstacle cannot enter the scene (Ok if it can).
Status check_obstacle(const handplan_obstacle& o) noexcept;
// A checked C obstacle as the checker's obstacle.
void convert_obstacle(const handplan_obstacle& o, Obstacle& dst) noexcept;
// The C obstacles into `out`: all of them checked first, so that on an error
// `out` is untouched (no staging copy of the scene is needed).
Status convert_scene(const handplan_obstacle* obstacles, int count, int capacity, Scene& out) noexcept;

// The request's own checks (a goal, the DOF count, the budgets' signs, the
// edge mode), HANDPLAN_OK when it passes them.
handplan_status check_request(const handplan_plan_request& request, int dofs) noexcept;

// The start for a query without one: the measured position `q` moved onto the
// PMD map (project_onto_map, least squares per glove coordinate; the arm
// unchanged) and clamped into the ranges when that moves no joint by more than
// `tolerance`, else `q` as measured (the planner then says what is wrong with it).
void start_from_measured(const RobotModel& robot, const double* q, double tolerance, DofVector& out) noexcept;

}  // namespace handplan::firmware
