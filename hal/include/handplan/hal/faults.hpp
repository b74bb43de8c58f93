// Fault flags: one bit per cause, reported per joint (JointState::faults) and
// per device (DeviceStatus::faults, the OR of its joints' plus device-wide
// causes). Each injected fault kind of the SIL mock maps to its own bit.
#pragma once

#include <cstdint>

namespace handplan::hal {

using FaultFlags = std::uint32_t;

enum class Fault : FaultFlags {
  // Latched faults: the device enters Fault and stops (brakes to standstill at
  // its acceleration limit, then holds) until Recover.
  CommLost = 1u << 0,         // no reply for longer than the communication timeout (host side)
  Watchdog = 1u << 1,         // the device saw no new command heartbeat within its watchdog period
  Stall = 1u << 2,            // commanded away from where it is, and not moving (a stuck joint)
  EncoderJump = 1u << 3,      // an implausible position change between two readings
  OverCurrent = 1u << 4,      // motor current beyond its limit
  OverTemperature = 1u << 5,  // motor temperature beyond its limit
  DriverReset = 1u << 6,      // the device restarted and lost its configuration
  EStop = 1u << 7,            // the e-stop input cut the power
  Contact = 1u << 8,          // the executed state is in collision (SIL mock: collision world)
  // Rejected commands: the device stays Active and holds its last accepted
  // setpoint; the bit stays set until the next accepted command.
  InvalidCommand = 1u << 16,  // NaN / infinite value, unknown mode, inconsistent finger modes
  PositionLimit = 1u << 17,   // a commanded position or velocity beyond the joint's limits
};

inline constexpr FaultFlags kLatchedFaults = (1u << 16) - 1u;
inline constexpr FaultFlags kCommandFaults = ~kLatchedFaults;

constexpr FaultFlags bit(Fault f) noexcept { return static_cast<FaultFlags>(f); }
constexpr bool has(FaultFlags flags, Fault f) noexcept { return (flags & bit(f)) != 0; }

constexpr const char* fault_name(Fault f) noexcept {
  switch (f) {
    case Fault::CommLost: return "comm_lost";
    case Fault::Watchdog: return "watchdog";
    case Fault::Stall: return "stall";
    case Fault::EncoderJump: return "encoder_jump";
    case Fault::OverCurrent: return "over_current";
    case Fault::OverTemperature: return "over_temperature";
    case Fault::DriverReset: return "driver_reset";
    case Fault::EStop: return "estop";
    case Fault::Contact: return "contact";
    case Fault::InvalidCommand: return "invalid_command";
    case Fault::PositionLimit: return "position_limit";
  }
  return "unknown_fault";
}

// The lowest set bit of `flags` (latched faults come first), or 0.
constexpr FaultFlags first_fault(FaultFlags flags) noexcept { return flags & (~flags + 1u); }

// Name of the first fault in `flags` ("none" for 0).
constexpr const char* first_fault_name(FaultFlags flags) noexcept {
  return flags == 0 ? "none" : fault_name(static_cast<Fault>(first_fault(flags)));
}

}  // namespace handplan::hal
