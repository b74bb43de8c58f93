// The firmware API on the SIL mock, on a simulated clock (no sleeping): plan
// -> execute on both paper scenarios over seeded sweeps, every injected fault
// kind ending in a controlled stop with its own code, misuse of the API, and
// no heap use while planning and ticking.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "alloc_counter.hpp"
#include "handplan/geometry/kinematics.hpp"
#include "handplan/handplan.h"
#include "sil_rig.hpp"
#include "test_support.hpp"

namespace {

using handplan::controller::RigOptions;
using handplan::controller::SilRig;
namespace sim = handplan::sim;

std::string scenario_path(const char* name) {
  return handplan::test::source_dir() + "/config/scenarios/" + name + ".json";
}

// Shuts the firmware down at the end of a test case, whatever happened.
struct FirmwareSession {
  FirmwareSession() = default;
  FirmwareSession(const FirmwareSession&) = delete;
  FirmwareSession& operator=(const FirmwareSession&) = delete;
  ~FirmwareSession() { handplan_shutdown(); }
};

// The suite runs against both firmware libraries (tests/CMakeLists.txt): the
// full one, and the connect-only one of the MCU board (no FIND PATH).
#ifndef HANDPLAN_TEST_FIRMWARE_CONNECT_ONLY
constexpr bool kFullLibrary = true;
#else
constexpr bool kFullLibrary = false;
#endif

constexpr std::int64_t kPlanBudget = 40;  // checks per plan step, as the controller

// One control period: the firmware's tick, then the devices move.
handplan_status cycle(SilRig& rig) {
  const handplan_status st = handplan_tick();
  rig.step();
  return st;
}

// init + scene; REQUIREs success.
void start_firmware(SilRig& rig, const handplan_config* config = nullptr) {
  const handplan_config c = config != nullptr ? *config : rig.config();
  REQUIRE(handplan_init(&c) == HANDPLAN_OK);
  const auto& obstacles = rig.obstacles();
  REQUIRE(handplan_set_scene(obstacles.data(), static_cast<int>(obstacles.size())) == HANDPLAN_OK);
}

// Plans inside the control loop (tick, devices, plan step) until the query
// ends; returns its status and the cycles it took.
handplan_status plan_in_loop(SilRig& rig, std::uint64_t seed, int* cycles_out = nullptr) {
  const handplan_plan_request request = rig.request(seed);
  handplan_status st = handplan_plan_begin(&request);
  if (st != HANDPLAN_OK) return st;
  int cycles = 0;
  do {
    REQUIRE(cycle(rig) == HANDPLAN_OK);  // holding while planning
    st = handplan_plan_step(kPlanBudget);
    ++cycles;
  } while (st == HANDPLAN_IN_PROGRESS && cycles < 100000);
  if (cycles_out != nullptr) *cycles_out = cycles;
  return st;
}

struct Execution {
  handplan_status last = HANDPLAN_OK;
  int cycles = 0;
  double max_following_error = 0.0;   // rad, as the firmware measured it
  double max_fingertip_lag = 0.0;     // m: executed vs commanded (latency-shifted) fingertips and frame origins
  bool goal_reached = false;
};

// Ticks until the execution ends (at rest at the goal, stopped, or a fault
// at rest) or max_cycles pass. Also measures how far the executed robot's
// frames are from the commanded configuration of `lag` ticks before (the
// bus latency), in metres.
Execution run_execution(SilRig& rig, int max_cycles, int lag) {
  Execution e;
  const handplan::RobotModel& robot = rig.robot();
  const int n = rig.dof_count();
  std::vector<std::vector<double>> history;
  handplan::FramePoses truth_poses, command_poses;
  handplan::DofVector truth(n), commanded(n);
  for (; e.cycles < max_cycles; ++e.cycles) {
    e.last = cycle(rig);
    handplan_execution_info info;
    REQUIRE(handplan_get_execution(&info) == HANDPLAN_OK);
    history.emplace_back(info.setpoint, info.setpoint + n);
    if (info.state == HANDPLAN_STATE_EXECUTING && history.size() > static_cast<std::size_t>(lag)) {
      rig.mock().true_positions(truth.data(), n);
      const std::vector<double>& old = history[history.size() - 1 - static_cast<std::size_t>(lag)];
      for (int i = 0; i < n; ++i) commanded[i] = old[static_cast<std::size_t>(i)];
      handplan::forward_kinematics(robot, truth, truth_poses);
      handplan::forward_kinematics(robot, commanded, command_poses);
      for (int f = 0; f < robot.frame_count; ++f) {
        const double d = (truth_poses.world[static_cast<std::size_t>(f)].t - command_poses.world[static_cast<std::size_t>(f)].t).norm();
        e.max_fingertip_lag = std::fmax(e.max_fingertip_lag, d);
      }
    }
    e.max_following_error = std::fmax(e.max_following_error, info.max_following_error);
    if (info.state == HANDPLAN_STATE_FAULTED) break;
    if (info.state == HANDPLAN_STATE_IDLE && e.last != HANDPLAN_IN_PROGRESS) {
      e.goal_reached = info.goal_reached != 0;
      break;
    }
  }
  return e;
}

double true_goal_error(SilRig& rig) {
  const int n = rig.dof_count();
  std::vector<double> q(static_cast<std::size_t>(n));
  REQUIRE(rig.mock().true_positions(q.data(), n));
  const std::vector<double> goal = rig.goal();
  return handplan::controller::max_joint_difference(q.data(), goal.data(), n);
}

double max_true_speed(SilRig& rig) {
  double v = 0.0;
  for (int j = 0; j < rig.mock().arm_joints(); ++j) v = std::fmax(v, std::fabs(rig.mock().joint(sim::Device::Arm, j).velocity));
  for (int j = 0; j < handplan::kHandDofs; ++j) v = std::fmax(v, std::fabs(rig.mock().joint(sim::Device::Hand, j).velocity));
  return v;
}

constexpr double kGoalTolerance = 2e-3;  // rad per joint, true positions, at rest

}  // namespace

