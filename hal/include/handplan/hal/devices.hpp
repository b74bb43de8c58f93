// The two drivers' state and command records: the arm's joints and the SAH.
// One record per device per cycle; fixed sizes, no heap.
#pragma once

#include <array>
#include <cstdint>

#include "handplan/config/capacities.hpp"
#include "handplan/hal/joint.hpp"
#include "handplan/hal/lifecycle.hpp"
#include "handplan/hal/sah_hand.hpp"

namespace handplan::hal {

// Largest joint count of one device (the hand's 13 DOF).
inline constexpr int kMaxDeviceJoints = kHandDofs > kMaxArmJoints ? kHandDofs : kMaxArmJoints;

// What every device reports beside its joints.
struct DeviceStatus {
  LifecycleState lifecycle = LifecycleState::Unconfigured;
  FaultFlags faults = 0;        // device-wide causes OR'ed with every joint's
  std::uint32_t heartbeat = 0;  // the device's own counter: +1 per device cycle; restarts at 0 after a reset
  std::uint64_t stamp = 0;      // device cycle at which the values were measured
  bool estop = false;           // the device sees its power cut by the e-stop
};

// Static facts about a device, for the controller to check against its robot.
struct DeviceInfo {
  int joint_count = 0;
  std::array<JointLimits, kMaxDeviceJoints> limits{};
  int watchdog_cycles = 0;      // the device stops if the command heartbeat stalls this long
  int comm_timeout_cycles = 0;  // the host side faults after this many cycles without a reply
};

// ---- arm ---------------------------------------------------------------------
struct ArmState {
  int joint_count = 0;
  std::array<JointState, kMaxArmJoints> joints{};
  DeviceStatus device;
};

struct ArmCommand {
  int joint_count = 0;             // must equal the device's joint count
  std::array<JointCommand, kMaxArmJoints> joints{};
  std::uint32_t heartbeat = 0;     // the controller's counter: change it every cycle
};

// ---- SAH hand ----------------------------------------------------------------
struct FingerState {
  bool enabled = false;
  ControlMode mode = ControlMode::Off;
};

struct HandState {
  std::array<JointState, kHandDofs> joints{};        // the 13 DOF (HandDof order)
  std::array<FingerState, kFingerCount> fingers{};
  DeviceStatus device;
};

// A finger's controller mode is the mode of its joints: all of a finger's
// joints must carry the same mode (the SAH runs one controller per finger),
// else the write is rejected with InvalidCommand. A disabled finger ignores
// its joints' commands and holds (mode reported Off).
struct HandCommand {
  std::array<JointCommand, kHandDofs> joints{};
  std::array<bool, kFingerCount> finger_enabled{};
  std::uint32_t heartbeat = 0;
};

// Sets every joint of finger `f` to `mode` (and enables or disables it).
void set_finger(HandCommand& cmd, Finger f, bool enabled, ControlMode mode) noexcept;
// The 17 joint angles of a hand state (distal = medial).
void hand_joint_positions(const HandState& s, std::array<double, kHandJoints>& joints) noexcept;
// Checks a hand command against the finger rule and every joint's limits (as
// validate_joint_command); per-joint flags land in flags[13].
HalStatus validate_hand_command(const HandCommand& cmd, const std::array<JointLimits, kMaxDeviceJoints>& limits,
                                std::array<FaultFlags, kHandDofs>& flags) noexcept;

}  // namespace handplan::hal
