// The SIL mock of the robot behind the hal/ interfaces: the arm's joints and
// the SAH hand as simulated drives (servo.hpp) on a simulated bus with
// latency, seeded sensor noise, fault injection, and contact detection with
// the scene through the collision world. Heap-free: every buffer is a fixed
// member; init() copies the robot model and the scene it is given.
//
// One control cycle, as the SIL tests and the controller run it:
//   hal read()  -> the state measured `state_latency` steps ago
//   hal write() -> queued; the drive receives it `command_latency` steps later
//   mock.step() -> one period of physics, fault checks, contact check; the clock advances
#pragma once

#include <array>
#include <cstdint>

#include "handplan/config/status.hpp"
#include "handplan/geometry/collision_world.hpp"
#include "handplan/hal/devices.hpp"
#include "handplan/hal/driver.hpp"
#include "handplan/hal/robot_hal.hpp"
#include "handplan/hal/watchdog.hpp"
#include "handplan/sim/noise.hpp"
#include "handplan/sim/servo.hpp"
#include "handplan/sim/sim_clock.hpp"

namespace handplan::sim {

inline constexpr int kMaxLatencyCycles = 31;   // per direction
inline constexpr int kMaxInjections = 32;      // scheduled fault injections

enum class Device : std::uint8_t { Arm = 0, Hand = 1 };
const char* device_name(Device d) noexcept;

enum class FaultKind : std::uint8_t {
  CommLoss,        // the device's bus drops every frame both ways for `duration` cycles
  StuckJoint,      // `joint` blocks mechanically for `duration` cycles (0 = until cleared)
  EncoderJump,     // `joint`'s encoder reading jumps by `magnitude` rad, and stays off
  OverCurrent,     // `joint`'s motor current reads `magnitude` A for `duration` cycles
  DriverReset,     // the device restarts: drives off, configuration lost, heartbeat from 0
  EStop,           // the e-stop input is pressed for `duration` cycles (0 = until released)
  CorruptCommand,  // the next command's `joint` position arrives as `magnitude` (NaN, +-inf)
};
inline constexpr int kFaultKindCount = 7;
const char* fault_kind_name(FaultKind k) noexcept;
// The fault bit each kind is reported with.
hal::Fault reported_fault(FaultKind k) noexcept;

// An injection with at_cycle = c is applied by the step() that starts at
// clock cycle c (after that cycle's read and write): the host sees its
// effects from the read of cycle c + 1 on; CorruptCommand hits the first
// write after that step.
struct FaultInjection {
  FaultKind kind = FaultKind::CommLoss;
  Device device = Device::Arm;   // ignored for EStop (it stops everything)
  int joint = 0;                 // for the joint faults and CorruptCommand
  std::int64_t at_cycle = 0;     // applied by the step() that starts at this clock cycle (or later)
  std::int64_t duration = 1;     // cycles (see FaultKind)
  double magnitude = 0.0;        // see FaultKind
};

struct DeviceConfig {
  int joint_count = 0;
  std::array<ServoParams, hal::kMaxDeviceJoints> joints{};
  int command_latency = 0;       // steps between write() and the drive acting on it
  int state_latency = 0;         // steps between a measurement and read() returning it
  int watchdog_cycles = 20;      // the drive stops when the command heartbeat stalls this long
                                 // (armed by the first command that arrives after activation)
  int comm_timeout_cycles = 10;  // the host faults (CommLost) after this many cycles without a reply
  int stall_cycles = 20;         // stall: error > stall_window and |v| < stall_velocity this long
  double stall_window = 0.02;    // rad
  double stall_velocity = 0.01;  // rad/s
  double encoder_jump_factor = 2.0;  // a reading may change by at most factor * v_max * period
};

struct MockConfig {
  double period = 1e-3;          // s, the control period (one step)
  int substeps = 4;              // integration sub-steps per period
  DeviceConfig arm;
  DeviceConfig hand;
  std::uint64_t noise_seed = 1;
  bool noise = true;             // false: every noise sigma counts as 0
  int contact_check_every = 1;   // steps between collision checks (1 = every step; 0 = never)
};

// Drives for the robot's DOF: the arm joints and the 13 hand DOF with the
// robot's ranges as hard stops and command limits, and the values
// docs/HARDWARE.md lists (inertia, gains, velocity/acceleration/effort limits,
// noise). InvalidArgument if the robot's DOF do not fit (arm > kMaxArmJoints,
// not 13 hand DOF).
Status default_mock_config(const RobotModel& robot, MockConfig* out) noexcept;

class MockRobot;

// The host side of one device: the HAL driver the controller talks to.
class MockDriver {
 public:
  hal::HalStatus transition(hal::Transition t) noexcept;
  hal::LifecycleState lifecycle() const noexcept { return lifecycle_.state(); }
  hal::HalStatus info(hal::DeviceInfo* out) const noexcept;

