// A board stub in place of the SIL mock: the peer of a real board's drivers
// (a fieldbus arm driver, the SAH's), filling the same hal/ driver tables.
// Its joints follow their position setpoints exactly (an ideal servo), it
// never faults and its e-stop is never pressed. It serves the mock-free size
// check of the image (stm32h743.ld, docs/FIRMWARE.md): that image is linked,
// not run.
#include "image_devices.hpp"

namespace handplan::board {
namespace {

// One device of `Joints` joints: the lifecycle, the heartbeat, the setpoints.
template <int Joints>
class IdealServo {
 public:
  void init(const RobotModel& robot, int first_dof, const double* start) noexcept {
    for (int j = 0; j < Joints; ++j) {
      const auto k = static_cast<std::size_t>(j);
      const DofModel& d = robot.dofs[static_cast<std::size_t>(first_dof + j)];
      limits_[k].lower = d.lower;
      limits_[k].upper = d.upper;
      limits_[k].velocity = 10.0;
      limits_[k].acceleration = 100.0;
      limits_[k].effort = 100.0;
      limits_[k].current = 10.0;
      limits_[k].temperature = 80.0;
      position_[k] = start[first_dof + j];
    }
  }
  hal::HalStatus transition(hal::Transition t) noexcept { return lifecycle_.request(t); }
  hal::LifecycleState lifecycle() const noexcept { return lifecycle_.state(); }
  hal::HalStatus info(hal::DeviceInfo* out) const noexcept {
    if (out == nullptr) return hal::HalStatus::InvalidArgument;
    *out = hal::DeviceInfo{};
    out->joint_count = Joints;
    for (int j = 0; j < Joints; ++j) out->limits[static_cast<std::size_t>(j)] = limits_[static_cast<std::size_t>(j)];
    out->watchdog_cycles = 10;
    out->comm_timeout_cycles = 10;
    return hal::HalStatus::Ok;
  }
  template <class State>
  void fill(State& out, std::array<hal::JointState, static_cast<std::size_t>(Joints)>& joints) noexcept {
    for (int j = 0; j < Joints; ++j) {
      const auto k = static_cast<std::size_t>(j);
      joints[k] = hal::JointState{};
      joints[k].position = position_[k];
      joints[k].velocity = velocity_[k];
    }
    out.device.lifecycle = lifecycle_.state();
    out.device.heartbeat = ++heartbeat_;
    out.device.stamp = heartbeat_;
  }
  hal::HalStatus follow(const hal::JointCommand* joints) noexcept {
    if (lifecycle_.state() != hal::LifecycleState::Active) return hal::HalStatus::WrongState;
    for (int j = 0; j < Joints; ++j) {
      const auto k = static_cast<std::size_t>(j);
      position_[k] = joints[k].position;
      velocity_[k] = joints[k].velocity;
    }
    return hal::HalStatus::Ok;
  }

 private:
  hal::Lifecycle lifecycle_;
  std::array<hal::JointLimits, static_cast<std::size_t>(Joints)> limits_{};
  std::array<double, static_cast<std::size_t>(Joints)> position_{}, velocity_{};
  std::uint32_t heartbeat_ = 0;
};

class StubArm : public IdealServo<kMaxArmJoints> {
 public:
  int joint_count = 0;
  hal::HalStatus read(hal::ArmState* out) noexcept {
    if (out == nullptr) return hal::HalStatus::InvalidArgument;
    out->joint_count = joint_count;
    fill(*out, out->joints);
    return hal::HalStatus::Ok;
  }
  hal::HalStatus write(const hal::ArmCommand* cmd) noexcept {
    if (cmd == nullptr || cmd->joint_count != joint_count) return hal::HalStatus::InvalidArgument;
    return follow(cmd->joints.data());
  }
};

class StubHand : public IdealServo<kHandDofs> {
 public:
  hal::HalStatus read(hal::HandState* out) noexcept {
    if (out == nullptr) return hal::HalStatus::InvalidArgument;
    fill(*out, out->joints);
    for (auto& f : out->fingers) f = hal::FingerState{true, hal::ControlMode::Position};
    return hal::HalStatus::Ok;
  }
  hal::HalStatus write(const hal::HandCommand* cmd) noexcept {
    if (cmd == nullptr) return hal::HalStatus::InvalidArgument;
    return follow(cmd->joints.data());
  }
};

struct StubEStop {
  hal::HalStatus read_estop(bool* pressed) const noexcept {
    if (pressed == nullptr) return hal::HalStatus::InvalidArgument;
    *pressed = false;
    return hal::HalStatus::Ok;
  }
};

StubArm g_arm;
StubHand g_hand;
StubEStop g_estop;

}  // namespace

Status make_devices(const RobotModel& robot, const double* start, int dof_count, hal::RobotHal* hal,
                    double* period, const char** failed) noexcept {
  if (start == nullptr || robot.arm_dofs != kMaxArmJoints || dof_count != robot.arm_dofs + kHandDofs) {
    *failed = "board stub (the arm's joint count)";
    return Status::InvalidArgument;
  }
  g_arm.joint_count = robot.arm_dofs;
  g_arm.init(robot, 0, start);
  g_hand.init(robot, robot.arm_dofs, start);
  hal->arm = hal::make_arm_driver_table(g_arm);
  hal->hand = hal::make_hand_driver_table(g_hand);
  hal->estop = hal::make_estop_input(g_estop);
  *period = 1e-3;
  *failed = nullptr;
  return Status::Ok;
}

bool step_devices() noexcept { return true; }

}  // namespace handplan::board