TEST_CASE("firmware: plan -> execute reaches the goal on both scenarios, no contact (seeded sweep)") {
  const int runs = handplan::test::sweep_count(10);
  const std::uint64_t seed0 = handplan::test::sweep_seed(1);
  double worst_following = 0.0, worst_lag = 0.0, worst_goal = 0.0;
  for (const char* name : {"iros09-scenario1", "iros09-scenario2"}) {
    for (int r = 0; r < runs; ++r) {
      const std::uint64_t seed = seed0 + static_cast<std::uint64_t>(r);
      CAPTURE(name);
      CAPTURE(seed);
      RigOptions opt;
      opt.scenario = scenario_path(name);
      opt.noise_seed = seed;
      SilRig rig(opt);
      FirmwareSession session;
      start_firmware(rig);
      int plan_cycles = 0;
      REQUIRE(plan_in_loop(rig, seed, &plan_cycles) == HANDPLAN_OK);
      handplan_plan_info plan;
      REQUIRE(handplan_get_plan_info(&plan) == HANDPLAN_OK);
      CHECK(plan.solved == 1);
      CHECK(plan.waypoint_count >= 2);
      REQUIRE(handplan_execute() == HANDPLAN_OK);
      handplan_execution_info info;
      REQUIRE(handplan_get_execution(&info) == HANDPLAN_OK);
      const int expected = static_cast<int>(std::ceil(info.trajectory_duration / 1e-3));
      const Execution e = run_execution(rig, expected + 2000, 2);
      CHECK(e.goal_reached);
      CHECK(e.last == HANDPLAN_OK);
      CHECK(rig.mock().contact_cycle() == -1);
      const double goal_error = true_goal_error(rig);
      CHECK(goal_error < kGoalTolerance);
      CHECK(e.max_following_error < 0.02);
      CHECK(e.max_fingertip_lag < rig.robot().scene_padding / 2.0);
      worst_following = std::fmax(worst_following, e.max_following_error);
      worst_lag = std::fmax(worst_lag, e.max_fingertip_lag);
      worst_goal = std::fmax(worst_goal, goal_error);
    }
  }
  MESSAGE("worst over ", 2 * runs, " runs: following error ", worst_following * 1e3, " mrad; executed frame origins vs "
          "the latency-shifted command ", worst_lag * 1e3, " mm (scene padding 5 mm); goal error ", worst_goal * 1e3,
          " mrad");
}

namespace {

struct FaultCase {
  std::string name;
  sim::FaultKind kind;
  sim::Device device;
  handplan_status expected;
  int detect_within;  // cycles from the injection to the tick that reports it
};

// Plans scenario 1, starts executing, and injects `f` (its joint and cycle
// filled here) `after` cycles into the execution, on the joint that moves
// most in the first segment. Returns the cycle of the injection.
std::int64_t execute_and_inject(SilRig& rig, sim::FaultInjection f, int after) {
  REQUIRE(plan_in_loop(rig, 3) == HANDPLAN_OK);
  handplan_plan_info plan;
  REQUIRE(handplan_get_plan_info(&plan) == HANDPLAN_OK);
  std::vector<double> path(static_cast<std::size_t>(plan.waypoint_count * plan.dof_count));
  int count = 0;
  REQUIRE(handplan_get_path(path.data(), plan.waypoint_count, &count) == HANDPLAN_OK);
  const int arm = rig.robot().arm_dofs;
  int best = -1;
  double best_move = -1.0;
  for (int i = 0; i < plan.dof_count; ++i) {
    const bool on_device = f.device == sim::Device::Arm ? i < arm : i >= arm;
    const double move = std::fabs(path[static_cast<std::size_t>(plan.dof_count + i)] - path[static_cast<std::size_t>(i)]);
    if (on_device && move > best_move) {
      best_move = move;
      best = i;
    }
  }
  REQUIRE(best >= 0);
  f.joint = f.device == sim::Device::Arm ? best : best - arm;
  REQUIRE(handplan_execute() == HANDPLAN_OK);
  for (int k = 0; k < after; ++k) REQUIRE(cycle(rig) == HANDPLAN_IN_PROGRESS);
  f.at_cycle = rig.mock().clock().cycles();
  REQUIRE(rig.mock().inject(f) == handplan::Status::Ok);
  return f.at_cycle;
}

}  // namespace

