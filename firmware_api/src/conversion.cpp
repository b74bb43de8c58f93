// The C structs into the core's types (conversion.hpp).
#include "conversion.hpp"

#include <cmath>
#include <cstddef>

#include "build_options.hpp"
#include "handplan/config/capacities.hpp"
#include "handplan/geometry/pmd_model.hpp"

namespace handplan::firmware {
namespace {

bool finite_positive(double v) noexcept { return std::isfinite(v) && v > 0.0; }

}  // namespace

Status validate_config(const handplan_config& cfg) noexcept {
  if (cfg.robot == nullptr || cfg.hal == nullptr) return Status::InvalidArgument;
  const RobotModel& r = cfg.robot->model;
  if (cfg.arm_dofs != r.arm_dofs || cfg.hand_dofs != kHandDofs || r.dof_count != r.arm_dofs + kHandDofs ||
      r.arm_dofs < 0 || r.arm_dofs > kMaxArmJoints || cfg.limit_count != r.dof_count) {
    return Status::InvalidArgument;
  }
  if (!finite_positive(cfg.period) || !finite_positive(cfg.following_error_limit) ||
      cfg.following_error_cycles < 1 || cfg.heartbeat_timeout_cycles < 1 || !finite_positive(cfg.start_tolerance) ||
      !finite_positive(cfg.rest_velocity)) {
    return Status::InvalidArgument;
  }
  if (cfg.max_velocity == nullptr || cfg.max_acceleration == nullptr) return Status::InvalidArgument;
  if (!planner_built(cfg.planner)) return Status::InvalidArgument;
  for (int i = 0; i < cfg.limit_count; ++i) {
    if (!finite_positive(cfg.max_velocity[i]) || !finite_positive(cfg.max_acceleration[i])) {
      return Status::InvalidArgument;
    }
    if (cfg.max_jerk != nullptr && !(cfg.max_jerk[i] > 0.0)) return Status::InvalidArgument;
  }
  const handplan_capacities& cap = cfg.capacities;
  if (cap.max_roadmap_nodes < 0 || cap.max_path_waypoints < 0 || cap.max_obstacles < 0) return Status::InvalidArgument;
  if (cap.max_roadmap_nodes > kFirmwareRoadmapNodes || cap.max_path_waypoints > kFirmwarePathWaypoints ||
      cap.max_obstacles > kMaxObstacles) {
    return Status::CapacityExhausted;
  }
  if (cap.max_path_waypoints == 1) return Status::InvalidArgument;
  return Status::Ok;
}

Status convert_limits(const handplan_config& cfg, int dofs, MotionLimits& out) noexcept {
  out.dof_count = dofs;
  for (int i = 0; i < dofs; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    out.velocity[k] = cfg.max_velocity[i];
    out.acceleration[k] = cfg.max_acceleration[i];
    out.jerk[k] = cfg.max_jerk != nullptr ? cfg.max_jerk[i] : HUGE_VAL;
  }
  return validate_limits(out);
}

Status check_obstacle(const handplan_obstacle& o) noexcept {
  switch (o.type) {
    case HANDPLAN_SHAPE_SPHERE:
      if (!finite_positive(o.radius)) return Status::InvalidArgument;
      break;
    case HANDPLAN_SHAPE_CAPSULE:
    case HANDPLAN_SHAPE_CYLINDER:
      if (!finite_positive(o.radius) || !finite_positive(o.half_length)) return Status::InvalidArgument;
      break;
    case HANDPLAN_SHAPE_BOX:
      for (int k = 0; k < 3; ++k) {
        if (!finite_positive(o.half_extents[k])) return Status::InvalidArgument;
      }
      break;
    case HANDPLAN_SHAPE_CONVEX:
      if (o.vertices == nullptr || o.vertex_count < 4) return Status::InvalidArgument;
      if (o.vertex_count > kMaxHullVertices) return Status::CapacityExhausted;
      for (int i = 0; i < 3 * o.vertex_count; ++i) {
        if (!std::isfinite(o.vertices[i])) return Status::InvalidArgument;
      }
      break;
    default:
      return Status::InvalidArgument;
  }
  Mat3 r;
  for (int row = 0; row < 3; ++row) {
    if (!std::isfinite(o.position[row])) return Status::InvalidArgument;
    for (int col = 0; col < 3; ++col) {
      const double x = o.rotation[3 * row + col];
      if (!std::isfinite(x)) return Status::InvalidArgument;
      r(row, col) = x;
    }
  }
  if (!(r.transpose() * r).isApprox(Mat3::Identity(), 1e-6) || !(std::fabs(r.determinant() - 1.0) < 1e-6)) {
    return Status::InvalidArgument;
  }
  return Status::Ok;
}

void convert_obstacle(const handplan_obstacle& o, Obstacle& dst) noexcept {
  dst = Obstacle{};
  dst.name.assign(o.name != nullptr ? o.name : "");
  Shape& s = dst.shape;
  switch (o.type) {
    case HANDPLAN_SHAPE_SPHERE:
      s.type = ShapeType::Sphere;
      s.radius = o.radius;
      break;
    case HANDPLAN_SHAPE_CAPSULE:
    case HANDPLAN_SHAPE_CYLINDER:
      s.type = o.type == HANDPLAN_SHAPE_CAPSULE ? ShapeType::Capsule : ShapeType::Cylinder;
      s.radius = o.radius;
      s.half_length = o.half_length;
      break;
    case HANDPLAN_SHAPE_BOX:
      s.type = ShapeType::Box;
      for (int k = 0; k < 3; ++k) s.half_extents[k] = o.half_extents[k];
      break;
    default:  // HANDPLAN_SHAPE_CONVEX (check_obstacle refused the rest)
      s.type = ShapeType::Convex;
      s.vertex_count = o.vertex_count;
      for (int v = 0; v < o.vertex_count; ++v) {
        for (int k = 0; k < 3; ++k) s.vertices[static_cast<std::size_t>(v)][k] = o.vertices[3 * v + k];
      }
      break;
  }
  for (int row = 0; row < 3; ++row) {
    s.local.t[row] = o.position[row];
    for (int col = 0; col < 3; ++col) s.local.R(row, col) = o.rotation[3 * row + col];
  }
  finalize_shape(s);
}

Status convert_scene(const handplan_obstacle* obstacles, int count, int capacity, Scene& out) noexcept {
  if (count < 0 || (count > 0 && obstacles == nullptr)) return Status::InvalidArgument;
  if (count > capacity) return Status::CapacityExhausted;
  for (int i = 0; i < count; ++i) {
    const Status st = check_obstacle(obstacles[i]);
    if (st != Status::Ok) return st;
  }
  out.count = count;
  for (int i = 0; i < count; ++i) convert_obstacle(obstacles[i], out.obstacles[static_cast<std::size_t>(i)]);
  return Status::Ok;
}

handplan_status check_request(const handplan_plan_request& request, int dofs) noexcept {
  if (request.goal == nullptr || request.dof_count != dofs || request.max_checks < 0 || request.max_dimension < 0 ||
      (request.edge_mode != HANDPLAN_EDGES_LAZY && request.edge_mode != HANDPLAN_EDGES_PAPER)) {
    return HANDPLAN_ERR_INVALID_ARGUMENT;
  }
  return HANDPLAN_OK;
}

void start_from_measured(const RobotModel& robot, const double* q, double tolerance, DofVector& out) noexcept {
  const int a = robot.arm_dofs;
  HandVector hand;
  for (int d = 0; d < kHandDofs; ++d) hand[d] = normalize(robot.dofs[static_cast<std::size_t>(a + d)], q[a + d]);
  PmdVector glove;
  project_onto_map(robot.pmd, hand, glove);
  HandVector back;
  hand_from_glove(robot.pmd, glove, back);
  DofVector projected(robot.dof_count);
  double moved = 0.0;
  for (int i = 0; i < robot.dof_count; ++i) {
    const DofModel& dof = robot.dofs[static_cast<std::size_t>(i)];
    double v = i < a ? q[i] : denormalize(dof, back[i - a]);
    v = v < dof.lower ? dof.lower : (v > dof.upper ? dof.upper : v);
    projected[i] = v;
    moved = std::fmax(moved, std::fabs(v - q[i]));
  }
  out.resize(robot.dof_count);
  for (int i = 0; i < robot.dof_count; ++i) out[i] = moved <= tolerance ? projected[i] : q[i];
}

}  // namespace handplan::firmware
