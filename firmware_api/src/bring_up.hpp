// The devices' lifecycle as the firmware drives it: bring-up (configure,
// activate), recovery from Fault, the first read after either, and the reads
// of every tick. Internal to the library.
#pragma once

#include "handplan/firmware/supervisor.hpp"
#include "handplan/hal/robot_hal.hpp"

namespace handplan::firmware {

// Configures and activates each device that is not active yet; Ok once both
// are active, WrongState if one is not, else the worst error of a transition.
hal::HalStatus bring_up(hal::RobotHal& devices) noexcept;

// Recovers each device that is in Fault, then brings both up again.
hal::HalStatus recover_devices(hal::RobotHal& devices) noexcept;

// Reads the e-stop and both devices into `r` (a device that did not reply
// keeps its last values) and gathers the joint values; robot_read's status,
// also kept in r.status.
hal::HalStatus read_devices(hal::RobotHal& devices, Reading& r) noexcept;

// The read after bring-up or recovery: read_devices, then the heartbeat watch
// restarts from what the devices say.
hal::HalStatus first_read(hal::RobotHal& devices, Reading& r, Heartbeats& beats) noexcept;

}  // namespace handplan::firmware