TEST_CASE("firmware: every injected fault ends in a controlled stop with its own code and no contact") {
  if (!kFullLibrary) {
    MESSAGE("the injection schedule is set on FIND PATH's path, which the connect-only library does not plan");
    return;
  }
  const FaultCase cases[] = {
      {"comm_loss", sim::FaultKind::CommLoss, sim::Device::Arm, HANDPLAN_FAULT_COMM_LOST, 14},
      {"stuck_joint", sim::FaultKind::StuckJoint, sim::Device::Arm, HANDPLAN_FAULT_FOLLOWING_ERROR, 300},
      {"encoder_jump", sim::FaultKind::EncoderJump, sim::Device::Hand, HANDPLAN_FAULT_ENCODER_JUMP, 4},
      {"over_current", sim::FaultKind::OverCurrent, sim::Device::Hand, HANDPLAN_FAULT_OVER_CURRENT, 4},
      {"driver_reset", sim::FaultKind::DriverReset, sim::Device::Arm, HANDPLAN_FAULT_DRIVER_RESET, 4},
      {"estop", sim::FaultKind::EStop, sim::Device::Arm, HANDPLAN_FAULT_ESTOP, 4},
      {"corrupt_command", sim::FaultKind::CorruptCommand, sim::Device::Hand, HANDPLAN_FAULT_INVALID_COMMAND, 5},
  };
  constexpr int kRestWithin = 1500;  // cycles from detection to rest (the arm brakes from full speed)
  std::set<int> codes;
  for (const FaultCase& fc : cases) {
    CAPTURE(fc.name);
    RigOptions opt;
    opt.scenario = scenario_path("iros09-scenario1");
    SilRig rig(opt);
    FirmwareSession session;
    // The injection schedule (400 cycles in, on the joint that moves most in
    // the first segment, detection within the bounds above) is set on FIND
    // PATH's path for this scene and seed, whose first segment is long.
    handplan_config config = rig.config();
    config.planner = HANDPLAN_PLANNER_PMD;
    start_firmware(rig, &config);
    sim::FaultInjection f;
    f.kind = fc.kind;
    f.device = fc.device;
    f.duration = fc.kind == sim::FaultKind::CommLoss ? 5000 : 0;
    if (fc.kind == sim::FaultKind::EncoderJump) f.magnitude = 0.2;
    if (fc.kind == sim::FaultKind::OverCurrent) f.magnitude = 1000.0;
    if (fc.kind == sim::FaultKind::CorruptCommand) f.magnitude = std::numeric_limits<double>::quiet_NaN();
    if (fc.kind == sim::FaultKind::DriverReset) f.duration = 1;
    const std::int64_t injected = execute_and_inject(rig, f, 400);

    int detected_after = -1;
    handplan_status st = HANDPLAN_IN_PROGRESS;
    for (int k = 1; k <= 400 && detected_after < 0; ++k) {
      st = cycle(rig);
      if (st != HANDPLAN_IN_PROGRESS) detected_after = k;
    }
    CHECK(st == fc.expected);
    MESSAGE(fc.name, ": ", std::string(handplan_status_name(st)), " reported ", detected_after, " cycles after the injection");
    REQUIRE(detected_after > 0);
    CHECK(detected_after <= fc.detect_within);
    handplan_execution_info info;
    REQUIRE(handplan_get_execution(&info) == HANDPLAN_OK);
    CHECK(info.fault == fc.expected);
    CHECK(info.fault_cycle >= 0);

    // The stop: every joint at rest (truth) within kRestWithin, the firmware in FAULTED, no contact.
    int rest_after = -1;
    for (int k = 0; k < kRestWithin + 1000; ++k) {
      CHECK(cycle(rig) == fc.expected);  // every tick says the same until recover
      REQUIRE(handplan_get_execution(&info) == HANDPLAN_OK);
      if (rest_after < 0 && max_true_speed(rig) < 1e-6 && info.state == HANDPLAN_STATE_FAULTED) rest_after = k;
      if (rest_after >= 0 && k > rest_after + 50) break;
    }
    MESSAGE(fc.name, ": at rest ", rest_after, " cycles after detection");
    CHECK(rest_after >= 0);
    CHECK(rest_after <= kRestWithin);
    CHECK(info.state == HANDPLAN_STATE_FAULTED);
    CHECK(rig.mock().contact_cycle() == -1);
    codes.insert(static_cast<int>(st));
    (void)injected;

    // Misuse while faulted, then recovery once the cause is gone.
    const handplan_plan_request request = rig.request(1);
    CHECK(handplan_plan_begin(&request) == HANDPLAN_ERR_FAULTED);
    CHECK(handplan_execute() == HANDPLAN_ERR_FAULTED);
    if (fc.kind == sim::FaultKind::EStop) {
      CHECK(handplan_recover() == HANDPLAN_FAULT_ESTOP);  // still pressed
    }
    rig.mock().clear_injections();
    for (int k = 0; k < 30; ++k) cycle(rig);
    CHECK(handplan_recover() == HANDPLAN_OK);
    CHECK(cycle(rig) == HANDPLAN_OK);
    REQUIRE(handplan_get_execution(&info) == HANDPLAN_OK);
    CHECK(info.state == HANDPLAN_STATE_IDLE);
  }
  CHECK(codes.size() == std::size(cases));  // each kind its own code
}

