#include "handplan/hal/lifecycle.hpp"

namespace handplan::hal {

const char* lifecycle_state_name(LifecycleState s) noexcept {
  switch (s) {
    case LifecycleState::Unconfigured: return "unconfigured";
    case LifecycleState::Inactive: return "inactive";
    case LifecycleState::Active: return "active";
    case LifecycleState::Fault: return "fault";
    case LifecycleState::Finalized: return "finalized";
  }
  return "unknown";
}

}  // namespace handplan::hal
