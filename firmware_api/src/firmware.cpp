// The firmware API's C entry points and its one static context: the robot,
// the scene, the planner, the solved path in joint values, its trajectory and
// the tick's state machine. What the tick decides from the measured state is
// the supervisor's (handplan/firmware/supervisor.hpp); the C structs are
// checked and converted by conversion.hpp, the devices brought up by
// bring_up.hpp. docs/FIRMWARE.md describes the states and the order of work
// in a tick.
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <new>

#include "bring_up.hpp"
#include "build_options.hpp"
#include "conversion.hpp"
#include "handplan/config/capacities.hpp"
#include "handplan/firmware/supervisor.hpp"
#include "handplan/firmware_bindings.hpp"
#include "handplan/handplan_firmware.h"
#include "handplan/handplan_status.h"
#include "handplan/hal/robot_hal.hpp"
#include "handplan/planner/pmd_connect.hpp"
#include "handplan/planner/pmd_planner.hpp"
#include "handplan/planner/trajectory.hpp"

namespace handplan::firmware {
namespace {

static_assert(kFirmwarePathWaypoints >= 2 && kFirmwarePathWaypoints <= kPathCapacity,
              "a path holds at most kPathCapacity waypoints");
constexpr std::size_t kWaypoints = static_cast<std::size_t>(kFirmwarePathWaypoints);

// The configuration's planner, constructed in place at init in one slot the
// size of the larger of the built ones (only one is ever used by a context).
class Planner {
 public:
  using Connect = PmdConnectPlanner<kFirmwareConnectNodes>;
#if HANDPLAN_FIRMWARE_FIND_PATH
  using Pmd = PmdPlanner<kFirmwareRoadmapNodes, kFirmwareRoadmapEdges>;
#else
  using Pmd = Connect;  // never constructed: pmd() is always null
#endif
  Planner() = default;
  Planner(const Planner&) = delete;
  Planner& operator=(const Planner&) = delete;
  ~Planner() { destroy(); }

  Status init(int which, const RobotModel* robot, const Scene* scene) noexcept {
    destroy();
    if (!planner_built(which)) return Status::InvalidArgument;
    which_ = which;
    if (which == HANDPLAN_PLANNER_PMD) return (new (storage_) Pmd())->init(robot, scene);
    return (new (storage_) Connect())->init(robot, scene);
  }
  Status set_scene(const Scene* scene) noexcept { return pmd() ? pmd()->set_scene(scene) : connect()->set_scene(scene); }
  ConfigChecker& checker() noexcept { return pmd() ? pmd()->checker() : connect()->checker(); }
  bool in_progress() const noexcept { return pmd() ? pmd()->in_progress() : connect()->in_progress(); }
  Status begin(const PlanRequest& r, PlanResult& out) noexcept {
    return pmd() ? pmd()->begin(r, out) : connect()->begin(r, out);
  }
  Status step(PlanResult& out, std::int64_t budget) noexcept {
    return pmd() ? pmd()->step(out, budget) : connect()->step(out, budget);
  }

 private:
  static constexpr std::size_t kSize = sizeof(Pmd) > sizeof(Connect) ? sizeof(Pmd) : sizeof(Connect);
  static constexpr std::size_t kAlign = alignof(Pmd) > alignof(Connect) ? alignof(Pmd) : alignof(Connect);
  bool is_pmd() const noexcept { return kWithFindPath && which_ == HANDPLAN_PLANNER_PMD; }
  // Through void*: storage_ is aligned for both (alignas below), which a
  // reinterpret_cast from unsigned char* cannot tell -Wcast-align on armhf.
  Pmd* pmd() noexcept { return is_pmd() ? std::launder(static_cast<Pmd*>(static_cast<void*>(storage_))) : nullptr; }
  const Pmd* pmd() const noexcept {
    return is_pmd() ? std::launder(static_cast<const Pmd*>(static_cast<const void*>(storage_))) : nullptr;
  }
  Connect* connect() noexcept { return std::launder(static_cast<Connect*>(static_cast<void*>(storage_))); }
  const Connect* connect() const noexcept {
    return std::launder(static_cast<const Connect*>(static_cast<const void*>(storage_)));
  }
  void destroy() noexcept {
    if (is_pmd()) pmd()->~Pmd();
    if (which_ == HANDPLAN_PLANNER_PMD_CONNECT) connect()->~Connect();
    which_ = -1;
  }