TEST_CASE("firmware: with the following-error guard relaxed, a stuck joint is reported by the drive as a stall") {
  RigOptions opt;
  opt.scenario = scenario_path("iros09-scenario1");
  SilRig rig(opt);
  FirmwareSession session;
  handplan_config config = rig.config();
  config.following_error_limit = 3.0;
  start_firmware(rig, &config);
  sim::FaultInjection f;
  f.kind = sim::FaultKind::StuckJoint;
  f.device = sim::Device::Arm;
  f.duration = 0;
  execute_and_inject(rig, f, 400);
  handplan_status st = HANDPLAN_IN_PROGRESS;
  for (int k = 0; k < 2000 && st == HANDPLAN_IN_PROGRESS; ++k) st = cycle(rig);
  CHECK(st == HANDPLAN_FAULT_STALL);
  for (int k = 0; k < 2500; ++k) cycle(rig);
  CHECK(max_true_speed(rig) < 1e-6);
  CHECK(rig.mock().contact_cycle() == -1);
}

TEST_CASE("firmware: a requested stop brakes along the path and ends at rest with stopped") {
  RigOptions opt;
  opt.scenario = scenario_path("iros09-scenario2");
  SilRig rig(opt);
  FirmwareSession session;
  start_firmware(rig);
  REQUIRE(plan_in_loop(rig, 1) == HANDPLAN_OK);
  REQUIRE(handplan_execute() == HANDPLAN_OK);
  for (int k = 0; k < 700; ++k) REQUIRE(cycle(rig) == HANDPLAN_IN_PROGRESS);
  REQUIRE(handplan_stop() == HANDPLAN_OK);
  handplan_status st = HANDPLAN_IN_PROGRESS;
  int k = 0;
  for (; k < 3000 && st == HANDPLAN_IN_PROGRESS; ++k) st = cycle(rig);
  CHECK(st == HANDPLAN_STOPPED);
  handplan_execution_info info;
  REQUIRE(handplan_get_execution(&info) == HANDPLAN_OK);
  CHECK(info.state == HANDPLAN_STATE_IDLE);
  CHECK(info.goal_reached == 0);
  CHECK(info.fault == HANDPLAN_OK);
  CHECK(true_goal_error(rig) > 0.01);  // stopped short of the goal
  for (int j = 0; j < 200; ++j) CHECK(cycle(rig) == HANDPLAN_OK);  // holds
  CHECK(max_true_speed(rig) < 1e-6);
  CHECK(rig.mock().contact_cycle() == -1);
  // A path from here is a new plan: the old one no longer starts where the robot is.
  CHECK(handplan_execute() == HANDPLAN_ERR_NOT_AT_START);
}

