// The SIL mock's faults and rules: lifecycle enforcement on the drivers,
// rejected commands (NaN, infinity, limits), every injected fault kind
// reported with its own code and followed by a stop, the watchdog, short
// communication drops, recovery, and contact with the scene.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "handplan/geometry/kinematics.hpp"
#include "handplan/planner/rng.hpp"
#include "handplan/sim/mock_robot.hpp"
#include "sil_support.hpp"
#include "test_support.hpp"

using namespace handplan;
using hal::bit;
using hal::ControlMode;
using hal::Fault;
using hal::HalStatus;
using hal::LifecycleState;
using hal::Transition;
using sim::Device;
using sim::FaultKind;

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

namespace {

constexpr double kRampSpeed = 0.3;  // rad/s, every joint, in the + direction (room for > 0.5 s from the rest posture)

// Commands a ramp from `start` at kRampSpeed on every joint (with feed-forward) at clock cycle c.
HalStatus ramp_command(sim::MockRobot& m, hal::RobotCommand& cmd, const DofVector& start, std::int64_t c) {
  const double t = static_cast<double>(c) * m.config().period;
  DofVector q = start;
  DofVector qd = DofVector::Constant(start.size(), kRampSpeed);
  for (int i = 0; i < q.size(); ++i) q[i] += kRampSpeed * t;
  return test::command(m, cmd, q, &qd);
}

sim::MockDriver& driver(sim::MockRobot& m, Device d) {
  return d == Device::Arm ? static_cast<sim::MockDriver&>(m.arm()) : static_cast<sim::MockDriver&>(m.hand());
}

// Reads a device; returns its status and fills flags.
HalStatus read_device(sim::MockRobot& m, Device d, hal::DeviceStatus* dev, hal::FaultFlags* joint_flags = nullptr,
                      int joint = 0) {
  if (d == Device::Arm) {
    hal::ArmState s;
    const HalStatus st = m.arm().read(&s);
    *dev = s.device;
    if (joint_flags != nullptr) *joint_flags = s.joints[static_cast<std::size_t>(joint)].faults;
    return st;
  }
  hal::HandState s;
  const HalStatus st = m.hand().read(&s);
  *dev = s.device;
  if (joint_flags != nullptr) *joint_flags = s.joints[static_cast<std::size_t>(joint)].faults;
  return st;
}

double max_speed(const sim::MockRobot& m, Device d) {
  const int n = d == Device::Arm ? m.arm_joints() : kHandDofs;
  double v = 0.0;
  for (int j = 0; j < n; ++j) v = std::max(v, std::fabs(m.joint(d, j).velocity));
  return v;
}

// The slowest stop of a device's drives from kRampSpeed plus the servo's own
// lag: v / a_max, in cycles, plus a margin of two cycles.
int stop_bound_cycles(const sim::MockRobot& m, Device d) {
  const sim::DeviceConfig& dc = d == Device::Arm ? m.config().arm : m.config().hand;
  double worst = 0.0;
  for (int j = 0; j < dc.joint_count; ++j) {
    worst = std::max(worst, 1.5 * kRampSpeed / dc.joints[static_cast<std::size_t>(j)].limits.acceleration);
  }
  return static_cast<int>(std::ceil(worst / m.config().period)) + 2;
}

struct FaultRun {
  bool detected = false;
  std::int64_t detect_cycle = -1;     // clock cycle of the read that first reported it
  std::int64_t rest_cycle = -1;       // first cycle after detection with the device at rest
  hal::FaultFlags device_faults = 0;  // as that read reported them
  hal::FaultFlags joint_faults = 0;
  LifecycleState lifecycle = LifecycleState::Unconfigured;
  LifecycleState other_lifecycle = LifecycleState::Unconfigured;
  HalStatus write_status = HalStatus::Ok;  // CorruptCommand: what write() said
  bool estop_seen = false;
};

// Runs the ramp, injects `f` at its cycle, and watches the device until it
// reports the fault and comes to rest (or `max_cycles` pass).
FaultRun run_fault(sim::MockRobot& m, const DofVector& start, const sim::FaultInjection& f, int max_cycles = 600) {
  FaultRun r;
  REQUIRE(m.inject(f) == Status::Ok);
  hal::RobotCommand cmd;
  const Device d = f.device;
  const Device other = d == Device::Arm ? Device::Hand : Device::Arm;
  for (int k = 0; k < max_cycles; ++k) {
    const std::int64_t c = m.clock().cycles();
    hal::DeviceStatus dev;
    hal::FaultFlags jf = 0;
    const HalStatus st = read_device(m, d, &dev, &jf, f.joint);
    hal::DeviceStatus odev;
    (void)read_device(m, other, &odev);
    bool pressed = false;
    REQUIRE(m.read_estop(&pressed) == HalStatus::Ok);
    r.estop_seen = r.estop_seen || pressed;
    const bool latched = (dev.faults & hal::kLatchedFaults) != 0;
    const bool rejected = has(dev.faults, Fault::InvalidCommand);
    if (!r.detected && (latched || rejected)) {
      r.detected = true;
      r.detect_cycle = c;
      r.device_faults = dev.faults;
      r.joint_faults = jf;
      r.lifecycle = dev.lifecycle;
      r.other_lifecycle = odev.lifecycle;
      if (latched) CHECK(st == HalStatus::DriverFault);
    }
    const HalStatus w = ramp_command(m, cmd, start, c);
    if (f.kind == FaultKind::CorruptCommand && c >= f.at_cycle && r.write_status == HalStatus::Ok) r.write_status = w;
    m.step();
    if (r.detected && r.rest_cycle < 0 && max_speed(m, d) == 0.0) r.rest_cycle = m.clock().cycles();
    if (r.detected && (r.rest_cycle >= 0 || f.kind == FaultKind::CorruptCommand)) break;
  }
  return r;
}

sim::FaultInjection injection(FaultKind kind, Device d, int joint, std::int64_t at) {
  sim::FaultInjection f;
  f.kind = kind;
  f.device = d;
  f.joint = joint;
  f.at_cycle = at;
  switch (kind) {
    case FaultKind::CommLoss: f.duration = 60; break;
    case FaultKind::StuckJoint: f.duration = 0; break;
    case FaultKind::EncoderJump: f.magnitude = 0.05; break;
    case FaultKind::OverCurrent: f.magnitude = 50.0; f.duration = 3; break;
    case FaultKind::DriverReset: break;
    case FaultKind::EStop: f.duration = 0; break;
    case FaultKind::CorruptCommand: f.magnitude = std::numeric_limits<double>::quiet_NaN(); break;
  }
  return f;
}

// How many cycles after the injection the host may first see each kind.
int detection_bound(const sim::MockRobot& m, const sim::FaultInjection& f) {
  const sim::DeviceConfig& dc = f.device == Device::Arm ? m.config().arm : m.config().hand;
  const int lat = dc.state_latency + dc.command_latency;
  switch (f.kind) {
    case FaultKind::CommLoss: return dc.comm_timeout_cycles;
    case FaultKind::StuckJoint:  // the error grows at the ramp speed until it leaves the window
      return static_cast<int>(std::ceil(dc.stall_window / kRampSpeed / m.config().period)) + dc.stall_cycles + 2 + lat;
    case FaultKind::CorruptCommand: return 2;  // the next write after the injecting step, read a cycle later
    default: return 1 + dc.state_latency;
  }
}

}  // namespace

