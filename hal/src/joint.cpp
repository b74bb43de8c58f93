#include "handplan/hal/joint.hpp"

#include <cmath>

namespace handplan::hal {

HalStatus validate_joint_command(const JointCommand& cmd, const JointLimits& limits, FaultFlags* flags) noexcept {
  FaultFlags f = 0;
  HalStatus st = HalStatus::Ok;
  if (!std::isfinite(cmd.position) || !std::isfinite(cmd.velocity) || !valid_mode(cmd.mode)) {
    f |= bit(Fault::InvalidCommand);
    st = HalStatus::InvalidCommand;
  } else if (cmd.position < limits.lower - kPositionLimitTolerance ||
             cmd.position > limits.upper + kPositionLimitTolerance ||
             std::fabs(cmd.velocity) > limits.velocity) {
    f |= bit(Fault::PositionLimit);
    st = HalStatus::OutOfLimits;
  }
  if (flags != nullptr) *flags = f;
  return st;
}

}  // namespace handplan::hal
