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
  // Modified DH (Craig): RotX(alpha) TransX(a) RotZ(theta) TransZ(d).
  const double theta = joint_position(f, q);
  const double ca = std::cos(f.alpha), sa = std::sin(f.alpha);
  const double ct = std::cos(theta), st = std::sin(theta);
  Pose dh;
  dh.R << ct, -st, 0.0,
          st * ca, ct * ca, -sa,
          st * sa, ct * sa, ca;
  dh.t = Vec3(f.a, -sa * f.d, ca * f.d);
  return f.pre * dh;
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
