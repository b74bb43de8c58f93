#include "handplan/geometry/batch_kinematics.hpp"

#include <cmath>

namespace handplan {
namespace {

using simd::Lanes;

// A rotation taking the z axis to the unit vector u (exact for u = +-z).
Mat3 z_to(const Vec3& u) noexcept {
  if (u == Vec3::UnitZ()) return Mat3::Identity();
  if (u == -Vec3::UnitZ()) return Vec3(1.0, -1.0, -1.0).asDiagonal();
  return Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), u).toRotationMatrix();
}

Pose rot_z(double x) noexcept {
  Pose p;
  const double c = std::cos(x), s = std::sin(x);
  p.R << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;
  return p;
}

}  // namespace

Pose PoseLanes::lane(int i) const noexcept {
  const auto l = static_cast<std::size_t>(i);
  Pose p;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) p.R(r, c) = m[static_cast<std::size_t>(3 * r + c)][l];
    p.t[r] = m[static_cast<std::size_t>(9 + r)][l];
  }
  return p;
}

Status BatchKinematics::bind(const RobotModel& robot) noexcept {
  if (robot.frame_count <= 0 || robot.frame_count > kMaxFrames) return Status::InvalidArgument;
  frame_count_ = robot.frame_count;
  for (int i = 0; i < robot.frame_count; ++i) {
    const FrameModel& f = robot.frames[static_cast<std::size_t>(i)];
    if (f.parent >= i || f.dof >= robot.dof_count) return Status::InvalidArgument;
    Link& l = links_[static_cast<std::size_t>(i)];
    l = Link{};
    l.parent = f.parent;
    l.dof = f.dof;
    l.offset = f.theta;
    l.coeff = f.sign * f.ratio;
    if (f.kind == FrameKind::Dh) {
      const double ca = std::cos(f.alpha), sa = std::sin(f.alpha);
      Pose dh;  // RotX(alpha) TransX(a) TransZ(d)
      dh.R << 1.0, 0.0, 0.0, 0.0, ca, -sa, 0.0, sa, ca;
      dh.t = Vec3(f.a, -sa * f.d, ca * f.d);
      l.c = f.pre * dh;
      if (f.dof >= 0) {
        l.motion = Motion::RotZ;
      } else {
        l.c = l.c * rot_z(f.theta);  // a fixed DH frame keeps its constant angle
      }
    } else if (f.dof < 0) {
      l.c = f.origin;
    } else {
      const double n = f.axis.norm();
      if (!(n > 0.0) || !std::isfinite(n)) return Status::InvalidArgument;
      const Mat3 a = z_to(f.axis / n);
      l.c = f.origin * Pose{a, Vec3::Zero()};
      l.post = Pose{a.transpose(), Vec3::Zero()};
      l.motion = f.joint == JointType::Revolute ? Motion::RotZ : Motion::TransZ;
    }
    if (f.parent >= 0) l.c = links_[static_cast<std::size_t>(f.parent)].post * l.c;
    l.c_rotation_identity = l.c.R == Mat3::Identity();
  }
  return Status::Ok;
}

void BatchKinematics::forward(const JointBatch& in, int lanes, std::array<PoseLanes, kMaxFrames>& out) const noexcept {
  constexpr int W = simd::kWidth;
  for (int g = 0; g < lanes; g += W) {
    const auto col = static_cast<std::size_t>(g);
    for (int f = 0; f < frame_count_; ++f) {
      const Link& l = links_[static_cast<std::size_t>(f)];
      Lanes r[9], t[3];
      if (l.parent < 0) {
        for (int k = 0; k < 9; ++k) r[k] = simd::splat(l.c.R(k / 3, k % 3));
        for (int k = 0; k < 3; ++k) t[k] = simd::splat(l.c.t[k]);
      } else {
        const PoseLanes& p = out[static_cast<std::size_t>(l.parent)];
        Lanes pr[9];
        for (int k = 0; k < 9; ++k) pr[k] = simd::load(&p.m[static_cast<std::size_t>(k)][col]);
        // t = parent.R * C.t + parent.t
        for (int i = 0; i < 3; ++i) {
          t[i] = ((pr[3 * i] * simd::splat(l.c.t[0]) + pr[3 * i + 1] * simd::splat(l.c.t[1])) +
                  pr[3 * i + 2] * simd::splat(l.c.t[2])) +
                 simd::load(&p.m[static_cast<std::size_t>(9 + i)][col]);
        }
        if (l.c_rotation_identity) {
          for (int k = 0; k < 9; ++k) r[k] = pr[k];
        } else {
          for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j) {
              r[3 * i + j] = (pr[3 * i] * simd::splat(l.c.R(0, j)) + pr[3 * i + 1] * simd::splat(l.c.R(1, j))) +
                             pr[3 * i + 2] * simd::splat(l.c.R(2, j));
            }
          }
        }
      }
      if (l.motion != Motion::Fixed) {
        const Lanes x = simd::splat(l.offset) + simd::splat(l.coeff) * simd::load(&in.q[static_cast<std::size_t>(l.dof)][col]);
        if (l.motion == Motion::RotZ) {
          Lanes s, c;
          simd::sincos(x, s, c);
          // Columns 0 and 1 turn about column 2: R RotZ(x).
          for (int i = 0; i < 3; ++i) {
            const Lanes c0 = r[3 * i], c1 = r[3 * i + 1];
            r[3 * i] = c0 * c + c1 * s;
            r[3 * i + 1] = c1 * c - c0 * s;
          }
        } else {
          for (int i = 0; i < 3; ++i) t[i] = t[i] + r[3 * i + 2] * x;
        }
      }
      PoseLanes& o = out[static_cast<std::size_t>(f)];
      for (int k = 0; k < 9; ++k) simd::store(&o.m[static_cast<std::size_t>(k)][col], r[k]);
      for (int k = 0; k < 3; ++k) simd::store(&o.m[static_cast<std::size_t>(9 + k)][col], t[k]);
    }
  }
}

}  // namespace handplan
