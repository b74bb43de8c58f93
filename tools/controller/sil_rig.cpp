#include "sil_rig.hpp"

#include <cmath>
#include <stdexcept>

#include "limits_io.hpp"

namespace handplan::controller {

std::vector<handplan_obstacle> obstacles_from_scene(const Scene& scene) {
  std::vector<handplan_obstacle> out;
  for (int i = 0; i < scene.count; ++i) out.push_back(firmware::obstacle_view(scene.obstacles[static_cast<std::size_t>(i)]));
  return out;
}

SilRig::SilRig(const RigOptions& options) : scenario_(io::load_scenario(options.scenario)) {
  const RobotModel& robot = *scenario_.robot;
  limits_ = io::load_limits(io::limits_path_for_robot_file(scenario_.robot_info.path), robot);
  for (int i = 0; i < robot.dof_count; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    velocity_.push_back(limits_.velocity[k]);
    acceleration_.push_back(limits_.acceleration[k]);
    jerk_.push_back(limits_.jerk[k]);
    start_.push_back(scenario_.start.q[i]);
    goal_.push_back(scenario_.goal.q[i]);
  }
  robot_ = std::make_unique<handplan_robot>();
  robot_->model = robot;
  robot_->planner = scenario_.params;  // the robot's defaults and the scenario's planner block

  sim::MockConfig mc;
  if (sim::default_mock_config(robot, &mc) != Status::Ok) throw std::runtime_error("the mock refuses the robot");
  mc.noise = options.noise;
  mc.noise_seed = options.noise_seed;
  mc.contact_check_every = options.contact_check_every;
  mc.arm.command_latency = mc.hand.command_latency = options.command_latency;
  mc.arm.state_latency = mc.hand.state_latency = options.state_latency;
  mock_ = std::make_unique<sim::MockRobot>();
  const Status st = mock_->init(mc, &robot, scenario_.scene.get(), start_.data(), robot.dof_count);
  if (st != Status::Ok) throw std::runtime_error(std::string("mock init: ") + status_name(st));
  hal_.devices = mock_->robot_hal();
  obstacles_ = obstacles_from_scene(*scenario_.scene);
}

handplan_config SilRig::config() const {
  handplan_config c;
  handplan_default_config(&c);
  c.robot = robot_.get();
  c.hal = &hal_;
  c.arm_dofs = scenario_.robot->arm_dofs;
  c.hand_dofs = kHandDofs;
  c.period = mock_->config().period;
  c.max_velocity = velocity_.data();
  c.max_acceleration = acceleration_.data();
  c.max_jerk = jerk_.data();
  c.limit_count = scenario_.robot->dof_count;
  return c;
}

handplan_plan_request SilRig::request(std::uint64_t seed) const {
  handplan_plan_request r;
  handplan_default_plan_request(&r);
  r.start = start_.data();
  r.goal = goal_.data();
  r.dof_count = dof_count();
  r.seed = seed;
  const PlannerParams& p = scenario_.params;
  r.max_checks = p.max_checks;
  r.max_dimension = p.max_dimension;
  r.edge_mode = p.mode == EdgeMode::Paper ? HANDPLAN_EDGES_PAPER : HANDPLAN_EDGES_LAZY;
  return r;
}

handplan_plan_request SilRig::request() const { return request(scenario_.params.seed); }

double max_joint_difference(const double* a, const double* b, int n) {
  double worst = 0.0;
  for (int i = 0; i < n; ++i) worst = std::fmax(worst, std::fabs(a[i] - b[i]));
  return worst;
}

}  // namespace handplan::controller
