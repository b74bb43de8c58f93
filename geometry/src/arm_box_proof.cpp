#include "handplan/geometry/arm_box_proof.hpp"

#include <array>
#include <cmath>

#include "handplan/geometry/kinematics.hpp"
#include "interval_kinematics.hpp"

namespace handplan {
namespace {

using detail::Iv;
using detail::IvPose;

constexpr int kAxisPoints = 9;
constexpr int kMaxWitnesses = kMaxHullVertices + 1;
constexpr int kStack = 32;  // depth-first: the deepest split chain, not the box count

struct ArmBox {
  std::array<double, kMaxArmJoints> lo{}, hi{};
};

// Frames whose chain holds no hand DOF (parents precede children).
void rigid_frames(const RobotModel& robot, std::array<bool, kMaxFrames>& rigid) noexcept {
  for (int f = 0; f < robot.frame_count; ++f) {
    const FrameModel& m = robot.frames[static_cast<std::size_t>(f)];
    const bool own = m.dof < robot.arm_dofs;
    rigid[static_cast<std::size_t>(f)] = own && (m.parent < 0 || rigid[static_cast<std::size_t>(m.parent)]);
  }
}

// The witness points of a shape, in its frame.
int witnesses(const Shape& s, std::array<Vec3, kMaxWitnesses>& out) noexcept {
  int n = 0;
  auto add = [&](const Vec3& local) { out[static_cast<std::size_t>(n++)] = s.local.apply(local); };
  switch (s.type) {
    case ShapeType::Sphere: add(Vec3::Zero()); break;
    case ShapeType::Capsule:
    case ShapeType::Cylinder:
      for (int k = 0; k < kAxisPoints; ++k) add(Vec3(0.0, 0.0, s.half_length * (2.0 * k / (kAxisPoints - 1) - 1.0)));
      break;
    case ShapeType::Box:
      add(Vec3::Zero());
      for (int c = 0; c < 8; ++c) {
        add(Vec3((c & 1) ? s.half_extents.x() : -s.half_extents.x(), (c & 2) ? s.half_extents.y() : -s.half_extents.y(),
                 (c & 4) ? s.half_extents.z() : -s.half_extents.z()));
      }
      break;
    case ShapeType::Convex: {
      Vec3 centre = Vec3::Zero();
      for (int v = 0; v < s.vertex_count && v < kMaxHullVertices; ++v) {
        add(s.vertices[static_cast<std::size_t>(v)]);
        centre += s.vertices[static_cast<std::size_t>(v)];
      }
      if (s.vertex_count > 0) add(centre / s.vertex_count);
      break;
    }
  }
  return n;
}

// Is the point (obstacle frame) at least `depth` inside the obstacle?
bool inside(const Shape& o, const Vec3& p, double depth) noexcept {
  switch (o.type) {
    case ShapeType::Box:
      return std::fabs(p.x()) <= o.half_extents.x() - depth && std::fabs(p.y()) <= o.half_extents.y() - depth &&
             std::fabs(p.z()) <= o.half_extents.z() - depth;
    case ShapeType::Sphere: return o.radius > depth && p.norm() <= o.radius - depth;
    case ShapeType::Cylinder:
      return o.radius > depth && std::fabs(p.z()) <= o.half_length - depth &&
             std::hypot(p.x(), p.y()) <= o.radius - depth;
    case ShapeType::Capsule: {
      const double z = std::fmax(-o.half_length, std::fmin(o.half_length, p.z()));
      return o.radius > depth && (p - Vec3(0.0, 0.0, z)).norm() <= o.radius - depth;
    }
    case ShapeType::Convex: return false;
  }
  return false;
}

// Is the whole axis-aligned world box [lo, hi] at least `depth` inside the
// obstacle? The obstacles are convex: their corners suffice.
bool box_inside(const Shape& o, const Vec3& lo, const Vec3& hi, double depth) noexcept {
  for (int c = 0; c < 8; ++c) {
    const Vec3 w((c & 1) ? hi.x() : lo.x(), (c & 2) ? hi.y() : lo.y(), (c & 4) ? hi.z() : lo.z());
    if (!inside(o, o.local.R.transpose() * (w - o.local.t), depth)) return false;
  }
  return true;
}

// A world box around the obstacle (convex obstacles: none, they cover nothing).
void obstacle_bounds(const Shape& o, Vec3& lo, Vec3& hi) noexcept {
  Vec3 half = Vec3::Zero();
  switch (o.type) {
    case ShapeType::Box: half = o.local.R.cwiseAbs() * o.half_extents; break;
    case ShapeType::Sphere: half = Vec3::Constant(o.radius); break;
    case ShapeType::Cylinder:
    case ShapeType::Capsule:
      half = o.local.R.col(2).cwiseAbs() * o.half_length + Vec3::Constant(o.radius);
      break;
    case ShapeType::Convex:
      lo = Vec3::Constant(1.0);
      hi = Vec3::Constant(-1.0);  // empty
      return;
  }
  lo = o.local.t - half;
  hi = o.local.t + half;
}

struct Prover {
  const RobotModel& robot;
  const Scene& scene;
  std::array<bool, kMaxFrames> rigid{};
  std::array<Vec3, kMaxObstacles> bound_lo{}, bound_hi{};  // obstacle_bounds