TEST_CASE("lifecycle rules on the mock drivers: reads need inactive/active, writes need active") {
  auto rig = test::make_rig();
  sim::MockRobot& m = *rig.mock;
  hal::ArmState as;
  hal::HandState hs;
  hal::RobotCommand cmd;
  REQUIRE(hal::set_robot_command(&cmd, m.arm_joints(), rig.start.data(), nullptr, m.dof_count(), ControlMode::Position));

  // Unconfigured: nothing works but Configure / Shutdown.
  CHECK(m.arm().read(&as) == HalStatus::WrongState);
  CHECK(m.hand().read(&hs) == HalStatus::WrongState);
  CHECK(m.arm().write(&cmd.arm) == HalStatus::WrongState);
  CHECK(m.arm().transition(Transition::Activate) == HalStatus::WrongState);
  CHECK(m.arm().transition(Transition::Recover) == HalStatus::WrongState);
  CHECK(m.arm().read(nullptr) == HalStatus::InvalidArgument);

  // Inactive: reads, no writes.
  REQUIRE(m.arm().transition(Transition::Configure) == HalStatus::Ok);
  REQUIRE(m.hand().transition(Transition::Configure) == HalStatus::Ok);
  CHECK(m.arm().read(&as) == HalStatus::Ok);
  CHECK(m.hand().read(&hs) == HalStatus::Ok);
  CHECK(as.device.lifecycle == LifecycleState::Inactive);
  CHECK(m.arm().write(&cmd.arm) == HalStatus::WrongState);
  CHECK(m.hand().write(&cmd.hand) == HalStatus::WrongState);
  CHECK(m.arm().transition(Transition::Configure) == HalStatus::WrongState);

  // Inactive drives hold: a step does not move anything.
  m.step();
  CHECK(test::true_q(m) == rig.start);

  // Active: writes.
  REQUIRE(m.arm().transition(Transition::Activate) == HalStatus::Ok);
  REQUIRE(m.hand().transition(Transition::Activate) == HalStatus::Ok);
  CHECK(m.arm().write(&cmd.arm) == HalStatus::Ok);
  CHECK(m.hand().write(&cmd.hand) == HalStatus::Ok);
  CHECK(m.arm().write(nullptr) == HalStatus::InvalidArgument);
  hal::ArmCommand wrong = cmd.arm;
  wrong.joint_count = m.arm_joints() + 1;
  CHECK(m.arm().write(&wrong) == HalStatus::InvalidArgument);

  // Deactivate: writes refused again; reads fine.
  REQUIRE(m.arm().transition(Transition::Deactivate) == HalStatus::Ok);
  CHECK(m.arm().write(&cmd.arm) == HalStatus::WrongState);
  CHECK(m.arm().read(&as) == HalStatus::Ok);
  REQUIRE(m.arm().transition(Transition::Cleanup) == HalStatus::Ok);
  CHECK(m.arm().read(&as) == HalStatus::WrongState);

  // Finalized: nothing.
  REQUIRE(m.hand().transition(Transition::Shutdown) == HalStatus::Ok);
  CHECK(m.hand().read(&hs) == HalStatus::WrongState);
  CHECK(m.hand().write(&cmd.hand) == HalStatus::WrongState);
  CHECK(m.hand().transition(Transition::Configure) == HalStatus::WrongState);

  // An uninitialized mock refuses everything without crashing.
  sim::MockRobot blank;
  CHECK(blank.arm().transition(Transition::Configure) == HalStatus::WrongState);
  CHECK(blank.arm().read(&as) == HalStatus::WrongState);
  CHECK(blank.hand().write(&cmd.hand) == HalStatus::WrongState);
  blank.step();
  CHECK(blank.clock().cycles() == 0);
}

