// Status of every HAL call: what a driver's transition(), read() and write()
// return. Negative values are errors; each code has a name (hal_status_name).
#pragma once

namespace handplan::hal {

enum class HalStatus : int {
  Ok = 0,
  // ---- outcomes that are not errors ------------------------------------------
  NoReply = 1,           // no reply from the device this cycle, within the
                         // communication timeout: read() left the last good
                         // values in place, write() may not have arrived
  // ---- errors ---------------------------------------------------------------
  InvalidArgument = -1,  // null pointer, wrong joint count, incomplete driver table
  WrongState = -2,       // not allowed in the current lifecycle state
  InvalidCommand = -3,   // NaN or infinite value, unknown mode, a finger's joints in different modes
  OutOfLimits = -4,      // a command beyond the joint's position or velocity limits
  DriverFault = -5,      // the device is in Fault: its fault flags say why
  EStop = -6,            // the e-stop input is pressed
};

constexpr const char* hal_status_name(HalStatus s) noexcept {
  switch (s) {
    case HalStatus::Ok: return "ok";
    case HalStatus::NoReply: return "no_reply";
    case HalStatus::InvalidArgument: return "invalid_argument";
    case HalStatus::WrongState: return "wrong_state";
    case HalStatus::InvalidCommand: return "invalid_command";
    case HalStatus::OutOfLimits: return "out_of_limits";
    case HalStatus::DriverFault: return "driver_fault";
    case HalStatus::EStop: return "estop";
  }
  return "unknown_hal_status";
}

constexpr bool is_error(HalStatus s) noexcept { return static_cast<int>(s) < 0; }

// The more severe of two statuses, for calls that combine several devices:
// e-stop > driver fault > other errors > no reply > ok.
constexpr int hal_status_severity(HalStatus s) noexcept {
  switch (s) {
    case HalStatus::Ok: return 0;
    case HalStatus::NoReply: return 1;
    case HalStatus::EStop: return 5;
    case HalStatus::DriverFault: return 4;
    case HalStatus::WrongState:
    case HalStatus::InvalidArgument: return 3;
    case HalStatus::InvalidCommand:
    case HalStatus::OutOfLimits: return 2;
  }
  return 3;
}
constexpr HalStatus worse(HalStatus a, HalStatus b) noexcept {
  return hal_status_severity(b) > hal_status_severity(a) ? b : a;
}

}  // namespace handplan::hal
