// The firmware API's one static context: the robot, the scene, the planner, the
// solved path in joint values, its trajectory, and the tick's supervisor
// (faults, heartbeats, following error, controlled stop). docs/FIRMWARE.md
// describes the state machine and the order of work in a tick.
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <new>

#include "handplan/config/capacities.hpp"
#include "handplan/firmware_bindings.hpp"
#include "handplan/handplan_firmware.h"
#include "handplan/handplan_status.h"
#include "handplan/hal/faults.hpp"
#include "handplan/hal/robot_hal.hpp"
#include "handplan/hal/watchdog.hpp"
#include "handplan/planner/pmd_connect.hpp"
#include "handplan/planner/pmd_planner.hpp"
#include "handplan/planner/trajectory.hpp"

namespace handplan::firmware {
namespace {

// The context's capacities (config/include/handplan/config/capacities.hpp).
constexpr int kNodes = kFirmwareRoadmapNodes;
constexpr int kEdges = kFirmwareRoadmapEdges;
constexpr int kWaypoints = kFirmwarePathWaypoints;
constexpr int kConnectNodesFw = kFirmwareConnectNodes;
static_assert(kWaypoints >= 2 && kWaypoints <= kPathCapacity, "a path holds at most kPathCapacity waypoints");

// The planners this library is built with. The full library has both; the
// one built with HANDPLAN_FIRMWARE_FIND_PATH=0 (firmware_api_connect_only) has
// only the default, PMD-Connect, so that FIND PATH's roadmap is not in its
// context: that is the build that fits a 512 KiB part (docs/FIRMWARE.md).
#ifndef HANDPLAN_FIRMWARE_FIND_PATH
#define HANDPLAN_FIRMWARE_FIND_PATH 1
#endif
constexpr bool kWithFindPath = HANDPLAN_FIRMWARE_FIND_PATH != 0;

constexpr bool planner_built(int which) noexcept {
  return which == HANDPLAN_PLANNER_PMD_CONNECT || (kWithFindPath && which == HANDPLAN_PLANNER_PMD);
}

// The configuration's planner, constructed in place at init in one slot the
// size of the larger of the built ones (only one is ever used by a context).
class Planner {
 public:
  using Connect = PmdConnectPlanner<kConnectNodesFw>;
#if HANDPLAN_FIRMWARE_FIND_PATH
  using Pmd = PmdPlanner<kNodes, kEdges>;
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

// What the tick does with the robot.
enum class Motion : std::uint8_t { Hold, Follow, Stop };

struct Context {
  // ---- configuration (init) ----
  RobotModel robot;
  PlannerParams planner_defaults;  // handplan_robot::planner
  hal::RobotHal devices;
  MotionLimits limits;
  double period = 1e-3;
  double following_error_limit = 0.02;
  int following_error_cycles = 3;
  double start_tolerance = 0.01;
  double rest_velocity = 0.03;
  int max_nodes = kNodes;
  int max_waypoints = kWaypoints;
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
  std::array<DofVector, static_cast<std::size_t>(kWaypoints)> path{};  // joint values (rad)