  alignas(kAlign) unsigned char storage_[kSize];
  int which_ = -1;  // no planner until init
};
struct Context {
  // ---- configuration (init) ----
  RobotModel robot;
  PlannerParams planner_defaults;  // handplan_robot::planner
  hal::RobotHal devices;
  MotionLimits limits;
  double period = kDefaults.period;
  SupervisorLimits watch{kDefaults.following_error_limit, kDefaults.following_error_cycles, kDefaults.rest_velocity};
  double start_tolerance = kDefaults.start_tolerance;
  int max_nodes = kFirmwareRoadmapNodes;
  int max_waypoints = kFirmwarePathWaypoints;
  int max_obstacles = kMaxObstacles;
  int dofs = 0;

  // ---- scene ----
  Scene scene;  // a new scene is validated in full before it is written here

  // ---- planning ----
  Planner planner;
  PlanResult result;
  PlanRequest request;
  std::atomic<bool> cancel{false};
  bool plan_begun = false;
  Status plan_status = Status::InvalidArgument;
  bool plan_solved = false;
  int path_count = 0;
  std::array<DofVector, kWaypoints> path{};  // joint values (rad)

  // ---- execution ----
  Trajectory<kWaypoints> trajectory;
  TrajectoryCursor cursor;
  MotionState run;
  Reading reading;  // this tick's, configuration order
  Heartbeats beats{hal::HeartbeatMonitor(kDefaults.heartbeat_timeout_cycles),
                   hal::HeartbeatMonitor(kDefaults.heartbeat_timeout_cycles)};
  Liveness live;
  hal::RobotCommand command;
  std::array<double, kMaxDofs> setpoint{}, feed{};  // commanded this tick
  std::array<double, kMaxDofs> last_setpoint{};    // commanded the tick before
  bool have_setpoint = false;
  int over_limit_cycles = 0;
  hal::FaultFlags fault_flags = 0;
  int fault_joint = -1;
  std::int64_t cycle = 0;
  std::int64_t fault_cycle = -1;
  std::int64_t rest_cycle = -1;
  handplan_status last_tick = HANDPLAN_OK;
  bool goal_reached = false;
  FollowingError following;
  double max_following_error = 0.0;
};

// The context lives in static storage, constructed in place by init (and
// destroyed by shutdown): no heap, no static constructor to run at start-up,
// and every init starts from a clean state.
alignas(Context) unsigned char g_storage[sizeof(Context)];
Context* g_ctx = nullptr;
std::atomic<bool> g_ready{false};  // for handplan_plan_cancel() from other threads

void hold_here(Context& c) noexcept {
  for (int i = 0; i < c.dofs; ++i) c.setpoint[static_cast<std::size_t>(i)] = c.reading.q[static_cast<std::size_t>(i)];
  c.have_setpoint = true;
}

// Enters the fault the supervisor decided on (enter_fault: who brakes).
void fault(Context& c, const FaultReport& report) noexcept {
  const FaultEntry entry = enter_fault(c.run, report.code);
  if (entry.brake) c.cursor.request_stop();
  c.run = entry.next;
  c.fault_flags = report.flags;
  c.fault_joint = report.joint;
  c.fault_cycle = c.cycle;
  c.rest_cycle = -1;
}

// Converts the solved planning path to joint values; start and goal exactly
// as requested.
Status store_path(Context& c) noexcept {
  const PlanningSpace& space = c.planner.checker().space();
  const int n = static_cast<int>(c.result.path.size());
  if (n < 2) return Status::NumericalFailure;
  if (n > c.max_waypoints) return Status::CapacityExhausted;
  for (int i = 0; i < n; ++i) {
    DofVector& q = c.path[static_cast<std::size_t>(i)];
    space.to_joints(c.result.path[static_cast<std::size_t>(i)], q);
  }
  c.path[0] = c.request.start;
  c.path[static_cast<std::size_t>(n - 1)] = c.request.goal;
  c.path_count = n;
  return Status::Ok;
}

}  // namespace
}  // namespace handplan::firmware

// The entry points below are the C ABI; inside them, the library's names.
using namespace handplan;
using namespace handplan::firmware;