TEST_CASE("init rejects inconsistent configurations") {
  const auto robot = test::load_test_robot();
  const DofVector q = test::rest_posture(*robot);
  sim::MockConfig good = test::quiet_config(*robot);
  auto m = std::make_unique<sim::MockRobot>();
  CHECK(m->init(good, robot.get(), nullptr, q.data(), robot->dof_count) == Status::Ok);
  CHECK(m->init(good, robot.get(), nullptr, q.data(), robot->dof_count - 1) == Status::InvalidArgument);
  CHECK(m->init(good, robot.get(), nullptr, nullptr, robot->dof_count) == Status::InvalidArgument);
  sim::MockConfig c = good;
  c.arm.command_latency = sim::kMaxLatencyCycles + 1;
  CHECK(m->init(c, robot.get(), nullptr, q.data(), robot->dof_count) == Status::InvalidArgument);
  c = good;
  c.hand.joints[3].inertia = 0.0;
  CHECK(m->init(c, robot.get(), nullptr, q.data(), robot->dof_count) == Status::InvalidArgument);
  c = good;
  c.arm.joints[0].limits.velocity = std::nan("");
  CHECK(m->init(c, robot.get(), nullptr, q.data(), robot->dof_count) == Status::InvalidArgument);
  c = good;
  c.hand.joint_count = 12;
  CHECK(m->init(c, robot.get(), nullptr, q.data(), robot->dof_count) == Status::InvalidArgument);
  c = good;
  c.period = 0.0;
  CHECK(m->init(c, robot.get(), nullptr, q.data(), robot->dof_count) == Status::InvalidArgument);
  DofVector out = q;
  out[0] = robot->dofs[0].upper + 0.1;
  CHECK(m->init(good, robot.get(), nullptr, out.data(), robot->dof_count) == Status::OutOfRange);
  CHECK(m->arm().transition(Transition::Configure) == HalStatus::WrongState);  // a failed init leaves it unusable
  RobotModel other = *robot;
  other.arm_dofs = 2;
  CHECK(m->init(good, &other, nullptr, q.data(), robot->dof_count) == Status::InvalidArgument);
  sim::MockConfig unused;
  CHECK(sim::default_mock_config(other, &unused) == Status::InvalidArgument);
}

