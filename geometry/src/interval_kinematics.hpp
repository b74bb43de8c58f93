// Interval forward kinematics over joint boxes (private to geometry/src): the
// pose of a frame chain for every joint vector in a box, entry by entry as
// closed intervals that contain every rounding of the point formula. Used by
// the self-pair culling proof (pair_reach.cpp) and the arm-box collision
// proof (arm_box_proof.cpp).
#pragma once

#include <array>
#include <cmath>

#include "handplan/geometry/collision_world.hpp"
#include "handplan/geometry/kinematics.hpp"
#include "handplan/geometry/robot_model.hpp"

namespace handplan::detail {

inline constexpr double kTwoPi = 2.0 * M_PI;
// Outward widening of every cos/sin bound (libm's error is below 1 ulp).
inline constexpr double kTrigSlack = 1e-12;

struct Iv {
  double lo = 0.0, hi = 0.0;
};
inline Iv point(double x) noexcept { return Iv{x, x}; }
inline Iv operator+(Iv a, Iv b) noexcept { return Iv{a.lo + b.lo, a.hi + b.hi}; }
inline Iv operator*(double c, Iv a) noexcept { return c >= 0.0 ? Iv{c * a.lo, c * a.hi} : Iv{c * a.hi, c * a.lo}; }
inline Iv operator*(Iv a, Iv b) noexcept {
  const double p[4] = {a.lo * b.lo, a.lo * b.hi, a.hi * b.lo, a.hi * b.hi};
  Iv r{p[0], p[0]};
  for (double x : p) {
    r.lo = x < r.lo ? x : r.lo;
    r.hi = x > r.hi ? x : r.hi;
  }
  return r;
}

// cos over [a, b], b >= a.
inline Iv cos_iv(double a, double b) noexcept {
  if (b - a >= kTwoPi) return Iv{-1.0, 1.0};
  const double ca = std::cos(a), cb = std::cos(b);
  Iv r{ca < cb ? ca : cb, ca > cb ? ca : cb};
  if (kTwoPi * std::ceil(a / kTwoPi) <= b) r.hi = 1.0;                   // a maximum 2k pi inside
  if (M_PI + kTwoPi * std::ceil((a - M_PI) / kTwoPi) <= b) r.lo = -1.0;   // a minimum (2k+1) pi inside
  return Iv{r.lo - kTrigSlack, r.hi + kTrigSlack};
}
inline Iv sin_iv(double a, double b) noexcept { return cos_iv(a - 0.5 * M_PI, b - 0.5 * M_PI); }

struct IvPose {
  std::array<std::array<Iv, 3>, 3> R{};
  std::array<Iv, 3> t{};
  static IvPose identity() noexcept {
    IvPose p;
    for (int i = 0; i < 3; ++i) p.R[static_cast<std::size_t>(i)][static_cast<std::size_t>(i)] = point(1.0);
    return p;
  }
};

inline IvPose compose(const IvPose& a, const IvPose& b) noexcept {
  IvPose r;
  for (std::size_t i = 0; i < 3; ++i) {
    for (std::size_t j = 0; j < 3; ++j) {
      r.R[i][j] = a.R[i][0] * b.R[0][j] + a.R[i][1] * b.R[1][j] + a.R[i][2] * b.R[2][j];
    }
    r.t[i] = a.R[i][0] * b.t[0] + a.R[i][1] * b.t[1] + a.R[i][2] * b.t[2] + a.t[i];
  }
  return r;
}

// What local_iv needs of a frame, computed once per proof.
struct FrameConst {
  const FrameModel* f = nullptr;
  double ca = 1.0, sa = 0.0;
  std::array<Iv, 3> t{};   // pre * (a, -sa d, ca d), widened
  IvPose fixed;            // the whole local pose of a frame without a DOF
};

inline FrameConst frame_const(const FrameModel& f) noexcept;

// Widened outward by `rel` of the magnitude plus an absolute floor (rounding).
inline Iv widen(Iv x, double rel) noexcept {
  const double m = std::abs(x.lo) > std::abs(x.hi) ? std::abs(x.lo) : std::abs(x.hi);
  const double w = rel * (1.0 + m);
  return Iv{x.lo - w, x.hi + w};
}

// A general joint's pose in its parent for every motion x in [x0, x1]:
// origin * Rot(u, x) with Rot(u, x) = u u^T + cos x (I - u u^T) + sin x [u]x
// entry by entry (revolute), or origin * Trans(u x) (prismatic).
inline IvPose joint_iv(const FrameConst& c, double x0, double x1) noexcept {
  const FrameModel& f = *c.f;
  const Vec3 u = f.axis.normalized();
  IvPose m = IvPose::identity();
  if (f.joint == JointType::Revolute) {
    const Iv cx = cos_iv(x0, x1), sx = sin_iv(x0, x1);
    const double k[3][3] = {{0.0, -u.z(), u.y()}, {u.z(), 0.0, -u.x()}, {-u.y(), u.x(), 0.0}};
    for (std::size_t i = 0; i < 3; ++i) {
      for (std::size_t j = 0; j < 3; ++j) {
        const auto ii = static_cast<Eigen::Index>(i), jj = static_cast<Eigen::Index>(j);
        const double uu = u[ii] * u[jj];
        m.R[i][j] = widen(point(uu) + (((i == j) ? 1.0 : 0.0) - uu) * cx + k[i][j] * sx, 1e-14);
      }
    }
  } else {
    for (std::size_t i = 0; i < 3; ++i) m.t[i] = widen(u[static_cast<Eigen::Index>(i)] * Iv{x0, x1}, 1e-14);
  }
  IvPose origin;
  for (std::size_t i = 0; i < 3; ++i) {
    const auto ii = static_cast<Eigen::Index>(i);
    for (std::size_t j = 0; j < 3; ++j) origin.R[i][j] = point(f.origin.R(ii, static_cast<Eigen::Index>(j)));
    origin.t[i] = point(f.origin.t[ii]);
  }
  IvPose p = compose(origin, m);
  for (std::size_t i = 0; i < 3; ++i) {
    for (std::size_t j = 0; j < 3; ++j) p.R[i][j] = widen(p.R[i][j], 1e-14);
    p.t[i] = widen(p.t[i], 1e-14);
  }
  return p;
}

// The frame's pose in its parent for every joint value in [ql, qh]
// (frame_local_pose's formula, entry by entry).
inline IvPose local_iv(const FrameConst& c, double ql, double qh) noexcept {
  const FrameModel& f = *c.f;
  if (f.dof < 0) return c.fixed;
  const double s = f.sign * f.ratio;
  double th0 = f.theta + s * ql;
  double th1 = f.theta + s * qh;
  if (th0 > th1) {
    const double tmp = th0;
    th0 = th1;
    th1 = tmp;
  }
  if (f.kind == FrameKind::Joint) return joint_iv(c, th0, th1);
  const Iv ct = cos_iv(th0, th1), st = sin_iv(th0, th1);
  const double ca = c.ca, sa = c.sa;
  const Iv dh[3][3] = {{ct, -1.0 * st, point(0.0)}, {ca * st, ca * ct, point(-sa)}, {sa * st, sa * ct, point(ca)}};
  IvPose p;
  for (std::size_t i = 0; i < 3; ++i) {
    const auto ii = static_cast<Eigen::Index>(i);
    for (std::size_t j = 0; j < 3; ++j) {
      p.R[i][j] = f.pre.R(ii, 0) * dh[0][j] + f.pre.R(ii, 1) * dh[1][j] + f.pre.R(ii, 2) * dh[2][j];
    }
  }
  p.t = c.t;
  return p;
}

// A fixed general frame: its origin, widened for rounding.
inline IvPose joint_iv_fixed(const FrameModel& f) noexcept {
  IvPose p;
  for (std::size_t i = 0; i < 3; ++i) {
    const auto ii = static_cast<Eigen::Index>(i);
    for (std::size_t j = 0; j < 3; ++j) p.R[i][j] = widen(point(f.origin.R(ii, static_cast<Eigen::Index>(j))), 1e-15);
    p.t[i] = widen(point(f.origin.t[ii]), 1e-15);
  }
  return p;
}

inline FrameConst frame_const(const FrameModel& f) noexcept {
  FrameConst c;
  c.f = &f;
  c.ca = std::cos(f.alpha);
  c.sa = std::sin(f.alpha);
  const Vec3 t = f.pre.apply(Vec3(f.a, -c.sa * f.d, c.ca * f.d));
  for (std::size_t i = 0; i < 3; ++i) {
    // Widened: pre.apply rounds.
    const double ti = t[static_cast<Eigen::Index>(i)];
    c.t[i] = Iv{ti - 1e-15 * (1.0 + std::abs(ti)), ti + 1e-15 * (1.0 + std::abs(ti))};
  }
  if (f.kind == FrameKind::Joint) {
    if (f.dof < 0) c.fixed = joint_iv_fixed(f);
    return c;
  }
  if (f.dof < 0) {
    FrameModel moving = f;
    moving.dof = 0;
    moving.sign = 0.0;  // theta + 0 * q: the fixed angle
    FrameConst m = c;
    m.f = &moving;
    c.fixed = local_iv(m, 0.0, 0.0);
  }
  return c;
}

struct Chain {
  int count = 0;
  std::array<int, kMaxFrames> frames{};   // from below the common ancestor down to the shape's frame
  std::array<FrameConst, kMaxFrames> consts{};
};

// Frames strictly below `top` down to `f` (top = -1: from the root).
inline bool chain_below(const RobotModel& robot, int f, int top, Chain& out) noexcept {
  std::array<int, kMaxFrames> up{};
  int n = 0;
  for (int i = f; i != top; i = robot.frames[static_cast<std::size_t>(i)].parent) {
    if (i < 0 || n == kMaxFrames) return false;
    up[static_cast<std::size_t>(n++)] = i;
  }
  out.count = n;
  for (int k = 0; k < n; ++k) {
    const int fi = up[static_cast<std::size_t>(n - 1 - k)];
    out.frames[static_cast<std::size_t>(k)] = fi;
    out.consts[static_cast<std::size_t>(k)] = frame_const(robot.frames[static_cast<std::size_t>(fi)]);
  }
  return true;
}

inline int common_ancestor(const RobotModel& robot, int fa, int fb) noexcept {
  for (int i = fa, guard = 0; i >= 0 && guard <= kMaxFrames; i = robot.frames[static_cast<std::size_t>(i)].parent, ++guard) {
    if (frame_in_subtree(robot, fb, i)) return i;
  }
  return -1;
}

struct Box {
  std::array<double, kMaxDofs> lo{}, hi{};
};

// The chain's interval pose for the joint box (slot maps a DOF to its box entry).
inline IvPose chain_pose(const Chain& c, const Box& box, const std::array<int, kMaxDofs>& slot) noexcept {
  IvPose p = IvPose::identity();
  for (int k = 0; k < c.count; ++k) {
    const FrameConst& fc = c.consts[static_cast<std::size_t>(k)];
    double ql = 0.0, qh = 0.0;
    if (fc.f->dof >= 0) {
      const auto s = static_cast<std::size_t>(slot[static_cast<std::size_t>(fc.f->dof)]);
      ql = box.lo[s];
      qh = box.hi[s];
    }
    p = k == 0 ? local_iv(fc, ql, qh) : compose(p, local_iv(fc, ql, qh));
  }
  return p;
}

// The chain's pose at one joint vector q (by slot); not bit-exact with
// forward_kinematics, it only looks for witnesses.
inline Pose chain_pose_at(const Chain& c, const std::array<double, kMaxDofs>& q, const std::array<int, kMaxDofs>& slot) noexcept {
  Pose p;
  for (int k = 0; k < c.count; ++k) {
    const FrameConst& fc = c.consts[static_cast<std::size_t>(k)];
    const FrameModel& f = *fc.f;
    const double q_f = f.dof >= 0 ? q[static_cast<std::size_t>(slot[static_cast<std::size_t>(f.dof)])] : 0.0;
    if (f.kind == FrameKind::Joint) {
      p = p * frame_local_pose(f, q_f);
      continue;
    }
    const double theta = f.theta + (f.dof >= 0 ? f.sign * f.ratio * q_f : 0.0);
    const double ct = std::cos(theta), st = std::sin(theta);
    Pose dh;
    dh.R << ct, -st, 0.0, st * fc.ca, ct * fc.ca, -fc.sa, st * fc.sa, ct * fc.sa, fc.ca;
    dh.t = Vec3(f.a, -fc.sa * f.d, fc.ca * f.d);
    p = p * (f.pre * dh);
  }
  return p;
}

}  // namespace handplan::detail