extern "C" {

void handplan_default_config(handplan_config* config) {
  if (config == nullptr) return;
  *config = handplan_config{};
  config->abi_version = HANDPLAN_ABI_VERSION;
  const ConfigDefaults& d = kDefaults;
  config->period = d.period;
  config->following_error_limit = d.following_error_limit;
  config->following_error_cycles = d.following_error_cycles;
  config->heartbeat_timeout_cycles = d.heartbeat_timeout_cycles;
  config->start_tolerance = d.start_tolerance;
  config->rest_velocity = d.rest_velocity;
  config->planner = d.planner;
}

int handplan_planner_built(int planner) { return planner_built(planner) ? 1 : 0; }

handplan_status handplan_build_capacities(handplan_capacities* out) {
  if (out == nullptr) return HANDPLAN_ERR_INVALID_ARGUMENT;
  out->max_roadmap_nodes = kFirmwareRoadmapNodes;
  out->max_path_waypoints = kFirmwarePathWaypoints;
  out->max_obstacles = kMaxObstacles;
  return HANDPLAN_OK;
}

handplan_status handplan_init(const handplan_config* config) {
  if (g_ctx != nullptr) return HANDPLAN_ERR_BUSY;
  if (config == nullptr) return HANDPLAN_ERR_INVALID_ARGUMENT;
  if (config->abi_version != HANDPLAN_ABI_VERSION) return HANDPLAN_ERR_ABI_MISMATCH;
  const Status valid = validate_config(*config);
  if (valid != Status::Ok) return to_c(valid);
  if (!config->hal->devices.valid()) return HANDPLAN_ERR_INVALID_ARGUMENT;

  Context* c = new (g_storage) Context();
  c->robot = config->robot->model;
  c->planner_defaults = config->robot->planner;
  c->devices = config->hal->devices;
  c->dofs = c->robot.dof_count;
  c->reading.dofs = c->dofs;
  c->reading.arm_dofs = c->robot.arm_dofs;
  c->period = config->period;
  c->watch.following_error_limit = config->following_error_limit;
  c->watch.following_error_cycles = config->following_error_cycles;
  c->watch.rest_velocity = config->rest_velocity;
  c->start_tolerance = config->start_tolerance;
  if (config->capacities.max_roadmap_nodes > 0) c->max_nodes = config->capacities.max_roadmap_nodes;
  if (config->capacities.max_path_waypoints > 0) c->max_waypoints = config->capacities.max_path_waypoints;
  if (config->capacities.max_obstacles > 0) c->max_obstacles = config->capacities.max_obstacles;
  c->beats.arm.set_timeout(config->heartbeat_timeout_cycles);
  c->beats.hand.set_timeout(config->heartbeat_timeout_cycles);

  auto fail = [c](handplan_status s) {
    c->~Context();
    return s;
  };
  if (convert_limits(*config, c->dofs, c->limits) != Status::Ok) return fail(HANDPLAN_ERR_INVALID_ARGUMENT);
  const Status planner_status = c->planner.init(config->planner, &c->robot, &c->scene);
  if (planner_status != Status::Ok) return fail(to_c(planner_status));

  hal::DeviceInfo arm_info, hand_info;
  if (hal::robot_info(c->devices, &arm_info, &hand_info) != hal::HalStatus::Ok ||
      arm_info.joint_count != c->robot.arm_dofs || hand_info.joint_count != kHandDofs) {
    return fail(HANDPLAN_ERR_HAL);
  }
  if (bring_up(c->devices) != hal::HalStatus::Ok) {
    hal::robot_transition(c->devices, hal::Transition::Shutdown);
    return fail(HANDPLAN_ERR_HAL);
  }
  const hal::HalStatus read = first_read(c->devices, c->reading, c->beats);
  if (read != hal::HalStatus::Ok && read != hal::HalStatus::NoReply) {
    hal::robot_transition(c->devices, hal::Transition::Shutdown);
    return fail(HANDPLAN_ERR_HAL);
  }
  hold_here(*c);
  c->last_setpoint = c->setpoint;
  g_ctx = c;
  g_ready.store(true, std::memory_order_release);
  return HANDPLAN_OK;
}

handplan_status handplan_shutdown(void) {
  if (g_ctx == nullptr) return HANDPLAN_ERR_NOT_INITIALIZED;
  g_ready.store(false, std::memory_order_release);
  hal::robot_transition(g_ctx->devices, hal::Transition::Shutdown);
  g_ctx->~Context();
  g_ctx = nullptr;
  return HANDPLAN_OK;
}

handplan_status handplan_set_scene(const handplan_obstacle* obstacles, int count) {
  if (g_ctx == nullptr) return HANDPLAN_ERR_NOT_INITIALIZED;
  Context& c = *g_ctx;
  if (c.run.state != HANDPLAN_STATE_IDLE || c.planner.in_progress()) return HANDPLAN_ERR_BUSY;
  const Status st = convert_scene(obstacles, count, c.max_obstacles, c.scene);
  if (st != Status::Ok) return to_c(st);
  const Status bound = c.planner.set_scene(&c.scene);
  if (bound != Status::Ok) return to_c(bound);
  // A solved path was planned in the old scene: it is no longer valid.
  c.plan_solved = false;
  c.plan_begun = false;
  c.path_count = 0;
  return HANDPLAN_OK;
}

void handplan_default_plan_request(handplan_plan_request* request) {
  if (request == nullptr) return;
  *request = handplan_plan_request{};
  request->abi_version = HANDPLAN_ABI_VERSION;
  request->seed = 1;
  request->edge_mode = HANDPLAN_EDGES_LAZY;
}

handplan_status handplan_plan_begin(const handplan_plan_request* request) {
  if (g_ctx == nullptr) return HANDPLAN_ERR_NOT_INITIALIZED;
  Context& c = *g_ctx;
  if (request == nullptr) return HANDPLAN_ERR_INVALID_ARGUMENT;
  if (request->abi_version != HANDPLAN_ABI_VERSION) return HANDPLAN_ERR_ABI_MISMATCH;
  if (c.run.fault != HANDPLAN_OK) return HANDPLAN_ERR_FAULTED;
  if (c.run.state != HANDPLAN_STATE_IDLE) return HANDPLAN_ERR_BUSY;
  const handplan_status checked = check_request(*request, c.dofs);
  if (checked != HANDPLAN_OK) return checked;
  c.plan_begun = true;
  c.plan_solved = false;
  c.path_count = 0;
  c.cancel.store(false, std::memory_order_relaxed);
  PlanRequest& r = c.request;
  r = PlanRequest{};
  r.start.resize(c.dofs);
  r.goal.resize(c.dofs);
  for (int i = 0; i < c.dofs; ++i) {
    r.goal[i] = request->goal[i];
    if (request->start != nullptr) r.start[i] = request->start[i];
  }
  if (request->start == nullptr) start_from_measured(c.robot, c.reading.q.data(), c.start_tolerance, r.start);
  r.params = c.planner_defaults;
  r.params.seed = request->seed;
  r.params.max_checks = request->max_checks;
  r.params.max_dimension = request->max_dimension;
  r.params.max_nodes = c.max_nodes < kFirmwareRoadmapNodes ? c.max_nodes : 0;
  r.params.mode = request->edge_mode == HANDPLAN_EDGES_PAPER ? EdgeMode::Paper : EdgeMode::Lazy;
  r.cancel = &c.cancel;
  c.plan_status = c.planner.begin(r, c.result);
  if (c.plan_status != Status::InProgress && c.plan_status != Status::Ok) {
    c.plan_begun = false;  // a bad query is no query
    return to_c(c.plan_status);  // begin() said why
  }
  c.plan_status = Status::InProgress;
  return HANDPLAN_OK;
}

handplan_status handplan_plan_step(int64_t check_budget) {
  if (g_ctx == nullptr) return HANDPLAN_ERR_NOT_INITIALIZED;
  Context& c = *g_ctx;
  if (!c.plan_begun) return HANDPLAN_ERR_NO_PLAN;
  if (check_budget < 0) return HANDPLAN_ERR_INVALID_ARGUMENT;
  if (c.plan_status != Status::InProgress) return to_c(c.plan_status);
  Status st = c.planner.step(c.result, check_budget);
  if (st == Status::Ok) {
    st = store_path(c);
    c.plan_solved = st == Status::Ok;
  }
  c.plan_status = st;
  return to_c(st);
}

handplan_status handplan_plan_cancel(void) {
  if (!g_ready.load(std::memory_order_acquire)) return HANDPLAN_ERR_NOT_INITIALIZED;
  g_ctx->cancel.store(true, std::memory_order_relaxed);
  return HANDPLAN_OK;
}

handplan_status handplan_get_plan_info(handplan_plan_info* out) {
  if (out == nullptr) return HANDPLAN_ERR_INVALID_ARGUMENT;
  *out = handplan_plan_info{};
  if (g_ctx == nullptr) return HANDPLAN_ERR_NOT_INITIALIZED;
  Context& c = *g_ctx;
  out->dof_count = c.dofs;
  if (!c.plan_begun) {
    out->status = HANDPLAN_ERR_NO_PLAN;
    return HANDPLAN_OK;
  }
  out->status = to_c(c.plan_status);
  out->solved = c.plan_solved ? 1 : 0;
  out->dimension = c.result.dimension;
  out->nodes = c.result.nodes;
  out->edges = c.result.edges;
  // While in progress the result has no totals yet: the checker's count.
  out->collision_checks = c.plan_status == Status::InProgress ? c.planner.checker().checks() : c.result.collision_checks;
  out->path_length = c.result.path_length;
  out->waypoint_count = c.plan_solved ? c.path_count : 0;
  out->k_max = c.result.k_max;
  return HANDPLAN_OK;
}

handplan_status handplan_get_path(double* waypoints, int max_waypoints, int* waypoint_count) {
  if (g_ctx == nullptr) return HANDPLAN_ERR_NOT_INITIALIZED;
  if (waypoint_count == nullptr) return HANDPLAN_ERR_INVALID_ARGUMENT;
  const Context& c = *g_ctx;
  *waypoint_count = 0;
  if (!c.plan_solved) return HANDPLAN_ERR_NO_PLAN;
  *waypoint_count = c.path_count;
  if (waypoints == nullptr) return HANDPLAN_ERR_INVALID_ARGUMENT;
  if (max_waypoints < c.path_count) return HANDPLAN_ERR_CAPACITY_EXHAUSTED;
  for (int i = 0; i < c.path_count; ++i) {
    for (int d = 0; d < c.dofs; ++d) waypoints[i * c.dofs + d] = c.path[static_cast<std::size_t>(i)][d];
  }
  return HANDPLAN_OK;
}

handplan_status handplan_execute(void) {
  if (g_ctx == nullptr) return HANDPLAN_ERR_NOT_INITIALIZED;
  Context& c = *g_ctx;
  if (c.run.fault != HANDPLAN_OK) return HANDPLAN_ERR_FAULTED;
  if (c.run.state != HANDPLAN_STATE_IDLE) return HANDPLAN_ERR_BUSY;
  if (!c.plan_solved) return HANDPLAN_ERR_NO_PLAN;
  const DofVector& start = c.path[0];
  for (int i = 0; i < c.dofs; ++i) {
    if (!(std::fabs(c.reading.q[static_cast<std::size_t>(i)] - start[i]) <= c.start_tolerance)) {
      return HANDPLAN_ERR_NOT_AT_START;
    }
  }
  const Status timed = c.trajectory.compute(c.path.data(), static_cast<std::size_t>(c.path_count), c.limits, c.period);
  if (timed != Status::Ok) return to_c(timed);
  const Status started = c.cursor.start(c.trajectory.view(), c.period);
  if (started != Status::Ok) return to_c(started);
  c.run.state = HANDPLAN_STATE_EXECUTING;
  c.run.motion = Motion::Follow;
  c.run.trajectory_done = false;
  c.run.stop_requested = false;
  c.goal_reached = false;
  c.max_following_error = 0.0;
  c.over_limit_cycles = 0;
  c.rest_cycle = -1;
  return HANDPLAN_OK;
}

handplan_status handplan_stop(void) {
  if (g_ctx == nullptr) return HANDPLAN_ERR_NOT_INITIALIZED;
  Context& c = *g_ctx;
  if (c.run.state == HANDPLAN_STATE_EXECUTING) {
    c.cursor.request_stop();
    c.run.motion = Motion::Stop;
    c.run.state = HANDPLAN_STATE_STOPPING;
    c.run.stop_requested = true;
    c.rest_cycle = -1;
  }
  return HANDPLAN_OK;
}

handplan_status handplan_tick(void) {
  if (g_ctx == nullptr) return HANDPLAN_ERR_NOT_INITIALIZED;
  Context& c = *g_ctx;
  ++c.cycle;

  // 1. Read and supervise.
  read_devices(c.devices, c.reading);
  c.live = watch_heartbeats(c.beats, c.reading.devices);
  const bool moving = c.run.motion != Motion::Hold;
  const Supervision sup = supervise(c.reading, c.live, c.have_setpoint ? &c.last_setpoint : nullptr,
                                    moving && c.run.fault == HANDPLAN_OK, c.over_limit_cycles, c.watch);
  c.following = sup.following;
  c.over_limit_cycles = sup.over_limit_cycles;
  if (moving && c.following.error > c.max_following_error) c.max_following_error = c.following.error;
  if (sup.fault.code != HANDPLAN_OK && c.run.fault == HANDPLAN_OK) fault(c, sup.fault);

  // 2. The next setpoint.
  for (int i = 0; i < c.dofs; ++i) c.feed[static_cast<std::size_t>(i)] = 0.0;
  if (c.run.motion != Motion::Hold && !c.run.trajectory_done) {
    TrajectorySample sample;
    const Status st = c.cursor.next(&sample);
    for (int i = 0; i < c.dofs; ++i) {
      c.setpoint[static_cast<std::size_t>(i)] = sample.position[i];
      c.feed[static_cast<std::size_t>(i)] = sample.velocity[i];
    }
    c.have_setpoint = true;
    if (st != Status::InProgress) c.run.trajectory_done = true;
  }

  // 3. At rest? (the trajectory has ended and every joint that reports is still)
  const Settled settled = settle(c.run, at_rest(c.reading, c.live, c.watch.rest_velocity));
  if (settled.rested) {
    c.rest_cycle = c.cycle;
    if (settled.next.state == HANDPLAN_STATE_IDLE) c.goal_reached = settled.result == HANDPLAN_OK;
  }
  c.run = settled.next;
  handplan_status result = settled.result;

  // 4. Write (the devices in fault refuse; the healthy ones brake along the path).
  if (!command_finite(c.setpoint, c.feed, c.dofs)) {
    if (c.run.fault == HANDPLAN_OK) fault(c, FaultReport{HANDPLAN_FAULT_INVALID_COMMAND, 0, -1});
    for (int i = 0; i < c.dofs; ++i) {
      c.setpoint[static_cast<std::size_t>(i)] = c.last_setpoint[static_cast<std::size_t>(i)];
      c.feed[static_cast<std::size_t>(i)] = 0.0;
    }
    result = c.run.fault;
  }
  hal::set_robot_command(&c.command, c.robot.arm_dofs, c.setpoint.data(), c.feed.data(), c.dofs,
                         hal::ControlMode::Position);
  hal::robot_write(c.devices, &c.command);
  c.last_setpoint = c.setpoint;
  c.last_tick = result;
  return result;
}

handplan_status handplan_recover(void) {
  if (g_ctx == nullptr) return HANDPLAN_ERR_NOT_INITIALIZED;
  Context& c = *g_ctx;
  if (c.run.fault == HANDPLAN_OK) return HANDPLAN_OK;
  if (c.run.state != HANDPLAN_STATE_FAULTED) return HANDPLAN_ERR_BUSY;
  if (recover_devices(c.devices) != hal::HalStatus::Ok) return c.run.fault;
  const hal::HalStatus read = first_read(c.devices, c.reading, c.beats);
  if (is_error(read)) return c.run.fault;
  c.live = watch_heartbeats(c.beats, c.reading.devices);
  if (detect_fault(c.reading, c.live).code != HANDPLAN_OK) return c.run.fault;
  c.run.fault = HANDPLAN_OK;
  c.fault_flags = 0;
  c.fault_joint = -1;
  c.run.state = HANDPLAN_STATE_IDLE;
  c.run.motion = Motion::Hold;
  c.over_limit_cycles = 0;
  hold_here(c);
  c.last_setpoint = c.setpoint;
  return HANDPLAN_OK;
}

handplan_status handplan_get_execution(handplan_execution_info* out) {
  if (out == nullptr) return HANDPLAN_ERR_INVALID_ARGUMENT;
  *out = handplan_execution_info{};
  out->fault_cycle = -1;
  out->rest_cycle = -1;
  out->fault_joint = -1;
  out->following_error_joint = -1;
  if (g_ctx == nullptr) {
    out->state = HANDPLAN_STATE_UNINITIALIZED;
    return HANDPLAN_ERR_NOT_INITIALIZED;
  }
  const Context& c = *g_ctx;
  out->state = c.run.state;
  out->last_tick = c.last_tick;
  out->fault = c.run.fault;
  out->fault_flags = c.fault_flags;
  out->fault_joint = c.fault_joint;
  out->cycle = c.cycle;
  out->fault_cycle = c.fault_cycle;
  out->rest_cycle = c.rest_cycle;
  out->goal_reached = c.goal_reached ? 1 : 0;
  out->trajectory_time = c.run.motion == Motion::Hold && !c.cursor.started() ? 0.0 : c.cursor.time();
  out->trajectory_duration = c.trajectory.duration();
  out->following_error = c.following.error;
  out->following_error_joint = c.following.joint;
  out->max_following_error = c.max_following_error;
  out->dof_count = c.dofs;
  for (int i = 0; i < c.dofs; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    out->position[i] = c.reading.q[k];
    out->velocity[i] = c.reading.qd[k];
    out->setpoint[i] = c.setpoint[k];
  }
  return HANDPLAN_OK;
}

}  // extern "C"