TEST_CASE("NaN and infinite commands are rejected: the drive holds, stays active, and reports invalid_command") {
  const double bad[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                        -std::numeric_limits<double>::infinity()};
  for (double value : bad) {
    for (Device d : {Device::Arm, Device::Hand}) {
      CAPTURE(value);
      const std::string device = sim::device_name(d);
      CAPTURE(device);
      auto rig = test::make_rig();
      sim::MockRobot& m = *rig.mock;
      test::activate(m);
      hal::RobotCommand cmd;
      for (int k = 0; k < 20; ++k) {
        REQUIRE(ramp_command(m, cmd, rig.start, m.clock().cycles()) == HalStatus::Ok);
        m.step();
      }
      const int joint = 1;
      const int dof = (d == Device::Arm ? 0 : m.arm_joints()) + joint;
      REQUIRE(hal::set_robot_command(&cmd, m.arm_joints(), rig.start.data(), nullptr, m.dof_count(),
                                     ControlMode::Position));
      if (d == Device::Arm) {
        cmd.arm.joints[joint].position = value;
        CHECK(m.arm().write(&cmd.arm) == HalStatus::InvalidCommand);
        cmd.arm.joints[joint].position = rig.start[dof];
        cmd.arm.joints[joint].velocity = value;
        CHECK(m.arm().write(&cmd.arm) == HalStatus::InvalidCommand);
      } else {
        cmd.hand.joints[joint].position = value;
        CHECK(m.hand().write(&cmd.hand) == HalStatus::InvalidCommand);
      }
      const double before = m.joint(d, joint).position;
      // No valid command for fewer cycles than the watchdog allows: the drive holds.
      for (int k = 0; k < m.config().arm.watchdog_cycles / 2; ++k) m.step();
      const double after = m.joint(d, joint).position;
      CHECK(std::isfinite(after));
      CHECK(std::fabs(after - before) < 0.01);
      CHECK(max_speed(m, d) < kRampSpeed);
      hal::DeviceStatus dev;
      hal::FaultFlags jf = 0;
      CHECK(read_device(m, d, &dev, &jf, joint) == HalStatus::Ok);
      CHECK(has(jf, Fault::InvalidCommand));
      CHECK(has(dev.faults, Fault::InvalidCommand));
      CHECK((dev.faults & hal::kLatchedFaults) == 0);
      CHECK(dev.lifecycle == LifecycleState::Active);
      // The next valid command is accepted and clears the bit.
      CHECK(test::command(m, cmd, rig.start) == HalStatus::Ok);
      m.step();
      CHECK(read_device(m, d, &dev, &jf, joint) == HalStatus::Ok);
      CHECK(dev.faults == 0);
    }
  }
}