 protected:
  friend class MockRobot;
  struct Setpoint {
    std::array<hal::JointCommand, hal::kMaxDeviceJoints> joints{};
    std::array<bool, hal::kFingerCount> fingers{};
    std::uint32_t heartbeat = 0;
    bool present = false;
  };
  struct Measurement {
    std::array<hal::JointState, hal::kMaxDeviceJoints> joints{};
    std::array<hal::FingerState, hal::kFingerCount> fingers{};
    hal::DeviceStatus device;
    bool present = false;
  };

  hal::HalStatus read_measurement(Measurement* out) noexcept;
  hal::HalStatus submit(const Setpoint& sp, const hal::FaultFlags* joint_flags, hal::HalStatus validation) noexcept;
  hal::HalStatus check_writable() const noexcept;
  void apply_corruption(Setpoint& sp) noexcept;

  MockRobot* robot_ = nullptr;
  Device device_ = Device::Arm;
  const DeviceConfig* config_ = nullptr;
  hal::Lifecycle lifecycle_;
  Measurement last_;                         // what read() returns without a fresh reply
  std::int64_t last_reply_cycle_ = 0;
  std::int64_t configured_cycle_ = 0;        // measurements before it carry stale faults
  std::array<hal::FaultFlags, hal::kMaxDeviceJoints> command_flags_{};  // rejected-command bits
  hal::FaultFlags host_faults_ = 0;          // CommLost
};

class MockArmDriver : public MockDriver {
 public:
  hal::HalStatus read(hal::ArmState* out) noexcept;
  hal::HalStatus write(const hal::ArmCommand* cmd) noexcept;
};

class MockHandDriver : public MockDriver {
 public:
  hal::HalStatus read(hal::HandState* out) noexcept;
  hal::HalStatus write(const hal::HandCommand* cmd) noexcept;
};

class MockRobot {
 public:
  MockRobot() = default;
  MockRobot(const MockRobot&) = delete;
  MockRobot& operator=(const MockRobot&) = delete;

  // Binds the configuration; `robot` and `scene` (either may be null: no
  // contact detection) are copied, the robot with scene_padding 0 (contact
  // means the real surfaces touch). `initial` (arm joints then 13 hand DOF,
  // rad) places every joint at rest. InvalidArgument for inconsistent sizes,
  // a latency beyond kMaxLatencyCycles, non-positive inertia or limits; the
  // collision world's status if it fails.
  Status init(const MockConfig& config, const RobotModel* robot, const Scene* scene, const double* initial,
              int initial_count) noexcept;
  // Replace the scene (same robot); InvalidArgument without a robot.
  Status set_scene(const Scene& scene) noexcept;

  MockArmDriver& arm() noexcept { return arm_driver_; }
  MockHandDriver& hand() noexcept { return hand_driver_; }
  // The e-stop input.
  hal::HalStatus read_estop(bool* pressed) const noexcept;
  // The robot HAL bound to this mock (the tables point into it).
  hal::RobotHal robot_hal() noexcept;

  // One control period.
  void step() noexcept;

  // ---- fault injection ------------------------------------------------------------
  // Schedules an injection (CapacityExhausted when kMaxInjections are pending;
  // InvalidArgument for a bad joint or a negative duration).
  Status inject(const FaultInjection& f) noexcept;
  // Ends every active and pending injection (a stuck joint moves again, the
  // e-stop is released, the bus works); latched faults stay until Recover.
  void clear_injections() noexcept;

  // ---- ground truth, for tests ----------------------------------------------------
  const SimClock& clock() const noexcept { return clock_; }
  const MockConfig& config() const noexcept { return config_; }
  int arm_joints() const noexcept { return config_.arm.joint_count; }
  int dof_count() const noexcept { return config_.arm.joint_count + kHandDofs; }
  const ServoState& joint(Device d, int j) const noexcept { return dev(d).servo[static_cast<std::size_t>(j)]; }
  // True positions in configuration order (arm, then 13 hand DOF); false if n != dof_count().
  bool true_positions(double* q, int n) const noexcept;
  // Latched drive-side faults of a device (what its next measurement reports).
  hal::FaultFlags drive_faults(Device d) const noexcept { return dev(d).drive_faults; }
  bool estop_pressed() const noexcept { return estop_; }
  // Contact: the first step whose executed state was in collision (-1: none yet).
  std::int64_t contact_cycle() const noexcept { return contact_cycle_; }
  const Contact& contact() const noexcept { return contact_; }
  std::int64_t contact_checks() const noexcept { return contact_checks_; }

