// The image's work, in portable C++ (the host tests run it too): the embedded
// scenario planned through the C firmware API (handplan_firmware.h) on the
// software-in-the-loop mock devices (sim/) standing in for the arm and the
// hand, in bounded plan steps; then its result printed like
// `handplan plan --json`. Everything lives in static storage; nothing
// allocates.
#pragma once

#include <cstdint>

#include "handplan/config/capacities.hpp"
#include "handplan/handplan_firmware.h"
#include "json_writer.hpp"

namespace handplan::board {

// The longest path the image copies out: as long as the firmware API's.
inline constexpr int kImagePathWaypoints = kFirmwarePathWaypoints;

using TickSource = std::uint64_t (*)();

struct ImageRun {
  handplan_status status = HANDPLAN_ERR_INVALID_ARGUMENT;  // the plan's end, or the first failed call's status
  const char* failed_call = nullptr;                       // that call's name; null: none failed
  bool params_match = true;     // the scenario's planner block holds only what the C API can pass
  int planner = HANDPLAN_PLANNER_PMD_CONNECT;  // the configuration's (handplan_planner)
  handplan_plan_info info{};
  int waypoint_count = 0;
  // Timing in `ticks` units (0 without a tick source).
  std::uint64_t plan_ticks = 0;      // plan_begin and every plan_step
  std::uint64_t max_step_ticks = 0;  // the longest single call
  std::uint64_t init_ticks = 0;      // handplan_init (the robot's self-pair proof included)
  std::uint64_t set_scene_ticks = 0; // handplan_set_scene
  int steps = 0;                     // plan_step calls
};

// Builds the robot and the devices, handplan_init, handplan_set_scene,
// then handplan_plan_begin and handplan_plan_step(step_budget) until the query
// ends, timing each call with `ticks` (may be null).
ImageRun plan_embedded(std::int64_t step_budget, TickSource ticks) noexcept;

// The solved path executed on the devices: handplan_execute, then
// handplan_tick and one period of the devices until the execution ends at
// rest (or max_cycles pass), each firmware call timed with `ticks`.
struct ExecuteRun {
  handplan_status status = HANDPLAN_ERR_NO_PLAN;  // execute's if it failed, else the last tick's
  bool goal_reached = false;
  bool contact = false;                // the devices reported contact with the scene
  int cycles = 0;                      // ticks called
  double trajectory_duration = 0.0;    // s
  std::uint64_t execute_ticks = 0;     // handplan_execute (the trajectory's time parameterisation)
  std::uint64_t max_tick_ticks = 0;    // the longest handplan_tick
  std::uint64_t tick_ticks = 0;        // every handplan_tick
};
ExecuteRun execute_embedded(int max_cycles, TickSource ticks) noexcept;

// The result object's members, like `handplan plan --json` (what the C API
// reports: no box_grown, smoothed or diagnostics).
void write_image_result(JsonWriter& w, const ImageRun& run, double time_us) noexcept;

// The solved path's waypoints (rad), valid after plan_embedded.
const double* image_path() noexcept;

// handplan_shutdown (the context is a singleton).
void finish_embedded() noexcept;

}  // namespace handplan::board