TEST_CASE("firmware: bad use of the API returns a status and never crashes") {
  RigOptions opt;
  opt.scenario = scenario_path("iros09-scenario2");
  SilRig rig(opt);
  handplan_shutdown();  // whatever an earlier case left

  // Before init.
  CHECK(handplan_tick() == HANDPLAN_ERR_NOT_INITIALIZED);
  CHECK(handplan_plan_step(10) == HANDPLAN_ERR_NOT_INITIALIZED);
  CHECK(handplan_execute() == HANDPLAN_ERR_NOT_INITIALIZED);
  CHECK(handplan_stop() == HANDPLAN_ERR_NOT_INITIALIZED);
  CHECK(handplan_recover() == HANDPLAN_ERR_NOT_INITIALIZED);
  CHECK(handplan_plan_cancel() == HANDPLAN_ERR_NOT_INITIALIZED);
  CHECK(handplan_shutdown() == HANDPLAN_ERR_NOT_INITIALIZED);
  CHECK(handplan_set_scene(nullptr, 0) == HANDPLAN_ERR_NOT_INITIALIZED);
  handplan_execution_info info;
  CHECK(handplan_get_execution(&info) == HANDPLAN_ERR_NOT_INITIALIZED);
  CHECK(info.state == HANDPLAN_STATE_UNINITIALIZED);
  CHECK(handplan_get_execution(nullptr) == HANDPLAN_ERR_INVALID_ARGUMENT);

  // Bad configurations.
  CHECK(handplan_init(nullptr) == HANDPLAN_ERR_INVALID_ARGUMENT);
  const handplan_config good = rig.config();
  handplan_config c = good;
  c.abi_version = HANDPLAN_ABI_VERSION + 1;
  CHECK(handplan_init(&c) == HANDPLAN_ERR_ABI_MISMATCH);
  c = good;
  c.arm_dofs = good.arm_dofs + 1;
  CHECK(handplan_init(&c) == HANDPLAN_ERR_INVALID_ARGUMENT);
  c = good;
  c.hand_dofs = 11;
  CHECK(handplan_init(&c) == HANDPLAN_ERR_INVALID_ARGUMENT);
  c = good;
  c.limit_count = good.limit_count - 1;
  CHECK(handplan_init(&c) == HANDPLAN_ERR_INVALID_ARGUMENT);
  c = good;
  c.robot = nullptr;
  CHECK(handplan_init(&c) == HANDPLAN_ERR_INVALID_ARGUMENT);
  c = good;
  c.hal = nullptr;
  CHECK(handplan_init(&c) == HANDPLAN_ERR_INVALID_ARGUMENT);
  c = good;
  c.period = 0.0;
  CHECK(handplan_init(&c) == HANDPLAN_ERR_INVALID_ARGUMENT);
  std::vector<double> bad_velocity(good.max_velocity, good.max_velocity + good.limit_count);
  bad_velocity[4] = std::numeric_limits<double>::quiet_NaN();
  c = good;
  c.max_velocity = bad_velocity.data();
  CHECK(handplan_init(&c) == HANDPLAN_ERR_INVALID_ARGUMENT);
  handplan_capacities build;
  REQUIRE(handplan_build_capacities(&build) == HANDPLAN_OK);
  c = good;
  c.capacities.max_roadmap_nodes = build.max_roadmap_nodes + 1;
  CHECK(handplan_init(&c) == HANDPLAN_ERR_CAPACITY_EXHAUSTED);
  c = good;
  c.planner = 7;  // no such planner
  CHECK(handplan_init(&c) == HANDPLAN_ERR_INVALID_ARGUMENT);
  CHECK(handplan_tick() == HANDPLAN_ERR_NOT_INITIALIZED);  // none of those initialized it

  // FIND PATH below: its j facts tell the scene that is planned in.
  if (!kFullLibrary) {
    MESSAGE("the rest of this case plans with FIND PATH, which the connect-only library does not have");
    return;
  }
  handplan_config pmd = good;
  pmd.planner = HANDPLAN_PLANNER_PMD;
  FirmwareSession session;
  REQUIRE(handplan_init(&pmd) == HANDPLAN_OK);
  CHECK(handplan_init(&pmd) == HANDPLAN_ERR_BUSY);
  CHECK(handplan_tick() == HANDPLAN_OK);
  rig.step();

  // Scene errors keep the old scene.
  CHECK(handplan_set_scene(nullptr, 2) == HANDPLAN_ERR_INVALID_ARGUMENT);
  std::vector<handplan_obstacle> obstacles = rig.obstacles();
  REQUIRE(handplan_set_scene(obstacles.data(), static_cast<int>(obstacles.size())) == HANDPLAN_OK);
  std::vector<handplan_obstacle> broken = obstacles;
  broken[0].rotation[0] = 2.0;  // not a rotation
  CHECK(handplan_set_scene(broken.data(), static_cast<int>(broken.size())) == HANDPLAN_ERR_INVALID_ARGUMENT);
  broken = obstacles;
  broken[0].type = 99;
  CHECK(handplan_set_scene(broken.data(), static_cast<int>(broken.size())) == HANDPLAN_ERR_INVALID_ARGUMENT);
  broken = obstacles;
  broken[0].radius = -1.0;
  broken[0].half_extents[0] = -1.0;
  CHECK(handplan_set_scene(broken.data(), static_cast<int>(broken.size())) == HANDPLAN_ERR_INVALID_ARGUMENT);
  std::vector<handplan_obstacle> too_many(static_cast<std::size_t>(build.max_obstacles + 1), obstacles[0]);
  CHECK(handplan_set_scene(too_many.data(), static_cast<int>(too_many.size())) == HANDPLAN_ERR_CAPACITY_EXHAUSTED);

  // Nothing planned yet.
  CHECK(handplan_execute() == HANDPLAN_ERR_NO_PLAN);
  CHECK(handplan_plan_step(10) == HANDPLAN_ERR_NO_PLAN);
  int count = -1;
  double buffer[4];
  CHECK(handplan_get_path(buffer, 0, &count) == HANDPLAN_ERR_NO_PLAN);
  CHECK(handplan_get_path(buffer, 1, nullptr) == HANDPLAN_ERR_INVALID_ARGUMENT);

  // Bad requests.
  CHECK(handplan_plan_begin(nullptr) == HANDPLAN_ERR_INVALID_ARGUMENT);
  handplan_plan_request r = rig.request(1);
  r.dof_count = rig.dof_count() - 1;
  CHECK(handplan_plan_begin(&r) == HANDPLAN_ERR_INVALID_ARGUMENT);
  r = rig.request(1);
  r.goal = nullptr;
  CHECK(handplan_plan_begin(&r) == HANDPLAN_ERR_INVALID_ARGUMENT);
  r = rig.request(1);
  r.abi_version = 0;
  CHECK(handplan_plan_begin(&r) == HANDPLAN_ERR_ABI_MISMATCH);
  std::vector<double> goal = rig.goal();
  goal[0] = std::numeric_limits<double>::quiet_NaN();
  r = rig.request(1);
  r.goal = goal.data();
  CHECK(handplan_plan_begin(&r) == HANDPLAN_ERR_INVALID_ARGUMENT);
  goal = rig.goal();
  goal[0] = 10.0;  // rad: far outside the shoulder's range
  r.goal = goal.data();
  CHECK(handplan_plan_begin(&r) == HANDPLAN_ERR_OUT_OF_RANGE);
  r = rig.request(1);
  CHECK(handplan_plan_step(-1) == HANDPLAN_ERR_NO_PLAN);

  // The old scene stayed: scenario 2 still needs j = 2.
  REQUIRE(plan_in_loop(rig, 1) == HANDPLAN_OK);
  handplan_plan_info plan;
  REQUIRE(handplan_get_plan_info(&plan) == HANDPLAN_OK);
  CHECK(plan.dimension == 2);
  CHECK(handplan_plan_step(10) == HANDPLAN_OK);  // the end, again
  CHECK(handplan_plan_step(-1) == HANDPLAN_ERR_INVALID_ARGUMENT);
  CHECK(handplan_get_path(buffer, 1, &count) == HANDPLAN_ERR_CAPACITY_EXHAUSTED);
  CHECK(count == plan.waypoint_count);
  std::vector<double> path(static_cast<std::size_t>(count * plan.dof_count));
  CHECK(handplan_get_path(path.data(), count, &count) == HANDPLAN_OK);
  const std::vector<double> start = rig.start();
  for (int i = 0; i < plan.dof_count; ++i) {
    CHECK(path[static_cast<std::size_t>(i)] == start[static_cast<std::size_t>(i)]);  // exactly as requested
    CHECK(path[static_cast<std::size_t>((count - 1) * plan.dof_count + i)] == rig.goal()[static_cast<std::size_t>(i)]);
  }

  // While executing: no new plan, no new scene, no second execute.
  REQUIRE(handplan_execute() == HANDPLAN_OK);
  CHECK(cycle(rig) == HANDPLAN_IN_PROGRESS);
  r = rig.request(2);
  CHECK(handplan_plan_begin(&r) == HANDPLAN_ERR_BUSY);
  CHECK(handplan_set_scene(obstacles.data(), static_cast<int>(obstacles.size())) == HANDPLAN_ERR_BUSY);
  CHECK(handplan_execute() == HANDPLAN_ERR_BUSY);
  CHECK(handplan_recover() == HANDPLAN_OK);  // nothing to recover
  for (int k = 0; k < 20; ++k) CHECK(cycle(rig) == HANDPLAN_IN_PROGRESS);

  // Cancellation of a query in progress.
  REQUIRE(handplan_stop() == HANDPLAN_OK);
  handplan_status st = HANDPLAN_IN_PROGRESS;
  for (int k = 0; k < 3000 && st == HANDPLAN_IN_PROGRESS; ++k) st = cycle(rig);
  REQUIRE(st == HANDPLAN_STOPPED);
  r = rig.request(5);
  r.start = nullptr;  // from where the robot is
  REQUIRE(handplan_plan_begin(&r) == HANDPLAN_OK);
  CHECK(handplan_plan_step(5) == HANDPLAN_IN_PROGRESS);
  CHECK(handplan_plan_cancel() == HANDPLAN_OK);
  CHECK(handplan_plan_step(5) == HANDPLAN_CANCELLED);
  CHECK(handplan_execute() == HANDPLAN_ERR_NO_PLAN);
}