TEST_CASE("commands beyond the joint limits are rejected with out_of_limits") {
  auto rig = test::make_rig();
  sim::MockRobot& m = *rig.mock;
  test::activate(m);
  hal::RobotCommand cmd;
  DofVector q = rig.start;
  q[0] = rig.robot->dofs[0].upper + 0.01;
  CHECK(test::command(m, cmd, q) == HalStatus::OutOfLimits);
  hal::DeviceStatus dev;
  hal::FaultFlags jf = 0;
  m.step();
  CHECK(read_device(m, Device::Arm, &dev, &jf, 0) == HalStatus::Ok);
  CHECK(has(jf, Fault::PositionLimit));
  CHECK(m.joint(Device::Arm, 0).position == rig.start[0]);
  DofVector qd = DofVector::Zero(q.size());
  qd[m.arm_joints() + 2] = 100.0;  // beyond any drive's velocity
  CHECK(test::command(m, cmd, rig.start, &qd) == HalStatus::OutOfLimits);
}

TEST_CASE("every fault kind is reported with its own code, on its device, and the device stops") {
  std::set<hal::FaultFlags> codes;
  for (int k = 0; k < sim::kFaultKindCount; ++k) {
    const FaultKind kind = static_cast<FaultKind>(k);
    for (Device d : {Device::Arm, Device::Hand}) {
      if (kind == FaultKind::EStop && d == Device::Hand) continue;  // one e-stop for everything
      const std::string kind_name = sim::fault_kind_name(kind);
      CAPTURE(kind_name);
      const std::string device = sim::device_name(d);
      CAPTURE(device);
      auto rig = test::make_rig();
      sim::MockRobot& m = *rig.mock;
      test::activate(m);
      const sim::FaultInjection f = injection(kind, d, 1, 100);
      const FaultRun r = run_fault(m, rig.start, f);
      REQUIRE(r.detected);
      const hal::FaultFlags expected = bit(sim::reported_fault(kind));
      codes.insert(expected);
      CHECK(hal::first_fault(r.device_faults) == expected);
      const std::int64_t latency = r.detect_cycle - f.at_cycle;
      CHECK(latency >= 0);
      CHECK(latency <= detection_bound(m, f));
      MESSAGE(kind_name << " on the " << device << ": reported " << latency << " cycles after injection as "
                        << std::string(hal::first_fault_name(r.device_faults)) << "; at rest "
                        << (kind == FaultKind::CorruptCommand ? std::string("(holds, stays active)")
                                                              : std::to_string(r.rest_cycle - r.detect_cycle) +
                                                                    " cycles later"));
      if (kind == FaultKind::CorruptCommand) {
        CHECK(r.write_status == HalStatus::InvalidCommand);
        CHECK(has(r.joint_faults, Fault::InvalidCommand));
        CHECK(r.lifecycle == LifecycleState::Active);
        continue;
      }
      CHECK(r.lifecycle == LifecycleState::Fault);
      if (kind != FaultKind::CommLoss) {
        // Exactly that cause; joint faults on the joint that had it.
        CHECK((r.device_faults & hal::kLatchedFaults) == expected);
      }
      if (kind == FaultKind::StuckJoint || kind == FaultKind::EncoderJump || kind == FaultKind::OverCurrent) {
        CHECK(r.joint_faults == expected);
      }
      if (kind == FaultKind::EStop) {
        CHECK(r.estop_seen);
        CHECK(r.other_lifecycle == LifecycleState::Fault);
      } else {
        CHECK(r.other_lifecycle == LifecycleState::Active);  // the other device carries on
      }
      // A stop: the faulted device brakes to standstill within v / a_max (a
      // comm loss: after the drive's own watchdog).
      REQUIRE(r.rest_cycle >= 0);
      int bound = stop_bound_cycles(m, d);
      if (kind == FaultKind::CommLoss) bound += (d == Device::Arm ? m.config().arm : m.config().hand).watchdog_cycles;
      CHECK(r.rest_cycle - r.detect_cycle <= bound);
      CHECK(m.contact_cycle() < 0);
    }
  }
  CHECK(static_cast<int>(codes.size()) == sim::kFaultKindCount);
}

