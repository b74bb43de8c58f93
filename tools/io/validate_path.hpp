// An independent dense re-check of a path in joint space: used by
// `handplan validate` and by the tests. It does not use the planner's local
// planner: it interpolates each segment linearly in joint values so that no
// DOF moves more than `resolution` (normalized units) between samples, and
// checks joint ranges, self-collision and the scene with the robot's real
// (unpadded) shapes. Why unpadded: the planner checks the padded robot at its
// edge resolution; between two of its samples the hand moves less than the
// padding, so the real shapes stay clear. See docs/PLANNER.md.
#pragma once

#include <string>
#include <vector>

#include "handplan/geometry/collision_world.hpp"

namespace handplan::io {

inline constexpr double kValidateResolution = 0.002;

struct PathCheck {
  bool valid = true;
  int bad_segment = -1;      // first segment (i -> i+1) with a bad sample
  double bad_t = 0.0;        // where on it (0..1)
  std::string reason;        // "out of range: ...", "collision: a vs b (scene)"
  long samples = 0;
};

PathCheck validate_path(const RobotModel& robot, const Scene& scene, const std::vector<DofVector>& path,
                        double resolution = kValidateResolution);

}  // namespace handplan::io
