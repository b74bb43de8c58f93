#include "handplan/geometry/robot_model.hpp"

namespace handplan {

int find_frame(const RobotModel& robot, const char* name) noexcept {
  for (int i = 0; i < robot.frame_count; ++i) {
    if (robot.frames[static_cast<std::size_t>(i)].name == name) return i;
  }
  return -1;
}

int find_dof(const RobotModel& robot, const char* name) noexcept {
  for (int i = 0; i < robot.dof_count; ++i) {
    if (robot.dofs[static_cast<std::size_t>(i)].name == name) return i;
  }
  return -1;
}

}  // namespace handplan
