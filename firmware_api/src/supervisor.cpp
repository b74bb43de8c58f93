// The tick's supervisor (handplan/firmware/supervisor.hpp).
#include "handplan/firmware/supervisor.hpp"

#include <cmath>
#include <cstddef>

namespace handplan::firmware {
namespace {

bool device_reports(hal::HalStatus s) noexcept { return s == hal::HalStatus::Ok || s == hal::HalStatus::DriverFault; }

}  // namespace

Liveness watch_heartbeats(Heartbeats& beats, const hal::RobotState& devices) noexcept {
  Liveness live;
  live.arm_alive = device_reports(devices.arm_status) ? beats.arm.update(devices.arm.device.heartbeat) : beats.arm.miss();
  live.hand_alive =
      device_reports(devices.hand_status) ? beats.hand.update(devices.hand.device.heartbeat) : beats.hand.miss();
  live.arm_fresh = beats.arm.stale_cycles() == 0;
  live.hand_fresh = beats.hand.stale_cycles() == 0;
  return live;
}

handplan_status code_of_fault_bit(hal::FaultFlags bit) noexcept {
  switch (static_cast<hal::Fault>(bit)) {
    case hal::Fault::CommLost: return HANDPLAN_FAULT_COMM_LOST;
    case hal::Fault::Watchdog: return HANDPLAN_FAULT_WATCHDOG;
    case hal::Fault::Stall: return HANDPLAN_FAULT_STALL;
    case hal::Fault::EncoderJump: return HANDPLAN_FAULT_ENCODER_JUMP;
    case hal::Fault::OverCurrent: return HANDPLAN_FAULT_OVER_CURRENT;
    case hal::Fault::OverTemperature: return HANDPLAN_FAULT_OVER_TEMPERATURE;
    case hal::Fault::DriverReset: return HANDPLAN_FAULT_DRIVER_RESET;
    case hal::Fault::EStop: return HANDPLAN_FAULT_ESTOP;
    case hal::Fault::Contact: return HANDPLAN_FAULT_CONTACT;
    case hal::Fault::InvalidCommand: return HANDPLAN_FAULT_INVALID_COMMAND;
    case hal::Fault::PositionLimit: return HANDPLAN_FAULT_POSITION_LIMIT;
  }
  return HANDPLAN_ERR_HAL;
}

int joint_with_fault(const hal::RobotState& devices, int arm_dofs, hal::FaultFlags bit) noexcept {
  for (int j = 0; j < devices.arm.joint_count; ++j) {
    if ((devices.arm.joints[static_cast<std::size_t>(j)].faults & bit) != 0) return j;
  }
  for (int j = 0; j < kHandDofs; ++j) {
    if ((devices.hand.joints[static_cast<std::size_t>(j)].faults & bit) != 0) return arm_dofs + j;
  }
  return -1;
}

FaultReport detect_fault(const Reading& r, const Liveness& live) noexcept {
  FaultReport out;
  const hal::FaultFlags all = hal::robot_faults(r.devices);
  out.flags = all;
  if (r.status == hal::HalStatus::EStop || r.devices.estop || hal::has(all, hal::Fault::EStop)) {
    out.code = HANDPLAN_FAULT_ESTOP;
    return out;
  }
  // Latched faults before rejected commands: the lowest set bit of each group.
  for (const hal::FaultFlags group : {hal::kLatchedFaults, hal::kCommandFaults}) {
    const hal::FaultFlags set = all & group;
    if (set != 0) {
      const hal::FaultFlags bit = hal::first_fault(set);
      out.joint = joint_with_fault(r.devices, r.arm_dofs, bit);
      out.code = code_of_fault_bit(bit);
      return out;
    }
  }
  if (r.status == hal::HalStatus::DriverFault || r.status == hal::HalStatus::WrongState ||
      r.status == hal::HalStatus::InvalidArgument) {
    out.code = HANDPLAN_ERR_HAL;  // a device in trouble that names no cause
    return out;
  }
  if (!live.arm_alive || !live.hand_alive) {
    out.code = HANDPLAN_FAULT_HEARTBEAT;
    return out;
  }
  for (int i = 0; i < r.dofs; ++i) {
    if (!std::isfinite(r.q[static_cast<std::size_t>(i)]) || !std::isfinite(r.qd[static_cast<std::size_t>(i)])) {
      out.code = HANDPLAN_FAULT_BAD_MEASUREMENT;
      out.joint = i;
      return out;
    }
  }
  return out;
}

FollowingError following_error(const std::array<double, kMaxDofs>& last_setpoint, const Reading& r) noexcept {
  FollowingError out;
  for (int i = 0; i < r.dofs; ++i) {
    const double e = std::fabs(last_setpoint[static_cast<std::size_t>(i)] - r.q[static_cast<std::size_t>(i)]);
    if (e > out.error) {
      out.error = e;
      out.joint = i;
    }
  }
  return out;
}

Supervision supervise(const Reading& r, const Liveness& live, const std::array<double, kMaxDofs>* last_setpoint,
                      bool watch_following, int over_limit_cycles, const SupervisorLimits& limits) noexcept {
  Supervision out;
  out.fault = detect_fault(r, live);
  if (last_setpoint != nullptr) out.following = following_error(*last_setpoint, r);
  out.over_limit_cycles = over_limit_cycles;
  if (out.fault.code == HANDPLAN_OK && watch_following) {
    out.over_limit_cycles = out.following.error > limits.following_error_limit ? over_limit_cycles + 1 : 0;
    if (out.over_limit_cycles >= limits.following_error_cycles) {
      out.fault.code = HANDPLAN_FAULT_FOLLOWING_ERROR;
      out.fault.joint = out.following.joint;
    }
  }
  return out;
}

bool at_rest(const Reading& r, const Liveness& live, double rest_velocity) noexcept {
  for (int i = 0; i < r.dofs; ++i) {
    const bool fresh = i < r.arm_dofs ? live.arm_fresh : live.hand_fresh;
    if (fresh && std::fabs(r.qd[static_cast<std::size_t>(i)]) > rest_velocity) return false;
  }
  return true;
}

bool command_finite(const std::array<double, kMaxDofs>& setpoint, const std::array<double, kMaxDofs>& feed,
                    int dofs) noexcept {
  for (int i = 0; i < dofs; ++i) {
    if (!std::isfinite(setpoint[static_cast<std::size_t>(i)]) || !std::isfinite(feed[static_cast<std::size_t>(i)])) {
      return false;
    }
  }
  return true;
}

FaultEntry enter_fault(const MotionState& s, handplan_status code) noexcept {
  FaultEntry out;
  out.next = s;
  out.next.fault = code;
  out.next.stop_requested = false;
  out.next.state = HANDPLAN_STATE_STOPPING;
  if (s.motion == Motion::Follow) {
    out.brake = true;
    out.next.motion = Motion::Stop;
  }
  return out;
}

Settled settle(const MotionState& s, bool still) noexcept {
  Settled out;
  out.next = s;
  if (s.fault != HANDPLAN_OK) {
    if (s.state == HANDPLAN_STATE_STOPPING && (s.motion == Motion::Hold || s.trajectory_done) && still) {
      out.next.state = HANDPLAN_STATE_FAULTED;
      out.next.motion = Motion::Hold;
      out.rested = true;
    }
    out.result = s.fault;
  } else if (s.motion == Motion::Hold) {
    out.result = HANDPLAN_OK;
  } else if (s.trajectory_done && still) {
    out.next.state = HANDPLAN_STATE_IDLE;
    out.next.motion = Motion::Hold;
    out.next.stop_requested = false;
    out.result = s.stop_requested ? HANDPLAN_STOPPED : HANDPLAN_OK;
    out.rested = true;
  }
  return out;
}

}  // namespace handplan::firmware
