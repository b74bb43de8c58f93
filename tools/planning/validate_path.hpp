// An independent dense re-check of a path in joint space: used by
// `handplan validate` and by the tests. It does not use the planner's local
// planner: it interpolates each segment linearly in joint values so that no
// DOF moves more than `resolution` (normalized units) between samples, and
// checks joint ranges, self-collision and the scene with the robot's real
// (unpadded) shapes. Why unpadded: the planner checks the padded robot at its
// edge resolution; between two of its samples the hand moves less than the
// padding, so the real shapes stay clear. See docs/PLANNER.md.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "handplan/geometry/collision_world.hpp"
#include "robot_io.hpp"

namespace handplan::io {

inline constexpr double kValidateResolution = 0.002;

// The default resolution for a robot: kValidateResolution scaled like the
// robot's own default edge resolution against the paper's (0.01), never
// coarser. sah_arm3: 0.002 (a fingertip moves at most ~2 mm per sample);
// sah_tx90 (edge resolution 0.0015, docs/ROBOTS.md): 0.0003, about the same
// metres per sample on its 540-degree joints. The scenario's own planner block
// does not change it: a coarse planner must not make its check coarser.
double default_validate_resolution(const RobotInfo& robot);

// The most samples one validation takes (about a minute of checks): a finer
// resolution is refused rather than run for hours or counted past a long.
inline constexpr std::int64_t kMaxValidateSamples = 10'000'000;

struct PathCheck {
  bool valid = true;
  bool refused = false;      // not checked: the resolution needs more than kMaxValidateSamples (reason says how many)
  int bad_segment = -1;      // first segment (i -> i+1) with a bad sample
  double bad_t = 0.0;        // where on it (0..1)
  int bad_dof = -1;          // for "out of range": the DOF, and its value (rad)
  double bad_value = 0.0;
  std::string reason;        // "out of range: ...", "collision: a vs b (scene)"
  std::int64_t samples = 0;
  Contact contact;           // the pair that collided (kind None for a range violation)
};

// The samples validate_path takes on `path` at `resolution` (every segment
// cut so that no DOF moves more than `resolution` of its range per sample),
// or -1 when that is more than kMaxValidateSamples, or the resolution is not
// a positive finite number, or a waypoint is not finite.
std::int64_t validate_sample_count(const RobotModel& robot, const std::vector<DofVector>& path, double resolution);

PathCheck validate_path(const RobotModel& robot, const Scene& scene, const std::vector<DofVector>& path,
                        double resolution = kValidateResolution);

// The same checker kept for many paths in one scene (the sweep, the fuzz
// target): the unpadded robot and its collision world are set up once.
class PathValidator {
 public:
  PathValidator(const RobotModel& robot, const Scene& scene);
  PathValidator(const PathValidator&) = delete;
  PathValidator& operator=(const PathValidator&) = delete;
  // Another scene for the same robot (the world's self-pair proof is kept).
  void set_scene(const Scene& scene);
  PathCheck check(const std::vector<DofVector>& path, double resolution);

 private:
  std::unique_ptr<RobotModel> robot_;  // the robot with both paddings 0
  std::unique_ptr<Scene> scene_;
  std::unique_ptr<CollisionWorld> world_;
  bool ready_ = false;
};

}  // namespace handplan::io
