// The HAL's plain parts: lifecycle rules, the SAH structure, command
// validation, the heartbeat monitor, status and fault names, the robot bundle.
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <set>
#include <string>

#include "handplan/hal/devices.hpp"
#include "handplan/hal/driver.hpp"
#include "handplan/hal/faults.hpp"
#include "handplan/hal/lifecycle.hpp"
#include "handplan/hal/robot_hal.hpp"
#include "handplan/hal/sah_hand.hpp"
#include "handplan/hal/watchdog.hpp"
#include "sil_support.hpp"

using namespace handplan;
using namespace handplan::hal;

namespace {

constexpr LifecycleState kStates[] = {LifecycleState::Unconfigured, LifecycleState::Inactive, LifecycleState::Active,
                                      LifecycleState::Fault, LifecycleState::Finalized};
constexpr Transition kTransitions[] = {Transition::Configure, Transition::Deactivate, Transition::Activate,
                                       Transition::Cleanup,   Transition::Shutdown,   Transition::Recover};

// The lifecycle as ros2_control's hardware interfaces describe it (the
// specification, written independently of next_state's switch).
bool allowed(LifecycleState from, Transition t, LifecycleState* to) {
  using S = LifecycleState;
  struct Edge {
    S from;
    Transition t;
    S to;
  };
  static const Edge edges[] = {
      {S::Unconfigured, Transition::Configure, S::Inactive}, {S::Inactive, Transition::Activate, S::Active},
      {S::Active, Transition::Deactivate, S::Inactive},      {S::Inactive, Transition::Cleanup, S::Unconfigured},
      {S::Fault, Transition::Recover, S::Unconfigured},      {S::Unconfigured, Transition::Shutdown, S::Finalized},
      {S::Inactive, Transition::Shutdown, S::Finalized},     {S::Active, Transition::Shutdown, S::Finalized},
      {S::Fault, Transition::Shutdown, S::Finalized},
  };
  for (const Edge& e : edges) {
    if (e.from == from && e.t == t) {
      *to = e.to;
      return true;
    }
  }
  return false;
}

}  // namespace

TEST_CASE("lifecycle: every transition from every state follows the ros2_control-style table") {
  int ok_count = 0;
  for (LifecycleState s : kStates) {
    for (Transition t : kTransitions) {
      CAPTURE(lifecycle_state_name(s));
      CAPTURE(transition_name(t));
      LifecycleState expected = s;
      const bool may = allowed(s, t, &expected);
      LifecycleState to = LifecycleState::Fault;
      if (s == LifecycleState::Fault) to = LifecycleState::Active;  // a value it must not keep
      const LifecycleState before = to;
      const HalStatus st = next_state(s, t, &to);
      if (may) {
        CHECK(st == HalStatus::Ok);
        CHECK(to == expected);
        ++ok_count;
      } else {
        CHECK(st == HalStatus::WrongState);
        CHECK(to == before);
      }
    }
  }
  CHECK(ok_count == 9);
  LifecycleState out;
  CHECK(next_state(LifecycleState::Inactive, static_cast<Transition>(99), &out) == HalStatus::InvalidArgument);
  CHECK(next_state(LifecycleState::Inactive, Transition::Activate, nullptr) == HalStatus::InvalidArgument);
}

TEST_CASE("lifecycle: reads when inactive or active, writes only when active, faults reported, finalized is final") {
  for (LifecycleState s : kStates) {
    CHECK(can_read(s) == (s == LifecycleState::Inactive || s == LifecycleState::Active));
    CHECK(can_write(s) == (s == LifecycleState::Active));
    CHECK(reports_state(s) == (can_read(s) || s == LifecycleState::Fault));
  }
  Lifecycle lc;
  CHECK(lc.state() == LifecycleState::Unconfigured);
  CHECK(lc.request(Transition::Activate) == HalStatus::WrongState);
  CHECK(lc.request(Transition::Configure) == HalStatus::Ok);
  CHECK(lc.request(Transition::Activate) == HalStatus::Ok);
  lc.enter_fault();
  CHECK(lc.state() == LifecycleState::Fault);
  CHECK(lc.request(Transition::Activate) == HalStatus::WrongState);
  CHECK(lc.request(Transition::Recover) == HalStatus::Ok);
  CHECK(lc.state() == LifecycleState::Unconfigured);
  CHECK(lc.request(Transition::Shutdown) == HalStatus::Ok);
  lc.enter_fault();
  CHECK(lc.state() == LifecycleState::Finalized);
  for (Transition t : kTransitions) CHECK(lc.request(t) == HalStatus::WrongState);
}