 private:
  friend class MockDriver;
  friend class MockArmDriver;
  friend class MockHandDriver;

  // The drive side of one device.
  struct DriveState {
    std::array<ServoState, hal::kMaxDeviceJoints> servo{};
    std::array<double, hal::kMaxDeviceJoints> setpoint{};      // accepted setpoint
    std::array<double, hal::kMaxDeviceJoints> feed_forward{};
    std::array<hal::ControlMode, hal::kMaxDeviceJoints> mode{};
    std::array<bool, hal::kFingerCount> finger_enabled{};
    std::array<double, hal::kMaxDeviceJoints> encoder_offset{};
    std::array<double, hal::kMaxDeviceJoints> last_sensed{};
    std::array<int, hal::kMaxDeviceJoints> stall_count{};
    std::array<std::int64_t, hal::kMaxDeviceJoints> stuck_until{};     // -1 = forever
    std::array<std::int64_t, hal::kMaxDeviceJoints> current_until{};
    std::array<double, hal::kMaxDeviceJoints> current_spike{};
    std::array<double, hal::kMaxDeviceJoints> current{};             // motor current, last step
    std::array<hal::FaultFlags, hal::kMaxDeviceJoints> joint_faults{};  // latched, per joint
    hal::FaultFlags drive_faults = 0;      // latched, device-wide OR of all causes
    bool enabled = false;                  // servo on (host activated it, no latched fault)
    std::uint32_t heartbeat = 0;
    hal::HeartbeatMonitor command_heartbeat;
    bool watching = false;                 // watchdog armed: a command arrived since activation
    NoiseSource noise;
    // The bus: slot[c % (L+1)] holds what was sent at cycle c.
    std::array<MockDriver::Setpoint, kMaxLatencyCycles + 1> commands{};
    std::array<MockDriver::Measurement, kMaxLatencyCycles + 1> states{};
    std::array<std::int64_t, kMaxLatencyCycles + 1> command_cycle{};
    std::array<std::int64_t, kMaxLatencyCycles + 1> state_cycle{};
    std::int64_t comm_lost_from = 0;      // the bus to this device drops frames in [from, until)
    std::int64_t comm_lost_until = 0;
    bool corrupt_pending = false;
    int corrupt_joint = 0;
    double corrupt_value = 0.0;
  };

  DriveState& dev(Device d) noexcept { return d == Device::Arm ? arm_ : hand_; }
  const DriveState& dev(Device d) const noexcept { return d == Device::Arm ? arm_ : hand_; }
  const DeviceConfig& dev_config(Device d) const noexcept { return d == Device::Arm ? config_.arm : config_.hand; }
  bool comm_lost(Device d) const noexcept {
    const DriveState& s = dev(d);
    return clock_.cycles() >= s.comm_lost_from && clock_.cycles() < s.comm_lost_until;
  }

  void apply_injections() noexcept;
  void step_device(Device d) noexcept;
  void measure_device(Device d) noexcept;
  void drive_fault(Device d, int joint, hal::Fault f) noexcept;
  void enable_drive(Device d) noexcept;
  void disable_drive(Device d) noexcept;
  void reset_drive_faults(Device d) noexcept;
  void check_contact() noexcept;

  MockConfig config_;
  bool initialized_ = false;
  SimClock clock_{1'000'000};
  DriveState arm_;
  DriveState hand_;
  MockArmDriver arm_driver_;
  MockHandDriver hand_driver_;
  bool estop_ = false;
  std::int64_t estop_until_ = 0;      // -1 = until cleared
  std::array<FaultInjection, kMaxInjections> pending_{};
  int pending_count_ = 0;
  // Contact detection on a copy of the robot (padding 0) and the scene.
  bool has_world_ = false;
  RobotModel robot_;
  Scene scene_;
  CollisionWorld world_;
  Contact contact_;
  std::int64_t contact_cycle_ = -1;
  std::int64_t contact_checks_ = 0;
};

}  // namespace handplan::sim
