// The Schunk Anthropomorphic Hand's structure: a thumb with an extra base
// joint (thumb_rotation, in the palm) and three fingers (index, middle, ring);
// 13 actuated DOF, 17 joints: each finger's distal joint follows its medial
// joint 1:1. DOF order as docs/FORMATS.md defines it (the planner's hand order).
#pragma once

#include <array>

#include "handplan/config/capacities.hpp"

namespace handplan::hal {

enum class Finger : int { Thumb = 0, Index = 1, Middle = 2, Ring = 3 };
inline constexpr int kFingerCount = 4;

// The 13 actuated DOF.
enum class HandDof : int {
  ThumbRotation = 0, ThumbAbduction, ThumbProximal, ThumbMedial,
  IndexAbduction, IndexProximal, IndexMedial,
  MiddleAbduction, MiddleProximal, MiddleMedial,
  RingAbduction, RingProximal, RingMedial,
};
static_assert(static_cast<int>(HandDof::RingMedial) + 1 == kHandDofs, "13 hand DOF");

// The 17 joints, finger by finger, base to tip.
enum class HandJoint : int {
  ThumbRotation = 0, ThumbAbduction, ThumbProximal, ThumbMedial, ThumbDistal,
  IndexAbduction, IndexProximal, IndexMedial, IndexDistal,
  MiddleAbduction, MiddleProximal, MiddleMedial, MiddleDistal,
  RingAbduction, RingProximal, RingMedial, RingDistal,
};
static_assert(static_cast<int>(HandJoint::RingDistal) + 1 == kHandJoints, "17 hand joints");

// The distal joint's angle per radian of its medial joint.
inline constexpr double kDistalCoupling = 1.0;

// First DOF of a finger and how many it has (thumb 4, the others 3).
constexpr int finger_first_dof(Finger f) noexcept {
  return f == Finger::Thumb ? 0 : 4 + 3 * (static_cast<int>(f) - 1);
}
constexpr int finger_dof_count(Finger f) noexcept { return f == Finger::Thumb ? 4 : 3; }
// The finger a DOF (0..12) belongs to.
constexpr Finger dof_finger(int dof) noexcept {
  return dof < 4 ? Finger::Thumb : static_cast<Finger>(1 + (dof - 4) / 3);
}
// First joint of a finger (0, 5, 9, 13) and its joint count (thumb 5, others 4).
constexpr int finger_first_joint(Finger f) noexcept {
  return f == Finger::Thumb ? 0 : 5 + 4 * (static_cast<int>(f) - 1);
}
constexpr int finger_joint_count(Finger f) noexcept { return finger_dof_count(f) + 1; }
// The DOF that drives a joint (0..16): itself, or the medial DOF for a distal joint.
constexpr int joint_dof(int joint) noexcept {
  const Finger f = joint < 5 ? Finger::Thumb : static_cast<Finger>(1 + (joint - 5) / 4);
  const int k = joint - finger_first_joint(f);                 // 0 .. joint count - 1
  const int last = finger_dof_count(f) - 1;                     // the medial DOF
  return finger_first_dof(f) + (k > last ? last : k);
}
constexpr bool joint_is_distal(int joint) noexcept {
  return joint == static_cast<int>(HandJoint::ThumbDistal) || joint == static_cast<int>(HandJoint::IndexDistal) ||
         joint == static_cast<int>(HandJoint::MiddleDistal) || joint == static_cast<int>(HandJoint::RingDistal);
}

const char* finger_name(Finger f) noexcept;
const char* hand_dof_name(int dof) noexcept;      // "thumb_rotation", ... ("?" out of range)
const char* hand_joint_name(int joint) noexcept;  // "thumb_rotation", ..., "ring_distal"

// The 17 joint angles of 13 DOF values (distal = kDistalCoupling * medial).
void hand_joints_from_dofs(const double* dofs, double* joints) noexcept;

}  // namespace handplan::hal
