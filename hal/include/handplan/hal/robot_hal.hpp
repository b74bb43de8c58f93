// The robot HAL the controller ticks: the arm driver, the SAH hand driver and
// the e-stop input behind one read / write, with the joint values gathered in
// the planner's configuration order (arm joints in chain order, then the 13
// hand DOF). Plain arrays here: hal/ does not depend on the geometry types.
#pragma once

#include "handplan/hal/devices.hpp"
#include "handplan/hal/driver.hpp"

namespace handplan::hal {

struct RobotHal {
  ArmDriverTable arm;
  HandDriverTable hand;
  EStopInput estop;
  bool valid() const noexcept { return arm.valid() && hand.valid() && estop.valid(); }
};

struct RobotState {
  ArmState arm;
  HandState hand;
  bool estop = false;
  HalStatus arm_status = HalStatus::Ok;    // what each device's read returned
  HalStatus hand_status = HalStatus::Ok;
  HalStatus estop_status = HalStatus::Ok;
};

struct RobotCommand {
  ArmCommand arm;
  HandCommand hand;
};

// The transition on both devices (arm first). Shutdown goes to both even if
// the first fails; the others stop at the first error. Returns the worse status.
HalStatus robot_transition(RobotHal& hal, Transition t) noexcept;
// Reads the e-stop, the arm, the hand. Returns the worst of the three (EStop
// when the input is pressed, whatever the devices say).
HalStatus robot_read(RobotHal& hal, RobotState* out) noexcept;
// Writes both devices (both are always attempted); the worse status.
HalStatus robot_write(RobotHal& hal, const RobotCommand* cmd) noexcept;
// Both devices' info; InvalidArgument if the hand does not have 13 joints.
HalStatus robot_info(const RobotHal& hal, DeviceInfo* arm, DeviceInfo* hand) noexcept;

// Configuration-order access. dof_count = arm joints + 13; the functions
// return false (and write nothing) when n differs from it.
inline int robot_dof_count(const RobotState& s) noexcept { return s.arm.joint_count + kHandDofs; }
bool gather_positions(const RobotState& s, double* q, int n) noexcept;
bool gather_velocities(const RobotState& s, double* qd, int n) noexcept;
// Sets every joint's setpoint and feed-forward from configuration-order
// arrays (qd may be null: zero feed-forward), every joint's mode to `mode`,
// enables every finger, and advances both heartbeats by one. n = arm joints + 13.
bool set_robot_command(RobotCommand* cmd, int arm_joints, const double* q, const double* qd, int n,
                       ControlMode mode) noexcept;
// The OR of both devices' fault flags.
inline FaultFlags robot_faults(const RobotState& s) noexcept { return s.arm.device.faults | s.hand.device.faults; }

}  // namespace handplan::hal