TEST_CASE("fault sweep: random kinds, devices, joints, times and latencies are reported with their codes") {
  Rng rng(test::sweep_seed(21));
  const int runs = test::sweep_count(20);
  for (int run = 0; run < runs; ++run) {
    const FaultKind kind = static_cast<FaultKind>(rng.below(sim::kFaultKindCount));
    const Device d = rng.below(2) == 0 ? Device::Arm : Device::Hand;
    const int latency = static_cast<int>(rng.below(4));
    auto rig = test::make_rig([&](sim::MockConfig& c) {
      c.arm.command_latency = c.hand.command_latency = latency;
      c.arm.state_latency = c.hand.state_latency = latency;
      c.noise = true;
      c.noise_seed = rng.next_u64();
    });
    sim::MockRobot& m = *rig.mock;
    test::activate(m);
    const int joints = d == Device::Arm ? m.arm_joints() : kHandDofs;
    const sim::FaultInjection f =
        injection(kind, d, static_cast<int>(rng.below(static_cast<std::uint32_t>(joints))), 30 + rng.below(150));
    CAPTURE(run);
    const std::string kind_name = sim::fault_kind_name(kind);
      CAPTURE(kind_name);
    const std::string device = sim::device_name(d);
      CAPTURE(device);
    CAPTURE(f.joint);
    CAPTURE(latency);
    const FaultRun r = run_fault(m, rig.start, f);
    REQUIRE(r.detected);
    CHECK(hal::first_fault(r.device_faults) == bit(sim::reported_fault(kind)));
    CHECK(r.detect_cycle - f.at_cycle <= detection_bound(m, f));
    if (kind != FaultKind::CorruptCommand) {
      CHECK(r.lifecycle == LifecycleState::Fault);
      CHECK(r.rest_cycle >= 0);
    }
  }
}

TEST_CASE("watchdog: a controller that stops writing, or repeats its heartbeat, stops the drive") {
  for (int latency : {0, 3}) {
    for (bool repeat : {false, true}) {
      CAPTURE(latency);
      CAPTURE(repeat);
      auto rig = test::make_rig([&](sim::MockConfig& c) { c.arm.command_latency = c.hand.command_latency = latency; });
      sim::MockRobot& m = *rig.mock;
      test::activate(m);
      hal::RobotCommand cmd;
      for (int k = 0; k < 50; ++k) {
        REQUIRE(ramp_command(m, cmd, rig.start, m.clock().cycles()) == HalStatus::Ok);
        m.step();
      }
      const std::int64_t last = m.clock().cycles() - 1;  // the last write's cycle
      const int timeout = m.config().arm.watchdog_cycles;
      std::int64_t tripped = -1;
      for (int k = 0; k < 100 && tripped < 0; ++k) {
        if (repeat) {
          // Same frame again: the heartbeat does not change.
          REQUIRE(m.arm().write(&cmd.arm) == HalStatus::Ok);
          REQUIRE(m.hand().write(&cmd.hand) == HalStatus::Ok);
        }
        m.step();
        if (has(m.drive_faults(Device::Arm), Fault::Watchdog)) tripped = m.clock().cycles();
      }
      REQUIRE(tripped >= 0);
      // The last fresh heartbeat reaches the drive at step last + latency;
      // `timeout` steps without a new one later it stops.
      CHECK(tripped == last + latency + timeout + 1);
      CHECK(has(m.drive_faults(Device::Hand), Fault::Watchdog));
      hal::DeviceStatus dev;
      CHECK(read_device(m, Device::Arm, &dev) == HalStatus::DriverFault);
      CHECK(hal::first_fault(dev.faults) == bit(Fault::Watchdog));
    }
  }
}

TEST_CASE("a communication drop shorter than the timeout: no_reply, then ok, no fault") {
  auto rig = test::make_rig();
  sim::MockRobot& m = *rig.mock;
  test::activate(m);
  const int timeout = m.config().arm.comm_timeout_cycles;
  sim::FaultInjection f;
  f.kind = FaultKind::CommLoss;
  f.at_cycle = 20;
  f.duration = timeout - 1;
  REQUIRE(m.inject(f) == Status::Ok);
  hal::RobotCommand cmd;
  int no_reply = 0;
  hal::ArmState last_good;
  for (int k = 0; k < 60; ++k) {
    hal::ArmState as;
    const HalStatus st = m.arm().read(&as);
    const std::int64_t c = m.clock().cycles();
    const bool lost = c > f.at_cycle && c <= f.at_cycle + f.duration;
    if (lost) {
      CHECK(st == HalStatus::NoReply);
      CHECK(as.device.stamp == last_good.device.stamp);  // the last good values
      ++no_reply;
    } else {
      CHECK(st == HalStatus::Ok);
      last_good = as;
    }
    const HalStatus w = ramp_command(m, cmd, rig.start, c);
    CHECK(w == (lost ? HalStatus::NoReply : HalStatus::Ok));
    m.step();
  }
  CHECK(no_reply == timeout - 1);
  CHECK(m.arm().lifecycle() == LifecycleState::Active);
  CHECK(m.drive_faults(Device::Arm) == 0);
}

