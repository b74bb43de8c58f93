// What this build of the firmware library has: its planners, and the
// configuration's defaults (one table for handplan_default_config and the
// context's initial values).
#pragma once

#include "handplan/handplan_firmware.h"

// The full library has both planners; the one built with
// HANDPLAN_FIRMWARE_FIND_PATH=0 (firmware_api_connect_only) has only the
// default, PMD-Connect, so that FIND PATH's roadmap is not in its context:
// that is the build that fits a 512 KiB part (docs/FIRMWARE.md).
#ifndef HANDPLAN_FIRMWARE_FIND_PATH
#define HANDPLAN_FIRMWARE_FIND_PATH 1
#endif

namespace handplan::firmware {

inline constexpr bool kWithFindPath = HANDPLAN_FIRMWARE_FIND_PATH != 0;

constexpr bool planner_built(int which) noexcept {
  return which == HANDPLAN_PLANNER_PMD_CONNECT || (kWithFindPath && which == HANDPLAN_PLANNER_PMD);
}

// The configuration's defaults (docs/FIRMWARE.md, "Defaults and why").
struct ConfigDefaults {
  double period = 1e-3;                // s
  double following_error_limit = 0.02;  // rad
  int following_error_cycles = 3;
  int heartbeat_timeout_cycles = 20;
  double start_tolerance = 0.01;  // rad
  double rest_velocity = 0.03;    // rad/s
  int planner = HANDPLAN_PLANNER_PMD_CONNECT;
};
inline constexpr ConfigDefaults kDefaults{};

}  // namespace handplan::firmware
