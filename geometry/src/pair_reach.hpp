// Which self-collision pairs can ever meet (private to geometry/src): a
// proof, by interval arithmetic over the joint ranges on the kinematic tree,
// that two shapes' broad-phase capsules stay apart in every configuration.
// A pair so proven is always answered "free" by the capsule test of
// CollisionWorld::pair_free, so skipping it changes no verdict. See
// docs/PERFORMANCE.md.
#pragma once

#include "handplan/geometry/robot_model.hpp"

namespace handplan::detail {

// Joint ranges the proof covers: each DOF's [lower, upper] widened by this
// (rad). CollisionWorld uses the culled pair lists only for configurations
// inside these widened ranges.
inline constexpr double kCullRangeSlack = 1e-6;
// The proof's distance slack (m), far above the rounding of either side.
inline constexpr double kCullDistanceSlack = 1e-9;

// False only when it is proven that, for every joint vector within the
// widened ranges, the bound capsules of robot shapes `a` and `b` are farther
// apart than their radii + `pad` + kCullDistanceSlack. Branch and bound over
// the DOFs of the two frame chains below their common ancestor, at most
// `max_boxes` interval evaluations; out of budget, or a configuration found
// where the capsules do meet: true.
bool capsules_may_meet(const RobotModel& robot, int a, int b, double pad, int max_boxes) noexcept;


}  // namespace handplan::detail