  void prepare() noexcept {
    rigid_frames(robot, rigid);
    for (int o = 0; o < scene.count; ++o) {
      obstacle_bounds(scene.obstacles[static_cast<std::size_t>(o)].shape, bound_lo[static_cast<std::size_t>(o)],
                      bound_hi[static_cast<std::size_t>(o)]);
    }
  }
  // Could the world box [lo, hi] lie inside obstacle o? (Its bounds hold it.)
  bool may_hold(int o, const Vec3& lo, const Vec3& hi) const noexcept {
    const auto k = static_cast<std::size_t>(o);
    return (lo.array() >= bound_lo[k].array()).all() && (hi.array() <= bound_hi[k].array()).all();
  }

  // Some witness point at least kArmBoxProofDepth inside some obstacle at
  // the joint vector q? Names the first (shape, obstacle) found.
  bool covered_at(const std::array<double, kMaxArmJoints>& q, int* shape, int* obstacle) const noexcept {
    std::array<Pose, kMaxFrames> world{};
    for (int f = 0; f < robot.frame_count; ++f) {
      const auto fi = static_cast<std::size_t>(f);
      if (!rigid[fi]) continue;
      const FrameModel& m = robot.frames[fi];
      const Pose local = frame_local_pose(m, m.dof >= 0 ? q[static_cast<std::size_t>(m.dof)] : 0.0);
      world[fi] = m.parent < 0 ? local : world[static_cast<std::size_t>(m.parent)] * local;
    }
    std::array<Vec3, kMaxWitnesses> pts{};
    for (int s = 0; s < robot.shape_count; ++s) {
      const RobotShape& rs = robot.shapes[static_cast<std::size_t>(s)];
      if (rs.frame < 0 || !rigid[static_cast<std::size_t>(rs.frame)]) continue;
      const int n = witnesses(rs.shape, pts);
      const Pose& pose = world[static_cast<std::size_t>(rs.frame)];
      for (int k = 0; k < n; ++k) {
        const Vec3 w = pose.apply(pts[static_cast<std::size_t>(k)]);
        for (int o = 0; o < scene.count; ++o) {
          if (!may_hold(o, w, w)) continue;
          const Shape& os = scene.obstacles[static_cast<std::size_t>(o)].shape;
          if (inside(os, os.local.R.transpose() * (w - os.local.t), kArmBoxProofDepth)) {
            *shape = s;
            *obstacle = o;
            return true;
          }
        }
      }
    }
    return false;
  }