TEST_CASE("firmware: the configuration's planner, FIND PATH reports a detour scene's blocked tube, PMD-Connect solves it") {
  handplan_config defaults;
  handplan_default_config(&defaults);
  CHECK(defaults.planner == HANDPLAN_PLANNER_PMD_CONNECT);
  CHECK(std::string(handplan_planner_name(HANDPLAN_PLANNER_PMD_CONNECT)) == "pmd-connect");
  CHECK(std::string(handplan_planner_name(HANDPLAN_PLANNER_PMD)) == "pmd");
  CHECK(std::string(handplan_planner_name(9)) == "unknown_planner");
  CHECK(handplan_planner_built(HANDPLAN_PLANNER_PMD_CONNECT) == 1);
  CHECK(handplan_planner_built(HANDPLAN_PLANNER_PMD) == (kFullLibrary ? 1 : 0));
  CHECK(handplan_planner_built(9) == 0);
  CHECK(handplan_planner_built(-1) == 0);
  handplan_shutdown();
  for (int planner : {HANDPLAN_PLANNER_PMD, HANDPLAN_PLANNER_PMD_CONNECT}) {
    CAPTURE(planner);
    RigOptions opt;
    opt.scenario = scenario_path("detour/detour-01");
    SilRig rig(opt);  // fresh devices: shutdown leaves them shut down
    FirmwareSession session;
    handplan_config c = rig.config();
    c.planner = planner;
    if (!handplan_planner_built(planner)) {
      // The connect-only library refuses FIND PATH and keeps no context.
      CHECK(handplan_init(&c) == HANDPLAN_ERR_INVALID_ARGUMENT);
      const handplan_plan_request request = rig.request(1);
      CHECK(handplan_plan_begin(&request) == HANDPLAN_ERR_NOT_INITIALIZED);
      continue;
    }
    start_firmware(rig, &c);
    const handplan_status st = plan_in_loop(rig, 1);
    handplan_plan_info plan;
    REQUIRE(handplan_get_plan_info(&plan) == HANDPLAN_OK);
    if (planner == HANDPLAN_PLANNER_PMD) {
      CHECK(st == HANDPLAN_ARM_TUBE_BLOCKED);
      CHECK(plan.solved == 0);
      CHECK(plan.k_max > 0);
      CHECK(plan.collision_checks == 2);  // proven before any sample
    } else {
      CHECK(st == HANDPLAN_OK);
      CHECK(plan.solved == 1);
      CHECK(plan.k_max == 0);
      CHECK(plan.dimension >= 1);
    }
    handplan_shutdown();
  }
}