TEST_CASE("SAH structure: thumb with an extra base joint plus three fingers, 13 DOF, 17 joints, distal follows medial") {
  int dofs = 0;
  int joints = 0;
  for (int f = 0; f < kFingerCount; ++f) {
    const Finger finger = static_cast<Finger>(f);
    CHECK(finger_first_dof(finger) == dofs);
    CHECK(finger_first_joint(finger) == joints);
    for (int k = 0; k < finger_dof_count(finger); ++k) CHECK(dof_finger(dofs + k) == finger);
    dofs += finger_dof_count(finger);
    joints += finger_joint_count(finger);
  }
  CHECK(finger_dof_count(Finger::Thumb) == finger_dof_count(Finger::Index) + 1);
  CHECK(dofs == kHandDofs);
  CHECK(joints == kHandJoints);

  std::set<int> driven;
  int distal = 0;
  for (int j = 0; j < kHandJoints; ++j) {
    const int d = joint_dof(j);
    REQUIRE(d >= 0);
    REQUIRE(d < kHandDofs);
    driven.insert(d);
    const std::string jn = hand_joint_name(j);
    if (joint_is_distal(j)) {
      ++distal;
      // The distal joint of a finger is driven by that finger's medial DOF.
      const std::string dn = hand_dof_name(d);
      CHECK(jn.substr(0, jn.find('_')) == dn.substr(0, dn.find('_')));
      CHECK(dn.find("_medial") != std::string::npos);
      CHECK(jn.find("_distal") != std::string::npos);
    } else {
      CHECK(jn == hand_dof_name(d));
    }
  }
  CHECK(distal == kFingerCount);
  CHECK(static_cast<int>(driven.size()) == kHandDofs);

  double q[kHandDofs];
  double out[kHandJoints];
  for (int i = 0; i < kHandDofs; ++i) q[i] = 0.1 * (i + 1);
  hand_joints_from_dofs(q, out);
  for (int j = 0; j < kHandJoints; ++j) CHECK(out[j] == q[joint_dof(j)] * (joint_is_distal(j) ? kDistalCoupling : 1.0));
}

TEST_CASE("SAH DOF names match the robot file's hand DOF, in order") {
  const auto robot = test::load_test_robot();
  REQUIRE(robot->dof_count == robot->arm_dofs + kHandDofs);
  for (int i = 0; i < kHandDofs; ++i) {
    CHECK(std::string(hand_dof_name(i)) == robot->dofs[static_cast<std::size_t>(robot->arm_dofs + i)].name.c_str());
  }
  CHECK(std::string(hand_dof_name(-1)) == "?");
  CHECK(std::string(hand_dof_name(kHandDofs)) == "?");
}

