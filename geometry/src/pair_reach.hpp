// Which self-collision pairs can ever meet (private to geometry/src): proofs,
// by interval arithmetic over the joint ranges on the kinematic tree, that
// two shapes' broad-phase capsules, or the shapes themselves, stay apart in
// every configuration. A pair so proven is always answered "free" by
// CollisionWorld::pair_free (by the capsule test, or by the narrow phase),
// so skipping it changes no verdict. See docs/PERFORMANCE.md.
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

// The same proof for the shapes themselves (shape a inflated by `pad`), for
// pairs whose bound capsules do meet (a finger's distal and proximal links
// across the medial one): false only when it is proven that in every joint
// vector within the widened ranges the shapes are apart by more than
// 1e-6 of their reach (the narrow phase then answers "apart": it is tight
// beyond 1e-7, docs/COLLISION.md) plus kCullDistanceSlack. Each box of the
// branch and bound takes the separating direction the narrow phase finds at
// its centre and bounds both shapes' support along it over the whole box by
// interval kinematics. Only for pairs moved by at most `max_dofs` DOFs (the
// boxes needed grow as a power of the DOFs) and shapes with a finite core
// (hulls, boxes, capsules, spheres); else, out of budget, or a contact
// found: true.
bool shapes_may_meet(const RobotModel& robot, int a, int b, double pad, int max_dofs, int max_boxes) noexcept;


}  // namespace handplan::detail
