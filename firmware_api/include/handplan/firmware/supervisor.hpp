// The tick's supervisor: what the firmware decides about faults and motion
// from the measured state. Pure functions over plain structs (a reading in, a
// decision out), no access to the firmware's context, so that each rule is
// tested on its own (tests/sil/test_supervisor.cpp). C++ only, not part of
// the C ABI; docs/FIRMWARE.md ("The tick") states the rules.
#pragma once

#include <array>
#include <cstdint>

#include "handplan/config/capacities.hpp"
#include "handplan/hal/faults.hpp"
#include "handplan/hal/robot_hal.hpp"
#include "handplan/hal/watchdog.hpp"
#include "handplan/handplan_firmware.h"
#include "handplan/handplan_status.h"

namespace handplan::firmware {

// One tick's reading of the devices: what robot_read returned, the devices'
// state, and the joint values gathered from it in configuration order (the
// arm's arm_dofs joints, then the hand's kHandDofs).
struct Reading {
  hal::HalStatus status = hal::HalStatus::Ok;
  hal::RobotState devices;
  std::array<double, kMaxDofs> q{}, qd{};  // rad, rad/s
  int arm_dofs = 0;
  int dofs = 0;
};

// The devices' heartbeats, watched once per tick.
struct Heartbeats {
  hal::HeartbeatMonitor arm, hand;
};

// What the heartbeats say this tick: alive (not expired) and fresh (a new
// counter arrived this tick).
struct Liveness {
  bool arm_alive = true, hand_alive = true;
  bool arm_fresh = true, hand_fresh = true;
};

// Advances both heartbeat watches by one tick. A device that does not reply
// leaves its heartbeat where it was.
Liveness watch_heartbeats(Heartbeats& beats, const hal::RobotState& devices) noexcept;

// The API's code for one fault bit of hal/faults.hpp (one code per bit);
// HANDPLAN_ERR_HAL for a value that is not a single known bit.
handplan_status code_of_fault_bit(hal::FaultFlags bit) noexcept;

// The configuration index of the first joint whose flags contain `bit`, or -1.
int joint_with_fault(const hal::RobotState& devices, int arm_dofs, hal::FaultFlags bit) noexcept;

// A detected fault: its code (HANDPLAN_OK: none), the reading's fault flags
// and the joint it names (-1: none).
struct FaultReport {
  handplan_status code = HANDPLAN_OK;
  hal::FaultFlags flags = 0;
  int joint = -1;
};

// What this reading says is wrong, first cause wins: the e-stop; a latched
// fault bit (the lowest); a rejected command bit; a device in trouble that names
// no cause (HANDPLAN_ERR_HAL); an expired heartbeat; a measurement that is not
// a number. `flags` is the reading's flags whatever the code.
FaultReport detect_fault(const Reading& r, const Liveness& live) noexcept;

// The largest |commanded - measured| over the joints and its joint.
struct FollowingError {
  double error = 0.0;
  int joint = -1;  // -1: nothing commanded yet
};
// The setpoint commanded on the previous tick against this reading (what the
// drives had one period to reach).
FollowingError following_error(const std::array<double, kMaxDofs>& last_setpoint, const Reading& r) noexcept;

// The limits the supervisor watches (handplan_config's).
struct SupervisorLimits {
  double following_error_limit = 0.0;  // rad
  int following_error_cycles = 1;      // consecutive ticks beyond the limit that are a fault
  double rest_velocity = 0.0;          // rad/s
};

// One tick's supervision: the reading's fault, else (while the robot follows a
// trajectory and no fault is active) the following error beyond its limit for
// following_error_cycles consecutive ticks. `over_limit_cycles` is the count
// of such ticks so far, carried from tick to tick (unchanged while not watched).
struct Supervision {
  FaultReport fault;
  FollowingError following;
  int over_limit_cycles = 0;
};
Supervision supervise(const Reading& r, const Liveness& live, const std::array<double, kMaxDofs>* last_setpoint,
                      bool watch_following, int over_limit_cycles, const SupervisorLimits& limits) noexcept;

// Every joint of the devices that sent fresh values this tick is slower than
// rest_velocity. A silent device (lost communication) is left out: its own
// watchdog stops it, and its last values say nothing of now.
bool at_rest(const Reading& r, const Liveness& live, double rest_velocity) noexcept;

// Every setpoint and feed-forward value is finite (the devices refuse others).
bool command_finite(const std::array<double, kMaxDofs>& setpoint, const std::array<double, kMaxDofs>& feed,
                    int dofs) noexcept;

// What the tick does with the robot.
enum class Motion : std::uint8_t { Hold, Follow, Stop };

// The execution's state, as the tick decides on it.
struct MotionState {
  handplan_state state = HANDPLAN_STATE_IDLE;
  Motion motion = Motion::Hold;
  handplan_status fault = HANDPLAN_OK;  // the active fault, until recovery
  bool stop_requested = false;          // the stop in progress is the caller's, not a fault's
  bool trajectory_done = false;         // the cursor handed out its final sample
};

// Entering a fault: the motion in progress brakes along its segment (`brake`:
// the caller asks the trajectory cursor to stop); a robot that was holding keeps
// holding. The faulted device brakes by itself.
struct FaultEntry {
  MotionState next;
  bool brake = false;
};
FaultEntry enter_fault(const MotionState& s, handplan_status code) noexcept;

// The end of a tick, `still` = at_rest(): a stop (a fault's) ends in faulted
// once the robot is at rest; a trajectory that has ended ends in idle once at
// rest, with HANDPLAN_OK (the goal) or HANDPLAN_STOPPED (the caller's stop).
// `result` is the tick's return value; `rested`: this tick came to rest.
struct Settled {
  MotionState next;
  handplan_status result = HANDPLAN_IN_PROGRESS;
  bool rested = false;
};
Settled settle(const MotionState& s, bool still) noexcept;

}  // namespace handplan::firmware
