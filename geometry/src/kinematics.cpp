#include "handplan/geometry/kinematics.hpp"

#include <cmath>

namespace handplan {

namespace {

// The joint value's effect: theta + sign * ratio * q (the offset alone for a fixed frame).
double joint_position(const FrameModel& f, double q) noexcept {
  return f.theta + (f.dof >= 0 ? f.sign * f.ratio * q : 0.0);
}

}  // namespace

Pose frame_local_pose(const FrameModel& f, double q) noexcept {
  if (f.kind == FrameKind::Joint) {
    if (f.dof < 0) return f.origin;
    const double x = joint_position(f, q);
    Pose motion;
    if (f.joint == JointType::Revolute) {
      motion.R = axis_angle(f.axis, x);
    } else {
      motion.t = f.axis * x;
    }
    return f.origin * motion;
  }
  const double theta = joint_position(f, q);
  return f.pre * modified_dh(std::cos(f.alpha), std::sin(f.alpha), std::cos(theta), std::sin(theta), f.a, f.d);
}

void forward_kinematics_from(const RobotModel& robot, const DofVector& q, int first_changed,
                             FramePoses& out) noexcept {
  out.count = robot.frame_count;
  for (int i = first_changed < 0 ? 0 : first_changed; i < robot.frame_count; ++i) {
    const FrameModel& f = robot.frames[static_cast<std::size_t>(i)];
    const Pose local = frame_local_pose(f, f.dof >= 0 ? q[f.dof] : 0.0);
    out.world[static_cast<std::size_t>(i)] =
        f.parent < 0 ? local : out.world[static_cast<std::size_t>(f.parent)] * local;
  }
}

void forward_kinematics(const RobotModel& robot, const DofVector& q, FramePoses& out) noexcept {
  forward_kinematics_from(robot, q, 0, out);
}

}  // namespace handplan
