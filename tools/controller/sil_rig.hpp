// The software-in-the-loop rig: a scenario, its robot and limits loaded from
// config/, the SIL mock of the devices, and the firmware API's configuration
// pointing at them. The controller process and the SIL tests drive the same
// rig; the firmware API cannot tell it from real drivers. Host only.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "handplan/firmware_bindings.hpp"
#include "handplan/handplan.h"
#include "handplan/planner/trajectory.hpp"
#include "handplan/sim/mock_robot.hpp"
#include "scenario_io.hpp"

namespace handplan::controller {

struct RigOptions {
  std::string scenario;          // a scenario file
  bool noise = true;             // the mock's seeded sensor noise
  std::uint64_t noise_seed = 1;
  int command_latency = 1;       // cycles (a 1 kHz bus: one frame each way)
  int state_latency = 1;
  int contact_check_every = 1;   // the mock checks the executed state every n steps (0: never)
};

// The scene as the firmware API takes it; the result points into `scene`
// (names, convex vertices), which must outlive its use.
std::vector<handplan_obstacle> obstacles_from_scene(const Scene& scene);

class SilRig {
 public:
  // Loads the scenario, the robot's limits file (<robot>_limits.json) and
  // sets up the mock at the scenario's start. Throws io::LoadError for bad
  // files, std::runtime_error if the mock refuses the configuration.
  explicit SilRig(const RigOptions& options);
  SilRig(const SilRig&) = delete;
  SilRig& operator=(const SilRig&) = delete;

  // The firmware configuration (defaults plus this robot, devices and limits).
  handplan_config config() const;
  const std::vector<handplan_obstacle>& obstacles() const { return obstacles_; }
  // The scenario's query (start and goal point into the rig) with its planner
  // block's max_checks, max_dimension and mode (the rest of the block reaches
  // the planner through the handplan_robot's planner parameters), seeded with
  // `seed` or the scenario's planner.seed.
  handplan_plan_request request(std::uint64_t seed) const;
  handplan_plan_request request() const;

  // One simulated control period after the controller's tick: the devices move.
  void step() { mock_->step(); }

  sim::MockRobot& mock() { return *mock_; }
  const io::ScenarioFile& scenario() const { return scenario_; }
  const RobotModel& robot() const { return *scenario_.robot; }
  const MotionLimits& limits() const { return limits_; }
  int dof_count() const { return scenario_.robot->dof_count; }
  std::vector<double> start() const { return start_; }
  std::vector<double> goal() const { return goal_; }

 private:
  io::ScenarioFile scenario_;
  MotionLimits limits_;
  std::vector<double> velocity_, acceleration_, jerk_;
  std::vector<double> start_, goal_;
  std::unique_ptr<handplan_robot> robot_;
  std::unique_ptr<sim::MockRobot> mock_;
  handplan_hal hal_{};
  std::vector<handplan_obstacle> obstacles_;
};

// Largest distance between two configurations, joint by joint (rad).
double max_joint_difference(const double* a, const double* b, int n);

}  // namespace handplan::controller