TEST_CASE("joint command validation: NaN, infinity, unknown mode, position and velocity limits") {
  JointLimits lim;
  lim.lower = -1.0;
  lim.upper = 1.0;
  lim.velocity = 2.0;
  FaultFlags f = 0;
  JointCommand c{0.5, 1.0, ControlMode::Position};
  CHECK(validate_joint_command(c, lim, &f) == HalStatus::Ok);
  CHECK(f == 0);
  const double bad[] = {std::nan(""), std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (double b : bad) {
    JointCommand p = c;
    p.position = b;
    CHECK(validate_joint_command(p, lim, &f) == HalStatus::InvalidCommand);
    CHECK(has(f, Fault::InvalidCommand));
    JointCommand v = c;
    v.velocity = b;
    CHECK(validate_joint_command(v, lim, &f) == HalStatus::InvalidCommand);
  }
  JointCommand m = c;
  m.mode = static_cast<ControlMode>(7);
  CHECK(validate_joint_command(m, lim, &f) == HalStatus::InvalidCommand);
  JointCommand out = c;
  out.position = 1.0 + 1e-6;
  CHECK(validate_joint_command(out, lim, &f) == HalStatus::OutOfLimits);
  CHECK(has(f, Fault::PositionLimit));
  out.position = 1.0 + 0.5 * kPositionLimitTolerance;  // on the bound, within rounding
  CHECK(validate_joint_command(out, lim, &f) == HalStatus::Ok);
  JointCommand fast = c;
  fast.velocity = -2.5;
  CHECK(validate_joint_command(fast, lim, &f) == HalStatus::OutOfLimits);
}

TEST_CASE("hand command validation: one controller mode per finger") {
  std::array<JointLimits, kMaxDeviceJoints> limits{};
  for (auto& l : limits) {
    l.lower = -1.0;
    l.upper = 1.0;
    l.velocity = 5.0;
  }
  HandCommand cmd;
  for (int f = 0; f < kFingerCount; ++f) set_finger(cmd, static_cast<Finger>(f), true, ControlMode::Position);
  std::array<FaultFlags, kHandDofs> flags{};
  CHECK(validate_hand_command(cmd, limits, flags) == HalStatus::Ok);
  set_finger(cmd, Finger::Middle, true, ControlMode::Impedance);  // a whole finger in another mode: fine
  CHECK(validate_hand_command(cmd, limits, flags) == HalStatus::Ok);
  cmd.joints[static_cast<std::size_t>(finger_first_dof(Finger::Index) + 1)].mode = ControlMode::Impedance;
  CHECK(validate_hand_command(cmd, limits, flags) == HalStatus::InvalidCommand);
  for (int i = 0; i < kHandDofs; ++i) {
    CAPTURE(i);
    CHECK(has(flags[static_cast<std::size_t>(i)], Fault::InvalidCommand) == (dof_finger(i) == Finger::Index));
  }
}

TEST_CASE("heartbeat monitor: expires after exactly `timeout` cycles without a new counter") {
  for (int timeout = 1; timeout <= 5; ++timeout) {
    HeartbeatMonitor m(timeout);
    m.reset(7);
    for (int k = 1; k < timeout; ++k) CHECK(m.update(7));
    CHECK_FALSE(m.update(7));
    CHECK(m.expired());
    CHECK(m.update(8));  // a new counter revives it
    for (int k = 1; k < timeout; ++k) CHECK(m.miss());
    CHECK_FALSE(m.miss());
  }
}

TEST_CASE("status, fault, mode and state names are distinct and known") {
  std::set<std::string> names;
  const HalStatus all[] = {HalStatus::Ok,         HalStatus::NoReply,     HalStatus::InvalidArgument,
                           HalStatus::WrongState, HalStatus::InvalidCommand, HalStatus::OutOfLimits,
                           HalStatus::DriverFault, HalStatus::EStop};
  for (HalStatus s : all) {
    CHECK(names.insert(hal_status_name(s)).second);
    CHECK(is_error(s) == (static_cast<int>(s) < 0));
  }
  CHECK(std::string(hal_status_name(static_cast<HalStatus>(-99))) == "unknown_hal_status");
  CHECK(worse(HalStatus::NoReply, HalStatus::EStop) == HalStatus::EStop);
  CHECK(worse(HalStatus::DriverFault, HalStatus::InvalidCommand) == HalStatus::DriverFault);
  CHECK(worse(HalStatus::Ok, HalStatus::NoReply) == HalStatus::NoReply);

  std::set<std::string> faults;
  FaultFlags every = 0;
  for (int b = 0; b < 32; ++b) {
    const std::string n = fault_name(static_cast<Fault>(1u << b));
    if (n == "unknown_fault") continue;
    CHECK(faults.insert(n).second);
    every |= 1u << b;
  }
  CHECK(faults.size() == 11);
  CHECK((every & kLatchedFaults) != 0);
  CHECK((every & kCommandFaults) == (bit(Fault::InvalidCommand) | bit(Fault::PositionLimit)));
  CHECK(first_fault(bit(Fault::Stall) | bit(Fault::InvalidCommand)) == bit(Fault::Stall));
  CHECK(std::string(first_fault_name(0)) == "none");
  CHECK(std::string(first_fault_name(bit(Fault::EncoderJump) | bit(Fault::EStop))) == "encoder_jump");
  CHECK(std::string(control_mode_name(ControlMode::Impedance)) == "impedance");
}

TEST_CASE("robot HAL: tables bound to the mock, configuration-order gather and command") {
  auto rig = test::make_rig();
  sim::MockRobot& m = *rig.mock;
  RobotHal hal = m.robot_hal();
  REQUIRE(hal.valid());
  RobotHal empty;
  CHECK_FALSE(empty.valid());
  RobotState st;
  CHECK(robot_read(empty, &st) == HalStatus::InvalidArgument);
  CHECK(robot_read(hal, nullptr) == HalStatus::InvalidArgument);
  CHECK(robot_read(hal, &st) == HalStatus::WrongState);  // unconfigured

  DeviceInfo arm_info, hand_info;
  REQUIRE(robot_info(hal, &arm_info, &hand_info) == HalStatus::Ok);
  CHECK(arm_info.joint_count == rig.robot->arm_dofs);
  CHECK(hand_info.joint_count == kHandDofs);
  for (int i = 0; i < rig.robot->dof_count; ++i) {
    const JointLimits& l = i < arm_info.joint_count ? arm_info.limits[static_cast<std::size_t>(i)]
                                                    : hand_info.limits[static_cast<std::size_t>(i - arm_info.joint_count)];
    CHECK(l.lower == rig.robot->dofs[static_cast<std::size_t>(i)].lower);
    CHECK(l.upper == rig.robot->dofs[static_cast<std::size_t>(i)].upper);
  }

  REQUIRE(robot_transition(hal, Transition::Configure) == HalStatus::Ok);
  REQUIRE(robot_transition(hal, Transition::Activate) == HalStatus::Ok);
  REQUIRE(robot_read(hal, &st) == HalStatus::Ok);
  const int n = robot_dof_count(st);
  REQUIRE(n == rig.robot->dof_count);
  DofVector q(n);
  CHECK_FALSE(gather_positions(st, q.data(), n - 1));
  REQUIRE(gather_positions(st, q.data(), n));
  for (int i = 0; i < n; ++i) CHECK(q[i] == rig.start[i]);  // noise off: the truth

  DofVector target = q;
  target[0] += 0.05;
  target[rig.robot->arm_dofs + 5] += 0.1;
  RobotCommand cmd;
  REQUIRE(set_robot_command(&cmd, m.arm_joints(), target.data(), nullptr, n, ControlMode::Position));
  CHECK(cmd.arm.heartbeat == 1);
  CHECK(cmd.hand.heartbeat == 1);
  CHECK_FALSE(set_robot_command(&cmd, m.arm_joints(), target.data(), nullptr, n + 1, ControlMode::Position));
  for (int k = 0; k < 600; ++k) {
    REQUIRE(set_robot_command(&cmd, m.arm_joints(), target.data(), nullptr, n, ControlMode::Position));
    REQUIRE(robot_write(hal, &cmd) == HalStatus::Ok);
    m.step();
  }
  REQUIRE(robot_read(hal, &st) == HalStatus::Ok);
  REQUIRE(gather_positions(st, q.data(), n));
  CHECK(std::fabs(q[0] - target[0]) < 1e-6);
  CHECK(std::fabs(q[rig.robot->arm_dofs + 5] - target[rig.robot->arm_dofs + 5]) < 1e-6);
  DofVector qd(n);
  REQUIRE(gather_velocities(st, qd.data(), n));
  CHECK(qd.cwiseAbs().maxCoeff() < 1e-6);
  CHECK(robot_faults(st) == 0);
  CHECK(robot_transition(hal, Transition::Shutdown) == HalStatus::Ok);
  CHECK(m.arm().lifecycle() == LifecycleState::Finalized);
  CHECK(m.hand().lifecycle() == LifecycleState::Finalized);
}
