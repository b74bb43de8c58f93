// Forward kinematics of many configurations at once, lanes side by side
// (structure of arrays), for the batched collision check.
//
// At bind time the robot's tree is rewritten so that every joint turns about
// (or slides along) the z axis of the frame it moves:
//     internal_f = internal_parent * C_f * Z_f(x_f),   x_f = theta_f + sign_f * ratio_f * q[dof_f]
// with Z = RotZ (revolute), TransZ (prismatic) or nothing (fixed), C_f a
// constant transform, and the frame itself true_f = internal_f * P_f for a
// constant P_f. A DH frame is already of this form (TransZ(d) commutes with
// RotZ: C = pre RotX(alpha) TransX(a) TransZ(d), P = I); a general joint about
// a unit axis u becomes C = origin A, P = A^T for a rotation A taking z to u
// (A = I for u = z, as on most URDF arms). Children absorb their parent's P
// (C_child = P_parent C_child), shapes theirs (local' = P_f local).
//
// Sine and cosine come from simd::sincos, not libm, so every lane and every
// ISA gives the same bits; the poses agree with forward_kinematics() to
// rounding (about 1e-15 m on these arms; tests/geometry/test_batch_kinematics).
#pragma once

#include <array>
#include <cstdint>

#include "handplan/config/capacities.hpp"
#include "handplan/config/status.hpp"
#include "handplan/geometry/robot_model.hpp"
#include "handplan/geometry/simd.hpp"
#include "handplan/geometry/types.hpp"

namespace handplan {

static_assert(kBatchLanes % simd::kWidth == 0, "kBatchLanes must be a multiple of the SIMD width");

// One row of lanes.
using LaneRow = std::array<double, kBatchLanes>;

// Joint values (rad, or m for a prismatic joint) of up to kBatchLanes
// configurations, one row per DOF.
struct JointBatch {
  int count = 0;  // lanes in use, 0 .. kBatchLanes
  alignas(32) std::array<LaneRow, kMaxDofs> q{};
};

// A rigid transform per lane: rows 0-8 the rotation row by row (r00 r01 r02
// r10 ...), rows 9-11 the translation.
struct PoseLanes {
  alignas(32) std::array<LaneRow, 12> m{};

  Pose lane(int i) const noexcept;  // one lane's pose
};

class BatchKinematics {
 public:
  // Rewrites the robot's tree; InvalidArgument for a tree the core rejects
  // elsewhere too (a parent after its child, a DOF out of range).
  Status bind(const RobotModel& robot) noexcept;

  int frame_count() const noexcept { return frame_count_; }
  // The constant P_f: true frame = internal frame * post(f).
  const Pose& post(int frame) const noexcept { return links_[static_cast<std::size_t>(frame)].post; }

  // Internal world poses of every frame for lanes [0, lanes) (lanes a
  // multiple of simd::kWidth; the caller fills the rows of unused lanes with
  // a lane in use).
  void forward(const JointBatch& in, int lanes, std::array<PoseLanes, kMaxFrames>& out) const noexcept;

 private:
  enum class Motion : std::uint8_t { Fixed, RotZ, TransZ };
  struct Link {
    Pose c;                 // C_f with the parent's P absorbed
    Pose post;              // P_f
    Motion motion = Motion::Fixed;
    bool c_rotation_identity = false;
    int parent = -1;
    int dof = -1;
    double offset = 0.0;    // theta_f
    double coeff = 0.0;     // sign_f * ratio_f
  };
  int frame_count_ = 0;
  std::array<Link, kMaxFrames> links_{};
};

}  // namespace handplan
