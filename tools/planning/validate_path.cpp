#include "validate_path.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>

#include "contact_text.hpp"

namespace handplan::io {

double default_validate_resolution(const RobotInfo& robot) {
  const double paper_edge = PlannerParams{}.edge_resolution;
  const double scale = robot.planner.edge_resolution / paper_edge;
  return scale > 0.0 && scale < 1.0 ? kValidateResolution * scale : kValidateResolution;
}

namespace {

// The samples segment a -> b needs (at least 1), as a double: no cast before
// the bound is checked (a 1e-20 resolution must not wrap to 0 samples).
double segment_steps(const RobotModel& robot, const DofVector& a, const DofVector& b, double resolution) {
  double steps_needed = 1.0;
  for (int d = 0; d < robot.dof_count; ++d) {
    const DofModel& m = robot.dofs[static_cast<std::size_t>(d)];
    steps_needed = std::max(steps_needed, std::fabs(b[d] - a[d]) / (m.upper - m.lower) / resolution);
  }
  return std::ceil(steps_needed);  // NaN stays NaN
}

}  // namespace

std::int64_t validate_sample_count(const RobotModel& robot, const std::vector<DofVector>& path, double resolution) {
  if (!(resolution > 0.0) || !std::isfinite(resolution)) return -1;
  double total = path.empty() ? 0.0 : 1.0;  // the first waypoint
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    total += segment_steps(robot, path[i], path[i + 1], resolution);
    if (!(total <= static_cast<double>(kMaxValidateSamples))) return -1;  // NaN fails too
  }
  return static_cast<std::int64_t>(total);
}

PathValidator::PathValidator(const RobotModel& robot, const Scene& scene)
    : robot_(std::make_unique<RobotModel>(robot)), scene_(std::make_unique<Scene>(scene)),
      world_(std::make_unique<CollisionWorld>()) {
  robot_->scene_padding = 0.0;
  robot_->self_padding = 0.0;
  ready_ = world_->init(robot_.get(), scene_.get()) == Status::Ok;
}

void PathValidator::set_scene(const Scene& scene) {
  *scene_ = scene;
  ready_ = ready_ && world_->set_scene(scene_.get()) == Status::Ok;
}

PathCheck validate_path(const RobotModel& robot, const Scene& scene, const std::vector<DofVector>& path,
                        double resolution) {
  PathValidator validator(robot, scene);
  return validator.check(path, resolution);
}

PathCheck PathValidator::check(const std::vector<DofVector>& path, double resolution) {
  PathCheck out;
  if (path.size() < 2) {
    out.valid = false;
    out.reason = "a path needs at least two waypoints";
    return out;
  }
  const std::int64_t planned = validate_sample_count(*robot_, path, resolution);
  if (planned < 0) {
    out.valid = false;
    out.refused = true;
    std::ostringstream msg;
    msg << "resolution " << resolution << " cannot be honoured: this path would need more than "
        << kMaxValidateSamples << " samples (or a waypoint is not finite); use a coarser resolution";
    out.reason = msg.str();
    return out;
  }
  if (!ready_) {
    out.valid = false;
    out.reason = "the collision world rejected the robot or scene";
    return out;
  }
  const RobotModel* robot = robot_.get();
  CollisionWorld* world = world_.get();
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const DofVector& a = path[i];
    const DofVector& b = path[i + 1];
    const auto steps = static_cast<std::int64_t>(segment_steps(*robot, a, b, resolution));
    for (std::int64_t s = (i == 0 ? 0 : 1); s <= steps; ++s) {
      const double t = static_cast<double>(s) / static_cast<double>(steps);
      const DofVector q = a + t * (b - a);
      ++out.samples;
      for (int d = 0; d < robot->dof_count; ++d) {
        const DofModel& m = robot->dofs[static_cast<std::size_t>(d)];
        const double slack = 1e-9 * (m.upper - m.lower);
        if (!(q[d] >= m.lower - slack && q[d] <= m.upper + slack)) {
          std::ostringstream msg;
          msg << "out of range: " << m.name.c_str() << " = " << q[d] << " rad";
          out.valid = false;
          out.bad_segment = static_cast<int>(i);
          out.bad_t = t;
          out.bad_dof = d;
          out.bad_value = q[d];
          out.reason = msg.str();
          return out;
        }
      }
      Contact c;
      if (!world->config_free(q, &c)) {
        out.valid = false;
        out.bad_segment = static_cast<int>(i);
        out.bad_t = t;
        out.reason = "collision: " + contact_text(*world, c);
        out.contact = c;
        return out;
      }
    }
  }
  return out;
}

}  // namespace handplan::io
