// 4x4 homogeneous transforms, written out, for the tests that chain Kautham's
// DH files independently of the loader and geometry/kinematics (lengths in mm,
// angles in degrees where the name says deg).
#pragma once

#include <Eigen/Dense>
#include <cmath>

// In a namespace of their own, so that a test brings them in with one
// using-directive (`using namespace test::homogeneous;`).
namespace handplan::test::homogeneous {

using M4 = Eigen::Matrix4d;

inline double rad(double deg) { return deg * M_PI / 180.0; }

inline M4 rot_x(double a) {
  M4 m = M4::Identity();
  m(1, 1) = std::cos(a); m(1, 2) = -std::sin(a);
  m(2, 1) = std::sin(a); m(2, 2) = std::cos(a);
  return m;
}

inline M4 rot_z(double a) {
  M4 m = M4::Identity();
  m(0, 0) = std::cos(a); m(0, 1) = -std::sin(a);
  m(1, 0) = std::sin(a); m(1, 1) = std::cos(a);
  return m;
}

inline M4 trans(double x, double y, double z) {
  M4 m = M4::Identity();
  m(0, 3) = x; m(1, 3) = y; m(2, 3) = z;
  return m;
}

// Rotation by `deg` about the axis (wx, wy, wz) (Rodrigues, written out); a
// zero axis is no rotation.
inline M4 axis_angle_m4(double wx, double wy, double wz, double deg) {
  const double n = std::sqrt(wx * wx + wy * wy + wz * wz);
  if (n == 0.0) return M4::Identity();
  const double x = wx / n, y = wy / n, z = wz / n, c = std::cos(rad(deg)), s = std::sin(rad(deg)), C = 1 - c;
  M4 m = M4::Identity();
  m(0, 0) = c + x * x * C;     m(0, 1) = x * y * C - z * s; m(0, 2) = x * z * C + y * s;
  m(1, 0) = y * x * C + z * s; m(1, 1) = c + y * y * C;     m(1, 2) = y * z * C - x * s;
  m(2, 0) = z * x * C - y * s; m(2, 1) = z * y * C + x * s; m(2, 2) = c + z * z * C;
  return m;
}

}  // namespace handplan::test::homogeneous
