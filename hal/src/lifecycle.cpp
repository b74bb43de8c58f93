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

const char* transition_name(Transition t) noexcept {
  switch (t) {
    case Transition::Configure: return "configure";
    case Transition::Activate: return "activate";
    case Transition::Deactivate: return "deactivate";
    case Transition::Cleanup: return "cleanup";
    case Transition::Shutdown: return "shutdown";
    case Transition::Recover: return "recover";
  }
  return "unknown";
}

HalStatus next_state(LifecycleState from, Transition t, LifecycleState* to) noexcept {
  if (to == nullptr) return HalStatus::InvalidArgument;
  LifecycleState next = from;
  bool allowed = false;
  switch (t) {
    case Transition::Configure:
      allowed = from == LifecycleState::Unconfigured;
      next = LifecycleState::Inactive;
      break;
    case Transition::Activate:
      allowed = from == LifecycleState::Inactive;
      next = LifecycleState::Active;
      break;
    case Transition::Deactivate:
      allowed = from == LifecycleState::Active;
      next = LifecycleState::Inactive;
      break;
    case Transition::Cleanup:
      allowed = from == LifecycleState::Inactive;
      next = LifecycleState::Unconfigured;
      break;
    case Transition::Shutdown:
      allowed = from != LifecycleState::Finalized;
      next = LifecycleState::Finalized;
      break;
    case Transition::Recover:
      allowed = from == LifecycleState::Fault;
      next = LifecycleState::Unconfigured;
      break;
    default:
      return HalStatus::InvalidArgument;
  }
  if (!allowed) return HalStatus::WrongState;
  *to = next;
  return HalStatus::Ok;
}

}  // namespace handplan::hal
