// The driver lifecycle, in the spirit of ros2_control's hardware_interface:
// unconfigured -> inactive -> active, plus fault and finalized. Reads are
// allowed when inactive or active, writes only when active. A device enters
// Fault by itself (a latched fault, the e-stop); Recover takes it back to
// Unconfigured, from where it must be configured and activated again.
//
//   Unconfigured --Configure--> Inactive --Activate--> Active
//   Unconfigured <--Cleanup---- Inactive <-Deactivate- Active
//   any state but Finalized --(device error)--> Fault --Recover--> Unconfigured
//   any state but Finalized --Shutdown--> Finalized
#pragma once

#include "handplan/hal/status.hpp"

namespace handplan::hal {

enum class LifecycleState : int { Unconfigured, Inactive, Active, Fault, Finalized };

// The transitions a caller may request (entering Fault is not one of them).
enum class Transition : int { Configure, Activate, Deactivate, Cleanup, Shutdown, Recover };

const char* lifecycle_state_name(LifecycleState s) noexcept;
const char* transition_name(Transition t) noexcept;

inline constexpr bool can_read(LifecycleState s) noexcept {
  return s == LifecycleState::Inactive || s == LifecycleState::Active;
}
inline constexpr bool can_write(LifecycleState s) noexcept { return s == LifecycleState::Active; }
// In Fault a read still fills the state (positions, fault flags) for
// diagnosis, but returns DriverFault.
inline constexpr bool reports_state(LifecycleState s) noexcept {
  return can_read(s) || s == LifecycleState::Fault;
}

// The state `t` leads to from `from`. Ok and *to set, or WrongState (the
// transition is not allowed there; *to untouched). InvalidArgument for a null
// `to` or an unknown transition.
HalStatus next_state(LifecycleState from, Transition t, LifecycleState* to) noexcept;

// A device's lifecycle state machine, for driver implementations to embed.
class Lifecycle {
 public:
  LifecycleState state() const noexcept { return state_; }
  // Applies an allowed transition; WrongState (state unchanged) otherwise.
  HalStatus request(Transition t) noexcept { return next_state(state_, t, &state_); }
  // The device failed: Fault from any state but Finalized.
  void enter_fault() noexcept {
    if (state_ != LifecycleState::Finalized) state_ = LifecycleState::Fault;
  }

 private:
  LifecycleState state_ = LifecycleState::Unconfigured;
};

}  // namespace handplan::hal
