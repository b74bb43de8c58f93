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
#include "robot_io.hpp"

namespace handplan::io {

inline constexpr double kValidateResolution = 0.002;

// The default resolution for a robot: kValidateResolution scaled like the
// robot's own default edge resolution against the paper's (0.01), never
// coarser. sah_arm3: 0.002 (a fingertip moves at most ~2 mm per sample);
// sah_tx90 (edge resolution 0.0015, docs/ROBOTS.md): 0.0003, about the same
// metres per sample on its 540-degree joints. The scenario's own planner block
// does not change it: a coarse planner must not make its check coarser.
double default_validate_resolution(const RobotInfo& robot);

struct PathCheck {
  bool valid = true;
  int bad_segment = -1;      // first segment (i -> i+1) with a bad sample
  double bad_t = 0.0;        // where on it (0..1)
  std::string reason;        // "out of range: ...", "collision: a vs b (scene)"
  long samples = 0;
  Contact contact;           // the pair that collided (kind None for a range violation)
};

PathCheck validate_path(const RobotModel& robot, const Scene& scene, const std::vector<DofVector>& path,
                        double resolution = kValidateResolution);

}  // namespace handplan::io
