#include "handplan/hal/devices.hpp"
#include "handplan/hal/sah_hand.hpp"

namespace handplan::hal {

namespace {
constexpr const char* kDofNames[kHandDofs] = {
    "thumb_rotation",   "thumb_abduction", "thumb_proximal", "thumb_medial", "index_abduction",
    "index_proximal",   "index_medial",    "middle_abduction", "middle_proximal", "middle_medial",
    "ring_abduction",   "ring_proximal",   "ring_medial"};
constexpr const char* kJointNames[kHandJoints] = {
    "thumb_rotation",  "thumb_abduction", "thumb_proximal", "thumb_medial",     "thumb_distal",
    "index_abduction", "index_proximal",  "index_medial",   "index_distal",     "middle_abduction",
    "middle_proximal", "middle_medial",   "middle_distal",  "ring_abduction",   "ring_proximal",
    "ring_medial",     "ring_distal"};
}  // namespace

const char* finger_name(Finger f) noexcept {
  switch (f) {
    case Finger::Thumb: return "thumb";
    case Finger::Index: return "index";
    case Finger::Middle: return "middle";
    case Finger::Ring: return "ring";
  }
  return "?";
}

const char* hand_dof_name(int dof) noexcept { return dof >= 0 && dof < kHandDofs ? kDofNames[dof] : "?"; }
const char* hand_joint_name(int joint) noexcept {
  return joint >= 0 && joint < kHandJoints ? kJointNames[joint] : "?";
}

void hand_joints_from_dofs(const double* dofs, double* joints) noexcept {
  for (int j = 0; j < kHandJoints; ++j) {
    const double v = dofs[joint_dof(j)];
    joints[j] = joint_is_distal(j) ? kDistalCoupling * v : v;
  }
}

void set_finger(HandCommand& cmd, Finger f, bool enabled, ControlMode mode) noexcept {
  cmd.finger_enabled[static_cast<std::size_t>(f)] = enabled;
  const int first = finger_first_dof(f);
  for (int k = 0; k < finger_dof_count(f); ++k) cmd.joints[static_cast<std::size_t>(first + k)].mode = mode;
}

void hand_joint_positions(const HandState& s, std::array<double, kHandJoints>& joints) noexcept {
  double dofs[kHandDofs];
  for (int i = 0; i < kHandDofs; ++i) dofs[i] = s.joints[static_cast<std::size_t>(i)].position;
  hand_joints_from_dofs(dofs, joints.data());
}

HalStatus validate_hand_command(const HandCommand& cmd, const std::array<JointLimits, kMaxDeviceJoints>& limits,
                                std::array<FaultFlags, kHandDofs>& flags) noexcept {
  HalStatus worst = HalStatus::Ok;
  for (int i = 0; i < kHandDofs; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const HalStatus st = validate_joint_command(cmd.joints[k], limits[k], &flags[k]);
    worst = worse(worst, st);
  }
  // One controller per finger: its joints share one mode.
  for (int f = 0; f < kFingerCount; ++f) {
    const Finger finger = static_cast<Finger>(f);
    const int first = finger_first_dof(finger);
    const ControlMode mode = cmd.joints[static_cast<std::size_t>(first)].mode;
    for (int k = 1; k < finger_dof_count(finger); ++k) {
      const auto j = static_cast<std::size_t>(first + k);
      if (cmd.joints[j].mode != mode) {
        for (int m = 0; m < finger_dof_count(finger); ++m) {
          flags[static_cast<std::size_t>(first + m)] |= bit(Fault::InvalidCommand);
        }
        worst = worse(worst, HalStatus::InvalidCommand);
        break;
      }
    }
  }
  return worst;
}

}  // namespace handplan::hal
