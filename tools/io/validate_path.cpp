#include "validate_path.hpp"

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

PathCheck validate_path(const RobotModel& robot_in, const Scene& scene, const std::vector<DofVector>& path,
                        double resolution) {
  PathCheck out;
  auto robot = std::make_unique<RobotModel>(robot_in);
  robot->scene_padding = 0.0;
  robot->self_padding = 0.0;
  auto world = std::make_unique<CollisionWorld>();
  if (world->init(robot.get(), &scene) != Status::Ok) {
    out.valid = false;
    out.reason = "the collision world rejected the robot or scene";
    return out;
  }
  if (path.size() < 2) {
    out.valid = false;
    out.reason = "a path needs at least two waypoints";
    return out;
  }
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const DofVector& a = path[i];
    const DofVector& b = path[i + 1];
    double steps_needed = 1.0;
    for (int d = 0; d < robot->dof_count; ++d) {
      const DofModel& m = robot->dofs[static_cast<std::size_t>(d)];
      steps_needed = std::max(steps_needed, std::fabs(b[d] - a[d]) / (m.upper - m.lower) / resolution);
    }
    const long steps = static_cast<long>(std::ceil(steps_needed));
    for (long s = (i == 0 ? 0 : 1); s <= steps; ++s) {
      const double t = static_cast<double>(s) / static_cast<double>(steps);
      const DofVector q = a + t * (b - a);
      ++out.samples;
      for (int d = 0; d < robot->dof_count; ++d) {
        const DofModel& m = robot->dofs[static_cast<std::size_t>(d)];
        const double slack = 1e-9 * (m.upper - m.lower);
        if (!(q[d] >= m.lower - slack && q[d] <= m.upper + slack)) {
          std::ostringstream msg;
          msg << "out of range: " << m.name.c_str() << " = " << q[d] << " rad";
          out = PathCheck{false, static_cast<int>(i), t, msg.str(), out.samples, Contact{}};
          return out;
        }
      }
      Contact c;
      if (!world->config_free(q, &c)) {
        out = PathCheck{false, static_cast<int>(i), t, "collision: " + contact_text(*world, c), out.samples, c};
        return out;
      }
    }
  }
  return out;
}

}  // namespace handplan::io
