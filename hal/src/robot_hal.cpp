#include "handplan/hal/robot_hal.hpp"

namespace handplan::hal {

HalStatus robot_transition(RobotHal& hal, Transition t) noexcept {
  if (!hal.valid()) return HalStatus::InvalidArgument;
  const HalStatus a = hal.arm.transition(hal.arm.self, t);
  if (is_error(a) && t != Transition::Shutdown) return a;
  const HalStatus h = hal.hand.transition(hal.hand.self, t);
  return worse(a, h);
}

HalStatus robot_read(RobotHal& hal, RobotState* out) noexcept {
  if (!hal.valid() || out == nullptr) return HalStatus::InvalidArgument;
  bool pressed = false;
  out->estop_status = hal.estop.read(hal.estop.self, &pressed);
  // A failed e-stop read counts as pressed: the safe reading.
  out->estop = pressed || is_error(out->estop_status);
  out->arm_status = hal.arm.read(hal.arm.self, &out->arm);
  out->hand_status = hal.hand.read(hal.hand.self, &out->hand);
  HalStatus st = worse(out->arm_status, out->hand_status);
  st = worse(st, out->estop_status);
  if (out->estop) st = worse(st, HalStatus::EStop);
  return st;
}

HalStatus robot_write(RobotHal& hal, const RobotCommand* cmd) noexcept {
  if (!hal.valid() || cmd == nullptr) return HalStatus::InvalidArgument;
  const HalStatus a = hal.arm.write(hal.arm.self, &cmd->arm);
  const HalStatus h = hal.hand.write(hal.hand.self, &cmd->hand);
  return worse(a, h);
}

HalStatus robot_info(const RobotHal& hal, DeviceInfo* arm, DeviceInfo* hand) noexcept {
  if (!hal.valid() || arm == nullptr || hand == nullptr) return HalStatus::InvalidArgument;
  const HalStatus a = hal.arm.info(hal.arm.self, arm);
  const HalStatus h = hal.hand.info(hal.hand.self, hand);
  if (is_error(a) || is_error(h)) return worse(a, h);
  if (arm->joint_count < 0 || arm->joint_count > kMaxArmJoints || hand->joint_count != kHandDofs) {
    return HalStatus::InvalidArgument;
  }
  return HalStatus::Ok;
}

bool gather_positions(const RobotState& s, double* q, int n) noexcept {
  if (q == nullptr || n != robot_dof_count(s)) return false;
  const int na = s.arm.joint_count;
  for (int i = 0; i < na; ++i) q[i] = s.arm.joints[static_cast<std::size_t>(i)].position;
  for (int i = 0; i < kHandDofs; ++i) q[na + i] = s.hand.joints[static_cast<std::size_t>(i)].position;
  return true;
}

bool gather_velocities(const RobotState& s, double* qd, int n) noexcept {
  if (qd == nullptr || n != robot_dof_count(s)) return false;
  const int na = s.arm.joint_count;
  for (int i = 0; i < na; ++i) qd[i] = s.arm.joints[static_cast<std::size_t>(i)].velocity;
  for (int i = 0; i < kHandDofs; ++i) qd[na + i] = s.hand.joints[static_cast<std::size_t>(i)].velocity;
  return true;
}

bool set_robot_command(RobotCommand* cmd, int arm_joints, const double* q, const double* qd, int n,
                       ControlMode mode) noexcept {
  if (cmd == nullptr || q == nullptr || arm_joints < 0 || arm_joints > kMaxArmJoints ||
      n != arm_joints + kHandDofs) {
    return false;
  }
  cmd->arm.joint_count = arm_joints;
  for (int i = 0; i < n; ++i) {
    JointCommand& j = i < arm_joints ? cmd->arm.joints[static_cast<std::size_t>(i)]
                                     : cmd->hand.joints[static_cast<std::size_t>(i - arm_joints)];
    j.position = q[i];
    j.velocity = qd != nullptr ? qd[i] : 0.0;
    j.mode = mode;
  }
  for (auto& e : cmd->hand.finger_enabled) e = true;
  ++cmd->arm.heartbeat;
  ++cmd->hand.heartbeat;
  return true;
}

}  // namespace handplan::hal
