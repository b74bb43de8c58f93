// The devices' lifecycle (bring_up.hpp).
#include "bring_up.hpp"

namespace handplan::firmware {

hal::HalStatus bring_up(hal::RobotHal& devices) noexcept {
  const hal::LifecycleState arm = devices.arm.lifecycle(devices.arm.self);
  const hal::LifecycleState hand = devices.hand.lifecycle(devices.hand.self);
  hal::HalStatus st = hal::HalStatus::Ok;
  if (arm == hal::LifecycleState::Unconfigured) st = hal::worse(st, devices.arm.transition(devices.arm.self, hal::Transition::Configure));
  if (hand == hal::LifecycleState::Unconfigured) st = hal::worse(st, devices.hand.transition(devices.hand.self, hal::Transition::Configure));
  if (is_error(st)) return st;
  if (devices.arm.lifecycle(devices.arm.self) == hal::LifecycleState::Inactive) {
    st = hal::worse(st, devices.arm.transition(devices.arm.self, hal::Transition::Activate));
  }
  if (devices.hand.lifecycle(devices.hand.self) == hal::LifecycleState::Inactive) {
    st = hal::worse(st, devices.hand.transition(devices.hand.self, hal::Transition::Activate));
  }
  if (is_error(st)) return st;
  const bool active = devices.arm.lifecycle(devices.arm.self) == hal::LifecycleState::Active &&
                      devices.hand.lifecycle(devices.hand.self) == hal::LifecycleState::Active;
  return active ? hal::HalStatus::Ok : hal::HalStatus::WrongState;
}

hal::HalStatus recover_devices(hal::RobotHal& devices) noexcept {
  if (devices.arm.lifecycle(devices.arm.self) == hal::LifecycleState::Fault) {
    devices.arm.transition(devices.arm.self, hal::Transition::Recover);
  }
  if (devices.hand.lifecycle(devices.hand.self) == hal::LifecycleState::Fault) {
    devices.hand.transition(devices.hand.self, hal::Transition::Recover);
  }
  return bring_up(devices);
}

hal::HalStatus read_devices(hal::RobotHal& devices, Reading& r) noexcept {
  r.status = hal::robot_read(devices, &r.devices);
  hal::gather_positions(r.devices, r.q.data(), r.dofs);
  hal::gather_velocities(r.devices, r.qd.data(), r.dofs);
  return r.status;
}

hal::HalStatus first_read(hal::RobotHal& devices, Reading& r, Heartbeats& beats) noexcept {
  const hal::HalStatus st = read_devices(devices, r);
  beats.arm.reset(r.devices.arm.device.heartbeat);
  beats.hand.reset(r.devices.hand.device.heartbeat);
  return st;
}

}  // namespace handplan::firmware
