// The driver lifecycle, in the spirit of ros2_control's hardware_interface:
// unconfigured -> inactive -> active, plus fault and finalized. Reads are
// allowed when inactive or active, writes only when active.
#pragma once

namespace handplan::hal {

enum class LifecycleState : int { Unconfigured, Inactive, Active, Fault, Finalized };

const char* lifecycle_state_name(LifecycleState s) noexcept;

inline constexpr bool can_read(LifecycleState s) noexcept {
  return s == LifecycleState::Inactive || s == LifecycleState::Active;
}
inline constexpr bool can_write(LifecycleState s) noexcept { return s == LifecycleState::Active; }

}  // namespace handplan::hal
