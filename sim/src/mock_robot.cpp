#include "handplan/sim/mock_robot.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>

namespace handplan::sim {

using hal::bit;
using hal::ControlMode;
using hal::Fault;
using hal::FaultFlags;
using hal::HalStatus;
using hal::LifecycleState;
using hal::Transition;

namespace {

constexpr int kRing = kMaxLatencyCycles + 1;

std::size_t slot(std::int64_t cycle) noexcept { return static_cast<std::size_t>(cycle % kRing); }
std::size_t idx(int i) noexcept { return static_cast<std::size_t>(i); }

bool finite_positive(double x) noexcept { return std::isfinite(x) && x > 0.0; }

bool valid_servo(const ServoParams& p) noexcept {
  const hal::JointLimits& l = p.limits;
  return finite_positive(p.inertia) && std::isfinite(p.friction) && p.friction >= 0.0 &&
         std::isfinite(p.position_gain) && p.position_gain >= 0.0 && std::isfinite(p.velocity_gain) &&
         p.velocity_gain >= 0.0 && std::isfinite(p.impedance_scale) && p.impedance_scale >= 0.0 &&
         std::isfinite(p.correction_accel) && p.correction_accel >= 0.0 && std::isfinite(l.lower) &&
         std::isfinite(l.upper) && l.lower <= l.upper && finite_positive(l.velocity) &&
         finite_positive(l.acceleration) && finite_positive(l.effort) && finite_positive(l.current) &&
         std::isfinite(l.temperature) && finite_positive(p.torque_constant) && std::isfinite(p.thermal_gain) &&
         std::isfinite(p.thermal_time) && std::isfinite(p.ambient) && std::isfinite(p.position_noise) &&
         std::isfinite(p.velocity_noise) && std::isfinite(p.effort_noise);
}

bool valid_device(const DeviceConfig& d, int expected_joints) noexcept {
  if (d.joint_count != expected_joints || d.joint_count < 0 || d.joint_count > hal::kMaxDeviceJoints) return false;
  if (d.command_latency < 0 || d.command_latency > kMaxLatencyCycles) return false;
  if (d.state_latency < 0 || d.state_latency > kMaxLatencyCycles) return false;
  if (d.watchdog_cycles < 1 || d.comm_timeout_cycles < 1 || d.stall_cycles < 1) return false;
  if (!finite_positive(d.stall_window) || !finite_positive(d.stall_velocity) || !finite_positive(d.encoder_jump_factor)) {
    return false;
  }
  for (int j = 0; j < d.joint_count; ++j) {
    if (!valid_servo(d.joints[idx(j)])) return false;
  }
  return true;
}

// The hand's finger a DOF belongs to (index into finger arrays).
std::size_t finger_of(int dof) noexcept { return static_cast<std::size_t>(hal::dof_finger(dof)); }

}  // namespace

const char* device_name(Device d) noexcept { return d == Device::Arm ? "arm" : "hand"; }

const char* fault_kind_name(FaultKind k) noexcept {
  switch (k) {
    case FaultKind::CommLoss: return "comm_loss";
    case FaultKind::StuckJoint: return "stuck_joint";
    case FaultKind::EncoderJump: return "encoder_jump";
    case FaultKind::OverCurrent: return "over_current";
    case FaultKind::DriverReset: return "driver_reset";
    case FaultKind::EStop: return "estop";
    case FaultKind::CorruptCommand: return "corrupt_command";
  }
  return "unknown_fault_kind";
}

hal::Fault reported_fault(FaultKind k) noexcept {
  switch (k) {
    case FaultKind::CommLoss: return Fault::CommLost;
    case FaultKind::StuckJoint: return Fault::Stall;
    case FaultKind::EncoderJump: return Fault::EncoderJump;
    case FaultKind::OverCurrent: return Fault::OverCurrent;
    case FaultKind::DriverReset: return Fault::DriverReset;
    case FaultKind::EStop: return Fault::EStop;
    case FaultKind::CorruptCommand: return Fault::InvalidCommand;
  }
  return Fault::InvalidCommand;
}

// ---- default configuration -----------------------------------------------------

Status default_mock_config(const RobotModel& robot, MockConfig* out) noexcept {
  if (out == nullptr || robot.arm_dofs < 0 || robot.arm_dofs > kMaxArmJoints ||
      robot.dof_count != robot.arm_dofs + kHandDofs) {
    return Status::InvalidArgument;
  }
  MockConfig c;
  c.arm.joint_count = robot.arm_dofs;
  c.hand.joint_count = kHandDofs;
  // Arm: a research arm carrying the 1.8 kg hand; inertias reflected to the
  // joint, shoulder to wrist. Velocity 90 deg/s, acceleration 6 rad/s^2.
  // (Seven values: the host's arms; the MCU profile has fewer joints.)
  static constexpr double kArmInertia[] = {0.6, 0.3, 0.05, 0.05, 0.02, 0.02, 0.01};
  static_assert(kMaxArmJoints <= static_cast<int>(sizeof(kArmInertia) / sizeof(kArmInertia[0])),
                "an inertia for every arm joint");
  for (int j = 0; j < robot.arm_dofs; ++j) {
    ServoParams& p = c.arm.joints[idx(j)];
    p.inertia = kArmInertia[j];
    p.friction = 0.5 * p.inertia;
    p.position_gain = 30.0;
    p.velocity_gain = 120.0;
    p.limits.lower = robot.dofs[idx(j)].lower;
    p.limits.upper = robot.dofs[idx(j)].upper;
    p.limits.velocity = deg_to_rad(90.0);
    p.limits.acceleration = 6.0;
    p.limits.effort = 2.0 * (p.inertia * p.limits.acceleration + p.friction * p.limits.velocity);
    p.torque_constant = 5.0;
    p.limits.current = 1.2 * p.limits.effort / p.torque_constant;
    const double rated = 0.5 * p.limits.effort / p.torque_constant;
    p.thermal_gain = 50.0 / (rated * rated);
    p.limits.temperature = 90.0;
    p.position_noise = 2e-5;
    p.velocity_noise = 2e-3;
    p.effort_noise = 0.05;
  }
  // SAH: DLR Hand II drive train (Harmonic Drive 100:1 rated 1.8 N m, about
  // 360 deg/s per joint); the motor inertia reflected through the gear
  // dominates. Potentiometer joint sensors: noisier than the arm's encoders.
  for (int j = 0; j < kHandDofs; ++j) {
    ServoParams& p = c.hand.joints[idx(j)];
    const int kind = j < 4 ? j : (j - 4) % 3 + 1;  // 0 rotation, 1 abduction, 2 proximal, 3 medial
    p.inertia = j == 0 ? 4e-3 : (kind == 3 ? 1e-3 : 2e-3);
    p.friction = 0.02;
    p.position_gain = 50.0;
    p.velocity_gain = 200.0;
    p.limits.lower = robot.dofs[idx(robot.arm_dofs + j)].lower;
    p.limits.upper = robot.dofs[idx(robot.arm_dofs + j)].upper;
    p.limits.velocity = deg_to_rad(360.0);
    p.limits.acceleration = 100.0;
    p.limits.effort = 1.8;
    p.torque_constant = 2.0;
    p.limits.current = 1.2 * p.limits.effort / p.torque_constant;
    const double rated = 0.5 * p.limits.effort / p.torque_constant;
    p.thermal_gain = 50.0 / (rated * rated);
    p.limits.temperature = 90.0;
    p.position_noise = deg_to_rad(0.01);
    p.velocity_noise = 5e-3;
    p.effort_noise = 5e-3;
  }
  *out = c;
  return Status::Ok;
}

// ---- the host side (HAL drivers) -------------------------------------------------

HalStatus MockDriver::info(hal::DeviceInfo* out) const noexcept {
  if (out == nullptr || config_ == nullptr) return HalStatus::InvalidArgument;
  out->joint_count = config_->joint_count;
  for (int j = 0; j < config_->joint_count; ++j) out->limits[idx(j)] = config_->joints[idx(j)].limits;
  out->watchdog_cycles = config_->watchdog_cycles;
  out->comm_timeout_cycles = config_->comm_timeout_cycles;
  return HalStatus::Ok;
}

HalStatus MockDriver::transition(Transition t) noexcept {
  if (robot_ == nullptr || !robot_->initialized_) return HalStatus::WrongState;
  LifecycleState next = lifecycle_.state();
  const HalStatus allowed = hal::next_state(lifecycle_.state(), t, &next);
  if (allowed != HalStatus::Ok) return allowed;
  const std::int64_t now = robot_->clock_.cycles();
  switch (t) {
    case Transition::Configure:
      // A fresh configuration: the drive's latched faults clear, the encoder
      // is re-referenced. Not while the power is cut or the bus is down.
      if (robot_->estop_) return HalStatus::EStop;
      if (robot_->comm_lost(device_)) return HalStatus::DriverFault;
      robot_->reset_drive_faults(device_);
      host_faults_ = 0;
      command_flags_ = {};
      last_reply_cycle_ = now;
      configured_cycle_ = now;
      break;
    case Transition::Activate:
      if (robot_->estop_) return HalStatus::EStop;
      if (robot_->comm_lost(device_) || (robot_->dev(device_).drive_faults & hal::kLatchedFaults) != 0) {
        return HalStatus::DriverFault;
      }
      robot_->enable_drive(device_);
      break;
    case Transition::Deactivate:
    case Transition::Shutdown:
    case Transition::Recover:
      robot_->disable_drive(device_);
      break;
    case Transition::Cleanup:
      break;
  }
  return lifecycle_.request(t);
}

HalStatus MockDriver::read_measurement(Measurement* out) noexcept {
  if (robot_ == nullptr || !robot_->initialized_) return HalStatus::WrongState;
  if (!hal::reports_state(lifecycle_.state())) return HalStatus::WrongState;
  const MockRobot::DriveState& d = robot_->dev(device_);
  const std::int64_t now = robot_->clock_.cycles();
  bool fresh = false;
  if (!robot_->comm_lost(device_)) {
    const std::int64_t m = std::max<std::int64_t>(0, now - config_->state_latency);
    const std::size_t s = slot(m);
    if (d.state_cycle[s] == m && d.states[s].present) {
      last_ = d.states[s];
      // Faults a drive reported before its last configuration are history.
      if (static_cast<std::int64_t>(last_.device.stamp) < configured_cycle_) {
        last_.device.faults &= ~hal::kLatchedFaults;
        for (auto& j : last_.joints) j.faults &= ~hal::kLatchedFaults;
      }
      last_reply_cycle_ = now;
      fresh = true;
    }
  }
  if (!fresh && now - last_reply_cycle_ >= config_->comm_timeout_cycles) {
    host_faults_ |= bit(Fault::CommLost);
  }
  if (((last_.device.faults & hal::kLatchedFaults) | host_faults_) != 0) lifecycle_.enter_fault();
  *out = last_;
  FaultFlags device_flags = out->device.faults | host_faults_;
  for (int j = 0; j < config_->joint_count; ++j) {
    out->joints[idx(j)].faults |= command_flags_[idx(j)];
    device_flags |= out->joints[idx(j)].faults;
  }
  out->device.faults = device_flags;
  out->device.lifecycle = lifecycle_.state();
  if (lifecycle_.state() == LifecycleState::Fault) return HalStatus::DriverFault;
  return fresh ? HalStatus::Ok : HalStatus::NoReply;
}

HalStatus MockDriver::check_writable() const noexcept {
  if (robot_ == nullptr || !robot_->initialized_) return HalStatus::WrongState;
  if (lifecycle_.state() == LifecycleState::Fault) return HalStatus::DriverFault;
  if (!hal::can_write(lifecycle_.state())) return HalStatus::WrongState;
  return HalStatus::Ok;
}

HalStatus MockDriver::submit(const Setpoint& sp, const FaultFlags* joint_flags, HalStatus validation) noexcept {
  for (int j = 0; j < config_->joint_count; ++j) command_flags_[idx(j)] = joint_flags[j] & hal::kCommandFaults;
  if (validation != HalStatus::Ok) return validation;  // rejected: the drive holds its last setpoint
  if (robot_->comm_lost(device_)) return HalStatus::NoReply;   // the frame is dropped on the bus
  MockRobot::DriveState& d = robot_->dev(device_);
  const std::int64_t now = robot_->clock_.cycles();
  d.commands[slot(now)] = sp;
  d.commands[slot(now)].present = true;
  d.command_cycle[slot(now)] = now;
  return HalStatus::Ok;
}

void MockDriver::apply_corruption(Setpoint& sp) noexcept {
  MockRobot::DriveState& d = robot_->dev(device_);
  if (d.corrupt_pending) {
    d.corrupt_pending = false;
    sp.joints[idx(d.corrupt_joint)].position = d.corrupt_value;
  }
}

HalStatus MockArmDriver::read(hal::ArmState* out) noexcept {
  if (out == nullptr) return HalStatus::InvalidArgument;
  Measurement m;
  const HalStatus st = read_measurement(&m);
  if (st == HalStatus::WrongState) return st;
  out->joint_count = config_->joint_count;
  for (int j = 0; j < config_->joint_count; ++j) out->joints[idx(j)] = m.joints[idx(j)];
  out->device = m.device;
  return st;
}

HalStatus MockArmDriver::write(const hal::ArmCommand* cmd) noexcept {
  if (cmd == nullptr) return HalStatus::InvalidArgument;
  const HalStatus w = check_writable();
  if (w != HalStatus::Ok) return w;
  const int n = config_->joint_count;
  if (cmd->joint_count != n) return HalStatus::InvalidArgument;
  Setpoint sp;
  for (int j = 0; j < n; ++j) sp.joints[idx(j)] = cmd->joints[idx(j)];
  sp.heartbeat = cmd->heartbeat;
  apply_corruption(sp);
  FaultFlags flags[hal::kMaxDeviceJoints] = {};
  HalStatus worst = HalStatus::Ok;
  for (int j = 0; j < n; ++j) {
    worst = hal::worse(worst, hal::validate_joint_command(sp.joints[idx(j)], config_->joints[idx(j)].limits, &flags[j]));
  }
  return submit(sp, flags, worst);
}

HalStatus MockHandDriver::read(hal::HandState* out) noexcept {
  if (out == nullptr) return HalStatus::InvalidArgument;
  Measurement m;
  const HalStatus st = read_measurement(&m);
  if (st == HalStatus::WrongState) return st;
  for (int j = 0; j < kHandDofs; ++j) out->joints[idx(j)] = m.joints[idx(j)];
  out->fingers = m.fingers;
  out->device = m.device;
  return st;
}

HalStatus MockHandDriver::write(const hal::HandCommand* cmd) noexcept {
  if (cmd == nullptr) return HalStatus::InvalidArgument;
  const HalStatus w = check_writable();
  if (w != HalStatus::Ok) return w;
  hal::HandCommand c = *cmd;
  Setpoint sp;
  for (int j = 0; j < kHandDofs; ++j) sp.joints[idx(j)] = c.joints[idx(j)];
  apply_corruption(sp);
  for (int j = 0; j < kHandDofs; ++j) c.joints[idx(j)] = sp.joints[idx(j)];
  sp.fingers = c.finger_enabled;
  sp.heartbeat = c.heartbeat;
  std::array<hal::JointLimits, hal::kMaxDeviceJoints> limits{};
  for (int j = 0; j < kHandDofs; ++j) limits[idx(j)] = config_->joints[idx(j)].limits;
  std::array<FaultFlags, kHandDofs> flags{};
  const HalStatus st = hal::validate_hand_command(c, limits, flags);
  return submit(sp, flags.data(), st);
}

// ---- the robot -------------------------------------------------------------------

Status MockRobot::init(const MockConfig& config, const RobotModel* robot, const Scene* scene, const double* initial,
                       int initial_count) noexcept {
  initialized_ = false;
  if (!finite_positive(config.period) || config.substeps < 1 || config.contact_check_every < 0) {
    return Status::InvalidArgument;
  }
  if (config.arm.joint_count < 0 || config.arm.joint_count > kMaxArmJoints) return Status::InvalidArgument;
  if (!valid_device(config.arm, config.arm.joint_count) || !valid_device(config.hand, kHandDofs)) {
    return Status::InvalidArgument;
  }
  const int n = config.arm.joint_count + kHandDofs;
  if (initial == nullptr || initial_count != n) return Status::InvalidArgument;
  if (robot != nullptr && (robot->arm_dofs != config.arm.joint_count || robot->dof_count != n)) {
    return Status::InvalidArgument;
  }
  for (int i = 0; i < n; ++i) {
    const bool arm = i < config.arm.joint_count;
    const ServoParams& p = arm ? config.arm.joints[idx(i)] : config.hand.joints[idx(i - config.arm.joint_count)];
    if (!std::isfinite(initial[i])) return Status::InvalidArgument;
    if (initial[i] < p.limits.lower || initial[i] > p.limits.upper) return Status::OutOfRange;
  }

  config_ = config;
  clock_ = SimClock(static_cast<std::int64_t>(std::llround(config.period * 1e9)));
  estop_ = false;
  estop_until_ = 0;
  pending_count_ = 0;
  contact_ = Contact{};
  contact_cycle_ = -1;
  contact_checks_ = 0;

  for (int k = 0; k < 2; ++k) {
    const Device d = k == 0 ? Device::Arm : Device::Hand;
    DriveState& s = dev(d);
    const DeviceConfig& dc = dev_config(d);
    const int first = d == Device::Arm ? 0 : config.arm.joint_count;
    s.servo = {};
    s.encoder_offset = {};
    s.stall_count = {};
    s.stuck_until = {};
    s.current_until = {};
    s.current_spike = {};
    s.current = {};
    s.joint_faults = {};
    s.drive_faults = 0;
    s.enabled = false;
    s.heartbeat = 0;
    s.command_heartbeat = hal::HeartbeatMonitor(dc.watchdog_cycles);
    s.watching = false;
    // Separate, reproducible noise streams per device.
    s.noise.reseed(config.noise_seed * 2u + static_cast<std::uint64_t>(k));
    s.command_cycle.fill(-1);
    s.state_cycle.fill(-1);
    s.corrupt_pending = false;
    s.comm_lost_from = 0;
    s.comm_lost_until = 0;
    for (int j = 0; j < dc.joint_count; ++j) {
      ServoState& sv = s.servo[idx(j)];
      sv.position = initial[first + j];
      sv.temperature = dc.joints[idx(j)].ambient;
      s.setpoint[idx(j)] = sv.position;
      s.feed_forward[idx(j)] = 0.0;
      s.mode[idx(j)] = ControlMode::Off;
      s.last_sensed[idx(j)] = sv.position;
    }
    s.finger_enabled = {};
    measure_device(d);
  }

  arm_driver_.robot_ = this;
  arm_driver_.device_ = Device::Arm;
  arm_driver_.config_ = &config_.arm;
  hand_driver_.robot_ = this;
  hand_driver_.device_ = Device::Hand;
  hand_driver_.config_ = &config_.hand;
  for (MockDriver* drv : {static_cast<MockDriver*>(&arm_driver_), static_cast<MockDriver*>(&hand_driver_)}) {
    drv->lifecycle_ = hal::Lifecycle{};
    drv->last_ = MockDriver::Measurement{};
    drv->last_reply_cycle_ = 0;
    drv->configured_cycle_ = 0;
    drv->command_flags_ = {};
    drv->host_faults_ = 0;
  }

  has_world_ = false;
  if (robot != nullptr) {
    robot_ = *robot;
    robot_.scene_padding = 0.0;
    robot_.self_padding = 0.0;  // contact means real touching
    // Assigned in place: the conditional's Scene temporary (~87 KB) overflowed
    // a small target's stack.
    if (scene != nullptr) {
      scene_ = *scene;
    } else {
      scene_.count = 0;
    }
    const Status st = world_.init(&robot_, &scene_);
    if (st != Status::Ok) return st;
    has_world_ = true;
  }
  initialized_ = true;
  return Status::Ok;
}

Status MockRobot::set_scene(const Scene& scene) noexcept {
  if (!has_world_) return Status::InvalidArgument;
  scene_ = scene;
  return world_.set_scene(&scene_);
}

HalStatus MockRobot::read_estop(bool* pressed) const noexcept {
  if (pressed == nullptr) return HalStatus::InvalidArgument;
  *pressed = estop_;
  return HalStatus::Ok;
}

hal::RobotHal MockRobot::robot_hal() noexcept {
  hal::RobotHal h;
  h.arm = hal::make_arm_driver_table(arm_driver_);
  h.hand = hal::make_hand_driver_table(hand_driver_);
  h.estop = hal::make_estop_input(*this);
  return h;
}

bool MockRobot::true_positions(double* q, int n) const noexcept {
  if (q == nullptr || n != dof_count()) return false;
  const int na = config_.arm.joint_count;
  for (int i = 0; i < na; ++i) q[i] = arm_.servo[idx(i)].position;
  for (int i = 0; i < kHandDofs; ++i) q[na + i] = hand_.servo[idx(i)].position;
  return true;
}

Status MockRobot::inject(const FaultInjection& f) noexcept {
  if (!initialized_) return Status::InvalidArgument;
  if (f.duration < 0) return Status::InvalidArgument;
  const bool joint_fault = f.kind == FaultKind::StuckJoint || f.kind == FaultKind::EncoderJump ||
                           f.kind == FaultKind::OverCurrent || f.kind == FaultKind::CorruptCommand;
  if (joint_fault && (f.joint < 0 || f.joint >= dev_config(f.device).joint_count)) return Status::InvalidArgument;
  if ((f.kind == FaultKind::EncoderJump || f.kind == FaultKind::OverCurrent) && !std::isfinite(f.magnitude)) {
    return Status::InvalidArgument;
  }
  if (pending_count_ >= kMaxInjections) return Status::CapacityExhausted;
  pending_[idx(pending_count_++)] = f;
  return Status::Ok;
}

void MockRobot::clear_injections() noexcept {
  pending_count_ = 0;
  estop_ = false;
  estop_until_ = 0;
  for (DriveState* s : {&arm_, &hand_}) {
    s->comm_lost_until = 0;
    for (auto& sv : s->servo) sv.stuck = false;
    s->current_until = {};
    s->corrupt_pending = false;
  }
}

void MockRobot::apply_injections() noexcept {
  const std::int64_t now = clock_.cycles();
  int keep = 0;
  for (int i = 0; i < pending_count_; ++i) {
    const FaultInjection f = pending_[idx(i)];
    if (f.at_cycle > now) {
      pending_[idx(keep++)] = f;
      continue;
    }
    DriveState& s = dev(f.device);
    const std::size_t j = idx(f.joint);
    switch (f.kind) {
      case FaultKind::CommLoss:
        // Frames in flight are lost: from the next cycle's read and write on.
        if (!comm_lost(f.device)) s.comm_lost_from = now + 1;
        s.comm_lost_until = std::max(s.comm_lost_until, now + 1 + f.duration);
        break;
      case FaultKind::StuckJoint:
        s.servo[j].stuck = true;
        s.stuck_until[j] = f.duration == 0 ? -1 : now + f.duration;
        break;
      case FaultKind::EncoderJump:
        s.encoder_offset[j] += f.magnitude;
        break;
      case FaultKind::OverCurrent:
        s.current_spike[j] = f.magnitude;
        s.current_until[j] = now + std::max<std::int64_t>(1, f.duration);
        break;
      case FaultKind::DriverReset:
        drive_fault(f.device, -1, Fault::DriverReset);
        s.heartbeat = 0;
        break;
      case FaultKind::EStop:
        estop_ = true;
        estop_until_ = f.duration == 0 ? -1 : now + f.duration;
        break;
      case FaultKind::CorruptCommand:
        s.corrupt_pending = true;
        s.corrupt_joint = f.joint;
        s.corrupt_value = f.magnitude;
        break;
    }
  }
  pending_count_ = keep;
}

void MockRobot::drive_fault(Device d, int joint, Fault f) noexcept {
  DriveState& s = dev(d);
  if (joint >= 0) s.joint_faults[idx(joint)] |= bit(f);
  s.drive_faults |= bit(f);
  s.enabled = false;  // the drive stops: brake to standstill, then hold
}

void MockRobot::enable_drive(Device d) noexcept {
  DriveState& s = dev(d);
  const DeviceConfig& dc = dev_config(d);
  s.enabled = true;
  // Bumpless: hold where the joints are until the first command arrives.
  for (int j = 0; j < dc.joint_count; ++j) {
    s.setpoint[idx(j)] = s.servo[idx(j)].position + s.encoder_offset[idx(j)];
    s.feed_forward[idx(j)] = 0.0;
    s.mode[idx(j)] = ControlMode::Position;
    s.stall_count[idx(j)] = 0;
  }
  s.finger_enabled.fill(true);
  s.watching = false;
  // Commands written before activation are not delivered.
  s.command_cycle.fill(-1);
}

void MockRobot::disable_drive(Device d) noexcept { dev(d).enabled = false; }

void MockRobot::reset_drive_faults(Device d) noexcept {
  DriveState& s = dev(d);
  const DeviceConfig& dc = dev_config(d);
  s.joint_faults = {};
  s.drive_faults = 0;
  for (int j = 0; j < dc.joint_count; ++j) {
    s.encoder_offset[idx(j)] = 0.0;  // re-referenced
    s.last_sensed[idx(j)] = s.servo[idx(j)].position;
    s.stall_count[idx(j)] = 0;
  }
}

void MockRobot::step_device(Device d) noexcept {
  DriveState& s = dev(d);
  const DeviceConfig& dc = dev_config(d);
  const std::int64_t now = clock_.cycles();
  const double dt = config_.period;
  const double h = dt / config_.substeps;
  const bool hand = d == Device::Hand;

  if (estop_) drive_fault(d, -1, Fault::EStop);

  // Encoder plausibility, on the reading before the servo acts on it.
  for (int j = 0; j < dc.joint_count; ++j) {
    const std::size_t k = idx(j);
    const double sensed = s.servo[k].position + s.encoder_offset[k];
    const double bound = dc.encoder_jump_factor * dc.joints[k].limits.velocity * dt;
    if (std::fabs(sensed - s.last_sensed[k]) > bound) drive_fault(d, j, Fault::EncoderJump);
    s.last_sensed[k] = sensed;
    if (s.servo[k].stuck && s.stuck_until[k] >= 0 && now >= s.stuck_until[k]) s.servo[k].stuck = false;
  }

  // The command sent command_latency cycles ago, if one was.
  const std::int64_t sent = now - dc.command_latency;
  const MockDriver::Setpoint* cmd = nullptr;
  if (sent >= 0 && s.command_cycle[slot(sent)] == sent && s.commands[slot(sent)].present) {
    cmd = &s.commands[slot(sent)];
  }
  if (s.enabled) {
    if (cmd != nullptr) {
      if (!s.watching) s.command_heartbeat.reset(cmd->heartbeat - 1u);  // arm it: this one counts as new
      s.watching = true;
      s.command_heartbeat.update(cmd->heartbeat);
      for (int j = 0; j < dc.joint_count; ++j) {
        s.setpoint[idx(j)] = cmd->joints[idx(j)].position;
        s.feed_forward[idx(j)] = cmd->joints[idx(j)].velocity;
        s.mode[idx(j)] = cmd->joints[idx(j)].mode;
      }
      if (hand) s.finger_enabled = cmd->fingers;
    } else if (s.watching) {
      s.command_heartbeat.miss();
    }
    if (s.command_heartbeat.expired()) drive_fault(d, -1, Fault::Watchdog);
  }

  for (int j = 0; j < dc.joint_count; ++j) {
    const std::size_t k = idx(j);
    const ServoParams& p = dc.joints[k];
    ServoState& sv = s.servo[k];
    const bool finger_on = !hand || s.finger_enabled[finger_of(j)];
    const bool track = s.enabled && finger_on && s.mode[k] != ControlMode::Off;
    const ServoDrive drive = track ? ServoDrive::Track : ServoDrive::Brake;
    const double gain = s.mode[k] == ControlMode::Impedance ? p.impedance_scale : 1.0;
    for (int sub = 0; sub < config_.substeps; ++sub) {
      const double ref = s.setpoint[k] + s.feed_forward[k] * (sub * h);
      servo_substep(p, drive, ref, s.feed_forward[k], sv.position + s.encoder_offset[k], gain, h, sv);
    }
    // The reference moved on by one period; without a new command the drive
    // holds where the last one's interval ended.
    s.setpoint[k] += s.feed_forward[k] * dt;
    if (cmd == nullptr || !s.enabled) s.feed_forward[k] = 0.0;

    double current = sv.effort / p.torque_constant;
    if (now < s.current_until[k]) current = s.current_spike[k];
    s.current[k] = current;
    servo_heat(p, current, dt, sv);
    if (std::fabs(current) > p.limits.current) drive_fault(d, j, Fault::OverCurrent);
    if (sv.temperature > p.limits.temperature) drive_fault(d, j, Fault::OverTemperature);
    // Stall: pushed away from where it is and not moving.
    const double error = s.setpoint[k] - (sv.position + s.encoder_offset[k]);
    if (track && std::fabs(error) > dc.stall_window && std::fabs(sv.velocity) < dc.stall_velocity) {
      if (++s.stall_count[k] >= dc.stall_cycles) drive_fault(d, j, Fault::Stall);
    } else {
      s.stall_count[k] = 0;
    }
  }
  ++s.heartbeat;
}

void MockRobot::measure_device(Device d) noexcept {
  DriveState& s = dev(d);
  const DeviceConfig& dc = dev_config(d);
  const std::int64_t m = clock_.cycles();
  MockDriver::Measurement& out = s.states[slot(m)];
  for (int j = 0; j < dc.joint_count; ++j) {
    const std::size_t k = idx(j);
    const ServoParams& p = dc.joints[k];
    const ServoState& sv = s.servo[k];
    hal::JointState& js = out.joints[k];
    const double pn = config_.noise ? p.position_noise : 0.0;
    const double vn = config_.noise ? p.velocity_noise : 0.0;
    const double en = config_.noise ? p.effort_noise : 0.0;
    js.position = sv.position + s.encoder_offset[k] + s.noise.normal(pn);
    js.velocity = sv.velocity + s.noise.normal(vn);
    js.effort = sv.effort + s.noise.normal(en);
    js.current = s.current[k];
    js.temperature = sv.temperature;
    js.faults = s.joint_faults[k];
  }
  if (d == Device::Hand) {
    for (int f = 0; f < hal::kFingerCount; ++f) {
      const hal::Finger finger = static_cast<hal::Finger>(f);
      const bool on = s.enabled && s.finger_enabled[idx(f)];
      out.fingers[idx(f)].enabled = on;
      out.fingers[idx(f)].mode = on ? s.mode[idx(hal::finger_first_dof(finger))] : ControlMode::Off;
    }
  }
  out.device = hal::DeviceStatus{};
  out.device.faults = s.drive_faults;
  out.device.heartbeat = s.heartbeat;
  out.device.stamp = static_cast<std::uint64_t>(m);
  out.device.estop = estop_;
  out.present = true;
  s.state_cycle[slot(m)] = m;
}

void MockRobot::check_contact() noexcept {
  if (!has_world_ || config_.contact_check_every == 0) return;
  if (clock_.cycles() % config_.contact_check_every != 0) return;
  DofVector q(dof_count());
  true_positions(q.data(), dof_count());
  ++contact_checks_;
  Contact c;
  if (!world_.config_free(q, &c)) {
    if (contact_cycle_ < 0) {
      contact_cycle_ = clock_.cycles();
      contact_ = c;
    }
    drive_fault(Device::Arm, -1, Fault::Contact);
    drive_fault(Device::Hand, -1, Fault::Contact);
  }
}

void MockRobot::step() noexcept {
  if (!initialized_) return;
  apply_injections();
  const std::int64_t now = clock_.cycles();
  if (estop_ && estop_until_ >= 0 && now >= estop_until_) estop_ = false;
  step_device(Device::Arm);
  step_device(Device::Hand);
  clock_.advance();
  check_contact();
  measure_device(Device::Arm);
  measure_device(Device::Hand);
}

}  // namespace handplan::sim
