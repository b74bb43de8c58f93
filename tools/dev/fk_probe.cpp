// Developer tool: world positions (mm) of the palm and the fingertips.
//   fk_probe ROBOT.json ARM_DEG... HAND_DEG(13)
#include <cstdio>
#include <cstdlib>

#include "handplan/geometry/kinematics.hpp"
#include "robot_io.hpp"

using namespace handplan;

int main(int argc, char** argv) {
  io::RobotInfo info;
  auto robot = io::load_robot(argv[1], &info);
  if (argc != 2 + robot->dof_count) {
    std::fprintf(stderr, "usage: %s ROBOT.json %d joint values (deg)\n", argv[0], robot->dof_count);
    return 2;
  }
  DofVector q(robot->dof_count);
  for (int d = 0; d < robot->dof_count; ++d) q[d] = deg_to_rad(std::atof(argv[2 + d]));
  FramePoses poses;
  forward_kinematics(*robot, q, poses);
  auto show = [&](const char* frame, const Vec3& local) {
    const Vec3 p = poses.world[static_cast<std::size_t>(find_frame(*robot, frame))].apply(local) * 1000.0;
    std::printf("%-16s %8.1f %8.1f %8.1f\n", frame, p.x(), p.y(), p.z());
  };
  show("palm", Vec3::Zero());
  show("palm", Vec3(0.32, 0, 0));
  for (const char* f : {"thumb_distal", "index_distal", "middle_distal", "ring_distal"}) show(f, info.fingertip);
  for (const char* f : {"index_abduction", "middle_abduction", "ring_abduction"}) show(f, Vec3::Zero());
  const Mat3& R = poses.world[static_cast<std::size_t>(find_frame(*robot, "palm"))].R;
  std::printf("palm axes: x %.2f %.2f %.2f | y %.2f %.2f %.2f | z %.2f %.2f %.2f\n", R(0, 0), R(1, 0), R(2, 0), R(0, 1),
              R(1, 1), R(2, 1), R(0, 2), R(1, 2), R(2, 2));
  return 0;
}
