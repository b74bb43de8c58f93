// The robot description the core works on: a kinematic tree whose frames are
// modified Denavit-Hartenberg frames (Craig's convention, as Kautham's models)
// or general joints (a fixed origin, then a revolute or prismatic axis, as
// URDF's), the joint
// ranges in handplan's sign convention, the collision shapes per link, the
// self-collision exemptions and the hand's PMD model. Filled on the host from
// config/robots/*.json (tools/io), or at build time for firmware images.
#pragma once

#include <array>

#include "handplan/config/capacities.hpp"
#include "handplan/config/fixed.hpp"
#include "handplan/geometry/pmd_model.hpp"
#include "handplan/geometry/shape.hpp"
#include "handplan/geometry/types.hpp"

namespace handplan {

using Name = FixedName<kNameLength>;

// One degree of freedom of the configuration vector (arm joints in chain order,
// then the 13 hand DOF in docs/FORMATS.md's order, if the robot has the hand).
// Range in radians.
struct DofModel {
  Name name;
  double lower = 0.0;
  double upper = 0.0;
};

// How a frame's pose in its parent is built.
enum class FrameKind : std::uint8_t {
  // Modified Denavit-Hartenberg (Craig), as Kautham's models:
  //   pre * RotX(alpha) * TransX(a) * RotZ(theta + sign * ratio * q[dof]) * TransZ(d)
  Dh,
  // A general joint, as URDF's: a fixed origin transform, then the joint's motion
  // along a unit axis of the frame it lands in:
  //   revolute:  origin * Rot(axis, theta + sign * ratio * q[dof])
  //   prismatic: origin * Trans(axis * (theta + sign * ratio * q[dof]))
  // (theta: the joint's offset, 0 for URDF joints); dof = -1: origin alone.
  Joint,
};

enum class JointType : std::uint8_t { Revolute, Prismatic };

// One kinematic frame ("link"), its pose in the parent frame given by `kind`,
// with q in handplan's convention (flexion and thumb rotation positive, the
// opposite of Kautham's: sign = -1 there). dof = -1 for a fixed frame; a
// coupled joint (distal follows medial 1:1) names its driver's dof with ratio 1.
struct FrameModel {
  Name name;
  int parent = -1;        // frame index, -1 = robot base (world)
  FrameKind kind = FrameKind::Dh;
  Pose pre;               // Dh: Kautham's PreTrans (identity when absent)
  double alpha = 0.0;     // Dh: rad
  double a = 0.0;         // Dh: m
  double theta = 0.0;     // rad (prismatic Joint: m): the joint's offset
  double d = 0.0;         // Dh: m
  Pose origin;            // Joint: the fixed transform before the motion
  Vec3 axis = Vec3::UnitZ();  // Joint: unit axis, in the frame after `origin`
  JointType joint = JointType::Revolute;  // Joint
  int dof = -1;
  double sign = 1.0;
  double ratio = 1.0;
};

// What a robot shape is used for.
enum class ShapeRole : std::uint8_t {
  Collision,   // narrow phase, against the scene (padded) and self (unpadded)
};

struct RobotShape {
  Name name;              // e.g. "index_proximal"
  int frame = -1;         // the frame it is fixed to
  Shape shape;            // shape.local: pose in that frame
  // Broad phase: a capsule (segment p0-p1 in the frame, radius) that holds the
  // whole shape; checked before any narrow test.
  Vec3 bound_p0 = Vec3::Zero();
  Vec3 bound_p1 = Vec3::Zero();
  double bound_radius = 0.0;
  bool hand = false;      // part of the hand (self-collision among hand shapes)
};

struct FramePair {
  int a = -1;
  int b = -1;
};

struct RobotModel {
  Name name;
  int arm_dofs = 0;                       // leading DOF that belong to the arm
  // The SAH's 13 DOF follow the arm's, or none: an arm-only robot (its own
  // gripper fixed) has hand_dofs 0, no PMD model (pmd.dims 0) and no hand
  // shapes; the full-space planners plan it, the PMD planners refuse it.
  int hand_dofs = kHandDofs;
  int dof_count = 0;                      // arm_dofs + hand_dofs
  std::array<DofModel, kMaxDofs> dofs{};
  int frame_count = 0;                    // parents precede children
  std::array<FrameModel, kMaxFrames> frames{};
  int shape_count = 0;
  std::array<RobotShape, kMaxRobotShapes> shapes{};
  int allowed_count = 0;                  // frame pairs exempt from self-collision
  std::array<FramePair, kMaxAllowedPairs> allowed{};
  double scene_padding = 0.0;             // m, added to robot shapes against the scene only
  double self_padding = 0.0;              // m, clearance kept between robot shapes (self pairs)
  // The coarsest planner edge_resolution (normalized units) the paddings are
  // sized for: the planners refuse a coarser one (docs/PLANNER.md, "The edge
  // resolution's bound"). The loaders set it to the robot's default edge
  // resolution; 0: no bound (robots built in code by tests).
  double max_edge_resolution = 0.0;
  PmdModel pmd;
};

// Index of the frame / dof with that name, or -1.
int find_frame(const RobotModel& robot, const char* name) noexcept;
int find_dof(const RobotModel& robot, const char* name) noexcept;

// Normalized joint value in [0, 1] over the DOF's range, and back.
inline double normalize(const DofModel& dof, double q) noexcept { return (q - dof.lower) / (dof.upper - dof.lower); }
inline double denormalize(const DofModel& dof, double p) noexcept { return dof.lower + p * (dof.upper - dof.lower); }

}  // namespace handplan
