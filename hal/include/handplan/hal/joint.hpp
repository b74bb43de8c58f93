// Per-joint state, command and limits: the plain structs every driver reads
// and writes. Angles in rad, velocities in rad/s, efforts in N m.
#pragma once

#include <cstdint>

#include "handplan/hal/faults.hpp"
#include "handplan/hal/status.hpp"

namespace handplan::hal {

// What a joint's drive does with its setpoint.
enum class ControlMode : std::uint8_t {
  Off = 0,        // no torque; brakes to standstill, then holds (the arm's brakes, the hand's gears)
  Position = 1,   // stiff position servo on position + velocity feed-forward
  Impedance = 2,  // compliant position servo (the SAH's impedance controller): lower stiffness
};

constexpr const char* control_mode_name(ControlMode m) noexcept {
  switch (m) {
    case ControlMode::Off: return "off";
    case ControlMode::Position: return "position";
    case ControlMode::Impedance: return "impedance";
  }
  return "unknown_mode";
}
constexpr bool valid_mode(ControlMode m) noexcept {
  return m == ControlMode::Off || m == ControlMode::Position || m == ControlMode::Impedance;
}

struct JointState {
  double position = 0.0;     // rad (measured)
  double velocity = 0.0;     // rad/s
  double effort = 0.0;       // N m (joint torque)
  double current = 0.0;      // A (motor current)
  double temperature = 0.0;  // deg C (motor)
  FaultFlags faults = 0;
};

struct JointCommand {
  double position = 0.0;     // rad, setpoint
  double velocity = 0.0;     // rad/s, feed-forward (the setpoint's rate)
  ControlMode mode = ControlMode::Off;
};

struct JointLimits {
  double lower = 0.0;          // rad
  double upper = 0.0;          // rad
  double velocity = 0.0;       // rad/s
  double acceleration = 0.0;   // rad/s^2
  double effort = 0.0;         // N m
  double current = 0.0;        // A: over-current trips above it
  double temperature = 0.0;    // deg C: over-temperature trips above it
};

// Tolerance on position limits for commands (rad): a setpoint this close
// outside the range is accepted (planned paths end exactly on the bounds).
inline constexpr double kPositionLimitTolerance = 1e-9;

// The check every driver applies to a joint command before accepting it:
// InvalidCommand (setting Fault::InvalidCommand in *flags) for NaN/inf or an
// unknown mode; OutOfLimits (Fault::PositionLimit) for a position outside
// [lower, upper] or a feed-forward beyond the velocity limit; Ok otherwise.
HalStatus validate_joint_command(const JointCommand& cmd, const JointLimits& limits, FaultFlags* flags) noexcept;

}  // namespace handplan::hal