TEST_CASE("recovery: recover, configure, activate, the e-stop blocks configure while pressed") {
  for (int k = 0; k < sim::kFaultKindCount; ++k) {
    const FaultKind kind = static_cast<FaultKind>(k);
    if (kind == FaultKind::CorruptCommand) continue;  // no latched fault to recover from
    const std::string kind_name = sim::fault_kind_name(kind);
      CAPTURE(kind_name);
    auto rig = test::make_rig();
    sim::MockRobot& m = *rig.mock;
    test::activate(m);
    const FaultRun r = run_fault(m, rig.start, injection(kind, Device::Hand, 2, 20));
    REQUIRE(r.detected);
    sim::MockDriver& drv = driver(m, Device::Hand);
    REQUIRE(drv.lifecycle() == LifecycleState::Fault);
    if (kind == FaultKind::DriverReset) {
      hal::HandState hs;
      (void)m.hand().read(&hs);
      CHECK(hs.device.heartbeat < static_cast<std::uint32_t>(m.clock().cycles() - 20 + 1));  // restarted
    }
    CHECK(drv.transition(Transition::Activate) == HalStatus::WrongState);
    REQUIRE(drv.transition(Transition::Recover) == HalStatus::Ok);
    hal::DeviceStatus dev;
    CHECK(read_device(m, Device::Hand, &dev) == HalStatus::WrongState);
    if (kind == FaultKind::EStop) {
      CHECK(drv.transition(Transition::Configure) == HalStatus::EStop);
      m.clear_injections();
    }
    if (kind == FaultKind::CommLoss || kind == FaultKind::StuckJoint) m.clear_injections();
    REQUIRE(drv.transition(Transition::Configure) == HalStatus::Ok);
    REQUIRE(drv.transition(Transition::Activate) == HalStatus::Ok);
    if (kind == FaultKind::EStop) {  // the arm went down too
      REQUIRE(m.arm().transition(Transition::Recover) == HalStatus::Ok);
      REQUIRE(m.arm().transition(Transition::Configure) == HalStatus::Ok);
      REQUIRE(m.arm().transition(Transition::Activate) == HalStatus::Ok);
    }
    // It moves again, without a fault.
    const DofVector here = test::true_q(m);
    DofVector target = here;
    target[m.arm_joints() + 2] += 0.05;
    hal::RobotCommand cmd;
    for (int c = 0; c < 300; ++c) {
      CHECK(test::command(m, cmd, target) == HalStatus::Ok);
      m.step();
    }
    CHECK(read_device(m, Device::Hand, &dev) == HalStatus::Ok);
    CHECK(dev.faults == 0);
    CHECK(std::fabs(m.joint(Device::Hand, 2).position - target[m.arm_joints() + 2]) < 1e-4);
  }
}

TEST_CASE("e-stop: the input reads pressed, the robot read says estop, every drive stops") {
  auto rig = test::make_rig();
  sim::MockRobot& m = *rig.mock;
  hal::RobotHal hal = m.robot_hal();
  REQUIRE(hal::robot_transition(hal, Transition::Configure) == HalStatus::Ok);
  REQUIRE(hal::robot_transition(hal, Transition::Activate) == HalStatus::Ok);
  sim::FaultInjection f;
  f.kind = FaultKind::EStop;
  f.at_cycle = 10;
  f.duration = 40;
  REQUIRE(m.inject(f) == Status::Ok);
  hal::RobotState st;
  hal::RobotCommand cmd;
  HalStatus seen = HalStatus::Ok;
  for (int k = 0; k < 100; ++k) {
    const HalStatus s = hal::robot_read(hal, &st);
    if (st.estop) seen = s;
    ramp_command(m, cmd, rig.start, m.clock().cycles());
    m.step();
  }
  CHECK(seen == HalStatus::EStop);
  CHECK_FALSE(m.estop_pressed());  // released after 40 cycles
  CHECK(has(m.drive_faults(Device::Arm), Fault::EStop));
  CHECK(has(m.drive_faults(Device::Hand), Fault::EStop));
  CHECK(max_speed(m, Device::Arm) == 0.0);
  CHECK(max_speed(m, Device::Hand) == 0.0);
  CHECK(hal::robot_read(hal, &st) == HalStatus::DriverFault);
  CHECK(hal::first_fault(hal::robot_faults(st)) == bit(Fault::EStop));
}