  // ---- execution ----
  Trajectory<static_cast<std::size_t>(kWaypoints)> trajectory;
  TrajectoryCursor cursor;
  handplan_state state = HANDPLAN_STATE_IDLE;
  Motion motion = Motion::Hold;
  bool stop_requested = false;   // the stop in progress is the caller's, not a fault's
  bool trajectory_done = false;  // the cursor handed out its final sample
  hal::RobotState measured;
  hal::RobotCommand command;
  std::array<double, kMaxDofs> q{}, qd{};          // measured, configuration order
  std::array<double, kMaxDofs> setpoint{}, feed{};  // commanded this tick
  std::array<double, kMaxDofs> last_setpoint{};    // commanded the tick before
  bool have_setpoint = false;
  hal::HeartbeatMonitor arm_heartbeat, hand_heartbeat;
  int over_limit_cycles = 0;
  handplan_status fault = HANDPLAN_OK;
  std::uint32_t fault_flags = 0;
  int fault_joint = -1;
  std::int64_t cycle = 0;
  std::int64_t fault_cycle = -1;
  std::int64_t rest_cycle = -1;
  handplan_status last_tick = HANDPLAN_OK;
  bool goal_reached = false;
  double following_error = 0.0;
  int following_error_joint = -1;
  double max_following_error = 0.0;
};

// The context lives in static storage, constructed in place by init (and
// destroyed by shutdown): no heap, no static constructor to run at start-up,
// and every init starts from a clean state.
alignas(Context) unsigned char g_storage[sizeof(Context)];
Context* g_ctx = nullptr;
std::atomic<bool> g_ready{false};  // for handplan_plan_cancel() from other threads

handplan_status to_c(Status s) noexcept { return static_cast<handplan_status>(static_cast<int>(s)); }

bool finite_positive(double v) noexcept { return std::isfinite(v) && v > 0.0; }

// The first latched fault bit of a device, as the API's code.
handplan_status code_of_fault_bit(hal::FaultFlags bit) noexcept {
  switch (static_cast<hal::Fault>(bit)) {
    case hal::Fault::CommLost: return HANDPLAN_FAULT_COMM_LOST;
    case hal::Fault::Watchdog: return HANDPLAN_FAULT_WATCHDOG;
    case hal::Fault::Stall: return HANDPLAN_FAULT_STALL;
    case hal::Fault::EncoderJump: return HANDPLAN_FAULT_ENCODER_JUMP;
    case hal::Fault::OverCurrent: return HANDPLAN_FAULT_OVER_CURRENT;
    case hal::Fault::OverTemperature: return HANDPLAN_FAULT_OVER_TEMPERATURE;
    case hal::Fault::DriverReset: return HANDPLAN_FAULT_DRIVER_RESET;
    case hal::Fault::EStop: return HANDPLAN_FAULT_ESTOP;
    case hal::Fault::Contact: return HANDPLAN_FAULT_CONTACT;
    case hal::Fault::InvalidCommand: return HANDPLAN_FAULT_INVALID_COMMAND;
    case hal::Fault::PositionLimit: return HANDPLAN_FAULT_POSITION_LIMIT;
  }
  return HANDPLAN_ERR_HAL;
}

// The configuration index of the first joint whose flags contain `bit`, or -1.
int joint_with_fault(const Context& c, hal::FaultFlags bit) noexcept {
  for (int j = 0; j < c.measured.arm.joint_count; ++j) {
    if ((c.measured.arm.joints[static_cast<std::size_t>(j)].faults & bit) != 0) return j;
  }
  for (int j = 0; j < kHandDofs; ++j) {
    if ((c.measured.hand.joints[static_cast<std::size_t>(j)].faults & bit) != 0) return c.robot.arm_dofs + j;
  }
  return -1;
}

bool device_reports(hal::HalStatus s) noexcept { return s == hal::HalStatus::Ok || s == hal::HalStatus::DriverFault; }

// Fills c.q / c.qd from the last read (both devices: the read keeps the last
// good values of a device that did not reply).
void gather(Context& c) noexcept {
  hal::gather_positions(c.measured, c.q.data(), c.dofs);
  hal::gather_velocities(c.measured, c.qd.data(), c.dofs);
}

// What this tick's reading says is wrong, HANDPLAN_OK if nothing. Order: the
// e-stop, the devices' own latched faults, rejected commands, heartbeats,
// measurements that are not numbers.
handplan_status detect_fault(Context& c, hal::HalStatus read_status, hal::FaultFlags* flags, int* joint) noexcept {
  *joint = -1;
  // A device that does not reply leaves its heartbeat where it was (watched
  // on every tick: at_rest() needs to know which devices it can see).
  const bool arm_alive = device_reports(c.measured.arm_status) ? c.arm_heartbeat.update(c.measured.arm.device.heartbeat)
                                                                : c.arm_heartbeat.miss();
  const bool hand_alive = device_reports(c.measured.hand_status)
                              ? c.hand_heartbeat.update(c.measured.hand.device.heartbeat)
                              : c.hand_heartbeat.miss();
  const hal::FaultFlags all = hal::robot_faults(c.measured);
  *flags = all;
  if (read_status == hal::HalStatus::EStop || c.measured.estop || hal::has(all, hal::Fault::EStop)) {
    return HANDPLAN_FAULT_ESTOP;
  }
  const hal::FaultFlags latched = all & hal::kLatchedFaults;
  if (latched != 0) {
    const hal::FaultFlags bit = hal::first_fault(latched);
    *joint = joint_with_fault(c, bit);
    return code_of_fault_bit(bit);
  }
  const hal::FaultFlags rejected = all & hal::kCommandFaults;
  if (rejected != 0) {
    const hal::FaultFlags bit = hal::first_fault(rejected);
    *joint = joint_with_fault(c, bit);
    return code_of_fault_bit(bit);
  }
  if (read_status == hal::HalStatus::DriverFault || read_status == hal::HalStatus::WrongState ||
      read_status == hal::HalStatus::InvalidArgument) {
    return HANDPLAN_ERR_HAL;  // a device in trouble that names no cause
  }
  if (!arm_alive || !hand_alive) return HANDPLAN_FAULT_HEARTBEAT;
  for (int i = 0; i < c.dofs; ++i) {
    if (!std::isfinite(c.q[static_cast<std::size_t>(i)]) || !std::isfinite(c.qd[static_cast<std::size_t>(i)])) {
      *joint = i;
      return HANDPLAN_FAULT_BAD_MEASUREMENT;
    }
  }
  return HANDPLAN_OK;
}

// Every joint of the devices that sent fresh values this tick is slower than
// rest_velocity. A device that is silent (lost communication) is left out:
// its own watchdog stops it, and its last values say nothing of now.
bool at_rest(const Context& c) noexcept {
  const bool arm_fresh = c.arm_heartbeat.stale_cycles() == 0;
  const bool hand_fresh = c.hand_heartbeat.stale_cycles() == 0;
  for (int i = 0; i < c.dofs; ++i) {
    const bool fresh = i < c.robot.arm_dofs ? arm_fresh : hand_fresh;
    if (fresh && std::fabs(c.qd[static_cast<std::size_t>(i)]) > c.rest_velocity) return false;
  }
  return true;
}

void hold_here(Context& c) noexcept {
  for (int i = 0; i < c.dofs; ++i) c.setpoint[static_cast<std::size_t>(i)] = c.q[static_cast<std::size_t>(i)];
  c.have_setpoint = true;
}

// Enters the fault: the motion in progress brakes along its segment; a robot
// that was holding keeps holding. The faulted device brakes by itself.
void enter_fault(Context& c, handplan_status code, hal::FaultFlags flags, int joint) noexcept {
  c.fault = code;
  c.fault_flags = flags;
  c.fault_joint = joint;
  c.fault_cycle = c.cycle;
  c.rest_cycle = -1;
  c.stop_requested = false;
  if (c.motion == Motion::Follow) {
    c.cursor.request_stop();
    c.motion = Motion::Stop;
  }
  c.state = HANDPLAN_STATE_STOPPING;
}

// The following error: the setpoint commanded on the previous tick against
// this tick's measurement (what the drives had one period to reach).
void watch_following_error(Context& c) noexcept {
  c.following_error = 0.0;
  c.following_error_joint = -1;
  if (!c.have_setpoint) return;
  for (int i = 0; i < c.dofs; ++i) {
    const double e = std::fabs(c.last_setpoint[static_cast<std::size_t>(i)] - c.q[static_cast<std::size_t>(i)]);
    if (e > c.following_error) {
      c.following_error = e;
      c.following_error_joint = i;
    }
  }
  if (c.motion != Motion::Hold && c.following_error > c.max_following_error) c.max_following_error = c.following_error;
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

// Why a C obstacle cannot enter the scene, checked before anything is written
// so that a rejected scene leaves the old one in place.
Status check_obstacle(const handplan_obstacle& o) noexcept {
  switch (o.type) {
    case HANDPLAN_SHAPE_SPHERE:
      if (!finite_positive(o.radius)) return Status::InvalidArgument;
      break;
    case HANDPLAN_SHAPE_CAPSULE:
    case HANDPLAN_SHAPE_CYLINDER:
      if (!finite_positive(o.radius) || !finite_positive(o.half_length)) return Status::InvalidArgument;
      break;
    case HANDPLAN_SHAPE_BOX:
      for (int k = 0; k < 3; ++k) {
        if (!finite_positive(o.half_extents[k])) return Status::InvalidArgument;
      }
      break;
    case HANDPLAN_SHAPE_CONVEX:
      if (o.vertices == nullptr || o.vertex_count < 4) return Status::InvalidArgument;
      if (o.vertex_count > kMaxHullVertices) return Status::CapacityExhausted;
      for (int i = 0; i < 3 * o.vertex_count; ++i) {
        if (!std::isfinite(o.vertices[i])) return Status::InvalidArgument;
      }
      break;
    default:
      return Status::InvalidArgument;
  }
  Mat3 r;
  for (int row = 0; row < 3; ++row) {
    if (!std::isfinite(o.position[row])) return Status::InvalidArgument;
    for (int col = 0; col < 3; ++col) {
      const double x = o.rotation[3 * row + col];
      if (!std::isfinite(x)) return Status::InvalidArgument;
      r(row, col) = x;
    }
  }
  if (!(r.transpose() * r).isApprox(Mat3::Identity(), 1e-6) || !(std::fabs(r.determinant() - 1.0) < 1e-6)) {
    return Status::InvalidArgument;
  }
  return Status::Ok;
}

// A checked C obstacle as the checker's obstacle.
void convert_obstacle(const handplan_obstacle& o, Obstacle& dst) noexcept {
  dst = Obstacle{};
  dst.name.assign(o.name != nullptr ? o.name : "");
  Shape& s = dst.shape;
  switch (o.type) {
    case HANDPLAN_SHAPE_SPHERE:
      s.type = ShapeType::Sphere;
      s.radius = o.radius;
      break;
    case HANDPLAN_SHAPE_CAPSULE:
    case HANDPLAN_SHAPE_CYLINDER:
      s.type = o.type == HANDPLAN_SHAPE_CAPSULE ? ShapeType::Capsule : ShapeType::Cylinder;
      s.radius = o.radius;
      s.half_length = o.half_length;
      break;
    case HANDPLAN_SHAPE_BOX:
      s.type = ShapeType::Box;
      for (int k = 0; k < 3; ++k) s.half_extents[k] = o.half_extents[k];
      break;
    default:  // HANDPLAN_SHAPE_CONVEX (check_obstacle refused the rest)
      s.type = ShapeType::Convex;
      s.vertex_count = o.vertex_count;
      for (int v = 0; v < o.vertex_count; ++v) {
        for (int k = 0; k < 3; ++k) s.vertices[static_cast<std::size_t>(v)][k] = o.vertices[3 * v + k];
      }
      break;
  }
  for (int row = 0; row < 3; ++row) {
    s.local.t[row] = o.position[row];
    for (int col = 0; col < 3; ++col) s.local.R(row, col) = o.rotation[3 * row + col];
  }
  finalize_shape(s);
}

// The C obstacles into `out`: all of them checked first, so that on an error
// `out` is untouched (no staging copy of the scene is needed).
Status convert_scene(const handplan_obstacle* obstacles, int count, int capacity, Scene& out) noexcept {
  if (count < 0 || (count > 0 && obstacles == nullptr)) return Status::InvalidArgument;
  if (count > capacity) return Status::CapacityExhausted;
  for (int i = 0; i < count; ++i) {
    const Status st = check_obstacle(obstacles[i]);
    if (st != Status::Ok) return st;
  }
  out.count = count;
  for (int i = 0; i < count; ++i) convert_obstacle(obstacles[i], out.obstacles[static_cast<std::size_t>(i)]);
  return Status::Ok;
}

Status validate_config(const handplan_config& cfg) noexcept {
  if (cfg.robot == nullptr || cfg.hal == nullptr) return Status::InvalidArgument;
  const RobotModel& r = cfg.robot->model;
  if (cfg.arm_dofs != r.arm_dofs || cfg.hand_dofs != kHandDofs || r.dof_count != r.arm_dofs + kHandDofs ||
      r.arm_dofs < 0 || r.arm_dofs > kMaxArmJoints || cfg.limit_count != r.dof_count) {
    return Status::InvalidArgument;
  }
  if (!finite_positive(cfg.period) || !finite_positive(cfg.following_error_limit) ||
      cfg.following_error_cycles < 1 || cfg.heartbeat_timeout_cycles < 1 || !finite_positive(cfg.start_tolerance) ||
      !finite_positive(cfg.rest_velocity)) {
    return Status::InvalidArgument;
  }
  if (cfg.max_velocity == nullptr || cfg.max_acceleration == nullptr) return Status::InvalidArgument;
  if (!planner_built(cfg.planner)) return Status::InvalidArgument;
  for (int i = 0; i < cfg.limit_count; ++i) {
    if (!finite_positive(cfg.max_velocity[i]) || !finite_positive(cfg.max_acceleration[i])) {
      return Status::InvalidArgument;
    }
    if (cfg.max_jerk != nullptr && !(cfg.max_jerk[i] > 0.0)) return Status::InvalidArgument;
  }
  const handplan_capacities& cap = cfg.capacities;
  if (cap.max_roadmap_nodes < 0 || cap.max_path_waypoints < 0 || cap.max_obstacles < 0) return Status::InvalidArgument;
  if (cap.max_roadmap_nodes > kNodes || cap.max_path_waypoints > kWaypoints || cap.max_obstacles > kMaxObstacles) {
    return Status::CapacityExhausted;
  }
  if (cap.max_path_waypoints == 1) return Status::InvalidArgument;
  return Status::Ok;
}

// Configure and activate a device that is not active yet.
hal::HalStatus bring_up(hal::RobotHal& devices) noexcept {
  const hal::LifecycleState arm = devices.arm.lifecycle(devices.arm.self);
  const hal::LifecycleState hand = devices.hand.lifecycle(devices.hand.self);
  hal::HalStatus st = hal::HalStatus::Ok;
  if (arm == hal::LifecycleState::Unconfigured) st = hal::worse(st, devices.arm.transition(devices.arm.self, hal::Transition::Configure));
  if (hand == hal::LifecycleState::Unconfigured) st = hal::worse(st, devices.hand.transition(devices.hand.self, hal::Transition::Configure));
  if (is_error(st)) return st;
  if (devices.arm.lifecycle(devices.arm.self) == hal::LifecycleState::Inactive) {
    st = hal::worse(st, devices.arm.transition(devices.arm.self, hal::Transition::Activate));
  }
  if (devices.hand.lifecycle(devices.hand.self) == hal::LifecycleState::Inactive) {
    st = hal::worse(st, devices.hand.transition(devices.hand.self, hal::Transition::Activate));
  }
  if (is_error(st)) return st;
  const bool active = devices.arm.lifecycle(devices.arm.self) == hal::LifecycleState::Active &&
                      devices.hand.lifecycle(devices.hand.self) == hal::LifecycleState::Active;
  return active ? hal::HalStatus::Ok : hal::HalStatus::WrongState;
}

// Reads the devices and restarts the heartbeat watch from what they say.
hal::HalStatus first_read(Context& c) noexcept {
  const hal::HalStatus st = hal::robot_read(c.devices, &c.measured);
  gather(c);
  c.arm_heartbeat.reset(c.measured.arm.device.heartbeat);
  c.hand_heartbeat.reset(c.measured.hand.device.heartbeat);
  return st;
}

// The nearest hand posture the PMD map reaches (least squares per glove
// coordinate over the DOF it drives; held DOF at their offset), for a start
// taken from the measured position: sensor noise and tracking error put a
// measured hand slightly off the map's subspace. Joint values in rad, the arm
// unchanged; every value clamped into its range.
void project_onto_map(const RobotModel& robot, const double* q, DofVector& out) noexcept {
  const PmdModel& pmd = robot.pmd;
  const int a = robot.arm_dofs;
  out.resize(robot.dof_count);
  HandVector hand;
  for (int d = 0; d < kHandDofs; ++d) hand[d] = normalize(robot.dofs[static_cast<std::size_t>(a + d)], q[a + d]);
  PmdVector num = PmdVector::Zero(pmd.dims), den = PmdVector::Zero(pmd.dims);
  for (int d = 0; d < kHandDofs; ++d) {
    const std::size_t i = static_cast<std::size_t>(d);
    const int coord = pmd.coordinate[i];
    if (coord < 0) continue;
    num[coord] += pmd.gain[i] * (hand[d] - pmd.offset[i]);
    den[coord] += pmd.gain[i] * pmd.gain[i];
  }
  PmdVector glove(pmd.dims);
  for (int k = 0; k < pmd.dims; ++k) glove[k] = den[k] > 0.0 ? num[k] / den[k] : 0.0;
  HandVector back;
  hand_from_glove(pmd, glove, back);
  for (int i = 0; i < robot.dof_count; ++i) {
    const DofModel& dof = robot.dofs[static_cast<std::size_t>(i)];
    double v = i < a ? q[i] : denormalize(dof, back[i - a]);
    v = v < dof.lower ? dof.lower : (v > dof.upper ? dof.upper : v);
    out[i] = v;
  }
}

bool limits_ok_for_write(const Context& c) noexcept {
  for (int i = 0; i < c.dofs; ++i) {
    if (!std::isfinite(c.setpoint[static_cast<std::size_t>(i)]) || !std::isfinite(c.feed[static_cast<std::size_t>(i)])) {
      return false;
    }
  }
  return true;
}

}  // namespace
}  // namespace handplan::firmware

using handplan::Status;
using handplan::firmware::Context;
using handplan::firmware::g_ctx;

extern "C" {

void handplan_default_config(handplan_config* config) {
  if (config == nullptr) return;
  *config = handplan_config{};
  config->abi_version = HANDPLAN_ABI_VERSION;
  config->period = 1e-3;
  config->following_error_limit = 0.02;
  config->following_error_cycles = 3;
  config->heartbeat_timeout_cycles = 20;
  config->start_tolerance = 0.01;
  config->rest_velocity = 0.03;
  config->planner = HANDPLAN_PLANNER_PMD_CONNECT;
}

int handplan_planner_built(int planner) { return handplan::firmware::planner_built(planner) ? 1 : 0; }

handplan_status handplan_build_capacities(handplan_capacities* out) {
  if (out == nullptr) return HANDPLAN_ERR_INVALID_ARGUMENT;
  out->max_roadmap_nodes = handplan::firmware::kNodes;
  out->max_path_waypoints = handplan::firmware::kWaypoints;
  out->max_obstacles = handplan::kMaxObstacles;
  return HANDPLAN_OK;
}

handplan_status handplan_init(const handplan_config* config) {
  using namespace handplan;
  using namespace handplan::firmware;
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
  c->period = config->period;
  c->following_error_limit = config->following_error_limit;
  c->following_error_cycles = config->following_error_cycles;
  c->start_tolerance = config->start_tolerance;
  c->rest_velocity = config->rest_velocity;
  if (config->capacities.max_roadmap_nodes > 0) c->max_nodes = config->capacities.max_roadmap_nodes;
  if (config->capacities.max_path_waypoints > 0) c->max_waypoints = config->capacities.max_path_waypoints;
  if (config->capacities.max_obstacles > 0) c->max_obstacles = config->capacities.max_obstacles;
  c->arm_heartbeat.set_timeout(config->heartbeat_timeout_cycles);
  c->hand_heartbeat.set_timeout(config->heartbeat_timeout_cycles);
  c->limits.dof_count = c->dofs;
  for (int i = 0; i < c->dofs; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    c->limits.velocity[k] = config->max_velocity[i];
    c->limits.acceleration[k] = config->max_acceleration[i];
    c->limits.jerk[k] = config->max_jerk != nullptr ? config->max_jerk[i] : HUGE_VAL;
  }

  auto fail = [c](handplan_status s) {
    c->~Context();
    return s;
  };
  if (validate_limits(c->limits) != Status::Ok) return fail(HANDPLAN_ERR_INVALID_ARGUMENT);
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
  const hal::HalStatus read = first_read(*c);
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
  using namespace handplan::firmware;
  if (g_ctx == nullptr) return HANDPLAN_ERR_NOT_INITIALIZED;
  g_ready.store(false, std::memory_order_release);
  handplan::hal::robot_transition(g_ctx->devices, handplan::hal::Transition::Shutdown);
  g_ctx->~Context();
  g_ctx = nullptr;
  return HANDPLAN_OK;
}

handplan_status handplan_set_scene(const handplan_obstacle* obstacles, int count) {
  using namespace handplan::firmware;
  if (g_ctx == nullptr) return HANDPLAN_ERR_NOT_INITIALIZED;
  Context& c = *g_ctx;
  if (c.state != HANDPLAN_STATE_IDLE || c.planner.in_progress()) return HANDPLAN_ERR_BUSY;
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
  using namespace handplan;
  using namespace handplan::firmware;
  if (g_ctx == nullptr) return HANDPLAN_ERR_NOT_INITIALIZED;
  Context& c = *g_ctx;
  if (request == nullptr) return HANDPLAN_ERR_INVALID_ARGUMENT;
  if (request->abi_version != HANDPLAN_ABI_VERSION) return HANDPLAN_ERR_ABI_MISMATCH;
  if (c.fault != HANDPLAN_OK) return HANDPLAN_ERR_FAULTED;
  if (c.state != HANDPLAN_STATE_IDLE) return HANDPLAN_ERR_BUSY;
  if (request->goal == nullptr || request->dof_count != c.dofs || request->max_checks < 0 ||
      request->max_dimension < 0 || (request->edge_mode != HANDPLAN_EDGES_LAZY && request->edge_mode != HANDPLAN_EDGES_PAPER)) {
    return HANDPLAN_ERR_INVALID_ARGUMENT;
  }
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
  if (request->start == nullptr) {
    // From where the robot is: the measured position, moved onto the PMD map
    // and into the ranges when that is within start_tolerance of it (else as
    // measured, and begin() says what is wrong with it).
    DofVector projected;
    project_onto_map(c.robot, c.q.data(), projected);
    double moved = 0.0;
    for (int i = 0; i < c.dofs; ++i) moved = std::fmax(moved, std::fabs(projected[i] - c.q[static_cast<std::size_t>(i)]));
    for (int i = 0; i < c.dofs; ++i) r.start[i] = moved <= c.start_tolerance ? projected[i] : c.q[static_cast<std::size_t>(i)];
  }
  r.params = c.planner_defaults;
  r.params.seed = request->seed;
  r.params.max_checks = request->max_checks;
  r.params.max_dimension = request->max_dimension;
  r.params.max_nodes = c.max_nodes < kNodes ? c.max_nodes : 0;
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
  using namespace handplan;
  using namespace handplan::firmware;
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
  using namespace handplan::firmware;
  if (!g_ready.load(std::memory_order_acquire)) return HANDPLAN_ERR_NOT_INITIALIZED;
  g_ctx->cancel.store(true, std::memory_order_relaxed);
  return HANDPLAN_OK;
}

handplan_status handplan_get_plan_info(handplan_plan_info* out) {
  using namespace handplan::firmware;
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
  using namespace handplan::firmware;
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
  using namespace handplan;
  using namespace handplan::firmware;
  if (g_ctx == nullptr) return HANDPLAN_ERR_NOT_INITIALIZED;
  Context& c = *g_ctx;
  if (c.fault != HANDPLAN_OK) return HANDPLAN_ERR_FAULTED;
  if (c.state != HANDPLAN_STATE_IDLE) return HANDPLAN_ERR_BUSY;
  if (!c.plan_solved) return HANDPLAN_ERR_NO_PLAN;
  const DofVector& start = c.path[0];
  for (int i = 0; i < c.dofs; ++i) {
    if (!(std::fabs(c.q[static_cast<std::size_t>(i)] - start[i]) <= c.start_tolerance)) return HANDPLAN_ERR_NOT_AT_START;
  }
  const Status timed = c.trajectory.compute(c.path.data(), static_cast<std::size_t>(c.path_count), c.limits, c.period);
  if (timed != Status::Ok) return to_c(timed);
  const Status started = c.cursor.start(c.trajectory.view(), c.period);
  if (started != Status::Ok) return to_c(started);
  c.state = HANDPLAN_STATE_EXECUTING;
  c.motion = Motion::Follow;
  c.trajectory_done = false;
  c.stop_requested = false;
  c.goal_reached = false;
  c.max_following_error = 0.0;
  c.over_limit_cycles = 0;
  c.rest_cycle = -1;
  return HANDPLAN_OK;
}

handplan_status handplan_stop(void) {
  using namespace handplan::firmware;
  if (g_ctx == nullptr) return HANDPLAN_ERR_NOT_INITIALIZED;
  Context& c = *g_ctx;
  if (c.state == HANDPLAN_STATE_EXECUTING) {
    c.cursor.request_stop();
    c.motion = Motion::Stop;
    c.state = HANDPLAN_STATE_STOPPING;
    c.stop_requested = true;
    c.rest_cycle = -1;
  }
  return HANDPLAN_OK;
}

handplan_status handplan_tick(void) {
  using namespace handplan;
  using namespace handplan::firmware;
  if (g_ctx == nullptr) return HANDPLAN_ERR_NOT_INITIALIZED;
  Context& c = *g_ctx;
  ++c.cycle;

  // 1. Read and supervise.
  const hal::HalStatus read = hal::robot_read(c.devices, &c.measured);
  gather(c);
  hal::FaultFlags flags = 0;
  int joint = -1;
  handplan_status detected = detect_fault(c, read, &flags, &joint);
  watch_following_error(c);
  if (detected == HANDPLAN_OK && c.motion != Motion::Hold && c.fault == HANDPLAN_OK) {
    c.over_limit_cycles = c.following_error > c.following_error_limit ? c.over_limit_cycles + 1 : 0;
    if (c.over_limit_cycles >= c.following_error_cycles) {
      detected = HANDPLAN_FAULT_FOLLOWING_ERROR;
      joint = c.following_error_joint;
    }
  }
  if (detected != HANDPLAN_OK && c.fault == HANDPLAN_OK) enter_fault(c, detected, flags, joint);

  // 2. The next setpoint.
  for (int i = 0; i < c.dofs; ++i) c.feed[static_cast<std::size_t>(i)] = 0.0;
  if (c.motion != Motion::Hold && !c.trajectory_done) {
    TrajectorySample sample;
    const Status st = c.cursor.next(&sample);
    for (int i = 0; i < c.dofs; ++i) {
      c.setpoint[static_cast<std::size_t>(i)] = sample.position[i];
      c.feed[static_cast<std::size_t>(i)] = sample.velocity[i];
    }
    c.have_setpoint = true;
    if (st != Status::InProgress) c.trajectory_done = true;
  }

  // 3. At rest? (the trajectory has ended and every joint that reports is still)
  handplan_status result = HANDPLAN_IN_PROGRESS;
  const bool still = at_rest(c);
  if (c.fault != HANDPLAN_OK) {
    if (c.state == HANDPLAN_STATE_STOPPING && (c.motion == Motion::Hold || c.trajectory_done) && still) {
      c.state = HANDPLAN_STATE_FAULTED;
      c.rest_cycle = c.cycle;
      c.motion = Motion::Hold;
    }
    result = c.fault;
  } else if (c.motion == Motion::Hold) {
    result = HANDPLAN_OK;
  } else if (c.trajectory_done && still) {
    const bool was_stop = c.stop_requested;
    c.goal_reached = !was_stop;
    c.state = HANDPLAN_STATE_IDLE;
    c.motion = Motion::Hold;
    c.rest_cycle = c.cycle;
    c.stop_requested = false;
    result = was_stop ? HANDPLAN_STOPPED : HANDPLAN_OK;
  }

  // 4. Write (the devices in fault refuse; the healthy ones brake along the path).
  if (!limits_ok_for_write(c)) {
    if (c.fault == HANDPLAN_OK) enter_fault(c, HANDPLAN_FAULT_INVALID_COMMAND, 0, -1);
    for (int i = 0; i < c.dofs; ++i) {
      c.setpoint[static_cast<std::size_t>(i)] = c.last_setpoint[static_cast<std::size_t>(i)];
      c.feed[static_cast<std::size_t>(i)] = 0.0;
    }
    result = c.fault;
  }
  hal::set_robot_command(&c.command, c.robot.arm_dofs, c.setpoint.data(), c.feed.data(), c.dofs,
                         hal::ControlMode::Position);
  hal::robot_write(c.devices, &c.command);
  c.last_setpoint = c.setpoint;
  c.last_tick = result;
  return result;
}

handplan_status handplan_recover(void) {
  using namespace handplan;
  using namespace handplan::firmware;
  if (g_ctx == nullptr) return HANDPLAN_ERR_NOT_INITIALIZED;
  Context& c = *g_ctx;
  if (c.fault == HANDPLAN_OK) return HANDPLAN_OK;
  if (c.state != HANDPLAN_STATE_FAULTED) return HANDPLAN_ERR_BUSY;
  hal::RobotHal& d = c.devices;
  if (d.arm.lifecycle(d.arm.self) == hal::LifecycleState::Fault) d.arm.transition(d.arm.self, hal::Transition::Recover);
  if (d.hand.lifecycle(d.hand.self) == hal::LifecycleState::Fault) d.hand.transition(d.hand.self, hal::Transition::Recover);
  if (bring_up(d) != hal::HalStatus::Ok) return c.fault;
  const hal::HalStatus read = first_read(c);
  hal::FaultFlags flags = 0;
  int joint = -1;
  if (is_error(read) || detect_fault(c, read, &flags, &joint) != HANDPLAN_OK) return c.fault;
  c.fault = HANDPLAN_OK;
  c.fault_flags = 0;
  c.fault_joint = -1;
  c.state = HANDPLAN_STATE_IDLE;
  c.motion = Motion::Hold;
  c.over_limit_cycles = 0;
  hold_here(c);
  c.last_setpoint = c.setpoint;
  return HANDPLAN_OK;
}

handplan_status handplan_get_execution(handplan_execution_info* out) {
  using namespace handplan::firmware;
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
  out->state = c.state;
  out->last_tick = c.last_tick;
  out->fault = c.fault;
  out->fault_flags = c.fault_flags;
  out->fault_joint = c.fault_joint;
  out->cycle = c.cycle;
  out->fault_cycle = c.fault_cycle;
  out->rest_cycle = c.rest_cycle;
  out->goal_reached = c.goal_reached ? 1 : 0;
  out->trajectory_time = c.motion == Motion::Hold && !c.cursor.started() ? 0.0 : c.cursor.time();
  out->trajectory_duration = c.trajectory.duration();
  out->following_error = c.following_error;
  out->following_error_joint = c.following_error_joint;
  out->max_following_error = c.max_following_error;
  out->dof_count = c.dofs;
  for (int i = 0; i < c.dofs; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    out->position[i] = c.q[k];
    out->velocity[i] = c.qd[k];
    out->setpoint[i] = c.setpoint[k];
  }
  return HANDPLAN_OK;
}

}  // extern "C"
