// The C++ side of the firmware API's opaque types: what a handplan_robot and
// a handplan_hal are. The controller's C++ start-up code (or an image's
// generated configuration) fills them; C code only passes pointers along.
#pragma once

#include "handplan/geometry/collision_world.hpp"
#include "handplan/geometry/robot_model.hpp"
#include "handplan/hal/robot_hal.hpp"
#include "handplan/planner/params.hpp"
#include "handplan/handplan_firmware.h"

struct handplan_robot {
  handplan::RobotModel model;
  // The parameters a query starts from (a robot file's planner defaults and,
  // for a host rig, its scenario's planner block); a request's seed,
  // max_checks, max_dimension and edge_mode replace theirs. The defaults:
  // the paper's.
  handplan::PlannerParams planner;
};

struct handplan_hal {
  handplan::hal::RobotHal devices;
};

static_assert(HANDPLAN_MAX_DOFS == handplan::kMaxDofs, "the C API's DOF bound is the core's");

namespace handplan::firmware {

// One of a Scene's obstacles in the C API's terms (shape, size, pose). The
// result points into `o` -- its name and a convex hull's vertices -- so `o`
// must outlive the handplan_set_scene() call, which copies what it needs.
inline handplan_obstacle obstacle_view(const Obstacle& o) noexcept {
  const Shape& s = o.shape;
  handplan_obstacle c{};
  c.name = o.name.c_str();
  switch (s.type) {
    case ShapeType::Sphere: c.type = HANDPLAN_SHAPE_SPHERE; break;
    case ShapeType::Capsule: c.type = HANDPLAN_SHAPE_CAPSULE; break;
    case ShapeType::Cylinder: c.type = HANDPLAN_SHAPE_CYLINDER; break;
    case ShapeType::Box: c.type = HANDPLAN_SHAPE_BOX; break;
    case ShapeType::Convex: c.type = HANDPLAN_SHAPE_CONVEX; break;
  }
  c.radius = s.radius;
  c.half_length = s.half_length;
  for (int k = 0; k < 3; ++k) c.half_extents[k] = s.half_extents[k];
  if (s.type == ShapeType::Convex) {
    // Vec3 is three packed doubles: the vertex array already is the C API's x, y, z list.
    static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 is three packed doubles");
    c.vertices = s.vertices[0].data();
    c.vertex_count = s.vertex_count;
  }
  for (int r = 0; r < 3; ++r) {
    c.position[r] = s.local.t[r];
    for (int k = 0; k < 3; ++k) c.rotation[3 * r + k] = s.local.R(r, k);
  }
  return c;
}

}  // namespace handplan::firmware