TEST_CASE("contact: driving the arm into an obstacle is detected through the collision world") {
  const auto robot = test::load_test_robot();
  // An obstacle where the arm's capsule will be at `goal`, clear of it at the start.
  DofVector start = test::rest_posture(*robot);
  DofVector goal = start;
  goal[0] = deg_to_rad(20.0);
  goal[1] = deg_to_rad(55.0);
  FramePoses poses;
  forward_kinematics(*robot, goal, poses);
  const int palm = find_frame(*robot, "palm");
  REQUIRE(palm >= 0);
  Scene scene;
  scene.count = 1;
  scene.obstacles[0].name.assign("ball");
  scene.obstacles[0].shape.type = ShapeType::Sphere;
  scene.obstacles[0].shape.radius = 0.03;
  scene.obstacles[0].shape.local.t = poses.world[static_cast<std::size_t>(palm)].apply(Vec3(0.125, 0.0, 0.0));
  for (bool into : {false, true}) {
    CAPTURE(into);
    auto rig = test::make_rig([](sim::MockConfig& c) { c.contact_check_every = 1; }, &scene);
    sim::MockRobot& m = *rig.mock;
    test::activate(m);
    hal::RobotCommand cmd;
    const DofVector target = into ? goal : start;
    for (int k = 0; k < 1500; ++k) {
      const double s = std::min(1.0, k / 1000.0);
      const DofVector q = (1.0 - s) * start + s * target;
      (void)test::command(m, cmd, q);
      m.step();
    }
    if (!into) {
      CHECK(m.contact_cycle() < 0);
      CHECK(m.drive_faults(Device::Arm) == 0);
      continue;
    }
    REQUIRE(m.contact_cycle() > 0);
    CHECK(m.contact().kind == ContactKind::Scene);
    CHECK(m.contact().b == 0);
    CHECK(std::string(robot->shapes[static_cast<std::size_t>(m.contact().a)].name.c_str()) == "arm");
    CHECK(has(m.drive_faults(Device::Arm), Fault::Contact));
    CHECK(has(m.drive_faults(Device::Hand), Fault::Contact));
    hal::DeviceStatus dev;
    CHECK(read_device(m, Device::Arm, &dev) == HalStatus::DriverFault);
    CHECK(hal::first_fault(dev.faults & hal::kLatchedFaults) == bit(Fault::Contact));
    CHECK(max_speed(m, Device::Arm) == 0.0);
  }
}

TEST_CASE("injection bookkeeping: bad joints and a full schedule are refused") {
  auto rig = test::make_rig();
  sim::MockRobot& m = *rig.mock;
  sim::FaultInjection f;
  f.kind = FaultKind::StuckJoint;
  f.device = Device::Arm;
  f.joint = m.arm_joints();
  CHECK(m.inject(f) == Status::InvalidArgument);
  f.joint = 0;
  f.duration = -1;
  CHECK(m.inject(f) == Status::InvalidArgument);
  f.duration = 1;
  f.at_cycle = 1000000;
  for (int i = 0; i < sim::kMaxInjections; ++i) REQUIRE(m.inject(f) == Status::Ok);
  CHECK(m.inject(f) == Status::CapacityExhausted);
  m.clear_injections();
  CHECK(m.inject(f) == Status::Ok);
  std::set<std::string> names;
  for (int k = 0; k < sim::kFaultKindCount; ++k) CHECK(names.insert(sim::fault_kind_name(static_cast<FaultKind>(k))).second);
}
