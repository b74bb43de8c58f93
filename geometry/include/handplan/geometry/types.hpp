// Math types of the core: Eigen fixed-size only (nothing here allocates).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "handplan/config/capacities.hpp"

namespace handplan {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// A vector of up to kMaxDofs joint values (arm joints in chain order, then the
// 13 hand DOF). Eigen's fixed max size keeps it on the stack.
using DofVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxDofs, 1>;
// Hand planning coordinates (PMD / glove space), up to kMaxPmdDims.
using PmdVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxPmdDims, 1>;
using PmdMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxPmdDims, kMaxPmdDims>;
// The 13 hand DOF.
using HandVector = Eigen::Matrix<double, kHandDofs, 1>;

// A rigid transform: x_parent = R * x_child + t.
struct Pose {
  Mat3 R = Mat3::Identity();
  Vec3 t = Vec3::Zero();

  static Pose identity() noexcept { return Pose{}; }
  Pose operator*(const Pose& o) const noexcept { return Pose{R * o.R, R * o.t + t}; }
  Vec3 apply(const Vec3& x) const noexcept { return R * x + t; }
  Pose inverse() const noexcept { return Pose{R.transpose(), -(R.transpose() * t)}; }
};

inline double deg_to_rad(double deg) noexcept { return deg * (M_PI / 180.0); }
inline double rad_to_deg(double rad) noexcept { return rad * (180.0 / M_PI); }

// Rotation about a unit axis by `angle` radians.
inline Mat3 axis_angle(const Vec3& axis, double angle) noexcept {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}
// Roll-pitch-yaw as docs/FORMATS.md defines it: R = Rz(yaw) * Ry(pitch) * Rx(roll).
inline Mat3 rpy(double roll, double pitch, double yaw) noexcept {
  return (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY()) *
          Eigen::AngleAxisd(roll, Vec3::UnitX()))
      .toRotationMatrix();
}

}  // namespace handplan
