// Forward kinematics of the whole tree (arm, palm, thumb and three fingers):
// world poses of every frame, allocation-free. Frames are stored parents
// first, so one pass in index order suffices.
#pragma once

#include <array>

#include "handplan/geometry/robot_model.hpp"

namespace handplan {

struct FramePoses {
  std::array<Pose, kMaxFrames> world{};
  int count = 0;
};

// Modified DH (Craig): RotX(alpha) TransX(a) RotZ(theta) TransZ(d), from the
// cosines and sines of alpha and theta.
inline Pose modified_dh(double ca, double sa, double ct, double st, double a, double d) noexcept {
  Pose dh;
  dh.R << ct, -st, 0.0,
          st * ca, ct * ca, -sa,
          st * sa, ct * sa, ca;
  dh.t = Vec3(a, -sa * d, ca * d);
  return dh;
}

// The pose of frame `f` in its parent for joint value q (rad) of its DOF.
Pose frame_local_pose(const FrameModel& f, double q) noexcept;

// World poses of every frame for the configuration q (rad, handplan's
// convention, robot.dof_count entries).
void forward_kinematics(const RobotModel& robot, const DofVector& q, FramePoses& out) noexcept;

// The same, recomputing only frames at or after `first_changed` (a frame index):
// frames before it keep their poses from `out`. The planner uses it when only
// the hand changes (the arm frames come first).
void forward_kinematics_from(const RobotModel& robot, const DofVector& q, int first_changed,
                             FramePoses& out) noexcept;

}  // namespace handplan
