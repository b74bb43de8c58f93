// Developer tool: which robot shape pairs touch, and how often, over random
// configurations of the WHOLE robot (arm and hand), with the tight shapes and
// no padding. tools/dev/self_collision_survey samples the hand only; this one
// is for choosing an arm's allowed pairs (sah_tx90: docs/ROBOTS.md).
//   robot_self_survey ROBOT.json [--samples N] [--seed S] [--arm-only]
// Prints per shape pair the fraction of samples in contact, marking pairs the
// robot file already allows: a pair near 100% is structural (a candidate for
// extra_allowed_collisions); one well below is a real collision to keep.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <map>
#include <memory>

#include "handplan/geometry/collision_world.hpp"
#include "handplan/planner/rng.hpp"
#include "robot_io.hpp"

using namespace handplan;

int main(int argc, char** argv) {
  CLI::App app{"Survey the robot's shape pairs over random configurations"};
  std::string robot_path;
  int samples = 5000;
  std::uint64_t seed = 1;
  bool arm_only = false;
  double min_percent = 0.05;
  app.add_option("robot", robot_path, "Robot file")->required();
  app.add_option("--samples", samples, "Random configurations (uniform in the joint ranges)");
  app.add_option("--seed", seed, "Seed");
  app.add_flag("--arm-only", arm_only, "Hand at the open posture (proximal 0, medial 4, thumb rotation 45 deg)");
  app.add_option("--min-percent", min_percent, "Print pairs touching in at least this many percent of samples");
  CLI11_PARSE(app, argc, argv);

  auto robot = io::load_robot(robot_path);
  const RobotModel& r = *robot;
  std::map<std::pair<int, int>, int> counts;
  Rng rng(seed);
  FramePoses poses;
  for (int i = 0; i < samples; ++i) {
    DofVector q = DofVector::Zero(r.dof_count);
    for (int d = 0; d < r.dof_count; ++d) {
      const DofModel& m = r.dofs[static_cast<std::size_t>(d)];
      q[d] = rng.uniform(m.lower, m.upper);
    }
    if (arm_only) {
      for (int d = r.arm_dofs; d < r.dof_count; ++d) q[d] = 0.0;
      for (const char* f : {"thumb_medial", "index_medial", "middle_medial", "ring_medial"}) q[find_dof(r, f)] = deg_to_rad(4.0);
      q[find_dof(r, "thumb_rotation")] = deg_to_rad(45.0);
    }
    forward_kinematics(r, q, poses);
    for (int a = 0; a < r.shape_count; ++a) {
      const RobotShape& sa = r.shapes[static_cast<std::size_t>(a)];
      for (int b = a + 1; b < r.shape_count; ++b) {
        const RobotShape& sb = r.shapes[static_cast<std::size_t>(b)];
        if (sa.frame == sb.frame) continue;
        const PlacedShape pa{&sa.shape, poses.world[static_cast<std::size_t>(sa.frame)] * sa.shape.local, 0.0};
        const PlacedShape pb{&sb.shape, poses.world[static_cast<std::size_t>(sb.frame)] * sb.shape.local, 0.0};
        if (shapes_intersect(pa, pb)) counts[{a, b}] += 1;
      }
    }
  }
  std::printf("%d random configurations%s; pairs in contact (tight shapes, no padding):\n", samples,
              arm_only ? " of the arm (open hand)" : "");
  for (const auto& [p, n] : counts) {
    const double pct = 100.0 * n / samples;
    if (pct < min_percent) continue;
    const RobotShape& sa = r.shapes[static_cast<std::size_t>(p.first)];
    const RobotShape& sb = r.shapes[static_cast<std::size_t>(p.second)];
    const bool allowed = frames_allowed(r, sa.frame, sb.frame);
    std::printf("  %6.2f%%  %-20s vs %-20s  frames %s-%s%s\n", pct, sa.name.c_str(), sb.name.c_str(),
                r.frames[static_cast<std::size_t>(sa.frame)].name.c_str(),
                r.frames[static_cast<std::size_t>(sb.frame)].name.c_str(), allowed ? "  (allowed)" : "");
  }
  return 0;
}