TEST_CASE("firmware: a rejected scene leaves the planned-in scene as it was") {
  RigOptions opt;
  opt.scenario = scenario_path("iros09-scenario1");
  SilRig rig(opt);
  FirmwareSession session;
  start_firmware(rig);
  const auto plan_path = [&rig]() {
    REQUIRE(plan_in_loop(rig, 1) == HANDPLAN_OK);
    handplan_plan_info plan;
    REQUIRE(handplan_get_plan_info(&plan) == HANDPLAN_OK);
    std::vector<double> path(static_cast<std::size_t>(plan.waypoint_count * plan.dof_count));
    int count = 0;
    REQUIRE(handplan_get_path(path.data(), plan.waypoint_count, &count) == HANDPLAN_OK);
    return path;
  };
  const std::vector<double> before = plan_path();
  // The first obstacle valid (a sphere engulfing the robot, where the first
  // obstacle is), the last one broken. Had the first been written before the
  // last was checked, the checker's narrow phase would meet the sphere
  // wherever the old obstacle's bounds let a pair through, and the plan
  // would change.
  std::vector<handplan_obstacle> broken = rig.obstacles();
  REQUIRE(broken.size() >= 2);
  broken.front().type = HANDPLAN_SHAPE_SPHERE;
  broken.front().radius = 10.0;
  for (const char* fault : {"rotation", "radius", "vertex"}) {
    CAPTURE(fault);
    std::vector<handplan_obstacle> scene = broken;
    handplan_obstacle& last = scene.back();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double hull[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, nan};
    if (std::string(fault) == "rotation") last.rotation[0] = 2.0;
    if (std::string(fault) == "radius") {
      last.type = HANDPLAN_SHAPE_SPHERE;
      last.radius = -1.0;
    }
    if (std::string(fault) == "vertex") {
      last.type = HANDPLAN_SHAPE_CONVEX;
      last.vertices = hull;
      last.vertex_count = 4;
    }
    CHECK(handplan_set_scene(scene.data(), static_cast<int>(scene.size())) == HANDPLAN_ERR_INVALID_ARGUMENT);
    CHECK(plan_path() == before);
  }
  // The engulfing obstacle itself is accepted, and then the start collides.
  REQUIRE(handplan_set_scene(broken.data(), 1) == HANDPLAN_OK);
  const handplan_plan_request request = rig.request(1);
  CHECK(handplan_plan_begin(&request) == HANDPLAN_ERR_START_IN_COLLISION);
}

TEST_CASE("firmware: a path whose start is not where the robot is is refused") {
  RigOptions opt;
  opt.scenario = scenario_path("iros09-scenario1");
  SilRig rig(opt);
  FirmwareSession session;
  start_firmware(rig);
  const std::vector<double> start = rig.start();
  const std::vector<double> goal = rig.goal();
  handplan_plan_request r = rig.request(1);
  r.start = goal.data();  // the reverse query: starts at the goal, the robot is at the start
  r.goal = start.data();
  handplan_status st = handplan_plan_begin(&r);
  REQUIRE(st == HANDPLAN_OK);
  do {
    cycle(rig);
    st = handplan_plan_step(kPlanBudget);
  } while (st == HANDPLAN_IN_PROGRESS);
  REQUIRE(st == HANDPLAN_OK);
  CHECK(handplan_execute() == HANDPLAN_ERR_NOT_AT_START);
}

