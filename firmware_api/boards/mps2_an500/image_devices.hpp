// The devices an image plans and ticks with, behind the hal/ driver tables:
// on mps2-an500 the software-in-the-loop mock (sim/, mock_devices.cpp); in the
// mock-free size check a board stub (stub_devices.cpp), the peer of a real
// board's drivers. The image links exactly one of them.
#pragma once

#include "handplan/config/status.hpp"
#include "handplan/geometry/robot_model.hpp"
#include "handplan/hal/robot_hal.hpp"

namespace handplan::board {

// The devices of `robot` at the posture `start` (dof_count values, rad),
// bound into `hal`; `period` gets their control period (s). A null `failed`
// on success, else the name of the call that failed. (The mock senses the
// embedded scene, which it builds itself.)
Status make_devices(const RobotModel& robot, const double* start, int dof_count, hal::RobotHal* hal,
                    double* period, const char** failed) noexcept;

// One control period of the devices after a tick (the mock moves its joints
// and checks contact; an ideal servo has followed its setpoint already).
// Returns false once the devices report contact with the scene.
bool step_devices() noexcept;

}  // namespace handplan::board