  // Does some witness point's reachable world box over the joint box lie inside some obstacle?
  bool covered_over(const ArmBox& box) const noexcept {
    std::array<IvPose, kMaxFrames> world{};
    for (int f = 0; f < robot.frame_count; ++f) {
      const auto fi = static_cast<std::size_t>(f);
      if (!rigid[fi]) continue;
      const FrameModel& m = robot.frames[fi];
      const detail::FrameConst c = detail::frame_const(m);
      const double ql = m.dof >= 0 ? box.lo[static_cast<std::size_t>(m.dof)] : 0.0;
      const double qh = m.dof >= 0 ? box.hi[static_cast<std::size_t>(m.dof)] : 0.0;
      const IvPose local = detail::local_iv(c, ql, qh);
      world[fi] = m.parent < 0 ? local : detail::compose(world[static_cast<std::size_t>(m.parent)], local);
    }
    std::array<Vec3, kMaxWitnesses> pts{};
    for (int s = 0; s < robot.shape_count; ++s) {
      const RobotShape& rs = robot.shapes[static_cast<std::size_t>(s)];
      if (rs.frame < 0 || !rigid[static_cast<std::size_t>(rs.frame)]) continue;
      const int n = witnesses(rs.shape, pts);
      const IvPose& p = world[static_cast<std::size_t>(rs.frame)];
      for (int k = 0; k < n; ++k) {
        const Vec3& v = pts[static_cast<std::size_t>(k)];
        Vec3 lo, hi;
        for (std::size_t i = 0; i < 3; ++i) {
          const Iv e = v.x() * p.R[i][0] + v.y() * p.R[i][1] + v.z() * p.R[i][2] + p.t[i];
          lo[static_cast<Eigen::Index>(i)] = e.lo;
          hi[static_cast<Eigen::Index>(i)] = e.hi;
        }
        for (int o = 0; o < scene.count; ++o) {
          if (may_hold(o, lo, hi) && box_inside(scene.obstacles[static_cast<std::size_t>(o)].shape, lo, hi, kArmBoxProofDepth)) {
            return true;
          }
        }
      }
    }
    return false;
  }
};

}  // namespace

bool rigid_shape(const RobotModel& robot, int s) noexcept {
  if (s < 0 || s >= robot.shape_count) return false;
  std::array<bool, kMaxFrames> rigid{};
  rigid_frames(robot, rigid);
  const int f = robot.shapes[static_cast<std::size_t>(s)].frame;
  return f >= 0 && f < robot.frame_count && rigid[static_cast<std::size_t>(f)];
}

ArmBoxProof prove_arm_box_collides(const RobotModel& robot, const Scene& scene, const double* lo, const double* hi,
                                   int max_boxes) noexcept {
  ArmBoxProof out;
  const int n = robot.arm_dofs;
  if (lo == nullptr || hi == nullptr || n < 0 || n > kMaxArmJoints || scene.count <= 0) return out;
  Prover prover{robot, scene};
  prover.prepare();
  ArmBox root;
  std::array<double, kMaxArmJoints> centre{};
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (!(lo[i] <= hi[i]) || !std::isfinite(lo[i]) || !std::isfinite(hi[i])) return out;
    root.lo[k] = lo[i];
    root.hi[k] = hi[i];
    centre[k] = 0.5 * (lo[i] + hi[i]);
  }
  // Cheap necessary conditions first: the box's centre configuration is
  // covered, and so are its corners and the centres of its faces (a box
  // only partly blocked fails here, before any interval evaluation).
  if (!prover.covered_at(centre, &out.shape, &out.obstacle)) return out;
  for (int c = 0; c < (1 << n); ++c) {
    std::array<double, kMaxArmJoints> q{};
    for (int i = 0; i < n; ++i) q[static_cast<std::size_t>(i)] = (c >> i) & 1 ? hi[i] : lo[i];
    int s = -1, o = -1;
    if (!prover.covered_at(q, &s, &o)) return out;
  }
  for (int face = 0; face < 2 * n; ++face) {
    std::array<double, kMaxArmJoints> q = centre;
    q[static_cast<std::size_t>(face / 2)] = face % 2 ? hi[face / 2] : lo[face / 2];
    int s = -1, o = -1;
    if (!prover.covered_at(q, &s, &o)) return out;
  }
  std::array<ArmBox, kStack> stack{};
  int depth = 0;
  stack[static_cast<std::size_t>(depth++)] = root;
  while (depth > 0) {
    const ArmBox box = stack[static_cast<std::size_t>(--depth)];
    if (++out.boxes > max_boxes) return out;
    if (prover.covered_over(box)) continue;
    std::array<double, kMaxArmJoints> mid{};
    int widest = 0;
    for (int i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      mid[k] = 0.5 * (box.lo[k] + box.hi[k]);
      if (box.hi[k] - box.lo[k] > box.hi[static_cast<std::size_t>(widest)] - box.lo[static_cast<std::size_t>(widest)]) {
        widest = i;
      }
    }
    int s = -1, o = -1;
    if (n == 0 || !prover.covered_at(mid, &s, &o) || depth + 2 > kStack) return out;
    const auto w = static_cast<std::size_t>(widest);
    ArmBox lower = box, upper = box;
    lower.hi[w] = mid[w];
    upper.lo[w] = mid[w];
    stack[static_cast<std::size_t>(depth++)] = upper;
    stack[static_cast<std::size_t>(depth++)] = lower;
  }
  out.proven = true;
  return out;
}

}  // namespace handplan