TEST_CASE("firmware: status and state names are distinct and cover every code") {
  std::set<std::string> names;
  const int codes[] = {HANDPLAN_OK, HANDPLAN_NO_PATH, HANDPLAN_ARM_TUBE_BLOCKED, HANDPLAN_BUDGET_EXHAUSTED,
                       HANDPLAN_CANCELLED, HANDPLAN_IN_PROGRESS, HANDPLAN_STOPPED, HANDPLAN_ERR_INVALID_ARGUMENT,
                       HANDPLAN_ERR_OUT_OF_RANGE, HANDPLAN_ERR_NOT_IN_PMD_MAP, HANDPLAN_ERR_START_IN_COLLISION,
                       HANDPLAN_ERR_GOAL_IN_COLLISION, HANDPLAN_ERR_CAPACITY_EXHAUSTED, HANDPLAN_ERR_NUMERICAL_FAILURE,
                       HANDPLAN_ERR_NOT_INITIALIZED, HANDPLAN_ERR_BUSY, HANDPLAN_ERR_NO_PLAN, HANDPLAN_ERR_NOT_AT_START,
                       HANDPLAN_ERR_HAL, HANDPLAN_ERR_ABI_MISMATCH, HANDPLAN_ERR_FAULTED, HANDPLAN_FAULT_COMM_LOST,
                       HANDPLAN_FAULT_WATCHDOG, HANDPLAN_FAULT_STALL, HANDPLAN_FAULT_ENCODER_JUMP,
                       HANDPLAN_FAULT_OVER_CURRENT, HANDPLAN_FAULT_OVER_TEMPERATURE, HANDPLAN_FAULT_DRIVER_RESET,
                       HANDPLAN_FAULT_ESTOP, HANDPLAN_FAULT_CONTACT, HANDPLAN_FAULT_INVALID_COMMAND,
                       HANDPLAN_FAULT_POSITION_LIMIT, HANDPLAN_FAULT_FOLLOWING_ERROR, HANDPLAN_FAULT_HEARTBEAT,
                       HANDPLAN_FAULT_BAD_MEASUREMENT};
  for (int code : codes) {
    const std::string name = handplan_status_name(code);
    CAPTURE(code);
    CHECK(name != "unknown_status");
    CHECK(names.insert(name).second);
  }
  CHECK(std::string(handplan_status_name(12345)) == "unknown_status");
  // The planner's codes keep the core's values and names.
  for (int code = -20; code <= 5; ++code) {
    const std::string core = handplan::status_name(static_cast<handplan::Status>(code));
    if (core != "unknown_status") CHECK(core == handplan_status_name(code));
  }
  std::set<std::string> states;
  for (int s = HANDPLAN_STATE_UNINITIALIZED; s <= HANDPLAN_STATE_FAULTED; ++s) {
    CHECK(states.insert(handplan_state_name(s)).second);
  }
  CHECK(std::string(handplan_state_name(-1)) == "unknown_state");
  CHECK(std::string(handplan_version()).size() >= 5);
  CHECK(handplan_abi_version() == HANDPLAN_ABI_VERSION);
}

TEST_CASE("firmware: no heap use from init to shutdown, planning and ticking included") {
  REQUIRE(handplan::test::allocation_counting_available());
  RigOptions opt;
  opt.scenario = scenario_path("iros09-scenario2");
  SilRig rig(opt);
  const handplan_config config = rig.config();
  const auto& obstacles = rig.obstacles();
  const handplan_plan_request request = rig.request(2);
  long allocations = -1;
  handplan_status plan_status = HANDPLAN_ERR_NUMERICAL_FAILURE;
  handplan_status exec_status = HANDPLAN_ERR_NUMERICAL_FAILURE;
  bool goal = false;
  int ticks = 0;
  {
    handplan::test::CountAllocations scope;
    if (handplan_init(&config) == HANDPLAN_OK &&
        handplan_set_scene(obstacles.data(), static_cast<int>(obstacles.size())) == HANDPLAN_OK &&
        handplan_plan_begin(&request) == HANDPLAN_OK) {
      do {
        handplan_tick();
        rig.step();
        ++ticks;
        plan_status = handplan_plan_step(kPlanBudget);
      } while (plan_status == HANDPLAN_IN_PROGRESS);
      if (plan_status == HANDPLAN_OK && handplan_execute() == HANDPLAN_OK) {
        handplan_execution_info info{};
        for (int k = 0; k < 20000; ++k) {
          exec_status = handplan_tick();
          rig.step();
          ++ticks;
          handplan_get_execution(&info);
          if (info.state == HANDPLAN_STATE_IDLE && exec_status == HANDPLAN_OK) break;
        }
        goal = info.goal_reached != 0;
      }
      handplan_shutdown();
    }
    allocations = scope.count();
  }
  CHECK(plan_status == HANDPLAN_OK);
  CHECK(exec_status == HANDPLAN_OK);
  CHECK(goal);
  CHECK(ticks > 1000);
  CHECK(allocations == 0);
}
