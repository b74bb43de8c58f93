// The properties every committed scene must have (docs/SCENARIOS.md), checked
// with the planner's own checker: start and goal valid (joint ranges, PMD map,
// collision-free with the paddings the planner uses), and the direct straight
// motion start -> goal colliding when sampled at the scenario's edge
// resolution by the planner's local planner (bisection order, as a roadmap
// edge would be). Host only.
#pragma once

#include <memory>
#include <string>

#include "handplan/planner/planning_space.hpp"
#include "scenario_io.hpp"

namespace handplan::scenes {

struct EndpointVerdict {
  bool valid = false;
  std::string problem;       // empty when valid: range, PMD map, or the colliding pair
};

struct DirectVerdict {
  bool collides = false;     // some sample of the segment is invalid
  std::string contact;       // what the first invalid sample (in bisection order) hits
  double t = 0.0;            // where on the segment (0 start .. 1 goal)
  long checks = 0;           // samples checked
};

// One scenario's robot, start and goal; scenes can be swapped (the generator
// draws many). The checker is large: heap-allocated once.
class SceneProbe {
 public:
  explicit SceneProbe(const io::ScenarioFile& s);
  ~SceneProbe();

  // Against `scene` (the scenario's own when null).
  EndpointVerdict start(const Scene* scene = nullptr);
  EndpointVerdict goal(const Scene* scene = nullptr);
  DirectVerdict direct(const Scene* scene = nullptr);
  // The direct motion of the robot's RIGID part only: the shapes on the arm
  // and on the palm (frames not driven by a hand DOF), which no hand motion
  // can move out of the way. FIND PATH keeps the arm on this line (ρ aside),
  // so an obstacle in this sweep is one the PMD planner cannot pass by hand
  // motions alone.
  DirectVerdict rigid_direct(const Scene* scene = nullptr);
  // The edge resolution the direct check samples at (the scenario's planner.edge_resolution).
  double resolution() const { return resolution_; }

  // Planning coordinates of start and goal (valid only when both are in range and in the map).
  const DofVector& start_x() const { return xs_; }
  const DofVector& goal_x() const { return xg_; }

 private:
  DirectVerdict direct_with(ConfigChecker& checker, const Scene* scene);
  EndpointVerdict endpoint(const io::GivenConfig& c, const DofVector& x, Status st, const char* which,
                           const Scene* scene);
  void bind(const Scene* scene);

  const io::ScenarioFile& s_;
  std::unique_ptr<ConfigChecker> checker_;
  std::unique_ptr<RobotModel> rigid_robot_;      // the robot without its hand shapes
  std::unique_ptr<ConfigChecker> rigid_checker_;
  DofVector xs_, xg_;
  Status start_status_ = Status::InvalidArgument;
  Status goal_status_ = Status::InvalidArgument;
  double resolution_ = 0.0;
};

}  // namespace handplan::scenes
