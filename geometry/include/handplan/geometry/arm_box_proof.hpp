// A proof that every arm configuration in a box of joint values collides with
// the scene whatever the hand does: by interval forward kinematics over the
// box (the same machinery as the self-pair culling, geometry/src/
// interval_kinematics.hpp), some point certainly inside a rigid robot shape
// (one on a frame that no hand DOF moves: the arm's links and the palm) lies,
// for every joint vector of a sub-box, at least kArmBoxProofDepth inside an
// obstacle. The box is split (widest joint first) until every sub-box is so
// covered, or a sub-box's centre is a configuration that no witness point
// covers (then the proof fails: such a box cannot be covered), or the box
// budget runs out (fails too). A proven box holds no configuration the
// checker can accept, for any hand and any padding: the shape and the
// obstacle overlap by 0.1 mm or more, far beyond the narrow phase's rounding.
//
// Witness points of a shape (in its frame): a sphere's centre; nine points
// along a capsule's or a cylinder's axis, ends included; a box's centre and
// corners; a convex hull's vertices and vertex centroid. Obstacles: box,
// sphere, capsule, cylinder (an obstacle hull covers nothing: a conservative
// "not proven"). Allocation-free; about 10 KB of stack.
#pragma once

#include "handplan/geometry/collision_world.hpp"
#include "handplan/geometry/robot_model.hpp"

namespace handplan {

// How deep (m) a witness point's whole reachable box must lie inside an obstacle.
inline constexpr double kArmBoxProofDepth = 1e-4;

struct ArmBoxProof {
  bool proven = false;
  int shape = -1;     // a rigid robot shape inside an obstacle at the box's centre configuration ...
  int obstacle = -1;  // ... and that obstacle (set whenever the centre is covered)
  int boxes = 0;      // interval evaluations spent
};

// lo, hi: the arm's joint values (rad, robot.arm_dofs entries, lo <= hi).
// max_boxes bounds the interval evaluations (the proof fails beyond it).
ArmBoxProof prove_arm_box_collides(const RobotModel& robot, const Scene& scene, const double* lo, const double* hi,
                                   int max_boxes) noexcept;

// Is robot shape `s` rigid, i.e. on a frame whose chain holds no hand DOF?
bool rigid_shape(const RobotModel& robot, int s) noexcept;

}  // namespace handplan
